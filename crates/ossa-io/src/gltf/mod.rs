//! glTF 2.0, read ([`load`], [`import`]) and written ([`save`], [`export`]).
//!
//! Import (`.gltf` with embedded or side-by-side buffers, `.glb`): the default scene's node
//! hierarchy becomes the skeleton, skins and meshes become [`SkinnedMesh`]es, animations become
//! [`ImportedAnimation`]s. Unsupported features are skipped with a warning naming them
//! (`Document::warnings`); broken files are refused with a message naming the accessor, node or
//! buffer. The `gltf` crate parses the JSON; references, ranges and accessor data are checked
//! and read here (the crate's `validate()` indexes unchecked and its readers panic on quantized
//! data).
//!
//! Export (`.glb`, or `.gltf` with the buffer embedded as a data URI): the skeleton as a node
//! hierarchy at rest, the document's meshes and the clip as one animation, written exactly where
//! glTF can express it and baked otherwise (see [`export`]).
//!
//! [`SkinnedMesh`]: ossa_model::mesh::SkinnedMesh
//! [`ImportedAnimation`]: ossa_model::animation::imported::ImportedAnimation

mod base64;
mod container;
mod export;
mod import;

pub use export::{
    Animations, ExportError, ExportOptions, export, export_animations, save, save_animations,
};
pub use import::{import, load};
