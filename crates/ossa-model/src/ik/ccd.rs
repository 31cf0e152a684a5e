//! Cyclic coordinate descent: sweep the active joints from the deepest up; each joint makes its
//! own best move (hinge angle, ball rotation, slider travel, weighted over every target point
//! below it), limited; a move that raises the error of those points is undone, so the total
//! error never increases.

use glam::Affine3A;

use super::IkSettings;
use super::motion::{Pair, best_motion, save};
use super::solver::Scratch;
use super::task::Task;
use crate::fk;
use crate::skeleton::Skeleton;

/// An iteration that lowers the error by less than this fraction ends the solve (settled).
const SETTLED: f64 = 1e-10;

/// Runs CCD from `q` (FK in `s.world`); returns the sweeps used.
pub(crate) fn solve(
    skeleton: &Skeleton,
    root: Affine3A,
    task: &Task,
    s: &mut Scratch,
    q: &mut [f64],
    settings: &IkSettings,
    history: &mut Vec<f64>,
) -> usize {
    let mut f = task.objective(&s.world);
    history.push(task.rms(f));
    let mut iterations = 0;
    while iterations < settings.max_iterations
        && !task.active_bones.is_empty()
        && !task.reached(&s.world)
    {
        iterations += 1;
        for &j in task.active_bones.iter().rev() {
            move_joint(skeleton, root, task, s, q, j);
        }
        let now = task.objective(&s.world);
        history.push(task.rms(now));
        let settled = f - now <= SETTLED * f;
        f = now;
        if settled {
            break;
        }
    }
    iterations
}

/// Weighted squared error of the target points below joint `j`, gathering their pairs.
fn gather(
    skeleton: &Skeleton,
    task: &Task,
    world: &[Affine3A],
    j: usize,
    pairs: &mut Vec<Pair>,
) -> f64 {
    pairs.clear();
    let below = skeleton.subtree(j);
    let mut error = 0.0;
    for (i, p) in task.points.iter().enumerate() {
        if below.contains(&p.bone) {
            let from = task.point_world(i, world);
            error += p.weight * (p.target - from).length_squared();
            pairs.push(Pair {
                from,
                to: p.target,
                weight: p.weight,
            });
        }
    }
    error
}

/// Gives joint `j` its best limited move, undone if it makes the points below it worse.
fn move_joint(
    skeleton: &Skeleton,
    root: Affine3A,
    task: &Task,
    s: &mut Scratch,
    q: &mut [f64],
    j: usize,
) {
    let before = gather(skeleton, task, &s.world, j, &mut s.pairs);
    if s.pairs.is_empty() {
        return;
    }
    let bone = &skeleton.bones()[j];
    let range = skeleton.layout().bone_dofs(j);
    let saved = save(&q[range.clone()]);
    let world_from_parent = bone.parent.map_or(root, |p| s.world[p]);
    if !best_motion(bone, &mut q[range.clone()], world_from_parent, &s.pairs) {
        return;
    }
    fk::forward_subtree(skeleton, q, root, &mut s.world, j);
    let after = gather(skeleton, task, &s.world, j, &mut s.pairs);
    if after > before {
        q[range.clone()].copy_from_slice(&saved[..range.len()]);
        fk::forward_subtree(skeleton, q, root, &mut s.world, j);
    }
}
