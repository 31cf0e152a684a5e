//! The offscreen render target: color (multisampled when supported, resolved into a sampleable
//! texture) and depth, recreated only when the size changes.

use eframe::wgpu;

/// Depth format of the target (reversed Z: cleared to 0, `Greater` passes).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Storage format of the texture egui samples (egui wants non-sRGB-aware `Rgba8Unorm`).
pub const RESOLVED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Preferred multisample count.
pub const PREFERRED_SAMPLES: u32 = 4;

/// What the adapter lets us do with the color target, decided once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TargetFormats {
    /// Format the pipelines render to: `Rgba8UnormSrgb` (hardware encodes) or `Rgba8Unorm`
    /// (the shaders encode sRGB themselves, on backends without view formats such as WebGL2).
    pub render_format: wgpu::TextureFormat,
    /// 4 when the adapter can multisample and resolve both formats, else 1.
    pub sample_count: u32,
}

impl TargetFormats {
    /// Chooses formats and sample count for `adapter`.
    pub fn for_adapter(adapter: &wgpu::Adapter) -> Self {
        let view_formats = adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::VIEW_FORMATS);
        let render_format = if view_formats {
            RESOLVED_FORMAT.add_srgb_suffix()
        } else {
            RESOLVED_FORMAT
        };
        let color = adapter.get_texture_format_features(render_format).flags;
        let depth = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
        let msaa = color.sample_count_supported(PREFERRED_SAMPLES)
            && color.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
            && depth.sample_count_supported(PREFERRED_SAMPLES);
        Self {
            render_format,
            sample_count: if msaa { PREFERRED_SAMPLES } else { 1 },
        }
    }

    /// The same formats without multisampling (cheaper on software rasterizers, e.g. in tests).
    pub fn single_sampled(self) -> Self {
        Self {
            sample_count: 1,
            ..self
        }
    }

    /// True when the shaders must encode sRGB (the render format is not sRGB-aware).
    pub fn shader_encodes_srgb(&self) -> bool {
        !self.render_format.is_srgb()
    }
}

/// The textures of one target size.
pub struct OffscreenTarget {
    /// Size in physical pixels.
    size: [u32; 2],
    /// The sampleable, copyable result (`Rgba8Unorm` storage).
    resolved: wgpu::Texture,
    /// View of `resolved` in the render format (the attachment or the resolve target).
    resolved_render_view: wgpu::TextureView,
    /// View of `resolved` as plain `Rgba8Unorm`, for egui.
    resolved_egui_view: wgpu::TextureView,
    /// The multisampled color attachment, when multisampling.
    multisampled_view: Option<wgpu::TextureView>,
    /// The depth attachment.
    depth_view: wgpu::TextureView,
}

impl OffscreenTarget {
    /// Creates textures of `size` (each side clamped to 1..=the device limit).
    pub fn new(device: &wgpu::Device, formats: TargetFormats, size: [u32; 2]) -> Self {
        let max_side = device.limits().max_texture_dimension_2d;
        let size = size.map(|side| side.clamp(1, max_side));
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let view_formats: &[wgpu::TextureFormat] = if formats.render_format == RESOLVED_FORMAT {
            &[]
        } else {
            &[formats.render_format]
        };
        let resolved = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("ossa viewport color"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: RESOLVED_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
            view_formats,
        });
        let resolved_render_view = resolved.create_view(&wgpu::TextureViewDescriptor {
            label: Some("ossa viewport color (render view)"),
            format: Some(formats.render_format),
            ..Default::default()
        });
        let resolved_egui_view = resolved.create_view(&wgpu::TextureViewDescriptor {
            label: Some("ossa viewport color (egui view)"),
            format: Some(RESOLVED_FORMAT),
            ..Default::default()
        });
        let attachment = |label, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: formats.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let multisampled_view = (formats.sample_count > 1)
            .then(|| attachment("ossa viewport color (multisampled)", formats.render_format));
        let depth_view = attachment("ossa viewport depth", DEPTH_FORMAT);
        Self {
            size,
            resolved,
            resolved_render_view,
            resolved_egui_view,
            multisampled_view,
            depth_view,
        }
    }

    /// Size in physical pixels.
    pub fn size(&self) -> [u32; 2] {
        self.size
    }

    /// The resolved color texture (for read-back).
    pub fn color_texture(&self) -> &wgpu::Texture {
        &self.resolved
    }

    /// The resolved color as `Rgba8Unorm` holding sRGB-encoded bytes: what egui expects.
    pub fn egui_view(&self) -> &wgpu::TextureView {
        &self.resolved_egui_view
    }

    /// The color attachment for a pass and its resolve target (if multisampled); `last` passes
    /// resolve and drop the multisampled contents, earlier ones keep them for the next pass.
    pub fn color_attachment(
        &self,
        load: wgpu::LoadOp<wgpu::Color>,
        last: bool,
    ) -> wgpu::RenderPassColorAttachment<'_> {
        let (view, resolve_target, store) = match &self.multisampled_view {
            Some(multisampled) if last => (
                multisampled,
                Some(&self.resolved_render_view),
                wgpu::StoreOp::Discard,
            ),
            Some(multisampled) => (multisampled, None, wgpu::StoreOp::Store),
            None => (&self.resolved_render_view, None, wgpu::StoreOp::Store),
        };
        wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target,
            ops: wgpu::Operations { load, store },
        }
    }

    /// The depth attachment cleared to the far value (0, reversed Z); contents are not kept.
    pub fn depth_attachment(&self) -> wgpu::RenderPassDepthStencilAttachment<'_> {
        wgpu::RenderPassDepthStencilAttachment {
            view: &self.depth_view,
            depth_ops: Some(wgpu::Operations {
                load: wgpu::LoadOp::Clear(0.0),
                store: wgpu::StoreOp::Discard,
            }),
            stencil_ops: None,
        }
    }
}
