//! The plant track as the project file stores it: feet and plants by bone name (so a file
//! survives a bone order change), the clip from before cleanup, and the cleanup's metrics.

use serde::{Deserialize, Serialize};

use ossa_model::animation::ClipFile;
use ossa_model::document::Document;
use ossa_model::mocap::{self, BeforeAfter, Plant};
use ossa_model::plant_track::PlantTrack;

/// The `"plants"` object of a project file.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct PlantsFile {
    /// The contact joints, by bone name.
    #[serde(default)]
    pub feet: Vec<String>,
    /// The plants.
    #[serde(default)]
    pub plants: Vec<PlantEntry>,
    /// The clip from before cleanup (the project's clip is then the cleaned one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub original_clip: Option<ClipFile>,
    /// The before/after metrics of the last cleanup.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<BeforeAfter>,
}

/// One plant as stored: `ossa plants --json` writes the same fields.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct PlantEntry {
    /// The contact joint's bone name.
    pub foot: String,
    /// First planted frame (0-based).
    pub start: usize,
    /// Last planted frame (inclusive).
    pub end: usize,
    /// Where the joint stands.
    pub position: [f32; 3],
    /// Detection's confidence, 0 to 1.
    #[serde(default = "one")]
    pub confidence: f32,
}

/// Confidence of a plant that does not say (one the user made).
fn one() -> f32 {
    1.0
}

/// The stored form of `doc`'s plant track, or `None` when it is empty.
pub fn to_file(doc: &Document) -> Option<PlantsFile> {
    let track = &doc.plant_track;
    if track.is_empty() {
        return None;
    }
    let name = |b: usize| doc.skeleton.bones()[b].name.clone();
    Some(PlantsFile {
        feet: track.feet.iter().map(|f| f.name.clone()).collect(),
        plants: track
            .plants
            .iter()
            .map(|p| PlantEntry {
                foot: name(p.foot),
                start: p.start,
                end: p.end,
                position: p.position.to_array(),
                confidence: p.confidence,
            })
            .collect(),
        original_clip: track
            .original
            .as_ref()
            .map(|c| ClipFile::from_clip(c, &doc.skeleton)),
        metrics: track.report.clone(),
    })
}

/// The plant track `file` describes for `doc`'s skeleton; errors name the bone or plant.
pub fn to_track(file: &PlantsFile, doc: &Document) -> Result<PlantTrack, String> {
    let names: Vec<&str> = file.feet.iter().map(String::as_str).collect();
    let feet = mocap::feet_named(&doc.skeleton, &names).map_err(|e| format!("feet: {e}"))?;
    let plants = file
        .plants
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let foot = doc
                .skeleton
                .bone_index(&p.foot)
                .ok_or_else(|| format!("plant {i}: no bone '{}'", p.foot))?;
            if p.start > p.end || !p.position.iter().all(|v| v.is_finite()) {
                return Err(format!(
                    "plant {i}: frames {}..={} or position",
                    p.start, p.end
                ));
            }
            Ok(Plant {
                foot,
                start: p.start,
                end: p.end,
                position: p.position.into(),
                confidence: p.confidence.clamp(0.0, 1.0),
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let original = match &file.original_clip {
        Some(c) => Some(
            c.clone()
                .into_clip(&doc.skeleton)
                .map_err(|e| format!("original_clip: {e}"))?,
        ),
        None => None,
    };
    Ok(PlantTrack {
        feet,
        plants,
        original,
        report: file.metrics.clone(),
    })
}
