//! Every way to represent the rotation of a ball joint, in f64 on glam's `DQuat`/`DVec3`/`DMat3`:
//! quaternions (a teaching [`Quaternion`] with the lecture's Hamilton product, plus glam's),
//! the 2D warm-up with unit [`Complex`] numbers, Euler angles in all 24 orders with gimbal-lock
//! handling, axis–angle and rotation vectors (exp/log maps), rotation matrices and their
//! orthonormalization, interpolation (lerp, nlerp, slerp, squad) and swing–twist decomposition.
//!
//! Conventions: column vectors, right-handed, radians, quaternions `[w, x, y, z]` when printed,
//! `q` and `-q` are the same rotation.

mod algebra;
mod angle_math;
mod axis_angle;
mod complex;
mod euler;
mod euler_chart;
mod euler_nearest;
mod euler_order;
mod gimbal;
mod interp;
mod matrix;
mod naive_lerp;
mod path;
mod quaternion;
mod squad;
mod swing_twist;
#[cfg(test)]
mod test_support;

pub use algebra::{SandwichSteps, Unit, sandwich_steps, unit_product};
pub use angle_math::{nearest_equivalent_angle, wrap_to_pi};
pub use axis_angle::{
    axis_angle_to_quat, quat_to_axis_angle, quat_to_rotvec, rotvec_nearest, rotvec_to_quat,
};
pub use complex::Complex;
pub use euler::{
    EulerAngles, axis_quat, euler_to_mat3, euler_to_quat, mat3_to_euler, quat_to_euler,
};
pub use euler_chart::GIMBAL_LOCK_TOLERANCE;
pub use euler_nearest::quat_to_euler_nearest;
pub use euler_order::{EulerOrder, ParseEulerOrderError};
pub use gimbal::{
    GimbalState, NEAR_LOCK_DEGREES, euler_rate_jacobian, euler_rates_for, gimbal_state,
    lock_closeness, lock_middle_angle, reachable_directions,
};
pub use interp::{nlerp, rotation_angle, slerp, slerp_power};
pub use matrix::{
    RotationDefect, determinant, frobenius_norm, numerical_rank, orthogonality_error,
    orthonormalize_gram_schmidt, orthonormalize_polar, rotation_defect, singular_values,
};
pub use naive_lerp::{euler_lerp, matrix_lerp};
pub use path::{
    InterpError, InterpMethod, InterpSample, InterpolationJob, ParseInterpMethodError,
    UNIT_TOLERANCE,
};
pub use quaternion::Quaternion;
pub use squad::{align_hemispheres, squad, squad_control};
pub use swing_twist::swing_twist;
