//! The ossa project file (`.ossa`): human-readable, versioned JSON. Unknown fields are ignored so
//! that files from newer versions still open; load → save → load is exact.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::IoError;
use crate::model::document::Document;
use crate::model::skeleton::{Bone, Skeleton};

/// The format version this build writes.
pub const VERSION: u32 = 1;

/// The file's top level.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct ProjectFile {
    /// Always `"ossa"`.
    pub format: String,
    /// Format version (files with a higher version are still read, best effort).
    pub version: u32,
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The rig.
    pub skeleton: SkeletonFile,
    /// The current pose, `{"dofs": {...}}` (absent: rest pose).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<serde_json::Value>,
    /// Names of pinned bones.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pins: Vec<String>,
    /// The animation clip (keyframes), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clip: Option<crate::model::animation::ClipFile>,
}

/// The skeleton as stored: bones in depth-first order and the names of the end effectors.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct SkeletonFile {
    /// The bones, parents before children.
    pub bones: Vec<Bone>,
    /// Bones meant to be dragged.
    #[serde(default)]
    pub effectors: Vec<String>,
}

/// The project file of `doc`.
pub fn to_file(doc: &Document) -> ProjectFile {
    let s = &doc.skeleton;
    let rest = s.rest_pose();
    ProjectFile {
        format: "ossa".into(),
        version: VERSION,
        name: doc.name.clone(),
        skeleton: SkeletonFile {
            bones: s.bones().to_vec(),
            effectors: s
                .effectors()
                .iter()
                .map(|&e| s.bones()[e].name.clone())
                .collect(),
        },
        pose: (doc.pose != rest).then(|| super::pose::to_json(s.layout(), &doc.pose)),
        pins: doc
            .pins
            .iter()
            .map(|&p| s.bones()[p].name.clone())
            .collect(),
        clip: doc
            .clip
            .as_ref()
            .map(|c| crate::model::animation::ClipFile::from_clip(c, s)),
    }
}

/// `doc` as project-file text (pretty JSON).
pub fn to_string(doc: &Document) -> String {
    serde_json::to_string_pretty(&to_file(doc))
        .unwrap_or_else(|e| unreachable!("a project always serializes: {e}"))
}

/// Reads a project from `text`; `source` names the file in error messages.
pub fn parse(text: &str, source: &str) -> Result<Document, IoError> {
    let err = |m: String| IoError::new(source, m);
    let file: ProjectFile = serde_json::from_str(text)
        .map_err(|e| err(format!("line {}, column {}: {e}", e.line(), e.column())))?;
    if file.format != "ossa" {
        return Err(err(format!(
            "\"format\" is \"{}\", expected \"ossa\"",
            file.format
        )));
    }
    let skeleton = Skeleton::with_effectors(file.skeleton.bones, &file.skeleton.effectors)
        .map_err(|e| err(format!("skeleton: {e}")))?;
    let mut doc = Document::new(&file.name, skeleton);
    if let Some(pose) = &file.pose {
        super::pose::apply_json(&doc.skeleton, pose, &mut doc.pose)
            .map_err(|m| err(format!("pose: {m}")))?;
    }
    for name in &file.pins {
        let bone = doc
            .skeleton
            .bone_index(name)
            .ok_or_else(|| err(format!("pins: no bone '{name}'")))?;
        doc.pins.push(bone);
    }
    if let Some(clip) = &file.clip {
        doc.clip = Some(
            clip.to_clip(&doc.skeleton)
                .map_err(|m| err(format!("clip: {m}")))?,
        );
    }
    Ok(doc)
}

/// Loads a project file from disk.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let mut doc = parse(&text, &source)?;
    if doc.name.is_empty() {
        doc.name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("untitled")
            .to_string();
    }
    Ok(doc)
}

/// Writes `contents` to `path` atomically: a temporary file beside it, then a rename, so that a
/// crash never leaves a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), IoError> {
    let source = path.display().to_string();
    let file_name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(".{file_name}.tmp{}", std::process::id()));
    let result = std::fs::write(&tmp, contents).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(IoError::new(source, format!("cannot write: {e}")));
    }
    Ok(())
}

/// Saves `doc` to `path` atomically.
pub fn save(doc: &Document, path: &Path) -> Result<(), IoError> {
    write_atomic(path, to_string(doc).as_bytes())
}
