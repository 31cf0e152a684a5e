//! Reaching a direction within a joint's limits: a bone's twist about the direction it points
//! along is free, so when the wanted rotation breaks the limits the twist is searched (as the IK's
//! two-bone solve searches a limb's swivel) for the one whose limited rotation points nearest the
//! wanted direction.

use glam::{DQuat, DVec3};

use crate::ik::motion::rotate_joint;
use crate::joint::MAX_JOINT_DOFS;
use crate::skeleton::Bone;

/// Evenly spaced twists tried when the limits clip.
pub(crate) const TWIST_SAMPLES: usize = 24;
/// Halvings of the step around the best sample.
const REFINEMENTS: usize = 4;

/// A joint's coordinates after a turn, limited.
#[derive(Copy, Clone, Debug)]
pub(crate) struct Turned {
    /// The coordinates (the first `len`).
    pub coords: [f64; MAX_JOINT_DOFS],
    /// How many.
    pub len: usize,
    /// The bone's world rotation with them.
    pub rotation: DQuat,
    /// Whether the limits changed them.
    pub limited: bool,
}

/// `bone`'s coordinates `coords` turned so that its world rotation becomes `wanted` (as near as
/// its joint allows: a hinge takes the part about its axis), then limited. `frame` is the joint
/// frame's world rotation (the parent's world rotation times the pre-rotation). Written nearest
/// to `coords`, so curves do not jump between frames.
pub(crate) fn turned(bone: &Bone, coords: &[f64], frame: DQuat, wanted: DQuat) -> Turned {
    let len = coords.len().min(MAX_JOINT_DOFS);
    let mut out = [0.0; MAX_JOINT_DOFS];
    out[..len].copy_from_slice(&coords[..len]);
    rotate_joint(&bone.joint, &mut out[..len], delta_of(bone, coords, frame, wanted));
    let limited = bone.joint.enforce_limits(&mut out[..len]);
    Turned {
        coords: out,
        len,
        rotation: frame * bone.joint.rotation(&out[..len]),
        limited,
    }
}

/// The joint-frame change that takes the bone's world rotation from what `coords` give to
/// `wanted`.
fn delta_of(bone: &Bone, coords: &[f64], frame: DQuat, wanted: DQuat) -> DQuat {
    let now = frame * bone.joint.rotation(coords);
    (frame.inverse() * (wanted * now.inverse()) * frame).normalize()
}

/// Of `wanted` twisted about `axis` (world, unit) by each of the candidate angles (none first,
/// then [`TWIST_SAMPLES`] evenly spaced, refined by halving steps around the best), the
/// limited turn that `error` rates best (ties: the smaller twist). Without limits clipping, the untwisted turn.
pub(crate) fn best_twist(
    bone: &Bone,
    coords: &[f64],
    frame: DQuat,
    wanted: DQuat,
    axis: DVec3,
    error: impl Fn(&Turned) -> f64,
) -> Turned {
    let first = turned(bone, coords, frame, wanted);
    if !first.limited {
        return first;
    }
    let at = |twist: f64| {
        let t = turned(bone, coords, frame, DQuat::from_axis_angle(axis, twist) * wanted);
        (error(&t) + 1e-3 * twist.abs(), twist, t)
    };
    let step = std::f64::consts::TAU / TWIST_SAMPLES as f64;
    let mut best = (error(&first), 0.0, first);
    for k in 1..TWIST_SAMPLES {
        let candidate = at(crate::rotation::wrap_to_pi(k as f64 * step));
        if candidate.0 < best.0 {
            best = candidate;
        }
    }
    // Then halving steps around the best sample.
    let mut half = 0.5 * step;
    for _ in 0..REFINEMENTS {
        for twist in [best.1 - half, best.1 + half] {
            let candidate = at(twist);
            if candidate.0 < best.0 {
                best = candidate;
            }
        }
        half *= 0.5;
    }
    best.2
}
