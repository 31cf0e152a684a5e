//! What a document's animations are, for `inspect`: the imported (glTF) animations and the
//! document's own clip (a BVH file's motion, a project's keys), with frames and frame time.

use serde::Serialize;

use ossa_model::document::Document;

/// Where an animation lives in the document.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AnimationKind {
    /// An animation imported with a glTF file (`Document::animations`).
    Imported,
    /// The document's keyframe clip (`Document::clip`): a BVH file's MOTION, a project's keys.
    Clip,
}

/// One animation of a document, as `inspect` lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AnimationSummary {
    /// Its name.
    pub name: String,
    /// Where it lives.
    pub kind: AnimationKind,
    /// Length, seconds.
    pub duration: f64,
    /// Channels (glTF channels; a clip's keyed curves and rotation tracks).
    pub channels: usize,
    /// Clips: frames on its timeline (duration × frame rate + 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frames: Option<usize>,
    /// Clips: seconds per frame.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame_time: Option<f64>,
}

/// The animations of `doc`: its imported animations in file order, then its clip.
pub fn animations(doc: &Document) -> Vec<AnimationSummary> {
    let mut out: Vec<AnimationSummary> = doc
        .animations
        .iter()
        .map(|a| AnimationSummary {
            name: a.name.clone(),
            kind: AnimationKind::Imported,
            duration: a.duration(),
            channels: a.channels.len(),
            frames: None,
            frame_time: None,
        })
        .collect();
    if let Some(clip) = &doc.clip {
        out.push(AnimationSummary {
            name: clip.name.clone(),
            kind: AnimationKind::Clip,
            duration: clip.duration,
            channels: clip.curves().iter().filter(|c| !c.is_empty()).count() + clip.tracks().len(),
            frames: clip.frame_count().ok(),
            frame_time: (clip.frame_rate > 0.0).then(|| 1.0 / clip.frame_rate),
        });
    }
    out
}
