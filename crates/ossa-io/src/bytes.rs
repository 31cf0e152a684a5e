//! Files as bytes, for where there is no file system (the web build: dropped files, the browser's
//! file picker, downloads): open a document from a file's name and contents, and export one to
//! the bytes of a file.

use std::path::Path;

use crate::{IoError, bvh, extension_of, gltf, obj, project};
use ossa_model::document::Document;

/// Opens a document from the contents of a file called `file_name` (its extension says the
/// format: `.ossa`/`.json`, `.gltf`/`.glb`, `.bvh`, `.obj`, `.fbx` natively). A glTF file's external buffers cannot be
/// resolved (there is no folder): embedded and GLB data only.
pub fn load_bytes(file_name: &str, bytes: &[u8]) -> Result<Document, IoError> {
    let path = Path::new(file_name);
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("untitled");
    let text = || {
        std::str::from_utf8(bytes).map_err(|e| IoError::new(file_name, format!("not UTF-8: {e}")))
    };
    match extension_of(path).as_str() {
        "ossa" | "json" => {
            let mut doc = project::parse(text()?, file_name)?;
            if doc.name.is_empty() {
                doc.name = stem.to_string();
            }
            Ok(doc)
        }
        "gltf" | "glb" => gltf::import(bytes, None, file_name, stem),
        "bvh" => bvh::parse(text()?, file_name, stem),
        "obj" => obj::parse(text()?, file_name, stem),
        #[cfg(not(target_arch = "wasm32"))]
        "fbx" => crate::fbx::import(bytes, file_name, stem),
        ext => Err(IoError::new(
            file_name,
            format!(
                "unsupported file type '.{ext}' (supported: {})",
                crate::source::SUPPORTED
            ),
        )),
    }
}

/// The bytes of `doc` (skeleton, meshes, clip) exported as `file_name` says: `.glb`/`.gltf` or
/// `.bvh`. Any other extension is refused. A document in another space than glTF's
/// ([`Document::space`], FBX files) is converted to +Y up metres for glTF (see
/// [`ossa_model::space::to_gltf_space`]).
pub fn export_bytes(doc: &Document, file_name: &str) -> Result<Vec<u8>, IoError> {
    let err = |e: String| IoError::new(file_name, e);
    match extension_of(Path::new(file_name)).as_str() {
        ext @ ("glb" | "gltf") => {
            // glTF is +Y up in metres: a document in a file's own space (FBX) is converted.
            let converted =
                ossa_model::space::to_gltf_space(doc).map_err(|e| err(e.to_string()))?;
            let doc = converted.as_ref().unwrap_or(doc);
            let options = gltf::ExportOptions {
                scale: 1.0,
                binary: ext == "glb",
            };
            gltf::export_animations(doc, &gltf::Animations::all_of(doc), options)
                .map_err(|e| err(e.to_string()))
        }
        "bvh" => bvh::to_bvh(doc)
            .map(String::into_bytes)
            .map_err(|e| err(e.to_string())),
        ext => Err(err(format!(
            "cannot export '.{ext}': choose .glb, .gltf or .bvh (nothing was written)"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Source;
    use ossa_model::rigs::Rig;

    #[test]
    fn a_project_round_trips_through_bytes() {
        let mut doc = Source::Builtin(Rig::Arm).load().unwrap();
        doc.pose[1] = 0.5;
        let text = project::to_string(&doc);
        let back = load_bytes("arm.ossa", text.as_bytes()).unwrap();
        assert_eq!(back.pose, doc.pose);
        assert_eq!(back.skeleton.len(), doc.skeleton.len());
    }

    #[test]
    fn bytes_and_files_give_the_same_exports_and_documents() {
        let doc = Source::Builtin(Rig::Humanoid).load().unwrap();
        let dir = std::env::temp_dir().join(format!("ossa-io-bytes-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["h.glb", "h.gltf", "h.bvh"] {
            let bytes = export_bytes(&doc, name).unwrap();
            let path = dir.join(name);
            crate::export(&doc, &path).unwrap();
            assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name}");
            let from_bytes = load_bytes(name, &bytes).unwrap();
            let from_file = crate::load_document(&path.display().to_string()).unwrap();
            assert_eq!(
                from_bytes.skeleton.len(),
                from_file.skeleton.len(),
                "{name}"
            );
            assert_eq!(from_bytes.pose, from_file.pose, "{name}");
            // glTF keeps the document's name in ossa's extras; BVH names it after the file.
            assert_eq!(from_bytes.name, from_file.name, "{name}");
        }
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn bad_names_and_contents_are_refused_with_the_file_named() {
        let doc = Source::Builtin(Rig::Arm).load().unwrap();
        let e = export_bytes(&doc, "arm.obj").unwrap_err();
        assert_eq!(e.file, "arm.obj");
        assert!(e.message.contains(".obj"), "{e}");
        let e = load_bytes("x.txt", b"hello").unwrap_err();
        assert!(e.message.contains("unsupported"), "{e}");
        let e = load_bytes("x.ossa", &[0xff, 0xfe]).unwrap_err();
        assert!(e.message.contains("UTF-8"), "{e}");
        assert!(load_bytes("x.glb", b"glTF\x02").is_err());
        assert!(load_bytes("x.bvh", b"HIERARCHY").is_err());
    }
}
