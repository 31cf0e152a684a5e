//! The eframe editor.
//!
//! [`OssaApp`] owns the document (through [`Editor`](crate::model::edit::Editor): the document
//! and its undo history) and the panels. Every user intent — menu item, shortcut, toolbar
//! button, panel click, timeline or viewport action, preference toggle, dialog answer, document
//! edit — is one value of one enum, `command::Command`. Each frame:
//!
//! 1. `keys::KeyReader` (the only code that reads key presses) turns the frame's shortcuts
//!    into commands, from one table, `shortcuts::SHORTCUTS`;
//! 2. every panel draws from a read-only [`panels::ViewContext`] through the one [`panels::Panel`]
//!    contract and pushes its commands into the same queue (`layout.rs`);
//! 3. [`OssaApp::handle`] (`command_handling.rs`) acts on each command: every document change
//!    is an `EditCommand` through the editor; viewport and timeline commands go to their states'
//!    methods.

pub mod camera;
pub mod render;

#[allow(clippy::module_inception)]
pub(crate) mod app;
mod clipboard_handling;
pub(crate) mod command;
mod command_handling;
mod documents;
pub(crate) mod files;
mod frame;
pub(crate) mod keys;
pub(crate) mod lab;
// The web page's launch rules: used by the web entry (`src/web`), tested natively.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(crate) mod launch;
mod layout;
pub mod panels;
mod posing;
pub(crate) mod shortcuts;
pub(crate) mod state;
mod transform_handling;
pub(crate) mod viewport;
mod workspace;

pub use app::{AppConfig, OssaApp};

/// Opens the editor window on `open` (a file or `builtin:NAME`; the humanoid when `None`) and
/// runs until it is closed (the desktop; the web version starts in `crate::web`).
#[cfg(not(target_arch = "wasm32"))]
pub fn run(open: Option<String>) -> eframe::Result {
    run_with(AppConfig::for_desktop(open))
}

/// Opens the editor window with `config` (the lab, a lesson) and runs until it is closed.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_with(config: AppConfig) -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default()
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
        Box::new(move |cc| Ok(Box::new(OssaApp::from_creation_context(cc, config)))),
    )
}
