//! FABRIK (Aristidou & Lasenby 2011) with joint constraints through the joint coordinates.
//!
//! Per iteration and per target point: the chain's joint centers and the point are the nodes;
//! a backward pass (end pinned to the target) and a forward pass (base pinned to the top joint)
//! give new node positions, or a straight line towards an unreachable target. The result is
//! mapped back top-down: each joint makes its best limited move (hinge angle, ball rotation in
//! its chart, slider travel) to bring the nodes below it to their new positions, and FK follows.
//! Limits thus hold exactly, and joints whose axis passes through the next node (a turret) still
//! turn because every node below counts. FABRIK can overshoot, so the best pose seen is kept.

use glam::{Affine3A, DVec3};

use super::IkSettings;
use super::motion::{Pair, best_motion};
use super::solver::Scratch;
use super::task::Task;
use crate::fk;
use crate::skeleton::Skeleton;

/// Weight of the end point (against 1 for each joint node) when a joint maps FABRIK's positions back.
const END_WEIGHT: f64 = 4.0;

/// Iterations without a new best pose after which the solve stops.
const PATIENCE: usize = 12;

/// Runs FABRIK from `q` (FK in `s.world`); returns the iterations used. `q` ends at the best
/// pose seen.
pub(crate) fn solve(
    skeleton: &Skeleton,
    root: Affine3A,
    task: &Task,
    s: &mut Scratch,
    q: &mut [f64],
    settings: &IkSettings,
    history: &mut Vec<f64>,
) -> usize {
    let mut best = task.objective(&s.world);
    history.push(task.rms(best));
    s.q_best.copy_from_slice(q);
    let mut iterations = 0;
    let mut since_best = 0;
    while iterations < settings.max_iterations
        && !task.active_bones.is_empty()
        && !task.reached(&s.world)
    {
        iterations += 1;
        for i in 0..task.points.len() {
            reach(skeleton, root, task, s, q, i);
        }
        let now = task.objective(&s.world);
        history.push(task.rms(now));
        if now < best * (1.0 - 1e-12) {
            best = now;
            s.q_best.copy_from_slice(q);
            since_best = 0;
        } else {
            since_best += 1;
            if since_best >= PATIENCE {
                break;
            }
        }
    }
    if task.objective(&s.world) > best {
        q.copy_from_slice(&s.q_best);
        fk::forward(skeleton, q, root, &mut s.world);
    }
    iterations
}

/// One FABRIK pass for target point `i` and the map-back onto its chain's joints.
fn reach(
    skeleton: &Skeleton,
    root: Affine3A,
    task: &Task,
    s: &mut Scratch,
    q: &mut [f64],
    i: usize,
) {
    let chain = task.chain(i);
    let count = chain.len();
    if count == 0 {
        return;
    }
    let target = task.points[i].target;
    // Nodes top-down: the chain's joint centers, then the point.
    let node = |k: usize, world: &[Affine3A]| -> DVec3 {
        if k < count {
            world[chain[count - 1 - k]].translation.as_dvec3()
        } else {
            task.point_world(i, world)
        }
    };
    s.positions.clear();
    s.positions.extend((0..=count).map(|k| node(k, &s.world)));
    s.lengths.clear();
    s.lengths
        .extend(s.positions.windows(2).map(|w| (w[1] - w[0]).length()));
    passes(&mut s.positions, &s.lengths, target);
    for k in 0..count {
        let j = chain[count - 1 - k];
        s.pairs.clear();
        for m in k + 1..=count {
            let (to, weight) = if m == count {
                (target, END_WEIGHT)
            } else {
                (s.positions[m], 1.0)
            };
            s.pairs.push(Pair {
                from: node(m, &s.world),
                to,
                weight,
            });
        }
        let bone = &skeleton.bones()[j];
        let range = skeleton.layout().bone_dofs(j);
        let world_from_parent = bone.parent.map_or(root, |p| s.world[p]);
        if best_motion(bone, &mut q[range], world_from_parent, &s.pairs) {
            fk::forward_subtree(skeleton, q, root, &mut s.world, j);
        }
    }
}

/// The FABRIK position update of `nodes` (segment `lengths`) towards `target`, base fixed.
fn passes(nodes: &mut [DVec3], lengths: &[f64], target: DVec3) {
    let n = nodes.len() - 1;
    let base = nodes[0];
    let reach: f64 = lengths.iter().sum();
    let toward = |from: DVec3, to: DVec3, length: f64, fallback: DVec3| -> DVec3 {
        let d = to - from;
        let l = d.length();
        if l > 1e-12 {
            from + d * (length / l)
        } else {
            from + fallback * length
        }
    };
    if (target - base).length() >= reach {
        let direction = (target - base).normalize_or_zero();
        for k in 0..n {
            nodes[k + 1] = toward(nodes[k], target, lengths[k], direction);
        }
        return;
    }
    nodes[n] = target;
    for k in (0..n).rev() {
        let fallback = (nodes[k] - nodes[k + 1]).normalize_or_zero();
        nodes[k] = toward(nodes[k + 1], nodes[k], lengths[k], fallback);
    }
    nodes[0] = base;
    for k in 0..n {
        let fallback = (nodes[k + 1] - nodes[k]).normalize_or_zero();
        nodes[k + 1] = toward(nodes[k], nodes[k + 1], lengths[k], fallback);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_keep_lengths_and_reach_a_reachable_target() {
        let mut nodes = vec![
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(3.0, 0.0, 0.0),
        ];
        let lengths = [1.0, 1.0, 1.0];
        let target = DVec3::new(1.0, 1.5, 0.5);
        for _ in 0..50 {
            passes(&mut nodes, &lengths, target);
        }
        assert!((nodes[3] - target).length() < 1e-6);
        assert_eq!(nodes[0], DVec3::ZERO);
        for (w, l) in nodes.windows(2).zip(lengths) {
            assert!(((w[1] - w[0]).length() - l).abs() < 1e-9);
        }
    }

    #[test]
    fn unreachable_target_gives_a_straight_chain() {
        let mut nodes = vec![
            DVec3::ZERO,
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ];
        passes(&mut nodes, &[1.0, 1.0], DVec3::new(10.0, 0.0, 0.0));
        assert!((nodes[2] - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-12);
    }
}
