//! The viewport's render pipelines and bind group layouts, built once per renderer.

use std::num::NonZeroU64;

use eframe::wgpu;

use super::target::{DEPTH_FORMAT, TargetFormats};
use super::uniforms::FrameUniforms;
use super::vertex::{LineVertex, SolidVertex};

/// WGSL shared by every shader (uniforms and color helpers).
const COMMON_WGSL: &str = include_str!("shaders/common.wgsl");

/// Solid triangles are pushed this far back (reversed Z: negative) so lines drawn on their
/// surface, such as bone outlines and mesh wireframes, win the depth test.
const SOLID_DEPTH_BIAS: wgpu::DepthBiasState = wgpu::DepthBiasState {
    constant: -4,
    slope_scale: -1.5,
    clamp: 0.0,
};

/// All pipelines plus the layouts their bind groups are made from.
pub struct Pipelines {
    /// Group 0 of every pipeline: the [`FrameUniforms`] block.
    pub frame_layout: wgpu::BindGroupLayout,
    /// Group 1 of the mesh wire pipeline: the per-mesh wire color.
    pub wire_layout: wgpu::BindGroupLayout,
    /// Full-screen gradient.
    pub background: wgpu::RenderPipeline,
    /// Lit, depth-writing triangles ([`SolidVertex`]).
    pub solid: wgpu::RenderPipeline,
    /// Instanced wide line segments ([`LineVertex`] pairs), depth-tested, blended.
    pub line: wgpu::RenderPipeline,
    /// One-pixel mesh edges (indexed line list over [`SolidVertex`]).
    pub mesh_wire: wgpu::RenderPipeline,
}

impl Pipelines {
    /// Compiles the shaders and builds the pipelines for `formats`.
    pub fn new(device: &wgpu::Device, formats: TargetFormats) -> Self {
        let frame_layout = uniform_layout(
            device,
            "ossa frame uniforms",
            size_of::<FrameUniforms>() as u64,
        );
        let wire_layout = uniform_layout(device, "ossa mesh wire uniforms", 16);
        let frame_only = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ossa viewport (frame)"),
            bind_group_layouts: &[Some(&frame_layout)],
            immediate_size: 0,
        });
        let frame_and_wire = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ossa viewport (frame + wire)"),
            bind_group_layouts: &[Some(&frame_layout), Some(&wire_layout)],
            immediate_size: 0,
        });
        let builder = PipelineBuilder { device, formats };
        let background = builder.build(&PipelineSpec {
            label: "ossa background",
            source: include_str!("shaders/background.wgsl"),
            entry: ("vs_background", "fs_background"),
            layout: &frame_only,
            buffers: &[],
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth: (
                false,
                wgpu::CompareFunction::Always,
                wgpu::DepthBiasState::default(),
            ),
            blend: None,
        });
        let solid = builder.build(&PipelineSpec {
            label: "ossa solids",
            source: include_str!("shaders/solids.wgsl"),
            entry: ("vs_solid", "fs_solid"),
            layout: &frame_only,
            buffers: &[Some(SolidVertex::LAYOUT)],
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth: (true, wgpu::CompareFunction::Greater, SOLID_DEPTH_BIAS),
            blend: None,
        });
        let line = builder.build(&PipelineSpec {
            label: "ossa lines",
            source: include_str!("shaders/lines.wgsl"),
            entry: ("vs_line", "fs_line"),
            layout: &frame_only,
            buffers: &[Some(LineVertex::SEGMENT_LAYOUT)],
            topology: wgpu::PrimitiveTopology::TriangleList,
            depth: (
                false,
                wgpu::CompareFunction::GreaterEqual,
                wgpu::DepthBiasState::default(),
            ),
            blend: Some(wgpu::BlendState::ALPHA_BLENDING),
        });
        let mesh_wire = builder.build(&PipelineSpec {
            label: "ossa mesh wire",
            source: include_str!("shaders/mesh_wire.wgsl"),
            entry: ("vs_wire", "fs_wire"),
            layout: &frame_and_wire,
            buffers: &[Some(SolidVertex::LAYOUT)],
            topology: wgpu::PrimitiveTopology::LineList,
            depth: (
                false,
                wgpu::CompareFunction::GreaterEqual,
                wgpu::DepthBiasState::default(),
            ),
            blend: None,
        });
        Self {
            frame_layout,
            wire_layout,
            background,
            solid,
            line,
            mesh_wire,
        }
    }
}

/// A uniform-buffer bind group layout with one binding of `size` bytes, visible to both stages.
fn uniform_layout(device: &wgpu::Device, label: &str, size: u64) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: NonZeroU64::new(size),
            },
            count: None,
        }],
    })
}

/// What differs between the pipelines.
struct PipelineSpec<'a> {
    /// Debug label.
    label: &'static str,
    /// The shader's own WGSL, appended to [`COMMON_WGSL`].
    source: &'static str,
    /// Vertex and fragment entry points.
    entry: (&'static str, &'static str),
    /// Pipeline layout.
    layout: &'a wgpu::PipelineLayout,
    /// Vertex buffer layouts.
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    /// Primitive topology.
    topology: wgpu::PrimitiveTopology,
    /// Depth write, depth compare and depth bias.
    depth: (bool, wgpu::CompareFunction, wgpu::DepthBiasState),
    /// Color blending (None replaces).
    blend: Option<wgpu::BlendState>,
}

/// Shared settings of every pipeline: the target formats and sample count.
struct PipelineBuilder<'a> {
    /// The device.
    device: &'a wgpu::Device,
    /// Target formats.
    formats: TargetFormats,
}

impl PipelineBuilder<'_> {
    /// Compiles `spec.source` (with the common prelude) and builds its pipeline.
    fn build(&self, spec: &PipelineSpec<'_>) -> wgpu::RenderPipeline {
        let source = format!("{COMMON_WGSL}\n{}", spec.source);
        let module = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(spec.label),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        let (depth_write, depth_compare, bias) = spec.depth;
        self.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(spec.label),
                layout: Some(spec.layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(spec.entry.0),
                    compilation_options: Default::default(),
                    buffers: spec.buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology: spec.topology,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(depth_compare),
                    stencil: wgpu::StencilState::default(),
                    bias,
                }),
                multisample: wgpu::MultisampleState {
                    count: self.formats.sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(spec.entry.1),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: self.formats.render_format,
                        blend: spec.blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
    }
}
