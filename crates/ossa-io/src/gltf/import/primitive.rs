//! One mesh primitive → a [`SkinnedMesh`]. Every `JOINTS_n`/`WEIGHTS_n` set is read (more than
//! four influences), weights may be float or normalized u8/u16 and are renormalized; strips and
//! fans become triangle lists; points and lines are unsupported, as are Draco-compressed
//! primitives; morph targets are ignored with a warning.

use glam::Vec3;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::mesh::{Mode, Primitive, Semantic};
use gltf::json::validation::Checked;

use super::accessor::{Reader, Values};
use super::error::ImportError;
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};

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

/// A primitive to import and where its mesh goes.
pub(super) struct PrimitiveJob<'a> {
    /// The primitive.
    pub primitive: &'a Primitive,
    /// The name of its glTF mesh (the name of the mesh made).
    pub name: &'a str,
    /// Its index in its glTF mesh.
    pub index: usize,
    /// The bone of the node that holds the mesh.
    pub bone: usize,
    /// The node's skin: its index and the skin itself.
    pub skin: Option<(usize, &'a Skin)>,
    /// `mesh M ('NAME') primitive P`, where warnings and errors say they are.
    pub place: String,
}

fn vec3s(v: &Values) -> Vec<Vec3> {
    (0..v.count)
        .map(|i| {
            let e = v.element(i);
            Vec3::new(e[0] as f32, e[1] as f32, e[2] as f32)
        })
        .collect()
}

fn unsupported<T>(m: &str) -> Result<T, ImportError> {
    Err(ImportError::Unsupported(m.to_string()))
}

impl PrimitiveJob<'_> {
    /// The mesh of the primitive, skinned when the node has a skin and the primitive weights.
    /// Errors do not name the place yet; warnings do.
    pub fn run(
        &self,
        reader: &Reader,
        warnings: &mut Vec<String>,
    ) -> Result<SkinnedMesh, ImportError> {
        let mode = self.mode()?;
        if self
            .primitive
            .targets
            .as_ref()
            .is_some_and(|t| !t.is_empty())
        {
            warnings.push(format!(
                "{}: morph targets are not supported; the base shape is used",
                self.place
            ));
        }
        let geometry = self.geometry(reader, mode, warnings)?;
        let (name, index, bone) = (self.name, self.index, self.bone);
        let built = match self.skin {
            None => SkinnedMesh::rigid(name, index, bone, geometry),
            Some((s, skin)) => match self.influences(reader, geometry.positions.len(), warnings)? {
                Some(influences) => {
                    SkinnedMesh::skinned(name, index, bone, geometry, skin.clone(), influences)
                }
                None => {
                    warnings.push(format!("{}: the node has skin {s} but the primitive has no JOINTS_0/WEIGHTS_0; it follows its node rigidly", self.place));
                    SkinnedMesh::rigid(name, index, bone, geometry)
                }
            },
        };
        built.map_err(|e| ImportError::broken(e.to_string()))
    }

    /// The primitive's mode, if it is made of triangles and not compressed.
    fn mode(&self) -> Result<Mode, ImportError> {
        if self
            .primitive
            .extensions
            .as_ref()
            .is_some_and(|e| e.others.contains_key("KHR_draco_mesh_compression"))
        {
            return unsupported("KHR_draco_mesh_compression is not supported");
        }
        match self.primitive.mode {
            Checked::Valid(m @ (Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)) => {
                Ok(m)
            }
            Checked::Valid(m) => {
                unsupported(&format!("mode {m:?} is not supported (only triangles)"))
            }
            Checked::Invalid => unsupported("unknown primitive mode"),
        }
    }

    /// The accessor of attribute `semantic`, if the primitive has it.
    fn attribute(&self, semantic: Semantic) -> Option<usize> {
        self.primitive
            .attributes
            .get(&Checked::Valid(semantic))
            .map(|a| a.value())
    }

    /// Positions, normals and the triangle list (whole triangles only).
    fn geometry(
        &self,
        reader: &Reader,
        mode: Mode,
        warnings: &mut Vec<String>,
    ) -> Result<Geometry, ImportError> {
        let Some(position_accessor) = self.attribute(Semantic::Positions) else {
            return unsupported("no POSITION attribute");
        };
        let positions =
            vec3s(&reader.read_as(position_accessor, "POSITION", &[Type::Vec3], ANY)?);
        let vertex_count = positions.len();
        let normals = match self.attribute(Semantic::Normals) {
            Some(a) => {
                let v = reader.read_as(a, "NORMAL", &[Type::Vec3], ANY)?;
                if v.count != vertex_count {
                    return Err(ImportError::broken(format!(
                        "accessor {a}: NORMAL has {} elements but POSITION has {vertex_count}",
                        v.count
                    )));
                }
                Some(vec3s(&v))
            }
            None => None,
        };
        let Some(mut indices) = triangles(mode, self.indices(reader, vertex_count)?) else {
            return unsupported("not triangles");
        };
        if indices.len() % 3 != 0 {
            warnings.push(format!(
                "{}: {} indices are not whole triangles; the last {} dropped",
                self.place,
                indices.len(),
                indices.len() % 3
            ));
            indices.truncate(indices.len() / 3 * 3);
        }
        Ok(Geometry {
            positions,
            normals,
            indices,
        })
    }

    /// The index list (every vertex in order when the primitive has none), each checked
    /// against `vertex_count`.
    fn indices(&self, reader: &Reader, vertex_count: usize) -> Result<Vec<u32>, ImportError> {
        let Some(a) = self.primitive.indices else {
            return Ok((0..vertex_count as u32).collect());
        };
        let a = a.value();
        let v = reader.read_as(a, "indices", &[Type::Scalar], INDEX_TYPES)?;
        if let Some((k, &i)) = v
            .data
            .iter()
            .enumerate()
            .find(|(_, i)| **i as usize >= vertex_count)
        {
            return Err(ImportError::broken(format!(
                "accessor {a}: index {k} is {i}, but there are only {vertex_count} vertices"
            )));
        }
        Ok(v.data.iter().map(|&i| i as u32).collect())
    }

    /// Reads every `JOINTS_n`/`WEIGHTS_n` pair against the node's skin; `None` when there is
    /// none (or no skin).
    fn influences(
        &self,
        reader: &Reader,
        vertex_count: usize,
        warnings: &mut Vec<String>,
    ) -> Result<Option<Influences>, ImportError> {
        let Some((skin, Skin { bones, .. })) = self.skin else {
            return Ok(None);
        };
        let joints = bones.len();
        let mut lists: Vec<Vec<(u16, f32)>> = vec![Vec::with_capacity(4); vertex_count];
        let mut sets = 0;
        for set in 0u32.. {
            let joint_accessor = self.attribute(Semantic::Joints(set));
            let weight_accessor = self.attribute(Semantic::Weights(set));
            let (Some(ja), Some(wa)) = (joint_accessor, weight_accessor) else {
                if joint_accessor.is_some() != weight_accessor.is_some() {
                    warnings.push(format!(
                        "{}: JOINTS_{set} and WEIGHTS_{set} do not come in a pair; ignored",
                        self.place
                    ));
                }
                break;
            };
            let j = reader.read_as(ja, &format!("JOINTS_{set}"), &[Type::Vec4], JOINT_TYPES)?;
            let w = reader.read_as(wa, &format!("WEIGHTS_{set}"), &[Type::Vec4], WEIGHT_TYPES)?;
            if w.component_type != ComponentType::F32 && !w.normalized {
                return Err(ImportError::broken(format!(
                    "accessor {wa}: WEIGHTS_{set} of integer type must be normalized"
                )));
            }
            for (what, a, count) in [("JOINTS", ja, j.count), ("WEIGHTS", wa, w.count)] {
                if count != vertex_count {
                    return Err(ImportError::broken(format!(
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
                        return Err(ImportError::broken(format!(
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
                "{}: {} vertices have no joint weight; bound to joint 0 of skin {skin}",
                self.place, repairs.unweighted
            ));
        }
        Ok(Some(influences))
    }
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
