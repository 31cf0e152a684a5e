//! The eframe editor.
pub mod camera;
pub mod render;
