//! Retargeting between documents (what `ossa retarget` and the editor's Retarget panel run): the
//! source document's clip onto the target document's skeleton, the result an ordinary keyframe
//! clip on the target, and the target written in any format.

use std::path::Path;

use ossa_model::animation::Clip;
use ossa_model::document::Document;
use ossa_model::retarget::{
    BoneMap, RetargetError, RetargetReport, RetargetSettings, guess_map, retarget_clip,
};

use crate::{IoError, extension_of, project};

/// Reads a bone map file (`{"pairs": {"SOURCE": "TARGET"}}`).
pub fn load_map(path: &Path) -> Result<BoneMap, IoError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&file, format!("cannot read: {e}")))?;
    BoneMap::from_json(&text).map_err(|e| IoError::new(&file, e.to_string()))
}

/// Puts `clip` of `source` onto `target`'s skeleton by `map` (guessed from names and chains when
/// `None`) and returns `target` with the result as its clip (its own clip and imported
/// animations replaced, its pose the first frame's), and the report.
pub fn retarget_document(
    source: &Document,
    clip: &Clip,
    mut target: Document,
    map: Option<&BoneMap>,
    settings: RetargetSettings,
) -> Result<(Document, RetargetReport), RetargetError> {
    let start = ossa_model::clock::Instant::now();
    let resolved = match map {
        Some(m) => m.resolve(&source.skeleton, &target.skeleton, 1.0)?,
        None => guess_map(&source.skeleton, &target.skeleton)?,
    };
    let name = format!("{} on {}", clip.name, target.name);
    let (result, output) = retarget_clip(
        &source.skeleton,
        clip,
        &source.pose,
        &target.skeleton,
        &resolved,
        settings,
        &name,
    )?;
    if output.motion.frames() > 0 {
        target.pose = output.motion.pose(0).to_vec();
    }
    target.clip = Some(result);
    target.animations.clear();
    target.shown_animation = None;
    target.time = 0.0;
    let seconds = start.elapsed().as_secs_f64();
    let report = RetargetReport::new(
        &source.skeleton,
        &target.skeleton,
        &resolved,
        &output,
        seconds,
    );
    Ok((target, report))
}

/// Writes `doc` to `path` by its extension: a project file (`.ossa`, `.json`) or an export
/// (`.glb`, `.gltf`, `.bvh`, see [`crate::export`]).
pub fn save_any(doc: &Document, path: &Path) -> Result<(), IoError> {
    match extension_of(path).as_str() {
        "ossa" | "json" => project::save(doc, path),
        _ => crate::export(doc, path),
    }
}
