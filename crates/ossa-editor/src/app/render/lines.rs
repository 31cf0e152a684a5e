//! A CPU-side list of screen-space-wide line segments and the shapes built from them.

use glam::{Mat4, Vec3};

use super::bone_shape::octahedron_corners;
use super::palette;
use super::vertex::{LineVertex, Rgba};

/// Most segments used for a full circle.
const SEGMENTS_PER_TURN: f32 = 64.0;

/// Opacity factor of the back half of a [`LineList::front_circle`].
const BACK_HALF_ALPHA: f32 = 0.25;
/// Most pieces a grid line is cut into for its fade.
const GRID_PIECES_PER_LINE: usize = 40;
/// Every this many grid lines one is drawn brighter.
const GRID_MAJOR_EVERY: i64 = 10;

/// An arc of a circle: center, plane normal, the direction of angle 0, radius and angle range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcShape {
    /// Center in world meters.
    pub center: Vec3,
    /// Normal of the circle's plane; angles grow counterclockwise about it (right-hand rule).
    pub normal: Vec3,
    /// The direction of angle 0 (projected into the plane).
    pub zero_direction: Vec3,
    /// Radius in meters.
    pub radius: f32,
    /// Start angle in radians.
    pub from: f32,
    /// End angle in radians.
    pub to: f32,
}

impl ArcShape {
    /// The point at `angle`, or `None` when the plane is degenerate.
    pub fn point_at(&self, angle: f32) -> Option<Vec3> {
        let (u, v) = self.basis()?;
        Some(self.point_in_basis(u, v, angle))
    }

    /// The point at `angle` given the in-plane basis from [`Self::basis`].
    fn point_in_basis(&self, u: Vec3, v: Vec3, angle: f32) -> Vec3 {
        let (sin, cos) = angle.sin_cos();
        self.center + self.radius * (u * cos + v * sin)
    }

    /// The in-plane unit vectors of angle 0 and angle π/2.
    fn basis(&self) -> Option<(Vec3, Vec3)> {
        let normal = self.normal.try_normalize()?;
        let u = (self.zero_direction - normal * self.zero_direction.dot(normal))
            .try_normalize()
            .unwrap_or_else(|| normal.any_orthonormal_vector());
        Some((u, normal.cross(u)))
    }
}

/// Line segments stored as consecutive vertex pairs; cleared and refilled every frame.
#[derive(Clone, Debug, Default)]
pub struct LineList {
    /// The vertices, two per segment.
    pub vertices: Vec<LineVertex>,
}

impl LineList {
    /// Removes all segments and keeps the allocation.
    pub fn clear(&mut self) {
        self.vertices.clear();
    }

    /// Number of segments.
    pub fn segment_count(&self) -> usize {
        self.vertices.len() / 2
    }

    /// True when there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.segment_count() == 0
    }

    /// Appends every segment of `other`.
    pub fn extend(&mut self, other: &LineList) {
        self.vertices.extend_from_slice(&other.vertices);
    }

    /// A one-point-wide segment from `a` to `b`.
    pub fn line(&mut self, a: Vec3, b: Vec3, color: Rgba) {
        self.wide_line(a, b, color, 1.0);
    }

    /// A segment `width` points wide (logical pixels), constant on screen.
    pub fn wide_line(&mut self, a: Vec3, b: Vec3, color: Rgba, width: f32) {
        self.vertices.push(LineVertex {
            pos: a.to_array(),
            width,
            color,
        });
        self.vertices.push(LineVertex {
            pos: b.to_array(),
            width,
            color,
        });
    }

    /// A segment whose color changes from `color_a` to `color_b` (used for fades).
    pub fn gradient_line(&mut self, a: Vec3, b: Vec3, color_a: Rgba, color_b: Rgba, width: f32) {
        self.vertices.push(LineVertex {
            pos: a.to_array(),
            width,
            color: color_a,
        });
        self.vertices.push(LineVertex {
            pos: b.to_array(),
            width,
            color: color_b,
        });
    }

    /// An arc as a polyline with up to 64 segments per turn.
    pub fn arc(&mut self, arc: &ArcShape, color: Rgba, width: f32) {
        self.styled_arc(arc, |_| (color, width));
    }

    /// A full circle whose half behind `center` (along the view direction `forward`) is drawn
    /// faint and thin, as rotation gizmos show it: the front half reads as the handle.
    pub fn front_circle(
        &mut self,
        circle: (Vec3, Vec3, f32),
        color: Rgba,
        width: f32,
        forward: Vec3,
    ) {
        let (center, normal, radius) = circle;
        let arc = ArcShape {
            center,
            normal,
            zero_direction: Vec3::ZERO,
            radius,
            from: 0.0,
            to: std::f32::consts::TAU,
        };
        let faint = [color[0], color[1], color[2], color[3] * BACK_HALF_ALPHA];
        self.styled_arc(&arc, |middle| {
            if (middle - center).dot(forward) > 0.0 {
                (faint, width * 0.6)
            } else {
                (color, width)
            }
        });
    }

    /// An arc whose segments take the color and width `style(segment middle)` gives.
    fn styled_arc(&mut self, arc: &ArcShape, style: impl Fn(Vec3) -> (Rgba, f32)) {
        let Some((u, v)) = arc.basis() else { return };
        let sweep = arc.to - arc.from;
        if !sweep.is_finite() || !arc.radius.is_finite() {
            return;
        }
        let turns = sweep.abs() / std::f32::consts::TAU;
        let segments =
            ((turns * SEGMENTS_PER_TURN).ceil() as usize).clamp(2, 4 * SEGMENTS_PER_TURN as usize);
        let mut previous = arc.point_in_basis(u, v, arc.from);
        for step in 1..=segments {
            let next = arc.point_in_basis(u, v, arc.from + sweep * step as f32 / segments as f32);
            let (color, width) = style((previous + next) * 0.5);
            self.wide_line(previous, next, color, width);
            previous = next;
        }
    }

    /// A full circle around `center` in the plane with the given normal.
    pub fn circle(&mut self, center: Vec3, normal: Vec3, radius: f32, color: Rgba, width: f32) {
        let arc = ArcShape {
            center,
            normal,
            zero_direction: Vec3::ZERO,
            radius,
            from: 0.0,
            to: std::f32::consts::TAU,
        };
        self.arc(&arc, color, width);
    }

    /// The twelve edges of an octahedral bone (see [`super::SolidList::octahedral_bone`]).
    pub fn octahedral_bone_outline(
        &mut self,
        world_from_bone: &Mat4,
        head: Vec3,
        tail: Vec3,
        color: Rgba,
        width: f32,
    ) {
        let Some(corners) = octahedron_corners(world_from_bone, head, tail) else {
            return;
        };
        for [a, b] in corners.edges() {
            self.wide_line(a, b, color, width);
        }
    }

    /// The world axes from `origin`: X red, Y green, Z blue, each `length` meters long.
    pub fn axes(&mut self, origin: Vec3, length: f32, width: f32) {
        for (axis, color) in [
            (Vec3::X, palette::AXIS_X),
            (Vec3::Y, palette::AXIS_Y),
            (Vec3::Z, palette::AXIS_Z),
        ] {
            self.wide_line(origin, origin + axis * length, color, width);
        }
    }

    /// A ground grid on the XZ plane, `step` meters apart out to `half_extent`, fading toward its
    /// rim; the lines through the origin are the X axis (red) and the Z axis (blue).
    pub fn grid(&mut self, half_extent: f32, step: f32) {
        if !(half_extent.is_finite() && step.is_finite() && step > 0.0 && half_extent >= step) {
            return;
        }
        let count = (half_extent / step).floor() as i64;
        let extent = count as f32 * step;
        let pieces = (2 * count as usize).clamp(2, GRID_PIECES_PER_LINE);
        for index in -count..=count {
            let offset = index as f32 * step;
            let (color_along_x, color_along_z) = if index == 0 {
                (palette::AXIS_X, palette::AXIS_Z)
            } else if index % GRID_MAJOR_EVERY == 0 {
                (palette::GRID_MAJOR, palette::GRID_MAJOR)
            } else {
                (palette::GRID_MINOR, palette::GRID_MINOR)
            };
            let width = if index == 0 { 1.5 } else { 1.0 };
            // Along X at z = offset, and along Z at x = offset.
            self.faded_grid_line(
                Vec3::new(-extent, 0.0, offset),
                Vec3::X,
                extent,
                pieces,
                color_along_x,
                width,
            );
            self.faded_grid_line(
                Vec3::new(offset, 0.0, -extent),
                Vec3::Z,
                extent,
                pieces,
                color_along_z,
                width,
            );
        }
    }

    /// One grid line from `start` along `direction` for `2 · extent`, cut into `pieces` whose
    /// alpha falls off with the distance from the origin.
    fn faded_grid_line(
        &mut self,
        start: Vec3,
        direction: Vec3,
        extent: f32,
        pieces: usize,
        color: Rgba,
        width: f32,
    ) {
        let length = 2.0 * extent;
        let faded = |point: Vec3| {
            let radius = point.length() / extent;
            let fade = (1.0 - radius * radius).max(0.0);
            [color[0], color[1], color[2], color[3] * fade * fade]
        };
        let mut previous = start;
        for piece in 1..=pieces {
            let next = start + direction * (length * piece as f32 / pieces as f32);
            let (color_a, color_b) = (faded(previous), faded(next));
            if color_a[3] > 0.0 || color_b[3] > 0.0 {
                self.gradient_line(previous, next, color_a, color_b, width);
            }
            previous = next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::{FRAC_PI_2, TAU};

    #[test]
    fn front_circles_draw_the_far_half_faint() {
        let mut lines = LineList::default();
        let color = [1.0, 0.0, 0.0, 1.0];
        // A ring in the XZ plane seen along −Z: the half with z < 0 is behind its center.
        let forward = Vec3::NEG_Z;
        lines.front_circle((Vec3::ONE, Vec3::Y, 2.0), color, 3.0, forward);
        let segments: Vec<_> = lines.vertices.chunks_exact(2).collect();
        assert_eq!(segments.len(), 64);
        for s in &segments {
            let middle = (Vec3::from(s[0].pos) + Vec3::from(s[1].pos)) * 0.5 - Vec3::ONE;
            let behind = middle.dot(forward) > 0.0;
            assert_eq!(s[0].color[3] < 1.0, behind, "segment at {middle}");
            assert_eq!(s[0].width < 3.0, behind);
        }
        let faint = segments.iter().filter(|s| s[0].color[3] < 1.0).count();
        assert_eq!(faint, 32, "half of the ring");
    }

    #[test]
    fn arc_runs_counterclockwise_from_the_zero_direction() {
        let arc = ArcShape {
            center: Vec3::new(1.0, 2.0, 3.0),
            normal: Vec3::Y,
            zero_direction: Vec3::new(1.0, 0.5, 0.0), // projected into the plane: +X
            radius: 2.0,
            from: 0.0,
            to: FRAC_PI_2,
        };
        let mut lines = LineList::default();
        lines.arc(&arc, [1.0; 4], 1.0);
        let first = Vec3::from(lines.vertices[0].pos);
        let last = Vec3::from(lines.vertices[lines.vertices.len() - 1].pos);
        assert!(first.abs_diff_eq(Vec3::new(3.0, 2.0, 3.0), 1e-5), "{first}");
        // Counterclockwise about +Y takes +X to −Z.
        assert!(last.abs_diff_eq(Vec3::new(1.0, 2.0, 1.0), 1e-5), "{last}");
        assert_eq!(
            lines.segment_count(),
            16,
            "a quarter turn uses 64 / 4 segments"
        );
        for vertex in &lines.vertices {
            assert!((Vec3::from(vertex.pos).distance(arc.center) - 2.0).abs() < 1e-5);
        }
    }

    #[test]
    fn circle_is_closed_and_degenerate_planes_draw_nothing() {
        let mut lines = LineList::default();
        lines.circle(Vec3::ZERO, Vec3::Z, 1.0, [1.0; 4], 2.0);
        let first = Vec3::from(lines.vertices[0].pos);
        let last = Vec3::from(lines.vertices[lines.vertices.len() - 1].pos);
        assert!(first.abs_diff_eq(last, 1e-5));
        assert_eq!(lines.segment_count(), 64);
        let mut empty = LineList::default();
        empty.circle(Vec3::ZERO, Vec3::ZERO, 1.0, [1.0; 4], 2.0);
        assert!(empty.is_empty());
        let spiral = ArcShape {
            center: Vec3::ZERO,
            normal: Vec3::X,
            zero_direction: Vec3::Y,
            radius: 1.0,
            from: 0.0,
            to: 10.0 * TAU,
        };
        empty.arc(&spiral, [1.0; 4], 1.0);
        assert_eq!(
            empty.segment_count(),
            256,
            "capped at four turns' worth of segments"
        );
    }

    #[test]
    fn grid_is_symmetric_fades_out_and_marks_the_axes() {
        let mut lines = LineList::default();
        lines.grid(2.0, 0.5);
        let mut saw_x_axis = false;
        for vertex in &lines.vertices {
            let p = Vec3::from(vertex.pos);
            assert_eq!(p.y, 0.0);
            assert!(p.x.abs() <= 2.0 + 1e-6 && p.z.abs() <= 2.0 + 1e-6);
            let radius = p.length() / 2.0;
            let expected_fade = (1.0 - radius * radius).max(0.0).powi(2);
            let base_alpha = if vertex.color[..3] == palette::AXIS_X[..3] {
                saw_x_axis = true;
                palette::AXIS_X[3]
            } else if vertex.color[..3] == palette::AXIS_Z[..3] {
                palette::AXIS_Z[3]
            } else {
                palette::GRID_MINOR[3]
            };
            assert!(
                (vertex.color[3] - base_alpha * expected_fade).abs() < 1e-5,
                "{p}"
            );
        }
        assert!(saw_x_axis);
        // Every line through the center exists: 9 lines per direction.
        let centers = lines
            .vertices
            .iter()
            .filter(|v| v.pos[0] == 0.0 && v.pos[2] == 0.0)
            .count();
        assert!(centers >= 2);
        lines.clear();
        lines.grid(1.0, 0.0);
        lines.grid(f32::NAN, 1.0);
        assert!(lines.is_empty(), "bad parameters draw nothing");
    }

    #[test]
    fn bone_outline_has_twelve_edges() {
        let mut lines = LineList::default();
        lines.octahedral_bone_outline(
            &Mat4::from_rotation_x(0.3),
            Vec3::ZERO,
            Vec3::Y,
            [0.0, 0.0, 0.0, 1.0],
            1.0,
        );
        assert_eq!(lines.segment_count(), 12);
    }
}
