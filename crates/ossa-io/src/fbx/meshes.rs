//! Meshes of the scene's nodes → [`SkinnedMesh`]es, in bone order. A face corner's position and
//! normal value make a vertex (corners sharing both share the vertex, so hard edges stay hard;
//! without normals in the file ossa computes smooth ones over the shared positions);
//! polygons are triangulated by ufbx. A mesh with a skin deformer is skinned by its clusters:
//! each cluster's bone and `geometry_to_bone` (the inverse bind matrix), every weight kept (more
//! than four influences); the deformer's skinning method becomes the mesh's. A mesh without
//! one follows its node rigidly.

use std::collections::HashMap;

use glam::{Affine3A, Vec3};
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use ossa_model::skinning::SkinningMethod;

use super::convert::{affine, vec3};
use super::skeleton::Rig;

/// The most vertices (face corners) one mesh may have.
const MAX_CORNERS: usize = 50_000_000;

/// Imports the mesh of every node that has one.
pub(super) fn import(
    scene: &ufbx::Scene,
    rig: &Rig,
    warnings: &mut Vec<String>,
) -> Result<Vec<SkinnedMesh>, String> {
    let mut nodes: Vec<(usize, &ufbx::Node)> = scene
        .nodes
        .iter()
        .filter_map(|n| {
            let bone = rig
                .bone_of_node
                .get(n.element.typed_id as usize)
                .copied()
                .flatten()?;
            n.mesh.is_some().then_some((bone, &**n))
        })
        .collect();
    nodes.sort_by_key(|(bone, _)| *bone);
    let mut out = Vec::with_capacity(nodes.len());
    for (bone, node) in nodes {
        let Some(mesh) = node.mesh.as_ref() else {
            continue;
        };
        let name: &str = &node.element.name;
        let place = format!("mesh '{name}'");
        if !mesh.blend_deformers.is_empty() {
            warnings.push(format!(
                "{place}: blend shapes are not supported; the base shape is used"
            ));
        }
        let (geometry, corner_vertex) = geometry_of(mesh).map_err(|e| format!("{place}: {e}"))?;
        let built = match mesh.skin_deformers.first() {
            None => SkinnedMesh::rigid(name, 0, bone, geometry),
            Some(skin) => {
                if mesh.skin_deformers.len() > 1 {
                    warnings.push(format!(
                        "{place}: only the first of {} skin deformers is used",
                        mesh.skin_deformers.len()
                    ));
                }
                let (joints, influences) = skin_of(skin, rig, &corner_vertex, mesh.num_vertices)
                    .map_err(|e| format!("{place}: {e}"))?;
                let built = SkinnedMesh::skinned(name, 0, bone, geometry, joints, influences);
                built.map(|mut m| {
                    m.method = method_of(skin, &place, warnings);
                    m
                })
            }
        };
        out.push(built.map_err(|e| format!("{place}: {e}"))?);
    }
    Ok(out)
}

/// The vertices (one per distinct position and normal of a corner), their normals and the
/// triangles; and for each ossa vertex, the ufbx vertex it came from.
fn geometry_of(mesh: &ufbx::Mesh) -> Result<(Geometry, Vec<u32>), String> {
    if mesh.num_indices > MAX_CORNERS {
        return Err(format!(
            "{} face corners is more than the limit of {MAX_CORNERS}",
            mesh.num_indices
        ));
    }
    let normal = &mesh.vertex_normal;
    let mut vertex_of_key: HashMap<(u32, [u32; 3]), u32> =
        HashMap::with_capacity(mesh.num_vertices);
    let mut source_vertex = Vec::with_capacity(mesh.num_vertices);
    let mut positions = Vec::with_capacity(mesh.num_vertices);
    let mut normals = Vec::with_capacity(mesh.num_vertices);
    let mut vertex_of_corner = vec![0u32; mesh.num_indices];
    for (corner, slot) in vertex_of_corner.iter_mut().enumerate() {
        let v = *mesh
            .vertex_indices
            .get(corner)
            .ok_or("a face corner has no vertex")?;
        let n = normal
            .exists
            .then(|| {
                normal
                    .indices
                    .get(corner)
                    .and_then(|&n| normal.values.get(n as usize))
            })
            .flatten()
            .map_or(Vec3::ZERO, |n| vec3(*n));
        // Corners with the same position and the same normal value share a vertex.
        let key = (v, n.to_array().map(f32::to_bits));
        *slot = *vertex_of_key.entry(key).or_insert_with(|| {
            source_vertex.push(v);
            positions.push(
                mesh.vertices
                    .get(v as usize)
                    .map_or(Vec3::NAN, |p| vec3(*p)),
            );
            normals.push(n);
            (positions.len() - 1) as u32
        });
    }
    let mut indices = Vec::with_capacity(mesh.num_triangles * 3);
    let mut corners = vec![0u32; mesh.max_face_triangles * 3];
    for face in mesh.faces.iter() {
        if face.num_indices < 3 {
            continue;
        }
        let wanted = (face.num_indices as usize - 2) * 3;
        if corners.len() < wanted {
            return Err("a face has more corners than the mesh says".to_string());
        }
        let count = ufbx::triangulate_face(&mut corners[..wanted], mesh, *face) as usize;
        for &c in &corners[..(count * 3).min(wanted)] {
            let v = vertex_of_corner
                .get(c as usize)
                .ok_or("a triangle corner is out of range")?;
            indices.push(*v);
        }
    }
    let normals = normal.exists.then_some(normals);
    Ok((
        Geometry {
            positions,
            normals,
            indices,
        },
        source_vertex,
    ))
}

/// The skin of a deformer: its clusters as joints and each ossa vertex's weights (taken from
/// the ufbx vertex `source_vertex[v]`).
fn skin_of(
    skin: &ufbx::SkinDeformer,
    rig: &Rig,
    source_vertex: &[u32],
    vertices: usize,
) -> Result<(Skin, Influences), String> {
    let clusters = &skin.clusters;
    if clusters.is_empty() || clusters.len() > usize::from(u16::MAX) + 1 {
        return Err(format!(
            "the skin has {} clusters (1 to 65536 are supported)",
            clusters.len()
        ));
    }
    let mut bones = Vec::with_capacity(clusters.len());
    let mut bone_from_mesh: Vec<Affine3A> = Vec::with_capacity(clusters.len());
    for (c, cluster) in clusters.iter().enumerate() {
        let bone = cluster
            .bone_node
            .as_ref()
            .and_then(|n| {
                rig.bone_of_node
                    .get(n.element.typed_id as usize)
                    .copied()
                    .flatten()
            })
            .ok_or_else(|| {
                format!(
                    "skin cluster {c} ('{}') has no bone",
                    &*cluster.element.name
                )
            })?;
        bones.push(bone);
        bone_from_mesh.push(affine(&cluster.geometry_to_bone));
    }
    let mut lists: Vec<Vec<(u16, f32)>> = Vec::with_capacity(source_vertex.len());
    for &v in source_vertex {
        let mut list = Vec::new();
        if let Some(sv) = skin
            .vertices
            .get(v as usize)
            .filter(|_| (v as usize) < vertices)
        {
            let begin = sv.weight_begin as usize;
            let end = begin.saturating_add(sv.num_weights as usize);
            for w in skin.weights.get(begin..end).unwrap_or_default() {
                if (w.cluster_index as usize) < clusters.len() {
                    list.push((w.cluster_index as u16, w.weight as f32));
                }
            }
        }
        lists.push(list);
    }
    let max = skin.max_weights_per_vertex.max(1);
    let (influences, _) = Influences::from_lists(&lists, max);
    Ok((
        Skin {
            bones,
            bone_from_mesh,
        },
        influences,
    ))
}

/// The skinning method the deformer records. Maya's blended method (a per-vertex weight between
/// linear and dual quaternion) is not modelled per vertex: the mesh takes the method most of its
/// weight asks for, with a warning.
fn method_of(skin: &ufbx::SkinDeformer, place: &str, warnings: &mut Vec<String>) -> SkinningMethod {
    match skin.skinning_method {
        ufbx::SkinningMethod::Linear | ufbx::SkinningMethod::Rigid => SkinningMethod::Lbs,
        ufbx::SkinningMethod::DualQuaternion => SkinningMethod::Dqs,
        ufbx::SkinningMethod::BlendedDqLinear => {
            let n = skin.vertices.len().max(1) as f64;
            let mean = skin.vertices.iter().map(|v| v.dq_weight).sum::<f64>() / n;
            let method = if mean >= 0.5 {
                SkinningMethod::Dqs
            } else {
                SkinningMethod::Lbs
            };
            warnings.push(format!(
                "{place}: blended linear/dual-quaternion skinning (per-vertex weights, mean {mean:.2}) is skinned with {} throughout",
                method.name()
            ));
            method
        }
    }
}
