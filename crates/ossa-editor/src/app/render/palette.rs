//! Default viewport colors (sRGB-encoded, straight alpha), close to Blender's default theme.

use super::vertex::Rgba;

/// The X axis (red).
pub const AXIS_X: Rgba = [1.0, 0.2, 0.32, 1.0];
/// The Y axis (green).
pub const AXIS_Y: Rgba = [0.55, 0.86, 0.0, 1.0];
/// The Z axis (blue).
pub const AXIS_Z: Rgba = [0.16, 0.56, 1.0, 1.0];
/// Ordinary ground grid lines.
pub const GRID_MINOR: Rgba = [0.45, 0.46, 0.49, 0.45];
/// Every tenth ground grid line.
pub const GRID_MAJOR: Rgba = [0.56, 0.57, 0.6, 0.75];
/// Background at the top of the viewport.
pub const BACKGROUND_TOP: Rgba = [0.25, 0.27, 0.31, 1.0];
/// Background at the bottom of the viewport.
pub const BACKGROUND_BOTTOM: Rgba = [0.13, 0.14, 0.16, 1.0];
/// An unselected bone body.
pub const BONE: Rgba = [0.62, 0.62, 0.63, 1.0];
/// A selected bone body.
pub const BONE_SELECTED: Rgba = [0.35, 0.59, 1.0, 1.0];
/// The active bone body.
pub const BONE_ACTIVE: Rgba = [0.62, 0.85, 1.0, 1.0];
/// A bone outline.
pub const BONE_OUTLINE: Rgba = [0.08, 0.08, 0.09, 1.0];
/// A joint sphere.
pub const JOINT: Rgba = [0.82, 0.82, 0.84, 1.0];
/// Wireframe over a solid mesh.
pub const MESH_WIRE: Rgba = [0.05, 0.05, 0.06, 0.6];
/// A skinned mesh surface.
pub const MESH_SURFACE: Rgba = [0.72, 0.7, 0.67, 1.0];
