//! The per-frame draw lists the app fills and the renderer uploads.

use super::lines::LineList;
use super::solids::SolidList;

/// Everything the viewport draws besides persistent meshes; reused frame after frame.
///
/// Scene primitives are depth-tested against each other and the meshes. Overlay primitives are
/// drawn afterwards on top of the scene, depth-tested only among themselves (gizmos, x-ray bones).
#[derive(Clone, Debug, Default)]
pub struct SceneDraw {
    /// Depth-tested lines: grid, axes, rails, arcs, bone outlines.
    pub lines: LineList,
    /// Lines drawn on top of the scene.
    pub overlay_lines: LineList,
    /// Depth-tested lit triangles: bones, joint spheres.
    pub solids: SolidList,
    /// Lit triangles drawn on top of the scene (gizmo handles).
    pub overlay_solids: SolidList,
}

impl SceneDraw {
    /// Empties all lists, keeping their allocations.
    pub fn clear(&mut self) {
        self.lines.clear();
        self.overlay_lines.clear();
        self.solids.clear();
        self.overlay_solids.clear();
    }
}
