//! Poses whose FK is not finite: a coordinate (or a sum of them) too large for the `f32` world
//! transforms, found and named so that it is refused rather than printed as `null`.

use glam::Affine3A;

use super::forward;
use crate::skeleton::Skeleton;

/// Where a pose's FK first stops being finite.
#[derive(Clone, Debug, PartialEq)]
pub struct NotFinite {
    /// The first bone (in skeleton order) whose world transform is not finite.
    pub bone: usize,
    /// The coordinate of that bone with the largest magnitude, if it has coordinates.
    pub dof: Option<usize>,
}

/// `None` when every world transform of pose `q` is finite; else the first bone that is not
/// (its parent is, so its own coordinates or offset are to blame) and its largest coordinate.
pub fn first_not_finite(skeleton: &Skeleton, q: &[f64]) -> Option<NotFinite> {
    let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
    if q.iter()
        .all(|v| v.is_finite() && v.abs() <= f64::from(f32::MAX))
    {
        forward(skeleton, q, Affine3A::IDENTITY, &mut world);
    } else {
        // Values past f32 cannot even be converted; blame the bone of the first one.
        world.fill(Affine3A::IDENTITY);
        let dof = q
            .iter()
            .position(|v| !(v.is_finite() && v.abs() <= f64::from(f32::MAX)))?;
        let bone = skeleton.layout().dofs()[dof].bone;
        return Some(NotFinite {
            bone,
            dof: Some(dof),
        });
    }
    let bone = world.iter().position(|m| !m.is_finite())?;
    let dof = skeleton
        .layout()
        .bone_dofs(bone)
        .max_by(|&a, &b| q[a].abs().total_cmp(&q[b].abs()));
    Some(NotFinite { bone, dof })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigs;

    #[test]
    fn huge_coordinates_are_found_and_named() {
        let rig = rigs::humanoid();
        let mut q = rig.rest_pose();
        assert_eq!(first_not_finite(&rig, &q), None);
        let tx = rig.layout().index("hip.tx").unwrap();
        q[tx] = 1e308;
        assert_eq!(
            first_not_finite(&rig, &q),
            Some(NotFinite {
                bone: 0,
                dof: Some(tx)
            })
        );
        // Large but within f32: finite, accepted.
        q[tx] = 3e38;
        assert_eq!(first_not_finite(&rig, &q), None);
        q[tx] = f64::NAN;
        assert_eq!(first_not_finite(&rig, &q).unwrap().dof, Some(tx));
    }
}
