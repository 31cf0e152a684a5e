//! The geometry of Blender's octahedral bone, shared by the solid and the outline drawings.

use glam::{Mat4, Vec3};

/// Fraction of the bone length at which the square waist sits, and its half width.
pub const WAIST_FRACTION: f32 = 0.1;

/// The six corners of an octahedral bone in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OctahedronCorners {
    /// The bone's head (where it joins its parent).
    pub head: Vec3,
    /// The square waist at 10 % of the length, in order around the axis.
    pub waist: [Vec3; 4],
    /// The bone's tail (usually its child's head).
    pub tail: Vec3,
}

impl OctahedronCorners {
    /// The eight triangles, each (apex, waist corner i, waist corner i + 1) for both apexes.
    pub fn triangles(&self) -> [[Vec3; 3]; 8] {
        let w = self.waist;
        let mut triangles = [[Vec3::ZERO; 3]; 8];
        for i in 0..4 {
            let next = (i + 1) % 4;
            triangles[2 * i] = [self.head, w[next], w[i]];
            triangles[2 * i + 1] = [self.tail, w[i], w[next]];
        }
        triangles
    }

    /// The twelve edges as (a, b) pairs.
    pub fn edges(&self) -> [[Vec3; 2]; 12] {
        let w = self.waist;
        let mut edges = [[Vec3::ZERO; 2]; 12];
        for i in 0..4 {
            let next = (i + 1) % 4;
            edges[3 * i] = [self.head, w[i]];
            edges[3 * i + 1] = [self.tail, w[i]];
            edges[3 * i + 2] = [w[i], w[next]];
        }
        edges
    }
}

/// Corners of the bone from `head` to `tail`, both given in the bone's coordinates.
///
/// The waist square is rolled with the bone: its corners lie on the diagonals of the bone's X
/// and Z axes (as in Blender, whose bones point along their local Y) after those axes are made
/// perpendicular to the head→tail direction. The size is uniform in world space whatever the
/// bone's scale. Returns `None` for a zero-length or non-finite bone.
pub fn octahedron_corners(
    world_from_bone: &Mat4,
    head: Vec3,
    tail: Vec3,
) -> Option<OctahedronCorners> {
    let head = world_from_bone.transform_point3(head);
    let tail = world_from_bone.transform_point3(tail);
    let axis = tail - head;
    let length = axis.length();
    if !length.is_finite() || length <= f32::EPSILON * head.abs().max_element().max(1.0) {
        return None;
    }
    let direction = axis / length;
    let side = [Vec3::X, Vec3::Z]
        .into_iter()
        .map(|local| {
            let reference = world_from_bone.transform_vector3(local);
            reference - direction * reference.dot(direction)
        })
        .find_map(|candidate| candidate.try_normalize())
        .unwrap_or_else(|| direction.any_orthonormal_vector());
    let other = side.cross(direction);
    let half = WAIST_FRACTION * length;
    let center = head + direction * half;
    let (a, b) = (side * half, other * half);
    Some(OctahedronCorners {
        head,
        waist: [
            center + a + b,
            center + a - b,
            center - a - b,
            center - a + b,
        ],
        tail,
    })
}
