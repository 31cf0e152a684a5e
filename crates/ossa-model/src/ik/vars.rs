//! The unknowns of a DLS step: one per coordinate of the active joints, except that a quaternion
//! chart (4 redundant numbers) gets 3 tangent unknowns, an angular velocity in the joint frame.
//! Translations are scaled by the chain length so that every unknown is dimensionless.
//!
//! The Jacobian columns of the unknowns come from each joint's [`DofMotion`]s and its frame,
//! `L (ω × L⁻¹ (p − o))` for a rotation (exact for scaled and mirrored frames, where
//! `(L ω) × (p − o)` has the wrong sign) and `P a` for a translation; frames are computed once
//! per joint and reused for every target point.

use glam::{Affine3A, DMat3, DQuat, DVec3};

use super::motion::world_from_joint;
use crate::joint::{Chart, DofMotion, Joint, MAX_JOINT_DOFS};
use crate::rotation::quat_to_rotvec;
use crate::skeleton::Skeleton;

/// What one unknown changes.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) enum VarKind {
    /// Coordinate `dof` of q directly.
    Coord {
        /// Index in q.
        dof: usize,
    },
    /// Rotation about joint-frame axis `axis` of the quaternion stored at `q[chart..chart + 4]`.
    Tangent {
        /// Index in q of the quaternion's `w`.
        chart: usize,
        /// 0, 1, 2 for x, y, z.
        axis: usize,
    },
}

/// One unknown: what it changes and the factor from unknown to coordinate units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Var {
    /// What it changes.
    pub kind: VarKind,
    /// The bone whose joint it belongs to.
    pub bone: usize,
    /// Coordinate change per unit of the unknown (chain length for translations, else 1).
    pub scale: f64,
}

/// The unknowns of one joint: `Vars::vars[start..end]`, acting on `q[dofs_start..dofs_end]`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Group {
    /// The bone.
    pub bone: usize,
    /// First unknown.
    pub start: usize,
    /// End of the unknowns.
    pub end: usize,
    /// First coordinate of the joint in q.
    pub dofs_start: usize,
    /// End of the joint's coordinates in q.
    pub dofs_end: usize,
}

/// How one unknown moves a world point `p`, per unit of the unknown.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) enum Motion {
    /// `∂p = linear (p − origin)`: a rotation about a joint center (`L [ω]× L⁻¹`).
    Rotation {
        /// `L [ω]× L⁻¹` in world space.
        linear: DMat3,
        /// The joint center in world space.
        origin: DVec3,
    },
    /// `∂p = direction`: a translation.
    Translation(DVec3),
}

impl Motion {
    /// The velocity of the world point `p`.
    pub fn velocity(&self, p: DVec3) -> DVec3 {
        match self {
            Motion::Rotation { linear, origin } => *linear * (p - *origin),
            Motion::Translation(d) => *d,
        }
    }
}

impl Default for Motion {
    fn default() -> Self {
        Motion::Translation(DVec3::ZERO)
    }
}

fn skew(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

/// Every unknown of the active joints, grouped by joint.
#[derive(Debug, Default)]
pub(crate) struct Vars {
    /// The unknowns.
    pub vars: Vec<Var>,
    /// Their joints.
    pub groups: Vec<Group>,
}

impl Vars {
    /// Rebuilds the unknowns for `active_bones` (ascending); `length` scales translations.
    pub fn build(&mut self, skeleton: &Skeleton, active_bones: &[usize], length: f64) {
        self.vars.clear();
        self.groups.clear();
        let layout = skeleton.layout();
        for &b in active_bones {
            let range = layout.bone_dofs(b);
            let start = self.vars.len();
            let coord = |dof: usize, scale: f64| Var {
                kind: VarKind::Coord { dof },
                bone: b,
                scale,
            };
            let push_chart = |vars: &mut Vec<Var>, chart: Chart, first: usize| {
                if chart == Chart::Quaternion {
                    vars.extend((0..3).map(|axis| Var {
                        kind: VarKind::Tangent { chart: first, axis },
                        bone: b,
                        scale: 1.0,
                    }));
                } else {
                    vars.extend((first..first + chart.len()).map(|d| coord(d, 1.0)));
                }
            };
            match &skeleton.bones()[b].joint {
                Joint::Fixed => {}
                Joint::Slider { .. } => self.vars.push(coord(range.start, length)),
                Joint::Hinge { .. } => self.vars.push(coord(range.start, 1.0)),
                Joint::Ball { chart, .. } => push_chart(&mut self.vars, *chart, range.start),
                Joint::Free { chart } => {
                    self.vars
                        .extend((range.start..range.start + 3).map(|d| coord(d, length)));
                    push_chart(&mut self.vars, *chart, range.start + 3);
                }
            }
            if self.vars.len() > start {
                self.groups.push(Group {
                    bone: b,
                    start,
                    end: self.vars.len(),
                    dofs_start: range.start,
                    dofs_end: range.end,
                });
            }
        }
    }

    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    /// Writes how each unknown moves points at pose `q` (`world_from_bone` its FK) into
    /// `motions` (one per unknown).
    pub fn motions(
        &self,
        skeleton: &Skeleton,
        root: Affine3A,
        world_from_bone: &[Affine3A],
        q: &[f64],
        motions: &mut [Motion],
    ) {
        let mut joint_motions = [DofMotion::Translation(DVec3::ZERO); MAX_JOINT_DOFS];
        for group in &self.groups {
            let bone = &skeleton.bones()[group.bone];
            let coords = &q[group.dofs_start..group.dofs_end];
            let world_from_parent = bone.parent.map_or(root, |p| world_from_bone[p]);
            let world_from_joint = world_from_joint(bone, coords, world_from_parent);
            let (linear, origin) = (world_from_joint.matrix3, world_from_joint.translation);
            let inverse = linear.inverse();
            let rotation = |w: DVec3| Motion::Rotation {
                linear: linear * skew(w) * inverse,
                origin,
            };
            bone.joint.motions(coords, &mut joint_motions);
            let range = group.start..group.end;
            for (var, motion) in self.vars[range.clone()].iter().zip(&mut motions[range]) {
                *motion = match var.kind {
                    VarKind::Tangent { axis, .. } => rotation(DVec3::AXES[axis] * var.scale),
                    VarKind::Coord { dof } => match joint_motions[dof - group.dofs_start] {
                        DofMotion::Rotation(w) => rotation(w * var.scale),
                        DofMotion::Translation(a) => Motion::Translation(
                            world_from_parent.matrix3.as_dmat3() * a * var.scale,
                        ),
                    },
                };
            }
        }
    }

    /// Moves joint `g` by `delta` (one value per unknown, indexed like `self.vars`) from `q`,
    /// enforces its limits and writes its new coordinates into `out`; when `achieved` is given,
    /// writes there the change of each unknown that the limits let through.
    pub fn step_group(
        &self,
        skeleton: &Skeleton,
        g: usize,
        q: &[f64],
        delta: &[f64],
        out: &mut [f64; MAX_JOINT_DOFS],
        achieved: Option<&mut [f64]>,
    ) {
        let group = self.groups[g];
        let old = &q[group.dofs_start..group.dofs_end];
        let n = old.len();
        out[..n].copy_from_slice(old);
        let mut omega = DVec3::ZERO;
        let mut tangent_at = None;
        let range = group.start..group.end;
        for (var, &d) in self.vars[range.clone()].iter().zip(&delta[range.clone()]) {
            match var.kind {
                VarKind::Coord { dof } => out[dof - group.dofs_start] += d * var.scale,
                VarKind::Tangent { chart, axis } => {
                    omega[axis] = d;
                    tangent_at = Some(chart - group.dofs_start);
                }
            }
        }
        let old_quat = tangent_at
            .map(|k| DQuat::from_xyzw(old[k + 1], old[k + 2], old[k + 3], old[k]).normalize());
        if let (Some(k), Some(q0)) = (tangent_at, old_quat) {
            let turned = DQuat::from_scaled_axis(omega) * q0;
            let turned = if turned.dot(q0) < 0.0 {
                -turned
            } else {
                turned
            };
            out[k..k + 4].copy_from_slice(&[turned.w, turned.x, turned.y, turned.z]);
        }
        skeleton.bones()[group.bone]
            .joint
            .enforce_limits(&mut out[..n]);
        let Some(achieved) = achieved else { return };
        let achieved_omega = match (tangent_at, old_quat) {
            (Some(k), Some(q0)) => {
                let now = DQuat::from_xyzw(out[k + 1], out[k + 2], out[k + 3], out[k]);
                quat_to_rotvec(now * q0.conjugate())
            }
            _ => DVec3::ZERO,
        };
        for (var, a) in self.vars[range.clone()].iter().zip(&mut achieved[range]) {
            *a = match var.kind {
                VarKind::Coord { dof } => (out[dof - group.dofs_start] - q[dof]) / var.scale,
                VarKind::Tangent { axis, .. } => achieved_omega[axis],
            };
        }
    }

    /// Writes `q` moved by `delta` (every joint stepped and limited) into `q_out`.
    pub fn apply(&self, skeleton: &Skeleton, q: &[f64], delta: &[f64], q_out: &mut [f64]) {
        q_out.copy_from_slice(q);
        let mut coords = [0.0; MAX_JOINT_DOFS];
        for (g, group) in self.groups.iter().enumerate() {
            self.step_group(skeleton, g, q, delta, &mut coords, None);
            q_out[group.dofs_start..group.dofs_end]
                .copy_from_slice(&coords[..group.dofs_end - group.dofs_start]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, rigs};
    use glam::Vec3;

    /// Finite differences of the world point under each unknown, under a plain, a scaled and a
    /// mirrored root.
    fn check_columns(s: &Skeleton, q: &[f64], bone: usize, point: Vec3) {
        let active: Vec<usize> = (0..s.len()).collect();
        let mut vars = Vars::default();
        vars.build(s, &active, 1.0);
        let roots = [
            Affine3A::IDENTITY,
            Affine3A::from_scale(Vec3::splat(2.5)),
            Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        ];
        for root in roots {
            let mut world = vec![Affine3A::IDENTITY; s.len()];
            fk::forward(s, q, root, &mut world);
            let mut motions = vec![Motion::default(); vars.len()];
            vars.motions(s, root, &world, q, &mut motions);
            let p0 = world[bone].transform_point3(point).as_dvec3();
            let h = 1e-3;
            let mut delta = vec![0.0; vars.len()];
            let mut moved = q.to_vec();
            let mut moved_world = world.clone();
            let mut checked = 0;
            for v in 0..vars.len() {
                if !s.subtree(vars.vars[v].bone).contains(&bone) {
                    continue;
                }
                let mut numeric = DVec3::ZERO;
                let mut clamped = false;
                for sign in [1.0, -1.0] {
                    delta.fill(0.0);
                    delta[v] = sign * h;
                    let g = vars
                        .groups
                        .iter()
                        .position(|g| (g.start..g.end).contains(&v))
                        .unwrap();
                    let mut coords = [0.0; MAX_JOINT_DOFS];
                    let mut achieved = vec![0.0; vars.len()];
                    vars.step_group(s, g, q, &delta, &mut coords, Some(&mut achieved));
                    clamped |= (achieved[v] - delta[v]).abs() > 1e-9;
                    vars.apply(s, q, &delta, &mut moved);
                    fk::forward(s, &moved, root, &mut moved_world);
                    numeric +=
                        sign * moved_world[bone].transform_point3(point).as_dvec3() / (2.0 * h);
                }
                if clamped {
                    continue;
                }
                let analytic = motions[v].velocity(p0);
                assert!(
                    (numeric - analytic).length() < 2e-3 * analytic.length().max(1.0),
                    "unknown {v} root {root:?}: {numeric} vs {analytic}"
                );
                checked += 1;
            }
            assert!(checked >= 4, "only {checked} unknowns checked");
        }
    }

    #[test]
    fn columns_match_finite_differences_for_every_chart_and_root() {
        let s = rigs::tentacle();
        let mut q = s.rest_pose();
        for (i, v) in q.iter_mut().enumerate() {
            *v += 0.05 * ((i * 7 % 5) as f64 - 2.0);
        }
        crate::dofs::enforce_limits(s.layout(), s.bones(), &mut q);
        check_columns(&s, &q, s.bone_index("tip").unwrap(), Vec3::ZERO);
        let h = rigs::humanoid();
        let mut q = h.rest_pose();
        for (i, v) in q.iter_mut().enumerate() {
            *v += 0.1 * ((i * 5 % 7) as f64 - 3.0);
        }
        crate::dofs::enforce_limits(h.layout(), h.bones(), &mut q);
        check_columns(
            &h,
            &q,
            h.bone_index("hand_l").unwrap(),
            Vec3::new(0.09, 0.0, 0.0),
        );
        let a = rigs::arm();
        check_columns(
            &a,
            &a.rest_pose(),
            a.bone_index("tool").unwrap(),
            Vec3::ZERO,
        );
    }

    #[test]
    fn clamped_hinge_reports_what_got_through() {
        let s = rigs::humanoid();
        let elbow = s.bone_index("elbow_l").unwrap();
        let mut vars = Vars::default();
        vars.build(&s, &[elbow], 1.0);
        let q = s.rest_pose();
        let delta = [-0.3];
        let mut out = [0.0; MAX_JOINT_DOFS];
        let mut achieved = [1.0];
        vars.step_group(&s, 0, &q, &delta, &mut out, Some(&mut achieved));
        assert_eq!(out[0], 0.0);
        assert_eq!(achieved[0], 0.0);
    }
}
