//! Mesh primitives of the scene's nodes → [`SkinnedMesh`]es, in node order then primitive order.
//! A node with a skin gives a skinned mesh (its own transform ignored, as glTF requires); a node
//! without one gives a mesh that follows the node rigidly. Each primitive is read by
//! [`super::primitive`]; unsupported ones are skipped with a warning.

use gltf::json::Root;

use super::accessor::Reader;
use super::error::ImportError;
use super::nodes::SceneGraph;
use super::primitive::PrimitiveJob;
use super::skins;
use ossa_model::mesh::SkinnedMesh;

/// Imports every mesh primitive of the scene's nodes.
pub(super) fn import(
    root: &Root,
    reader: &Reader,
    graph: &SceneGraph,
    warnings: &mut Vec<String>,
) -> Result<Vec<SkinnedMesh>, ImportError> {
    let skins = skins::import(root, reader, graph, warnings)?;
    let mut out = Vec::new();
    for (n, node) in root.nodes.iter().enumerate() {
        let (Some(mesh_index), Some(bone)) = (node.mesh, graph.bone_of_node[n]) else {
            continue;
        };
        let m = mesh_index.value();
        let mesh_json = root.meshes.get(m).ok_or_else(|| {
            ImportError::broken(format!(
                "node {n}: mesh {m} does not exist (the file has {})",
                root.meshes.len()
            ))
        })?;
        let mesh = mesh_json;
        let name = mesh
            .name
            .as_deref()
            .filter(|s| !s.is_empty())
            .map_or_else(|| format!("mesh{m}"), str::to_string);
        let skin = match node.skin {
            None => None,
            Some(s) => match skins.get(s.value()) {
                None => {
                    return Err(ImportError::broken(format!(
                        "node {n}: skin {} does not exist (the file has {})",
                        s.value(),
                        skins.len()
                    )));
                }
                Some(None) => continue,
                Some(Some(skin)) => Some((s.value(), skin)),
            },
        };
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let job = PrimitiveJob {
                primitive,
                name: &name,
                index: p,
                bone,
                skin,
                place: format!("mesh {m} ('{name}') primitive {p}"),
            };
            match job.run(reader, warnings) {
                Ok(mut mesh) => {
                    if let Some(method) = super::ossa_extras::method_of(mesh_json) {
                        mesh.method = method;
                    }
                    out.push(mesh)
                }
                Err(ImportError::Unsupported(e)) => {
                    warnings.push(format!("{}: {e}; primitive skipped", job.place))
                }
                Err(broken @ ImportError::Broken(_)) => return Err(broken.at(&job.place)),
            }
        }
    }
    Ok(out)
}
