//! Where a document comes from: a built-in rig (`builtin:NAME`) or a file.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::{IoError, LoadOptions, bvh, extension_of, gltf, obj, project};
use ossa_model::document::Document;
use ossa_model::rigs::Rig;

/// How a built-in rig is written where a file name could be.
const BUILTIN_PREFIX: &str = "builtin:";

/// What to open: a built-in rig, or a file (`.ossa`/`.json`, `.gltf`/`.glb`, `.bvh`, `.obj`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// A built-in rig, with its body when it has one (`builtin:NAME`).
    Builtin(Rig),
    /// A file, of the format its extension says.
    File(PathBuf),
}

impl Source {
    /// `builtin:NAME` is a built-in rig (refused when there is no such rig), anything else a
    /// file's path.
    pub fn parse(spec: &str) -> Result<Source, IoError> {
        match spec.strip_prefix(BUILTIN_PREFIX) {
            Some(name) => name
                .parse()
                .map(Source::Builtin)
                .map_err(|e| IoError::new(spec, e.to_string())),
            None => Ok(Source::File(PathBuf::from(spec))),
        }
    }

    /// Opens the source as a document. A built-in rig gets its body (regenerated from the rig,
    /// see `ossa_model::body`); a glTF file with meshes or animations remembers its absolute
    /// path as the document's mesh source.
    pub fn load(&self) -> Result<Document, IoError> {
        self.load_with(&LoadOptions::default())
    }

    /// [`Source::load`] with `options` (how BVH position channels are read).
    pub fn load_with(&self, options: &LoadOptions) -> Result<Document, IoError> {
        match self {
            Source::Builtin(rig) => {
                let mut doc = builtin_document(*rig)?;
                doc.meshes = ossa_model::body::for_rig(*rig, &doc.skeleton);
                if !doc.meshes.is_empty() {
                    doc.mesh_source = Some(self.to_string());
                }
                Ok(doc)
            }
            Source::File(path) => load_file(path, options),
        }
    }
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Source::Builtin(rig) => write!(f, "{BUILTIN_PREFIX}{rig}"),
            Source::File(path) => write!(f, "{}", path.display()),
        }
    }
}

/// The built-in rig as a document, read from its project file under `assets/` (without the
/// body [`Source::load`] adds).
pub fn builtin_document(rig: Rig) -> Result<Document, IoError> {
    let text = match rig {
        Rig::Humanoid => include_str!("../../../assets/humanoid.ossa"),
        Rig::Arm => include_str!("../../../assets/arm.ossa"),
        Rig::Gimbal => include_str!("../../../assets/gimbal.ossa"),
        Rig::Tentacle => include_str!("../../../assets/tentacle.ossa"),
        Rig::Twist => include_str!("../../../assets/twist.ossa"),
    };
    project::parse(text, &Source::Builtin(rig).to_string())
}

/// The file extensions that open, as error messages list them.
#[cfg(not(target_arch = "wasm32"))]
pub(crate) const SUPPORTED: &str = ".ossa, .gltf, .glb, .bvh, .obj, .fbx";
/// The file extensions that open, as error messages list them (no FBX on the web).
#[cfg(target_arch = "wasm32")]
pub(crate) const SUPPORTED: &str = ".ossa, .gltf, .glb, .bvh, .obj";

/// `path` made absolute, so that a project saved anywhere finds the file again.
fn absolute(path: &Path) -> String {
    std::fs::canonicalize(path)
        .or_else(|_| std::path::absolute(path))
        .unwrap_or_else(|_| path.to_path_buf())
        .display()
        .to_string()
}

/// Opens the file at `path` by its extension.
fn load_file(path: &Path, options: &LoadOptions) -> Result<Document, IoError> {
    let ext = extension_of(path);
    match ext.as_str() {
        "ossa" | "json" => project::load(path),
        "gltf" | "glb" => gltf::load(path).map(|mut doc| {
            if !doc.meshes.is_empty() || !doc.animations.is_empty() {
                doc.mesh_source = Some(absolute(path));
            }
            doc
        }),
        "bvh" => bvh::load_with(path, options.bvh_positions),
        "obj" => obj::load(path),
        #[cfg(not(target_arch = "wasm32"))]
        "fbx" => crate::fbx::load(path).map(|mut doc| {
            doc.mesh_source = Some(absolute(path));
            doc
        }),
        _ => Err(IoError::new(
            path.display().to_string(),
            format!("unsupported file type '.{ext}' (supported: {SUPPORTED}, builtin:NAME)"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_print_back() {
        for rig in Rig::ALL {
            let spec = format!("builtin:{}", rig.name());
            let source = Source::parse(&spec).unwrap();
            assert_eq!(source, Source::Builtin(rig));
            assert_eq!(source.to_string(), spec);
        }
        let file = Source::parse("dir/rig.ossa").unwrap();
        assert_eq!(file, Source::File(PathBuf::from("dir/rig.ossa")));
        assert_eq!(file.to_string(), "dir/rig.ossa");
        assert_eq!(
            Source::parse("builtin:nope").err().unwrap().to_string(),
            "builtin:nope: no such built-in rig (known: humanoid, arm, gimbal, tentacle, twist)"
        );
    }

    #[test]
    fn every_built_in_rig_loads_and_the_bodies_remember_their_source() {
        for rig in Rig::ALL {
            let doc = Source::Builtin(rig).load().unwrap();
            assert_eq!(doc.skeleton.len(), rig.skeleton().len(), "{rig}");
            let expected = (!doc.meshes.is_empty()).then(|| format!("builtin:{rig}"));
            assert_eq!(doc.mesh_source, expected, "{rig}");
        }
    }
}
