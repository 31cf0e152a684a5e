//! Keys go to the focused field only: digits typed into a coordinate field never drive the view,
//! Enter gives the focus back, Escape cancels an edit (and only closes an open menu).
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;

use crate::app::camera::StandardView;
use eframe::egui::{self, Event, Key};
use egui_kittest::kittest::Queryable;
use ui_support::{bone, dof, humanoid, reveal};

type H = egui_kittest::Harness<'static, crate::app::OssaApp>;

/// Filters the coordinates panel to `text`.
fn filter(h: &mut H, text: &str) {
    h.get_by_label("filter").click();
    h.run();
    h.get_by_label("filter").type_text(text);
    h.run();
    // Enter leaves the field.
    h.key_press(Key::Enter);
    h.run();
}

/// A key press, the text it types and the release, as a window system sends them.
fn typed(key: Key, text: &str) -> [Event; 3] {
    let k = |pressed| Event::Key {
        key,
        physical_key: None,
        pressed,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    };
    [k(true), Event::Text(text.to_string()), k(false)]
}

/// Clicks the widget labelled `label` and types `keys` in one frame (kittest's own queue gives
/// every event a frame of its own; a window system batches what arrives during a frame).
fn click_and_type(h: &mut H, label: &str, keys: &[(Key, &str)]) {
    let pos = h.get_by_label(label).rect().center();
    let button = |pressed| Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    let events = &mut h.input_mut().events;
    events.extend([Event::PointerMoved(pos), button(true), button(false)]);
    for (key, text) in keys {
        events.extend(typed(*key, text));
    }
    h.step();
    h.run();
}

fn head_y(h: &H) -> f64 {
    let d = dof(h.state(), "head.y");
    h.state().editor().document().pose[d].to_degrees()
}

#[test]
fn digits_typed_right_after_clicking_a_field_go_to_the_field_not_the_view() {
    let mut h = humanoid();
    filter(&mut h, "head");
    let camera = *h.state().viewport().camera();
    // The click and the digits arrive in one frame (a fast typist, a slow frame).
    click_and_type(
        &mut h,
        "head.y value",
        &[(Key::Num3, "3"), (Key::Num5, "5")],
    );
    h.key_press(Key::Enter);
    h.run();
    assert!((head_y(&h) - 35.0).abs() < 1e-6, "head.y = {}", head_y(&h));
    assert_eq!(
        *h.state().viewport().camera(),
        camera,
        "the digits did not change the view"
    );
    // After Enter the field gave the focus back: view keys work again.
    h.key_press(Key::Num3);
    h.run();
    let (yaw, pitch) = StandardView::Right.yaw_pitch();
    let c = h.state().viewport().camera();
    assert!(
        (c.yaw - yaw).abs() < 1e-5 && (c.pitch - pitch).abs() < 1e-5,
        "Numpad 3 after Enter shows the right view: {c:?}"
    );
}

#[test]
fn escape_cancels_a_typed_value_and_keeps_the_selection() {
    let mut h = humanoid();
    reveal(&mut h, "head");
    let head = bone(h.state(), "head");
    assert_eq!(h.state().selection(), Some(head));
    filter(&mut h, "head");
    h.get_by_label("head.y value").click();
    h.run();
    h.get_by_label("head.y value").type_text("70");
    h.run();
    h.key_press(Key::Escape);
    h.run();
    assert!(
        head_y(&h).abs() < 1e-9,
        "Escape restored 0°: {}",
        head_y(&h)
    );
    assert_eq!(h.state().editor().undo_len(), 0, "nothing was applied");
    assert_eq!(h.state().selection(), Some(head), "Escape did not deselect");
    // The field gave the focus back: the next Escape deselects.
    eprintln!(
        "focus {:?} popup {}",
        h.ctx.memory(|m| m.focused()),
        egui::Popup::is_any_open(&h.ctx)
    );
    h.key_press(Key::Escape);
    h.run();
    assert_eq!(h.state().selection(), None);
}

#[test]
fn escape_closes_an_open_menu_without_deselecting() {
    let mut h = humanoid();
    reveal(&mut h, "head");
    let head = bone(h.state(), "head");
    h.get_by_label("File").click();
    h.run();
    assert!(
        h.query_by_label("Open recent").is_some(),
        "the menu is open"
    );
    h.key_press(Key::Escape);
    h.run();
    assert!(h.query_by_label("Open recent").is_none(), "the menu closed");
    assert_eq!(h.state().selection(), Some(head), "Escape did not deselect");
}
