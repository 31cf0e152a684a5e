//! GPU vertex formats shared by the CPU-side draw lists, the meshes and the pipelines.
//!
//! Colors are sRGB-encoded floats in 0..1 with straight alpha (the same numbers as an
//! `egui::Color32` divided by 255); the shaders decode them to linear light before shading.

use bytemuck::{Pod, Zeroable};
use eframe::wgpu;

/// An sRGB-encoded RGBA color with straight alpha, each channel in 0..1.
pub type Rgba = [f32; 4];

/// One end of a line segment: lines are stored as consecutive pairs (a, b).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// Position in world meters.
    pub pos: [f32; 3],
    /// Screen-space width in points (logical pixels) at this end.
    pub width: f32,
    /// sRGB-encoded color.
    pub color: Rgba,
}

/// A vertex of a lit triangle (bones, joints, gizmo handles, skinned meshes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct SolidVertex {
    /// Position in world meters.
    pub pos: [f32; 3],
    /// Unit normal in world space (flipped toward the viewer in the shader, so either side works).
    pub normal: [f32; 3],
    /// sRGB-encoded color.
    pub color: Rgba,
}

impl LineVertex {
    /// Instance layout of a whole segment: the pair (a, b) read as one instance of a quad.
    pub(crate) const SEGMENT_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: 2 * size_of::<LineVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32, 2 => Float32x4,
            3 => Float32x3, 4 => Float32, 5 => Float32x4,
        ],
    };
}

impl SolidVertex {
    /// Per-vertex layout: position, normal, color.
    pub(crate) const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: size_of::<SolidVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4],
    };
}

/// Converts an egui color to the straight-alpha sRGB floats the vertices store.
pub fn rgba_from_color32(color: eframe::egui::Color32) -> Rgba {
    let [r, g, b, a] = color.to_srgba_unmultiplied();
    [r, g, b, a].map(|channel| f32::from(channel) / 255.0)
}
