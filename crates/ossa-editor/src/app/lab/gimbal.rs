//! The gimbal page: the three nested rings of the joint's Euler chart drawn in the viewport in
//! the chart's real order, a gauge of how many independent directions the three angles still
//! reach (3, then 2 in lock), and the "missing axis" challenge with the Euler rates a path through
//! the lock would need.

use eframe::egui::{self, Color32, RichText, Ui};
use glam::{DQuat, DVec3, Vec3};

use super::rings::{self, Ring};
use super::{LabBone, set_coords};
use crate::app::camera::Camera;
use crate::app::command::Command;
use crate::app::panels::ViewContext;
use crate::app::panels::gimbal::{GimbalState, gimbal_state};
use crate::app::render::{Rgba, palette};
use crate::app::viewport::lab_scene::LabScene;
use crate::model::edit::EditCommand;
use crate::model::joint::Chart;
use crate::model::rotation::{self, EulerOrder};

/// Ring radii, as fractions of the bone length: outer, middle, inner.
const RADII: [f32; 3] = [0.62, 0.5, 0.38];
/// The glow of rings about to coincide.
const NEAR: Rgba = [1.0, 0.75, 0.2, 1.0];
/// The glow of rings in lock.
const LOCKED: Rgba = [1.0, 0.35, 0.3, 1.0];
/// The missing axis.
const MISSING: Rgba = [0.95, 0.3, 1.0, 1.0];
/// The names of the rings' places.
const PLACES: [&str; 3] = ["outer", "middle", "inner"];
/// Ring tags: `TAGS[place][axis]`.
const TAGS: [[&str; 3]; 3] = [
    ["outer x", "outer y", "outer z"],
    ["middle x", "middle y", "middle z"],
    ["inner x", "inner y", "inner z"],
];
/// Samples of the rates plot.
const RATE_SAMPLES: usize = 121;

/// The gimbal page's state.
#[derive(Clone, Debug, Default)]
pub struct GimbalLab {
    /// The missing-axis challenge in progress.
    pub challenge: Option<Challenge>,
    /// The Euler order to go back to after the challenge switched the joint to quaternions.
    pub last_order: Option<EulerOrder>,
    rates: Vec<[f64; 4]>,
    rates_key: Option<(EulerOrder, [u64; 3])>,
}

/// The missing-axis challenge: turn the bone about the axis no ring provides.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Challenge {
    /// The joint rotation when the challenge started.
    pub start: DQuat,
    /// The missing axis, joint frame (unit).
    pub axis: DVec3,
}

impl Challenge {
    /// How far (radians) the joint has turned about the missing axis since the start: the angle
    /// of `rotation · start⁻¹` when its axis is within 25° of the missing one, else 0.
    pub fn progress(&self, rotation: DQuat) -> f64 {
        let turn = rotation * self.start.inverse();
        let (axis, angle) = rotation::quat_to_axis_angle(turn);
        if angle > 1e-6 && axis.dot(self.axis).abs() > 25f64.to_radians().cos() {
            angle
        } else {
            0.0
        }
    }
}

/// The color of coordinate axis `axis`.
pub fn axis_color(axis: usize) -> Rgba {
    [palette::AXIS_X, palette::AXIS_Y, palette::AXIS_Z][axis % 3]
}

/// The same color for egui.
fn axis_color32(axis: usize) -> Color32 {
    let [r, g, b, _] = axis_color(axis).map(|c| (c * 255.0) as u8);
    Color32::from_rgb(r, g, b)
}

/// The axis no ring provides in lock (joint frame): perpendicular to the outer and middle pivots.
pub fn missing_axis(rings: &[Ring; 3]) -> DVec3 {
    rings[0]
        .pivot
        .cross(rings[1].pivot)
        .normalize_or(rings[0].normal)
}

/// Whether ring `k` glows at gimbal state `state`: the outer and middle rings, which become one
/// plane in lock, from the moment the note under the sliders says "near".
pub fn ring_glow(k: usize, state: GimbalState) -> Option<Rgba> {
    match state {
        GimbalState::Free => None,
        _ if k == 2 => None,
        GimbalState::Near(_) => Some(NEAR),
        GimbalState::Locked => Some(LOCKED),
    }
}

/// Draws the rings of `bone`'s Euler chart (nothing on another chart).
pub fn draw_rings(view: &ViewContext, bone: &LabBone, camera: &Camera, scene: &mut LabScene) {
    let Some(order) = bone.euler_order() else {
        return;
    };
    let c = bone.coords(view);
    let angles = [c[0], c[1], c[2]];
    let rings = rings::gimbal_rings(order, angles);
    let state = gimbal_state(order, angles);
    let (_, joint, center) = bone.world_from_joint.to_scale_rotation_translation();
    let forward = camera.forward();
    for (k, ring) in rings.iter().enumerate() {
        let r = bone.length * RADII[k];
        let glow = ring_glow(k, state);
        let color = glow.unwrap_or(axis_color(ring.axis));
        let normal = joint * ring.normal.as_vec3();
        let width = if glow.is_some() { 6.0 } else { 3.5 };
        scene
            .overlay
            .front_circle((center, normal, r), color, width, forward);
        let pivot = joint * ring.pivot.as_vec3();
        // The pivot: bearings across the ring; the outer and inner pivots glow when they align.
        let pivot_glow = glow.is_some() || (k == 2 && state != GimbalState::Free);
        let pivot_color = if pivot_glow {
            color
        } else {
            axis_color(ring.axis)
        };
        let reach = r * 1.18;
        scene.overlay.wide_line(
            center - pivot * reach,
            center + pivot * reach,
            pivot_color,
            if pivot_glow { 3.0 } else { 1.5 },
        );
        scene
            .tags
            .push((center + pivot * reach, TAGS[k][ring.axis % 3]));
    }
    if state != GimbalState::Free {
        let axis = joint * missing_axis(&rings).as_vec3();
        draw_missing_axis(scene, center, axis, bone.length);
    }
}

/// The missing axis as a dashed line with a tag.
fn draw_missing_axis(scene: &mut LabScene, center: Vec3, axis: Vec3, length: f32) {
    let dashes = 12;
    let half = length * 0.8;
    for i in 0..dashes {
        let a = -half + 2.0 * half * i as f32 / dashes as f32;
        let b = a + half / dashes as f32;
        scene
            .overlay
            .wide_line(center + axis * a, center + axis * b, MISSING, 3.0);
    }
    scene.tags.push((center + axis * half, "missing axis"));
}

impl GimbalLab {
    /// Draws the page.
    pub fn ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: Option<&LabBone>,
        out: &mut Vec<Command>,
    ) {
        let Some(bone) = bone else {
            no_ball_joint(ui, out);
            return;
        };
        ui.heading("Gimbal rings");
        let name = &view.document.skeleton.bones()[bone.bone].name;
        let Some(order) = bone.euler_order() else {
            self.off_euler(ui, bone, name, out);
            return;
        };
        self.last_order = Some(order);
        order_picker(ui, bone, order, out);
        let c = bone.coords(view);
        let angles = [c[0], c[1], c[2]];
        legend(ui, order);
        angle_sliders(ui, view, bone, order, angles, out);
        gauge(ui, order, angles);
        self.challenge_ui(ui, view, bone, order, angles, out);
    }

    /// The joint is not on an Euler chart (the challenge may have switched it to quaternions).
    fn off_euler(&mut self, ui: &mut Ui, bone: &LabBone, name: &str, out: &mut Vec<Command>) {
        ui.label(format!(
            "{name} is on the {} chart: no gimbal, nothing locks.",
            crate::model::edit::chart_name(bone.chart)
        ));
        if let Some(ch) = &self.challenge {
            challenge_progress(ui, ch.progress(bone.rotation));
        }
        let order = self.last_order.unwrap_or(EulerOrder::ZYX);
        if ui
            .button(format!("Back to Euler {order}"))
            .on_hover_text("Switch the joint back to its Euler chart (the pose is kept)")
            .clicked()
        {
            out.push(Command::Edit(EditCommand::SetChart {
                bone: bone.bone,
                chart: Chart::Euler { order },
            }));
        }
    }

    /// The missing-axis challenge: start it at lock, check it, show the rates plot.
    fn challenge_ui(
        &mut self,
        ui: &mut Ui,
        view: &ViewContext,
        bone: &LabBone,
        order: EulerOrder,
        angles: [f64; 3],
        out: &mut Vec<Command>,
    ) {
        ui.separator();
        ui.heading("The missing axis");
        ui.label(
            "In lock the outer and inner rings turn about one line: no ring turns the bone about \
             the dashed axis. Try it with the three sliders — then switch to the quaternion chart \
             and drag the trackball.",
        );
        ui.horizontal(|ui| {
            if ui
                .button("Start the challenge")
                .on_hover_text("Put the joint in lock and show the missing axis")
                .clicked()
            {
                let mut locked = angles;
                locked[1] = lock_middle(order);
                let q = rotation::euler_to_quat(order, locked);
                self.challenge = Some(Challenge {
                    start: q,
                    axis: missing_axis(&rings::gimbal_rings(order, locked)),
                });
                out.push(set_coords(view, bone, &locked, "Lab: gimbal lock"));
            }
            if self.challenge.is_some()
                && ui
                    .button("Switch to quaternions")
                    .on_hover_text(
                        "Same pose, a chart with no lock: the gizmo's trackball turns it any way",
                    )
                    .clicked()
            {
                out.push(Command::Edit(EditCommand::SetChart {
                    bone: bone.bone,
                    chart: Chart::Quaternion,
                }));
            }
        });
        if let Some(ch) = &self.challenge {
            challenge_progress(ui, ch.progress(bone.rotation));
        }
        self.rates_plot(ui, order, angles);
    }

    /// The Euler rates a constant turn about the missing axis needs, through the lock.
    fn rates_plot(&mut self, ui: &mut Ui, order: EulerOrder, angles: [f64; 3]) {
        let key = (order, [angles[0].to_bits(), 0, angles[2].to_bits()]);
        if self.rates_key != Some(key) {
            self.rates_key = Some(key);
            rates_through_lock(order, angles, &mut self.rates);
        }
        ui.label(
            RichText::new(
                "Euler angle rates (°/s) needed to turn at 1 rad/s about the missing axis, \
                 along a path that passes about 1° from the lock at s = 0",
            )
            .small(),
        );
        let rates = &self.rates;
        super::lab_plot("ossa.lab.rates", 170.0)
            .x_axis_label("s (rad along the path)")
            .show(ui, |plot| {
                for (i, name) in ["angle 1", "angle 2", "angle 3"].into_iter().enumerate() {
                    let points: egui_plot::PlotPoints = rates
                        .iter()
                        .map(|r| [r[0], r[i + 1].to_degrees()])
                        .collect();
                    plot.line(egui_plot::Line::new(name, points));
                }
            });
    }
}

/// Asks for a ball joint.
fn no_ball_joint(ui: &mut Ui, out: &mut Vec<Command>) {
    ui.label("The lab needs a ball joint: select one, or open the gimbal rig.");
    if ui.button("Open builtin:gimbal").clicked() {
        out.push(Command::Open("builtin:gimbal".into()));
    }
}

/// The progress of the challenge.
fn challenge_progress(ui: &mut Ui, turned: f64) {
    let deg = turned.to_degrees();
    if deg >= CHALLENGE_DEGREES {
        ui.label(
            RichText::new(format!(
                "Done: turned {deg:.0}° about the missing axis — the quaternion chart has no lock."
            ))
            .color(Color32::from_rgb(90, 220, 120))
            .strong(),
        );
    } else {
        ui.label(format!(
            "Turned {deg:.0}° of {CHALLENGE_DEGREES:.0}° about the missing axis"
        ));
    }
}

/// How far the challenge asks to turn, degrees.
pub const CHALLENGE_DEGREES: f64 = 20.0;

/// The middle angle at which `order` locks (radians): +90° Tait–Bryan, 0 proper.
pub fn lock_middle(order: EulerOrder) -> f64 {
    let [a, b] = rotation::lock_middle_angle(order);
    if order.is_proper() { a } else { b }
}

/// The 24 conventions.
fn order_picker(ui: &mut Ui, bone: &LabBone, order: EulerOrder, out: &mut Vec<Command>) {
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("Convention")
            .selected_text(format!(
                "{order} ({})",
                if order.is_intrinsic() {
                    "intrinsic"
                } else {
                    "extrinsic"
                }
            ))
            .show_ui(ui, |ui| {
                for o in EulerOrder::ALL {
                    if ui.selectable_label(o == order, o.name()).clicked() && o != order {
                        out.push(Command::Edit(EditCommand::SetChart {
                            bone: bone.bone,
                            chart: Chart::Euler { order: o },
                        }));
                    }
                }
            });
    });
}

/// Which ring is which.
fn legend(ui: &mut Ui, order: EulerOrder) {
    let letters = ['x', 'y', 'z'];
    for (k, (axis, index)) in rings::nesting(order).into_iter().enumerate() {
        let role = match k {
            0 => "fixed in the parent, carries the other two",
            1 => "mounted in the outer ring",
            _ => "mounted in the middle ring, carries the bone",
        };
        ui.label(
            RichText::new(format!(
                "{} ring: {} (angle {}) — {role}",
                PLACES[k],
                letters[axis % 3],
                index + 1
            ))
            .color(axis_color32(axis)),
        );
    }
    if !order.is_intrinsic() {
        ui.label(
            RichText::new(format!(
                "Extrinsic (fixed axes): the last rotation is the outer ring — {order} is the \
                 same gimbal as intrinsic {}.",
                order.reversed()
            ))
            .small(),
        );
    }
}

/// One slider per ring, outer first.
fn angle_sliders(
    ui: &mut Ui,
    view: &ViewContext,
    bone: &LabBone,
    order: EulerOrder,
    angles: [f64; 3],
    out: &mut Vec<Command>,
) {
    let letters = ['x', 'y', 'z'];
    for (k, (axis, index)) in rings::nesting(order).into_iter().enumerate() {
        let mut deg = angles[index].to_degrees();
        let range = if index == 1 && !order.is_proper() {
            -90.0..=90.0
        } else {
            -180.0..=180.0
        };
        let label = format!("{} ring {}", PLACES[k], letters[axis % 3]);
        let r = ui.add(egui::Slider::new(&mut deg, range).suffix("°").text(&label));
        if r.drag_started() {
            out.push(Command::BeginGesture(format!("Drag {label}")));
        }
        if r.changed() {
            out.push(Command::Edit(EditCommand::SetCoordinate {
                dof: bone.dofs.start + index,
                value: deg.to_radians(),
                clamp: view.enforce_limits(),
            }));
        }
    }
    ui.horizontal(|ui| {
        let mut set_middle = |ui: &mut Ui, text: &str, value: f64| {
            if ui.button(text).clicked() {
                let mut a = angles;
                a[1] = value;
                out.push(set_coords(view, bone, &a, "Lab: middle angle"));
            }
        };
        set_middle(ui, "Lock it", lock_middle(order));
        set_middle(ui, "Near lock", lock_middle(order) - 5f64.to_radians());
        set_middle(ui, "Far from lock", lock_middle(order) - 60f64.to_radians());
    });
}

/// The reachable-directions gauge and the gimbal note (the same words as under the sliders).
fn gauge(ui: &mut Ui, order: EulerOrder, angles: [f64; 3]) {
    let directions = rotation::reachable_directions(order, angles, rotation::GIMBAL_LOCK_TOLERANCE);
    let closeness = rotation::lock_closeness(order, angles);
    ui.separator();
    let color = match directions {
        3 => Color32::from_rgb(90, 220, 120),
        _ => Color32::from_rgb(255, 110, 90),
    };
    ui.label(
        RichText::new(format!("Reachable directions: {directions} of 3"))
            .heading()
            .color(color),
    )
    .on_hover_text(
        "The rank of the angular-velocity Jacobian of the Euler map: how many independent \
         ways the three sliders can turn the bone from here",
    );
    ui.add(
        egui::ProgressBar::new(closeness as f32)
            .text(format!("lock closeness {:.0}%", closeness * 100.0))
            .fill(if closeness > 0.99 {
                Color32::from_rgb(200, 70, 60)
            } else {
                Color32::from_rgb(200, 150, 50)
            }),
    );
    let state = gimbal_state(order, angles);
    let names = Chart::Euler { order }.coordinate_names();
    crate::app::panels::gimbal::gimbal_note(ui, order, &names, state);
}

/// How far from lock (radians) the rates plot's path passes.
pub const PATH_MISS: f64 = 0.02;

/// Fills `out` with `[s, rate₁, rate₂, rate₃]` (radians per second per rad/s of turn) along the
/// path `exp(s ω̂) R₀`, R₀ [`PATH_MISS`] from the lock of `order` and ω̂ the missing axis there,
/// s in [−0.6, 0.6]: the rates peak near 1/`PATH_MISS` as the path passes the lock. Samples with
/// no finite rates (in lock) are left out.
pub fn rates_through_lock(order: EulerOrder, angles: [f64; 3], out: &mut Vec<[f64; 4]>) {
    out.clear();
    let mut locked = angles;
    locked[1] = lock_middle(order) - PATH_MISS;
    let at_lock = rotation::euler_to_quat(order, locked);
    let axis = missing_axis(&rings::gimbal_rings(order, locked));
    let mut reference = locked;
    for i in 0..RATE_SAMPLES {
        let s = -0.6 + 1.2 * i as f64 / (RATE_SAMPLES - 1) as f64;
        let q = rotation::axis_angle_to_quat(axis, s) * at_lock;
        let e = rotation::quat_to_euler_nearest(order, q, reference);
        reference = e.angles;
        // ω̂ is a fixed-frame (parent) angular velocity of 1 rad/s.
        if let Some(r) = rotation::euler_rates_for(order, e.angles, axis) {
            out.push([s, r.x, r.y, r.z]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rates_blow_up_where_the_path_passes_the_lock_for_every_order() {
        let mut out = Vec::new();
        for order in EulerOrder::ALL {
            rates_through_lock(order, [0.3, 0.0, -0.2], &mut out);
            let peak = |r: &[f64; 4]| r[1].abs().max(r[2].abs()).max(r[3].abs());
            let middle = out.iter().map(peak).fold(0.0, f64::max);
            let ends = peak(&out[0]).max(peak(&out[out.len() - 1]));
            assert!(
                middle > 10.0 && middle > 5.0 * ends,
                "{order}: {middle} vs {ends}"
            );
        }
    }
}
