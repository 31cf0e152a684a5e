//! The coordinates panel driven through the real editor: dragging a slider, typing values,
//! refusing NaN, undo/redo as one step per gesture.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use eframe::egui;
use egui_kittest::kittest::{NodeT, Queryable};
use ossa_model::fk::world_transforms;
use ui_support::{bone, dof, humanoid, notices, reveal, type_into};

#[test]
fn dragging_the_knee_slider_bends_the_knee_moves_the_foot_and_undo_restores_exactly() {
    let mut h = humanoid();
    let knee = dof(h.state(), "knee_l.angle");
    let foot = bone(h.state(), "foot_l");
    let rest_pose = h.state().editor().document().pose.clone();
    let rest_world = world_transforms(&h.state().editor().document().skeleton, &rest_pose);

    reveal(&mut h, "knee_l");
    assert_eq!(h.state().selection(), Some(bone(h.state(), "knee_l")));
    let rect = h.get_by_label("knee_l.angle").rect();
    let start = egui::pos2(rect.left() + 0.25 * rect.width(), rect.center().y);
    let end = egui::pos2(rect.left() + 0.6 * rect.width(), rect.center().y);
    h.hover_at(start);
    h.drag_at(start);
    for i in 1..=8 {
        h.hover_at(start + (end - start) * (i as f32 / 8.0));
    }
    h.drop_at(end);
    h.run();

    let app = h.state();
    let doc = app.editor().document();
    let bent = doc.pose[knee];
    assert!(
        bent > 0.3 && bent < 2.62,
        "knee angle after the drag: {bent}"
    );
    assert!(
        doc.pose
            .iter()
            .zip(&rest_pose)
            .enumerate()
            .all(|(i, (a, b))| i == knee || a == b),
        "only the knee moved"
    );
    assert_eq!(app.editor().undo_len(), 1, "one drag is one undo step");
    let world = app.world_from_bone();
    let moved = (world[foot].translation - rest_world[foot].translation).length();
    assert!(moved > 0.05, "the foot moved by {moved}");
    // FK of the app matches FK of the model for the same pose.
    let expected = world_transforms(&doc.skeleton, &doc.pose);
    assert!(world[foot].abs_diff_eq(expected[foot], 1e-6));

    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    let doc = h.state().editor().document();
    assert_eq!(doc.pose, rest_pose, "undo restores q exactly");
    assert_eq!(
        h.state().world_from_bone()[foot],
        rest_world[foot],
        "and the foot exactly"
    );
    assert!(!h.state().editor().is_modified());

    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    h.run();
    assert_eq!(
        h.state().editor().document().pose[knee],
        bent,
        "redo with Ctrl+Shift+Z"
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Y);
    h.run();
    assert_eq!(
        h.state().editor().document().pose[knee],
        bent,
        "redo with Ctrl+Y"
    );
}

#[test]
fn a_typed_value_is_applied_in_degrees_and_nan_is_refused_with_a_message() {
    let mut h = humanoid();
    let knee = dof(h.state(), "knee_l.angle");
    type_into(&mut h, "knee_l.angle", "45");
    let v = h.state().editor().document().pose[knee];
    assert!(
        (v - 45f64.to_radians()).abs() < 1e-9,
        "typed 45° became {v} rad"
    );

    let before = h.state().editor().document().pose.clone();
    let steps = h.state().editor().undo_len();
    type_into(&mut h, "knee_l.angle", "NaN");
    assert_eq!(
        h.state().editor().document().pose,
        before,
        "NaN is never applied"
    );
    assert_eq!(h.state().editor().undo_len(), steps);
    let messages = notices(h.state());
    assert!(
        messages
            .iter()
            .any(|m| m.contains("knee_l.angle") && m.contains("not a finite number")),
        "{messages:?}"
    );
    assert!(
        h.query_all_by_label_contains("not a finite number")
            .next()
            .is_some(),
        "the message is on screen"
    );
}

#[test]
fn limits_clamp_typed_values_and_reset_returns_to_rest() {
    let mut h = humanoid();
    let knee = dof(h.state(), "knee_l.angle");
    type_into(&mut h, "knee_l.angle", "200");
    let v = h.state().editor().document().pose[knee];
    assert!(
        (v - 150f64.to_radians()).abs() < 1e-9,
        "clamped to the 150° limit, got {}",
        v.to_degrees()
    );
    h.get_by_label("reset knee_l.angle").click();
    h.run();
    assert_eq!(h.state().editor().document().pose[knee], 0.0);
}

#[test]
fn every_coordinate_has_a_slider_labelled_with_its_name_in_layout_order() {
    let mut h = humanoid();
    let layout = h.state().editor().document().skeleton.layout().clone();
    let names: Vec<String> = h
        .state()
        .editor()
        .document()
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.clone())
        .collect();
    let mut seen = 0;
    for (b, name) in names.iter().enumerate() {
        let range = layout.bone_dofs(b);
        if range.is_empty() {
            continue;
        }
        reveal(&mut h, name);
        let mut last_y = h
            .get_by_label(&format!("{name} coordinates"))
            .rect()
            .bottom();
        for d in &layout.dofs()[range] {
            let node = h.get_by_label(&d.name);
            assert_eq!(
                node.accesskit_node().role(),
                egui::accesskit::Role::Slider,
                "{}",
                d.name
            );
            let y = node.rect().top();
            assert!(y >= last_y, "{} is out of layout order", d.name);
            last_y = y;
            seen += 1;
        }
    }
    assert_eq!(seen, layout.len(), "every coordinate of q has its slider");
}

#[test]
fn groups_out_of_view_are_not_drawn_but_come_back_when_scrolled_to() {
    let mut h = humanoid();
    assert!(
        h.query_by_label("hip.tx").is_some(),
        "the first group is on screen"
    );
    assert!(
        h.query_by_label("toe_r.angle").is_none(),
        "the last group is far below: skipped"
    );
    reveal(&mut h, "toe_r");
    assert!(h.query_by_label("toe_r.angle").is_some());
}

#[test]
fn selecting_a_bone_in_the_tree_highlights_and_scrolls_to_its_coordinates() {
    let mut h = humanoid();
    let toe = bone(h.state(), "toe_r");
    h.get_by_label("toe_r").scroll_to_me();
    h.run();
    h.get_by_label("toe_r").click();
    h.run();
    assert_eq!(h.state().selection(), Some(toe));
    let header = h.get_by_label("toe_r coordinates").rect();
    let slider = h.get_by_label("toe_r.angle").rect();
    assert!(
        header.top() >= 0.0 && slider.bottom() <= ui_support::SIZE.y,
        "scrolled into view: {header:?} {slider:?}"
    );
}

#[test]
fn the_filter_shows_only_matching_bones() {
    let mut h = humanoid();
    h.get_by_label("filter").click();
    h.run();
    h.get_by_label("filter").type_text("elbow");
    h.run();
    assert!(h.query_by_label("elbow_l.angle").is_some());
    assert!(h.query_by_label("elbow_r.angle").is_some());
    assert!(h.query_by_label("knee_l.angle").is_none(), "filtered out");
}

#[test]
fn the_coordinates_panel_keeps_its_width_from_frame_to_frame() {
    for rig in ["builtin:humanoid", "builtin:twist"] {
        let mut h = ui_support::harness(crate::app::AppConfig {
            open: Some(rig.to_string()),
            ..Default::default()
        });
        h.run();
        let left = |h: &egui_kittest::Harness<'static, crate::app::OssaApp>| {
            h.get_by_label("filter").rect().left()
        };
        let first = left(&h);
        for i in 0..30 {
            h.hover_at(egui::pos2(600.0 + i as f32, 400.0));
            h.run();
        }
        let after = left(&h);
        assert!(
            (after - first).abs() < 0.5,
            "{rig}: the panel's left edge moved from {first} to {after} in 30 frames"
        );
    }
}

#[test]
fn pinned_feet_hold_while_the_hip_ty_slider_pulls_the_hip_down() {
    // Tofu instead of a panic for glyphs the test fonts lack (the bone tree's pin marker).
    let mut h = egui_kittest::Harness::builder()
        .with_size(ui_support::SIZE)
        .with_max_steps(16)
        .allow_missing_glyphs()
        .build_eframe(|cc| {
            crate::app::OssaApp::from_creation_context(cc, crate::app::AppConfig::default())
        });
    let (foot_l, foot_r) = (bone(h.state(), "foot_l"), bone(h.state(), "foot_r"));
    h.run();
    for foot in [foot_l, foot_r] {
        h.state_mut()
            .queue(crate::app::command::Command::Select(Some(foot)));
        h.run();
        h.key_press(egui::Key::P);
        h.run();
    }
    assert_eq!(h.state().editor().document().pins, vec![foot_l, foot_r]);
    let feet = [foot_l, foot_r].map(|f| h.state().world_from_bone()[f].translation);
    let hip_y = h.state().world_from_bone()[0].translation.y;
    reveal(&mut h, "hip");
    let rect = h.get_by_label("hip.ty").rect();
    // Press on the slider, measure its scale, then pull the hip to 20 cm below its rest height.
    let ty = dof(h.state(), "hip.ty");
    let value = |h: &egui_kittest::Harness<'static, crate::app::OssaApp>| {
        h.state().editor().document().pose[ty]
    };
    let start = egui::pos2(rect.left() + 0.5 * rect.width(), rect.center().y);
    h.hover_at(start);
    h.drag_at(start);
    h.step();
    let v0 = value(&h);
    h.hover_at(start - egui::vec2(20.0, 0.0));
    h.step();
    let per_point = (value(&h) - v0) / -20.0;
    assert!(per_point > 0.0, "the slider grows to the right");
    let end = start + egui::vec2(((f64::from(hip_y) - 0.2 - v0) / per_point) as f32, 0.0);
    for i in 1..=10 {
        h.hover_at(start + (end - start) * (i as f32 / 10.0));
        h.step();
    }
    h.drop_at(end);
    h.run();

    let app = h.state();
    let doc = app.editor().document();
    let ty = doc.pose[ty];
    assert!(
        (ty - (f64::from(hip_y) - 0.2)).abs() < 0.02,
        "the slider pulled the hip down 20 cm: hip.ty = {ty}"
    );
    let world = app.world_from_bone();
    assert!(
        (f64::from(world[0].translation.y) - ty).abs() < 1e-5,
        "the hip is where the user put it: {} vs {hip_y} + {ty}",
        world[0].translation.y
    );
    for (f, before) in [foot_l, foot_r].into_iter().zip(feet) {
        let moved = (world[f].translation - before).length();
        assert!(moved < 1e-3, "pinned foot {f} moved {moved} m");
    }
    for knee in ["knee_l.angle", "knee_r.angle"] {
        let angle = doc.pose[dof(app, knee)];
        assert!(angle > 0.1, "{knee} bends into a crouch: {angle}");
    }
    assert_eq!(app.editor().undo_len(), 3, "two pins and one drag");
}
