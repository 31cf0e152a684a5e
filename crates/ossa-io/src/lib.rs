//! File formats: ossa project files, pose files, glTF and BVH. Every error names the file and
//! the place.

pub mod bvh;
pub mod bvh_export;
pub mod gltf;
pub mod gltf_export;
pub mod pose;
pub mod project;

use ossa_model::document::Document;
use ossa_model::rigs;

/// A file that could not be read or written: which file, and what is wrong where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct IoError {
    /// The file (or `builtin:NAME`) as the user named it.
    pub file: String,
    /// What is wrong, and where in the file.
    pub message: String,
}

impl IoError {
    /// An error about `file`.
    pub fn new(file: impl Into<String>, message: impl Into<String>) -> IoError {
        IoError {
            file: file.into(),
            message: message.into(),
        }
    }
}

/// The extension of `path`, lower case (empty when it has none).
pub fn extension_of(path: &std::path::Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

/// Exports `doc` (skeleton, meshes, clip) to `path` by its extension: `.glb`/`.gltf` or `.bvh`.
/// Any other extension is refused and nothing is written.
pub fn export(doc: &Document, path: &std::path::Path) -> Result<(), IoError> {
    match extension_of(path).as_str() {
        "glb" | "gltf" => gltf_export::save(doc, doc.clip.as_ref(), path, 1.0),
        "bvh" => bvh_export::save(doc, path),
        ext => Err(IoError::new(
            path.display().to_string(),
            format!("cannot export '.{ext}': choose .glb, .gltf or .bvh (nothing was written)"),
        )),
    }
}

/// Opens `spec`: `builtin:NAME`, a project file (`.ossa`, `.json`), or another supported format.
pub fn load_document(spec: &str) -> Result<Document, IoError> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        // The built-in bodies are regenerated from the rig (see `model::body`), not stored.
        let with_body = |mut doc: Document| {
            doc.meshes = ossa_model::body::for_rig(name, &doc.skeleton);
            if !doc.meshes.is_empty() {
                doc.mesh_source = Some(spec.to_string());
            }
            doc
        };
        return builtin_document(name).map(with_body).ok_or_else(|| {
            IoError::new(
                spec,
                format!(
                    "no such built-in rig (known: {})",
                    rigs::BUILTIN_RIGS.join(", ")
                ),
            )
        });
    }
    let path = std::path::Path::new(spec);
    let ext = extension_of(path);
    match ext.as_str() {
        "ossa" | "json" => project::load(path),
        "gltf" | "glb" => self::gltf::load(path).map(|mut doc| {
            if !doc.meshes.is_empty() || !doc.animations.is_empty() {
                // Absolute, so that a project saved anywhere finds the file again.
                let absolute = std::fs::canonicalize(path)
                    .or_else(|_| std::path::absolute(path))
                    .unwrap_or_else(|_| path.to_path_buf());
                doc.mesh_source = Some(absolute.display().to_string());
            }
            doc
        }),
        "bvh" => bvh::load(path),
        _ => Err(IoError::new(
            spec,
            format!(
                "unsupported file type '.{ext}' (supported: .ossa, .gltf, .glb, .bvh, builtin:NAME)"
            ),
        )),
    }
}

/// The built-in rig `name` as a document, read from its project file under `assets/`.
pub fn builtin_document(name: &str) -> Option<Document> {
    let text = match name {
        "humanoid" => include_str!("../../../assets/humanoid.ossa"),
        "arm" => include_str!("../../../assets/arm.ossa"),
        "gimbal" => include_str!("../../../assets/gimbal.ossa"),
        "tentacle" => include_str!("../../../assets/tentacle.ossa"),
        "twist" => include_str!("../../../assets/twist.ossa"),
        _ => return None,
    };
    project::parse(text, &format!("builtin:{name}")).ok()
}
