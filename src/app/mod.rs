//! The eframe editor.
//!
//! [`OssaApp`] owns the [`Editor`](crate::model::edit::Editor) (the document and its undo
//! history). Each frame the panels (menu bar, bone tree, coordinates, status bar) and the viewport
//! draw from read-only state and return [`action::Action`]s; the app applies them after drawing in
//! [`OssaApp::handle`], so every document change is an `EditCommand` through `Editor::apply`.
//! Keyboard shortcuts come from one table, [`shortcuts::SHORTCUTS`].
//!
//! # The viewport contract
//! The central panel calls (in `app.rs`, `OssaApp::draw`)
//! ```text
//! self.actions.extend(viewport::show(ui, frame, &mut self.viewport, &ViewContext { .. }));
//! ```
//! with `frame: Option<&eframe::Frame>` (for `wgpu_render_state()`; `None` or no render state in
//! headless tests: draw nothing or a fallback), `viewport::ViewportState` (camera, renderer, drag
//! state; owned by the app, `Default`), and [`ViewContext`] below. The viewport returns
//! [`action::Action`]s: `Select`, `BeginGesture` + `Edit(SetPose / SetCoordinate)` for gizmo or IK
//! drags (the app ends the gesture when no pointer button is down), `Edit(TogglePin)` for `P`.
//! It reads its keys with `shortcuts::take_pressed(ctx, Handler::Viewport)`.

use eframe::egui;

pub mod camera;
pub mod render;

pub mod action;
#[allow(clippy::module_inception)]
pub mod app;
pub mod curve_editor;
pub mod dope_sheet;
pub mod files;
pub mod panels;
pub mod shortcuts;
pub mod state;
pub mod timeline;
pub mod viewport;

pub use app::{AppConfig, OssaApp};

use glam::Affine3A;

use crate::model::document::Document;

/// What the viewport reads each frame (everything read-only; changes go back as actions).
#[derive(Copy, Clone, Debug)]
pub struct ViewContext<'a> {
    /// The document.
    pub document: &'a Document,
    /// World transforms of the bones for the current pose (FK, computed by the app).
    pub world_from_bone: &'a [Affine3A],
    /// The selected bone.
    pub selection: Option<usize>,
    /// Grows whenever the document changes (for caches).
    pub revision: u64,
    /// Whether edits clamp to joint limits.
    pub enforce_limits: bool,
}

/// Opens the editor window on `open` (a file or `builtin:NAME`; the humanoid when `None`) and
/// runs until it is closed.
pub fn run(open: Option<String>) -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("ossa")
            .with_app_id("ossa")
            .with_inner_size([1440.0, 900.0])
            .with_min_inner_size([800.0, 500.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        "ossa",
        options,
        Box::new(move |cc| {
            Ok(Box::new(OssaApp::from_creation_context(
                cc,
                AppConfig::for_desktop(open),
            )))
        }),
    )
}
