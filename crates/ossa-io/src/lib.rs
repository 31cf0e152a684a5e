//! File formats: ossa project files, pose files, glTF, BVH, OBJ (import) and (native only) FBX. Every error names the file and
//! the place.

#![forbid(unsafe_code)]

pub mod bvh;
mod bytes;
#[cfg(not(target_arch = "wasm32"))]
pub mod fbx;
pub mod gltf;
pub mod obj;
pub mod plants_file;
pub mod pose;
pub mod project;
pub mod project_posing;
pub mod retarget;
pub mod scale;
mod source;
pub mod summary;

pub use bytes::{export_bytes, load_bytes};
pub use source::{Source, builtin_document};

use ossa_model::document::Document;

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

/// Exports `doc` to `path` by its extension: `.glb`/`.gltf` (skeleton, meshes, the clip and
/// every imported animation, see [`gltf::Animations::all_of`]) or `.bvh` (the clip).
/// Any other extension is refused and nothing is written.
pub fn export(doc: &Document, path: &std::path::Path) -> Result<(), IoError> {
    let bytes = export_bytes(doc, &path.display().to_string())?;
    project::write_atomic(path, &bytes)
}

/// Opens `spec` (see [`Source::parse`]): `builtin:NAME`, a project file (`.ossa`, `.json`), or
/// another supported format.
pub fn load_document(spec: &str) -> Result<Document, IoError> {
    Source::parse(spec)?.load()
}

/// How files are read where the format leaves a choice.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// BVH position channels: added to or replacing the OFFSETs (`None`: the rule of
    /// [`PositionChannels::detect`](ossa_model::document::PositionChannels::detect)).
    pub bvh_positions: Option<ossa_model::document::PositionChannels>,
}

/// [`load_document`] with `options`.
pub fn load_document_with(spec: &str, options: &LoadOptions) -> Result<Document, IoError> {
    Source::parse(spec)?.load_with(options)
}
