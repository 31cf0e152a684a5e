//! A CPU-side list of lit triangles and the solid shapes built from them.

use std::sync::LazyLock;

use glam::{Mat4, Vec3};

use super::bone_shape::octahedron_corners;
use super::vertex::{Rgba, SolidVertex};

/// Sides of a cone's base polygon.
const CONE_SIDES: usize = 16;

/// Unit icosphere (one subdivision, 80 triangles) as a flat list of triangle corners.
static UNIT_SPHERE: LazyLock<Vec<Vec3>> = LazyLock::new(|| icosphere_triangles(1));

/// Lit triangles stored as vertex triples; cleared and refilled every frame.
#[derive(Clone, Debug, Default)]
pub struct SolidList {
    /// The vertices, three per triangle.
    pub vertices: Vec<SolidVertex>,
}

impl SolidList {
    /// Removes all triangles and keeps the allocation.
    pub fn clear(&mut self) {
        self.vertices.clear();
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    /// True when there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.vertices.len() < 3
    }

    /// A flat-shaded triangle (its normal from the corners; either winding works).
    pub fn triangle(&mut self, corners: [Vec3; 3], color: Rgba) {
        let [a, b, c] = corners;
        let normal = (b - a).cross(c - a).normalize_or_zero().to_array();
        for corner in corners {
            self.vertices.push(SolidVertex {
                pos: corner.to_array(),
                normal,
                color,
            });
        }
    }

    /// Blender's octahedral bone from `head` to `tail` (in bone coordinates): a square-based
    /// double pyramid whose waist sits at 10 % of the length and is 20 % of it wide.
    pub fn octahedral_bone(&mut self, world_from_bone: &Mat4, head: Vec3, tail: Vec3, color: Rgba) {
        let Some(corners) = octahedron_corners(world_from_bone, head, tail) else {
            return;
        };
        for triangle in corners.triangles() {
            self.triangle(triangle, color);
        }
    }

    /// A smooth low-poly sphere (80 triangles).
    pub fn sphere(&mut self, center: Vec3, radius: f32, color: Rgba) {
        if !(radius.is_finite() && center.is_finite()) {
            return;
        }
        for unit in UNIT_SPHERE.iter() {
            self.vertices.push(SolidVertex {
                pos: (center + *unit * radius).to_array(),
                normal: unit.to_array(),
                color,
            });
        }
    }

    /// A closed cone from a disc of `radius` around `base` to the apex `tip` (gizmo arrow heads).
    pub fn cone(&mut self, base: Vec3, tip: Vec3, radius: f32, color: Rgba) {
        let Some(axis) = (tip - base).try_normalize() else {
            return;
        };
        let (u, v) = axis.any_orthonormal_pair();
        let rim = |side: usize| {
            let (sin, cos) = (std::f32::consts::TAU * side as f32 / CONE_SIDES as f32).sin_cos();
            base + radius * (u * cos + v * sin)
        };
        for side in 0..CONE_SIDES {
            let (a, b) = (rim(side), rim(side + 1));
            self.triangle([a, b, tip], color);
            self.triangle([b, a, base], color);
        }
    }

    /// A box with the given half extents in its own frame, placed by `world_from_box`
    /// (gizmo scale handles).
    pub fn cuboid(&mut self, world_from_box: &Mat4, half_extents: Vec3, color: Rgba) {
        let corner = |x: f32, y: f32, z: f32| {
            world_from_box.transform_point3(half_extents * Vec3::new(x, y, z))
        };
        for axis in 0..3 {
            for sign in [-1.0f32, 1.0] {
                // The face whose normal is ±axis, its four corners in a loop.
                let mut quad = [Vec3::ZERO; 4];
                for (slot, (s, t)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .into_iter()
                    .enumerate()
                {
                    let mut p = [0.0f32; 3];
                    p[axis] = sign;
                    p[(axis + 1) % 3] = s;
                    p[(axis + 2) % 3] = t;
                    quad[slot] = corner(p[0], p[1], p[2]);
                }
                self.triangle([quad[0], quad[1], quad[2]], color);
                self.triangle([quad[0], quad[2], quad[3]], color);
            }
        }
    }
}

/// Triangle corners of a unit icosphere after `subdivisions` rounds of 4-way splitting.
fn icosphere_triangles(subdivisions: u32) -> Vec<Vec3> {
    let phi = (1.0 + 5f32.sqrt()) / 2.0;
    let vertices = [
        Vec3::new(-1.0, phi, 0.0),
        Vec3::new(1.0, phi, 0.0),
        Vec3::new(-1.0, -phi, 0.0),
        Vec3::new(1.0, -phi, 0.0),
        Vec3::new(0.0, -1.0, phi),
        Vec3::new(0.0, 1.0, phi),
        Vec3::new(0.0, -1.0, -phi),
        Vec3::new(0.0, 1.0, -phi),
        Vec3::new(phi, 0.0, -1.0),
        Vec3::new(phi, 0.0, 1.0),
        Vec3::new(-phi, 0.0, -1.0),
        Vec3::new(-phi, 0.0, 1.0),
    ]
    .map(Vec3::normalize);
    const FACES: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut triangles: Vec<[Vec3; 3]> = FACES.iter().map(|f| f.map(|i| vertices[i])).collect();
    for _ in 0..subdivisions {
        triangles = triangles
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (
                    (a + b).normalize(),
                    (b + c).normalize(),
                    (c + a).normalize(),
                );
                [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
            })
            .collect();
    }
    triangles.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_sphere_has_80_triangles_on_the_unit_sphere() {
        assert_eq!(UNIT_SPHERE.len(), 80 * 3);
        for p in UNIT_SPHERE.iter() {
            assert!((p.length() - 1.0).abs() < 1e-6, "{p}");
        }
    }

    #[test]
    fn octahedral_bone_matches_blender_proportions() {
        let mut solids = SolidList::default();
        let world_from_bone = Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0));
        solids.octahedral_bone(
            &world_from_bone,
            Vec3::ZERO,
            Vec3::new(0.0, 2.0, 0.0),
            [1.0; 4],
        );
        assert_eq!(solids.vertex_count(), 24);
        let head = Vec3::new(1.0, 2.0, 3.0);
        let waist: Vec<Vec3> = solids
            .vertices
            .iter()
            .map(|v| Vec3::from(v.pos))
            .filter(|p| (p.y - (head.y + 0.2)).abs() < 1e-6)
            .collect();
        assert!(!waist.is_empty());
        for p in waist {
            // Local X/Z diagonal corners at ±0.1 · length = ±0.2.
            assert!(((p.x - head.x).abs() - 0.2).abs() < 1e-6, "{p}");
            assert!(((p.z - head.z).abs() - 0.2).abs() < 1e-6, "{p}");
        }
    }

    #[test]
    fn triangle_normals_are_unit_and_perpendicular() {
        let mut solids = SolidList::default();
        solids.cone(Vec3::ZERO, Vec3::Y, 0.3, [1.0; 4]);
        solids.cuboid(
            &Mat4::from_rotation_z(0.4),
            Vec3::new(0.1, 0.2, 0.3),
            [1.0; 4],
        );
        for triangle in solids.vertices.chunks_exact(3) {
            let n = Vec3::from(triangle[0].normal);
            let a = Vec3::from(triangle[0].pos);
            assert!((n.length() - 1.0).abs() < 1e-5);
            for corner in &triangle[1..] {
                assert!(n.dot(Vec3::from(corner.pos) - a).abs() < 1e-5);
            }
        }
        assert_eq!(solids.vertex_count(), CONE_SIDES * 6 + 36);
    }

    #[test]
    fn zero_length_bone_draws_nothing() {
        let mut solids = SolidList::default();
        solids.octahedral_bone(&Mat4::IDENTITY, Vec3::ONE, Vec3::ONE, [1.0; 4]);
        assert!(solids.is_empty());
    }
}
