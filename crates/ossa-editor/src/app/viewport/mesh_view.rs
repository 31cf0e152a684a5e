//! The document's skinned meshes in the viewport: one persistent [`MeshGpu`] per mesh (and one
//! for the DQS copy of the side-by-side comparison, beside it along the view's right vector),
//! vertices from a [`Skinner`] refreshed only
//! when the pose, the view options or the selection change, into buffers that are reused (no
//! allocation per frame once the sizes are known).

use eframe::egui_wgpu::RenderState;
use glam::{Affine3A, Vec3};
use serde::{Deserialize, Serialize};

use crate::app::render::vertex::Rgba;
use crate::app::render::{MeshDisplay, MeshGpu, SolidVertex, ViewportRenderer, palette};
use crate::model::mesh::SkinnedMesh;
use crate::model::skinning::{Skinner, SkinningMethod};

/// How the mesh surface is drawn.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeshMode {
    /// Lit surface.
    #[default]
    Solid,
    /// Edges only.
    Wireframe,
    /// Surface with its edges.
    SolidAndWireframe,
    /// Not drawn.
    Hidden,
}

impl MeshMode {
    /// The renderer's display mode.
    pub fn display(self) -> MeshDisplay {
        match self {
            MeshMode::Solid => MeshDisplay::Solid,
            MeshMode::Wireframe => MeshDisplay::Wireframe,
            MeshMode::SolidAndWireframe => MeshDisplay::SolidAndWireframe,
            MeshMode::Hidden => MeshDisplay::Hidden,
        }
    }
}

/// What the vertex colors show.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum WeightView {
    /// Plain surface color.
    #[default]
    Off,
    /// The selected bone's weight (blue 0 → red 1).
    SelectedBone,
    /// How many bones move each vertex (1 blue, 2 green, 3 yellow, 4+ red).
    Influences,
}

/// The mesh options of the View menu.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct MeshOptions {
    /// Surface / wireframe / both.
    pub mode: MeshMode,
    /// Skinning method of the main copy.
    pub method: SkinningMethod,
    /// Draw an LBS copy and a DQS copy side by side (DQS offset along the view's right).
    pub compare: bool,
    /// What the colors show.
    pub weights: WeightView,
    /// The selected bone (for the weight view).
    pub selection: Option<usize>,
}

/// Weight `w` (0..1) as a blue → green → red heat color.
pub fn heat_color(w: f32) -> Rgba {
    let w = if w.is_finite() {
        w.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (r, g, b) = if w < 0.5 {
        (0.0, 2.0 * w, 1.0 - 2.0 * w)
    } else {
        (2.0 * w - 1.0, 2.0 - 2.0 * w, 0.0)
    };
    [0.1 + 0.9 * r, 0.1 + 0.8 * g, 0.15 + 0.85 * b, 1.0]
}

/// The color of a vertex moved by `count` bones.
pub fn influence_color(count: u8) -> Rgba {
    match count {
        0 | 1 => [0.2, 0.4, 1.0, 1.0],
        2 => [0.2, 0.85, 0.3, 1.0],
        3 => [1.0, 0.9, 0.2, 1.0],
        _ => [1.0, 0.25, 0.2, 1.0],
    }
}

/// The number of bones with positive weight at each vertex.
pub fn influence_counts(mesh: &SkinnedMesh) -> Vec<u8> {
    (0..mesh.vertex_count())
        .map(|v| {
            mesh.influences()
                .of_vertex(v)
                .filter(|(_, w)| *w > 0.0)
                .count()
                .min(255) as u8
        })
        .collect()
}

/// Bounds `(lo, hi)` of the bind-pose positions of `meshes` (`None` without vertices).
fn bind_bounds(meshes: &[SkinnedMesh]) -> Option<(Vec3, Vec3)> {
    let (lo, hi) = meshes
        .iter()
        .flat_map(|m| m.positions())
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    lo.cmple(hi).all().then_some((lo, hi))
}

/// Where the DQS copy of the comparison goes: beside the LBS copy along the view's `right`
/// (unit), by the width of the bind-pose `bounds` seen along it and a small gap.
pub fn compare_offset(bounds: Option<(Vec3, Vec3)>, right: Vec3) -> Vec3 {
    let width = bounds.map_or(1.0, |(lo, hi)| {
        let e = hi - lo;
        (e.x * right.x).abs() + (e.y * right.y).abs() + (e.z * right.z).abs()
    });
    right * width.max(0.05) * 1.15
}

/// CPU side of one displayed mesh copy: the skinner and the vertex buffer it fills.
#[derive(Clone, Debug, Default)]
pub struct SkinnedCopy {
    /// Skinning output (world positions and normals).
    pub skinner: Skinner,
    /// The vertices handed to the GPU.
    pub vertices: Vec<SolidVertex>,
}

impl SkinnedCopy {
    /// Skins `mesh` with `method` and writes vertices offset by `offset`, colored per `colors`.
    /// Returns false when the mesh cannot be skinned with these transforms.
    pub fn update(
        &mut self,
        mesh: &SkinnedMesh,
        world_from_bone: &[Affine3A],
        method: SkinningMethod,
        offset: Vec3,
        colors: &VertexColors,
    ) -> bool {
        if self.skinner.update(mesh, world_from_bone, method).is_err() {
            return false;
        }
        self.vertices.clear();
        let s = &self.skinner;
        self.vertices.extend(
            s.positions
                .iter()
                .zip(&s.normals)
                .enumerate()
                .map(|(v, (p, n))| SolidVertex {
                    pos: (*p + offset).to_array(),
                    normal: n.to_array(),
                    color: colors.color(v),
                }),
        );
        true
    }

    /// Moves the written vertices to the last skinned positions plus `offset` (no skinning).
    pub fn offset_to(&mut self, offset: Vec3) {
        for (v, p) in self.vertices.iter_mut().zip(&self.skinner.positions) {
            v.pos = (*p + offset).to_array();
        }
    }
}

/// Where vertex colors come from.
#[derive(Copy, Clone, Debug)]
pub enum VertexColors<'a> {
    /// One color for all.
    Plain(Rgba),
    /// A weight per vertex.
    Weights(&'a [f32]),
    /// An influence count per vertex.
    Counts(&'a [u8]),
}

impl VertexColors<'_> {
    /// The color of vertex `v`.
    pub fn color(&self, v: usize) -> Rgba {
        match self {
            VertexColors::Plain(c) => *c,
            VertexColors::Weights(w) => heat_color(w.get(v).copied().unwrap_or(0.0)),
            VertexColors::Counts(c) => influence_color(c.get(v).copied().unwrap_or(1)),
        }
    }
}

/// One document mesh on the GPU.
struct MeshEntry {
    /// The main copy.
    gpu: MeshGpu,
    /// The DQS copy of the comparison (made on first use).
    compare_gpu: Option<MeshGpu>,
    /// CPU side of the main copy.
    main: SkinnedCopy,
    /// CPU side of the comparison copy.
    compare: SkinnedCopy,
    /// Bones per vertex (for the influences view).
    counts: Vec<u8>,
}

/// Which document state the GPU meshes show.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct MeshRevisions {
    /// Grows whenever the meshes may have been replaced (new document, undo, redo): the
    /// topology is uploaded again.
    pub meshes: u64,
    /// Grows with every change of the document: the vertices are skinned again.
    pub pose: u64,
}

/// All meshes of the document on the GPU, refreshed when something they show changed.
#[derive(Default)]
pub struct MeshView {
    /// The meshes revision whose topology is uploaded.
    uploaded: Option<u64>,
    entries: Vec<MeshEntry>,
    weights: Vec<f32>,
    shown: Option<(u64, MeshOptions)>,
    /// Bind-pose bounds of all meshes (the comparison offset's width).
    bind: Option<(Vec3, Vec3)>,
    /// The comparison copies' offset as last written.
    offset: Vec3,
    /// Bounds of the main copies as last skinned.
    main_bounds: Option<(Vec3, Vec3)>,
    /// Why the meshes could not be shown (reported once).
    pub error: Option<String>,
}

/// The colors `options` ask for on `mesh` (`counts`: its influence counts; `weights`: a buffer
/// reused for the selected bone's weights).
fn vertex_colors<'a>(
    options: MeshOptions,
    mesh: &SkinnedMesh,
    counts: &'a [u8],
    weights: &'a mut Vec<f32>,
) -> VertexColors<'a> {
    match (options.weights, options.selection) {
        (WeightView::SelectedBone, Some(bone)) => {
            weights.resize(mesh.vertex_count(), 0.0);
            mesh.bone_weights(bone, weights);
            VertexColors::Weights(weights)
        }
        (WeightView::Influences, _) => VertexColors::Counts(counts),
        _ => VertexColors::Plain(palette::MESH_SURFACE),
    }
}

impl VertexColors<'_> {
    /// The wireframe color over these colors: the mesh wire over a plain surface, none over a
    /// weight or count view.
    fn wire_color(&self) -> Rgba {
        if matches!(self, VertexColors::Plain(_)) {
            palette::MESH_WIRE
        } else {
            [0.0; 4]
        }
    }
}

impl MeshView {
    /// Brings the GPU meshes up to date with `meshes` at `world_from_bone` (at `revisions` of the
    /// document), the comparison copy beside the main one along the view's `right`; allocates
    /// only when the meshes were replaced.
    #[allow(clippy::too_many_arguments)] // the GPU, the meshes, their pose and how to show them
    pub fn update(
        &mut self,
        render_state: &RenderState,
        renderer: &ViewportRenderer,
        meshes: &[SkinnedMesh],
        world_from_bone: &[Affine3A],
        revisions: MeshRevisions,
        options: MeshOptions,
        right: Vec3,
    ) {
        if self.needs_upload(revisions.meshes) {
            self.rebuild(render_state, renderer, meshes);
            self.uploaded = Some(revisions.meshes);
        }
        let revision = revisions.pose;
        if self.entries.len() != meshes.len() {
            return;
        }
        let offset = compare_offset(self.bind, right);
        if self.shown == Some((revision, options)) {
            if options.compare && offset != self.offset {
                self.move_compare_copies(render_state, offset);
            }
            return;
        }
        self.offset = offset;
        for (entry, mesh) in self.entries.iter_mut().zip(meshes) {
            let display = options.mode.display();
            entry.gpu.display = display;
            let colors = vertex_colors(options, mesh, &entry.counts, &mut self.weights);
            let wire = colors.wire_color();
            let method = if options.compare {
                SkinningMethod::Lbs
            } else {
                options.method
            };
            if entry
                .main
                .update(mesh, world_from_bone, method, Vec3::ZERO, &colors)
            {
                entry
                    .gpu
                    .write_vertices(&render_state.queue, &entry.main.vertices);
                entry.gpu.set_wire_color(&render_state.queue, wire);
            }
            if options.compare {
                if entry.compare_gpu.is_none() {
                    entry.compare_gpu = MeshGpu::new(
                        &render_state.device,
                        renderer.pipelines(),
                        mesh.indices(),
                        mesh.vertex_count() as u32,
                    )
                    .ok();
                }
                if let Some(gpu) = &mut entry.compare_gpu {
                    gpu.display = display;
                    if entry.compare.update(
                        mesh,
                        world_from_bone,
                        SkinningMethod::Dqs,
                        offset,
                        &colors,
                    ) {
                        gpu.write_vertices(&render_state.queue, &entry.compare.vertices);
                        gpu.set_wire_color(&render_state.queue, wire);
                    }
                }
            }
        }
        self.shown = Some((revision, options));
        self.main_bounds = vertex_bounds(self.entries.iter().map(|e| &e.main.vertices));
    }

    /// Moves the comparison copies to `offset` from the main ones (the view turned).
    fn move_compare_copies(&mut self, render_state: &RenderState, offset: Vec3) {
        self.offset = offset;
        for entry in &mut self.entries {
            entry.compare.offset_to(offset);
            if let Some(gpu) = &entry.compare_gpu {
                gpu.write_vertices(&render_state.queue, &entry.compare.vertices);
            }
        }
    }

    /// World points above the LBS and the DQS copy of the comparison, for their labels (`None`
    /// unless comparing).
    pub fn compare_anchors(&self) -> Option<[Vec3; 2]> {
        let (_, options) = self.shown?;
        if !options.compare || options.mode == MeshMode::Hidden {
            return None;
        }
        let (lo, hi) = self.main_bounds?;
        let top = Vec3::new((lo.x + hi.x) * 0.5, hi.y, (lo.z + hi.z) * 0.5)
            + Vec3::Y * (hi - lo).max_element() * 0.06;
        Some([top, top + self.offset])
    }

    /// Whether the topology must be uploaded for the meshes at revision `meshes`.
    fn needs_upload(&self, meshes: u64) -> bool {
        self.uploaded != Some(meshes)
    }

    /// Uploads the topology of every mesh anew.
    fn rebuild(
        &mut self,
        render_state: &RenderState,
        renderer: &ViewportRenderer,
        meshes: &[SkinnedMesh],
    ) {
        self.entries.clear();
        self.shown = None;
        self.error = None;
        self.bind = bind_bounds(meshes);
        for mesh in meshes {
            match MeshGpu::new(
                &render_state.device,
                renderer.pipelines(),
                mesh.indices(),
                mesh.vertex_count() as u32,
            ) {
                Ok(gpu) => self.entries.push(MeshEntry {
                    gpu,
                    compare_gpu: None,
                    main: SkinnedCopy::default(),
                    compare: SkinnedCopy::default(),
                    counts: influence_counts(mesh),
                }),
                Err(e) => {
                    self.error = Some(format!("mesh '{}' cannot be shown: {e}", mesh.name));
                    self.entries.clear();
                    return;
                }
            }
        }
    }

    /// World-space bounds `(lo, hi)` of the copies last drawn (the comparison copy included when
    /// on); `None` while nothing is shown.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let (_, options) = self.shown?;
        if options.mode == MeshMode::Hidden {
            return None;
        }
        let copies = self.entries.iter().flat_map(|e| {
            let compare = options.compare.then_some(&e.compare.vertices);
            std::iter::once(&e.main.vertices).chain(compare)
        });
        vertex_bounds(copies)
    }

    /// Calls `f` with the GPU meshes to draw (main copies, then comparison copies when on).
    pub fn with_gpu_meshes<R>(&self, compare: bool, f: impl FnOnce(&[&MeshGpu]) -> R) -> R {
        const INLINE: usize = 16;
        let Some(first) = self.entries.first() else {
            return f(&[]);
        };
        let copies = self.entries.iter().map(|e| &e.gpu).chain(
            self.entries
                .iter()
                .filter(|_| compare)
                .filter_map(|e| e.compare_gpu.as_ref()),
        );
        let count = self.entries.len() * if compare { 2 } else { 1 };
        if count <= INLINE {
            let mut inline = [&first.gpu; INLINE];
            let mut n = 0;
            for (slot, mesh) in inline.iter_mut().zip(copies) {
                *slot = mesh;
                n += 1;
            }
            f(&inline[..n])
        } else {
            let all: Vec<&MeshGpu> = copies.collect();
            f(&all)
        }
    }
}

/// Bounds `(lo, hi)` of the positions of `copies` (`None` when empty or not finite).
fn vertex_bounds<'a>(copies: impl Iterator<Item = &'a Vec<SolidVertex>>) -> Option<(Vec3, Vec3)> {
    let (lo, hi) = copies
        .flatten()
        .map(|v| Vec3::from_array(v.pos))
        .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p), hi.max(p))
        });
    (lo.cmple(hi).all() && lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// Total vertices and triangles of `meshes` (for the status bar).
pub fn mesh_counts(meshes: &[SkinnedMesh]) -> (usize, usize) {
    meshes.iter().fold((0, 0), |(v, t), m| {
        (v + m.vertex_count(), t + m.triangle_count())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{body, fk, rigs};

    #[test]
    fn heat_and_influence_colors_are_distinct_and_bounded() {
        assert_eq!(heat_color(0.0)[0], 0.1);
        assert!(heat_color(1.0)[0] > 0.99 && heat_color(1.0)[2] < 0.2);
        assert!(heat_color(0.5)[1] > 0.85);
        assert_eq!(heat_color(f32::NAN), heat_color(0.0));
        let colors: Vec<Rgba> = (1..=4).map(influence_color).collect();
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(colors[i], colors[j]);
            }
        }
    }

    #[test]
    fn a_skinned_copy_at_rest_is_the_bind_pose_offset() {
        let skeleton = rigs::humanoid();
        let meshes = body::for_rig(rigs::Rig::Humanoid, &skeleton);
        let mesh = meshes.first().expect("the humanoid has a body");
        let world = fk::world_transforms(&skeleton, &skeleton.rest_pose());
        let mut copy = SkinnedCopy::default();
        let offset = Vec3::new(2.0, 0.0, 0.0);
        assert!(copy.update(
            mesh,
            &world,
            SkinningMethod::Dqs,
            offset,
            &VertexColors::Plain(palette::MESH_SURFACE)
        ));
        assert_eq!(copy.vertices.len(), mesh.vertex_count());
        let capacity = copy.vertices.capacity();
        assert!(copy.update(
            mesh,
            &world,
            SkinningMethod::Lbs,
            offset,
            &VertexColors::Plain(palette::MESH_SURFACE)
        ));
        assert_eq!(
            copy.vertices.capacity(),
            capacity,
            "the vertex buffer is reused"
        );
        let counts = influence_counts(mesh);
        assert!(counts.iter().all(|&c| (1..=4).contains(&c)));
        // The body's bind pose is the rest pose: skinned positions are the bind positions + offset.
        let worst = copy
            .vertices
            .iter()
            .zip(mesh.positions())
            .map(|(v, p)| (Vec3::from(v.pos) - offset - *p).length())
            .fold(0.0f32, f32::max);
        assert!(worst < 1e-4, "{worst}");
    }

    #[test]
    fn the_topology_is_uploaded_again_when_the_meshes_revision_moves_on() {
        // Keyed by a revision, not by where the mesh data lives: a replaced mesh that lands at
        // the old one's address (same sizes) is still uploaded again.
        let mut view = MeshView::default();
        assert!(view.needs_upload(0), "nothing uploaded yet");
        view.uploaded = Some(0);
        assert!(!view.needs_upload(0), "same meshes: reuse the GPU buffers");
        assert!(view.needs_upload(1), "replaced meshes: upload again");
    }
}
