//! The robust Laplacian of Sharp and Crane 2020 ("A Laplacian for Nonmanifold Triangle Meshes"):
//! the tufted cover of the mesh, mollified (every edge lengthened by the same ε so no triangle is
//! degenerate), flipped to intrinsic Delaunay, then the cotan Laplacian and lumped mass of that
//! triangulation, halved (the cover holds every triangle twice). Positive semi-definite, with
//! non-negative weights; constants are its kernel on every piece. This is what the Python package
//! `robust_laplacian` (geometry-central) computes with its default mollify factor.

use glam::DVec3;

use super::intrinsic::IntrinsicMesh;
use super::tufted::tufted_cover;

/// Mollification δ relative to the mean edge length (robust_laplacian's default).
pub const MOLLIFY_FACTOR: f64 = 1e-5;

/// The weak (integrated) Laplacian `L` and the lumped mass matrix `M` of a triangle mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Laplacian {
    /// `-L_ij` for each vertex pair `i < j` joined by an edge, sorted by `(i, j)`.
    pub edge_weights: Vec<((usize, usize), f64)>,
    /// `L_ii`: the sum of the vertex's edge weights.
    pub diagonal: Vec<f64>,
    /// `M_ii`: a third of the area of the (intrinsic) triangles around the vertex.
    pub mass: Vec<f64>,
}

impl Laplacian {
    /// The robust Laplacian of `triangles` (three distinct corners each) over `positions`.
    /// Vertices on no triangle get a zero row and zero mass.
    pub fn robust(positions: &[DVec3], triangles: &[[usize; 3]]) -> Laplacian {
        let mut cover = tufted_cover(positions, triangles);
        mollify(&mut cover, MOLLIFY_FACTOR);
        cover.flip_to_delaunay();
        Laplacian::cotan(&cover, positions.len(), 0.5)
    }

    /// The cotan Laplacian and lumped mass of `mesh` over `vertex_count` vertices, scaled by
    /// `scale`. An edge from a vertex to itself adds nothing (its row terms cancel).
    fn cotan(mesh: &IntrinsicMesh, vertex_count: usize, scale: f64) -> Laplacian {
        let mut pairs: Vec<((usize, usize), f64)> = (0..mesh.lengths.len())
            .map(|h| {
                let (i, j) = (mesh.tail(h), mesh.head(h));
                ((i.min(j), i.max(j)), 0.5 * scale * mesh.cot_opposite(h))
            })
            .filter(|((i, j), _)| i != j)
            .collect();
        pairs.sort_by_key(|p| p.0);
        let mut edge_weights: Vec<((usize, usize), f64)> = Vec::with_capacity(pairs.len() / 2);
        for (key, w) in pairs {
            match edge_weights.last_mut() {
                Some(last) if last.0 == key => last.1 += w,
                _ => edge_weights.push((key, w)),
            }
        }
        let mut diagonal = vec![0.0; vertex_count];
        for &((i, j), w) in &edge_weights {
            diagonal[i] += w;
            diagonal[j] += w;
        }
        let mut mass = vec![0.0; vertex_count];
        for (t, corners) in mesh.vertices.iter().enumerate() {
            let third = scale * mesh.area(t) / 3.0;
            for &v in corners {
                mass[v] += third;
            }
        }
        Laplacian {
            edge_weights,
            diagonal,
            mass,
        }
    }

    /// `(L x)_i` for a vector `x` (one value per vertex).
    pub fn apply(&self, x: &[f64]) -> Vec<f64> {
        let mut out: Vec<f64> = self.diagonal.iter().zip(x).map(|(d, x)| d * x).collect();
        for &((i, j), w) in &self.edge_weights {
            out[i] -= w * x[j];
            out[j] -= w * x[i];
        }
        out
    }
}

/// Lengthens every edge by the smallest ε that gives every triangle a triangle-inequality slack
/// of at least `factor` × the mean edge length (Sharp and Crane 2020, §4.5).
fn mollify(mesh: &mut IntrinsicMesh, factor: f64) {
    if mesh.lengths.is_empty() {
        return;
    }
    let mean = mesh.lengths.iter().sum::<f64>() / mesh.lengths.len() as f64;
    let delta = factor * mean;
    let mut epsilon: f64 = 0.0;
    for t in 0..mesh.vertices.len() {
        let l = [0, 1, 2].map(|k| mesh.lengths[3 * t + k]);
        for k in 0..3 {
            epsilon = epsilon.max(l[k] - l[(k + 1) % 3] - l[(k + 2) % 3] + delta);
        }
    }
    for l in &mut mesh.lengths {
        *l += epsilon;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flat grid of `n × n` squares, each split into two triangles.
    fn grid(n: usize) -> (Vec<DVec3>, Vec<[usize; 3]>) {
        let mut p = Vec::new();
        for y in 0..=n {
            for x in 0..=n {
                p.push(DVec3::new(x as f64, y as f64, 0.0));
            }
        }
        let id = |x: usize, y: usize| y * (n + 1) + x;
        let mut t = Vec::new();
        for y in 0..n {
            for x in 0..n {
                t.push([id(x, y), id(x + 1, y), id(x + 1, y + 1)]);
                t.push([id(x, y), id(x + 1, y + 1), id(x, y + 1)]);
            }
        }
        (p, t)
    }

    #[test]
    fn a_flat_grid_has_the_textbook_cotan_weights_and_area() {
        let (p, t) = grid(3);
        let l = Laplacian::robust(&p, &t);
        let total: f64 = l.mass.iter().sum();
        assert!((total - 9.0).abs() < 1e-3, "{total}");
        // An interior axis edge of the right-isoceles grid has weight (cot 45° + cot 45°)/2 = 1;
        // diagonals are right-angled on both sides: weight 0 (either diagonal is Delaunay).
        let axis = l.edge_weights.iter().find(|e| e.0 == (5, 6)).unwrap().1;
        assert!((axis - 1.0).abs() < 1e-3, "{axis}");
        // Linear functions are harmonic inside: (L x)_i = 0 at interior vertices.
        let x: Vec<f64> = p.iter().map(|q| 2.0 * q.x - q.y).collect();
        let lx = l.apply(&x);
        for v in [5, 6, 9, 10] {
            assert!(lx[v].abs() < 1e-3, "vertex {v}: {}", lx[v]);
        }
        // Constants are in the kernel everywhere.
        let ones = l.apply(&vec![1.0; p.len()]);
        assert!(ones.iter().all(|v| v.abs() < 1e-9));
    }

    #[test]
    fn non_manifold_and_isolated_pieces_keep_non_negative_weights() {
        // Three fins on one edge, plus a vertex on no triangle.
        let p = [
            DVec3::ZERO,
            DVec3::Z,
            DVec3::new(3.0, 0.0, 0.5),
            DVec3::new(-0.5, 0.8, 0.0),
            DVec3::new(-0.5, -0.8, 4.0),
            DVec3::ONE,
        ];
        let l = Laplacian::robust(&p, &[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert!(l.edge_weights.iter().all(|e| e.1 >= -1e-9), "{l:?}");
        assert_eq!((l.diagonal[5], l.mass[5]), (0.0, 0.0));
        assert!(l.mass[..5].iter().all(|m| *m > 0.0));
    }
}
