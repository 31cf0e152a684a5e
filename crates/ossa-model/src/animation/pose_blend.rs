//! Blending one bone's joint coordinates between two poses: the rotation of ball and free joints
//! by quaternion slerp (written back in the joint's chart, nearest to the first pose's values),
//! every other coordinate (hinge angles, slider travel, a free joint's translation) by lerp. Used
//! by the IK layer (animated → solved) and the pose library (current → stored). No allocation.

use glam::DQuat;

use crate::joint::Joint;
use crate::skeleton::Skeleton;

use super::clip::rotation_lead;

/// Writes into `out` the coordinates of a joint `w` of the way from `a` to `b` (all three are
/// the joint's coordinates; `w` is clamped to [0, 1]): `w = 0` gives `a` exactly, `w = 1` gives
/// `b` exactly (in `b`'s chart values), in between a slerp of the rotation and a lerp of the rest.
pub fn blend_joint(joint: &Joint, a: &[f64], b: &[f64], w: f64, out: &mut [f64]) {
    let n = a.len().min(b.len()).min(out.len());
    let w = if w.is_nan() { 0.0 } else { w.clamp(0.0, 1.0) };
    if w <= 0.0 {
        out[..n].copy_from_slice(&a[..n]);
        return;
    }
    if w >= 1.0 {
        out[..n].copy_from_slice(&b[..n]);
        return;
    }
    let lead = rotation_lead(joint);
    let chart = match joint {
        Joint::Ball { chart, .. } | Joint::Free { chart } if lead + chart.len() <= n => {
            Some(*chart)
        }
        _ => None,
    };
    let rotation_end = chart.map_or(lead, |c| lead + c.len());
    for k in 0..n {
        if chart.is_none() || k < lead || k >= rotation_end {
            out[k] = a[k] + (b[k] - a[k]) * w;
        }
    }
    if let Some(chart) = chart {
        let (qa, qb) = (chart.to_quat(&a[lead..]), chart.to_quat(&b[lead..]));
        let q: DQuat = qa.slerp(qb, w).normalize();
        let mut written = [0.0; 4];
        chart.from_quat_nearest(q, &a[lead..rotation_end], &mut written);
        out[lead..rotation_end].copy_from_slice(&written[..chart.len()]);
    }
}

/// Blends the coordinates of `bone` from `a` towards `b` by `w`, into `out` (three whole poses of
/// `skeleton`; see [`blend_joint`]). Does nothing for a bone or pose the skeleton does not have.
pub fn blend_bone(skeleton: &Skeleton, bone: usize, a: &[f64], b: &[f64], w: f64, out: &mut [f64]) {
    let layout = skeleton.layout();
    if bone >= skeleton.len()
        || [a.len(), b.len(), out.len()]
            .iter()
            .any(|&l| l != layout.len())
    {
        return;
    }
    let range = layout.bone_dofs(bone);
    let mut tmp = [0.0; crate::joint::MAX_JOINT_DOFS];
    let len = range.len();
    blend_joint(
        &skeleton.bones()[bone].joint,
        &a[range.clone()],
        &b[range.clone()],
        w,
        &mut tmp[..len],
    );
    out[range].copy_from_slice(&tmp[..len]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joint::{BallLimits, Chart};
    use glam::DVec3;

    #[test]
    fn half_a_blend_is_the_slerp_midpoint_and_the_lerp_midpoint() {
        let ball = Joint::Ball {
            chart: Chart::Quaternion,
            limits: BallLimits::default(),
        };
        let qa = DQuat::from_axis_angle(DVec3::Y, 0.2);
        let qb = DQuat::from_axis_angle(DVec3::new(1.0, 1.0, 0.0).normalize(), 1.4);
        let (a, b) = ([qa.w, qa.x, qa.y, qa.z], [qb.w, qb.x, qb.y, qb.z]);
        let mut out = [0.0; 4];
        blend_joint(&ball, &a, &b, 0.5, &mut out);
        let mid = qa.slerp(qb, 0.5);
        let got = DQuat::from_xyzw(out[1], out[2], out[3], out[0]);
        assert!(got.dot(mid).abs() > 1.0 - 1e-12, "{got:?} vs {mid:?}");
        let hinge = Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: None,
        };
        let mut h = [0.0];
        blend_joint(&hinge, &[0.2], &[1.0], 0.25, &mut h);
        assert!((h[0] - 0.4).abs() < 1e-15);
        blend_joint(&hinge, &[0.2], &[1.0], 0.0, &mut h);
        assert_eq!(h[0], 0.2);
    }
}
