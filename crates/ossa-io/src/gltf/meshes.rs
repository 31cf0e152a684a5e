//! Mesh primitives of the scene's nodes → [`SkinnedMesh`]es, in node order then primitive order.
//! A node with a skin gives a skinned mesh (its own transform ignored, as glTF requires); a node
//! without one gives a mesh that follows the node rigidly. Every `JOINTS_n`/`WEIGHTS_n` set is
//! read (more than four influences), weights may be float or normalized u8/u16 and are
//! renormalized; strips and fans become triangle lists; points and lines are skipped with a
//! warning, as are Draco-compressed primitives; morph targets are ignored with a warning.

use glam::{Affine3A, Mat4, Vec3, Vec4};
use gltf::json::Root;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;

use super::accessor::{ReadError, Reader, Values};
use super::nodes::SceneGraph;
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};

const FLOAT: &[ComponentType] = &[ComponentType::F32];
/// Float or any integer type (KHR_mesh_quantization stores positions and normals as integers).
const ANY: &[ComponentType] = &[
    ComponentType::F32,
    ComponentType::I8,
    ComponentType::U8,
    ComponentType::I16,
    ComponentType::U16,
    ComponentType::U32,
];
const WEIGHT_TYPES: &[ComponentType] = &[ComponentType::F32, ComponentType::U8, ComponentType::U16];
const JOINT_TYPES: &[ComponentType] = &[ComponentType::U8, ComponentType::U16];
const INDEX_TYPES: &[ComponentType] = &[ComponentType::U8, ComponentType::U16, ComponentType::U32];

fn vec3s(v: &Values) -> Vec<Vec3> {
    (0..v.count)
        .map(|i| {
            let e = v.element(i);
            Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32)
        })
        .collect()
}

/// The skins, resolved against the skeleton (`None` where a joint is outside the scene).
fn skins(
    root: &Root,
    reader: &Reader,
    graph: &SceneGraph,
    warnings: &mut Vec<String>,
) -> Result<Vec<Option<Skin>>, String> {
    let mut out = Vec::with_capacity(root.skins.len());
    for (s, skin) in root.skins.iter().enumerate() {
        let mut bones = Vec::with_capacity(skin.joints.len());
        for j in &skin.joints {
            let node = j.value();
            if node >= root.nodes.len() {
                return Err(format!(
                    "skin {s}: joint node {node} does not exist (the file has {} nodes)",
                    root.nodes.len()
                ));
            }
            bones.push(graph.bone_of_node[node]);
        }
        let Some(bones) = bones.into_iter().collect::<Option<Vec<usize>>>() else {
            warnings.push(format!(
                "skin {s}: a joint is outside the default scene; its meshes are skipped"
            ));
            out.push(None);
            continue;
        };
        if bones.is_empty() {
            return Err(format!("skin {s}: has no joints"));
        }
        let bone_from_mesh = match skin.inverse_bind_matrices {
            None => vec![Affine3A::IDENTITY; bones.len()],
            Some(a) => {
                let a = a.value();
                let values = reader
                    .read_as(a, "inverseBindMatrices", &[Type::Mat4], FLOAT)
                    .map_err(|e| format!("skin {s}: {}", e.message()))?;
                if values.count < bones.len() {
                    return Err(format!(
                        "skin {s}: inverseBindMatrices (accessor {a}) has {} matrices for {} joints",
                        values.count,
                        bones.len()
                    ));
                }
                let mut matrices = Vec::with_capacity(bones.len());
                for j in 0..bones.len() {
                    let e = values.element(j);
                    let cols: [f32; 16] = std::array::from_fn(|k| e[k] as f32);
                    if cols.iter().any(|v| !v.is_finite()) {
                        return Err(format!(
                            "skin {s}: inverse bind matrix {j} (accessor {a}) is not finite"
                        ));
                    }
                    let m = Mat4::from_cols_array(&cols);
                    if !m.row(3).abs_diff_eq(Vec4::W, 1e-5) {
                        return Err(format!(
                            "skin {s}: inverse bind matrix {j} (accessor {a}) is not affine (last row {:?})",
                            m.row(3).to_array()
                        ));
                    }
                    matrices.push(Affine3A::from_mat4(m));
                }
                matrices
            }
        };
        out.push(Some(Skin {
            bones,
            bone_from_mesh,
        }));
    }
    Ok(out)
}

/// Triangle list for `mode` from the (possibly implicit) index list; `None` for non-triangles.
fn triangles(mode: Mode, indices: Vec<u32>) -> Option<Vec<u32>> {
    match mode {
        Mode::Triangles => Some(indices),
        Mode::TriangleStrip => Some(
            (0..indices.len().saturating_sub(2))
                .flat_map(|i| {
                    if i % 2 == 0 {
                        [indices[i], indices[i + 1], indices[i + 2]]
                    } else {
                        [indices[i + 1], indices[i], indices[i + 2]]
                    }
                })
                .collect(),
        ),
        Mode::TriangleFan => Some(
            (1..indices.len().saturating_sub(1))
                .flat_map(|i| [indices[i], indices[i + 1], indices[0]])
                .collect(),
        ),
        _ => None,
    }
}

/// Imports every mesh primitive of the scene's nodes.
pub(super) fn import(
    root: &Root,
    reader: &Reader,
    graph: &SceneGraph,
    warnings: &mut Vec<String>,
) -> Result<Vec<SkinnedMesh>, String> {
    let skins = skins(root, reader, graph, warnings)?;
    let mut out = Vec::new();
    for (n, node) in root.nodes.iter().enumerate() {
        let (Some(mesh_index), Some(bone)) = (node.mesh, graph.bone_of_node[n]) else {
            continue;
        };
        let m = mesh_index.value();
        let mesh = root.meshes.get(m).ok_or_else(|| {
            format!(
                "node {n}: mesh {m} does not exist (the file has {})",
                root.meshes.len()
            )
        })?;
        let name = mesh
            .name
            .as_deref()
            .filter(|s| !s.is_empty())
            .map_or_else(|| format!("mesh{m}"), str::to_string);
        let skin = match node.skin {
            None => None,
            Some(s) => match skins.get(s.value()) {
                None => {
                    return Err(format!(
                        "node {n}: skin {} does not exist (the file has {})",
                        s.value(),
                        skins.len()
                    ));
                }
                Some(None) => continue,
                Some(Some(skin)) => Some((s.value(), skin)),
            },
        };
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let place = format!("mesh {m} ('{name}') primitive {p}");
            match import_primitive(reader, primitive, &name, p, bone, skin, &place, warnings) {
                Ok(Some(mesh)) => out.push(mesh),
                Ok(None) => {}
                Err(ReadError::Unsupported(e)) => {
                    warnings.push(format!("{place}: {e}; primitive skipped"))
                }
                Err(ReadError::Broken(e)) => return Err(format!("{place}: {e}")),
            }
        }
    }
    Ok(out)
}

#[allow(clippy::too_many_arguments)]
fn import_primitive(
    reader: &Reader,
    primitive: &gltf::json::mesh::Primitive,
    name: &str,
    index: usize,
    bone: usize,
    skin: Option<(usize, &Skin)>,
    place: &str,
    warnings: &mut Vec<String>,
) -> Result<Option<SkinnedMesh>, ReadError> {
    let unsupported = |m: &str| Err(ReadError::Unsupported(m.to_string()));
    if primitive
        .extensions
        .as_ref()
        .is_some_and(|e| e.others.contains_key("KHR_draco_mesh_compression"))
    {
        return unsupported("KHR_draco_mesh_compression is not supported");
    }
    let mode = match primitive.mode {
        Checked::Valid(m @ (Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)) => m,
        Checked::Valid(m) => {
            return unsupported(&format!("mode {m:?} is not supported (only triangles)"));
        }
        Checked::Invalid => return unsupported("unknown primitive mode"),
    };
    if primitive.targets.as_ref().is_some_and(|t| !t.is_empty()) {
        warnings.push(format!(
            "{place}: morph targets are not supported; the base shape is used"
        ));
    }
    let attribute = |s: Semantic| {
        primitive
            .attributes
            .get(&Checked::Valid(s))
            .map(|a| a.value())
    };
    let Some(position_accessor) = attribute(Semantic::Positions) else {
        return unsupported("no POSITION attribute");
    };
    let positions = vec3s(&reader.read_as(position_accessor, "POSITION", &[Type::Vec3], ANY)?);
    let vertex_count = positions.len();
    let count_check = |what: &str, accessor: usize, count: usize| {
        if count == vertex_count {
            Ok(())
        } else {
            Err(ReadError::Broken(format!(
                "accessor {accessor}: {what} has {count} elements but POSITION has {vertex_count}"
            )))
        }
    };
    let normals = match attribute(Semantic::Normals) {
        Some(a) => {
            let v = reader.read_as(a, "NORMAL", &[Type::Vec3], ANY)?;
            count_check("NORMAL", a, v.count)?;
            Some(vec3s(&v))
        }
        None => None,
    };
    let indices = match primitive.indices {
        Some(a) => {
            let a = a.value();
            let v = reader.read_as(a, "indices", &[Type::Scalar], INDEX_TYPES)?;
            if let Some((k, &i)) = v
                .data
                .iter()
                .enumerate()
                .find(|(_, i)| **i as usize >= vertex_count)
            {
                return Err(ReadError::Broken(format!(
                    "accessor {a}: index {k} is {i}, but there are only {vertex_count} vertices"
                )));
            }
            v.data.iter().map(|&i| i as u32).collect()
        }
        None => (0..vertex_count as u32).collect(),
    };
    let Some(mut indices) = triangles(mode, indices) else {
        return unsupported("not triangles");
    };
    if indices.len() % 3 != 0 {
        warnings.push(format!(
            "{place}: {} indices are not whole triangles; the last {} dropped",
            indices.len(),
            indices.len() % 3
        ));
        indices.truncate(indices.len() / 3 * 3);
    }
    let geometry = Geometry {
        positions,
        normals,
        indices,
    };
    let built = match skin {
        None => SkinnedMesh::rigid(name, index, bone, geometry),
        Some((s, skin)) => {
            let Some(influences) = influences(
                reader,
                primitive,
                vertex_count,
                s,
                skin.bones.len(),
                place,
                warnings,
            )?
            else {
                warnings.push(format!("{place}: the node has skin {s} but the primitive has no JOINTS_0/WEIGHTS_0; it follows its node rigidly"));
                return SkinnedMesh::rigid(name, index, bone, geometry)
                    .map(Some)
                    .map_err(|e| ReadError::Broken(e.to_string()));
            };
            SkinnedMesh::skinned(name, index, bone, geometry, skin.clone(), influences)
        }
    };
    built
        .map(Some)
        .map_err(|e| ReadError::Broken(e.to_string()))
}

/// Reads every `JOINTS_n`/`WEIGHTS_n` pair; `None` when there is none.
fn influences(
    reader: &Reader,
    primitive: &gltf::json::mesh::Primitive,
    vertex_count: usize,
    skin: usize,
    joints: usize,
    place: &str,
    warnings: &mut Vec<String>,
) -> Result<Option<Influences>, ReadError> {
    let mut lists: Vec<Vec<(u16, f32)>> = vec![Vec::with_capacity(4); vertex_count];
    let mut sets = 0;
    for set in 0u32.. {
        let joint_accessor = primitive
            .attributes
            .get(&Checked::Valid(Semantic::Joints(set)))
            .map(|a| a.value());
        let weight_accessor = primitive
            .attributes
            .get(&Checked::Valid(Semantic::Weights(set)))
            .map(|a| a.value());
        let (Some(ja), Some(wa)) = (joint_accessor, weight_accessor) else {
            if joint_accessor.is_some() != weight_accessor.is_some() {
                warnings.push(format!(
                    "{place}: JOINTS_{set} and WEIGHTS_{set} do not come in a pair; ignored"
                ));
            }
            break;
        };
        let j = reader.read_as(ja, &format!("JOINTS_{set}"), &[Type::Vec4], JOINT_TYPES)?;
        let w = reader.read_as(wa, &format!("WEIGHTS_{set}"), &[Type::Vec4], WEIGHT_TYPES)?;
        if w.component_type != ComponentType::F32 && !w.normalized {
            return Err(ReadError::Broken(format!(
                "accessor {wa}: WEIGHTS_{set} of integer type must be normalized"
            )));
        }
        for (what, a, count) in [("JOINTS", ja, j.count), ("WEIGHTS", wa, w.count)] {
            if count != vertex_count {
                return Err(ReadError::Broken(format!(
                    "accessor {a}: {what}_{set} has {count} elements but POSITION has {vertex_count}"
                )));
            }
        }
        for (v, list) in lists.iter_mut().enumerate() {
            for (&joint, &weight) in j.element(v).iter().zip(w.element(v)) {
                if weight == 0.0 {
                    continue;
                }
                if joint as usize >= joints {
                    return Err(ReadError::Broken(format!(
                        "accessor {ja}: JOINTS_{set} of vertex {v} is {joint}, but skin {skin} has {joints} joints"
                    )));
                }
                list.push((joint as u16, weight as f32));
            }
        }
        sets += 1;
    }
    if sets == 0 {
        return Ok(None);
    }
    let (influences, repairs) = Influences::from_lists(&lists, 4 * sets);
    if repairs.unweighted > 0 {
        warnings.push(format!(
            "{place}: {} vertices have no joint weight; bound to joint 0 of skin {skin}",
            repairs.unweighted
        ));
    }
    Ok(Some(influences))
}
