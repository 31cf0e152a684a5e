//! A persistent GPU mesh: topology uploaded once, vertices rewritten every frame (skinning,
//! weight colors), drawn solid, as a wireframe, or both.

use eframe::wgpu;
use eframe::wgpu::util::DeviceExt;

use super::palette;
use super::pipelines::Pipelines;
use super::vertex::{Rgba, SolidVertex};

/// Why a mesh could not be put on the GPU.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MeshGpuError {
    /// A buffer would exceed the device's `max_buffer_size`.
    #[error("mesh too large for the GPU: {what} needs {bytes} bytes, the device allows {limit}")]
    TooLarge {
        /// Which buffer.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The device limit.
        limit: u64,
    },
}

/// How a mesh is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MeshDisplay {
    /// Lit surface only.
    Solid,
    /// Edges only.
    Wireframe,
    /// Lit surface with its edges on top.
    #[default]
    SolidAndWireframe,
    /// Not drawn.
    Hidden,
}

impl MeshDisplay {
    /// True when the surface is drawn.
    pub fn draws_surface(self) -> bool {
        matches!(self, Self::Solid | Self::SolidAndWireframe)
    }

    /// True when the edges are drawn.
    pub fn draws_edges(self) -> bool {
        matches!(self, Self::Wireframe | Self::SolidAndWireframe)
    }
}

/// A triangle mesh living on the GPU.
pub struct MeshGpu {
    /// How to draw it.
    pub display: MeshDisplay,
    /// Vertex buffer of `vertex_capacity` [`SolidVertex`]es.
    vertices: wgpu::Buffer,
    /// Number of vertices the buffer holds.
    vertex_capacity: u32,
    /// Triangle list indices (only triangles whose indices are all in range).
    triangle_indices: wgpu::Buffer,
    /// Number of triangle indices.
    triangle_index_count: u32,
    /// Line list indices of the unique edges.
    edge_indices: wgpu::Buffer,
    /// Number of edge indices.
    edge_index_count: u32,
    /// The wire color uniform (`shaders/mesh_wire.wgsl`).
    wire_uniform: wgpu::Buffer,
    /// Bind group of `wire_uniform`.
    wire_bind_group: wgpu::BindGroup,
}

impl MeshGpu {
    /// Uploads the topology of a mesh with `vertex_count` vertices; triangles referring to a
    /// vertex past the end are dropped. Vertices start zeroed: call [`Self::write_vertices`].
    ///
    /// # Errors
    /// [`MeshGpuError::TooLarge`] when a buffer would exceed the device limit.
    pub fn new(
        device: &wgpu::Device,
        pipelines: &Pipelines,
        triangle_indices: &[u32],
        vertex_count: u32,
    ) -> Result<Self, MeshGpuError> {
        let triangles: Vec<u32> = triangle_indices
            .chunks_exact(3)
            .filter(|triangle| triangle.iter().all(|&index| index < vertex_count))
            .flatten()
            .copied()
            .collect();
        let edges = unique_edges(&triangles);
        let limit = device.limits().max_buffer_size;
        let vertex_bytes = u64::from(vertex_count.max(1)) * size_of::<SolidVertex>() as u64;
        for (what, bytes) in [
            ("the vertex buffer", vertex_bytes),
            ("the triangle indices", 4 * triangles.len() as u64),
            ("the edge indices", 4 * edges.len() as u64),
        ] {
            if bytes > limit {
                return Err(MeshGpuError::TooLarge { what, bytes, limit });
            }
        }
        let index_buffer = |label, indices: &[u32]| {
            // A zero-sized buffer cannot be bound; keep one dummy element.
            let contents: &[u32] = if indices.is_empty() { &[0] } else { indices };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytemuck::cast_slice(contents),
                usage: wgpu::BufferUsages::INDEX,
            })
        };
        let vertices = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ossa mesh vertices"),
            size: vertex_bytes,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let wire_uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ossa mesh wire color"),
            contents: bytemuck::cast_slice(&palette::MESH_WIRE),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let wire_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ossa mesh wire color"),
            layout: &pipelines.wire_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: wire_uniform.as_entire_binding(),
            }],
        });
        Ok(Self {
            display: MeshDisplay::default(),
            vertices,
            vertex_capacity: vertex_count,
            triangle_indices: index_buffer("ossa mesh triangles", &triangles),
            triangle_index_count: triangles.len() as u32,
            edge_indices: index_buffer("ossa mesh edges", &edges),
            edge_index_count: edges.len() as u32,
            wire_uniform,
            wire_bind_group,
        })
    }

    /// Number of vertices the mesh holds.
    pub fn vertex_count(&self) -> u32 {
        self.vertex_capacity
    }

    /// Number of triangles drawn.
    pub fn triangle_count(&self) -> u32 {
        self.triangle_index_count / 3
    }

    /// Number of unique edges drawn in wireframe.
    pub fn edge_count(&self) -> u32 {
        self.edge_index_count / 2
    }

    /// Replaces the vertices (positions in world meters, normals, sRGB colors). Extra vertices
    /// beyond [`Self::vertex_count`] are ignored; missing ones keep their previous value.
    pub fn write_vertices(&self, queue: &wgpu::Queue, vertices: &[SolidVertex]) {
        let count = vertices.len().min(self.vertex_capacity as usize);
        debug_assert_eq!(
            vertices.len(),
            self.vertex_capacity as usize,
            "vertex count mismatch"
        );
        if count > 0 {
            queue.write_buffer(&self.vertices, 0, bytemuck::cast_slice(&vertices[..count]));
        }
    }

    /// Sets the wireframe color: rgb sRGB, alpha how much it replaces the vertex colors
    /// (0 shows the vertex colors, e.g. skin weights, as the wire color).
    pub fn set_wire_color(&self, queue: &wgpu::Queue, color: Rgba) {
        queue.write_buffer(&self.wire_uniform, 0, bytemuck::cast_slice(&color));
    }

    /// Records the surface draw (the solid pipeline and frame bind group must be set).
    pub(crate) fn draw_surface(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.triangle_index_count == 0 {
            return;
        }
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.triangle_indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.triangle_index_count, 0, 0..1);
    }

    /// Records the edge draw (the mesh wire pipeline and frame bind group must be set).
    pub(crate) fn draw_edges(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.edge_index_count == 0 {
            return;
        }
        pass.set_bind_group(1, &self.wire_bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.edge_indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.edge_index_count, 0, 0..1);
    }
}

/// The unique undirected edges of a triangle list, as a line-list index array.
pub fn unique_edges(triangle_indices: &[u32]) -> Vec<u32> {
    let mut edges: Vec<(u32, u32)> = triangle_indices
        .chunks_exact(3)
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .filter(|(a, b)| a != b)
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges.into_iter().flat_map(|(a, b)| [a, b]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quad_of_two_triangles_has_five_edges() {
        let edges = unique_edges(&[0, 1, 2, 0, 2, 3]);
        assert_eq!(edges, vec![0, 1, 0, 2, 0, 3, 1, 2, 2, 3]);
    }

    #[test]
    fn a_closed_tetrahedron_has_six_edges_and_degenerate_ones_are_skipped() {
        let edges = unique_edges(&[0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0, 4, 4, 5]);
        assert_eq!(edges.len() / 2, 7);
    }
}
