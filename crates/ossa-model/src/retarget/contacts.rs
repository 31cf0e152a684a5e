//! Contacts: the foot plants found on the source (ossa's own detection, as `ossa plants` runs
//! it) carried over to the mapped target joints and enforced there with ossa's footskate cleanup,
//! so that retargeting adds no footskate.

use glam::{DVec3, Vec3};

use super::RetargetError;
use super::bone_map::ResolvedMap;
use crate::dofs::enforce_limits;
use crate::mocap::{
    CleanupJob, CleanupSettings, Foot, FootSignals, MotionFrames, Plant, PlantSettings,
    WorldPositions, detect_plants, find_feet, skeleton_height,
};
use crate::skeleton::Skeleton;

/// The source's plants on the target: its feet, its plants (frames of the source, positions of
/// the target's retargeted joints), and the cleaned motion.
#[derive(Clone, Debug, PartialEq)]
pub struct Contacts {
    /// The target's contact joints (the mapped source feet).
    pub feet: Vec<Foot>,
    /// The plants enforced on the target.
    pub plants: Vec<Plant>,
    /// The target's motion with the plants held.
    pub motion: MotionFrames,
}

/// The source's plants moved onto the mapped target feet: each at the mean of the target foot's
/// positions over the plant, on that foot's own floor (plants of unmapped feet are dropped).
fn plants_on_target(
    found: &[Plant],
    map: &ResolvedMap,
    positions: &WorldPositions,
    target: &Skeleton,
    target_motion: &MotionFrames,
    detection: PlantSettings,
) -> Vec<Plant> {
    let height = skeleton_height(target);
    let window = detection.window_frames(target_motion.frame_time);
    found
        .iter()
        .filter_map(|p| {
            let bone = map.target_of_source[p.foot]?;
            let floor = FootSignals::of(
                positions,
                bone,
                target_motion.frame_time,
                height,
                window,
                detection.floor,
            )
            .floor;
            let count = (p.end - p.start + 1) as f64;
            let mean = p
                .frames()
                .map(|f| positions.at(f, bone).as_dvec3())
                .sum::<DVec3>()
                / count;
            Some(Plant {
                foot: bone,
                position: Vec3::new(mean.x as f32, floor as f32, mean.z as f32),
                ..*p
            })
        })
        .collect()
}

/// Detects the plants of `source_motion`, maps them onto `target` by `map` and cleans
/// `target_motion` so that they hold (then the target's joint limits are enforced again). Feet the map leaves out are dropped; without any mapped
/// plant the motion comes back as it is.
pub fn keep_plants(
    source: &Skeleton,
    source_motion: &MotionFrames,
    target: &Skeleton,
    target_motion: &MotionFrames,
    map: &ResolvedMap,
    detection: PlantSettings,
    cleanup: CleanupSettings,
) -> Result<Contacts, RetargetError> {
    let source_feet = find_feet(source);
    let found = if source_feet.is_empty() || source_motion.frames() < 2 {
        Vec::new()
    } else {
        detect_plants(source, source_motion, &source_feet, detection)?
    };
    let feet: Vec<Foot> = source_feet
        .iter()
        .filter_map(|f| {
            let bone = map.target_of_source[f.bone]?;
            Some(Foot {
                bone,
                name: target.bones()[bone].name.clone(),
                ..f.clone()
            })
        })
        .collect();
    let positions = WorldPositions::of(target, target_motion);
    let plants = plants_on_target(&found, map, &positions, target, target_motion, detection);
    if plants.is_empty() {
        return Ok(Contacts {
            feet,
            plants,
            motion: target_motion.clone(),
        });
    }
    let output = CleanupJob {
        skeleton: target,
        motion: target_motion,
        positions: &positions,
        feet: &feet,
        plants: &plants,
        settings: cleanup,
    }
    .run()?;
    let mut motion = output.motion;
    // The cleanup's leg IK knows no joint limits; the target's hold.
    for f in 0..motion.frames() {
        enforce_limits(target.layout(), target.bones(), motion.pose_mut(f));
    }
    Ok(Contacts {
        feet,
        plants,
        motion,
    })
}
