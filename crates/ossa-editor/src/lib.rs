//! ossa's editor: the egui/eframe window ([`app`]) on the UI-free kinematics of `ossa-model` and
//! the file formats of `ossa-io`. On wasm32 the library is also the web version (`web`: the entry
//! point and the page's status element).
//!
//! The public surface is small: [`run`] and [`run_with`] open the window, [`AppConfig`] says what
//! opens, and [`OssaApp`] is the eframe app (for `egui_kittest` harnesses and the web runner);
//! everything else is the crate's own.

// No unsafe code of its own; on wasm32 the `wasm_bindgen` entry points expand to unsafe glue.
#![cfg_attr(not(target_arch = "wasm32"), forbid(unsafe_code))]

pub mod app;
#[cfg(target_arch = "wasm32")]
pub mod web;

/// The file formats (crate `ossa-io`), under the name the editor's code uses.
pub(crate) use ossa_io as io;
/// The UI-free kinematics (crate `ossa-model`), under the name the editor's code uses.
pub(crate) use ossa_model as model;

pub use app::{AppConfig, OssaApp};
#[cfg(not(target_arch = "wasm32"))]
pub use app::{run, run_with};

#[cfg(test)]
mod tests;
