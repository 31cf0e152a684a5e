//! The viewport renderer: uploads the frame's draw lists and encodes the passes into its own
//! offscreen target.

use eframe::wgpu;
use eframe::wgpu::util::DeviceExt;

use crate::app::camera::Camera;

use super::buffer::GrowableBuffer;
use super::lines::LineList;
use super::mesh::MeshGpu;
use super::pipelines::Pipelines;
use super::scene::SceneDraw;
use super::solids::SolidList;
use super::target::{OffscreenTarget, TargetFormats};
use super::uniforms::{FLAG_ENCODE_SRGB, FrameUniforms, ViewportStyle};
use super::vertex::{LineVertex, SolidVertex};

/// Initial room for line segments (each 64 bytes).
const INITIAL_LINE_BYTES: u64 = 4096 * 64;
/// Initial room for solid vertices (each 40 bytes).
const INITIAL_SOLID_BYTES: u64 = 16384 * 40;

/// One uploaded draw list: its buffer and how many elements were written.
struct UploadedList {
    /// GPU copy of the list.
    buffer: GrowableBuffer,
    /// Segments (lines) or vertices (solids) written this frame.
    count: u32,
}

impl UploadedList {
    /// An empty list with `initial_bytes` of room.
    fn new(device: &wgpu::Device, label: &'static str, initial_bytes: u64) -> Self {
        Self {
            buffer: GrowableBuffer::new(device, label, wgpu::BufferUsages::VERTEX, initial_bytes),
            count: 0,
        }
    }

    /// Uploads a line list (one instance per segment).
    fn upload_lines(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, lines: &LineList) {
        let bytes = bytemuck::cast_slice(&lines.vertices);
        let segment_size = 2 * size_of::<LineVertex>() as u64;
        self.count = self.buffer.write(device, queue, bytes, segment_size) as u32;
    }

    /// Uploads a solid list (whole triangles only).
    fn upload_solids(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, solids: &SolidList) {
        let bytes = bytemuck::cast_slice(&solids.vertices);
        let triangle_size = 3 * size_of::<SolidVertex>() as u64;
        self.count = 3 * self.buffer.write(device, queue, bytes, triangle_size) as u32;
    }

    /// Draws the list as segments (line pipeline set).
    fn draw_lines(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.count > 0 {
            pass.set_vertex_buffer(0, self.buffer.written());
            pass.draw(0..6, 0..self.count);
        }
    }

    /// Draws the list as triangles (solid pipeline set).
    fn draw_solids(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.count > 0 {
            pass.set_vertex_buffer(0, self.buffer.written());
            pass.draw(0..self.count, 0..1);
        }
    }
}

/// What one frame renders, and at which size.
#[derive(Copy, Clone)]
pub struct RenderFrame<'a> {
    /// The target's size in physical pixels.
    pub size_px: [u32; 2],
    /// Physical pixels per egui point (line widths are given in points).
    pub pixels_per_point: f32,
    /// The camera.
    pub camera: &'a Camera,
    /// The frame's draw lists.
    pub scene: &'a SceneDraw,
    /// The skinned meshes to draw (already uploaded).
    pub meshes: &'a [&'a MeshGpu],
}

/// Owns the pipelines, the offscreen target and the per-frame GPU buffers of one viewport.
pub struct ViewportRenderer {
    /// Background and lighting.
    pub style: ViewportStyle,
    /// Formats and sample count chosen for the adapter.
    formats: TargetFormats,
    /// Pipelines and layouts.
    pipelines: Pipelines,
    /// The frame uniform buffer.
    frame_uniforms: wgpu::Buffer,
    /// Bind group of `frame_uniforms`.
    frame_bind_group: wgpu::BindGroup,
    /// Depth-tested lines.
    lines: UploadedList,
    /// Lines on top.
    overlay_lines: UploadedList,
    /// Depth-tested triangles.
    solids: UploadedList,
    /// Triangles on top.
    overlay_solids: UploadedList,
    /// The target, once a frame has been rendered.
    target: Option<OffscreenTarget>,
    /// Incremented whenever the target is recreated (so texture registrations can follow).
    target_generation: u64,
    /// The egui texture showing the target and the target generation it was bound to.
    pub(super) egui_texture: Option<(eframe::egui::TextureId, u64)>,
}

impl ViewportRenderer {
    /// Builds pipelines for what `adapter` supports (4× MSAA and sRGB views when available).
    pub fn new(device: &wgpu::Device, adapter: &wgpu::Adapter) -> Self {
        Self::with_formats(device, TargetFormats::for_adapter(adapter))
    }

    /// Builds pipelines for explicitly chosen target formats (e.g. to test the 1× fallback).
    pub fn with_formats(device: &wgpu::Device, formats: TargetFormats) -> Self {
        let pipelines = Pipelines::new(device, formats);
        let frame_uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ossa frame uniforms"),
            contents: bytemuck::bytes_of(&FrameUniforms::new(
                &Camera::default(),
                &ViewportStyle::default(),
                [1, 1],
                1.0,
                0,
            )),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let frame_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ossa frame uniforms"),
            layout: &pipelines.frame_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: frame_uniforms.as_entire_binding(),
            }],
        });
        Self {
            style: ViewportStyle::default(),
            formats,
            lines: UploadedList::new(device, "ossa lines", INITIAL_LINE_BYTES),
            overlay_lines: UploadedList::new(device, "ossa overlay lines", INITIAL_LINE_BYTES / 4),
            solids: UploadedList::new(device, "ossa solids", INITIAL_SOLID_BYTES),
            overlay_solids: UploadedList::new(
                device,
                "ossa overlay solids",
                INITIAL_SOLID_BYTES / 4,
            ),
            pipelines,
            frame_uniforms,
            frame_bind_group,
            target: None,
            target_generation: 0,
            egui_texture: None,
        }
    }

    /// The pipelines (needed to create a [`MeshGpu`]).
    pub fn pipelines(&self) -> &Pipelines {
        &self.pipelines
    }

    /// Formats and sample count in use.
    pub fn formats(&self) -> TargetFormats {
        self.formats
    }

    /// The offscreen target of the last frame, if any.
    pub fn target(&self) -> Option<&OffscreenTarget> {
        self.target.as_ref()
    }

    /// The resolved color of the last frame as an egui-ready `Rgba8Unorm` view.
    pub fn color_view(&self) -> Option<&wgpu::TextureView> {
        self.target.as_ref().map(OffscreenTarget::egui_view)
    }

    /// GPU bytes held by the per-frame vertex buffers (they grow, never shrink).
    pub fn dynamic_buffer_bytes(&self) -> u64 {
        [
            &self.lines,
            &self.overlay_lines,
            &self.solids,
            &self.overlay_solids,
        ]
        .iter()
        .map(|list| list.buffer.capacity())
        .sum()
    }

    /// Counts target recreations; changes whenever [`Self::color_view`] is a new view.
    pub fn target_generation(&self) -> u64 {
        self.target_generation
    }

    /// Renders `frame` and submits it. Buffers grow only when a list outgrows them; the target
    /// is recreated only when the size changes.
    pub fn render(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &RenderFrame,
    ) -> wgpu::SubmissionIndex {
        let RenderFrame {
            size_px,
            pixels_per_point,
            camera,
            scene,
            meshes,
        } = *frame;
        self.ensure_target(device, size_px);
        let flags = if self.formats.shader_encodes_srgb() {
            FLAG_ENCODE_SRGB
        } else {
            0
        };
        let size_px = self.target.as_ref().map_or(size_px, OffscreenTarget::size);
        let uniforms = FrameUniforms::new(camera, &self.style, size_px, pixels_per_point, flags);
        queue.write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&uniforms));
        self.lines.upload_lines(device, queue, &scene.lines);
        self.overlay_lines
            .upload_lines(device, queue, &scene.overlay_lines);
        self.solids.upload_solids(device, queue, &scene.solids);
        self.overlay_solids
            .upload_solids(device, queue, &scene.overlay_solids);

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("ossa viewport"),
        });
        if let Some(target) = &self.target {
            let has_overlay = self.overlay_lines.count > 0 || self.overlay_solids.count > 0;
            self.encode_scene_pass(&mut encoder, target, meshes, !has_overlay);
            if has_overlay {
                self.encode_overlay_pass(&mut encoder, target);
            }
        }
        queue.submit(std::iter::once(encoder.finish()))
    }

    /// Recreates the target if its size differs from `size_px`.
    fn ensure_target(&mut self, device: &wgpu::Device, size_px: [u32; 2]) {
        let max_side = device.limits().max_texture_dimension_2d;
        let wanted = size_px.map(|side| side.clamp(1, max_side));
        if self
            .target
            .as_ref()
            .is_none_or(|target| target.size() != wanted)
        {
            self.target = Some(OffscreenTarget::new(device, self.formats, wanted));
            self.target_generation += 1;
        }
    }

    /// Background, solids, meshes and lines, all depth-tested.
    fn encode_scene_pass(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &OffscreenTarget,
        meshes: &[&MeshGpu],
        last: bool,
    ) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ossa viewport scene"),
            color_attachments: &[Some(
                target.color_attachment(wgpu::LoadOp::Clear(wgpu::Color::BLACK), last),
            )],
            depth_stencil_attachment: Some(target.depth_attachment()),
            ..Default::default()
        });
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        pass.set_pipeline(&self.pipelines.background);
        pass.draw(0..3, 0..1);

        pass.set_pipeline(&self.pipelines.solid);
        self.solids.draw_solids(&mut pass);
        for mesh in meshes.iter().filter(|mesh| mesh.display.draws_surface()) {
            mesh.draw_surface(&mut pass);
        }

        pass.set_pipeline(&self.pipelines.line);
        self.lines.draw_lines(&mut pass);

        pass.set_pipeline(&self.pipelines.mesh_wire);
        for mesh in meshes.iter().filter(|mesh| mesh.display.draws_edges()) {
            mesh.draw_edges(&mut pass);
        }
    }

    /// Overlay solids and lines over the finished scene, with a fresh depth buffer.
    fn encode_overlay_pass(&self, encoder: &mut wgpu::CommandEncoder, target: &OffscreenTarget) {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ossa viewport overlay"),
            color_attachments: &[Some(target.color_attachment(wgpu::LoadOp::Load, true))],
            depth_stencil_attachment: Some(target.depth_attachment()),
            ..Default::default()
        });
        pass.set_bind_group(0, &self.frame_bind_group, &[]);
        pass.set_pipeline(&self.pipelines.solid);
        self.overlay_solids.draw_solids(&mut pass);
        pass.set_pipeline(&self.pipelines.line);
        self.overlay_lines.draw_lines(&mut pass);
    }
}
