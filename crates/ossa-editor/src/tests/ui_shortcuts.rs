//! The shortcut table: no clashes (editor and viewport keys together), and the keys work.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::shortcuts::{Command, SHORTCUTS, clash, shortcut_for};
use eframe::egui;
use egui_kittest::kittest::Queryable;

#[test]
fn no_two_shortcuts_clash() {
    for (i, a) in SHORTCUTS.iter().enumerate() {
        for b in &SHORTCUTS[i + 1..] {
            assert!(
                !clash(a, b),
                "{:?} and {:?} are both {:?}",
                a.command,
                b.command,
                a.keys
            );
        }
    }
}

#[test]
fn the_viewport_keys_of_the_issue_are_in_the_table() {
    use egui::Key;
    let has = |key: Key, modifiers: egui::Modifiers| {
        SHORTCUTS
            .iter()
            .any(|s| s.keys.logical_key == key && s.keys.modifiers == modifiers)
    };
    for key in [
        Key::Num1,
        Key::Num3,
        Key::Num7,
        Key::Num5,
        Key::Period,
        Key::F,
        Key::Home,
        Key::P,
        Key::I,
    ] {
        assert!(has(key, egui::Modifiers::NONE), "{key:?}");
    }
    assert!(has(Key::I, egui::Modifiers::ALT));
    assert!(has(Key::Z, egui::Modifiers::COMMAND));
    assert!(has(Key::Y, egui::Modifiers::COMMAND));
    assert!(has(
        Key::Z,
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT
    ));
    assert!(shortcut_for(Command::ShowShortcuts).is_some_and(|s| s.keys.logical_key == Key::F1));
}

#[test]
fn matching_is_exact_so_ctrl_z_is_not_ctrl_shift_z() {
    let undo = shortcut_for(Command::Undo).unwrap_or_else(|| panic!("undo"));
    assert!(undo.matches(egui::Modifiers::COMMAND, egui::Key::Z));
    assert!(!undo.matches(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z
    ));
    assert!(!undo.matches(egui::Modifiers::NONE, egui::Key::Z));
}

#[test]
fn f1_lists_every_shortcut_from_the_table() {
    let mut h = ui_support::humanoid();
    h.key_press(egui::Key::F1);
    h.run();
    assert!(
        h.query_all_by_label("Keyboard shortcuts").next().is_some(),
        "the window is open"
    );
    for s in SHORTCUTS {
        assert!(
            h.query_all_by_label(s.description()).next().is_some(),
            "{} is listed",
            s.description()
        );
    }
    h.key_press(egui::Key::Escape);
    h.run();
    assert!(
        h.query_by_label("Frame the whole rig").is_none(),
        "Escape closes it"
    );
}

#[test]
fn panel_keys_toggle_the_panels() {
    let mut h = ui_support::humanoid();
    assert!(h.state().preferences().show_bone_tree);
    assert!(h.query_by_label("hip.tx").is_some());
    h.key_press(egui::Key::T);
    h.run();
    assert!(!h.state().preferences().show_bone_tree);
    assert!(h.query_by_label("toe_r").is_none(), "the tree is hidden");
    h.key_press(egui::Key::T);
    h.key_press(egui::Key::N);
    h.run();
    assert!(h.state().preferences().show_bone_tree && !h.state().preferences().show_coordinates);
    assert!(
        h.query_by_label("hip.tx").is_none(),
        "the coordinates are hidden"
    );
}
