//! Start poses for restarts: when a local solver settles short of its targets, it may try again
//! from the rest pose, from the middle of every limited range, then from pseudo-random poses
//! within limits. Only the active joints change, and never a `free` root (no teleporting).

use crate::joint::{Chart, DofKind, Joint};
use crate::random::Rng;
use crate::skeleton::Skeleton;

/// Writes start pose number `attempt` (1 = rest, 2 = mid-range, 3… = pseudo-random) into `q`:
/// `base` with the coordinates of `active_bones` replaced, then limits enforced. Returns false
/// when the pose equals `base` (nothing new to try).
pub(crate) fn start_pose(
    skeleton: &Skeleton,
    active_bones: &[usize],
    base: &[f64],
    attempt: usize,
    q: &mut [f64],
) -> bool {
    q.copy_from_slice(base);
    let layout = skeleton.layout();
    let mut rng =
        Rng::new(0x9E37_79B9_7F4A_7C15 ^ (attempt as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    for &b in active_bones {
        let bone = &skeleton.bones()[b];
        if matches!(bone.joint, Joint::Free { .. }) {
            continue;
        }
        let range = layout.bone_dofs(b);
        if attempt >= 3 && bone.joint.chart() == Some(Chart::Quaternion) {
            // A uniformly random unit quaternion (Shoemake), then the limits below.
            let (u1, u2, u3) = (
                rng.next_f64(),
                rng.next_f64() * std::f64::consts::TAU,
                rng.next_f64() * std::f64::consts::TAU,
            );
            let (a, c) = ((1.0 - u1).sqrt(), u1.sqrt());
            q[range.clone()].copy_from_slice(&[
                a * u2.sin(),
                a * u2.cos(),
                c * u3.sin(),
                c * u3.cos(),
            ]);
        } else {
            for dof in range.clone() {
                let info = &layout.dofs()[dof];
                q[dof] = match (attempt, info.min, info.max) {
                    (1, _, _) => info.rest,
                    (2, Some(min), Some(max)) => 0.5 * (min + max),
                    (2, _, _) => info.rest,
                    (_, Some(min), Some(max)) => rng.range(min, max),
                    _ => match info.kind {
                        DofKind::Angle => rng.range(-std::f64::consts::PI, std::f64::consts::PI),
                        DofKind::RotationVectorComponent => rng.range(-1.8, 1.8),
                        DofKind::Translation | DofKind::QuaternionComponent => base[dof],
                    },
                };
            }
        }
        bone.joint.enforce_limits(&mut q[range]);
    }
    q.iter().zip(base).any(|(a, b)| (a - b).abs() > 1e-12)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{dofs, rigs};

    #[test]
    fn start_poses_stay_within_limits_and_leave_inactive_joints() {
        for name in rigs::BUILTIN_RIGS {
            let s = rigs::builtin(name).unwrap();
            let active: Vec<usize> = (1..s.len()).collect();
            let base = s.rest_pose();
            let mut q = base.clone();
            for attempt in 1..6 {
                start_pose(&s, &active, &base, attempt, &mut q);
                assert!(
                    dofs::within_limits(s.layout(), s.bones(), &q, 1e-9),
                    "{name} attempt {attempt}"
                );
                assert_eq!(
                    q[s.layout().bone_dofs(0)],
                    base[s.layout().bone_dofs(0)],
                    "{name}: bone 0 is not active"
                );
            }
        }
        let s = rigs::humanoid();
        let elbow = s.bone_index("elbow_l").unwrap();
        let mut q = s.rest_pose();
        assert!(start_pose(&s, &[elbow], &s.rest_pose(), 2, &mut q));
        assert!((q[s.layout().bone_dofs(elbow).start] - 75f64.to_radians()).abs() < 1e-12);
        assert!(
            !start_pose(&s, &[elbow], &s.rest_pose(), 1, &mut q),
            "rest from rest is nothing new"
        );
    }
}
