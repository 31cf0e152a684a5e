//! Helpers for the rotation tests: a distance between rotations and proptest strategies.

use glam::{DQuat, DVec3};
use proptest::prelude::*;

/// The angle (radians) of the rotation taking `a` to `b`; `q` and `-q` count as equal.
pub fn rotation_distance(a: DQuat, b: DQuat) -> f64 {
    let (a, b) = (a.normalize(), b.normalize());
    let chord = (a - b).length().min((a + b).length());
    4.0 * (0.5 * chord).min(1.0).asin()
}

/// Asserts that two quaternions are the same rotation within `tolerance` radians, printing the gap.
#[track_caller]
pub fn assert_same_rotation(actual: DQuat, expected: DQuat, tolerance: f64) {
    let d = rotation_distance(actual, expected);
    assert!(
        d <= tolerance,
        "rotations differ by {d:e} rad: {actual:?} vs {expected:?}"
    );
}

/// Random unit quaternions, roughly uniform over rotations (normalized 4-vectors from a cube,
/// short ones rejected).
pub fn unit_quat() -> impl Strategy<Value = DQuat> {
    prop::array::uniform4(-1.0f64..1.0)
        .prop_filter("too short to normalize", |a| {
            a.iter().map(|x| x * x).sum::<f64>() > 0.01
        })
        .prop_map(|[x, y, z, w]| DQuat::from_xyzw(x, y, z, w).normalize())
}

/// Random vectors in the cube [-r, r]^3.
pub fn vec3_in(r: f64) -> impl Strategy<Value = DVec3> {
    prop::array::uniform3(-r..r).prop_map(DVec3::from_array)
}
