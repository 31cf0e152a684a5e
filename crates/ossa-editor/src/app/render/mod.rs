//! The 3D viewport renderer.
//!
//! The scene is rendered with wgpu into an offscreen target of our own (color + depth, 4× MSAA
//! resolved when the adapter supports it) and shown as an egui texture, so the same path works in
//! eframe, in `egui_kittest` on lavapipe and in a browser. egui's own pass never needs depth.
//!
//! Per frame the app clears a [`SceneDraw`], appends primitives (grid, bones, gizmos), updates any
//! [`MeshGpu`] vertices, and calls [`show`] (or [`ViewportRenderer::render`] directly).
//!
//! Colors are sRGB-encoded floats; shading happens in linear light and the target stores sRGB.
//! Depth is reversed Z (see [`crate::app::camera`]).

pub mod bone_shape;
pub mod buffer;
pub mod controls;
pub mod lines;
pub mod mesh;
pub mod palette;
pub mod pipelines;
pub mod renderer;
pub mod scene;
pub mod solids;
pub mod target;
#[doc(hidden)]
pub mod testing;
pub mod uniforms;
pub mod vertex;
pub mod view;

pub use controls::camera_controls;
pub use lines::{ArcShape, LineList};
pub use mesh::{MeshDisplay, MeshGpu, MeshGpuError};
pub use renderer::{RenderFrame, ViewportRenderer};
pub use scene::SceneDraw;
pub use solids::SolidList;
pub use target::TargetFormats;
pub use uniforms::ViewportStyle;
pub use vertex::{LineVertex, Rgba, SolidVertex, rgba_from_color32};
pub use view::{show, viewport_rect};
