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
/// Steps tried around the frame before's twist (each half the one before).
const REFINEMENTS: usize = 3;
/// The most the twist changes from one frame to the next (radians, 4°).
const MAX_TWIST_STEP: f64 = 0.07;
/// Radians of direction error one radian of twist away from the source's is worth.
const PREFER_SOURCE: f64 = 0.05;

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
    rotate_joint(
        &bone.joint,
        &mut out[..len],
        delta_of(bone, coords, frame, wanted),
    );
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

/// Of `wanted` twisted about `axis` (world, unit), the limited turn that `error` rates best
/// (plus a small preference for no twist: the source's own), and its twist. `previous` is the
/// twist chosen at the frame before (`None` at the first frame): the twist moves from it by at
/// most [`MAX_TWIST_STEP`] a frame, so the clip stays continuous. At the first frame
/// [`TWIST_SAMPLES`] evenly spaced twists are scanned. Without limits clipping and no twist to
/// return from, the untwisted turn.
pub(crate) fn best_twist(
    bone: &Bone,
    coords: &[f64],
    frame: DQuat,
    wanted: DQuat,
    axis: DVec3,
    previous: Option<f64>,
    error: impl Fn(&Turned) -> f64,
) -> (Turned, f64) {
    let first = turned(bone, coords, frame, wanted);
    if !first.limited && previous.is_none_or(|p| p == 0.0) {
        return (first, 0.0);
    }
    let at = |twist: f64| {
        let t = turned(
            bone,
            coords,
            frame,
            DQuat::from_axis_angle(axis, twist) * wanted,
        );
        (error(&t) + PREFER_SOURCE * twist.abs(), twist, t)
    };
    let mut best = (error(&first), 0.0, first);
    let consider = |twist: f64, best: &mut (f64, f64, Turned)| {
        let candidate = at(twist);
        if candidate.0 < best.0 {
            *best = candidate;
        }
    };
    let centre = match previous {
        Some(p) => {
            if p.abs() > MAX_TWIST_STEP {
                best = at(p - MAX_TWIST_STEP * p.signum());
            }
            p
        }
        None => {
            let step = std::f64::consts::TAU / TWIST_SAMPLES as f64;
            for k in 1..TWIST_SAMPLES {
                consider(crate::rotation::wrap_to_pi(k as f64 * step), &mut best);
            }
            best.1
        }
    };
    let mut half = MAX_TWIST_STEP;
    for _ in 0..REFINEMENTS {
        for twist in [centre - half, centre, centre + half] {
            consider(twist, &mut best);
        }
        half *= 0.5;
    }
    (best.2, best.1)
}
