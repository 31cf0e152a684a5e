//! Traps of issue 12 that lose work or surprise: one toast per event in a bounded stack, File →
//! New asks before discarding and starts a fresh view, imported files open framed.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;

use crate::app::AppConfig;
use crate::app::command::Command;
use crate::app::panels::notifications::{Level, MAX_SHOWN};
use eframe::egui::{self, Key};
use egui_kittest::kittest::Queryable;
use ossa_model::rigs::Rig;
use ui_support::{dof, humanoid, type_into};

#[test]
fn a_refused_value_is_one_notification_and_the_stack_is_bounded() {
    let mut h = humanoid();
    type_into(&mut h, "knee_l.angle", "abc");
    let refused: Vec<_> = h
        .state()
        .notifications()
        .items()
        .iter()
        .filter(|n| n.text.contains("not a finite number"))
        .collect();
    assert_eq!(refused.len(), 1, "{refused:?}");
    assert_eq!(refused[0].count, 1, "posted once: {refused:?}");

    for i in 0..12 {
        h.state_mut()
            .queue(Command::Notify(Level::Info, format!("message {i}")));
        h.run();
    }
    let items = h.state().notifications().items();
    assert!(items.len() <= MAX_SHOWN, "{} toasts", items.len());
    assert_eq!(items.last().map(|n| n.text.as_str()), Some("message 11"));
    let newest = h.get_by_label("message 11").rect();
    let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, ui_support::SIZE);
    assert!(
        screen.contains_rect(newest),
        "the newest toast is on screen: {newest:?}"
    );
}

#[test]
fn file_new_asks_before_discarding_and_starts_a_fresh_view() {
    let mut h = humanoid();
    type_into(&mut h, "knee_l.angle", "45");
    let knee = dof(h.state(), "knee_l.angle");
    assert!(h.state().editor().is_modified());
    h.get_by_label("filter").click();
    h.run();
    h.get_by_label("filter").type_text("head");
    h.run();
    h.key_press(Key::Enter);
    h.run();

    h.state_mut().queue(Command::NewDocument(Rig::Gimbal));
    h.run();
    assert!(
        h.query_by_label_contains("before starting a new document")
            .is_some(),
        "the unsaved-changes question is asked"
    );
    assert_eq!(
        h.state().editor().document().skeleton.len(),
        21,
        "not replaced yet"
    );
    h.get_by_label("Cancel").click();
    h.run();
    assert!((h.state().editor().document().pose[knee] - 45f64.to_radians()).abs() < 1e-9);

    h.state_mut().queue(Command::NewDocument(Rig::Gimbal));
    h.run();
    h.get_by_label("Don't save").click();
    h.run();
    let doc = h.state().editor().document();
    assert_ne!(
        doc.skeleton.len(),
        21,
        "the gimbal rig replaced the humanoid"
    );
    assert!(
        h.query_by_label_contains("No bone or coordinate matches")
            .is_none(),
        "the filter was reset"
    );
    assert!(h.state().viewport().viewport().is_some());
}

#[test]
fn an_imported_file_opens_with_its_meshes_in_view() {
    let fox = ossa_test_support::shared_data("gltf/Fox.glb");
    let mut h = ui_support::harness(AppConfig {
        open: Some(fox),
        ..AppConfig::default()
    });
    h.run();
    let app = h.state();
    let doc = app.editor().document();
    assert!(!doc.meshes.is_empty());
    let camera = app.viewport().camera();
    let viewport = app.viewport().viewport().unwrap();
    let rect = egui::Rect::from_min_size(
        egui::pos2(viewport.min.x, viewport.min.y),
        egui::vec2(viewport.size.x, viewport.size.y),
    )
    .expand(1.0);
    let mut outside = 0;
    let mut total = 0;
    for mesh in &doc.meshes {
        for p in mesh.positions() {
            total += 1;
            match camera.world_to_screen(*p, viewport) {
                Some(s) if rect.contains(egui::pos2(s.x, s.y)) => {}
                _ => outside += 1,
            }
        }
    }
    assert_eq!(outside, 0, "{outside} of {total} vertices outside the view");
}

#[test]
fn the_shortcuts_list_scrolls_in_a_small_window_and_documents_the_mouse() {
    let mut h = ui_support::harness_sized(egui::vec2(1000.0, 640.0));
    h.key_press(Key::F1);
    h.run();
    for text in ["Orbit", "Pan", "Zoom towards the pointer"] {
        assert!(h.query_by_label(text).is_some(), "{text} is listed");
    }
    let last = "Zoom towards the pointer";
    h.get_by_label(last).scroll_to_me();
    h.run();
    let rect = h.get_by_label(last).rect();
    assert!(
        rect.bottom() <= 640.0 && rect.top() >= 0.0,
        "the last line scrolls into view: {rect:?}"
    );
}

#[test]
fn the_first_run_hint_shows_until_dismissed() {
    let mut h = humanoid();
    let hint = crate::app::panels::viewport_hint::HINT;
    assert!(h.query_by_label(hint).is_some(), "the hint is shown");
    h.get_by_label("dismiss the viewport hint").click();
    h.run();
    assert!(h.query_by_label(hint).is_none(), "dismissed");
    assert!(!h.state().preferences().show_viewport_hint, "remembered");
}

#[test]
fn the_path_field_starts_in_the_last_folder_used() {
    let dir = ossa_test_support::shared_data("gltf");
    let mut h = humanoid();
    h.state_mut().queue(Command::Open(format!("{dir}/Fox.glb")));
    h.run();
    h.state_mut().queue(Command::ShowOpenDialog);
    h.run();
    let start = h.get_by_label("file path").value().unwrap_or_default();
    assert!(start.starts_with(&dir), "starts in {dir}: {start:?}");
}

#[test]
fn the_bone_tree_scrolls_to_the_selection() {
    let mut h = ui_support::harness_sized(egui::vec2(1200.0, 600.0));
    let toe = ui_support::bone(h.state(), "toe_r");
    h.state_mut().queue(Command::Select(Some(toe)));
    h.run();
    let rect = h.get_by_label("toe_r").rect();
    assert!(
        rect.top() >= 0.0 && rect.bottom() <= 600.0,
        "toe_r is scrolled into view: {rect:?}"
    );
}
