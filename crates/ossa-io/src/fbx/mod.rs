//! FBX (binary and ASCII, 6100–7700), read with ufbx: the node hierarchy becomes the skeleton
//! ([`skeleton`]), meshes with their skin clusters become [`SkinnedMesh`]es ([`meshes`]), every
//! animation stack an [`ImportedAnimation`] ([`animations`]).
//!
//! ufbx normalises FBX's transform rules into plain `T · R · S` nodes where that is exact:
//! pivots are moved to the node origin (`pivot_handling`), geometric transforms baked into the
//! vertices (or a helper node where a mesh is shared, `geometry_transform_handling`), scale
//! inheritance other than glTF's compensated in the children (or a helper node,
//! `inherit_mode_handling`). Pre- and post-rotation and the rotation order stay in the node's
//! rotation, which ossa splits into a pre-rotation and the joint's Euler angles in the node's
//! own order. Positions stay in the file's units and axes; [`Document::space`] records them
//! (see [`ossa_model::space`]).
//!
//! Native only: the ufbx crate compiles C code, which the web build has no toolchain for.
//!
//! [`SkinnedMesh`]: ossa_model::mesh::SkinnedMesh
//! [`ImportedAnimation`]: ossa_model::animation::imported::ImportedAnimation
//! [`Document::space`]: ossa_model::document::Document::space

mod animations;
mod convert;
mod meshes;
mod scene;
mod skeleton;
mod space;
mod synthetic;

pub use synthetic::character;

use std::path::Path;

use crate::IoError;
use ossa_model::document::Document;

/// Loads a `.fbx` file (binary or ASCII). Errors name the file and say what is wrong, on one
/// line.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fbx");
    import(&bytes, &source, name)
}

/// Imports FBX `bytes`; `source` names the file in errors, `name` becomes the document name.
pub fn import(bytes: &[u8], source: &str, name: &str) -> Result<Document, IoError> {
    let err = |m: String| IoError::new(source, m);
    let scene = scene::load(bytes).map_err(err)?;
    let mut warnings = Vec::new();
    let bakes = animations::bake_all(&scene).map_err(err)?;
    let animated = animations::animated_nodes(&scene, &bakes);
    let rig = skeleton::build(&scene, &animated, &mut warnings).map_err(err)?;
    let meshes = meshes::import(&scene, &rig, &mut warnings).map_err(err)?;
    let animations = animations::import(&scene, &bakes, &rig, &mut warnings).map_err(err)?;
    let mut doc = Document::new(name, rig.skeleton);
    doc.meshes = meshes;
    doc.animations = animations;
    doc.space = space::of_scene(&scene, &mut warnings);
    doc.warnings = warnings;
    Ok(doc)
}
