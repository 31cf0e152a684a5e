//! A skinned triangle mesh: bind-pose geometry in mesh space, the skin joints (bone per joint,
//! `bone_from_mesh` = inverse bind matrix per joint) and per-vertex influences packed for
//! skinning (a fixed number of `(joint, weight)` slots per vertex, heaviest first, weights summing
//! to 1). An unskinned mesh that follows one bone is a mesh with one joint, an identity
//! `bone_from_mesh` and weight 1 everywhere, so every mesh goes through the same skinning code.

use glam::{Affine3A, Vec3};

use super::skinning::SkinningMethod;

/// Why mesh data cannot make a [`SkinnedMesh`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// A position or normal is NaN or infinite.
    #[error("{what} of vertex {vertex} is not finite")]
    NotFinite {
        /// `position` or `normal`.
        what: &'static str,
        /// The vertex.
        vertex: usize,
    },
    /// The normal array does not have one entry per vertex.
    #[error("{normals} normals for {vertices} vertices")]
    NormalCount {
        /// Normals given.
        normals: usize,
        /// Vertices.
        vertices: usize,
    },
    /// The index list is not a whole number of triangles.
    #[error("{0} indices do not make whole triangles")]
    PartialTriangle(usize),
    /// A triangle refers to a vertex that does not exist.
    #[error("index {position} is {index}, but there are only {vertices} vertices")]
    IndexOutOfRange {
        /// Position in the index list.
        position: usize,
        /// The bad index.
        index: u32,
        /// Vertex count.
        vertices: usize,
    },
    /// An influence names a joint the skin does not have.
    #[error("vertex {vertex}: joint {joint} out of range (the skin has {joints} joints)")]
    JointOutOfRange {
        /// The vertex.
        vertex: usize,
        /// The bad joint slot.
        joint: usize,
        /// Number of skin joints.
        joints: usize,
    },
    /// Influence arrays have the wrong length.
    #[error("{found} influence entries for {vertices} vertices")]
    InfluenceCount {
        /// Entries given.
        found: usize,
        /// Vertices.
        vertices: usize,
    },
    /// The skin has no joints, or joints and inverse bind matrices differ in number.
    #[error(
        "a skin needs at least one joint and one bone_from_mesh per joint ({joints} joints, {matrices} matrices)"
    )]
    BadSkin {
        /// Joints given.
        joints: usize,
        /// Inverse bind matrices given.
        matrices: usize,
    },
    /// An inverse bind matrix is NaN or infinite.
    #[error("bone_from_mesh of joint {0} is not finite")]
    MatrixNotFinite(usize),
    /// More than 65536 joints (joint slots are stored as u16).
    #[error("{0} joints is more than the 65536 a skin may have")]
    TooManyJoints(usize),
}

/// The joints of a skin: which bone each joint is and its `bone_from_mesh` (inverse bind matrix).
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    /// Bone index (into the skeleton) of each joint.
    pub bones: Vec<usize>,
    /// `bone_from_mesh` of each joint: takes bind-pose mesh coordinates into the bone's frame.
    pub bone_from_mesh: Vec<Affine3A>,
}

impl Skin {
    /// A one-joint skin that makes a mesh follow `bone` rigidly (mesh space = bone space).
    pub fn rigid(bone: usize) -> Skin {
        Skin {
            bones: vec![bone],
            bone_from_mesh: vec![Affine3A::IDENTITY],
        }
    }
}

/// Per-vertex influences: `per_vertex` slots per vertex, heaviest first, weights summing to 1.
/// Unused slots repeat the vertex's first joint with weight 0.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Influences {
    per_vertex: usize,
    joints: Vec<u16>,
    weights: Vec<f32>,
}

/// What [`Influences::from_lists`] had to repair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct InfluenceRepairs {
    /// Vertices whose weights did not sum to 1 (within 1e-3) and were rescaled.
    pub renormalized: usize,
    /// Vertices with no positive weight, bound fully to joint 0.
    pub unweighted: usize,
    /// Vertices with more than `max` influences whose lightest ones were dropped.
    pub truncated: usize,
}

impl Influences {
    /// Every vertex fully bound to joint 0 (the influences of a rigid mesh).
    pub fn rigid(vertex_count: usize) -> Influences {
        Influences {
            per_vertex: 1,
            joints: vec![0; vertex_count],
            weights: vec![1.0; vertex_count],
        }
    }

    /// Packs per-vertex `(joint, weight)` lists: duplicate joints are merged, non-positive and
    /// non-finite weights dropped, at most `max` (≥ 1) heaviest kept, weights renormalized to
    /// sum 1; a vertex left without weight is bound to joint 0. The slot count is the largest
    /// influence count that remains.
    pub fn from_lists<L: AsRef<[(u16, f32)]>>(
        lists: &[L],
        max: usize,
    ) -> (Influences, InfluenceRepairs) {
        let max = max.max(1);
        let mut repairs = InfluenceRepairs::default();
        let mut cleaned: Vec<Vec<(u16, f32)>> = Vec::with_capacity(lists.len());
        for list in lists {
            let mut v: Vec<(u16, f32)> = Vec::with_capacity(list.as_ref().len());
            for &(joint, weight) in list.as_ref() {
                if !(weight.is_finite() && weight > 0.0) {
                    continue;
                }
                match v.iter_mut().find(|(j, _)| *j == joint) {
                    Some(slot) => slot.1 += weight,
                    None => v.push((joint, weight)),
                }
            }
            // Heaviest first; ties by joint so the order is deterministic.
            v.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            if v.len() > max {
                v.truncate(max);
                repairs.truncated += 1;
            }
            let sum: f32 = v.iter().map(|(_, w)| w).sum();
            if v.is_empty() {
                repairs.unweighted += 1;
                v.push((0, 1.0));
            } else if (sum - 1.0).abs() > 1e-3 {
                repairs.renormalized += 1;
            }
            let sum: f32 = v.iter().map(|(_, w)| w).sum();
            for slot in &mut v {
                slot.1 /= sum;
            }
            cleaned.push(v);
        }
        let per_vertex = cleaned.iter().map(Vec::len).max().unwrap_or(1).max(1);
        let mut joints = Vec::with_capacity(cleaned.len() * per_vertex);
        let mut weights = Vec::with_capacity(cleaned.len() * per_vertex);
        for v in &cleaned {
            let first = v[0].0;
            for k in 0..per_vertex {
                let (j, w) = v.get(k).copied().unwrap_or((first, 0.0));
                joints.push(j);
                weights.push(w);
            }
        }
        (
            Influences {
                per_vertex,
                joints,
                weights,
            },
            repairs,
        )
    }

    /// Number of `(joint, weight)` slots per vertex.
    pub fn per_vertex(&self) -> usize {
        self.per_vertex
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.joints.len().checked_div(self.per_vertex).unwrap_or(0)
    }

    /// Joint slots, `per_vertex` per vertex.
    pub fn joints(&self) -> &[u16] {
        &self.joints
    }

    /// Weights, `per_vertex` per vertex, heaviest first, summing to 1 per vertex.
    pub fn weights(&self) -> &[f32] {
        &self.weights
    }

    /// The influences of `vertex` as `(joint, weight)` pairs (zero-weight padding included).
    pub fn of_vertex(&self, vertex: usize) -> impl Iterator<Item = (u16, f32)> + '_ {
        let r = vertex * self.per_vertex..(vertex + 1) * self.per_vertex;
        self.joints[r.clone()]
            .iter()
            .copied()
            .zip(self.weights[r].iter().copied())
    }
}

/// Bind-pose geometry: positions and normals in mesh space, triangles as index triples.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Geometry {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, or `None` to compute them from the triangles.
    pub normals: Option<Vec<Vec3>>,
    /// Triangle list (three indices per triangle).
    pub indices: Vec<u32>,
}

/// A mesh bound to a skeleton, ready for skinning.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinnedMesh {
    /// Display name (the glTF mesh name, or `body` for built-in bodies).
    pub name: String,
    /// Index of the primitive within its source mesh.
    pub primitive: usize,
    /// The bone of the node that carries the mesh (placement of an unskinned mesh).
    pub node: usize,
    /// The skinning method the editor shows this mesh with.
    pub method: SkinningMethod,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<u32>,
    computed_normals: bool,
    skinned: bool,
    skin: Skin,
    influences: Influences,
}

impl SkinnedMesh {
    /// A mesh deformed by `skin` with `influences` (validated: finite geometry, indices and joint
    /// slots in range, one influence set per vertex). Normals are computed when absent.
    pub fn skinned(
        name: &str,
        primitive: usize,
        node: usize,
        geometry: Geometry,
        skin: Skin,
        influences: Influences,
    ) -> Result<SkinnedMesh, MeshError> {
        Self::build(name, primitive, node, geometry, skin, influences, true)
    }

    /// A mesh that follows bone `node` rigidly (its vertices are in that bone's frame).
    pub fn rigid(
        name: &str,
        primitive: usize,
        node: usize,
        geometry: Geometry,
    ) -> Result<SkinnedMesh, MeshError> {
        let influences = Influences::rigid(geometry.positions.len());
        Self::build(
            name,
            primitive,
            node,
            geometry,
            Skin::rigid(node),
            influences,
            false,
        )
    }

    fn build(
        name: &str,
        primitive: usize,
        node: usize,
        geometry: Geometry,
        skin: Skin,
        influences: Influences,
        skinned: bool,
    ) -> Result<SkinnedMesh, MeshError> {
        let Geometry {
            positions,
            normals,
            indices,
        } = geometry;
        check_triangles(&positions, &indices)?;
        check_skin(&skin, &influences, positions.len())?;
        let computed_normals = normals.is_none();
        let normals = match normals {
            Some(given) => unit_normals(given, positions.len())?,
            None => area_weighted_normals(&positions, &indices),
        };
        Ok(SkinnedMesh {
            name: name.to_string(),
            primitive,
            node,
            method: SkinningMethod::default(),
            positions,
            normals,
            indices,
            computed_normals,
            skinned,
            skin,
            influences,
        })
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Bind-pose positions in mesh space.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Bind-pose unit normals in mesh space (zero for a vertex on no triangle).
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Triangle list, three vertex indices per triangle.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Whether the normals were computed from the triangles (the file had none): a renderer
    /// may shade such a mesh flat.
    pub fn computed_normals(&self) -> bool {
        self.computed_normals
    }

    /// Whether the mesh is deformed by a skin (false: it follows its node rigidly).
    pub fn is_skinned(&self) -> bool {
        self.skinned
    }

    /// The skin joints (for an unskinned mesh, the one joint that is its node).
    pub fn skin(&self) -> &Skin {
        &self.skin
    }

    /// The per-vertex influences.
    pub fn influences(&self) -> &Influences {
        &self.influences
    }

    /// The largest bone index the mesh uses (`world_from_bone` must be longer than this).
    pub fn max_bone(&self) -> usize {
        self.skin.bones.iter().copied().max().unwrap_or(0)
    }

    /// The weight with which `bone` moves `vertex` (0 when it does not).
    pub fn weight_of_bone(&self, vertex: usize, bone: usize) -> f32 {
        self.influences
            .of_vertex(vertex)
            .filter(|(j, _)| self.skin.bones[usize::from(*j)] == bone)
            .map(|(_, w)| w)
            .sum()
    }

    /// Writes the weight of `bone` for every vertex into `out` (one entry per vertex; a weight
    /// view colours vertices by it).
    pub fn bone_weights(&self, bone: usize, out: &mut [f32]) {
        let k = self.influences.per_vertex;
        for (v, w) in out.iter_mut().enumerate().take(self.positions.len()) {
            let slots = v * k..(v + 1) * k;
            *w = self.influences.joints[slots.clone()]
                .iter()
                .zip(&self.influences.weights[slots])
                .filter(|(j, _)| self.skin.bones[usize::from(**j)] == bone)
                .map(|(_, w)| *w)
                .sum();
        }
    }

    /// An estimate of the heap memory the mesh holds (for the undo history's budget): the
    /// vertex, index, skin and influence buffers and the name.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.name.len()
            + (self.positions.len() + self.normals.len()) * size_of::<Vec3>()
            + self.indices.len() * size_of::<u32>()
            + self.skin.bones.len() * size_of::<usize>()
            + self.skin.bone_from_mesh.len() * size_of::<Affine3A>()
            + self.influences.joints.len() * size_of::<u16>()
            + self.influences.weights.len() * size_of::<f32>()
    }
}

/// Checks that the positions are finite and the indices make whole triangles of existing vertices.
fn check_triangles(positions: &[Vec3], indices: &[u32]) -> Result<(), MeshError> {
    let n = positions.len();
    if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
        return Err(MeshError::NotFinite {
            what: "position",
            vertex,
        });
    }
    if !indices.len().is_multiple_of(3) {
        return Err(MeshError::PartialTriangle(indices.len()));
    }
    if let Some((position, &index)) = indices.iter().enumerate().find(|(_, i)| **i as usize >= n) {
        return Err(MeshError::IndexOutOfRange {
            position,
            index,
            vertices: n,
        });
    }
    Ok(())
}

/// Checks the skin (one finite `bone_from_mesh` per joint, at most 65536 joints) and that the
/// influences cover `vertices` vertices with joint slots of the skin.
fn check_skin(skin: &Skin, influences: &Influences, vertices: usize) -> Result<(), MeshError> {
    if skin.bones.is_empty() || skin.bones.len() != skin.bone_from_mesh.len() {
        return Err(MeshError::BadSkin {
            joints: skin.bones.len(),
            matrices: skin.bone_from_mesh.len(),
        });
    }
    if skin.bones.len() > usize::from(u16::MAX) + 1 {
        return Err(MeshError::TooManyJoints(skin.bones.len()));
    }
    if let Some(j) = skin.bone_from_mesh.iter().position(|m| !m.is_finite()) {
        return Err(MeshError::MatrixNotFinite(j));
    }
    if influences.vertex_count() != vertices
        || influences.joints.len() != vertices * influences.per_vertex
    {
        return Err(MeshError::InfluenceCount {
            found: influences.vertex_count(),
            vertices,
        });
    }
    let joints = skin.bones.len();
    if let Some(i) = influences
        .joints
        .iter()
        .position(|&j| usize::from(j) >= joints)
    {
        return Err(MeshError::JointOutOfRange {
            vertex: i / influences.per_vertex,
            joint: usize::from(influences.joints[i]),
            joints,
        });
    }
    Ok(())
}

/// The given normals, one per vertex and finite, scaled to unit length.
fn unit_normals(given: Vec<Vec3>, vertices: usize) -> Result<Vec<Vec3>, MeshError> {
    if given.len() != vertices {
        return Err(MeshError::NormalCount {
            normals: given.len(),
            vertices,
        });
    }
    if let Some(vertex) = given.iter().position(|v| !v.is_finite()) {
        return Err(MeshError::NotFinite {
            what: "normal",
            vertex,
        });
    }
    Ok(given.into_iter().map(Vec3::normalize_or_zero).collect())
}

/// Vertex normals as the area-weighted sum of the normals of the triangles around each vertex.
/// A vertex used by one triangle only (unwelded geometry such as Fox.glb) gets exactly that
/// triangle's flat normal, which is what glTF asks for when NORMAL is absent; shared vertices get
/// the smooth average. Vertices on no (non-degenerate) triangle get zero.
pub fn area_weighted_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut sum = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        let (Some(pa), Some(pb), Some(pc)) = (positions.get(a), positions.get(b), positions.get(c))
        else {
            continue;
        };
        // |cross| is twice the area, so summing cross products weights by area.
        let face = (*pb - *pa).cross(*pc - *pa);
        sum[a] += face;
        sum[b] += face;
        sum[c] += face;
    }
    sum.into_iter().map(Vec3::normalize_or_zero).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn influences_are_merged_sorted_and_normalized() {
        let lists = vec![
            vec![(2u16, 0.2f32), (1, 0.6), (2, 0.2)],
            vec![],
            vec![(3, 0.5), (4, f32::NAN), (5, -1.0)],
        ];
        let (inf, repairs) = Influences::from_lists(&lists, 4);
        assert_eq!(inf.per_vertex(), 2);
        assert_eq!(
            inf.of_vertex(0).collect::<Vec<_>>(),
            vec![(1, 0.6), (2, 0.4)]
        );
        assert_eq!(
            inf.of_vertex(1).collect::<Vec<_>>(),
            vec![(0, 1.0), (0, 0.0)]
        );
        assert_eq!(
            inf.of_vertex(2).collect::<Vec<_>>(),
            vec![(3, 1.0), (3, 0.0)]
        );
        assert_eq!(
            repairs,
            InfluenceRepairs {
                renormalized: 1,
                unweighted: 1,
                truncated: 0
            }
        );
        let (inf, repairs) =
            Influences::from_lists(&[vec![(0u16, 0.1f32), (1, 0.2), (2, 0.3), (3, 0.4)]], 2);
        let got: Vec<(u16, f32)> = inf.of_vertex(0).collect();
        assert_eq!((got[0].0, got[1].0), (3, 2));
        assert!(
            (got[0].1 - 0.4 / 0.7).abs() < 1e-6 && (got[1].1 - 0.3 / 0.7).abs() < 1e-6,
            "{got:?}"
        );
        assert_eq!(repairs.truncated, 1);
    }

    #[test]
    fn flat_and_smooth_normals() {
        // Two unwelded triangles: each vertex gets its own face normal.
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO, Vec3::Z, Vec3::X];
        let n = area_weighted_normals(&p, &[0, 1, 2, 3, 4, 5]);
        assert_eq!(n[0], Vec3::Z);
        assert_eq!(n[3], Vec3::Y);
        // Welded: the shared edge's vertices average the two faces (areas equal).
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let n = area_weighted_normals(&p, &[0, 1, 2, 0, 3, 1]);
        assert!((n[0] - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6);
        assert_eq!(n[2], Vec3::Z);
    }

    #[test]
    fn validation_and_weight_queries() {
        let g = Geometry {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: None,
            indices: vec![0, 1, 3],
        };
        assert!(matches!(
            SkinnedMesh::rigid("m", 0, 0, g),
            Err(MeshError::IndexOutOfRange { position: 2, .. })
        ));
        let g = Geometry {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: None,
            indices: vec![0, 1, 2],
        };
        let skin = Skin {
            bones: vec![4, 7],
            bone_from_mesh: vec![Affine3A::IDENTITY; 2],
        };
        let (inf, _) = Influences::from_lists(
            &[
                vec![(0u16, 1.0f32)],
                vec![(0, 0.25), (1, 0.75)],
                vec![(1, 1.0)],
            ],
            4,
        );
        let mesh = SkinnedMesh::skinned("m", 0, 0, g.clone(), skin.clone(), inf).unwrap();
        assert_eq!(mesh.weight_of_bone(1, 7), 0.75);
        assert_eq!(mesh.weight_of_bone(1, 4), 0.25);
        assert_eq!(mesh.weight_of_bone(0, 7), 0.0);
        let mut out = [9.0; 3];
        mesh.bone_weights(7, &mut out);
        assert_eq!(out, [0.0, 0.75, 1.0]);
        assert_eq!(mesh.max_bone(), 7);
        let (bad, _) = Influences::from_lists(&[vec![(2u16, 1.0f32)], vec![], vec![]], 4);
        assert!(matches!(
            SkinnedMesh::skinned("m", 0, 0, g, skin, bad),
            Err(MeshError::JointOutOfRange {
                vertex: 0,
                joint: 2,
                joints: 2
            })
        ));
    }
}
