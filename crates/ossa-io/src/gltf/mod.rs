//! glTF 2.0 import (`.gltf` with embedded or side-by-side buffers, `.glb`): the default scene's
//! node hierarchy becomes the skeleton, skins and meshes become [`SkinnedMesh`]es, animations
//! become [`ImportedAnimation`]s. Unsupported features are skipped with a warning naming them
//! (`Document::warnings`); broken files are refused with a message naming the accessor, node or
//! buffer. The `gltf` crate parses the JSON; references, ranges and accessor data are checked
//! and read here (the crate's `validate()` indexes unchecked and its readers panic on quantized
//! data).
//!
//! [`SkinnedMesh`]: ossa_model::mesh::SkinnedMesh
//! [`ImportedAnimation`]: ossa_model::animation::imported::ImportedAnimation

mod accessor;
mod animations;
mod buffers;
mod container;
mod meshes;
mod nodes;

use std::collections::HashSet;
use std::path::Path;

use super::IoError;
use ossa_model::document::Document;

/// Extensions that are read (KHR_mesh_quantization) or change nothing this importer reads
/// (materials, textures, lights, metadata).
const HANDLED_EXTENSION_PREFIXES: &[&str] = &[
    "KHR_materials_",
    "KHR_texture_",
    "EXT_texture_",
    "KHR_lights_punctual",
    "KHR_xmp",
    "KHR_mesh_quantization",
];

/// Loads a `.gltf` or `.glb` file; side-by-side buffers resolve against its directory.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("gltf");
    import(&bytes, path.parent(), &source, name)
}

/// Imports glTF `bytes` (JSON or GLB). `base` resolves relative buffer URIs (`None`: only
/// embedded data); `source` names the file in errors; `name` becomes the document name.
pub fn import(
    bytes: &[u8],
    base: Option<&Path>,
    source: &str,
    name: &str,
) -> Result<Document, IoError> {
    let err = |m: String| IoError::new(source, m);
    let container = container::split(bytes).map_err(err)?;
    let root: gltf::json::Root =
        gltf::json::deserialize::from_slice(container.json).map_err(|e| {
            err(format!(
                "JSON line {}, column {}: {e}",
                e.line(),
                e.column()
            ))
        })?;
    let mut warnings = Vec::new();
    for ext in root.extensions_used.iter().chain(&root.extensions_required) {
        let known = HANDLED_EXTENSION_PREFIXES
            .iter()
            .any(|p| ext.starts_with(p));
        let message = format!("extension {ext} is not supported; what needs it is skipped");
        if !known && !warnings.contains(&message) {
            warnings.push(message);
        }
    }
    let buffers = buffers::load(&root, container.bin, base).map_err(err)?;
    let reader = accessor::Reader::new(&root, &buffers);
    let animated = animations::animated_nodes(&root);
    let skin_joints: HashSet<usize> = root
        .skins
        .iter()
        .flat_map(|s| s.joints.iter().map(|j| j.value()))
        .collect();
    let graph = nodes::build(&root, &animated, &skin_joints, &mut warnings).map_err(err)?;
    let meshes = meshes::import(&root, &reader, &graph, &mut warnings).map_err(err)?;
    let animations = animations::import(&root, &reader, &graph, &mut warnings).map_err(err)?;
    let mut doc = Document::new(name, graph.skeleton);
    doc.meshes = meshes;
    doc.animations = animations;
    doc.warnings = warnings;
    Ok(doc)
}
