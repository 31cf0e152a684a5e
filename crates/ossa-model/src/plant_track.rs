//! The foot-plant track of a document: the contact joints of the open clip, their plants (when
//! each stands still), and, after cleanup, the clip as it was before (kept beside the cleaned one)
//! with the before/after metrics. Changed only through [`PlantEdit`]s, which are undoable
//! [`EditCommand`](crate::edit::EditCommand)s.
//!
//! Plants are detected on, and cleanup reads, the *source* clip: the original once a cleanup has
//! run, else the document's clip. So cleaning twice starts from the capture, not from the
//! previous result.

use crate::animation::Clip;
use crate::document::Document;
use crate::mocap::{
    self, BeforeAfter, CleanupSettings, Foot, MocapError, MotionFrames, Plant, PlantSettings,
    WorldPositions,
};
use crate::skeleton::Bone;

/// The plants of a document's clip, per foot, and the result of the last cleanup.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlantTrack {
    /// The contact joints plants may stand on (found by name at detection, or given).
    pub feet: Vec<Foot>,
    /// The plants, foot by foot, each foot's in frame order.
    pub plants: Vec<Plant>,
    /// The clip before cleanup (the document's clip is then the cleaned one); `None` before any.
    pub original: Option<Clip>,
    /// The metrics of the original and the cleaned clip, after a cleanup.
    pub report: Option<BeforeAfter>,
}

impl PlantTrack {
    /// Whether the track holds nothing (no feet, plants or cleanup).
    pub fn is_empty(&self) -> bool {
        self.feet.is_empty() && self.plants.is_empty() && self.original.is_none()
    }

    /// The index into [`feet`](Self::feet) of contact joint `bone`.
    pub fn foot_index(&self, bone: usize) -> Option<usize> {
        self.feet.iter().position(|f| f.bone == bone)
    }

    /// The plants of contact joint `bone` with their indices, in frame order.
    pub fn plants_of(&self, bone: usize) -> impl Iterator<Item = (usize, &Plant)> {
        self.plants
            .iter()
            .enumerate()
            .filter(move |(_, p)| p.foot == bone)
    }

    /// The index of the plant of `bone` that covers `frame`.
    pub fn plant_at(&self, bone: usize, frame: usize) -> Option<usize> {
        self.plants_of(bone)
            .find(|(_, p)| p.frames().contains(&frame))
            .map(|(i, _)| i)
    }
}

/// One change to the plant track.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantEdit {
    /// Finds the feet by name and detects their plants in the source clip (replacing the plants).
    Detect(PlantSettings),
    /// Detects plants of the contact joints the user chose (replacing the feet and the plants).
    DetectOn {
        /// The contact joints (bone indices; kind and side from their names).
        bones: Vec<usize>,
        /// The thresholds.
        settings: PlantSettings,
    },
    /// Adds a plant of contact joint `foot` over `start..=end` (confidence 1).
    Add {
        /// The contact joint (bone index); becomes one of the feet if it is not yet.
        foot: usize,
        /// First planted frame.
        start: usize,
        /// Last planted frame (inclusive).
        end: usize,
    },
    /// Deletes plant `index`.
    Delete(usize),
    /// Moves plant `index` to `start..=end`; its position follows.
    SetRange {
        /// The plant.
        index: usize,
        /// New first frame.
        start: usize,
        /// New last frame (inclusive).
        end: usize,
    },
    /// Cleans the source clip with the plants (detecting them first if there are none): the
    /// result becomes the document's clip, the source is kept as [`PlantTrack::original`].
    Clean(CleanupSettings),
}

impl PlantEdit {
    /// A short description for the undo menu.
    pub fn label(&self) -> String {
        match self {
            PlantEdit::Detect(_) => "Detect plants".into(),
            PlantEdit::DetectOn { bones, .. } => format!("Detect plants of {} joints", bones.len()),
            PlantEdit::Add { .. } => "Add plant".into(),
            PlantEdit::Delete(_) => "Delete plant".into(),
            PlantEdit::SetRange { .. } => "Move plant".into(),
            PlantEdit::Clean(_) => "Clean up motion".into(),
        }
    }

    /// Whether the edit replaces the document's clip (and so needs a whole-document snapshot).
    pub fn changes_clip(&self) -> bool {
        matches!(self, PlantEdit::Clean(_))
    }
}

/// Why a plant edit was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlantEditError {
    /// The document has no clip to find plants in.
    #[error("the document has no motion (no clip) to find plants in")]
    NoClip,
    /// There is no plant with this index.
    #[error("there is no plant {0}")]
    NoSuchPlant(usize),
    /// A bone index is out of range.
    #[error("there is no bone {0}")]
    NoSuchBone(usize),
    /// A frame range is empty or outside the clip.
    #[error("plant frames {start}..={end} are not inside the clip's frames 0..={last}")]
    Frames {
        /// First frame asked for.
        start: usize,
        /// Last frame asked for.
        end: usize,
        /// The clip's last frame.
        last: usize,
    },
    /// Detection or cleanup failed.
    #[error("{0}")]
    Mocap(#[from] MocapError),
}

/// The clip plants are read from: the original once cleaned, else the document's clip.
pub fn source_clip(doc: &Document) -> Option<&Clip> {
    doc.plant_track.original.as_ref().or(doc.clip.as_ref())
}

/// The source clip as frames on top of the current pose.
fn source_motion(doc: &Document) -> Result<MotionFrames, PlantEditError> {
    let clip = source_clip(doc).ok_or(PlantEditError::NoClip)?;
    MotionFrames::from_clip(clip, &doc.pose).map_err(|e| PlantEditError::Mocap(e.into()))
}

/// Applies `edit` to `doc`; returns whether anything changed. On error nothing changed.
pub fn apply(doc: &mut Document, edit: PlantEdit) -> Result<bool, PlantEditError> {
    match edit {
        PlantEdit::Detect(settings) => {
            let feet = mocap::find_feet(&doc.skeleton);
            detect(doc, feet, settings)
        }
        PlantEdit::DetectOn { bones, settings } => {
            let feet = {
                let names = bones_named(doc.skeleton.bones(), &bones)?;
                mocap::feet_named(&doc.skeleton, &names)?
            };
            detect(doc, feet, settings)
        }
        PlantEdit::Add { foot, start, end } => add(doc, foot, start, end),
        PlantEdit::Delete(index) => {
            if index >= doc.plant_track.plants.len() {
                return Err(PlantEditError::NoSuchPlant(index));
            }
            doc.plant_track.plants.remove(index);
            Ok(true)
        }
        PlantEdit::SetRange { index, start, end } => set_range(doc, index, start, end),
        PlantEdit::Clean(settings) => clean(doc, settings),
    }
}

/// Makes `feet` the contact joints and their plants detected in the source clip the plants.
fn detect(
    doc: &mut Document,
    feet: Vec<Foot>,
    settings: PlantSettings,
) -> Result<bool, PlantEditError> {
    let motion = source_motion(doc)?;
    if feet.is_empty() {
        return Err(MocapError::NoFeet.into());
    }
    let plants = mocap::detect_plants(&doc.skeleton, &motion, &feet, settings)?;
    let track = &mut doc.plant_track;
    let changed = track.feet != feet || track.plants != plants;
    track.feet = feet;
    track.plants = plants;
    Ok(changed)
}

/// The names of bones `indices`, or the first index that is not a bone.
fn bones_named<'a>(bones: &'a [Bone], indices: &[usize]) -> Result<Vec<&'a str>, PlantEditError> {
    indices
        .iter()
        .map(|&i| {
            bones
                .get(i)
                .map(|b| b.name.as_str())
                .ok_or(PlantEditError::NoSuchBone(i))
        })
        .collect()
}

/// Refuses an empty range or one past the motion's last frame.
fn check_frames(motion: &MotionFrames, start: usize, end: usize) -> Result<(), PlantEditError> {
    let last = motion.frames().saturating_sub(1);
    if start > end || end > last {
        Err(PlantEditError::Frames { start, end, last })
    } else {
        Ok(())
    }
}

/// Where joint `bone` stands over `start..=end`: its mean horizontal position, at its floor
/// (its lowest point over the clip), as detection places plants.
fn plant_position(
    doc: &Document,
    motion: &MotionFrames,
    bone: usize,
    start: usize,
    end: usize,
) -> glam::Vec3 {
    let positions = WorldPositions::of(&doc.skeleton, motion);
    let floor = (0..positions.frames())
        .map(|f| positions.at(f, bone).y)
        .fold(f32::INFINITY, f32::min);
    let sum = (start..=end)
        .map(|f| positions.at(f, bone).as_dvec3())
        .sum::<glam::DVec3>();
    let mean = sum / (end - start + 1) as f64;
    glam::Vec3::new(mean.x as f32, floor, mean.z as f32)
}

/// [`PlantEdit::Add`]: the plant goes after the foot's plants that start earlier.
fn add(doc: &mut Document, foot: usize, start: usize, end: usize) -> Result<bool, PlantEditError> {
    if foot >= doc.skeleton.len() {
        return Err(PlantEditError::NoSuchBone(foot));
    }
    let motion = source_motion(doc)?;
    check_frames(&motion, start, end)?;
    let position = plant_position(doc, &motion, foot, start, end);
    let track = &mut doc.plant_track;
    if track.foot_index(foot).is_none() {
        let name = doc.skeleton.bones()[foot].name.clone();
        let found = mocap::feet_named(&doc.skeleton, &[name.as_str()])?;
        track.feet.extend(found);
    }
    let at = track
        .plants
        .iter()
        .rposition(|p| p.foot == foot && p.start <= start)
        .map_or_else(
            || {
                track
                    .plants
                    .iter()
                    .position(|p| p.foot == foot)
                    .unwrap_or(track.plants.len())
            },
            |i| i + 1,
        );
    track.plants.insert(
        at,
        Plant {
            foot,
            start,
            end,
            position,
            confidence: 1.0,
        },
    );
    Ok(true)
}

/// [`PlantEdit::SetRange`].
fn set_range(
    doc: &mut Document,
    index: usize,
    start: usize,
    end: usize,
) -> Result<bool, PlantEditError> {
    let plant = *doc
        .plant_track
        .plants
        .get(index)
        .ok_or(PlantEditError::NoSuchPlant(index))?;
    if (plant.start, plant.end) == (start, end) {
        return Ok(false);
    }
    let motion = source_motion(doc)?;
    check_frames(&motion, start, end)?;
    let position = plant_position(doc, &motion, plant.foot, start, end);
    let p = &mut doc.plant_track.plants[index];
    p.start = start;
    p.end = end;
    p.position = position;
    Ok(true)
}

/// [`PlantEdit::Clean`].
fn clean(doc: &mut Document, settings: CleanupSettings) -> Result<bool, PlantEditError> {
    let source = source_clip(doc).ok_or(PlantEditError::NoClip)?.clone();
    let motion = MotionFrames::from_clip(&source, &doc.pose).map_err(MocapError::from)?;
    let track = &doc.plant_track;
    let feet = if track.feet.is_empty() {
        mocap::find_feet(&doc.skeleton)
    } else {
        track.feet.clone()
    };
    if feet.is_empty() {
        return Err(MocapError::NoFeet.into());
    }
    let plants = (!track.plants.is_empty()).then(|| track.plants.clone());
    let report = mocap::clean(
        &doc.skeleton,
        &motion,
        &feet,
        plants,
        PlantSettings::default(),
        settings,
    )?;
    let name = format!("{} (cleaned)", source.name);
    doc.clip = Some(report.output.motion.to_clip(&doc.skeleton, &source, &name));
    // The pose shows the cleaned clip at the current time (else it reads as unkeyed changes).
    crate::animation::show_time(doc);
    let track = &mut doc.plant_track;
    track.feet = feet;
    track.plants = report.plants;
    track.original = Some(source);
    track.report = Some(BeforeAfter {
        before: report.before,
        after: report.after,
    });
    Ok(true)
}
