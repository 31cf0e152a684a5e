//! The interpolation comparator: two or more key orientations (from the bone or typed), each
//! method's path of the bone tip on a sphere (colors and a legend), ghost bones of every method at
//! the same t, angular speed over t, matrix lerp's det and orthogonality over t (and the rank of
//! ½(R₁ + R₂) for a 180° pair), and the shortest-arc toggle. The samples come from the model's
//! [`InterpolationJob`]; nothing is interpolated here.

use eframe::egui::{self, Color32, RichText, Ui};
use glam::{Affine3A, DMat3, DQuat, Mat4, Vec3};

use super::{LabBone, number_field, set_rotation};
use crate::app::camera::Camera;
use crate::app::command::Command;
use crate::app::panels::ViewContext;
use crate::app::render::Rgba;
use crate::app::viewport::lab_scene::LabScene;
use crate::model::lesson::Facts;
use crate::model::rotation::{self, EulerOrder, InterpMethod, InterpSample, InterpolationJob};

/// Samples per path.
pub const STEPS: usize = 64;
/// Most keys the comparator takes.
pub const MAX_KEYS: usize = 6;

/// The methods in legend order, with their colors and legend names.
pub const METHODS: [(Method, &str, Rgba); 6] = [
    (Method::Euler, "Euler lerp", [1.0, 0.55, 0.2, 1.0]),
    (Method::Matrix, "matrix lerp", [0.95, 0.3, 0.9, 1.0]),
    (Method::Nlerp, "nlerp", [0.3, 0.85, 1.0, 1.0]),
    (Method::Slerp, "slerp (sin formula)", [0.4, 1.0, 0.45, 1.0]),
    (
        Method::SlerpPower,
        "slerp ((q₁q₀^-1)^t q₀)",
        [1.0, 1.0, 0.4, 1.0],
    ),
    (Method::Squad, "squad", [1.0, 0.45, 0.45, 1.0]),
];

/// A method of the comparator (Euler lerp takes the page's order).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Method {
    /// Euler lerp.
    Euler,
    /// Element-wise matrix lerp.
    Matrix,
    /// Normalized lerp.
    Nlerp,
    /// Slerp, sine formula.
    Slerp,
    /// Slerp, power formula.
    SlerpPower,
    /// Squad (3+ keys).
    Squad,
}

impl Method {
    /// The model's method, Euler lerp in `order`.
    pub fn interp(self, order: EulerOrder) -> InterpMethod {
        match self {
            Method::Euler => InterpMethod::Euler(order),
            Method::Matrix => InterpMethod::Matrix,
            Method::Nlerp => InterpMethod::Nlerp,
            Method::Slerp => InterpMethod::Slerp,
            Method::SlerpPower => InterpMethod::SlerpPower,
            Method::Squad => InterpMethod::Squad,
        }
    }
}

/// The comparator's state.
#[derive(Clone, Debug)]
pub struct ComparatorLab {
    /// The key orientations (joint rotations), first to last.
    pub keys: Vec<DQuat>,
    /// Which methods are shown (in [`METHODS`] order).
    pub shown: [bool; 6],
    /// The Euler order of Euler lerp.
    pub order: EulerOrder,
    /// Take the short way (flip keys into one hemisphere).
    pub shortest_arc: bool,
    /// The time of the ghost bones, 0..1.
    pub t: f64,
    /// Whether the ghosts play.
    pub playing: bool,
    jobs: Vec<InterpolationJob>,
    samples: Vec<Vec<InterpSample>>,
}

impl Default for ComparatorLab {
    fn default() -> Self {
        let to = rotation::euler_to_quat(
            EulerOrder::ZYX,
            [80f64.to_radians(), 60f64.to_radians(), 40f64.to_radians()],
        );
        ComparatorLab {
            keys: vec![DQuat::IDENTITY, to],
            shown: [true, true, true, true, true, false],
            order: EulerOrder::ZYX,
            shortest_arc: true,
            t: 0.5,
            playing: false,
            jobs: Vec::new(),
            samples: Vec::new(),
        }
    }
}

/// The rank of a 3×3 matrix (0..=3) with tolerance `tol` on the determinant, the column cross
/// products and the columns.
pub fn rank3(m: DMat3, tol: f64) -> usize {
    if m.determinant().abs() > tol {
        return 3;
    }
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    if [a.cross(b), b.cross(c), a.cross(c)]
        .iter()
        .any(|v| v.length() > tol)
    {
        return 2;
    }
    usize::from([a, b, c].iter().any(|v| v.length() > tol))
}

impl ComparatorLab {
    /// Re-samples every shown method into the reused buffers.
    pub fn update(&mut self) {
        self.jobs.resize_with(METHODS.len(), || {
            InterpolationJob::new(Vec::new(), InterpMethod::Slerp)
        });
        self.samples.resize_with(METHODS.len(), Vec::new);
        for (i, (method, _, _)) in METHODS.iter().enumerate() {
            let job = &mut self.jobs[i];
            job.keys.clear();
            job.keys.extend_from_slice(&self.keys);
            job.method = method.interp(self.order);
            job.shortest_arc = self.shortest_arc;
            if self.shown[i] && job.validate().is_ok() {
                job.run(STEPS, &mut self.samples[i]);
            } else {
                self.samples[i].clear();
            }
        }
    }

    /// The samples of method `i` (in [`METHODS`] order) as of the last update.
    pub fn samples(&self, i: usize) -> &[InterpSample] {
        self.samples.get(i).map_or(&[], Vec::as_slice)
    }

    /// Adds this page's facts for the lesson checks.
    pub fn facts(&self, facts: &mut Facts) {
        facts.comparator_keys = self.keys.len();
        facts.shortest_arc = self.shortest_arc;
        facts.comparator_angle = match self.keys.as_slice() {
            [a, b, ..] => Some(a.angle_between(*b)),
            _ => None,
        };
        facts.comparator_long_way =
            !self.shortest_arc && matches!(self.keys.as_slice(), [a, b, ..] if a.dot(*b) < 0.0);
        facts.methods_shown = METHODS
            .iter()
            .zip(self.shown)
            .filter(|(_, on)| *on)
            .map(|((m, _, _), _)| m.interp(self.order).name().to_string())
            .collect();
    }

    /// Draws the page.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: Option<&LabBone>,
        out: &mut Vec<Command>,
    ) {
        self.update();
        ui.heading("Interpolation comparator");
        self.keys_ui(ui, view, bone, out);
        ui.separator();
        self.methods_ui(ui);
        self.playback_ui(ui, view, bone, out);
        ui.separator();
        self.speed_plot(ui);
        self.matrix_plot(ui);
    }

    /// The keys: set from the bone, typed as Euler angles, added, removed; presets.
    fn keys_ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: Option<&LabBone>,
        out: &mut Vec<Command>,
    ) {
        let order = self.order;
        let mut remove = None;
        for k in 0..self.keys.len() {
            ui.horizontal(|ui| {
                ui.label(format!("key {k}"));
                let e = rotation::quat_to_euler(order, self.keys[k]).angles;
                let mut deg = e.map(f64::to_degrees);
                let mut changed = false;
                for (i, d) in deg.iter_mut().enumerate() {
                    changed |= number_field(ui, &format!("key {k} angle {}", i + 1), d, 1, "°");
                }
                if changed {
                    self.keys[k] = rotation::euler_to_quat(order, deg.map(f64::to_radians));
                }
                if let Some(b) = bone {
                    if ui
                        .small_button("from bone")
                        .on_hover_text("Take the bone's rotation as this key")
                        .clicked()
                    {
                        self.keys[k] = b.rotation;
                    }
                    if ui
                        .small_button("show")
                        .on_hover_text("Put the bone in this key's orientation")
                        .clicked()
                    {
                        out.push(set_rotation(view, b, self.keys[k], "Lab: show key"));
                    }
                }
                if self.keys.len() > 2 && ui.small_button("remove").clicked() {
                    remove = Some(k);
                }
            });
        }
        if let Some(k) = remove {
            self.keys.remove(k);
        }
        ui.horizontal_wrapped(|ui| {
            if self.keys.len() < MAX_KEYS && ui.button("Add key").clicked() {
                let last = self.keys.last().copied().unwrap_or(DQuat::IDENTITY);
                let next = bone
                    .map(|b| b.rotation)
                    .filter(|q| q.dot(last).abs() < 1.0 - 1e-9)
                    .unwrap_or(DQuat::from_rotation_y(1.0) * last);
                self.keys.push(next);
            }
            if ui
                .button("180° pair")
                .on_hover_text("Keys 180° apart: ½(R₁ + R₂) is not even invertible")
                .clicked()
            {
                self.keys = vec![
                    DQuat::IDENTITY,
                    DQuat::from_rotation_y(std::f64::consts::PI),
                ];
            }
            if ui
                .button("q₁ to −q₁")
                .on_hover_text("Negate the last key: the same orientation, the other hemisphere")
                .clicked()
                && let Some(last) = self.keys.last_mut()
            {
                *last = -*last;
            }
        });
    }

    /// Which methods, Euler order, shortest arc.
    fn methods_ui(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            for (i, (method, name, color)) in METHODS.iter().enumerate() {
                let text = RichText::new(*name).color(color32(*color));
                let enabled = *method != Method::Squad || self.keys.len() >= 3;
                ui.add_enabled(enabled, egui::Checkbox::new(&mut self.shown[i], text))
                    .on_disabled_hover_text("squad needs 3 or more keys");
            }
        });
        ui.horizontal(|ui| {
            egui::ComboBox::from_label("Euler lerp order")
                .selected_text(self.order.name())
                .show_ui(ui, |ui| {
                    for o in EulerOrder::ALL {
                        ui.selectable_value(&mut self.order, o, o.name());
                    }
                });
            ui.checkbox(&mut self.shortest_arc, "Shortest arc")
                .on_hover_text("Flip each key into its predecessor's hemisphere (q vs −q)");
        });
        if let Some(angle) = self.keys_angle() {
            let long = !self.shortest_arc && self.keys[0].dot(self.keys[1]) < 0.0;
            ui.label(format!(
                "Keys 0 and 1: {:.1}° apart; the quaternion methods turn {:.1}°{}",
                angle.to_degrees(),
                if long {
                    360.0 - angle.to_degrees()
                } else {
                    angle.to_degrees()
                },
                if long {
                    " — the long way round (q₀ and q₁ in opposite hemispheres)"
                } else {
                    ""
                }
            ));
        }
    }

    /// The angle between the first two keys (radians, 0..π).
    fn keys_angle(&self) -> Option<f64> {
        match self.keys.as_slice() {
            [a, b, ..] => Some(rotation::quat_to_axis_angle(*b * a.inverse()).1),
            _ => None,
        }
    }

    /// The t of the ghosts, play, and "pose the bone at t" for one method.
    fn playback_ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: Option<&LabBone>,
        out: &mut Vec<Command>,
    ) {
        ui.horizontal(|ui| {
            let play = if self.playing { "Pause" } else { "Play ghosts" };
            if ui.button(play).clicked() {
                self.playing = !self.playing;
            }
            ui.add(egui::Slider::new(&mut self.t, 0.0..=1.0).text("t"));
        });
        if self.playing {
            let dt = ui.input(|i| i.stable_dt).min(0.1) as f64;
            self.t = (self.t + dt * 0.4) % 1.0;
            ui.ctx().request_repaint();
        }
        if let Some(b) = bone {
            ui.horizontal_wrapped(|ui| {
                ui.label("Pose the bone at t by");
                for (i, (_, name, _)) in METHODS.iter().enumerate() {
                    if self.shown[i]
                        && !self.samples(i).is_empty()
                        && ui.small_button(*name).clicked()
                    {
                        let q = self.jobs[i].sample(self.t).quat;
                        out.push(set_rotation(view, b, q, "Lab: interpolate"));
                    }
                }
            });
        }
    }

    /// Angular speed over t, one line per method.
    fn speed_plot(&self, ui: &mut Ui) {
        ui.label(
            RichText::new(
                "Angular speed (rad per unit t): slerp flat, nlerp bulging, Euler uneven",
            )
            .small(),
        );
        super::lab_plot("ossa.lab.speed", 160.0)
            .x_axis_label("t")
            .show(ui, |plot| {
                for (i, (_, name, color)) in METHODS.iter().enumerate() {
                    let s = self.samples(i);
                    if s.is_empty() {
                        continue;
                    }
                    let points: egui_plot::PlotPoints =
                        s.iter().map(|x| [x.t, x.angular_speed]).collect();
                    plot.line(egui_plot::Line::new(*name, points).color(color32(*color)));
                }
            });
        let slerps = (self.samples(3), self.samples(4));
        if !slerps.0.is_empty() && slerps.0.len() == slerps.1.len() {
            let gap = slerps
                .0
                .iter()
                .zip(slerps.1)
                .map(|(a, b)| a.quat.angle_between(b.quat).abs())
                .fold(0.0, f64::max);
            ui.label(format!(
                "The two slerp formulas differ by at most {:.1e}°: one path, drawn twice.",
                gap.to_degrees()
            ));
        }
    }

    /// Matrix lerp's det and orthogonality error over t, and the rank of the halfway matrix.
    fn matrix_plot(&self, ui: &mut Ui) {
        let s = self.samples(1);
        if s.is_empty() {
            return;
        }
        ui.label(RichText::new("Matrix lerp: det and |R^T R − I| over t").small());
        super::lab_plot("ossa.lab.matrix", 130.0).show(ui, |plot| {
            let det: egui_plot::PlotPoints = s.iter().map(|x| [x.t, x.det]).collect();
            let err: egui_plot::PlotPoints =
                s.iter().map(|x| [x.t, x.orthogonality_error]).collect();
            plot.line(egui_plot::Line::new("det", det));
            plot.line(egui_plot::Line::new("|R^T R − I|", err));
        });
        if let [a, b, ..] = self.keys.as_slice() {
            let half = (DMat3::from_quat(*a) + DMat3::from_quat(*b)) * 0.5;
            let rank = rank3(half, 1e-9);
            let text = format!(
                "½(R₀ + R₁): det = {:.3}, rank {rank}{}",
                half.determinant(),
                if rank < 3 {
                    " — not a rotation, not even invertible"
                } else {
                    ""
                }
            );
            let color = if rank < 3 {
                Color32::from_rgb(255, 110, 90)
            } else {
                ui.visuals().text_color()
            };
            ui.colored_label(color, text);
        }
    }

    /// The sphere, every shown method's tip path, and the ghost bones at t.
    pub fn draw(
        &mut self,
        view: &ViewContext,
        bone: &LabBone,
        camera: &Camera,
        scene: &mut LabScene,
    ) {
        self.update();
        let (_, joint, center) = bone.world_from_joint.to_scale_rotation_translation();
        let b = &view.document.skeleton.bones()[bone.bone];
        let tail = b.tail;
        let radius = tail.length().max(0.05);
        draw_sphere(scene, center, radius, camera);
        let dir = tail.normalize_or(Vec3::X);
        for (i, (_, name, color)) in METHODS.iter().enumerate() {
            let samples = self.samples(i);
            let tip = |m: DMat3| center + joint * (m.as_mat3() * dir) * radius;
            for pair in samples.windows(2) {
                scene
                    .overlay
                    .wide_line(tip(pair[0].matrix), tip(pair[1].matrix), *color, 3.0);
            }
            if samples.is_empty() {
                continue;
            }
            let ghost = self.jobs[i].sample(self.t);
            let world = bone.world_from_joint
                * Affine3A::from_mat3(ghost.matrix.as_mat3())
                * Affine3A::from_scale(b.scale);
            scene.overlay.octahedral_bone_outline(
                &Mat4::from(world),
                Vec3::ZERO,
                tail,
                *color,
                2.0,
            );
            if let Some(end) = samples.last() {
                scene.tags.push((
                    tip(end.matrix) + joint * Vec3::Y * radius * 0.04 * i as f32,
                    name,
                ));
            }
        }
        for key in &self.keys {
            let at = center + joint * (key.as_quat() * dir) * radius;
            scene
                .overlay
                .circle(at, camera.back(), radius * 0.03, [1.0, 1.0, 1.0, 1.0], 2.5);
        }
    }
}

/// A wire sphere: three great circles and two latitudes, faint, depth-tested.
fn draw_sphere(scene: &mut LabScene, center: Vec3, radius: f32, camera: &Camera) {
    let faint = [0.8, 0.8, 0.85, 0.35];
    for normal in [Vec3::X, Vec3::Y, Vec3::Z] {
        scene.lines.circle(center, normal, radius, faint, 1.0);
    }
    for h in [-0.5f32, 0.5] {
        let r = radius * (1.0 - h * h).sqrt();
        scene
            .lines
            .circle(center + Vec3::Y * h * radius, Vec3::Y, r, faint, 1.0);
    }
    scene
        .overlay
        .circle(center, camera.back(), radius, [0.8, 0.8, 0.85, 0.5], 1.0);
}

/// An [`Rgba`] as an egui color.
pub fn color32(c: Rgba) -> Color32 {
    let [r, g, b, a] = c.map(|x| (x.clamp(0.0, 1.0) * 255.0) as u8);
    Color32::from_rgba_unmultiplied(r, g, b, a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn the_halfway_matrix_of_a_180_degree_pair_has_rank_one() {
        let a = DMat3::IDENTITY;
        let b = DMat3::from_rotation_y(std::f64::consts::PI);
        assert_eq!(rank3((a + b) * 0.5, 1e-9), 1);
        assert_eq!(rank3((a + DMat3::from_rotation_y(1.0)) * 0.5, 1e-9), 3);
        assert_eq!(rank3(DMat3::ZERO, 1e-9), 0);
        let flat = DMat3::from_cols(DVec3::X, DVec3::Y, DVec3::ZERO);
        assert_eq!(rank3(flat, 1e-9), 2);
    }
}
