//! The retarget as one job: the source's frames in, the target's frames (and a keyframe clip on
//! the target) out.

use glam::Affine3A;

use super::RetargetError;
use super::bone_map::ResolvedMap;
use super::contacts::keep_plants;
use super::plan::RetargetPlan;
use super::root::RootPlan;
use super::solve::FrameSolver;
use crate::animation::Clip;
use crate::mocap::{
    CleanupSettings, Foot, MAX_MOTION_VALUES, MotionFrames, MotionTooLarge, Plant, PlantSettings,
};
use crate::skeleton::Skeleton;

/// How to retarget.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct RetargetSettings {
    /// Whether the source's foot plants are enforced on the target (`--no-plants` clears it).
    pub plants: bool,
    /// Plant detection on the source.
    pub detection: PlantSettings,
    /// The cleanup that holds them on the target.
    pub cleanup: CleanupSettings,
}

impl Default for RetargetSettings {
    fn default() -> Self {
        RetargetSettings {
            plants: true,
            detection: PlantSettings::default(),
            cleanup: CleanupSettings::default(),
        }
    }
}

/// Puts `motion` of `source` onto `target` by `map` (validate, then run).
#[derive(Clone, Debug)]
pub struct RetargetJob<'a> {
    /// The capture's skeleton.
    pub source: &'a Skeleton,
    /// Its motion, frame by frame.
    pub motion: &'a MotionFrames,
    /// The character.
    pub target: &'a Skeleton,
    /// Which target bone follows which source bone.
    pub map: &'a ResolvedMap,
    /// How.
    pub settings: RetargetSettings,
}

/// What the retarget made.
#[derive(Clone, Debug, PartialEq)]
pub struct RetargetOutput {
    /// The target's motion (same frames and frame time as the source's).
    pub motion: MotionFrames,
    /// The root translation's scale (target hip height over source hip height).
    pub scale: f64,
    /// The target's contact joints (empty without plants).
    pub feet: Vec<Foot>,
    /// The plants held on the target (empty with `plants` off).
    pub plants: Vec<Plant>,
}

impl RetargetJob<'_> {
    /// Refuses input the job cannot run on, saying what is wrong.
    pub fn validate(&self) -> Result<(), RetargetError> {
        let expected = self.source.layout().len();
        if self.motion.dofs != expected {
            return Err(RetargetError::Layout {
                expected,
                found: self.motion.dofs,
            });
        }
        if self.map.source_of_target.len() != self.target.len()
            || self.map.target_of_source.len() != self.source.len()
        {
            return Err(RetargetError::MapSyntax(
                "the map was resolved for other skeletons".into(),
            ));
        }
        if self.map.pairs.is_empty() {
            return Err(RetargetError::EmptyMap);
        }
        let frames = self.motion.frames();
        let values = frames.saturating_mul(self.target.layout().len());
        if values > MAX_MOTION_VALUES {
            return Err(MotionTooLarge::Values { frames, values }.into());
        }
        Ok(())
    }

    /// Retargets every frame, then (with `plants`) holds the source's plants on the target.
    pub fn run(&self) -> Result<RetargetOutput, RetargetError> {
        self.validate()?;
        let plan = RetargetPlan::new(self.source, self.target, self.map);
        let root = RootPlan::new(self.source, self.target, self.map);
        let scale = root.map_or(1.0, |r| r.scale);
        let mut solver = FrameSolver {
            source: self.source,
            target: self.target,
            plan: &plan,
            root,
            source_world: vec![Affine3A::IDENTITY; self.source.len()],
            world: vec![Affine3A::IDENTITY; self.target.len()],
            twists: vec![None; self.target.len()],
        };
        let dofs = self.target.layout().len();
        let frames = self.motion.frames();
        let mut q = self.target.rest_pose();
        let mut poses = Vec::with_capacity(frames * dofs);
        for f in 0..frames {
            solver.solve(self.motion.pose(f), &mut q);
            poses.extend_from_slice(&q);
        }
        let motion = MotionFrames {
            frame_time: self.motion.frame_time,
            dofs,
            poses,
        };
        if !self.settings.plants {
            return Ok(RetargetOutput {
                motion,
                scale,
                feet: Vec::new(),
                plants: Vec::new(),
            });
        }
        let contacts = keep_plants(
            self.source,
            self.motion,
            self.target,
            &motion,
            self.map,
            self.settings.detection,
            self.settings.cleanup,
        )?;
        Ok(RetargetOutput {
            motion: contacts.motion,
            scale,
            feet: contacts.feet,
            plants: contacts.plants,
        })
    }
}

/// Retargets `clip` of `source` (sampled on top of `base`, the coordinates it does not animate)
/// onto `target`: the result is an ordinary keyframe clip on the target (a linear key per frame,
/// the source clip's frame rate and looping), named `name`.
pub fn retarget_clip(
    source: &Skeleton,
    clip: &Clip,
    base: &[f64],
    target: &Skeleton,
    map: &ResolvedMap,
    settings: RetargetSettings,
    name: &str,
) -> Result<(Clip, RetargetOutput), RetargetError> {
    let motion = MotionFrames::from_clip(clip, base)?;
    let output = RetargetJob {
        source,
        motion: &motion,
        target,
        map,
        settings,
    }
    .run()?;
    let mut result = output
        .motion
        .to_clip(target, &Clip::new(name, target), name);
    result.looping = clip.looping;
    Ok((result, output))
}
