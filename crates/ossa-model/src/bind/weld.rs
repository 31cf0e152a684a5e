//! Welding coincident vertices, so that a triangle soup (every triangle with its own three
//! vertices, as in Fox.glb) is one connected surface for the Laplacian, and weights computed on
//! the welded mesh map back to the original vertices.

use std::collections::HashMap;

use glam::{DVec3, Vec3};

/// How close two vertices must be to be welded, relative to the mesh's bounding-box diagonal.
pub const WELD_TOLERANCE: f64 = 1e-6;

/// A welded mesh and the way back to the original vertices.
#[derive(Clone, Debug, PartialEq)]
pub struct Welded {
    /// One position per welded vertex (the first original vertex of its group).
    pub positions: Vec<DVec3>,
    /// Triangles over welded vertices; triangles that welding collapsed (two equal corners) are
    /// left out.
    pub triangles: Vec<[usize; 3]>,
    /// The welded vertex of each original vertex.
    pub welded_of: Vec<usize>,
}

/// The diagonal of the axis-aligned bounding box of `positions` (0 when empty).
pub fn bounding_diagonal(positions: &[Vec3]) -> f64 {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for p in positions {
        lo = lo.min(p.as_dvec3());
        hi = hi.max(p.as_dvec3());
    }
    if positions.is_empty() {
        0.0
    } else {
        (hi - lo).length()
    }
}

/// Grid cells are this many tolerances wide, so that most vertices' tolerance balls lie in one cell.
const CELL_TOLERANCES: f64 = 16.0;

/// Welds vertices closer than `WELD_TOLERANCE` × the bounding-box diagonal: each vertex joins the
/// first earlier vertex within the tolerance (found in the grid cells its tolerance ball touches).
/// `indices` are triangle corners (whole triangles, in range: the caller's mesh is validated).
pub fn weld(positions: &[Vec3], indices: &[u32]) -> Welded {
    let tolerance = (WELD_TOLERANCE * bounding_diagonal(positions)).max(f64::MIN_POSITIVE);
    let cell = CELL_TOLERANCES * tolerance;
    let cell_of = |p: DVec3| (p / cell).floor().as_i64vec3();
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(positions.len());
    let mut welded_positions: Vec<DVec3> = Vec::new();
    let mut welded_of = Vec::with_capacity(positions.len());
    for p in positions.iter().map(|p| p.as_dvec3()) {
        let (lo, hi) = (cell_of(p - tolerance), cell_of(p + tolerance));
        let mut found = None;
        'cells: for x in lo.x..=hi.x {
            for y in lo.y..=hi.y {
                for z in lo.z..=hi.z {
                    let near = grid.get(&[x, y, z]).into_iter().flatten();
                    if let Some(&w) = near
                        .into_iter()
                        .find(|&&w| welded_positions[w].distance(p) <= tolerance)
                    {
                        found = Some(w);
                        break 'cells;
                    }
                }
            }
        }
        let w = found.unwrap_or_else(|| {
            welded_positions.push(p);
            let w = welded_positions.len() - 1;
            grid.entry(cell_of(p).to_array()).or_default().push(w);
            w
        });
        welded_of.push(w);
    }
    let triangles = indices
        .chunks_exact(3)
        .map(|t| [0, 1, 2].map(|k| welded_of[t[k] as usize]))
        .filter(|[a, b, c]| a != b && b != c && a != c)
        .collect();
    Welded {
        positions: welded_positions,
        triangles,
        welded_of,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_soup_of_two_triangles_welds_to_four_vertices() {
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::Y + Vec3::splat(1e-9),
        ];
        let w = weld(&p, &[0, 1, 2, 3, 4, 5]);
        assert_eq!(w.positions.len(), 4);
        assert_eq!(w.welded_of, vec![0, 1, 2, 1, 3, 2]);
        assert_eq!(w.triangles, vec![[0, 1, 2], [1, 3, 2]]);
    }

    #[test]
    fn collapsed_triangles_are_dropped_and_distinct_points_stay() {
        let p = [Vec3::ZERO, Vec3::ZERO, Vec3::X, Vec3::new(0.5, 0.0, 0.0)];
        let w = weld(&p, &[0, 1, 2, 0, 2, 3]);
        assert_eq!(w.positions.len(), 3);
        assert_eq!(w.triangles, vec![[0, 1, 2]]);
    }
}
