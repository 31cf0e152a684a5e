//! Shared helpers of the `ui_*` tests: a kittest harness driving the real editor.
#![allow(dead_code)]

use std::path::PathBuf;

use crate::app::{AppConfig, OssaApp};
use eframe::egui;
use egui_kittest::Harness;

/// The window size the UI tests use (big enough for every panel to show its contents).
pub const SIZE: egui::Vec2 = egui::vec2(1600.0, 1000.0);

/// A harness running the editor with `config` (no native dialogs, no autosave unless given).
pub fn harness(config: AppConfig) -> Harness<'static, OssaApp> {
    Harness::builder()
        .with_size(SIZE)
        .with_max_steps(16)
        .build_eframe(move |cc| OssaApp::from_creation_context(cc, config))
}

/// The editor on `open` rendering through wgpu (`None`, and the test skips, without an adapter).
pub fn gpu_harness(open: &str) -> Option<Harness<'static, OssaApp>> {
    let state = crate::app::render::testing::test_gpu()?;
    let config = AppConfig {
        open: Some(open.into()),
        ..AppConfig::default()
    };
    let mut h: Harness<'static, OssaApp> = Harness::builder()
        .with_size(SIZE)
        .allow_missing_glyphs()
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            state,
        ))
        .build_eframe(move |cc| {
            let mut app = OssaApp::from_creation_context(cc, config);
            app.viewport_mut().single_sampled = true;
            app
        });
    h.run();
    Some(h)
}

/// A harness on the built-in humanoid in a window of `size` (a small screen).
pub fn harness_sized(size: egui::Vec2) -> Harness<'static, OssaApp> {
    Harness::builder()
        .with_size(size)
        .with_max_steps(16)
        .build_eframe(|cc| OssaApp::from_creation_context(cc, AppConfig::default()))
}

/// Lets the app settle: runs 8 frames, enough for queued commands, the layout's sizing pass
/// and a repaint request to take effect.
pub fn settle(h: &mut Harness<'_, OssaApp>) {
    h.run_steps(8);
}

/// A harness on the built-in humanoid with default settings.
pub fn humanoid() -> Harness<'static, OssaApp> {
    harness(AppConfig::default())
}

/// A fresh temporary directory for one test (the tests' one helper, with a `ui-` prefix).
pub fn temp_dir(name: &str) -> PathBuf {
    ossa_test_support::temp_dir(&format!("ui-{name}"))
}

/// Index of coordinate `name` in the editor's document.
pub fn dof(app: &OssaApp, name: &str) -> usize {
    app.editor()
        .document()
        .skeleton
        .layout()
        .index(name)
        .unwrap_or_else(|| panic!("no coordinate {name}"))
}

/// Index of bone `name` in the editor's document.
pub fn bone(app: &OssaApp, name: &str) -> usize {
    app.editor()
        .document()
        .skeleton
        .bone_index(name)
        .unwrap_or_else(|| panic!("no bone {name}"))
}

/// The texts of the notifications on screen.
pub fn notices(app: &OssaApp) -> Vec<String> {
    app.notifications()
        .items()
        .iter()
        .map(|n| n.text.clone())
        .collect()
}

/// Selects `bone` by clicking it in the bone tree, which scrolls the coordinates panel to its
/// group (groups out of view are not drawn, so their sliders exist only once revealed).
pub fn reveal(h: &mut Harness<'static, OssaApp>, bone: &str) {
    use egui_kittest::kittest::Queryable;
    // The bone tree may be scrolled (the bottom area takes a third of the window).
    h.get_by_label(bone).scroll_to_me();
    h.run();
    h.get_by_label(bone).click();
    h.run();
}

/// Types `text` and Enter into the numeric field of coordinate `dof` (its label is `DOF value`).
/// Rows scrolled out of view show only their slider, so the slider is scrolled into view first.
pub fn type_into(h: &mut Harness<'static, OssaApp>, dof: &str, text: &str) {
    use egui_kittest::kittest::Queryable;
    let bone = dof.split_once('.').map_or(dof, |(b, _)| b);
    reveal(h, bone);
    h.get_by_label(dof).scroll_to_me();
    h.run();
    let label = &format!("{dof} value");
    h.get_by_label(label).click();
    h.run();
    h.get_by_label(label).type_text(text);
    h.run();
    h.key_press(egui::Key::Enter);
    h.run();
}

/// The screen point (egui points) of a world point in the editor's viewport.
pub fn screen_of(app: &OssaApp, world: glam::Vec3) -> egui::Pos2 {
    let vp = app.viewport().viewport().expect("the viewport was drawn");
    let p = app
        .viewport()
        .camera()
        .world_to_screen(world, vp)
        .expect("in front of the camera");
    egui::pos2(p.x, p.y)
}

/// Queues setting each named coordinate (clamped to its limits) and runs the frames.
pub fn set_coordinates(h: &mut Harness<'static, OssaApp>, values: &[(&str, f64)]) {
    for &(name, value) in values {
        let d = dof(h.state(), name);
        h.state_mut().queue(crate::app::command::Command::Edit(
            ossa_model::edit::EditCommand::SetCoordinate {
                dof: d,
                value,
                clamp: true,
            },
        ));
    }
    h.run();
}

/// The editor on the built-in humanoid with the side panels off (their widths follow their
/// contents, which would move the viewport under the cursor in the middle of a check).
pub fn started_without_side_panels() -> Harness<'static, OssaApp> {
    let mut h = Harness::builder()
        .with_size(SIZE)
        .allow_missing_glyphs()
        .build_eframe(|cc| OssaApp::from_creation_context(cc, AppConfig::default()));
    h.run();
    h.key_press(egui::Key::N);
    h.key_press(egui::Key::T);
    h.run();
    h
}

/// The humanoid (panels shown) with the left knee keyed at 0 s (0.5 rad) and 0.5 s (1.0 rad);
/// returns the harness, the knee bone and its coordinate.
pub fn keyed_knee() -> (Harness<'static, OssaApp>, usize, usize) {
    use ossa_model::animation::{AnimationEdit, KeyMode};
    let mut h = humanoid();
    h.run();
    let knee_bone = bone(h.state(), "knee_l");
    let knee = dof(h.state(), "knee_l.angle");
    for (time, value) in [(0.0, 0.5), (0.5, 1.0)] {
        set_coordinates(&mut h, &[("knee_l.angle", value)]);
        h.state_mut().queue(crate::app::command::Command::Edit(
            ossa_model::edit::EditCommand::Animation(AnimationEdit::InsertKeys {
                time,
                dofs: vec![knee],
                mode: KeyMode::Nearest,
            }),
        ));
        h.run();
    }
    (h, knee_bone, knee)
}

/// The pole handle of `bone`'s limb in the editor: the limb, the handle's world point and
/// whether the pole was placed (not a suggestion).
pub fn pole_handle(app: &OssaApp, bone: usize) -> (ossa_model::ik::Limb, glam::Vec3, bool) {
    let doc = app.editor().document();
    crate::app::viewport::pole::handle(&doc.skeleton, app.world_from_bone(), &doc.ik_layer, bone)
        .unwrap_or_else(|| panic!("bone {bone}'s limb has a pole handle"))
}

/// A primary-button press (`pressed`) or release at `pos` with `modifiers`.
pub fn primary_button(
    h: &Harness<'_, OssaApp>,
    pos: egui::Pos2,
    pressed: bool,
    modifiers: egui::Modifiers,
) {
    h.event(egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers,
    });
}

/// Presses at `from`, moves to `to` in `steps` frames, holds a few frames there, releases.
pub fn drag(h: &mut Harness<'_, OssaApp>, from: egui::Pos2, to: egui::Pos2, steps: usize) {
    h.hover_at(from);
    h.step();
    primary_button(h, from, true, egui::Modifiers::NONE);
    h.step();
    for i in 1..=steps {
        h.hover_at(from + (to - from) * (i as f32 / steps as f32));
        h.step();
    }
    for _ in 0..5 {
        h.hover_at(to);
        h.step();
    }
    primary_button(h, to, false, egui::Modifiers::NONE);
    h.step();
    h.run();
}
