//! Viewport aids in the real editor (kittest): hovering a coordinate's slider highlights on its
//! bone the ring it turns or the arrow it moves along, with its value; the motion trail of the
//! selected bone is FK of the clip sampled per frame and follows edits of the keys.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::OssaApp;
use crate::app::command::Command;
use crate::app::viewport::gizmo::Handle;
use crate::app::viewport::hint::{CoordinateHint, Motion};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::{DQuat, Vec3};
use ossa_model::animation::{AnimationEdit, KeyMode};
use ossa_model::edit::EditCommand;
use ossa_model::fk;
use ui_support::{bone, dof};

fn set(h: &mut Harness<'static, OssaApp>, dof: usize, value: f64) {
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof,
            value,
            clamp: true,
        }));
}

/// The world rotation of `bone` at the pose `q`.
fn world_rotation(h: &Harness<'static, OssaApp>, q: &[f64], bone: usize) -> DQuat {
    let skeleton = &h.state().editor().document().skeleton;
    let (_, r, _) = fk::world_transforms(skeleton, q)[bone].to_scale_rotation_translation();
    r.as_dquat()
}

/// The coordinates of `bone`.
fn dofs_of(h: &Harness<'static, OssaApp>, bone: usize) -> std::ops::Range<usize> {
    h.state()
        .editor()
        .document()
        .skeleton
        .layout()
        .bone_dofs(bone)
}

/// Reveals `bone`'s rows, hovers the slider `label` and returns the viewport's highlight.
fn hover(h: &mut Harness<'static, OssaApp>, bone: &str, label: &str) -> CoordinateHint {
    ui_support::reveal(h, bone);
    ui_support::settle(h);
    h.get_by_label(label).hover();
    ui_support::settle(h);
    *h.state()
        .viewport()
        .coordinate_hint()
        .unwrap_or_else(|| panic!("hovering {label} highlights it"))
}

#[test]
fn hovering_a_coordinate_highlights_the_ring_or_arrow_it_drives_and_shows_its_value() {
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    // A bent shoulder: its middle Euler angle no longer turns about a joint-frame axis.
    let shoulder = bone(h.state(), "shoulder_l");
    let range = dofs_of(&h, shoulder);
    for (k, d) in range.clone().enumerate() {
        set(&mut h, d, [0.5, -0.6, 0.4][k]);
    }
    ui_support::settle(&mut h);
    for d in range.clone() {
        let name = h.state().editor().document().skeleton.layout().dofs()[d]
            .name
            .clone();
        let hint = hover(&mut h, "shoulder_l", &name);
        assert_eq!((hint.dof, hint.bone), (d, shoulder), "{name}");
        let Motion::Ring(axis) = hint.motion else {
            panic!("{name} turns the bone: {:?}", hint.motion)
        };
        // The axis the bone turns about in the world when this coordinate grows (FK).
        let q = h.state().editor().document().pose.clone();
        let mut moved = q.clone();
        moved[d] += 1e-4;
        let turn =
            world_rotation(&h, &moved, shoulder) * world_rotation(&h, &q, shoulder).inverse();
        let (fk_axis, angle) = turn.to_axis_angle();
        assert!(angle > 0.0);
        assert!(
            axis.dot(fk_axis.as_vec3()) > 0.999,
            "{name}: ring about {axis}, FK turns about {fk_axis}"
        );
        let value = q[d].to_degrees();
        assert_eq!(
            h.state().viewport().readout(),
            Some(format!("{name} {value:.1}°").as_str())
        );
    }
    // The root's height slider: the vertical arrow.
    let hint = hover(&mut h, "hip", "hip.ty");
    assert_eq!(hint.bone, bone(h.state(), "hip"));
    assert_eq!(hint.handle, Some(Handle::Arrow(1)));
    let Motion::Arrow(up) = hint.motion else {
        panic!("a translation moves along an arrow")
    };
    assert!(up.dot(Vec3::Y) > 0.9999, "{up}");
    assert!(
        h.state()
            .viewport()
            .readout()
            .is_some_and(|t| t.starts_with("hip.ty 0.950 m")),
        "{:?}",
        h.state().viewport().readout()
    );
    // A hinge: its one ring, the gizmo's when the bone is selected.
    let hint = hover(&mut h, "elbow_l", "elbow_l.angle");
    assert_eq!(hint.bone, bone(h.state(), "elbow_l"));
    assert_eq!(hint.handle, Some(Handle::Ring(0)));
    // Away from the rows: no highlight.
    h.hover_at(eframe::egui::pos2(800.0, 500.0));
    ui_support::settle(&mut h);
    assert!(h.state().viewport().coordinate_hint().is_none());
    assert!(h.state().viewport().readout().is_none());
}

#[test]
fn dragging_a_slider_keeps_its_ring_highlighted_when_the_pointer_leaves_the_row() {
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    ui_support::reveal(&mut h, "elbow_l");
    ui_support::settle(&mut h);
    let rect = h.get_by_label("elbow_l.angle").rect();
    let start = rect.center();
    h.hover_at(start);
    h.step();
    h.event(eframe::egui::Event::PointerButton {
        pos: start,
        button: eframe::egui::PointerButton::Primary,
        pressed: true,
        modifiers: eframe::egui::Modifiers::NONE,
    });
    h.step();
    for i in 1..=6 {
        h.hover_at(start + eframe::egui::vec2(8.0 * i as f32, 14.0 * i as f32));
        h.step();
    }
    h.step();
    let elbow = dof(h.state(), "elbow_l.angle");
    let hint = h.state().viewport().coordinate_hint().copied();
    assert_eq!(
        hint.map(|h| h.dof),
        Some(elbow),
        "still highlighted while dragging"
    );
    let value = h.state().editor().document().pose[elbow].to_degrees();
    assert!(value.abs() > 1.0, "the drag moved the elbow: {value}");
    assert_eq!(
        h.state().viewport().readout(),
        Some(format!("elbow_l.angle {value:.1}°").as_str())
    );
    h.event(eframe::egui::Event::PointerButton {
        pos: start + eframe::egui::vec2(48.0, 84.0),
        button: eframe::egui::PointerButton::Primary,
        pressed: false,
        modifiers: eframe::egui::Modifiers::NONE,
    });
    ui_support::settle(&mut h);
}

/// Keys `dofs` at `time` with the values `values` (through the editor's commands).
fn key(h: &mut Harness<'static, OssaApp>, time: f64, dofs: &[usize], values: &[f64]) {
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time },
    )));
    ui_support::settle(h);
    for (&d, &v) in dofs.iter().zip(values) {
        set(h, d, v);
    }
    ui_support::settle(h);
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::InsertKeys {
            time,
            dofs: dofs.to_vec(),
            mode: KeyMode::Exact,
        },
    )));
    ui_support::settle(h);
}

/// Checks the trail against FK of the clip sampled at every frame.
fn assert_trail_is_fk(h: &Harness<'static, OssaApp>, hand: usize) {
    let doc = h.state().editor().document();
    let clip = doc.clip.as_ref().expect("a clip");
    let trail = h.state().viewport().trail();
    let frames = (clip.duration * clip.frame_rate).round() as usize + 1;
    assert_eq!(trail.len(), frames);
    let tail = doc.skeleton.bones()[hand].tail;
    for s in trail {
        let q = clip.sample(&doc.pose, s.time);
        let expected = fk::world_transforms(&doc.skeleton, &q)[hand].transform_point3(tail);
        assert!(
            (s.position - expected).length() < 1e-5,
            "frame {}: {} vs {expected}",
            s.frame,
            s.position
        );
    }
}

#[test]
fn the_motion_trail_is_fk_of_the_clip_per_frame_and_follows_key_edits() {
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    let hand = bone(h.state(), "hand_l");
    let shoulder = bone(h.state(), "shoulder_l");
    let dofs: Vec<usize> = dofs_of(&h, shoulder).collect();
    key(&mut h, 0.0, &dofs, &[0.0, 0.0, 0.0]);
    key(&mut h, 0.5, &dofs, &[0.6, 0.2, 0.7]);
    key(&mut h, 1.0, &dofs, &[-0.3, 0.1, -0.5]);
    h.state_mut().queue(Command::Select(Some(hand)));
    ui_support::settle(&mut h);
    assert!(h.state().viewport().trail().is_empty(), "off by default");
    h.get_by_label("Trail").click();
    ui_support::settle(&mut h);
    assert!(h.state().viewport().options.trail);
    assert_trail_is_fk(&h, hand);
    let keyed: Vec<i64> = h
        .state()
        .viewport()
        .trail()
        .iter()
        .filter(|s| s.key)
        .map(|s| s.frame)
        .collect();
    assert_eq!(keyed, [0, 15, 30], "key frames are marked");
    let before = h.state().viewport().trail()[15].position;
    // Editing the middle key moves the trail at once.
    key(&mut h, 0.5, &dofs, &[-0.4, -0.3, 0.2]);
    assert_trail_is_fk(&h, hand);
    let after = h.state().viewport().trail()[15].position;
    assert!(after.distance(before) > 0.05, "{before} → {after}");
    // Another bone, another trail; the toggle turns it off.
    let foot = bone(h.state(), "foot_l");
    h.state_mut().queue(Command::Select(Some(foot)));
    ui_support::settle(&mut h);
    let trail = h.state().viewport().trail();
    assert!(trail.iter().all(|s| !s.key), "the foot has no keys");
    h.get_by_label("Trail").click();
    ui_support::settle(&mut h);
    assert!(h.state().viewport().trail().is_empty());
}
