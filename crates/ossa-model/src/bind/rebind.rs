//! Rebinding a whole [`SkinnedMesh`]: its geometry where it stands now (skinned by its current
//! skin at a given pose, in world space) becomes the bind-pose geometry of a new skin over the
//! target bones, with `bone_from_mesh` = the inverse of each bone's `world_from_bone` at the bind
//! pose, so [`crate::skinning`] poses the result like any imported skin.

use glam::Affine3A;

use super::{BindError, BindJob, BindOptions, BoneSegment};
use crate::document::Document;
use crate::mesh::{Geometry, Skin, SkinnedMesh};
use crate::skeleton::Skeleton;
use crate::skinning::{Skinner, SkinningMethod};

/// What to bind to: a skeleton at its bind pose and the bones that may take weight.
#[derive(Copy, Clone, Debug)]
pub struct BindTarget<'a> {
    /// The skeleton.
    pub skeleton: &'a Skeleton,
    /// `world_from_bone` of every bone at the bind pose (from FK).
    pub world_from_bone: &'a [Affine3A],
    /// The bones that may take weight (the new skin's joints, in this order).
    pub bones: &'a [usize],
}

/// A mesh bound anew.
#[derive(Clone, Debug, PartialEq)]
pub struct Rebound {
    /// The mesh, skinned to the target's bones (bind-pose geometry in world space).
    pub mesh: SkinnedMesh,
    /// Vertices no bone reached (bound to their nearest bone), see [`super::BindOutput`].
    pub unbound: Vec<usize>,
}

/// The bones that deform the document's meshes now (the joints of their skins, sorted), or every
/// bone when no mesh is skinned: the bones a rebind gives weight to. Bones that only place a mesh
/// or group others (a glTF mesh node, an armature root) stay out when the file says which deform.
pub fn deform_bones(doc: &Document) -> Vec<usize> {
    let mut bones: Vec<usize> = doc
        .meshes
        .iter()
        .filter(|m| m.is_skinned())
        .flat_map(|m| m.skin().bones.iter().copied())
        .filter(|&b| b < doc.skeleton.len())
        .collect();
    bones.sort_unstable();
    bones.dedup();
    if bones.is_empty() {
        bones = (0..doc.skeleton.len()).collect();
    }
    bones
}

/// Binds `mesh` to `target`: the mesh as its current skin places it for `source_world_from_bone`
/// (its own skeleton's transforms) is the new bind-pose geometry. Normals are carried along
/// (recomputed when the mesh had computed ones).
pub fn rebind(
    mesh: &SkinnedMesh,
    source_world_from_bone: &[Affine3A],
    target: &BindTarget,
    options: BindOptions,
) -> Result<Rebound, BindError> {
    let bones = target.skeleton.len().min(target.world_from_bone.len());
    if let Some(&bone) = target.bones.iter().find(|&&b| b >= bones) {
        return Err(BindError::UnknownBone { bone, bones });
    }
    let mut skinner = Skinner::new();
    skinner
        .update(mesh, source_world_from_bone, SkinningMethod::Lbs)
        .map_err(|_| BindError::UnknownBone {
            bone: mesh.max_bone(),
            bones: source_world_from_bone.len(),
        })?;
    let segments = BoneSegment::of_bones(target.skeleton, target.world_from_bone, target.bones);
    let output = BindJob {
        positions: &skinner.positions,
        indices: mesh.indices(),
        segments: &segments,
        options,
    }
    .run()?;
    let skin = Skin {
        bones: target.bones.to_vec(),
        bone_from_mesh: target
            .bones
            .iter()
            .map(|&b| target.world_from_bone[b].inverse())
            .collect(),
    };
    let geometry = Geometry {
        positions: std::mem::take(&mut skinner.positions),
        normals: (!mesh.computed_normals()).then(|| std::mem::take(&mut skinner.normals)),
        indices: mesh.indices().to_vec(),
    };
    let node = if mesh.node < target.skeleton.len() {
        mesh.node
    } else {
        0
    };
    let mut bound = SkinnedMesh::skinned(
        &mesh.name,
        mesh.primitive,
        node,
        geometry,
        skin,
        output.influences,
    )?;
    bound.method = mesh.method;
    Ok(Rebound {
        mesh: bound,
        unbound: output.unbound,
    })
}
