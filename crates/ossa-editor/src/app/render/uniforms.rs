//! The per-frame uniform block (mirrors `Frame` in `shaders/common.wgsl`) and the look settings
//! it is computed from.

use bytemuck::{Pod, Zeroable};
use glam::{Vec3, Vec4};

use crate::app::camera::Camera;

use super::palette;
use super::vertex::Rgba;

/// Bit of [`FrameUniforms::flags`]: the shader must encode sRGB because the target cannot.
pub const FLAG_ENCODE_SRGB: u32 = 1;

/// Look of the viewport: background and lighting. Colors are sRGB-encoded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewportStyle {
    /// Background color at the top edge.
    pub background_top: Rgba,
    /// Background color at the bottom edge.
    pub background_bottom: Rgba,
    /// Ambient light from straight above (sRGB-encoded intensity per channel).
    pub sky_ambient: Rgba,
    /// Ambient light from straight below.
    pub ground_ambient: Rgba,
    /// Diffuse strength of the headlight that follows the camera.
    pub headlight: f32,
    /// Direction toward the headlight in camera coordinates (x right, y up, z toward the viewer).
    pub headlight_in_view: Vec3,
}

impl Default for ViewportStyle {
    fn default() -> Self {
        Self {
            background_top: palette::BACKGROUND_TOP,
            background_bottom: palette::BACKGROUND_BOTTOM,
            sky_ambient: [0.62, 0.64, 0.68, 1.0],
            ground_ambient: [0.36, 0.35, 0.34, 1.0],
            headlight: 0.72,
            headlight_in_view: Vec3::new(-0.35, 0.55, 1.0),
        }
    }
}

/// The uniform block shared by every viewport shader (std140-compatible, 192 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// Column-major `clip_from_world`.
    pub clip_from_world: [f32; 16],
    /// Eye position (w = 1) or direction toward the eye (w = 0, orthographic).
    pub eye: [f32; 4],
    /// Direction toward the headlight (xyz) and its strength (w).
    pub light: [f32; 4],
    /// Linear sky ambient.
    pub sky: [f32; 4],
    /// Linear ground ambient.
    pub ground: [f32; 4],
    /// Linear background at the top.
    pub background_top: [f32; 4],
    /// Linear background at the bottom.
    pub background_bottom: [f32; 4],
    /// Viewport size in physical pixels.
    pub viewport_px: [f32; 2],
    /// Clip-space w of the near plane (0 when orthographic).
    pub near_w: f32,
    /// Physical pixels per logical point.
    pub pixels_per_point: f32,
    /// `FLAG_*` bits.
    pub flags: u32,
    /// Padding to a 16-byte multiple.
    pub padding: [u32; 3],
}

impl FrameUniforms {
    /// The uniforms for one frame of `camera` at `size_px`.
    pub fn new(
        camera: &Camera,
        style: &ViewportStyle,
        size_px: [u32; 2],
        pixels_per_point: f32,
        flags: u32,
    ) -> Self {
        let camera = &camera.sanitized();
        let [width, height] = size_px.map(|v| v.max(1) as f32);
        let eye = if camera.orthographic {
            camera.back().extend(0.0)
        } else {
            camera.eye().extend(1.0)
        };
        let light_view = style.headlight_in_view.try_normalize().unwrap_or(Vec3::Z);
        let light_world = camera.right() * light_view.x
            + camera.up() * light_view.y
            + camera.back() * light_view.z;
        Self {
            clip_from_world: camera.clip_from_world(width / height).to_cols_array(),
            eye: eye.to_array(),
            light: light_world.extend(style.headlight).to_array(),
            sky: linear_rgba(style.sky_ambient),
            ground: linear_rgba(style.ground_ambient),
            background_top: linear_rgba(style.background_top),
            background_bottom: linear_rgba(style.background_bottom),
            viewport_px: [width, height],
            near_w: if camera.orthographic {
                0.0
            } else {
                camera.near()
            },
            pixels_per_point: if pixels_per_point.is_finite() && pixels_per_point > 0.0 {
                pixels_per_point
            } else {
                1.0
            },
            flags,
            padding: [0; 3],
        }
    }
}

/// The linear value of one sRGB-encoded channel in 0..1 (the exact sRGB transfer function).
pub fn linear_from_srgb(encoded: f32) -> f32 {
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB encoding of one linear channel in 0..1 (inverse of [`linear_from_srgb`]).
pub fn srgb_from_linear(linear: f32) -> f32 {
    let linear = linear.clamp(0.0, 1.0);
    if linear <= 0.003_130_8 {
        linear * 12.92
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// A color with its rgb decoded to linear light, alpha unchanged.
fn linear_rgba(color: Rgba) -> [f32; 4] {
    let [r, g, b, a] = color;
    Vec4::new(
        linear_from_srgb(r),
        linear_from_srgb(g),
        linear_from_srgb(b),
        a,
    )
    .to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_block_is_192_bytes() {
        assert_eq!(size_of::<FrameUniforms>(), 192);
    }

    #[test]
    fn srgb_transfer_round_trips_and_hits_reference_points() {
        // sRGB 0.5 is 21.4 % linear; 1 stays 1.
        assert!((linear_from_srgb(0.5) - 0.214_041).abs() < 1e-5);
        assert!((linear_from_srgb(1.0) - 1.0).abs() < 1e-6);
        for i in 0..=100 {
            let v = i as f32 / 100.0;
            assert!(
                (srgb_from_linear(linear_from_srgb(v)) - v).abs() < 1e-5,
                "{v}"
            );
        }
    }
}
