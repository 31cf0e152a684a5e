//! The quaternion algebra page: the 1, i, j, k table; two rotations applied as q₁q₂ and q₂q₁ to
//! the model side by side (the lecture's puzzle); v' = q v q* step by step; and the 2D warm-up,
//! a unit complex number e^{iθ} rotating a point. The products come from the model
//! ([`rotation::unit_product`], [`rotation::sandwich_steps`], [`Complex`]).

use eframe::egui::{self, Color32, RichText, Stroke, Ui};
use glam::{Affine3A, DQuat, DVec2, DVec3, Mat4, Vec3};

use super::{LabBone, number_field, set_rotation};
use crate::app::command::Command;
use crate::app::panels::ViewContext;
use crate::app::render::Rgba;
use crate::app::viewport::lab_scene::LabScene;
use crate::model::lesson::Facts;
use crate::model::rotation::{self, Complex, Unit};

/// The colors of the q₁q₂ and q₂q₁ ghosts.
const PRODUCT_COLORS: [Rgba; 2] = [[0.3, 0.85, 1.0, 1.0], [1.0, 0.55, 0.2, 1.0]];

/// The algebra page's state.
#[derive(Clone, Debug)]
pub struct AlgebraLab {
    /// q₁ as (axis x, y, z, angle in degrees).
    pub q1: [f64; 4],
    /// q₂ as (axis x, y, z, angle in degrees).
    pub q2: [f64; 4],
    /// The vector of the sandwich.
    pub v: [f64; 3],
    /// The 2D warm-up's angles θ₁, θ₂ (degrees) and point (x, y).
    pub warm_up: [f64; 4],
}

impl Default for AlgebraLab {
    fn default() -> Self {
        AlgebraLab {
            q1: [1.0, 0.0, 0.0, 90.0],
            q2: [0.0, 1.0, 0.0, 90.0],
            v: [1.0, 0.0, 0.0],
            warm_up: [30.0, 45.0, 1.0, 0.0],
        }
    }
}

/// A quaternion from (axis, degrees).
fn quat_of(a: [f64; 4]) -> DQuat {
    rotation::axis_angle_to_quat(DVec3::new(a[0], a[1], a[2]), a[3].to_radians())
}

/// `q` as `w + xi + yj + zk` text.
pub fn quat_text(q: DQuat) -> String {
    let clean = |x: f64| if x.abs() < 5e-13 { 0.0 } else { x };
    format!(
        "{:.3} {:+.3}i {:+.3}j {:+.3}k",
        clean(q.w),
        clean(q.x),
        clean(q.y),
        clean(q.z)
    )
}

impl AlgebraLab {
    /// q₁ and q₂.
    pub fn pair(&self) -> (DQuat, DQuat) {
        (quat_of(self.q1), quat_of(self.q2))
    }

    /// Adds this page's facts for the lesson checks.
    pub fn facts(&self, facts: &mut Facts) {
        let (a, b) = self.pair();
        facts.products_differ = (a * b).dot(b * a).abs() < 1.0 - 1e-9;
    }

    /// Draws the page.
    pub fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        ui.heading("Quaternion algebra");
        table(ui);
        ui.separator();
        self.products(ui, view, out);
        ui.separator();
        self.sandwich(ui, view);
        ui.separator();
        self.warm_up(ui);
    }

    /// q₁q₂ vs q₂q₁.
    fn products(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        ui.strong("q₁q₂ ≠ q₂q₁");
        for (name, q) in [("q1", &mut self.q1), ("q2", &mut self.q2)] {
            ui.horizontal(|ui| {
                ui.label(name);
                for (i, part) in ["axis x", "axis y", "axis z", "angle"].iter().enumerate() {
                    let unit = if i == 3 { "°" } else { "" };
                    number_field(ui, &format!("{name} {part}"), &mut q[i], 2, unit);
                }
            });
        }
        let (a, b) = self.pair();
        let (ab, ba) = (a * b, b * a);
        ui.colored_label(
            color(PRODUCT_COLORS[0]),
            format!("q₁q₂ = {}", quat_text(ab)),
        );
        ui.colored_label(
            color(PRODUCT_COLORS[1]),
            format!("q₂q₁ = {}", quat_text(ba)),
        );
        let same = ab.dot(ba).abs() > 1.0 - 1e-9;
        ui.label(if same {
            "The same rotation: these two commute (same axis, or a half-turn pair)."
        } else {
            "Different rotations — the ghosts in the viewport disagree. Turning about x then y is \
             not turning about y then x: a number system for 3D rotations must not commute. In 2D \
             every rotation is about the same axis, so they commute, like complex numbers."
        });
        if let Some(bone) = super::lab_bone(view) {
            ui.horizontal(|ui| {
                if ui.button("Pose the bone: q₁q₂").clicked() {
                    out.push(set_rotation(view, &bone, ab, "Lab: q1 q2"));
                }
                if ui.button("Pose the bone: q₂q₁").clicked() {
                    out.push(set_rotation(view, &bone, ba, "Lab: q2 q1"));
                }
            });
        }
    }

    /// v' = q v q* with q the bone's rotation.
    fn sandwich(&mut self, ui: &mut Ui, view: &ViewContext) {
        ui.strong("v' = q v q*  (q: the bone's rotation)");
        ui.horizontal(|ui| {
            for (i, n) in ["v x", "v y", "v z"].into_iter().enumerate() {
                number_field(ui, n, &mut self.v[i], 2, "");
            }
        });
        let q = super::lab_bone(view).map_or(DQuat::IDENTITY, |b| b.rotation);
        let v = DVec3::from_array(self.v);
        let steps = rotation::sandwich_steps(q, v);
        ui.monospace(format!("q      = {}", quat_text(q)));
        ui.monospace(format!(
            "v      = {}",
            quat_text(DQuat::from_xyzw(v.x, v.y, v.z, 0.0))
        ));
        ui.monospace(format!("q v    = {}", quat_text(steps.qv)));
        ui.label(
            RichText::new(format!(
                "   a full quaternion: scalar part {:.3} = −u·v",
                steps.qv.w
            ))
            .small(),
        );
        ui.monospace(format!("q v q* = {}", quat_text(steps.result)));
        ui.label(
            RichText::new(format!(
                "   pure imaginary again (scalar {:.1e}): the rotated vector",
                steps.result.w
            ))
            .small()
            .color(Color32::from_rgb(90, 220, 120)),
        );
    }

    /// The 2D warm-up: z₁ = e^{iθ₁}, z₂ = e^{iθ₂} rotating a point; angles add; z₁z₂ = z₂z₁.
    fn warm_up(&mut self, ui: &mut Ui) {
        ui.strong("Warm-up in 2D: z = cos θ + i sin θ rotates v = x + iy to z v");
        ui.horizontal(|ui| {
            number_field(ui, "theta 1", &mut self.warm_up[0], 1, "°");
            number_field(ui, "theta 2", &mut self.warm_up[1], 1, "°");
            number_field(ui, "point x", &mut self.warm_up[2], 2, "");
            number_field(ui, "point y", &mut self.warm_up[3], 2, "");
        });
        let z1 = Complex::from_angle(self.warm_up[0].to_radians());
        let z2 = Complex::from_angle(self.warm_up[1].to_radians());
        let v = DVec2::new(self.warm_up[2], self.warm_up[3]);
        let p = z1 * z2;
        ui.label(format!(
            "z₁z₂ = {:.3} {:+.3}i: angle {:.1}° = θ₁ + θ₂; z₂z₁ is the same (2D rotations commute)",
            p.re,
            p.im,
            p.angle().to_degrees()
        ));
        let size = 180.0;
        let (rect, _) = ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::hover());
        let painter = ui.painter_at(rect);
        let c = rect.center();
        let scale = size * 0.4 / v.length().max(1e-9) as f32;
        let to = |w: DVec2| c + egui::vec2(w.x as f32, -w.y as f32) * scale;
        painter.circle_stroke(
            c,
            v.length() as f32 * scale,
            Stroke::new(1.0, Color32::GRAY),
        );
        for (w, col, label) in [
            (v, Color32::WHITE, "v"),
            (z1.rotate(v), color(PRODUCT_COLORS[0]), "z₁v"),
            (p.rotate(v), color(PRODUCT_COLORS[1]), "z₁z₂v"),
        ] {
            painter.line_segment([c, to(w)], Stroke::new(2.0, col));
            painter.circle_filled(to(w), 4.0, col);
            painter.text(
                to(w),
                egui::Align2::LEFT_BOTTOM,
                label,
                egui::FontId::proportional(13.0),
                col,
            );
        }
    }

    /// The q₁q₂ and q₂q₁ ghosts beside the bone.
    pub fn draw(&self, view: &ViewContext, bone: &LabBone, scene: &mut LabScene) {
        let b = &view.document.skeleton.bones()[bone.bone];
        let (a, c) = self.pair();
        let side = Vec3::Z * bone.length * 1.4;
        for (k, (q, tag)) in [(a * c, "q₁q₂"), (c * a, "q₂q₁")].into_iter().enumerate() {
            let shift = if k == 0 { -side } else { side };
            let world = Affine3A::from_translation(shift)
                * bone.world_from_joint
                * Affine3A::from_quat(q.as_quat())
                * Affine3A::from_scale(b.scale);
            scene.overlay.octahedral_bone_outline(
                &Mat4::from(world),
                Vec3::ZERO,
                b.tail,
                PRODUCT_COLORS[k],
                2.5,
            );
            scene.tags.push((world.transform_point3(b.tail), tag));
        }
    }
}

/// The 1, i, j, k table.
fn table(ui: &mut Ui) {
    ui.strong("i² = j² = k² = ijk = −1   (row × column)");
    egui::Grid::new("ossa.lab.table")
        .striped(true)
        .min_col_width(34.0)
        .show(ui, |ui| {
            ui.label("");
            for u in Unit::ALL {
                ui.strong(u.symbol());
            }
            ui.end_row();
            for a in Unit::ALL {
                ui.strong(a.symbol());
                for b in Unit::ALL {
                    let (sign, u) = rotation::unit_product(a, b);
                    let text = format!("{}{}", if sign < 0.0 { "−" } else { "" }, u.symbol());
                    let col = if sign < 0.0 {
                        Color32::from_rgb(255, 140, 120)
                    } else {
                        ui.visuals().text_color()
                    };
                    ui.colored_label(col, text);
                }
                ui.end_row();
            }
        });
}

/// An [`Rgba`] as an egui color.
fn color(c: Rgba) -> Color32 {
    super::comparator::color32(c)
}
