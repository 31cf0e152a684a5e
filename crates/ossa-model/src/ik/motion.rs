//! One joint's best move: the change of its coordinates that brings a set of world points
//! closest (weighted least squares) to where they should go, written in the joint's chart and
//! limited. CCD, the FABRIK map-back and two-bone IK all move joints through here.

use std::f64::consts::TAU;

use glam::{Affine3A, DAffine3, DQuat, DVec3};

use super::linalg::symmetric_eigen4;
use crate::joint::{Joint, Limit, MAX_JOINT_DOFS};
use crate::rotation::wrap_to_pi;
use crate::skeleton::Bone;

/// A point (world) and where it should go (world), with a weight.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Pair {
    /// Where the point is.
    pub from: DVec3,
    /// Where it should be.
    pub to: DVec3,
    /// Least-squares weight.
    pub weight: f64,
}

/// `world_from_joint` of `bone` (`world_from_parent · T(translation) · R_pre`) in f64.
pub(crate) fn world_from_joint(
    bone: &Bone,
    coords: &[f64],
    world_from_parent: Affine3A,
) -> DAffine3 {
    (world_from_parent * bone.parent_from_joint(coords)).as_daffine3()
}

/// Left-multiplies the joint's rotation by `delta` (joint frame), writing the nearest chart
/// coordinates; hinges take the part of `delta` about their axis, sliders and fixed joints ignore it.
pub(crate) fn rotate_joint(joint: &Joint, coords: &mut [f64], delta: DQuat) {
    let lead = match joint {
        Joint::Ball { .. } => 0,
        Joint::Free { .. } => 3,
        Joint::Hinge { axis, .. } => {
            let a = DVec3::from(*axis);
            let delta = if delta.w < 0.0 { -delta } else { delta };
            coords[0] += 2.0 * DVec3::new(delta.x, delta.y, delta.z).dot(a).atan2(delta.w);
            return;
        }
        Joint::Fixed | Joint::Slider { .. } => return,
    };
    let Some(chart) = joint.chart() else { return };
    let turned = delta * chart.to_quat(&coords[lead..]);
    let mut reference = [0.0; 4];
    reference[..chart.len()].copy_from_slice(&coords[lead..lead + chart.len()]);
    chart.from_quat_nearest(turned, &reference, &mut coords[lead..]);
}

/// Moves `coords` of `bone`'s joint so that the `pairs` (world space) match best, then
/// enforces the joint's limits. Returns false (coordinates unchanged) when nothing can be done.
pub(crate) fn best_motion(
    bone: &Bone,
    coords: &mut [f64],
    world_from_parent: Affine3A,
    pairs: &[Pair],
) -> bool {
    if pairs.is_empty() || matches!(bone.joint, Joint::Fixed) {
        return false;
    }
    let frame = world_from_joint(bone, coords, world_from_parent);
    if frame.matrix3.determinant().abs() < 1e-18 {
        return false;
    }
    let joint_from_world = frame.inverse();
    let local = |p: DVec3| joint_from_world.transform_point3(p);
    match &bone.joint {
        Joint::Fixed => return false,
        Joint::Hinge { axis, limit } => {
            let a = DVec3::from(*axis);
            let (mut sin, mut cos) = (0.0, 0.0);
            for p in pairs {
                let (u, v) = (local(p.from), local(p.to));
                let (u, v) = (u - a * u.dot(a), v - a * v.dot(a));
                sin += p.weight * a.dot(u.cross(v));
                cos += p.weight * u.dot(v);
            }
            if sin.abs() + cos.abs() < 1e-300 {
                return false;
            }
            let wanted = coords[0] + sin.atan2(cos);
            coords[0] = limit.map_or(wanted, |l| best_in_range(wanted, l));
        }
        Joint::Slider { axis, .. } => {
            // The axis lives in the parent frame; the joint frame is the parent frame turned by R_pre.
            let a = bone.pre_rotation.as_dquat().conjugate() * DVec3::from(*axis);
            let (mut num, mut den) = (0.0, 0.0);
            for p in pairs {
                num += p.weight * a.dot(local(p.to) - local(p.from));
                den += p.weight;
            }
            coords[0] += num / den;
        }
        Joint::Ball { .. } => {
            let delta = best_rotation(pairs.iter().map(|p| (local(p.from), local(p.to), p.weight)));
            rotate_joint(&bone.joint, coords, delta);
        }
        Joint::Free { .. } => {
            let total: f64 = pairs.iter().map(|p| p.weight).sum();
            let from_mean = pairs
                .iter()
                .map(|p| local(p.from) * p.weight)
                .sum::<DVec3>()
                / total;
            let to_mean = pairs.iter().map(|p| local(p.to) * p.weight).sum::<DVec3>() / total;
            let delta = best_rotation(
                pairs
                    .iter()
                    .map(|p| (local(p.from) - from_mean, local(p.to) - to_mean, p.weight)),
            );
            // New point = delta · u + shift (joint coordinates); the shift moves the joint origin.
            let shift = to_mean - delta * from_mean;
            let shift_in_parent = bone.pre_rotation.as_dquat() * shift;
            for (c, s) in coords[..3].iter_mut().zip(shift_in_parent.to_array()) {
                *c += s;
            }
            rotate_joint(&bone.joint, coords, delta);
        }
    }
    bone.joint.enforce_limits(coords);
    true
}

/// The angle in `limit` that is closest to `angle` on the circle (the least-squares hinge error
/// grows with the angular distance from its optimum, so a plain clamp can pick the wrong end).
fn best_in_range(angle: f64, limit: Limit) -> f64 {
    if let Some(inside) = [angle, angle - TAU, angle + TAU]
        .into_iter()
        .find(|&a| limit.contains(a, 0.0))
    {
        return inside;
    }
    if wrap_to_pi(angle - limit.min).abs() <= wrap_to_pi(angle - limit.max).abs() {
        limit.min
    } else {
        limit.max
    }
}

/// The rotation `R` (about the origin) minimizing `Σ w |R u − v|²` over `(u, v, w)` triples:
/// the exact shortest arc for one pair; Horn's quaternion method otherwise, choosing among equally
/// good rotations the one closest to the identity.
pub(crate) fn best_rotation(pairs: impl Iterator<Item = (DVec3, DVec3, f64)> + Clone) -> DQuat {
    let mut count = 0;
    let mut single = (DVec3::ZERO, DVec3::ZERO);
    // S = Σ w u vᵀ, stored by rows: s[a][b] = Σ w u_a v_b.
    let mut s = [[0.0f64; 3]; 3];
    for (u, v, w) in pairs {
        count += 1;
        single = (u, v);
        let (u, v) = (u.to_array(), v.to_array());
        for a in 0..3 {
            for b in 0..3 {
                s[a][b] += w * u[a] * v[b];
            }
        }
    }
    if count == 1 {
        let (u, v) = single;
        let (u, v) = (u.normalize_or_zero(), v.normalize_or_zero());
        if u == DVec3::ZERO || v == DVec3::ZERO {
            return DQuat::IDENTITY;
        }
        return DQuat::from_rotation_arc(u, v);
    }
    let [[sxx, sxy, sxz], [syx, syy, syz], [szx, szy, szz]] = s;
    let n = [
        [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
        [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
        [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
        [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
    ];
    let (values, vectors) = symmetric_eigen4(n);
    let spread = values[0].abs().max(values[3].abs()).max(1e-300);
    // Project the identity (1, 0, 0, 0) onto the top eigenspace.
    let mut best = [0.0f64; 4];
    for k in 0..4 {
        if values[0] - values[k] > 1e-9 * spread {
            break;
        }
        for (b, x) in best.iter_mut().zip(vectors[k]) {
            *b += vectors[k][0] * x;
        }
    }
    let norm = best.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [w, x, y, z] = if norm > 1e-9 {
        best.map(|c| c / norm)
    } else {
        vectors[0]
    };
    let q = DQuat::from_xyzw(x, y, z, w);
    if q.is_finite() {
        q.normalize()
    } else {
        DQuat::IDENTITY
    }
}

/// Saves the joint's coordinates (at most [`MAX_JOINT_DOFS`]) so that a move can be undone.
pub(crate) fn save(coords: &[f64]) -> [f64; MAX_JOINT_DOFS] {
    let mut saved = [0.0; MAX_JOINT_DOFS];
    saved[..coords.len()].copy_from_slice(coords);
    saved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horn_recovers_a_known_rotation() {
        let r = DQuat::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 1.1);
        let points = [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 2.0, 0.5),
            DVec3::new(-0.3, 0.2, 1.0),
        ];
        let got = best_rotation(points.iter().map(|&u| (u, r * u, 1.0)));
        assert!(got.dot(r).abs() > 1.0 - 1e-10, "{got:?} vs {r:?}");
    }

    #[test]
    fn one_pair_gives_the_shortest_arc_and_collinear_pairs_too() {
        let (u, v) = (DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0));
        let arc = DQuat::from_rotation_arc(u, v);
        assert!(best_rotation([(u, v, 1.0)].into_iter()).dot(arc).abs() > 1.0 - 1e-12);
        // Two pairs on the same line leave the twist free: the closest-to-identity pick is the arc.
        let got = best_rotation([(u, v, 1.0), (u * 2.0, v * 2.0, 0.5)].into_iter());
        assert!(got.dot(arc).abs() > 1.0 - 1e-9, "{got:?}");
    }

    #[test]
    fn range_pick_goes_round_the_circle() {
        let l = Limit::new(-3.0, 3.0);
        assert_eq!(best_in_range(1.0, l), 1.0);
        assert!((best_in_range(1.0 + TAU, l) - 1.0).abs() < 1e-12);
        // 3.1 is 0.1 past the max but 0.18 short of the min going round: the max wins.
        assert_eq!(best_in_range(3.1, l), 3.0);
        assert_eq!(best_in_range(-3.1, l), -3.0);
        let knee = Limit::new(0.0, 2.6);
        assert_eq!(best_in_range(-0.5, knee), 0.0);
        assert_eq!(best_in_range(3.0, knee), 2.6);
    }

    #[test]
    fn hinge_turns_by_the_least_squares_angle() {
        let bone = Bone::new(
            "h",
            None,
            glam::Vec3::ZERO,
            Joint::Hinge {
                axis: [0.0, 0.0, 1.0],
                limit: None,
            },
        );
        let mut coords = [0.2];
        let from = DVec3::new(0.2f64.cos(), 0.2f64.sin(), 0.3);
        let to = DVec3::new(1.0f64.cos(), 1.0f64.sin(), -0.4) * 2.0;
        assert!(best_motion(
            &bone,
            &mut coords,
            Affine3A::IDENTITY,
            &[Pair {
                from,
                to,
                weight: 1.0
            }]
        ));
        assert!((coords[0] - 1.0).abs() < 1e-6, "{}", coords[0]);
    }
}
