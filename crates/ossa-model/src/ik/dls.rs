//! Damped least squares (Levenberg–Marquardt) on the analytic Jacobian.
//!
//! Each iteration solves `min Σ wᵢ |eᵢ − Jᵢ δ|² + λ² |δ|²` over the active unknowns, where `eᵢ`
//! is each target's error clamped to `max_step` and `λ² = ν (E + (damping · L)²)`: `E` is the
//! weighted squared clamped error (Sugihara's adaptive damping: heavy far from the target and
//! near singular stretched poses, light close to a solution) and `ν` grows when a step fails to
//! lower the true error and shrinks when it succeeds, so the error never increases.
//!
//! Limits: after solving, every joint is stepped and limited; an unknown that the limits held
//! back is locked at what got through, its effect is taken out of the error, and the others are
//! solved again ("clamp, lock, re-solve"), so a saturated joint hands its share to the rest.
//!
//! The step is the same in either form of the normal equations: `Jᵀ (J Jᵀ + λ² I)⁻¹ e` (an
//! `m × m` system, m task rows) or `(JᵀJ + λ² I)⁻¹ Jᵀ e` (`n × n`, n unknowns); the smaller one is
//! solved, so 200 targets on a 54-coordinate rig factor a 54 × 54 matrix, not 600 × 600.
//!
//! Saddles: a chain that is exactly straight (an elbow at its 0° limit, a tentacle at rest) with
//! the target inside its reach has no first-order way to shorten; the gradient vanishes. When
//! progress stops short of the target, steps along null-space directions of the Jacobian (which
//! leave the point still to first order and pull it in to second order) are tried, and the best
//! one that lowers the error is kept.

use glam::{Affine3A, DVec3};

use super::IkSettings;
use super::linalg::{cholesky_in_place, cholesky_solve};
use super::solver::Scratch;
use super::task::Task;
use super::vars::{Motion, Vars};
use crate::fk;
use crate::joint::MAX_JOINT_DOFS;
use crate::skeleton::Skeleton;

/// Smallest and largest damping multiplier ν, and trial steps per iteration.
const NU_MIN: f64 = 0.05;
const NU_MAX: f64 = 1e8;
const MAX_TRIALS: usize = 8;
/// An iteration that lowers the error by less than this fraction counts as no progress.
const STALL: f64 = 1e-7;

/// Least relative lowering of the objective an escape step must bring to be taken.
const ESCAPE_GAIN: f64 = 1e-2;

/// DLS buffers (Jacobian, normal matrix, steps), reused between solves.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    /// How each unknown moves points at the current pose.
    motions: Vec<Motion>,
    /// Weighted Jacobian, one column of `m` rows per unknown.
    jacobian: Vec<f64>,
    /// Weighted clamped error, `m` rows.
    error: Vec<f64>,
    /// Error left for the free unknowns.
    rhs: Vec<f64>,
    /// `J Jᵀ + λ² I` (`m × m`) or `JᵀJ + λ² I` (`n × n`, see [`by_unknowns`]), then its
    /// Cholesky factor.
    normal: Vec<f64>,
    /// `Jᵀ` times a right-hand side, per unknown (the `n × n` form).
    projected: Vec<f64>,
    /// Step per unknown.
    delta: Vec<f64>,
    /// What the limits let through, per unknown.
    achieved: Vec<f64>,
    /// What got through in the last check, per unknown.
    checked: Vec<f64>,
    /// Whether an unknown is still free (not locked at a limit).
    free: Vec<bool>,
    /// A null-space direction (escape).
    direction: Vec<f64>,
    /// Whether an unknown sits against a limit (escape).
    saturated: Vec<bool>,
}

impl Buffers {
    fn resize(&mut self, rows: usize, unknowns: usize) {
        self.motions.resize(unknowns, Motion::default());
        self.jacobian.resize(rows * unknowns, 0.0);
        self.error.resize(rows, 0.0);
        self.rhs.resize(rows, 0.0);
        let size = if by_unknowns(rows, unknowns) {
            unknowns
        } else {
            rows
        };
        self.normal.resize(size * size, 0.0);
        self.projected.resize(unknowns, 0.0);
        self.delta.resize(unknowns, 0.0);
        self.achieved.resize(unknowns, 0.0);
        self.checked.resize(unknowns, 0.0);
        self.free.resize(unknowns, true);
        self.direction.resize(unknowns, 0.0);
        self.saturated.resize(unknowns, false);
    }
}

/// One DLS run (an ozz-style job): the problem in, the pose out. Built by the solver (and by
/// two-bone IK to finish a limb its limits clipped) on input that `task::validate` accepted.
pub(crate) struct DlsJob<'a> {
    /// The skeleton being posed.
    pub skeleton: &'a Skeleton,
    /// Places the skeleton's roots in the world.
    pub world_from_root: Affine3A,
    /// The weighted world-space target points, their chains, the tolerance (world units).
    pub task: &'a Task,
    /// The unknowns: the active joints' coordinates (translations in chain lengths).
    pub vars: &'a Vars,
    /// Iteration limit and damping.
    pub settings: &'a IkSettings,
    /// The pose: the start in, the result out (its FK in `scratch.world` both ways).
    pub q: &'a mut [f64],
    /// FK and trial-pose buffers shared by the solvers.
    pub scratch: &'a mut Scratch,
    /// The Jacobian, normal matrix and steps, reused between solves.
    pub buffers: &'a mut Buffers,
    /// The RMS error (world units) at the start and after each iteration is appended here.
    pub history: &'a mut Vec<f64>,
}

impl DlsJob<'_> {
    /// Runs DLS and returns the iterations used; `q` and `scratch.world` hold the result.
    pub fn run(mut self) -> usize {
        let (task, vars, settings) = (self.task, self.vars, self.settings);
        let rows = 3 * task.points.len();
        let n = vars.len();
        self.buffers.resize(rows, n);
        let bias2 = (settings.damping * task.length).powi(2);
        let mut f = task.objective(&self.scratch.world);
        self.history.push(task.rms(f));
        let mut nu = 1.0;
        let mut weak = 0;
        let mut iterations = 0;
        while iterations < settings.max_iterations && n > 0 && !task.reached(&self.scratch.world) {
            iterations += 1;
            self.linearize();
            let e2: f64 = self.buffers.error.iter().map(|x| x * x).sum();
            let mut improved = None;
            for _ in 0..MAX_TRIALS {
                let lambda2 = nu * (e2 + bias2).max(1e-24 * task.length * task.length);
                if self.clamped_step(rows, lambda2) {
                    let trial = self.try_delta();
                    if trial < f {
                        self.accept_trial();
                        improved = Some(trial);
                        nu = (nu * 0.5).max(NU_MIN);
                        break;
                    }
                }
                nu = (nu * 4.0).min(NU_MAX);
            }
            // A weak step (tiny improvement) may only mean the damping grew too large: reset it
            // and call the pose settled after two weak steps in a row, or when no trial helps.
            match improved {
                Some(trial) if f - trial > STALL * f => weak = 0,
                Some(_) => {
                    weak += 1;
                    nu = 1.0;
                }
                None => weak = 2,
            }
            if let Some(trial) = improved {
                f = trial;
            }
            let stalled = weak >= 2;
            if stalled && !task.reached(&self.scratch.world) {
                match self.escape(f, bias2) {
                    Some(better) => {
                        f = better;
                        nu = 1.0;
                        weak = 0;
                    }
                    None => {
                        self.history.push(task.rms(f));
                        break;
                    }
                }
            }
            self.history.push(task.rms(f));
        }
        iterations
    }

    /// Applies `buffers.delta` to `q` into `scratch.q_trial`, runs its FK into
    /// `scratch.trial_world` and returns its objective.
    fn try_delta(&mut self) -> f64 {
        let s = &mut *self.scratch;
        self.vars
            .apply(self.skeleton, self.q, &self.buffers.delta, &mut s.q_trial);
        fk::forward(
            self.skeleton,
            &s.q_trial,
            self.world_from_root,
            &mut s.trial_world,
        );
        self.task.objective(&s.trial_world)
    }

    /// Makes the trial pose of [`DlsJob::try_delta`] the current one.
    fn accept_trial(&mut self) {
        let s = &mut *self.scratch;
        self.q.copy_from_slice(&s.q_trial);
        std::mem::swap(&mut s.world, &mut s.trial_world);
    }

    /// Fills the weighted Jacobian of the active unknowns and the weighted clamped error at `q`.
    fn linearize(&mut self) {
        let (skeleton, task, vars) = (self.skeleton, self.task, self.vars);
        let (s, b) = (&*self.scratch, &mut *self.buffers);
        let rows = 3 * task.points.len();
        vars.motions(
            skeleton,
            self.world_from_root,
            &s.world,
            self.q,
            &mut b.motions,
        );
        for (i, p) in task.points.iter().enumerate() {
            let sw = p.weight.sqrt();
            let position = task.point_world(i, &s.world);
            for v in 0..vars.len() {
                let moves = skeleton.subtree(vars.vars[v].bone).contains(&p.bone);
                let c = if moves {
                    b.motions[v].velocity(position) * sw
                } else {
                    DVec3::ZERO
                };
                b.jacobian[v * rows + 3 * i..v * rows + 3 * i + 3].copy_from_slice(&c.to_array());
            }
            let mut e = p.target - position;
            let len = e.length();
            if len > task.max_step {
                e *= task.max_step / len;
            }
            b.error[3 * i..3 * i + 3].copy_from_slice(&(e * sw).to_array());
        }
    }
}

#[cfg(test)]
thread_local! {
    /// Tests: solve in the `m × m` form even when it is the larger one.
    static ALWAYS_BY_ROWS: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Whether the normal equations are solved in the `n × n` form `JᵀJ + λ² I` (more task rows
/// than unknowns) rather than the `m × m` form `J Jᵀ + λ² I`.
fn by_unknowns(rows: usize, unknowns: usize) -> bool {
    #[cfg(test)]
    if ALWAYS_BY_ROWS.with(std::cell::Cell::get) {
        return false;
    }
    rows > unknowns
}

/// Solves `(J_fᵀ J_f + λ² I) x = J_fᵀ r` over the free unknowns (`r` = `b.rhs`, `m` rows) into
/// `b.projected` (0 for locked unknowns): the `n × n` form of the damped least-squares step, so
/// that `x` equals `J_fᵀ (J_f J_fᵀ + λ² I)⁻¹ r`. False if the matrix is not positive definite.
fn solve_by_unknowns(b: &mut Buffers, rows: usize, n: usize, lambda2: f64) -> bool {
    b.normal.fill(0.0);
    for u in 0..n {
        let at = u * n;
        if !b.free[u] {
            b.normal[at + u] = 1.0;
            b.projected[u] = 0.0;
            continue;
        }
        let cu = &b.jacobian[u * rows..(u + 1) * rows];
        for v in 0..u {
            if b.free[v] {
                b.normal[at + v] = dot(cu, &b.jacobian[v * rows..(v + 1) * rows]);
            }
        }
        b.normal[at + u] = dot(cu, cu) + lambda2;
        b.projected[u] = dot(cu, &b.rhs);
    }
    if !cholesky_in_place(&mut b.normal, n) {
        return false;
    }
    cholesky_solve(&b.normal, n, &mut b.projected);
    true
}

/// Factors `Σ_free c cᵀ + λ² I` into `b.normal`; false if it is not positive definite.
fn factor_normal(b: &mut Buffers, rows: usize, lambda2: f64, only_free: bool) -> bool {
    b.normal.fill(0.0);
    for r in 0..rows {
        b.normal[r * rows + r] = lambda2;
    }
    for (v, column) in b.jacobian.chunks_exact(rows).enumerate() {
        if only_free && !b.free[v] {
            continue;
        }
        for r in 0..rows {
            let cr = column[r];
            if cr == 0.0 {
                continue;
            }
            let row = &mut b.normal[r * rows..r * rows + r + 1];
            for (entry, cc) in row.iter_mut().zip(column) {
                *entry += cr * cc;
            }
        }
    }
    cholesky_in_place(&mut b.normal, rows)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl DlsJob<'_> {
    /// Solves the damped step into `buffers.delta`, locking unknowns at their limits and
    /// re-solving the rest; false if the normal matrix could not be factored.
    fn clamped_step(&mut self, rows: usize, lambda2: f64) -> bool {
        let (skeleton, vars, q) = (self.skeleton, self.vars, &*self.q);
        let b = &mut *self.buffers;
        let n = vars.len();
        b.free.fill(true);
        b.achieved.fill(0.0);
        b.rhs.copy_from_slice(&b.error);
        let mut coords = [0.0; MAX_JOINT_DOFS];
        let small = by_unknowns(rows, n);
        for _pass in 0..=n {
            if small {
                if !solve_by_unknowns(b, rows, n, lambda2) {
                    return false;
                }
                for v in 0..n {
                    b.delta[v] = if b.free[v] {
                        b.projected[v]
                    } else {
                        b.achieved[v]
                    };
                }
            } else {
                if !factor_normal(b, rows, lambda2, true) {
                    return false;
                }
                cholesky_solve(&b.normal, rows, &mut b.rhs);
                for v in 0..n {
                    b.delta[v] = if b.free[v] {
                        dot(&b.jacobian[v * rows..(v + 1) * rows], &b.rhs)
                    } else {
                        b.achieved[v]
                    };
                }
            }
            let mut locked_any = false;
            for g in 0..vars.groups.len() {
                vars.step_group(skeleton, g, q, &b.delta, &mut coords, Some(&mut b.checked));
                let group = vars.groups[g];
                for v in group.start..group.end {
                    let wanted = b.delta[v];
                    if b.free[v] && (b.checked[v] - wanted).abs() > 1e-9 * (1.0 + wanted.abs()) {
                        b.free[v] = false;
                        b.achieved[v] = b.checked[v];
                        locked_any = true;
                    }
                }
            }
            if !locked_any {
                return true;
            }
            b.rhs.copy_from_slice(&b.error);
            for v in 0..n {
                if !b.free[v] && b.achieved[v] != 0.0 {
                    let a = b.achieved[v];
                    for (r, c) in b.rhs.iter_mut().zip(&b.jacobian[v * rows..(v + 1) * rows]) {
                        *r -= c * a;
                    }
                }
            }
        }
        true
    }

    /// Tries steps along null-space directions of every unknown `k` (see [`null_direction`]).
    /// Both signs are tried, sized so the largest unknown moves by about `√(2 r / L)` radians;
    /// the best step that lowers the objective `f` is kept. Returns the new objective, or `None`
    /// if nothing helped (the pose settled).
    fn escape(&mut self, f: f64, bias2: f64) -> Option<f64> {
        let task = self.task;
        let rows = 3 * task.points.len();
        let n = self.vars.len();
        self.linearize();
        self.mark_saturated();
        let projection_damping = bias2 + (1e-3 * task.length).powi(2);
        let angle = (2.0 * task.rms(f) / task.length).sqrt().clamp(0.02, 0.5);
        // A kick must pay: along a true null direction (a ball joint's twist about an
        // out-of-reach target) float noise lowers f by ~1e-9 and the pose jumped half a radian
        // from frame to frame (issue 23: the Fox's baked neck zig-zagged).
        let mut best = f * (1.0 - ESCAPE_GAIN);
        let mut found = false;
        for k in 0..n {
            let Some(largest) = null_direction(self.buffers, rows, n, k, projection_damping) else {
                continue;
            };
            for sign in [1.0, -1.0] {
                let b = &mut *self.buffers;
                for (d, dir) in b.delta.iter_mut().zip(&b.direction) {
                    *d = sign * angle / largest * dir;
                }
                let trial = self.try_delta();
                if trial < best {
                    best = trial;
                    found = true;
                    self.scratch.q_best.copy_from_slice(&self.scratch.q_trial);
                }
            }
        }
        if !found {
            return None;
        }
        self.q.copy_from_slice(&self.scratch.q_best);
        fk::forward(
            self.skeleton,
            self.q,
            self.world_from_root,
            &mut self.scratch.world,
        );
        Some(best)
    }

    /// Marks in `buffers.saturated` the unknowns that a small step in either direction cannot
    /// move.
    fn mark_saturated(&mut self) {
        const PROBE: f64 = 1e-6;
        let (skeleton, vars, q) = (self.skeleton, self.vars, &*self.q);
        let b = &mut *self.buffers;
        let mut coords = [0.0; MAX_JOINT_DOFS];
        b.delta.fill(0.0);
        for (g, group) in vars.groups.iter().enumerate() {
            for v in group.start..group.end {
                b.saturated[v] = false;
                for sign in [1.0, -1.0] {
                    b.delta[v] = sign * PROBE;
                    vars.step_group(skeleton, g, q, &b.delta, &mut coords, Some(&mut b.checked));
                    if (b.checked[v] - b.delta[v]).abs() > 0.5 * PROBE {
                        b.saturated[v] = true;
                    }
                }
                b.delta[v] = 0.0;
            }
        }
    }
}

/// The null-space direction of unknown `k` into `b.direction`: `e_k` minus its least-squares
/// image (damped by `damping`) through the unknowns that are not pressed against a limit, so the
/// free joints compensate `k`'s first-order motion of the points. Returns its largest entry, or
/// `None` when the normal matrix cannot be factored or the direction vanishes.
fn null_direction(b: &mut Buffers, rows: usize, n: usize, k: usize, damping: f64) -> Option<f64> {
    for v in 0..n {
        b.free[v] = v == k || !b.saturated[v];
    }
    b.rhs.copy_from_slice(&b.jacobian[k * rows..(k + 1) * rows]);
    let small = by_unknowns(rows, n);
    if small {
        if !solve_by_unknowns(b, rows, n, damping) {
            return None;
        }
    } else {
        if !factor_normal(b, rows, damping, true) {
            return None;
        }
        cholesky_solve(&b.normal, rows, &mut b.rhs);
    }
    let mut largest: f64 = 0.0;
    for v in 0..n {
        let unit = if v == k { 1.0 } else { 0.0 };
        let image = if small {
            b.projected[v]
        } else {
            dot(&b.jacobian[v * rows..(v + 1) * rows], &b.rhs)
        };
        b.direction[v] = if b.free[v] { unit - image } else { 0.0 };
        largest = largest.max(b.direction[v].abs());
    }
    if largest < 1e-6 { None } else { Some(largest) }
}

#[cfg(test)]
mod tests {
    use super::ALWAYS_BY_ROWS;
    use crate::ik::{Effector, IkSettings, IkSolver};
    use crate::{fk, rigs};
    use glam::{Affine3A, Vec3};

    /// Solves 30 targets on the humanoid (90 rows, 54 unknowns) from rest, in the `m × m` form
    /// when `by_rows`, else in the smaller `n × n` one.
    fn solve(by_rows: bool, iterations: usize) -> Vec<f64> {
        let rig = rigs::humanoid();
        let mut known = rig.rest_pose();
        for (i, v) in known.iter_mut().enumerate().skip(6) {
            *v += 0.02 * ((i % 5) as f64 - 2.0);
        }
        let mut world = vec![Affine3A::IDENTITY; rig.len()];
        fk::forward(&rig, &known, Affine3A::IDENTITY, &mut world);
        let effectors: Vec<Effector> = (0..30)
            .map(|i| {
                let bone = 1 + i % (rig.len() - 1);
                let point = Vec3::new(0.01 * (i / 20) as f32, 0.0, 0.0);
                Effector::new(bone, world[bone].transform_point3(point)).with_point(point)
            })
            .collect();
        let settings = IkSettings {
            max_iterations: iterations,
            lock_root: false,
            ..Default::default()
        };
        let mut q = rig.rest_pose();
        ALWAYS_BY_ROWS.with(|f| f.set(by_rows));
        let mut solver = IkSolver::default();
        let result = solver.solve(&rig, Affine3A::IDENTITY, &mut q, &effectors, &[], &settings);
        ALWAYS_BY_ROWS.with(|f| f.set(false));
        assert!(result.is_ok());
        q
    }

    #[test]
    fn both_forms_of_the_normal_equations_take_the_same_steps() {
        for iterations in [1, 3, 100] {
            let (a, b) = (solve(true, iterations), solve(false, iterations));
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-9, "{iterations} iterations: {worst}");
        }
    }
}
