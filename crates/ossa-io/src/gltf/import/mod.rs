//! glTF import: the container is split, buffers loaded, accessors read with every range
//! checked; [`nodes`] builds the skeleton, [`meshes`] the meshes, [`animations`] the animations.

mod accessor;
pub(in crate::gltf) use accessor::MAX_TOTAL_VALUES;
mod animations;
mod buffers;
mod error;
mod meshes;
mod nodes;
mod ossa_extras;
mod primitive;
mod skins;

use std::collections::HashSet;
use std::path::Path;

use super::container;
use crate::IoError;
use error::ImportError;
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
    let container = container::split(bytes).map_err(|e| err(e.to_string()))?;
    let root: gltf::json::Root =
        gltf::json::deserialize::from_slice(container.json).map_err(|e| {
            err(format!(
                "JSON line {}, column {}: {e}",
                e.line(),
                e.column()
            ))
        })?;
    let mut warnings = unsupported_extensions(&root);
    let doc = import_root(&root, container.bin, base, name, &mut warnings);
    ossa_model::parallel::drop_in_background(root);
    let mut doc = doc.map_err(|e| err(e.to_string()))?;
    doc.warnings = warnings;
    Ok(doc)
}

/// A warning for every extension the file uses that is not in [`HANDLED_EXTENSION_PREFIXES`].
fn unsupported_extensions(root: &gltf::json::Root) -> Vec<String> {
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
    warnings
}

/// The document of a parsed glTF `root`: buffers, skeleton, meshes, animations.
fn import_root(
    root: &gltf::json::Root,
    bin: Option<&[u8]>,
    base: Option<&Path>,
    name: &str,
    warnings: &mut Vec<String>,
) -> Result<Document, ImportError> {
    let buffers = buffers::load(root, bin, base)?;
    let animated = nodes::AnimatedNodes {
        all: animations::animated_nodes(root, |_| true),
        plain: animations::animated_nodes(root, |a| !ossa_extras::has_clip(a)),
    };
    let skin_joints: HashSet<usize> = root
        .skins
        .iter()
        .flat_map(|s| s.joints.iter().map(|j| j.value()))
        .collect();
    // The clip's text (a third of a large file) is parsed while the skeleton is built.
    let (clip_files, built) = ossa_model::parallel::join(
        || ossa_extras::clip_files(root),
        || -> Result<_, ImportError> {
            let reader = accessor::Reader::new(root, &buffers);
            let graph = nodes::build(root, &animated, &skin_joints, warnings)?;
            let meshes = meshes::import(root, &reader, &graph, warnings)?;
            let animations = animations::import(root, &reader, &graph, warnings)?;
            Ok((graph, meshes, animations))
        },
    );
    let (graph, meshes, animations) = built?;
    let mut doc = Document::new(name, graph.skeleton);
    doc.source_nodes = graph.node_of_bone;
    doc.meshes = meshes;
    ossa_extras::apply_scene(root, &mut doc, warnings);
    // The clip's animation stays among the imported ones too (other tools see it so; export
    // writes the clip in its place, see `Animations::all_of`).
    if let Some(clip) = ossa_extras::described_clip(clip_files, &doc, warnings) {
        doc.clip = Some(clip);
        ossa_model::animation::show_time(&mut doc);
    }
    doc.animations = animations;
    Ok(doc)
}
