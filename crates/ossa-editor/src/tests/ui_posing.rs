//! The IK layer, Bake IK and the pose library in the editor, driven by accessible labels; the
//! assertions read the document and the shown bone transforms.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;

use crate::app::OssaApp;
use crate::app::command::Command;
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use ossa_model::animation::{AnimationEdit, KeyMode};
use ossa_model::edit::EditCommand;
use ui_support::{bone, dof};

fn edit(h: &mut Harness<'static, OssaApp>, e: EditCommand) {
    h.state_mut().queue(Command::Edit(e));
    h.run();
}

fn set_time(h: &mut Harness<'static, OssaApp>, time: f64) {
    edit(h, EditCommand::Animation(AnimationEdit::SetTime { time }));
}

/// The humanoid with a clip whose hip bobs 10 cm down and up over one second, both feet pinned
/// at frame 0 (pinned with P, as a user does).
fn bobbing() -> Harness<'static, OssaApp> {
    let mut h = Harness::builder()
        .with_size(ui_support::SIZE)
        .with_max_steps(16)
        .allow_missing_glyphs()
        .build_eframe(|cc| OssaApp::from_creation_context(cc, crate::app::AppConfig::default()));
    h.run();
    let ty = dof(h.state(), "hip.ty");
    let rest = h.state().editor().document().pose[ty];
    for (time, value) in [(0.0, rest), (0.5, rest - 0.1), (1.0, rest)] {
        set_time(&mut h, time);
        edit(
            &mut h,
            EditCommand::SetCoordinate {
                dof: ty,
                value,
                clamp: true,
            },
        );
        edit(
            &mut h,
            EditCommand::Animation(AnimationEdit::InsertKeys {
                time,
                dofs: vec![ty],
                mode: KeyMode::Nearest,
            }),
        );
    }
    set_time(&mut h, 0.0);
    for foot in ["foot_l", "foot_r"] {
        let b = bone(h.state(), foot);
        h.state_mut().queue(Command::Select(Some(b)));
        h.run();
        h.key_press(egui::Key::P);
        h.run();
    }
    h
}

/// The shown world origin of `name`.
fn shown(h: &Harness<'static, OssaApp>, name: &str) -> glam::Vec3 {
    glam::Vec3::from(h.state().world_from_bone()[bone(h.state(), name)].translation)
}

/// Largest distance of the feet from `pins` over every frame of the clip.
fn drift(h: &mut Harness<'static, OssaApp>, pins: [glam::Vec3; 2]) -> f32 {
    let mut worst = 0.0_f32;
    for frame in 0..=30 {
        set_time(h, f64::from(frame) / 30.0);
        for (foot, pin) in ["foot_l", "foot_r"].into_iter().zip(pins) {
            worst = worst.max(shown(h, foot).distance(pin));
        }
    }
    worst
}

/// Drags the slider labelled `label` to its left or right end (with the timeline hidden, so
/// that the IK panel has the window's height).
fn drag_slider_to_end(h: &mut Harness<'static, OssaApp>, label: &str, right: bool) {
    h.state_mut().queue(Command::ToggleTimeline);
    h.run();
    h.get_by_label(label).scroll_to_me();
    h.run();
    let rect = h.get_by_label(label).rect();
    let start = egui::pos2(rect.left() + 0.5 * rect.width(), rect.center().y);
    let end = if right {
        egui::pos2(rect.right() + 200.0, start.y)
    } else {
        egui::pos2(rect.left() - 200.0, start.y)
    };
    h.hover_at(start);
    h.drag_at(start);
    h.step();
    for i in 1..=5 {
        h.hover_at(start + (end - start) * (i as f32 / 5.0));
        h.step();
    }
    h.drop_at(end);
    h.run();
    h.state_mut().queue(Command::ToggleTimeline);
    h.run();
}

#[test]
fn pinned_feet_hold_during_playback_and_the_weight_slider_lets_the_animation_through() {
    let mut h = bobbing();
    let pins = [shown(&h, "foot_l"), shown(&h, "foot_r")];
    assert_eq!(h.state().editor().document().ik_layer.targets.len(), 2);
    let worst = drift(&mut h, pins);
    assert!(
        worst < 1e-3,
        "pinned feet drifted {worst} m while scrubbing"
    );
    let hip_low = {
        set_time(&mut h, 0.5);
        shown(&h, "hip").y
    };
    assert!((pins[0].y + 0.85 - hip_low).abs() < 0.2, "the hip bobs");
    let steps = h.state().editor().undo_len();
    drag_slider_to_end(&mut h, "foot_l weight", false);
    let doc = h.state().editor().document();
    assert_eq!(doc.ik_layer.targets[0].weight, 0.0);
    assert_eq!(doc.ik_layer.targets[1].weight, 1.0);
    assert_eq!(
        h.state().editor().undo_len(),
        steps + 1,
        "one drag, one step"
    );
    // At weight 0 the left foot follows the hip down 10 cm; the right one still holds.
    set_time(&mut h, 0.5);
    let left = shown(&h, "foot_l");
    assert!(
        (pins[0].y - 0.1 - left.y).abs() < 1e-4,
        "left foot at {left}"
    );
    assert!(shown(&h, "foot_r").distance(pins[1]) < 1e-3);
    drag_slider_to_end(&mut h, "foot_l weight", true);
    assert_eq!(
        h.state().editor().document().ik_layer.targets[0].weight,
        1.0
    );
    assert!(
        shown(&h, "foot_l").distance(pins[0]) < 1e-3,
        "shown again at once"
    );
}

#[test]
fn bake_ik_writes_keys_that_hold_the_feet_without_the_targets() {
    let mut h = bobbing();
    let pins = [shown(&h, "foot_l"), shown(&h, "foot_r")];
    h.get_by_label("Bake IK").scroll_to_me();
    h.run();
    h.get_by_label("Bake IK").click();
    h.run();
    assert_eq!(
        h.state().status(),
        // Pins hold the feet's orientation too, so the ankles are baked with the legs.
        Some("Baked IK into 434 keys on 6 bones, frames 0–30")
    );
    assert_eq!(h.state().editor().undo_label(), Some("Bake IK"));
    h.get_by_label("Clear IK targets").click();
    h.run();
    let doc = h.state().editor().document();
    assert!(doc.ik_layer.targets.is_empty() && doc.pins.is_empty());
    let worst = drift(&mut h, pins);
    assert!(worst < 1e-3, "baked feet drifted {worst} m");
}

#[test]
fn the_pose_library_saves_applies_blends_and_mirrors() {
    let mut h = ui_support::humanoid();
    h.run();
    let elbow_l = dof(h.state(), "elbow_l.angle");
    let elbow_r = dof(h.state(), "elbow_r.angle");
    let shoulder_z = dof(h.state(), "shoulder_l.z");
    edit(
        &mut h,
        EditCommand::SetCoordinate {
            dof: elbow_l,
            value: 1.2,
            clamp: true,
        },
    );
    edit(
        &mut h,
        EditCommand::SetCoordinate {
            dof: shoulder_z,
            value: 0.8,
            clamp: true,
        },
    );
    let posed = h.state().editor().document().pose.clone();
    h.get_by_label("Edit").click();
    h.run();
    h.get_by_label("Pose library").click();
    h.run();
    h.get_by_label("pose name").click();
    h.run();
    h.get_by_label("pose name").type_text("reach");
    h.run();
    h.get_by_label("Save pose").click();
    h.run();
    let doc = h.state().editor().document();
    assert_eq!(doc.poses.len(), 1);
    assert_eq!(doc.poses[0].name, "reach");
    h.state_mut().queue(Command::ResetPose);
    h.run();
    h.get_by_label("Apply reach").click();
    h.run();
    assert_eq!(h.state().editor().document().pose, posed);
    assert_eq!(h.state().editor().undo_label(), Some("Apply pose 'reach'"));
    h.state_mut().queue(Command::ResetPose);
    h.run();
    h.get_by_label("Mirrored").click();
    h.run();
    h.get_by_label("Apply reach").click();
    h.run();
    let pose = &h.state().editor().document().pose;
    assert!(
        (pose[elbow_r] - 1.2).abs() < 1e-9,
        "the right elbow bends: {}",
        pose[elbow_r]
    );
    assert_eq!(pose[elbow_l], 0.0, "the left arm stays at rest");
    h.get_by_label("Delete reach").click();
    h.run();
    assert!(h.state().editor().document().poses.is_empty());
    assert!(h.state_mut().editor().undo_len() > 0);
}
