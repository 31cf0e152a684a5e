//! Chart switching through the coordinates panel: the pose does not move, the coordinates change.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::command::Command;
use eframe::egui;
use egui_kittest::kittest::Queryable;
use ossa_model::edit::EditCommand;
use ossa_model::fk::world_transforms;
use ossa_model::joint::Chart;
use ui_support::{bone, dof, humanoid, reveal};

fn posed_humanoid() -> egui_kittest::Harness<'static, crate::app::OssaApp> {
    let mut h = humanoid();
    let mut pose = h.state().editor().document().pose.clone();
    for (name, v) in [
        ("shoulder_l.x", 0.4),
        ("shoulder_l.y", -0.7),
        ("shoulder_l.z", 1.1),
        ("elbow_l.angle", 0.8),
        ("hip.y", 0.3),
    ] {
        pose[dof(h.state(), name)] = v;
    }
    h.state_mut().queue(Command::Edit(EditCommand::SetPose {
        pose,
        label: "test pose".into(),
    }));
    h.run();
    h
}

#[test]
fn switching_a_ball_joint_to_quaternion_in_the_panel_keeps_every_world_transform() {
    let mut h = posed_humanoid();
    let shoulder = bone(h.state(), "shoulder_l");
    let doc = h.state().editor().document();
    let before = world_transforms(&doc.skeleton, &doc.pose);

    reveal(&mut h, "shoulder_l");
    h.get_by_label("shoulder_l.chart").click();
    h.run();
    h.get_by_label("Quaternion").click();
    h.run();

    let doc = h.state().editor().document();
    assert_eq!(
        doc.skeleton.bones()[shoulder].joint.chart(),
        Some(Chart::Quaternion)
    );
    assert!(
        doc.skeleton.layout().index("shoulder_l.qw").is_some(),
        "the sliders are now qw, qx, qy, qz"
    );
    let after = world_transforms(&doc.skeleton, &doc.pose);
    for (i, (a, b)) in before.iter().zip(&after).enumerate() {
        assert!(a.abs_diff_eq(*b, 1e-5), "bone {i} moved: {a:?} -> {b:?}");
    }
    let r = doc.skeleton.layout().bone_dofs(shoulder);
    let norm: f64 = doc.pose[r].iter().map(|c| c * c).sum();
    assert!((norm - 1.0).abs() < 1e-12, "unit quaternion, |q|² = {norm}");
    // The app's FK agrees.
    for (a, b) in after.iter().zip(h.state().world_from_bone()) {
        assert!(a.abs_diff_eq(*b, 1e-6));
    }
    assert!(
        h.query_by_label("shoulder_l.qx").is_some(),
        "the panel shows the new coordinates"
    );
}

#[test]
fn every_chart_keeps_the_pose_and_undo_brings_the_old_chart_back() {
    let mut h = posed_humanoid();
    let hip = bone(h.state(), "hip");
    let doc = h.state().editor().document().clone();
    let before = world_transforms(&doc.skeleton, &doc.pose);
    let charts: Vec<Chart> = crate::app::panels::chart_select::all_charts().collect();
    for chart in &charts {
        h.state_mut().queue(Command::Edit(EditCommand::SetChart {
            bone: hip,
            chart: *chart,
        }));
        h.run();
        let now = h.state().editor().document();
        let after = world_transforms(&now.skeleton, &now.pose);
        for (a, b) in before.iter().zip(&after) {
            assert!(a.abs_diff_eq(*b, 1e-5), "{chart:?}: {a:?} -> {b:?}");
        }
    }
    for _ in 0..charts.len() {
        h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    }
    h.run();
    assert_eq!(
        h.state().editor().document(),
        &doc,
        "undo restores the original chart and q exactly"
    );
}

#[test]
fn the_gimbal_rig_warns_at_gimbal_lock() {
    let mut h = ui_support::harness(crate::app::AppConfig {
        open: Some("builtin:gimbal".into()),
        ..Default::default()
    });
    assert!(h.query_by_label_contains("Gimbal lock").is_none());
    let y = dof(h.state(), "gimbal.y");
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: y,
            value: 86f64.to_radians(),
            clamp: true,
        }));
    h.run();
    assert!(
        h.query_all_by_label_contains("Near gimbal lock")
            .next()
            .is_some(),
        "4° from lock is near"
    );
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: y,
            value: std::f64::consts::FRAC_PI_2,
            clamp: true,
        }));
    h.run();
    assert!(
        h.query_all_by_label_contains("Gimbal lock: y")
            .next()
            .is_some(),
        "at 90° it is locked"
    );
    assert!(
        h.query_all_by_label_contains("line up").next().is_some(),
        "with the explanation"
    );
}
