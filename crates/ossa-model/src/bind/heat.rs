//! Bone heat (Baran and Popović 2007, "Automatic Rigging and Animation of 3D Characters", §4):
//! the weight of bone j is the equilibrium of heat diffusing over the surface from the bone,
//! `(L + M H) w_j = M H p_j`, with `L` the (robust) cotan Laplacian, `M` the lumped mass,
//! `H_ii = c / d(i)²` (c = [`DEFAULT_HEAT_CONSTANT`](super::DEFAULT_HEAT_CONSTANT) by default) for `d(i)` the distance from vertex i to its nearest bone, and `p_j,i` = 1
//! where bone j is the nearest (shared among ties). No visibility test: every vertex is heated by
//! its nearest bone, so the system is positive definite on every piece of the mesh and the
//! weights of all bones sum to 1 at every vertex (Σ_j p_j = 1). The matrix is factored once
//! (faer's sparse Cholesky, AMD ordering), then one solve per bone.

use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use glam::DVec3;

use super::BindError;
use super::bones::{self, BoneSegment};
use super::laplacian::Laplacian;

/// Distances to bones are at least this fraction of the mesh size (a vertex on a bone would get
/// infinite heat).
const MIN_DISTANCE: f64 = 1e-6;

/// Bones solved together (bounds the right-hand-side memory to this many columns).
pub const BONES_PER_SOLVE: usize = 16;

/// The factored heat system of one mesh, ready to solve for any bone.
pub struct HeatSystem {
    llt: faer::sparse::linalg::solvers::Llt<usize, f64>,
    /// `M_ii H_ii` per vertex (1 for a vertex on no triangle, which then takes `p` as it is).
    heat: Vec<f64>,
    /// The nearest segments of each vertex (ties), each with its share of `p`.
    nearest: Vec<Vec<(usize, f64)>>,
    /// Vertices on no triangle (zero mass): the diffusion does not reach them.
    isolated: Vec<usize>,
}

impl HeatSystem {
    /// Builds and factors `L + M H` for the mesh `triangles` over `positions` and the bone
    /// `segments` (at least one); `size` is the mesh's size (bounding-box diagonal), `heat_constant`
    /// the `c` of `H` (positive).
    pub fn new(
        positions: &[DVec3],
        triangles: &[[usize; 3]],
        segments: &[BoneSegment],
        size: f64,
        heat_constant: f64,
    ) -> Result<HeatSystem, BindError> {
        let laplacian = Laplacian::robust(positions, triangles);
        let n = positions.len();
        let mut heat = Vec::with_capacity(n);
        let mut nearest = Vec::with_capacity(n);
        let mut isolated = Vec::new();
        let mut d = Vec::with_capacity(segments.len());
        for (i, &p) in positions.iter().enumerate() {
            bones::distances(segments, p, &mut d);
            let (d_min, ties) = bones::nearest(&d);
            let ties: Vec<usize> = ties.collect();
            let share = 1.0 / ties.len() as f64;
            nearest.push(ties.into_iter().map(|j| (j, share)).collect());
            let mass = laplacian.mass[i];
            if mass > 0.0 {
                heat.push(mass * heat_constant / d_min.max(MIN_DISTANCE * size).powi(2));
            } else {
                isolated.push(i);
                heat.push(1.0);
            }
        }
        let llt = factor(&laplacian, &heat)?;
        Ok(HeatSystem {
            llt,
            heat,
            nearest,
            isolated,
        })
    }

    /// Vertices on no triangle (their weights are their nearest bones').
    pub fn isolated(&self) -> &[usize] {
        &self.isolated
    }

    /// The heat weights of segments `range` (column k is segment `range.start + k`, one row per
    /// vertex), before any truncation.
    pub fn solve(&self, range: std::ops::Range<usize>) -> Mat<f64> {
        let n = self.heat.len();
        let mut rhs = Mat::<f64>::zeros(n, range.len());
        for (i, ties) in self.nearest.iter().enumerate() {
            for &(j, share) in ties {
                if range.contains(&j) {
                    rhs[(i, j - range.start)] = self.heat[i] * share;
                }
            }
        }
        self.llt.solve_in_place(rhs.as_mut());
        rhs
    }
}

/// The Cholesky factor of `L + diag(heat)` (lower triangle given).
fn factor(
    laplacian: &Laplacian,
    heat: &[f64],
) -> Result<faer::sparse::linalg::solvers::Llt<usize, f64>, BindError> {
    let n = heat.len();
    let mut triplets = Vec::with_capacity(n + laplacian.edge_weights.len());
    for (i, (&l, &h)) in laplacian.diagonal.iter().zip(heat).enumerate() {
        triplets.push(Triplet::new(i, i, l + h));
    }
    for &((i, j), w) in &laplacian.edge_weights {
        triplets.push(Triplet::new(j, i, -w));
    }
    let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|e| BindError::Solver(format!("{e:?}")))?;
    matrix
        .sp_cholesky(Side::Lower)
        .map_err(|e| BindError::Solver(e.to_string()))
}
