//! What the rotation lab adds to the viewport (gimbal rings, interpolation paths on a sphere,
//! ghost bones): the lab fills these lists before the viewport draws, the viewport appends them to
//! its scene. Reused frame after frame (no allocation once grown).

use crate::app::render::LineList;

/// The lab's lines for this frame, in world meters.
#[derive(Clone, Debug, Default)]
pub struct LabScene {
    /// Lines depth-tested with the scene.
    pub lines: LineList,
    /// Lines drawn on top of the scene (rings, paths).
    pub overlay: LineList,
    /// Short labels at world points (ring names, legend at path ends).
    pub tags: Vec<(glam::Vec3, &'static str)>,
}

impl LabScene {
    /// Empties the lists, keeping their allocations.
    pub fn clear(&mut self) {
        self.lines.clear();
        self.overlay.clear();
        self.tags.clear();
    }

    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty() && self.overlay.is_empty() && self.tags.is_empty()
    }
}
