//! The unknowns of a DLS step: one per coordinate of the active joints, except that a quaternion
//! chart (4 redundant numbers) gets 3 tangent unknowns, an angular velocity in the joint frame.
//! Translations are scaled by the chain length so that every unknown is dimensionless.

use glam::{DQuat, DVec3};

use crate::model::joint::{Chart, Joint, MAX_JOINT_DOFS};
use crate::model::rotation::quat_to_rotvec;
use crate::model::skeleton::Skeleton;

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
            let coord = |dof: usize, scale: f64| Var { kind: VarKind::Coord { dof }, scale };
            let mut push_chart = |vars: &mut Vec<Var>, chart: Chart, first: usize| {
                if chart == Chart::Quaternion {
                    vars.extend((0..3).map(|axis| Var { kind: VarKind::Tangent { chart: first, axis }, scale: 1.0 }));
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
                    self.vars.extend((range.start..range.start + 3).map(|d| coord(d, length)));
                    push_chart(&mut self.vars, *chart, range.start + 3);
                }
            }
            if self.vars.len() > start {
                self.groups.push(Group { bone: b, start, end: self.vars.len(), dofs_start: range.start, dofs_end: range.end });
            }
        }
    }

    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.vars.len()
    }

    /// The Jacobian column of unknown `v` from the per-coordinate columns `q_columns` at `q`.
    pub fn column(&self, v: usize, q: &[f64], q_columns: &[DVec3]) -> DVec3 {
        let var = self.vars[v];
        match var.kind {
            VarKind::Coord { dof } => q_columns[dof] * var.scale,
            VarKind::Tangent { chart, axis } => {
                // dq = ½ (0, e) ⊗ q moves the quaternion by angular velocity e (joint frame).
                let (w, u) = (q[chart], DVec3::new(q[chart + 1], q[chart + 2], q[chart + 3]));
                let e = DVec3::AXES[axis];
                let c = w * e + e.cross(u);
                0.5 * (-e.dot(u) * q_columns[chart] + c.x * q_columns[chart + 1] + c.y * q_columns[chart + 2] + c.z * q_columns[chart + 3])
            }
        }
    }

    /// Moves joint `g` by `delta` (one value per unknown, indexed like `self.vars`) from `q`,
    /// enforces its limits and writes its new coordinates into `out`; when `achieved` is given,
    /// writes there the change of each unknown that the limits let through.
    pub fn step_group(&self, skeleton: &Skeleton, g: usize, q: &[f64], delta: &[f64], out: &mut [f64; MAX_JOINT_DOFS], achieved: Option<&mut [f64]>) {
        let group = self.groups[g];
        let old = &q[group.dofs_start..group.dofs_end];
        let n = old.len();
        out[..n].copy_from_slice(old);
        let mut omega = DVec3::ZERO;
        let mut tangent_at = None;
        for v in group.start..group.end {
            match self.vars[v].kind {
                VarKind::Coord { dof } => out[dof - group.dofs_start] += delta[v] * self.vars[v].scale,
                VarKind::Tangent { chart, axis } => {
                    omega[axis] = delta[v];
                    tangent_at = Some(chart - group.dofs_start);
                }
            }
        }
        let old_quat = tangent_at.map(|k| DQuat::from_xyzw(old[k + 1], old[k + 2], old[k + 3], old[k]).normalize());
        if let (Some(k), Some(q0)) = (tangent_at, old_quat) {
            let turned = DQuat::from_scaled_axis(omega) * q0;
            let turned = if turned.dot(q0) < 0.0 { -turned } else { turned };
            out[k..k + 4].copy_from_slice(&[turned.w, turned.x, turned.y, turned.z]);
        }
        skeleton.bones()[group.bone].joint.enforce_limits(&mut out[..n]);
        let Some(achieved) = achieved else { return };
        let achieved_omega = match (tangent_at, old_quat) {
            (Some(k), Some(q0)) => {
                let now = DQuat::from_xyzw(out[k + 1], out[k + 2], out[k + 3], out[k]);
                quat_to_rotvec(now * q0.conjugate())
            }
            _ => DVec3::ZERO,
        };
        for v in group.start..group.end {
            achieved[v] = match self.vars[v].kind {
                VarKind::Coord { dof } => (out[dof - group.dofs_start] - q[dof]) / self.vars[v].scale,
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
            q_out[group.dofs_start..group.dofs_end].copy_from_slice(&coords[..group.dofs_end - group.dofs_start]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::jacobian::position_jacobian;
    use crate::model::{fk, rigs};
    use glam::{Affine3A, Vec3};

    #[test]
    fn tangent_columns_match_finite_differences_of_the_step() {
        let s = rigs::tentacle();
        let mut q = s.rest_pose();
        for (i, v) in q.iter_mut().enumerate() {
            *v += 0.05 * ((i * 7 % 5) as f64 - 2.0);
        }
        crate::model::dofs::enforce_limits(s.layout(), s.bones(), &mut q);
        let active: Vec<usize> = (0..s.len()).collect();
        let mut vars = Vars::default();
        vars.build(&s, &active, 1.0);
        assert_eq!(vars.len(), 36);
        let tip = s.bone_index("tip").unwrap();
        let world = fk::world_transforms(&s, &q);
        let mut cols = vec![DVec3::ZERO; q.len()];
        position_jacobian(&s, &q, Affine3A::IDENTITY, &world, tip, Vec3::ZERO, &mut cols);
        let p0 = world[tip].translation.as_dvec3();
        let h = 1e-3;
        let mut delta = vec![0.0; vars.len()];
        let mut moved = q.clone();
        for v in [0, 4, 17, 35] {
            delta.fill(0.0);
            delta[v] = h;
            vars.apply(&s, &q, &delta, &mut moved);
            let p1 = fk::world_transforms(&s, &moved)[tip].translation.as_dvec3();
            let numeric = (p1 - p0) / h;
            let analytic = vars.column(v, &q, &cols);
            assert!((numeric - analytic).length() < 2e-3, "unknown {v}: {numeric} vs {analytic}");
        }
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
