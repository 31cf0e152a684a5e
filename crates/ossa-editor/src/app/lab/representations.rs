//! One rotation, five representations, edit any: Euler angles (any of the 24 conventions, both
//! solutions, lock flagged), the quaternion with a q/−q toggle, axis–angle, rotation vector and
//! the 3×3 matrix with det and ‖RᵀR − I‖. A typed matrix that is not a rotation is held here and
//! offered two repairs side by side: polar decomposition and Gram–Schmidt.

use eframe::egui::{self, Color32, RichText, Ui};
use glam::{DMat3, DQuat, DVec3};

use super::{LabBone, number_field, set_coords, set_rotation};
use crate::app::command::Command;
use crate::app::panels::ViewContext;
use crate::app::panels::gimbal::{GimbalState, gimbal_state};
use crate::model::joint::Chart;
use crate::model::lesson::Facts;
use crate::model::rotation::{self, EulerOrder};

/// How far from a rotation a typed matrix may be and still be taken as one.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// The representations page's state.
#[derive(Clone, Debug, Default)]
pub struct RepresentationsLab {
    /// The Euler convention shown (the joint's own when `None`, ZYX on other charts).
    pub order: Option<EulerOrder>,
    /// Show the quaternion as −q (same rotation, other numbers) on charts that do not store q.
    pub negated: bool,
    /// A typed matrix that is not a rotation, waiting for a repair.
    pub typed: Option<DMat3>,
}

/// The other Euler solution of the same rotation: Tait–Bryan `(a + π, π − b, c + π)`, proper
/// `(a + π, −b, c + π)`, wrapped to (−π, π].
pub fn other_euler_solution(order: EulerOrder, angles: [f64; 3]) -> [f64; 3] {
    let pi = std::f64::consts::PI;
    let middle = if order.is_proper() {
        -angles[1]
    } else {
        pi - angles[1]
    };
    [
        rotation::wrap_to_pi(angles[0] + pi),
        rotation::wrap_to_pi(middle),
        rotation::wrap_to_pi(angles[2] + pi),
    ]
}

/// The two repairs of a matrix that is not a rotation, and how they differ.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Repairs {
    /// The closest rotation (polar decomposition).
    pub polar: Option<DMat3>,
    /// Gram–Schmidt on the columns x, y, z.
    pub gram_schmidt: Option<DMat3>,
    /// The angle between the two repairs, radians (when both exist).
    pub disagreement: Option<f64>,
}

/// Both repairs of `m`.
pub fn repairs(m: DMat3) -> Repairs {
    let polar = rotation::orthonormalize_polar(m);
    let gram_schmidt = rotation::orthonormalize_gram_schmidt(m);
    let disagreement = polar.zip(gram_schmidt).map(|(p, g)| {
        DQuat::from_mat3(&p)
            .angle_between(DQuat::from_mat3(&g))
            .abs()
    });
    Repairs {
        polar,
        gram_schmidt,
        disagreement,
    }
}

impl RepresentationsLab {
    /// Adds this page's facts for the lesson checks.
    pub fn facts(&self, facts: &mut Facts) {
        facts.typed_matrix_pending = self.typed.is_some();
    }

    /// Draws the page.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: Option<&LabBone>,
        out: &mut Vec<Command>,
    ) {
        let Some(bone) = bone else {
            ui.label("Select a ball joint (or open builtin:gimbal).");
            return;
        };
        let q = bone.rotation;
        ui.heading("One rotation, five representations");
        ui.label(
            RichText::new("Edit any field: the others and the bone follow.")
                .small()
                .weak(),
        );
        self.euler(ui, view, bone, q, out);
        ui.separator();
        self.quaternion(ui, view, bone, q, out);
        ui.separator();
        axis_angle(ui, view, bone, q, out);
        ui.separator();
        rotation_vector(ui, view, bone, q, out);
        ui.separator();
        self.matrix(ui, view, bone, q, out);
    }

    /// The Euler angles in the chosen convention, both solutions.
    fn euler(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: &LabBone,
        q: DQuat,
        out: &mut Vec<Command>,
    ) {
        let order = self.order.or(bone.euler_order()).unwrap_or(EulerOrder::ZYX);
        ui.horizontal(|ui| {
            egui::ComboBox::from_label("Euler convention")
                .selected_text(order.name())
                .show_ui(ui, |ui| {
                    for o in EulerOrder::ALL {
                        if ui.selectable_label(o == order, o.name()).clicked() {
                            self.order = Some(o);
                        }
                    }
                });
        });
        // On the joint's own chart, show its coordinates (they may be the other solution).
        let principal = match bone.chart {
            Chart::Euler { order: own } if own == order => {
                let c = bone.coords(view);
                [c[0], c[1], c[2]]
            }
            _ => rotation::quat_to_euler(order, q).angles,
        };
        let state = gimbal_state(order, principal);
        let letters = Chart::Euler { order }.coordinate_names();
        let mut angles = principal.map(f64::to_degrees);
        let mut changed = false;
        ui.horizontal(|ui| {
            for (i, a) in angles.iter_mut().enumerate() {
                changed |= number_field(ui, &format!("Euler {}", letters[i]), a, 2, "°");
            }
        });
        if changed {
            let rad = angles.map(f64::to_radians);
            out.push(self.euler_edit(view, bone, order, rad));
        }
        let other = other_euler_solution(order, principal);
        ui.horizontal(|ui| {
            ui.label(format!(
                "Other solution: ({:.1}°, {:.1}°, {:.1}°)",
                other[0].to_degrees(),
                other[1].to_degrees(),
                other[2].to_degrees()
            ));
            if ui
                .button("Use it")
                .on_hover_text("The same rotation with the other angles")
                .clicked()
            {
                out.push(self.euler_edit(view, bone, order, other));
            }
        });
        match state {
            GimbalState::Free => {}
            GimbalState::Near(d) => {
                ui.colored_label(
                    Color32::from_rgb(240, 190, 60),
                    format!("Near gimbal lock ({d:.1}° away): the two solutions merge"),
                );
            }
            GimbalState::Locked => {
                ui.colored_label(
                    Color32::from_rgb(255, 110, 90),
                    "Gimbal lock: infinitely many solutions, only the sum (or difference) of \
                     the outer angles is defined",
                );
            }
        }
    }

    /// The edit for Euler `angles` in `order`: the coordinates themselves on the joint's own
    /// chart (so "Use it" really writes the other solution), else the rotation they give.
    fn euler_edit(
        &self,
        view: &ViewContext,
        bone: &LabBone,
        order: EulerOrder,
        angles: [f64; 3],
    ) -> Command {
        if bone.euler_order() == Some(order) {
            set_coords(view, bone, &angles, "Lab: Euler angles")
        } else {
            set_rotation(
                view,
                bone,
                rotation::euler_to_quat(order, angles),
                "Lab: Euler angles",
            )
        }
    }

    /// w, x, y, z and the q/−q toggle.
    fn quaternion(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: &LabBone,
        q: DQuat,
        out: &mut Vec<Command>,
    ) {
        // On the quaternion chart the stored numbers are shown as they are (either sign).
        let stored = match bone.chart {
            Chart::Quaternion => {
                let c = bone.coords(view);
                DQuat::from_xyzw(c[1], c[2], c[3], c[0])
            }
            _ if self.negated => -q,
            _ => q,
        };
        ui.horizontal(|ui| {
            ui.strong("Quaternion");
            ui.label(format!("|q| = {:.6}", stored.length()));
        });
        let mut wxyz = [stored.w, stored.x, stored.y, stored.z];
        let mut changed = false;
        ui.horizontal(|ui| {
            for (v, name) in wxyz.iter_mut().zip(["q w", "q x", "q y", "q z"]) {
                changed |= number_field(ui, name, v, 4, "");
            }
        });
        if changed {
            let typed = DQuat::from_xyzw(wxyz[1], wxyz[2], wxyz[3], wxyz[0]);
            if typed.length() > 1e-9 && typed.is_finite() {
                out.push(self.quaternion_edit(view, bone, typed.normalize()));
            }
        }
        if ui
            .button("q to −q")
            .on_hover_text("Negate all four numbers: q and −q are the same rotation")
            .clicked()
        {
            match bone.chart {
                Chart::Quaternion => {
                    let n = -stored;
                    out.push(set_coords(
                        view,
                        bone,
                        &[n.w, n.x, n.y, n.z],
                        "Lab: q to −q",
                    ));
                }
                _ => self.negated = !self.negated,
            }
        }
        ui.label(
            RichText::new("−q turns every vector exactly as q does: v' = (−q) v (−q)* = q v q*.")
                .small()
                .weak(),
        );
    }

    /// A typed quaternion: written as typed on the quaternion chart, else as its rotation.
    fn quaternion_edit(&self, view: &ViewContext, bone: &LabBone, q: DQuat) -> Command {
        match bone.chart {
            Chart::Quaternion => set_coords(view, bone, &[q.w, q.x, q.y, q.z], "Lab: quaternion"),
            _ => set_rotation(view, bone, q, "Lab: quaternion"),
        }
    }

    /// The matrix, its defect and, for a typed non-rotation, the two repairs.
    fn matrix(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: &LabBone,
        q: DQuat,
        out: &mut Vec<Command>,
    ) {
        ui.strong("Rotation matrix");
        let m = self.typed.unwrap_or_else(|| DMat3::from_quat(q));
        let mut cells = m.transpose().to_cols_array(); // row-major
        let mut changed = false;
        egui::Grid::new("ossa.lab.rep.matrix").show(ui, |ui| {
            for row in 0..3 {
                for col in 0..3 {
                    let name = format!("m{row}{col}");
                    changed |= number_field(ui, &name, &mut cells[row * 3 + col], 4, "");
                }
                ui.end_row();
            }
        });
        let defect = rotation::rotation_defect(m);
        ui.label(format!(
            "det = {:.6}    |R^T R − I| = {:.2e}",
            defect.determinant, defect.orthogonality_error
        ));
        if changed {
            let typed = DMat3::from_cols_array(&cells).transpose();
            if rotation::rotation_defect(typed).is_rotation(ROTATION_TOLERANCE) {
                self.typed = None;
                out.push(set_rotation(
                    view,
                    bone,
                    DQuat::from_mat3(&typed),
                    "Lab: matrix",
                ));
            } else {
                self.typed = Some(typed);
            }
        }
        if let Some(typed) = self.typed {
            self.repair_ui(ui, view, bone, typed, out);
        }
    }

    /// The two repairs side by side.
    fn repair_ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: &LabBone,
        typed: DMat3,
        out: &mut Vec<Command>,
    ) {
        ui.colored_label(
            Color32::from_rgb(255, 110, 90),
            "Not a rotation: the bone keeps its pose. Orthonormalize:",
        );
        let r = repairs(typed);
        ui.columns(2, |cols| {
            for (col, (name, fixed)) in cols
                .iter_mut()
                .zip([("Polar", r.polar), ("Gram–Schmidt", r.gram_schmidt)])
            {
                col.strong(name);
                match fixed {
                    Some(f) => {
                        matrix_text(col, f);
                        col.label(format!(
                            "moved |ΔM| = {:.3}",
                            rotation::frobenius_norm(f - typed)
                        ));
                        if col.button(format!("Use {name}")).clicked() {
                            self.typed = None;
                            out.push(set_rotation(
                                view,
                                bone,
                                DQuat::from_mat3(&f),
                                "Lab: orthonormalize",
                            ));
                        }
                    }
                    None => {
                        col.label("impossible (det ≤ 0 or singular)");
                    }
                }
            }
        });
        if let Some(d) = r.disagreement {
            ui.label(format!(
                "The two repairs differ by {:.2}°: polar is the closest rotation, Gram–Schmidt \
                 keeps the x column's direction.",
                d.to_degrees()
            ));
        }
        if ui.button("Discard the typed matrix").clicked() {
            self.typed = None;
        }
    }
}

/// A matrix as three rows of text.
fn matrix_text(ui: &mut Ui, m: DMat3) {
    for row in 0..3 {
        let r = m.row(row);
        ui.monospace(format!("{:7.3} {:7.3} {:7.3}", r.x, r.y, r.z));
    }
}

/// Axis and angle (degrees).
fn axis_angle(ui: &mut Ui, view: &ViewContext, bone: &LabBone, q: DQuat, out: &mut Vec<Command>) {
    let (axis, angle) = rotation::quat_to_axis_angle(q);
    ui.strong("Axis–angle");
    let mut v = [axis.x, axis.y, axis.z, angle.to_degrees()];
    let mut changed = false;
    ui.horizontal(|ui| {
        for (i, name) in ["axis x", "axis y", "axis z"].into_iter().enumerate() {
            changed |= number_field(ui, name, &mut v[i], 3, "");
        }
        changed |= number_field(ui, "angle", &mut v[3], 2, "°");
    });
    let axis = DVec3::new(v[0], v[1], v[2]);
    if changed && axis.length() > 1e-9 {
        let q = rotation::axis_angle_to_quat(axis, v[3].to_radians());
        out.push(set_rotation(view, bone, q, "Lab: axis–angle"));
    }
}

/// The rotation vector (radians).
fn rotation_vector(
    ui: &mut Ui,
    view: &ViewContext,
    bone: &LabBone,
    q: DQuat,
    out: &mut Vec<Command>,
) {
    let v = rotation::quat_to_rotvec(q);
    ui.horizontal(|ui| {
        ui.strong("Rotation vector");
        ui.label(format!(
            "(axis × angle, rad; |v| = {:.1}°)",
            v.length().to_degrees()
        ));
    });
    let mut c = [v.x, v.y, v.z];
    let mut changed = false;
    ui.horizontal(|ui| {
        for (i, name) in ["rotvec x", "rotvec y", "rotvec z"].into_iter().enumerate() {
            changed |= number_field(ui, name, &mut c[i], 4, "");
        }
    });
    if changed {
        let q = rotation::rotvec_to_quat(DVec3::from_array(c));
        out.push(set_rotation(view, bone, q, "Lab: rotation vector"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_other_euler_solution_is_the_same_rotation_for_every_order() {
        let angles = [0.4, 0.3, -1.2];
        for order in EulerOrder::ALL {
            let principal = rotation::quat_to_euler(order, rotation::euler_to_quat(order, angles));
            let other = other_euler_solution(order, principal.angles);
            let (a, b) = (
                rotation::euler_to_quat(order, principal.angles),
                rotation::euler_to_quat(order, other),
            );
            assert!(a.dot(b).abs() > 1.0 - 1e-12, "{order}");
            assert!(
                (other[1] - principal.angles[1]).abs() > 0.1,
                "{order}: a different middle angle"
            );
        }
    }

    #[test]
    fn polar_and_gram_schmidt_repair_a_sheared_matrix_differently() {
        let sheared = DMat3::from_cols(
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.6, 1.0, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
        );
        let r = repairs(sheared);
        let (p, g) = (r.polar.expect("polar"), r.gram_schmidt.expect("gs"));
        for m in [p, g] {
            assert!(rotation::rotation_defect(m).is_rotation(1e-12));
        }
        // Gram–Schmidt keeps the x column; polar is closer to the typed matrix.
        assert!((g.x_axis - DVec3::X).length() < 1e-12);
        assert!(rotation::frobenius_norm(p - sheared) < rotation::frobenius_norm(g - sheared));
        let d = r.disagreement.expect("both exist").to_degrees();
        assert!(d > 5.0 && d < 30.0, "{d}");
        // A singular matrix (½(I + R_z(180°)) exactly) has no repair.
        let half = DMat3::from_diagonal(DVec3::new(0.0, 0.0, 1.0));
        assert_eq!(repairs(half).polar, None);
        assert_eq!(repairs(half).gram_schmidt, None);
    }
}
