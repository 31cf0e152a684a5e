//! glTF 2.0 export (`.glb`, or `.gltf` with the buffer embedded as a data URI): the skeleton as a
//! node hierarchy at rest ([`nodes`]), the document's meshes (skinned meshes with their skin,
//! rigid meshes under their bone; [`meshes`]), the clip as one animation ([`animation`]) and
//! imported animations as they came ([`imported`]).
//! Channels are written exactly where glTF can express them ([`exact`]) and baked otherwise
//! ([`bake`]): sampled at every frame and key time as LINEAR keys, so re-importing reproduces
//! q(t) at those times. The output passes the Khronos glTF-Validator with no errors and no
//! warnings.

mod animation;
mod bake;
mod exact;
mod imported;
mod json;
mod meshes;
mod nodes;
mod ossa_extras;
mod writer;

use std::path::Path;

use serde_json::{Value, json};

use super::{base64, container};
use crate::IoError;
use animation::Motion;
use ossa_model::animation::Clip;
use ossa_model::animation::imported::ImportedAnimation;
use ossa_model::document::Document;
use writer::Writer;

/// What to write.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Factor applied to every length (0.01 turns centimeters into meters).
    pub scale: f32,
    /// GLB (binary container) rather than `.gltf` JSON with an embedded buffer.
    pub binary: bool,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            scale: 1.0,
            binary: true,
        }
    }
}

/// The animations a file gets: the editable clip (written exactly or baked) and imported
/// animations (written as they came, channel by channel), in that order.
#[derive(Clone, Debug, Default)]
pub struct Animations<'a> {
    /// The editable clip, if any.
    pub clip: Option<&'a Clip>,
    /// Imported animations.
    pub imported: Vec<&'a ImportedAnimation>,
}

impl<'a> Animations<'a> {
    /// Everything `doc` holds: its clip and every imported animation, except one named like the
    /// clip (the clip is then that animation made editable, and is written in its place).
    pub fn all_of(doc: &'a Document) -> Animations<'a> {
        let clip = doc.clip.as_ref().filter(|c| c.has_keys());
        let imported = doc
            .animations
            .iter()
            .filter(|a| clip.is_none_or(|c| c.name != a.name))
            .collect();
        Animations { clip, imported }
    }

    /// The names of the animations, in file order.
    pub fn names(&self) -> Vec<&'a str> {
        let mut names: Vec<&str> = self.clip.iter().map(|c| c.name.as_str()).collect();
        names.extend(self.imported.iter().map(|a| a.name.as_str()));
        names
    }
}

/// Why a document could not be written as glTF.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// The length scale is zero, negative or not finite.
    #[error("scale {0} is not a positive number")]
    Scale(f32),
    /// The clip does not fit the document's skeleton.
    #[error("the clip was made for another skeleton")]
    ForeignClip,
    /// A mesh's skin refers to a bone the skeleton does not have.
    #[error("mesh {mesh} '{name}': its skin names a bone the skeleton does not have")]
    SkinBone {
        /// The mesh's index in the document.
        mesh: usize,
        /// The mesh's name.
        name: String,
    },
    /// The clip spans more frames than ossa handles.
    #[error("{0}")]
    TooManyFrames(#[from] ossa_model::animation::TooManyFrames),
    /// Baking the clip would write more values than a glTF file ossa reads may hold.
    #[error(
        "baking the clip writes {values} values ({frames} frames), more than the limit of {limit}; shorten the clip or lower its frame rate"
    )]
    TooManyValues {
        /// Values the baked channels would hold.
        values: usize,
        /// Frames sampled.
        frames: usize,
        /// The most a file may hold (what the importer reads).
        limit: usize,
    },
    /// A bug in the writer.
    #[error("internal: {0}")]
    Internal(String),
}

/// Writes `doc` (skeleton, meshes and `clip`) to `path`; `.glb` is binary, `.gltf` JSON.
pub fn save(doc: &Document, clip: Option<&Clip>, path: &Path, scale: f32) -> Result<(), IoError> {
    let animations = Animations {
        clip,
        imported: Vec::new(),
    };
    save_animations(doc, &animations, path, scale)
}

/// Writes `doc` (skeleton, meshes) and `animations` to `path`; `.glb` is binary, `.gltf` JSON.
pub fn save_animations(
    doc: &Document,
    animations: &Animations,
    path: &Path,
    scale: f32,
) -> Result<(), IoError> {
    let source = path.display().to_string();
    let ext = crate::extension_of(path);
    let binary = match ext.as_str() {
        "glb" => true,
        "gltf" => false,
        _ => {
            return Err(IoError::new(
                &source,
                format!("not a glTF file name (.glb or .gltf): '.{ext}'"),
            ));
        }
    };
    let bytes = export_animations(doc, animations, ExportOptions { scale, binary })
        .map_err(|e| IoError::new(&source, e.to_string()))?;
    crate::project::write_atomic(path, &bytes)
}

/// The bytes of a glTF file holding `doc` and `clip`.
pub fn export(
    doc: &Document,
    clip: Option<&Clip>,
    options: ExportOptions,
) -> Result<Vec<u8>, ExportError> {
    let animations = Animations {
        clip,
        imported: Vec::new(),
    };
    export_animations(doc, &animations, options)
}

/// The bytes of a glTF file holding `doc` and `animations`.
pub fn export_animations(
    doc: &Document,
    animations: &Animations,
    options: ExportOptions,
) -> Result<Vec<u8>, ExportError> {
    if !(options.scale.is_finite() && options.scale > 0.0) {
        return Err(ExportError::Scale(options.scale));
    }
    let clip = animations.clip;
    if let Some(c) = clip
        && !c.fits(&doc.skeleton)
    {
        return Err(ExportError::ForeignClip);
    }
    let mut w = Writer::new(options.scale);
    let mut nodes = nodes::skeleton_nodes(&doc.skeleton, options.scale);
    let mut roots: Vec<usize> = (0..doc.skeleton.len())
        .filter(|&b| doc.skeleton.bones()[b].parent.is_none())
        .collect();
    // ossa's own description needs lengths as they are in the document.
    let described = options.scale == 1.0;
    if described {
        ossa_extras::describe_bones(doc, &mut nodes);
    }
    let written = meshes::write_meshes(&mut w, doc, &mut nodes, &mut roots, described)?;
    let mut written_animations = Vec::new();
    if let Some(clip) = clip.filter(|c| c.has_keys()) {
        let motion = Motion {
            skeleton: &doc.skeleton,
            base: &doc.pose,
            clip,
            scale: options.scale,
        };
        let mut animation = animation::write_animation(&mut w, motion)?;
        if described {
            animation.extras = Some(ossa_extras::describe_clip(doc, clip));
        }
        if !animation.channels.is_empty() {
            written_animations.push(animation);
        }
    }
    for a in &animations.imported {
        let animation = imported::write_imported(&mut w, a, doc.skeleton.len())?;
        if !animation.channels.is_empty() {
            written_animations.push(animation);
        }
    }
    let mut scene = json!({"name": doc.name, "nodes": roots});
    if described {
        scene["extras"] = ossa_extras::describe_scene(doc);
    }
    w.align();
    let root = json::Root {
        asset: json!({"version": "2.0", "generator": concat!("ossa ", env!("CARGO_PKG_VERSION"))}),
        scene: 0,
        scenes: json!([scene]),
        nodes,
        meshes: written.meshes,
        skins: written.skins,
        animations: written_animations,
        accessors: std::mem::take(&mut w.accessors),
        buffer_views: std::mem::take(&mut w.views),
        buffers: buffer(&w.bin, options.binary),
    };
    let text = serde_json::to_vec(&root).map_err(|e| ExportError::Internal(e.to_string()))?;
    Ok(if options.binary {
        container::join_glb(text, w.bin)
    } else {
        text
    })
}

/// The `buffers` list declaring `bin` (none when it is empty): the GLB binary chunk, or a
/// base64 data URI.
fn buffer(bin: &[u8], binary: bool) -> Option<Value> {
    if bin.is_empty() {
        return None;
    }
    let buffer = if binary {
        json!({"byteLength": bin.len()})
    } else {
        json!({"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64::encode(bin))})
    };
    Some(json!([buffer]))
}
