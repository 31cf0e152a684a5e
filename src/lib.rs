//! ossa: a skeletal rig editor built on hierarchical transforms, joints, generalized coordinates,
//! forward and inverse kinematics, and skinning.
//!
//! Layers: [`model`] is pure (no UI), [`io`] turns files into model values and back, [`app`] is the
//! egui editor, `cli` the headless command line (native only). The app and the CLI call the same
//! model code. On wasm32 the library is the web version of the editor (`web`: the entry point,
//! the page's status element).

pub mod app;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
/// The file formats (crate `ossa-io`).
pub use ossa_io as io;
/// The UI-free kinematics (crate `ossa-model`).
pub use ossa_model as model;
#[cfg(target_arch = "wasm32")]
pub mod web;
