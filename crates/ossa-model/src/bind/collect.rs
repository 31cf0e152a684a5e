//! Running a [`BindJob`]: weld, weigh the welded vertices by the chosen method keeping the K
//! heaviest bones of each, give the unreached vertices their nearest bone, copy the weights back
//! to the original vertices and pack them.

use glam::DVec3;

use super::bones::{self, BoneSegment};
use super::weld::{bounding_diagonal, weld};
use super::{BindError, BindJob, BindMethod, BindOptions, BindOutput, envelope};
use crate::mesh::Influences;

/// Per vertex, `(segment, weight)` pairs.
type WeightLists = Vec<Vec<(usize, f64)>>;

/// Heat weights at or below this are no influence (the solve's rounding).
const NEGLIGIBLE: f64 = 1e-9;

/// The weights of `job` (validated by the caller).
pub(super) fn run(job: &BindJob) -> Result<BindOutput, BindError> {
    let k = job.options.max_influences;
    let welded = weld(job.positions, job.indices);
    let size = bounding_diagonal(job.positions).max(f64::MIN_POSITIVE);
    let (mut lists, mut unreached) = match job.options.method {
        BindMethod::Heat => heat_lists(
            &welded.positions,
            &welded.triangles,
            job.segments,
            size,
            job.options,
        )?,
        BindMethod::Envelope => {
            let mut lists = envelope::envelope_weights(&welded.positions, job.segments, size);
            for list in &mut lists {
                keep_heaviest(list, k);
            }
            (lists, Vec::new())
        }
    };
    for (w, list) in lists.iter_mut().enumerate() {
        if list.iter().all(|&(_, x)| x <= NEGLIGIBLE) {
            *list = nearest_bones(job.segments, welded.positions[w], k);
            unreached.push(w);
        }
    }
    unreached.sort_unstable();
    unreached.dedup();
    let mut reached = vec![true; lists.len()];
    for &w in &unreached {
        reached[w] = false;
    }
    let per_vertex: Vec<Vec<(u16, f32)>> = welded
        .welded_of
        .iter()
        .map(|&w| {
            lists[w]
                .iter()
                .map(|&(j, x)| (j as u16, x as f32))
                .collect()
        })
        .collect();
    let unbound = (0..welded.welded_of.len())
        .filter(|&v| !reached[welded.welded_of[v]])
        .collect();
    let (influences, _) = Influences::from_lists(&per_vertex, k);
    Ok(BindOutput {
        influences,
        unbound,
    })
}

/// Heat weights of every welded vertex (the `k` heaviest bones), and the vertices the heat does
/// not reach (on no triangle), solving [`BONES_PER_SOLVE`](super::heat::BONES_PER_SOLVE) bones
/// at a time.
#[cfg(not(target_arch = "wasm32"))]
fn heat_lists(
    positions: &[DVec3],
    triangles: &[[usize; 3]],
    segments: &[BoneSegment],
    size: f64,
    options: BindOptions,
) -> Result<(WeightLists, Vec<usize>), BindError> {
    use super::heat::{BONES_PER_SOLVE, HeatSystem};
    let k = options.max_influences;
    let system = HeatSystem::new(positions, triangles, segments, size, options.heat_constant)?;
    let mut lists: Vec<Vec<(usize, f64)>> = vec![Vec::with_capacity(k + 1); positions.len()];
    let mut start = 0;
    while start < segments.len() {
        let range = start..(start + BONES_PER_SOLVE).min(segments.len());
        let block = system.solve(range.clone());
        for (i, list) in lists.iter_mut().enumerate() {
            for (c, j) in range.clone().enumerate() {
                let w = block[(i, c)];
                if w > NEGLIGIBLE && w.is_finite() {
                    list.push((j, w));
                }
            }
            keep_heaviest(list, k);
        }
        start = range.end;
    }
    Ok((lists, system.isolated().to_vec()))
}

/// Without the sparse solver (the web build) heat weights are refused.
#[cfg(target_arch = "wasm32")]
fn heat_lists(
    _: &[DVec3],
    _: &[[usize; 3]],
    _: &[BoneSegment],
    _: f64,
    _: BindOptions,
) -> Result<(WeightLists, Vec<usize>), BindError> {
    Err(BindError::HeatUnavailable)
}

/// Keeps the `k` heaviest entries of `list` (heaviest first; ties by segment).
fn keep_heaviest(list: &mut Vec<(usize, f64)>, k: usize) {
    list.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    list.truncate(k);
}

/// The nearest bones of `p` (ties shared, at most `k`).
fn nearest_bones(segments: &[BoneSegment], p: DVec3, k: usize) -> Vec<(usize, f64)> {
    let mut d = Vec::with_capacity(segments.len());
    bones::distances(segments, p, &mut d);
    let (_, ties) = bones::nearest(&d);
    let ties: Vec<usize> = ties.take(k).collect();
    let share = 1.0 / ties.len().max(1) as f64;
    ties.into_iter().map(|j| (j, share)).collect()
}
