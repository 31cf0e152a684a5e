//! Mirroring a pose left ↔ right across the YZ plane (x ↦ −x). Bones pair up by name
//! (`_l`/`_r`, `_L`/`_R`, `.L`/`.R`, `.l`/`.r`, `Left`/`Right`, `left`/`right`); each bone takes
//! its partner's mirrored rotation `M·R·M` (M = diag(−1, 1, 1)) and translation `M·t`, unpaired
//! bones mirror their own. Rotations are mirrored as whole joint rotations `R_pre·R(joint)`, so
//! the rule assumes the paired joint frames are mirror images of each other, as in rigs built
//! symmetrically (the built-in humanoid) — the usual convention of mirror tools.

use glam::{DQuat, DVec3};

use crate::joint::Joint;
use crate::skeleton::Skeleton;

/// Suffix and infix pairs recognised as left/right.
const SUFFIXES: [(&str, &str); 4] = [("_l", "_r"), ("_L", "_R"), (".L", ".R"), (".l", ".r")];
const WORDS: [(&str, &str); 3] = [("Left", "Right"), ("left", "right"), ("LEFT", "RIGHT")];

/// The name of the bone on the other side (`hand_l` → `hand_r`, `LeftArm` → `RightArm`), or
/// `None` when the name has no side.
pub fn mirror_name(name: &str) -> Option<String> {
    for (l, r) in SUFFIXES {
        if let Some(stem) = name.strip_suffix(l) {
            return Some(format!("{stem}{r}"));
        }
        if let Some(stem) = name.strip_suffix(r) {
            return Some(format!("{stem}{l}"));
        }
    }
    for (l, r) in WORDS {
        if name.contains(l) {
            return Some(name.replacen(l, r, 1));
        }
        if name.contains(r) {
            return Some(name.replacen(r, l, 1));
        }
    }
    None
}

/// For each bone, the bone whose pose it takes when mirroring (its partner, or itself).
pub fn mirror_map(skeleton: &Skeleton) -> Vec<usize> {
    skeleton
        .bones()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            mirror_name(&b.name)
                .and_then(|n| skeleton.bone_index(&n))
                .unwrap_or(i)
        })
        .collect()
}

/// `M·R·M` for the reflection x ↦ −x: (w, x, y, z) ↦ (w, x, −y, −z).
fn mirror_rotation(q: DQuat) -> DQuat {
    DQuat::from_xyzw(q.x, -q.y, -q.z, q.w)
}

/// The pose mirrored left ↔ right (see the module docs). Joints that cannot hold the mirrored
/// motion (a hinge whose axis is not the mirror of its partner's) keep their partner's value
/// with the sign the axes imply.
pub fn mirror_pose(skeleton: &Skeleton, pose: &[f64]) -> Vec<f64> {
    let layout = skeleton.layout();
    let mut out = pose.to_vec();
    if pose.len() != layout.len() {
        return out;
    }
    for (bone, &source) in mirror_map(skeleton).iter().enumerate() {
        let (dst, src) = (&skeleton.bones()[bone], &skeleton.bones()[source]);
        let (dr, sr) = (layout.bone_dofs(bone), layout.bone_dofs(source));
        let coords = &pose[sr.clone()];
        match (&dst.joint, &src.joint) {
            (Joint::Hinge { axis: a, .. }, Joint::Hinge { axis: b, .. }) => {
                // M R(b, θ) M = R(−M b, θ): the same angle if the axis is −M b, the negated one if M b.
                let mirrored_axis = DVec3::new(b[0], -b[1], -b[2]);
                let sign = if DVec3::from(*a).dot(mirrored_axis) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                out[dr.start] = sign * coords[0];
            }
            (Joint::Slider { axis: a, .. }, Joint::Slider { axis: b, .. }) => {
                let mirrored_axis = DVec3::new(-b[0], b[1], b[2]);
                let sign = if DVec3::from(*a).dot(mirrored_axis) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                out[dr.start] = sign * coords[0];
            }
            (
                Joint::Ball { chart: dc, .. } | Joint::Free { chart: dc },
                Joint::Ball { chart: sc, .. } | Joint::Free { chart: sc },
            ) => {
                let (dl, sl) = (lead(&dst.joint), lead(&src.joint));
                if dl == 3 && sl == 3 {
                    out[dr.start] = -coords[0];
                    out[dr.start + 1] = coords[1];
                    out[dr.start + 2] = coords[2];
                }
                let full = src.pre_rotation.as_dquat() * sc.to_quat(&coords[sl..]);
                let joint = dst.pre_rotation.as_dquat().inverse() * mirror_rotation(full);
                let reference: [f64; 4] =
                    std::array::from_fn(|k| pose.get(dr.start + dl + k).copied().unwrap_or(0.0));
                let mut written = [0.0; 4];
                dc.from_quat_nearest(joint, &reference, &mut written);
                out[dr.start + dl..dr.start + dl + dc.len()].copy_from_slice(&written[..dc.len()]);
            }
            _ => {}
        }
    }
    out
}

fn lead(joint: &Joint) -> usize {
    super::clip::rotation_lead(joint)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_pair_up() {
        assert_eq!(mirror_name("hand_l").as_deref(), Some("hand_r"));
        assert_eq!(mirror_name("Thigh.R").as_deref(), Some("Thigh.L"));
        assert_eq!(
            mirror_name("mixamorig:LeftArm").as_deref(),
            Some("mixamorig:RightArm")
        );
        assert_eq!(mirror_name("spine"), None);
        assert_eq!(mirror_name("b_Tail01_012"), None);
    }
}
