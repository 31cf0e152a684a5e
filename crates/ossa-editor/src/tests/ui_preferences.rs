//! Layout and preferences persist across runs through eframe's storage.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use std::collections::HashMap;

use crate::app::{AppConfig, OssaApp};
use eframe::App as _;
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// eframe storage in memory.
#[derive(Default)]
struct MemoryStorage(HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }

    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }

    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }

    fn flush(&mut self) {}
}

#[test]
fn panel_visibility_and_limit_preference_survive_a_restart() {
    let mut h = ui_support::humanoid();
    h.key_press(egui::Key::T); // hide the bone tree
    h.run();
    h.get_by_label("Enforce limits").click();
    h.run();
    assert!(!h.state().preferences().show_bone_tree);
    assert!(!h.state().preferences().enforce_limits);
    let mut storage = MemoryStorage::default();
    h.state_mut().save(&mut storage);
    drop(h);

    let storage: &'static MemoryStorage = Box::leak(Box::new(storage));
    let h: Harness<'static, OssaApp> =
        Harness::builder()
            .with_size(ui_support::SIZE)
            .build_eframe(move |cc| {
                cc.storage = Some(storage);
                OssaApp::from_creation_context(cc, AppConfig::default())
            });
    let prefs = h.state().preferences();
    assert!(!prefs.show_bone_tree, "the bone tree stays hidden");
    assert!(!prefs.enforce_limits);
    assert!(prefs.show_coordinates);
}
