//! [`IkSolver`]: validates a request, assembles the task, runs the chosen algorithm and reports,
//! reusing its buffers from call to call.

use crate::clock::Instant;

use glam::{Affine3A, DVec3};

use super::motion::Pair;
use super::task::{Task, validate};
use super::vars::Vars;
use super::{
    Effector, IkError, IkReport, IkSettings, Pin, Solver, ccd, dls, fabrik, restart, two_bone,
};
use crate::skeleton::Skeleton;
use crate::{dofs, fk};

/// Most residual-history entries reserved before a solve (more are appended as they come).
const MAX_RESERVED_HISTORY: usize = 1 << 14;

/// Buffers shared by the algorithms.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// `world_from_bone` of the current pose.
    pub world: Vec<Affine3A>,
    /// `world_from_bone` of a trial pose.
    pub trial_world: Vec<Affine3A>,
    /// A trial pose.
    pub q_trial: Vec<f64>,
    /// The best pose seen (within one attempt).
    pub q_best: Vec<f64>,
    /// The pose a solve started from (restarts begin from it).
    pub q_start: Vec<f64>,
    /// The best result over attempts.
    pub q_keep: Vec<f64>,
    /// Point pairs for a joint's best motion.
    pub pairs: Vec<Pair>,
    /// FABRIK node positions.
    pub positions: Vec<DVec3>,
    /// FABRIK segment lengths.
    pub lengths: Vec<f64>,
}

impl Scratch {
    fn resize(&mut self, skeleton: &Skeleton) {
        let (bones, n) = (skeleton.len(), skeleton.layout().len());
        self.world.resize(bones, Affine3A::IDENTITY);
        self.trial_world.resize(bones, Affine3A::IDENTITY);
        self.q_trial.resize(n, 0.0);
        self.q_best.resize(n, 0.0);
        self.q_start.resize(n, 0.0);
        self.q_keep.resize(n, 0.0);
        if self.positions.capacity() < bones + 1 {
            self.positions.reserve(bones + 1);
            self.lengths.reserve(bones + 1);
        }
    }
}

/// What [`IkSolver::solve`] was asked, validated: everything but the pose.
#[derive(Copy, Clone)]
struct Request<'a> {
    /// The skeleton being posed.
    skeleton: &'a Skeleton,
    /// Places the skeleton's roots in the world.
    world_from_root: Affine3A,
    /// The dragged points and their world-space targets.
    effectors: &'a [Effector],
    /// Algorithm, stopping rule and which coordinates take part.
    settings: &'a IkSettings,
}

/// An IK solver with preallocated buffers. Keep one per skeleton (e.g. in the editor's state)
/// and call [`IkSolver::solve`] every frame; after the first call with the same skeleton and
/// number of effectors and pins it does not allocate.
#[derive(Debug, Default)]
pub struct IkSolver {
    scratch: Scratch,
    task: Task,
    vars: Vars,
    dls: dls::Buffers,
    report: IkReport,
    /// The pins of [`IkSolver::solve`] (bone indices) as whole-transform pins.
    pins: Vec<Pin>,
}

impl IkSolver {
    /// A solver with buffers sized for `skeleton`.
    pub fn new(skeleton: &Skeleton) -> IkSolver {
        let mut solver = IkSolver::default();
        solver.scratch.resize(skeleton);
        solver
    }

    /// The report of the last successful solve.
    pub fn report(&self) -> &IkReport {
        &self.report
    }

    /// Moves each effector point towards its target by changing `q` (warm start in, result
    /// out), holding `pins` (bones whose world transforms at the start, origin and orientation,
    /// become targets of weight `settings.pin_weight`; see [`IkSolver::solve_pins`] for
    /// position-only pins) and keeping every joint within its limits. `world_from_root`
    /// places the skeleton's roots in the world (identity for most uses).
    ///
    /// Pins are re-read at every solve, so over a many-frame drag they may creep by up to the
    /// tolerance per frame; to hold a bone exactly, capture its origin when the drag begins and
    /// pass it every frame as an effector of weight `settings.pin_weight` instead.
    ///
    /// On an error (NaN target, bad bone index, wrong pose length, a two-bone request on a limb
    /// that is not ball + hinge) `q` is left unchanged. A target out of reach is not an error:
    /// the chain stretches towards it and `reached` is false.
    pub fn solve(
        &mut self,
        skeleton: &Skeleton,
        world_from_root: Affine3A,
        q: &mut [f64],
        effectors: &[Effector],
        pins: &[usize],
        settings: &IkSettings,
    ) -> Result<&IkReport, IkError> {
        let mut held = std::mem::take(&mut self.pins);
        held.clear();
        held.extend(pins.iter().map(|&b| Pin::new(b)));
        let result = self
            .solve_pins(skeleton, world_from_root, q, effectors, &held, settings)
            .map(|_| ());
        self.pins = held;
        result.map(|()| &self.report)
    }

    /// [`IkSolver::solve`] for holds where the position comes first: when an effector with an
    /// orientation ends more than ten tolerances from its target (the orientation cannot be
    /// had within the joints' limits, and the least-squares compromise pulled the point off),
    /// solves again from that result without the orientations that fight, so every point is
    /// held and the orientation is kept as far as the first solve could. `effectors` comes
    /// back with those orientations removed.
    pub fn solve_position_first(
        &mut self,
        skeleton: &Skeleton,
        q: &mut [f64],
        effectors: &mut [Effector],
        settings: &IkSettings,
    ) -> Result<&IkReport, IkError> {
        let identity = Affine3A::IDENTITY;
        self.solve(skeleton, identity, q, effectors, &[], settings)?;
        let limit = 10.0 * self.report.tolerance;
        let mut again = false;
        for (e, &r) in effectors.iter_mut().zip(&self.report.residuals) {
            if r > limit && e.orientation.is_some() {
                e.orientation = None;
                again = true;
            }
        }
        if again {
            self.solve(skeleton, identity, q, effectors, &[], settings)?;
        }
        Ok(&self.report)
    }

    /// [`IkSolver::solve`] with [`Pin`]s: each holds its bone's whole transform, or only its
    /// origin when `position_only`.
    pub fn solve_pins(
        &mut self,
        skeleton: &Skeleton,
        world_from_root: Affine3A,
        q: &mut [f64],
        effectors: &[Effector],
        pins: &[Pin],
        settings: &IkSettings,
    ) -> Result<&IkReport, IkError> {
        let started = Instant::now();
        validate(skeleton, world_from_root, q, effectors, pins, settings)?;
        if settings.solver == Solver::TwoBone {
            two_bone::check_limbs(skeleton, effectors, settings.lock_root)?;
        }
        self.scratch.resize(skeleton);
        dofs::enforce_limits(skeleton.layout(), skeleton.bones(), q);
        fk::forward(skeleton, q, world_from_root, &mut self.scratch.world);
        let mut task_settings = *settings;
        if settings.solver == Solver::TwoBone {
            task_settings.chain_length = 2;
        }
        self.task.build(
            skeleton,
            &self.scratch.world,
            effectors,
            pins,
            &task_settings,
        );
        self.vars
            .build(skeleton, &self.task.active_bones, self.task.length);
        let history = &mut self.report.residual_history;
        history.clear();
        // Reserved up front so that ordinary solves do not allocate, but bounded: the
        // iteration limit comes from the user (`--max-iterations 9223372036854775807`).
        let wanted = settings
            .max_iterations
            .saturating_add(3)
            .saturating_mul(settings.restarts.saturating_add(1));
        history.reserve(wanted.min(MAX_RESERVED_HISTORY));
        let request = Request {
            skeleton,
            world_from_root,
            effectors,
            settings,
        };
        let iterations = self.run_attempts(request, q);
        self.task
            .fill_report(&self.scratch.world, effectors, &mut self.report);
        self.report.solver = settings.solver;
        self.report.iterations = iterations;
        self.report.elapsed = started.elapsed();
        Ok(&self.report)
    }

    /// Runs the algorithm from `q`, then from the restart poses while the targets are not
    /// reached, and leaves the best result in `q` (and its FK in `scratch.world`); returns the
    /// iterations of all attempts.
    fn run_attempts(&mut self, request: Request, q: &mut [f64]) -> usize {
        let Request {
            skeleton,
            world_from_root,
            settings,
            ..
        } = request;
        self.scratch.q_start.copy_from_slice(q);
        let mut iterations = 0;
        let mut kept = f64::INFINITY;
        for attempt in 0..=settings.restarts {
            let s = &mut self.scratch;
            if attempt > 0 {
                if !restart::start_pose(
                    skeleton,
                    &self.task.active_bones,
                    &s.q_start,
                    attempt,
                    &mut s.q_trial,
                ) {
                    continue;
                }
                q.copy_from_slice(&s.q_trial);
                fk::forward(skeleton, q, world_from_root, &mut s.world);
            }
            iterations += self.run_algorithm(request, q);
            let (task, s) = (&self.task, &mut self.scratch);
            if task.reached(&s.world) {
                kept = f64::INFINITY;
                break;
            }
            let objective = task.objective(&s.world);
            if objective < kept {
                kept = objective;
                s.q_keep.copy_from_slice(q);
            }
        }
        let (task, s) = (&self.task, &mut self.scratch);
        if kept.is_finite() && task.objective(&s.world) > kept {
            q.copy_from_slice(&s.q_keep);
            fk::forward(skeleton, q, world_from_root, &mut s.world);
        }
        iterations
    }

    /// One attempt of `settings.solver` from `q` (its FK in `scratch.world`); returns its
    /// iterations.
    fn run_algorithm(&mut self, request: Request, q: &mut [f64]) -> usize {
        let Request {
            skeleton,
            world_from_root,
            effectors,
            settings,
        } = request;
        let (task, s) = (&mut self.task, &mut self.scratch);
        let history = &mut self.report.residual_history;
        match settings.solver {
            Solver::Dls => dls::DlsJob {
                skeleton,
                world_from_root,
                task,
                vars: &self.vars,
                settings,
                q,
                scratch: s,
                buffers: &mut self.dls,
                history,
            }
            .run(),
            Solver::Ccd => ccd::solve(skeleton, world_from_root, task, s, q, settings, history),
            Solver::Fabrik => {
                fabrik::solve(skeleton, world_from_root, task, s, q, settings, history)
            }
            Solver::TwoBone => two_bone::TwoBoneJob {
                skeleton,
                world_from_root,
                task,
                vars: &self.vars,
                settings,
                effectors,
                q,
                scratch: s,
                buffers: &mut self.dls,
                history,
            }
            .run(),
        }
    }
}
