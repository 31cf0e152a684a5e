//! The rotation lab driven through the real editor: each page (gimbal rings, representations,
//! comparator, algebra), projector mode, and every step of the gimbal-lock lesson (set up,
//! perform, the check turns green). Assertions are on the document, the lab's state and the
//! viewport's lab scene, with known truths (the lock angle, q and −q, slerp's constant speed).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::command::Command;
use crate::app::lab::LabTab;
use crate::app::{AppConfig, OssaApp};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::DQuat;
use ossa_model::edit::EditCommand;
use ossa_model::fk::world_transforms;
use ossa_model::joint::Chart;
use ossa_model::rotation;
use std::f64::consts::FRAC_PI_2;

/// The editor on `builtin:gimbal` (which opens the lab), with lavapipe single-sampled.
fn gimbal() -> Harness<'static, OssaApp> {
    let mut h = ui_support::harness(AppConfig {
        open: Some("builtin:gimbal".into()),
        ..AppConfig::default()
    });
    h.state_mut().viewport_mut().single_sampled = true;
    h.run();
    h
}

/// The gimbal joint's coordinates.
fn coords(h: &Harness<'static, OssaApp>) -> Vec<f64> {
    let doc = h.state().editor().document();
    doc.pose[doc.skeleton.layout().bone_dofs(0)].to_vec()
}

/// The gimbal joint's rotation.
fn joint_rotation(h: &Harness<'static, OssaApp>) -> DQuat {
    let doc = h.state().editor().document();
    doc.skeleton.bones()[0].joint.rotation(&coords(h))
}

/// Shows lab page `tab`.
fn show_tab(h: &mut Harness<'static, OssaApp>, tab: LabTab) {
    h.get_by_label(tab.label()).click();
    h.run();
    assert_eq!(h.state().lab().tab, tab);
}

/// Types `text` and Enter into the number field labelled `label`.
fn type_number(h: &mut Harness<'static, OssaApp>, label: &str, text: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run();
    h.get_by_label(label).click();
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
}

/// Turns the gimbal joint (on the quaternion chart) by `angle` radians about the challenge's
/// missing axis from the challenge's start, as the gizmo's trackball would.
fn trackball_turn(h: &mut Harness<'static, OssaApp>, angle: f64) {
    let challenge = h.state().lab().gimbal.challenge.unwrap();
    let turned = rotation::axis_angle_to_quat(challenge.axis, angle) * challenge.start;
    let mut pose = h.state().editor().document().pose.clone();
    pose[..4].copy_from_slice(&[turned.w, turned.x, turned.y, turned.z]);
    h.state_mut().queue(Command::Edit(EditCommand::SetPose {
        pose,
        label: "trackball".into(),
    }));
    h.run();
    h.run();
}

/// The texts of the lab's tags in the viewport.
fn tags(h: &Harness<'static, OssaApp>) -> Vec<&'static str> {
    h.state().viewport().lab.tags.iter().map(|t| t.1).collect()
}

#[test]
fn builtin_gimbal_opens_the_lab_with_three_rings_in_the_charts_order_and_lock_agrees_with_the_note()
{
    let mut h = gimbal();
    assert!(h.state().lab().open, "builtin:gimbal opens the lab");
    // ZYX intrinsic: the outer ring is z (the first letter), the inner ring x carries the bone.
    let t = tags(&h);
    for tag in ["outer z", "middle y", "inner x"] {
        assert!(t.contains(&tag), "{t:?}");
    }
    assert!(!t.contains(&"missing axis"));
    assert!(h.query_by_label("Reachable directions: 3 of 3").is_some());
    let rings_far = h.state().viewport().lab.overlay.segment_count();
    assert!(
        rings_far > 100,
        "three circles and their pivots: {rings_far}"
    );

    h.get_by_label("Near lock").click();
    h.run();
    assert!((coords(&h)[1] - (FRAC_PI_2 - 5f64.to_radians())).abs() < 1e-12);
    // The lab and the note under the sliders say the same thing (both are on screen).
    let near = h.query_all_by_label_contains("Near gimbal lock: y is 5.0°");
    assert_eq!(near.count(), 2, "the lab's gauge and the coordinates panel");
    assert!(h.query_by_label("Reachable directions: 3 of 3").is_some());

    h.get_by_label("Lock it").click();
    h.run();
    assert_eq!(coords(&h)[1], FRAC_PI_2);
    assert!(h.query_by_label("Reachable directions: 2 of 3").is_some());
    let locked = h.query_all_by_label_contains("Gimbal lock: y = ±90°");
    assert_eq!(locked.count(), 2);
    assert!(tags(&h).contains(&"missing axis"));

    // Another convention: the rings follow it (extrinsic zyx has x outside).
    h.state_mut().queue(Command::Edit(EditCommand::SetChart {
        bone: 0,
        chart: Chart::Euler {
            order: rotation::EulerOrder::zyx,
        },
    }));
    h.run();
    h.run();
    let t = tags(&h);
    for tag in ["outer x", "middle y", "inner z"] {
        assert!(t.contains(&tag), "{t:?}");
    }
    // Ctrl+L closes the lab: the viewport draws no lab lines.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::L);
    h.run();
    assert!(!h.state().lab().open);
    assert!(h.state().viewport().lab.is_empty());
}

#[test]
fn the_missing_axis_cannot_be_reached_with_the_sliders_but_can_on_the_quaternion_chart() {
    let mut h = gimbal();
    h.get_by_label("Start the challenge").click();
    h.run();
    assert_eq!(coords(&h)[1], FRAC_PI_2, "the challenge starts in lock");
    let challenge = h.state().lab().gimbal.challenge.unwrap();
    // Every Euler slider turns about the outer/inner pivot or the middle one: none reaches it.
    for (i, value) in [(0, 0.6), (2, -0.5), (0, -0.4)] {
        let mut c = coords(&h);
        c[i] = value;
        let mut pose = h.state().editor().document().pose.clone();
        pose[..3].copy_from_slice(&c);
        h.state_mut().queue(Command::Edit(EditCommand::SetPose {
            pose,
            label: "slider".into(),
        }));
        h.run();
        assert_eq!(challenge.progress(joint_rotation(&h)), 0.0);
    }
    h.get_by_label("Switch to quaternions").click();
    h.run();
    let doc = h.state().editor().document();
    assert_eq!(
        doc.skeleton.bones()[0].joint.chart(),
        Some(Chart::Quaternion)
    );
    trackball_turn(&mut h, 25f64.to_radians());
    assert!(h.query_by_label_contains("Done: turned 25°").is_some());
    assert!(h.query_by_label("Back to Euler ZYX").is_some());
}

#[test]
fn representations_negate_q_without_moving_the_bone_and_repair_a_typed_matrix_two_ways() {
    let mut h = gimbal();
    show_tab(&mut h, LabTab::Representations);
    h.state_mut().queue(Command::Edit(EditCommand::SetChart {
        bone: 0,
        chart: Chart::Quaternion,
    }));
    h.run();
    let r = rotation::euler_to_quat(rotation::EulerOrder::ZYX, [0.3, 0.5, -0.2]);
    let mut pose = h.state().editor().document().pose.clone();
    pose[..4].copy_from_slice(&[r.w, r.x, r.y, r.z]);
    h.state_mut().queue(Command::Edit(EditCommand::SetPose {
        pose,
        label: "pose".into(),
    }));
    h.run();
    let doc = h.state().editor().document();
    let before_world = world_transforms(&doc.skeleton, &doc.pose);
    let before = coords(&h);
    h.get_by_label("q to −q").click();
    h.run();
    let after = coords(&h);
    for (a, b) in before.iter().zip(&after) {
        assert_eq!(*a, -*b, "the numbers change sign");
    }
    let doc = h.state().editor().document();
    let after_world = world_transforms(&doc.skeleton, &doc.pose);
    for (a, b) in before_world.iter().zip(&after_world) {
        assert!(a.abs_diff_eq(*b, 1e-6), "the bone does not move");
    }

    // A matrix that is not a rotation: held, not applied; two repairs offered.
    let q_before = joint_rotation(&h);
    type_number(&mut h, "m01", "0.9");
    let typed = h.state().lab().representations.typed.expect("typed kept");
    assert!((typed.row(0).y - 0.9).abs() < 1e-12);
    assert!(joint_rotation(&h).dot(q_before).abs() > 1.0 - 1e-12);
    assert!(h.query_by_label("Use Polar").is_some());
    assert!(h.query_by_label("Use Gram–Schmidt").is_some());
    h.get_by_label("Use Polar").click();
    h.run();
    let polar = rotation::orthonormalize_polar(typed).unwrap();
    let wanted = DQuat::from_mat3(&polar);
    assert!(joint_rotation(&h).dot(wanted).abs() > 1.0 - 1e-9);
    assert!(h.state().lab().representations.typed.is_none());

    // Euler field: typing an angle moves the bone (back on an Euler chart).
    h.state_mut().queue(Command::Edit(EditCommand::SetChart {
        bone: 0,
        chart: Chart::Euler {
            order: rotation::EulerOrder::ZYX,
        },
    }));
    h.run();
    type_number(&mut h, "Euler y", "40");
    assert!((coords(&h)[1] - 40f64.to_radians()).abs() < 1e-9);
}

#[test]
fn the_comparator_samples_every_method_and_shows_the_rank_collapse_and_the_long_way() {
    let mut h = gimbal();
    show_tab(&mut h, LabTab::Interpolation);
    let lab = h.state().lab();
    let slerp = lab.comparator.samples(3);
    assert_eq!(slerp.len(), 65);
    let omega = lab.comparator.keys[0].angle_between(lab.comparator.keys[1]);
    for s in slerp {
        assert!(
            (s.angular_speed - omega).abs() < 1e-6,
            "flat: {}",
            s.angular_speed
        );
    }
    let nlerp = lab.comparator.samples(2);
    assert!(
        nlerp[32].angular_speed > nlerp[0].angular_speed,
        "nlerp bulges"
    );
    assert!(h.state().viewport().lab.tags.iter().any(|t| t.1 == "nlerp"));
    assert!(
        h.query_by_label_contains("The two slerp formulas differ")
            .is_some()
    );

    h.get_by_label("180° pair").click();
    h.run();
    assert!(h.query_by_label_contains("rank 1").is_some());
    let matrix = h.state().lab().comparator.samples(1);
    assert!(matrix[32].det.abs() < 1e-12, "det 0 at t = ½");

    // Keys 100° apart, the second negated, shortest arc off: the long way, 360° − 100°.
    h.state_mut().lab_mut().comparator.keys =
        vec![DQuat::IDENTITY, DQuat::from_rotation_y(100f64.to_radians())];
    h.get_by_label("Shortest arc").click();
    h.run();
    assert!(!h.state().lab().comparator.shortest_arc);
    h.get_by_label("q₁ to −q₁").click();
    h.run();
    let long = 360f64 - 100.0;
    let speed = h.state().lab().comparator.samples(3)[10].angular_speed;
    assert!(
        (speed.to_degrees() - long).abs() < 1e-6,
        "{}",
        speed.to_degrees()
    );
    h.get_by_label("Shortest arc").click();
    h.run();
    let speed = h.state().lab().comparator.samples(3)[10].angular_speed;
    assert!((speed.to_degrees() - 100.0).abs() < 1e-6);
}

#[test]
fn the_algebra_page_shows_the_table_and_q1q2_differs_from_q2q1() {
    let mut h = gimbal();
    show_tab(&mut h, LabTab::Algebra);
    // i² = j² = k² = −1 on the diagonal; j i = −k, k j = −i, i k = −j.
    assert_eq!(h.query_all_by_label("−1").count(), 3);
    for unit in ["−i", "−j", "−k"] {
        assert_eq!(h.query_all_by_label(unit).count(), 1, "{unit}");
    }
    assert!(
        h.query_by_label_contains("q₁q₂ = 0.500 +0.500i +0.500j +0.500k")
            .is_some()
    );
    assert!(
        h.query_by_label_contains("q₂q₁ = 0.500 +0.500i +0.500j -0.500k")
            .is_some()
    );
    let t = tags(&h);
    assert!(t.contains(&"q₁q₂") && t.contains(&"q₂q₁"), "{t:?}");
    h.get_by_label("Pose the bone: q₂q₁").click();
    h.run();
    let (a, b) = h.state().lab().algebra.pair();
    assert!(joint_rotation(&h).dot(b * a).abs() > 1.0 - 1e-9);
    // The sandwich: the result is pure imaginary.
    assert!(h.query_by_label_contains("pure imaginary again").is_some());
}

#[test]
fn projector_mode_scales_the_interface_and_turns_on_high_contrast() {
    let mut h = gimbal();
    h.state_mut().queue(Command::SetUiScale(1.5));
    h.state_mut().queue(Command::ToggleHighContrast);
    h.run();
    h.run();
    assert_eq!(h.state().preferences().ui_scale, 1.5);
    assert!(h.state().preferences().high_contrast);
    assert!((h.ctx.zoom_factor() - 1.5).abs() < 1e-6);
    assert_eq!(
        h.ctx.global_style().visuals.override_text_color,
        Some(egui::Color32::WHITE)
    );
}

/// Whether the lesson's shown step is done.
fn step_done(h: &Harness<'static, OssaApp>) -> bool {
    h.state().lab().lesson.run.as_ref().unwrap().is_done()
}

/// The lesson's step index.
fn step(h: &Harness<'static, OssaApp>) -> usize {
    h.state().lab().lesson.run.as_ref().unwrap().step
}

/// Alt+→.
fn next(h: &mut Harness<'static, OssaApp>) {
    h.key_press_modifiers(egui::Modifiers::ALT, egui::Key::ArrowRight);
    h.run();
}

#[test]
fn the_gimbal_lock_lesson_runs_step_by_step_from_the_command_line_flag() {
    // `ossa lab --lesson gimbal-lock`.
    let mut h = ui_support::harness(AppConfig {
        lab: true,
        lesson: Some("gimbal-lock".into()),
        ..AppConfig::default()
    });
    h.state_mut().viewport_mut().single_sampled = true;
    h.run();
    h.run();
    assert_eq!(h.state().editor().document().name, "gimbal");
    assert_eq!(step(&h), 0);
    // 1. Matrices: set up on the 180° pair; done when acknowledged.
    assert_eq!(h.state().lab().tab, LabTab::Interpolation);
    assert!(h.query_by_label_contains("rank 1").is_some());
    assert!(!step_done(&h) && h.query_by_label("Not yet").is_some());
    h.get_by_label("Done").click();
    h.run();
    h.run();
    assert!(step_done(&h) && h.query_by_label("Step done").is_some());
    // 2. Type a matrix that is not a rotation.
    next(&mut h);
    assert_eq!(
        (step(&h), h.state().lab().tab),
        (1, LabTab::Representations)
    );
    assert!(!step_done(&h));
    type_number(&mut h, "m01", "0.5");
    h.run();
    assert!(step_done(&h));
    // 3. Gimbal lock: make the x and z sliders do the same thing.
    next(&mut h);
    assert_eq!(h.state().lab().tab, LabTab::Gimbal);
    assert!(
        (coords(&h)[1] - 30f64.to_radians()).abs() < 1e-12,
        "set up at y = 30°"
    );
    assert!(!step_done(&h));
    type_number(&mut h, "gimbal.y value", "90");
    h.run();
    assert!(
        step_done(&h),
        "y typed to 90° under the sliders: {:?}",
        coords(&h)
    );
    // 4. The missing axis, on the quaternion chart.
    next(&mut h);
    h.get_by_label("Start the challenge").click();
    h.run();
    h.get_by_label("Switch to quaternions").click();
    h.run();
    assert!(!step_done(&h));
    trackball_turn(&mut h, 0.5);
    assert!(step_done(&h));
    // 5. Non-commutativity: discuss, then Done.
    next(&mut h);
    assert_eq!(h.state().lab().tab, LabTab::Algebra);
    h.get_by_label("Done").click();
    h.run();
    h.run();
    assert!(step_done(&h));
    // 6. q and −q: the long way round.
    next(&mut h);
    assert!(!h.state().lab().comparator.shortest_arc);
    assert!(!step_done(&h));
    h.get_by_label("q₁ to −q₁").click();
    h.run();
    h.run();
    assert!(step_done(&h));
    // 7. Slerp: shortest arc back on.
    next(&mut h);
    h.get_by_label("Shortest arc").click();
    h.run();
    h.run();
    assert!(step_done(&h));
    next(&mut h);
    assert_eq!(step(&h), 6, "stays on the last step");
    // Alt+← goes back, Alt+Backspace restarts with nothing done.
    h.key_press_modifiers(egui::Modifiers::ALT, egui::Key::ArrowLeft);
    h.run();
    assert_eq!(step(&h), 5);
    h.key_press_modifiers(egui::Modifiers::ALT, egui::Key::Backspace);
    h.run();
    h.run();
    assert_eq!(step(&h), 0);
    assert!(!step_done(&h));
}
