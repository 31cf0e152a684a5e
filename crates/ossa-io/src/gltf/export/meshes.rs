//! The document's meshes: every mesh as its own glTF mesh with one triangle primitive; skinned
//! ones on a new root node with their skin, rigid ones on a new child node of their bone.

use glam::{Affine3A, Mat4};
use serde_json::{Map, Value, json};

use super::json::{Extras, Node, NodeExtras};
use super::writer::{
    ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, Integers, UNSIGNED_INT, UNSIGNED_SHORT, Writer,
};
use super::{ExportError, ossa_extras};
use ossa_model::document::Document;
use ossa_model::mesh::SkinnedMesh;

/// The `meshes` and `skins` lists written.
#[derive(Default)]
pub(super) struct WrittenMeshes {
    /// `meshes`.
    pub meshes: Vec<Value>,
    /// `skins`.
    pub skins: Vec<Value>,
}

/// Writes every non-empty mesh of `doc`, adding its node to `nodes` (skinned meshes also to
/// `roots`, the scene's root nodes); `described` adds ossa's extras (the mesh node's bone, the
/// skinning method).
pub(super) fn write_meshes(
    w: &mut Writer,
    doc: &Document,
    nodes: &mut Vec<Node>,
    roots: &mut Vec<usize>,
    described: bool,
) -> Result<WrittenMeshes, ExportError> {
    let mut out = WrittenMeshes::default();
    for (m, mesh) in doc.meshes.iter().enumerate() {
        if mesh.vertex_count() == 0 || mesh.triangle_count() == 0 {
            continue;
        }
        let mut gltf_mesh = write_mesh(w, mesh);
        let parent = mesh.node.min(doc.skeleton.len().saturating_sub(1));
        let mut node_json = Node {
            name: mesh.name.clone(),
            ..Node::default()
        };
        if described {
            gltf_mesh["extras"] = ossa_extras::extras(json!({"method": mesh.method}));
            node_json.extras = Some(Extras {
                ossa: NodeExtras::MeshOf(parent),
            });
        }
        out.meshes.push(gltf_mesh);
        node_json.mesh = Some(out.meshes.len() - 1);
        let node = nodes.len();
        if mesh.is_skinned() {
            out.skins.push(write_skin(w, doc, m, mesh)?);
            node_json.skin = Some(out.skins.len() - 1);
            nodes.push(node_json);
            roots.push(node);
        } else {
            nodes.push(node_json);
            nodes
                .get_mut(parent)
                .ok_or_else(|| ExportError::Internal(format!("no node {parent}")))?
                .children
                .push(node);
        }
    }
    Ok(out)
}

/// The glTF mesh of `mesh`: positions (scaled), unit normals, influences when skinned, and
/// 16- or 32-bit indices.
fn write_mesh(w: &mut Writer, mesh: &SkinnedMesh) -> Value {
    let mut attributes = Map::new();
    let positions: Vec<f32> = mesh
        .positions()
        .iter()
        .flat_map(|p| (*p * w.scale).to_array())
        .collect();
    attributes.insert(
        "POSITION".into(),
        json!(w.floats(&positions, "VEC3", 3, true, Some(ARRAY_BUFFER))),
    );
    let normals: Vec<f32> = mesh
        .normals()
        .iter()
        .flat_map(|n| {
            let n = n.normalize_or_zero();
            if (n.length() - 1.0).abs() < 1e-4 {
                n.to_array()
            } else {
                [0.0, 1.0, 0.0]
            }
        })
        .collect();
    attributes.insert(
        "NORMAL".into(),
        json!(w.floats(&normals, "VEC3", 3, false, Some(ARRAY_BUFFER))),
    );
    if mesh.is_skinned() {
        write_influences(w, mesh, &mut attributes);
    }
    let max_index = mesh.indices().iter().copied().max().unwrap_or(0);
    let short: Vec<u16>;
    let (bytes, component_type) = if max_index < u32::from(u16::MAX) {
        short = mesh.indices().iter().map(|&i| i as u16).collect();
        (bytemuck::cast_slice(&short), UNSIGNED_SHORT)
    } else {
        (bytemuck::cast_slice(mesh.indices()), UNSIGNED_INT)
    };
    let indices = w.integers(Integers {
        bytes,
        component_type,
        count: mesh.indices().len(),
        ty: "SCALAR",
        target: ELEMENT_ARRAY_BUFFER,
    });
    json!({"name": mesh.name, "primitives": [{"attributes": attributes, "indices": indices, "mode": 4}]})
}

/// The skin of mesh `m`: its bones and inverse bind matrices (translations scaled).
fn write_skin(
    w: &mut Writer,
    doc: &Document,
    m: usize,
    mesh: &SkinnedMesh,
) -> Result<Value, ExportError> {
    let skin = mesh.skin();
    if skin.bones.iter().any(|&b| b >= doc.skeleton.len()) {
        return Err(ExportError::SkinBone {
            mesh: m,
            name: mesh.name.clone(),
        });
    }
    let matrices: Vec<f32> = skin
        .bone_from_mesh
        .iter()
        .flat_map(|ibm| {
            let mut a: Affine3A = *ibm;
            a.translation *= w.scale;
            Mat4::from(a).to_cols_array()
        })
        .collect();
    let ibm = w.floats(&matrices, "MAT4", 16, false, None);
    Ok(json!({"joints": skin.bones, "inverseBindMatrices": ibm}))
}

/// JOINTS_n / WEIGHTS_n sets of four slots; unused slots are joint 0 with weight 0 (what the
/// validator expects), weights renormalized in f32.
fn write_influences(w: &mut Writer, mesh: &SkinnedMesh, attributes: &mut Map<String, Value>) {
    let influences = mesh.influences();
    let n = mesh.vertex_count();
    let per = influences.per_vertex().max(1);
    let sets = per.div_ceil(4);
    let mut joints = vec![vec![0u16; n * 4]; sets];
    let mut weights = vec![vec![0f32; n * 4]; sets];
    for v in 0..n {
        let list: Vec<(u16, f32)> = influences
            .of_vertex(v)
            .filter(|(_, wt)| *wt > 0.0)
            .collect();
        let total: f32 = list.iter().map(|(_, wt)| wt).sum();
        for (slot, (j, wt)) in list.iter().enumerate().take(sets * 4) {
            joints[slot / 4][v * 4 + slot % 4] = *j;
            weights[slot / 4][v * 4 + slot % 4] = if total > 0.0 { wt / total } else { 0.0 };
        }
        if list.is_empty() {
            weights[0][v * 4] = 1.0;
        }
    }
    for s in 0..sets {
        let a = w.integers(Integers {
            bytes: bytemuck::cast_slice(&joints[s]),
            component_type: UNSIGNED_SHORT,
            count: n,
            ty: "VEC4",
            target: ARRAY_BUFFER,
        });
        attributes.insert(format!("JOINTS_{s}"), json!(a));
        let a = w.floats(&weights[s], "VEC4", 4, false, Some(ARRAY_BUFFER));
        attributes.insert(format!("WEIGHTS_{s}"), json!(a));
    }
}
