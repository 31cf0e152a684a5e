//! The rotation that turns a bone's directions onto wanted ones: the first (primary) direction
//! exactly, by the shortest arc, then the twist about it that best fits the others.

use glam::{DQuat, DVec3};

/// One direction to fit: where it points now and where it should, both unit, with a weight.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DirectionPair {
    /// The direction now (unit).
    pub now: DVec3,
    /// The direction wanted (unit).
    pub wanted: DVec3,
    /// How much it counts in the twist fit.
    pub weight: f64,
}

/// The world rotation `C` with `C · pairs[0].now = pairs[0].wanted` (shortest arc) followed by
/// the twist about `pairs[0].wanted` that best aligns the other pairs (least squares on their
/// components across the axis). The identity for no pairs.
pub fn fit_directions(pairs: &[DirectionPair]) -> DQuat {
    let Some(first) = pairs.first() else {
        return DQuat::IDENTITY;
    };
    let swing = DQuat::from_rotation_arc(first.now, first.wanted);
    let axis = first.wanted;
    let (mut sin, mut cos) = (0.0, 0.0);
    for p in &pairs[1..] {
        let a = swing * p.now;
        let (a, b) = (a - axis * axis.dot(a), p.wanted - axis * axis.dot(p.wanted));
        sin += p.weight * axis.dot(a.cross(b));
        cos += p.weight * a.dot(b);
    }
    if sin.abs() + cos.abs() <= 1e-12 {
        return swing;
    }
    DQuat::from_axis_angle(axis, sin.atan2(cos)) * swing
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_rotation_is_recovered_from_two_directions() {
        let r = DQuat::from_euler(glam::EulerRot::YXZ, 0.7, -0.4, 1.1);
        let (u, v) = (DVec3::new(0.3, -1.0, 0.2).normalize(), DVec3::X);
        let pairs = [u, v].map(|d| DirectionPair {
            now: d,
            wanted: r * d,
            weight: 1.0,
        });
        let c = fit_directions(&pairs);
        assert!(1.0 - c.dot(r).abs() < 1e-12, "{c:?} vs {r:?}");
        let one = fit_directions(&pairs[..1]);
        assert!((one * u - r * u).length() < 1e-12);
    }
}
