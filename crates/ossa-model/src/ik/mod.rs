//! Inverse kinematics: move bone points (effectors) to world-space targets by changing the pose q,
//! within joint limits.
//!
//! Four solvers share one problem description ([`Effector`]s, pinned bones, [`IkSettings`]):
//! - [`Solver::Dls`] (default): damped least squares on the analytic Jacobian, Levenberg–Marquardt
//!   style (damping adapts to the remaining error, Sugihara 2011, and grows when a step fails),
//!   the error clamped per step, joint limits by "clamp, lock and re-solve" so that a saturated
//!   coordinate hands its share to the others, and an escape from the straight-limb saddle.
//! - [`Solver::Ccd`]: cyclic coordinate descent, each joint's best motion (hinge angle, ball
//!   rotation, slider travel) with limits, a joint's move undone if it makes things worse.
//! - [`Solver::Fabrik`]: FABRIK passes on joint positions, mapped back to joint coordinates joint
//!   by joint (best rotation in the joint's chart, then limits) and FK; the best pose is kept.
//! - [`Solver::TwoBone`]: the analytic limb solution (law of cosines, pole direction, soft reach),
//!   written into the two joints' charts; where limits clip it, DLS on the same two joints finishes.
//!
//! Spaces: targets, poles and residuals are in world space (`world_from_root` places the roots);
//! an effector point is in its bone's own frame (zero = the bone's origin).
//!
//! What moves: for each effector (and each pinned bone) the `chain_length` nearest joints above
//! its point that can move it (an orientation target, and a pin holding its bone's orientation,
//! also the bone's own joint) (0 = all up to the root; two-bone always uses its two); `free`
//! joints only with `lock_root` off. Every other coordinate of q is left exactly as it was (once
//! the start pose has been moved into its limits).
//!
//! Local methods can settle in a local minimum (a limb folded the wrong way, a joint pinned at a
//! limit); [`IkSettings::restarts`] retries from other poses for one-shot solves. The interactive
//! default (no restarts) keeps the result continuous from frame to frame.
//!
//! Every frame of a drag in the editor:
//! ```text
//! let report = solver.solve(&doc.skeleton, Affine3A::IDENTITY, &mut pose, &[dragged], &pins, &settings)?;
//! ```
//! with `dragged` the effector under the mouse, `pins` the document's pinned bones and
//! `settings.chain_length` changed by the mouse wheel.
//!
//! [`IkSolver`] owns every buffer: keep one per skeleton (the editor keeps it across frames) and
//! `solve` does not allocate after the first call with the same sizes.

mod ccd;
mod chain;
mod dls;
mod fabrik;
pub mod layer;
pub mod limb;
mod linalg;
pub(crate) mod motion;
mod restart;
mod solver;
mod task;
pub mod two_bone;
mod vars;

use std::time::Duration;

use glam::{Quat, Vec3};

pub use chain::push_chain;
pub use layer::{
    HoldKind, HoldTarget, IkLayer, IkLayerJob, LayerError, LayerReport, LayerScratch, held_joints,
};
pub use limb::{Limb, limb_chain_length, limb_of};
pub use solver::IkSolver;

/// Which algorithm solves the problem.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Solver {
    /// Damped least squares on the analytic Jacobian (the default).
    #[default]
    Dls,
    /// Cyclic coordinate descent.
    Ccd,
    /// Forward and backward reaching IK on positions, mapped back to joint coordinates.
    Fabrik,
    /// Analytic two-bone limb IK (ball joint + hinge above each effector).
    TwoBone,
}

impl Solver {
    /// Every solver, in the order the CLI lists them.
    pub const ALL: [Solver; 4] = [Solver::Dls, Solver::Ccd, Solver::Fabrik, Solver::TwoBone];

    /// The name used on the command line (`dls`, `ccd`, `fabrik`, `two-bone`).
    pub fn name(self) -> &'static str {
        match self {
            Solver::Dls => "dls",
            Solver::Ccd => "ccd",
            Solver::Fabrik => "fabrik",
            Solver::TwoBone => "two-bone",
        }
    }

    /// The solver called `name` (see [`Solver::name`]).
    pub fn parse(name: &str) -> Option<Solver> {
        Solver::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// How to solve: algorithm, stopping rule, which coordinates take part.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct IkSettings {
    /// The algorithm.
    pub solver: Solver,
    /// Largest accepted distance from each target (world units); `None` = 1e-4 × the longest
    /// effector chain (the summed joint-to-joint distances of the chain taking part).
    pub tolerance: Option<f64>,
    /// Most iterations per attempt (an iteration is one Jacobian step, one CCD sweep or one
    /// FABRIK pass over every chain; see `restarts`).
    pub max_iterations: usize,
    /// Smallest DLS damping, as a fraction of the chain length (the damping also grows with the
    /// remaining error and when a step fails).
    pub damping: f64,
    /// Joints taking part per effector, counted from the effector up, only joints that move the
    /// effector point count; 0 = every joint up to the root (the whole chain).
    pub chain_length: usize,
    /// Keeps `free` joints (the root's translation and orientation) out of the solve.
    pub lock_root: bool,
    /// Largest error a DLS step aims to remove per effector (world units); `None` = 0.25 × the
    /// chain length.
    pub max_step: Option<f64>,
    /// Weight of each pinned bone's "stay where you are" target (effectors default to 1).
    pub pin_weight: f64,
    /// Two-bone soft reach: the fraction of the full reach from which the limb eases towards
    /// straight instead of snapping (`None` = off; 0.9–0.99 is typical).
    pub soft_reach: Option<f64>,
    /// Extra attempts when a solve settles short of its targets: from the rest pose, from the
    /// middle of every limited range, then from pseudo-random poses within limits (only the
    /// active joints change); the best result wins. 0 (the default) keeps results continuous
    /// from frame to frame for interactive dragging; one-shot solves (the CLI) use a few.
    pub restarts: usize,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            solver: Solver::Dls,
            tolerance: None,
            max_iterations: 100,
            damping: 0.01,
            chain_length: 0,
            lock_root: true,
            max_step: None,
            pin_weight: 10.0,
            soft_reach: None,
            restarts: 0,
        }
    }
}

/// One dragged point: a point of a bone and where it should go.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Effector {
    /// The bone carrying the point.
    pub bone: usize,
    /// The point in the bone's own frame (zero = its origin, `bone.tail` = its end).
    pub point: Vec3,
    /// Where the point should go, world space.
    pub target: Vec3,
    /// Optional world orientation for the bone's frame (its x and y axes are matched).
    pub orientation: Option<Quat>,
    /// Relative importance (positive; 1 for a plain drag).
    pub weight: f64,
    /// Two-bone only: a world point the middle joint (elbow, knee) should point towards;
    /// `None` keeps the current bend plane.
    pub pole: Option<Vec3>,
}

impl Effector {
    /// Moves the origin of `bone` to `target` (weight 1, no orientation, no pole).
    pub fn new(bone: usize, target: Vec3) -> Effector {
        Effector {
            bone,
            point: Vec3::ZERO,
            target,
            orientation: None,
            weight: 1.0,
            pole: None,
        }
    }

    /// The same effector acting on `point` (bone coordinates) instead of the origin.
    pub fn with_point(mut self, point: Vec3) -> Effector {
        self.point = point;
        self
    }

    /// The same effector also asking for a world orientation of the bone.
    pub fn with_orientation(mut self, orientation: Quat) -> Effector {
        self.orientation = Some(orientation);
        self
    }

    /// The same effector with a weight.
    pub fn with_weight(mut self, weight: f64) -> Effector {
        self.weight = weight;
        self
    }

    /// The same effector with a two-bone pole point.
    pub fn with_pole(mut self, pole: Vec3) -> Effector {
        self.pole = Some(pole);
        self
    }
}

/// A pinned bone of a solve: held where it is when the solve starts. By default a pin holds
/// the bone's whole world transform (its origin and its orientation, as an animator's planted
/// foot); `position_only` holds its origin alone and lets it turn.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Pin {
    /// The pinned bone.
    pub bone: usize,
    /// Holds only the bone's origin (its orientation is free).
    pub position_only: bool,
}

impl Pin {
    /// A pin holding `bone`'s whole transform.
    pub fn new(bone: usize) -> Pin {
        Pin {
            bone,
            position_only: false,
        }
    }

    /// A pin holding only `bone`'s origin.
    pub fn position(bone: usize) -> Pin {
        Pin {
            bone,
            position_only: true,
        }
    }
}

/// What a solve did.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct IkReport {
    /// The solver that ran.
    pub solver: Solver,
    /// Iterations used.
    pub iterations: usize,
    /// Per effector: world distance from its point to its target after the solve.
    pub residuals: Vec<f64>,
    /// Per effector: largest angle (radians) between a matched bone axis and the target's, 0
    /// without an orientation target.
    pub orientation_residuals: Vec<f64>,
    /// Per pinned bone: world distance from where it was when the solve started.
    pub pin_residuals: Vec<f64>,
    /// Per pinned bone: largest angle (radians) between a bone axis and where it was when the
    /// solve started (0 for a position-only pin).
    pub pin_orientation_residuals: Vec<f64>,
    /// Whether every effector, orientation and pin is within tolerance.
    pub reached: bool,
    /// The tolerance used (world units; orientations use tolerance / chain length radians).
    pub tolerance: f64,
    /// The longest effector chain (world units) that the default tolerance is relative to.
    pub chain_length: f64,
    /// Wall-clock time of the solve.
    pub elapsed: Duration,
    /// Weighted RMS distance of all targets (effectors, orientation points, pins) at the start
    /// and after each iteration (restarts append theirs).
    pub residual_history: Vec<f64>,
}

/// Why a solve was refused (the pose is left unchanged).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// An effector's target (or point, or pole) has a NaN or infinite coordinate.
    #[error("effector {index}: {what} is not finite")]
    NotFinite {
        /// Index of the effector.
        index: usize,
        /// Which field.
        what: &'static str,
    },
    /// An orientation target is not a finite non-zero quaternion.
    #[error("effector {index}: orientation is not a finite, non-zero quaternion")]
    BadOrientation {
        /// Index of the effector.
        index: usize,
    },
    /// A weight is zero, negative or not finite.
    #[error("effector {index}: weight {weight} must be positive and finite")]
    BadWeight {
        /// Index of the effector.
        index: usize,
        /// The weight given.
        weight: f64,
    },
    /// A bone index is out of range.
    #[error("bone {bone} does not exist (the skeleton has {count} bones)")]
    NoSuchBone {
        /// The index given.
        bone: usize,
        /// Number of bones.
        count: usize,
    },
    /// The pose has the wrong length.
    #[error("the pose has {found} coordinates, the skeleton needs {expected}")]
    PoseLength {
        /// Coordinates the skeleton has.
        expected: usize,
        /// Coordinates given.
        found: usize,
    },
    /// The start pose has a NaN or infinite coordinate.
    #[error("the start pose has a non-finite coordinate at index {dof}")]
    PoseNotFinite {
        /// Index in q.
        dof: usize,
    },
    /// The root transform is not finite or not invertible.
    #[error("world_from_root is not finite and invertible")]
    BadRoot,
    /// A setting is out of range.
    #[error("settings: {0}")]
    BadSettings(&'static str),
    /// Two-bone IK was asked for an effector that does not sit below a hinge below a ball joint.
    #[error("two-bone IK: effector on bone '{bone}': {reason}")]
    NotTwoBone {
        /// The effector's bone name.
        bone: String,
        /// What is missing.
        reason: two_bone::LimbError,
    },
}
