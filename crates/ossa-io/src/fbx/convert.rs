//! ufbx's math values as glam's, and FBX rotation orders as ossa's Euler orders.

use glam::{Affine3A, DQuat, DVec3, Mat3A, Vec3, Vec3A};
use ossa_model::joint::Chart;
use ossa_model::rotation::EulerOrder;

/// A ufbx vector in double precision.
pub(super) fn dvec3(v: ufbx::Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// A ufbx vector in single precision.
pub(super) fn vec3(v: ufbx::Vec3) -> Vec3 {
    dvec3(v).as_vec3()
}

/// A ufbx quaternion (normalized; identity when it has no length).
pub(super) fn dquat(q: ufbx::Quat) -> DQuat {
    let q = DQuat::from_xyzw(q.x, q.y, q.z, q.w);
    let n = q.length();
    if n > 1e-12 && n.is_finite() {
        q / n
    } else {
        DQuat::IDENTITY
    }
}

/// A ufbx 3×4 matrix (columns x, y, z, translation) as an affine transform.
pub(super) fn affine(m: &ufbx::Matrix) -> Affine3A {
    let col = |x: f64, y: f64, z: f64| Vec3A::new(x as f32, y as f32, z as f32);
    Affine3A {
        matrix3: Mat3A::from_cols(
            col(m.m00, m.m10, m.m20),
            col(m.m01, m.m11, m.m21),
            col(m.m02, m.m12, m.m22),
        ),
        translation: col(m.m03, m.m13, m.m23),
    }
}

/// The chart of a node rotated in FBX order `order`: FBX's `XYZ` applies X first about fixed
/// axes (`R = Rz · Ry · Rx`), which is ossa's extrinsic `xyz` with the angles in the same
/// x, y, z slots. `Spheric` (quaternion interpolation) becomes the quaternion chart.
pub(super) fn chart_of(order: ufbx::RotationOrder) -> Chart {
    // FBX applies the first letter first about fixed axes: ossa's extrinsic orders.
    let order = match order {
        ufbx::RotationOrder::Xyz => EulerOrder::xyz,
        ufbx::RotationOrder::Xzy => EulerOrder::xzy,
        ufbx::RotationOrder::Yzx => EulerOrder::yzx,
        ufbx::RotationOrder::Yxz => EulerOrder::yxz,
        ufbx::RotationOrder::Zxy => EulerOrder::zxy,
        ufbx::RotationOrder::Zyx => EulerOrder::zyx,
        ufbx::RotationOrder::Spheric => return Chart::Quaternion,
    };
    Chart::Euler { order }
}

/// A node's Euler angles (x, y, z about their axes, as FBX stores them) as the coordinates of
/// `chart`, which lists the angles in the order's axis order (`xzy`: x, z, y).
pub(super) fn euler_coords(chart: Chart, xyz: [f64; 3]) -> [f64; 3] {
    match chart {
        Chart::Euler { order } => order.axes().map(|a| xyz[a]),
        _ => xyz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fbx_rotation_orders_are_ossa_extrinsic_orders() {
        use ufbx::RotationOrder as O;
        let angles: [f64; 3] = [0.3, -1.1, 2.2];
        for order in [O::Xyz, O::Xzy, O::Yzx, O::Yxz, O::Zxy, O::Zyx] {
            let degrees = ufbx::Vec3 {
                x: angles[0].to_degrees(),
                y: angles[1].to_degrees(),
                z: angles[2].to_degrees(),
            };
            let theirs = dquat(ufbx::euler_to_quat(degrees, order));
            let chart = chart_of(order);
            let ours = chart.to_quat(&euler_coords(chart, angles));
            assert!(
                theirs.dot(ours).abs() > 1.0 - 1e-12,
                "{order:?}: {theirs} vs {ours}"
            );
        }
    }
}
