//! The Mocap panel on the CMU walk: detect plants, drag a plant's end (undo restores it), clean
//! up (a second clip beside the original, lower drift).
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;

use crate::app::command::Command;
use crate::app::{AppConfig, OssaApp};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use ossa_model::mocap::Side;
use ossa_model::plant_track::PlantTrack;

fn walk() -> Harness<'static, OssaApp> {
    let mut h = ui_support::harness(AppConfig {
        open: Some(ossa_test_support::shared_data("bvh/cmu_131_01.bvh")),
        ..AppConfig::default()
    });
    h.run_steps(8);
    h.get_by_label("Mocap").click();
    h.run_steps(4);
    h
}

fn track<'h>(h: &'h Harness<'static, OssaApp>) -> &'h PlantTrack {
    &h.state().editor().document().plant_track
}

/// Drags the widget labelled `label` `dx` points to the right, in small steps, and lets go.
fn drag_right(h: &mut Harness<'static, OssaApp>, label: &str, dx: f32) {
    let at = h.get_by_label(label).rect().center();
    let to = at + egui::vec2(dx, 0.0);
    h.hover_at(at);
    h.drag_at(at);
    for i in 1..=6 {
        h.hover_at(at + (to - at) * (i as f32 / 6.0));
    }
    h.drop_at(to);
    h.run_steps(4);
}

#[test]
fn detect_drag_an_end_undo_and_clean_up() {
    let mut h = walk();
    h.get_by_label("Detect plants").click();
    h.run_steps(4);
    let t = track(&h);
    for side in [Side::Left, Side::Right] {
        assert!(
            t.feet
                .iter()
                .filter(|f| f.side == Some(side))
                .any(|f| t.plants.iter().any(|p| p.foot == f.bone)),
            "plants on the {side:?} foot: {t:?}"
        );
    }
    // Drag the end of the second plant of the first foot to the right.
    let foot = t.feet[0].clone();
    let (index, before) = t.plants_of(foot.bone).nth(1).map(|(i, p)| (i, *p)).unwrap();
    drag_right(&mut h, &format!("{} plant 2 end", foot.name), 30.0);
    let after = track(&h).plants[index];
    assert_eq!(after.start, before.start);
    assert!(after.end > before.end, "{before:?} → {after:?}");
    h.state_mut().queue(Command::Undo);
    h.run_steps(4);
    assert_eq!(track(&h).plants[index], before);

    // Clean up: the cleaned clip is the document's, the original kept unchanged.
    let original = h.state().editor().document().clip.clone().unwrap();
    h.get_by_label("Clean up").click();
    h.run_steps(6);
    let doc = h.state().editor().document();
    assert_ne!(doc.clip.as_ref(), Some(&original));
    assert_eq!(doc.plant_track.original.as_ref(), Some(&original));
    let report = doc.plant_track.report.clone().unwrap();
    assert!(
        report.after.drift_max < 0.1 * report.before.drift_max,
        "{report:?}"
    );
    // The ghost of the original is drawn: at a planted frame the cleaned feet moved away from it.
    let ghost = h
        .state()
        .viewport()
        .cleanup_ghost()
        .world()
        .map(<[_]>::to_vec);
    let ghost = ghost.expect("a ghost of the original after cleanup");
    let shown = h.state().world_from_bone();
    assert_eq!(ghost.len(), shown.len());
    let apart = ghost
        .iter()
        .zip(shown)
        .map(|(g, s)| (g.translation - s.translation).length())
        .fold(0.0f32, f32::max);
    assert!(
        apart > 1e-4,
        "the ghost shows the original, not the cleaned pose"
    );
    // The metrics table shows.
    h.get_by_label("Drift (largest)");
    let after = format!("{:.4}", report.after.drift_max);
    assert!(
        h.query_all_by_label(&after).next().is_some(),
        "{after} shown"
    );
    // And the before/after plots with their foot picker.
    h.get_by_label("Plot:");
}

#[test]
fn a_capture_opens_showing_its_first_frame_not_its_rest_pose() {
    // cmu_131_01.bvh's first frame puts the hips at (5.23, 16.9, -33.9) (replace rule: the
    // channels are absolute); the rest pose has them at 0.
    let h = ui_support::harness(AppConfig {
        open: Some(ossa_test_support::shared_data("bvh/cmu_131_01.bvh")),
        ..AppConfig::default()
    });
    let doc = h.state().editor().document();
    let tx = doc.skeleton.layout().index("Hips.tx").unwrap();
    assert!(
        (doc.pose[tx] - 5.23).abs() < 1e-3,
        "Hips.tx = {}",
        doc.pose[tx]
    );
}

/// The plants show on the timeline (and in the dope sheet) as bars that are edited there: a
/// click selects one, Delete deletes it (not while a text field has the focus), undo brings it
/// back, a dragged end moves it.
#[test]
fn plants_on_the_timeline_and_dope_sheet_delete_and_drag() {
    let mut h = walk();
    h.get_by_label("Detect plants").click();
    h.run_steps(4);
    let t = track(&h);
    let count = t.plants.len();
    let foot = t.feet[0].clone();
    let (first, plant) = t.plants_of(foot.bone).next().map(|(i, p)| (i, *p)).unwrap();
    h.get_by_label(&format!("timeline {} plant 1", foot.name))
        .click();
    h.run_steps(2);
    assert_eq!(
        h.state().animation_panels().mocap.bars.selected,
        Some(first)
    );
    // Typing in a field: Delete edits the text, the plant stays.
    h.get_by_label("Detection settings").click();
    h.run_steps(2);
    h.get_by_label("detection: shortest plant (s)").click();
    h.run();
    h.key_press(egui::Key::Delete);
    h.run_steps(2);
    assert_eq!(track(&h).plants.len(), count, "Delete while typing");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    h.get_by_label(&format!("timeline {} plant 1", foot.name))
        .click();
    h.run_steps(2);
    h.key_press(egui::Key::Delete);
    h.run_steps(3);
    assert_eq!(track(&h).plants.len(), count - 1);
    assert!(!track(&h).plants.contains(&plant));
    h.state_mut().queue(Command::Undo);
    h.run_steps(3);
    assert_eq!(track(&h).plants.len(), count);
    assert_eq!(track(&h).plants[first], plant);

    // The timeline's bars sit on the scrubber's time scale: a plant's start is at its frame.
    let bar = h
        .get_by_label(&format!("timeline {} plant 1", foot.name))
        .rect();
    let scrub = h.get_by_label("scrubber").rect();
    let last = 993.0;
    let expected = scrub.left() + (scrub.width() - 8.0) * plant.start as f32 / last + 4.0;
    assert!(
        (bar.left() - expected).abs() < 3.0,
        "bar at {} for frame {} (expected {expected})",
        bar.left(),
        plant.start
    );
    // Drag its end on the timeline: one undoable change.
    drag_right(&mut h, &format!("timeline {} plant 1 end", foot.name), 20.0);
    let moved = track(&h).plants[first];
    assert_eq!(moved.start, plant.start);
    assert!(moved.end > plant.end, "{plant:?} → {moved:?}");
    h.state_mut().queue(Command::Undo);
    h.run_steps(3);
    assert_eq!(track(&h).plants[first], plant);

    // The dope sheet shows the same bars.
    h.get_by_label("Dope sheet").click();
    h.run_steps(3);
    h.get_by_label(&format!("dope sheet {} plant 1", foot.name));
}

/// Re-detect with typed settings: NaN is refused with a message and nothing changes; a longer
/// shortest plant gives fewer plants.
#[test]
fn detection_settings_re_detect() {
    let mut h = walk();
    h.get_by_label("Detect plants").click();
    h.run_steps(4);
    let before = track(&h).plants.clone();
    h.get_by_label("Detection settings").click();
    h.run_steps(2);
    let set = |h: &mut Harness<'static, OssaApp>, text: &str| {
        h.get_by_label("detection: shortest plant (s)").click();
        h.run();
        h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
        h.run();
        h.get_by_label("detection: shortest plant (s)")
            .type_text(text);
        h.run();
        h.get_by_label("Re-detect").click();
        h.run_steps(3);
    };
    set(&mut h, "NaN");
    assert_eq!(track(&h).plants, before);
    assert!(
        h.query_all_by_label_contains("not a finite number")
            .next()
            .is_some(),
        "the refusal is shown"
    );
    set(&mut h, "0.5");
    let after = &track(&h).plants;
    assert!(
        !after.is_empty() && after.len() < before.len(),
        "{} → {}",
        before.len(),
        after.len()
    );
    let rate = 120.0;
    assert!(
        after
            .iter()
            .all(|p| (p.end - p.start + 1) as f64 >= 0.5 * rate - 1.0)
    );
}

#[test]
fn detect_on_selected_makes_the_selected_bones_the_contact_joints() {
    let mut h = walk();
    let bones = &h.state().editor().document().skeleton;
    let toe = bones
        .bone_index("RightToe")
        .expect("the CMU walk has RightToe");
    let heel = bones
        .bone_index("RightAnkle")
        .expect("the CMU walk has RightAnkle");
    h.get_by_label("Detection settings").click();
    h.run_steps(2);
    assert!(
        h.get_by_label("Detect on selected")
            .accesskit_node()
            .is_disabled(),
        "nothing selected yet"
    );
    h.state_mut().queue(Command::Select(Some(toe)));
    h.run_steps(2);
    h.get_by_label("Detect on selected").click();
    h.run_steps(4);
    let feet: Vec<usize> = track(&h).feet.iter().map(|f| f.bone).collect();
    assert_eq!(feet, [toe], "only the selected joint is a contact joint");
    let plants = &track(&h).plants;
    assert!(!plants.is_empty(), "the right toe stands in a walk");
    assert!(plants.iter().all(|p| p.foot == toe));
    assert_eq!(
        track(&h).feet[0].side,
        Some(Side::Right),
        "side from the name"
    );
    // Re-detect goes back to the feet found by name (both sides, toes and heels).
    h.get_by_label("Re-detect").click();
    h.run_steps(4);
    let feet: Vec<usize> = track(&h).feet.iter().map(|f| f.bone).collect();
    assert!(
        feet.len() >= 2 && feet.contains(&toe) && feet.contains(&heel),
        "{feet:?}"
    );
}
