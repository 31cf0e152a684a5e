//! A document re-expressed in glTF's space (+Y up, metres), posing exactly as before up to that
//! change of coordinates.
//!
//! With `C = S(u) · R` (the file's unit `u` in metres, `R` the rotation to glTF axes) every
//! world transform becomes `W' = C · W · S(u)⁻¹`: bone frames keep their orientation relative
//! to their parents, lengths are multiplied by `u`, and only the roots turn. So a child's
//! `parent_from_bone` changes only in its translation (× u); a root's also turns by `R`
//! (its pre-rotation absorbs `R`, its translation becomes `u · R · t`). A skinned mesh's
//! vertices become `C · p` with `bone_from_mesh' = S(u) · bone_from_mesh · C⁻¹`, so
//! `W' · bone_from_mesh' · p' = C · (W · bone_from_mesh · p)`; a rigid mesh's vertices (in its
//! bone's frame) are multiplied by `u`. Imported animations follow: translations × u, a root's
//! rotation and translation turned by `R`.

use glam::{Affine3A, DQuat, DVec3, Quat, Vec3, Vec4};

use super::FileSpace;
use crate::animation::imported::{AnimationChannel, ChannelTarget, ImportedAnimation};
use crate::document::Document;
use crate::joint::Joint;
use crate::mesh::{Geometry, SkinnedMesh};
use crate::skeleton::{Bone, Skeleton};

/// Why a document cannot be converted to glTF's space.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpaceError {
    /// The file's axes make a left-handed (or degenerate) frame.
    #[error("the file's axes ({0}) are not a right-handed frame; a mirror cannot be converted")]
    NotRightHanded(String),
    /// The unit is zero, negative or not finite.
    #[error("the file's unit ({0} m) is not a positive length")]
    BadUnit(f64),
    /// The document has an authored clip, whose keys this conversion does not rewrite.
    #[error("the document has a keyframed clip; convert it to glTF space before keying")]
    HasClip,
    /// The converted parts do not make a valid skeleton or mesh again.
    #[error("{0}")]
    Rebuild(String),
}

/// The change of coordinates: rotation `R` and unit scale `u`.
#[derive(Copy, Clone)]
struct Change {
    rotation: DQuat,
    unit: f64,
}

impl Change {
    fn point(self, p: Vec3) -> Vec3 {
        (self.rotation * p.as_dvec3() * self.unit).as_vec3()
    }

    fn length(self, p: Vec3) -> Vec3 {
        (p.as_dvec3() * self.unit).as_vec3()
    }

    /// `C = S(u) · R`.
    fn affine(self) -> Affine3A {
        Affine3A::from_scale_rotation_translation(
            Vec3::splat(self.unit as f32),
            self.rotation.as_quat(),
            Vec3::ZERO,
        )
    }
}

/// `doc` in glTF's space when its [`Document::space`] says it is in another (a copy with
/// `space` cleared); `Ok(None)` when it already is (no space recorded, or glTF's).
pub fn to_gltf_space(doc: &Document) -> Result<Option<Document>, SpaceError> {
    let Some(space) = doc.space.filter(|s| !s.is_gltf()) else {
        return Ok(None);
    };
    if doc.clip.is_some() {
        return Err(SpaceError::HasClip);
    }
    let change = change_of(&space)?;
    let mut out = doc.clone();
    out.space = None;
    out.skeleton = convert_skeleton(&doc.skeleton, change)?;
    out.pose = convert_pose(&doc.skeleton, &doc.pose, change);
    out.meshes = doc
        .meshes
        .iter()
        .map(|m| convert_mesh(m, change))
        .collect::<Result<_, _>>()?;
    out.animations = doc
        .animations
        .iter()
        .map(|a| convert_animation(a, &doc.skeleton, change))
        .collect::<Result<_, _>>()?;
    Ok(Some(out))
}

fn change_of(space: &FileSpace) -> Result<Change, SpaceError> {
    let rotation = space
        .rotation_to_gltf()
        .ok_or_else(|| SpaceError::NotRightHanded(space.describe()))?;
    let unit = space
        .metres_per_unit()
        .ok_or(SpaceError::BadUnit(space.unit_meters))?;
    Ok(Change { rotation, unit })
}

/// A bone's joint coordinates after the change (`root`: the bone has no parent).
fn convert_coords(bone: &Bone, root: bool, change: Change, coords: &mut [f64]) {
    match &bone.joint {
        Joint::Free { .. } => {
            let t = DVec3::new(coords[0], coords[1], coords[2]) * change.unit;
            let t = if root { change.rotation * t } else { t };
            coords[..3].copy_from_slice(&t.to_array());
        }
        Joint::Slider { .. } => coords[0] *= change.unit,
        _ => {}
    }
}

fn convert_skeleton(skeleton: &Skeleton, change: Change) -> Result<Skeleton, SpaceError> {
    let bones = skeleton
        .bones()
        .iter()
        .map(|b| {
            let root = b.parent.is_none();
            let mut bone = b.clone();
            convert_coords(b, root, change, &mut bone.rest);
            bone.tail = change.length(b.tail);
            if root {
                bone.offset = change.point(b.offset);
                bone.pre_rotation = (change.rotation.as_quat() * b.pre_rotation).normalize();
                if let Joint::Slider { axis, .. } = &mut bone.joint {
                    *axis = (change.rotation * DVec3::from(*axis)).to_array();
                }
            } else {
                bone.offset = change.length(b.offset);
            }
            bone
        })
        .collect();
    let effectors: Vec<String> = skeleton
        .effectors()
        .iter()
        .map(|&e| skeleton.bones()[e].name.clone())
        .collect();
    Skeleton::with_effectors(bones, &effectors).map_err(|e| SpaceError::Rebuild(e.to_string()))
}

fn convert_pose(skeleton: &Skeleton, pose: &[f64], change: Change) -> Vec<f64> {
    let mut out = pose.to_vec();
    for (b, bone) in skeleton.bones().iter().enumerate() {
        let dofs = skeleton.layout().bone_dofs(b);
        if let Some(coords) = out.get_mut(dofs) {
            convert_coords(bone, bone.parent.is_none(), change, coords);
        }
    }
    out
}

fn convert_mesh(mesh: &SkinnedMesh, change: Change) -> Result<SkinnedMesh, SpaceError> {
    let normals = (!mesh.computed_normals()).then(|| mesh.normals().to_vec());
    let rebuild =
        |e: crate::mesh::MeshError| SpaceError::Rebuild(format!("mesh '{}': {e}", mesh.name));
    let mut converted = if mesh.is_skinned() {
        let c = change.affine();
        let mesh_from_gltf = c.inverse();
        let scale = Affine3A::from_scale(Vec3::splat(change.unit as f32));
        let mut skin = mesh.skin().clone();
        for m in &mut skin.bone_from_mesh {
            *m = scale * *m * mesh_from_gltf;
        }
        let geometry = Geometry {
            positions: mesh.positions().iter().map(|&p| change.point(p)).collect(),
            normals: normals.map(|n| {
                n.iter()
                    .map(|&v| (change.rotation * v.as_dvec3()).as_vec3())
                    .collect()
            }),
            indices: mesh.indices().to_vec(),
        };
        let influences = mesh.influences().clone();
        SkinnedMesh::skinned(
            &mesh.name,
            mesh.primitive,
            mesh.node,
            geometry,
            skin,
            influences,
        )
        .map_err(rebuild)?
    } else {
        let geometry = Geometry {
            positions: mesh.positions().iter().map(|&p| change.length(p)).collect(),
            normals,
            indices: mesh.indices().to_vec(),
        };
        SkinnedMesh::rigid(&mesh.name, mesh.primitive, mesh.node, geometry).map_err(rebuild)?
    };
    converted.method = mesh.method;
    Ok(converted)
}

fn convert_animation(
    animation: &ImportedAnimation,
    skeleton: &Skeleton,
    change: Change,
) -> Result<ImportedAnimation, SpaceError> {
    let turn = change.rotation.as_quat();
    let channels = animation
        .channels
        .iter()
        .map(|c| {
            let root = skeleton
                .bones()
                .get(c.bone)
                .is_some_and(|b| b.parent.is_none());
            let values: Vec<Vec4> = match (c.target, root) {
                (ChannelTarget::Translation, true) => c
                    .values()
                    .iter()
                    .map(|v| change.point(v.truncate()).extend(0.0))
                    .collect(),
                (ChannelTarget::Translation, false) => c
                    .values()
                    .iter()
                    .map(|v| change.length(v.truncate()).extend(0.0))
                    .collect(),
                (ChannelTarget::Rotation, true) => c
                    .values()
                    .iter()
                    .map(|v| Vec4::from(turn * Quat::from_vec4(*v)))
                    .collect(),
                _ => c.values().to_vec(),
            };
            AnimationChannel::new(
                c.bone,
                c.target,
                c.interpolation,
                c.times().to_vec(),
                values,
            )
            .map_err(|e| SpaceError::Rebuild(format!("animation '{}': {e}", animation.name)))
        })
        .collect::<Result<_, _>>()?;
    Ok(ImportedAnimation {
        name: animation.name.clone(),
        channels,
    })
}
