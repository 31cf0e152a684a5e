//! Retargeting: putting a capture's motion onto another skeleton, with the feet still planted.
//!
//! 1. A [`BoneMap`] pairs source and target bones: guessed ([`guess_map`]) from names normalised
//!    to humanoid [`Role`]s (ossa, CMU, Bandai Namco, Mixamo, Unreal, VRM), the side from the rest
//!    pose's x where the name does not say, chains of one role paired end to end; or read from
//!    JSON `{"pairs": {"SOURCE": "TARGET"}}` ([`BoneMap::resolve`] refuses unknown bones).
//! 2. [`RetargetPlan`] aligns the rests: every mapped target bone's directions to its next
//!    mapped joints are turned onto the source's (T-pose onto A-pose and back); per frame the
//!    bone turns with its source relative to that aligned rest (so the twist follows) and is
//!    corrected to point exactly where the source points. Onto a ball + hinge limb the upper bone
//!    twists to put the bend in the hinge's plane. Joint limits hold; unmapped bones keep their
//!    rest. Bone lengths stay the target's; the root's travel scales by the ratio of hip heights.
//! 3. The source's foot plants are held on the target by ossa's cleanup ([`keep_plants`]).
//! 4. The result is frames ([`RetargetJob`]) or an ordinary keyframe clip ([`retarget_clip`]);
//!    [`direction_errors`] measures it.

mod bone_map;
mod contacts;
mod fit;
mod guess;
mod hinge;
mod job;
mod limits;
mod measure;
mod plan;
mod report;
mod roles;
mod root;
mod solve;

pub use bone_map::{BoneMap, BonePair, ResolvedMap};
pub use contacts::{Contacts, keep_plants};
pub use fit::{DirectionPair, fit_directions};
pub use guess::{BoneRole, guess_map, skeleton_roles};
pub use job::{RetargetJob, RetargetOutput, RetargetSettings, retarget_clip};
pub use measure::direction_errors;
pub use plan::{Aim, BonePlan, RetargetPlan};
pub use report::RetargetReport;
pub use roles::{BodyPart, Role, base_name, part_word, role_of};
pub use root::RootPlan;

use crate::mocap::{MocapError, MotionTooLarge};

/// Why a retarget cannot run: what is wrong, naming the bone or the setting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RetargetError {
    /// The map's JSON is not `{"pairs": {...}}`, or the map does not fit the skeletons.
    #[error("bone map: {0}")]
    MapSyntax(String),
    /// The map names a source bone that is not there.
    #[error("bone map: the source has no bone '{0}'")]
    UnknownSourceBone(String),
    /// The map names a target bone that is not there.
    #[error("bone map: the target has no bone '{0}'")]
    UnknownTargetBone(String),
    /// Two source bones map onto one target bone.
    #[error("bone map: target bone '{0}' follows two source bones")]
    TargetTwice(String),
    /// One source bone maps onto two target bones.
    #[error("bone map: source bone '{0}' is mapped twice")]
    SourceTwice(String),
    /// The map pairs nothing.
    #[error("bone map: no bone is paired")]
    EmptyMap,
    /// The target has no bones for roles the source has (hips, legs).
    #[error(
        "the target has no bone for the source's {} (name its bones like the source's, or give a map with --map)",
        .0.join(", ")
    )]
    CannotFill(Vec<String>),
    /// The motion's poses do not match the source skeleton.
    #[error("the motion has {found} coordinates per frame; the source skeleton has {expected}")]
    Layout {
        /// Coordinates per frame of the skeleton.
        expected: usize,
        /// Coordinates per frame of the motion.
        found: usize,
    },
    /// The motion is too long.
    #[error("{0}")]
    TooLarge(#[from] MotionTooLarge),
    /// Plant detection or cleanup refused.
    #[error("plants: {0}")]
    Mocap(#[from] MocapError),
}
