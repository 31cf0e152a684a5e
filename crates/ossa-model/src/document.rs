//! The document the editor and the CLI work on: a skeleton, its current pose q, and what the
//! user attached to it (pinned bones). Files turn into documents in `io`.

use super::skeleton::Skeleton;

/// A rig being edited: the skeleton, the current pose, and per-document editing state.
#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    /// Display name (the file stem or the built-in rig's name).
    pub name: String,
    /// The skeleton and its coordinate layout.
    pub skeleton: Skeleton,
    /// The current pose q (`skeleton.layout().len()` values).
    pub pose: Vec<f64>,
    /// Bones whose world position IK holds fixed.
    pub pins: Vec<usize>,
    /// Meshes bound to the skeleton (imported, or a built-in rig's body).
    pub meshes: Vec<super::mesh::SkinnedMesh>,
    /// Animations imported with the file (glTF), sampled by `--anim`/`--time`.
    pub animations: Vec<super::animation::imported::ImportedAnimation>,
    /// Where `meshes` and `animations` come from (`builtin:NAME` or a glTF or FBX file's path): the
    /// project file stores this reference, not the geometry, and loads them from it again.
    pub mesh_source: Option<String>,
    /// What the importer skipped or repaired (unsupported features), one line each.
    pub warnings: Vec<String>,
    /// The authored animation t ↦ q (keyframes), if any; saved in the project file.
    pub clip: Option<super::animation::Clip>,
    /// The current time on the clip's timeline, seconds (not saved).
    pub time: f64,
    /// The imported animation (index into `animations`) the timeline plays as it is, instead of
    /// `clip`; `None` shows the clip. Not saved; choosing one does not modify the document.
    pub shown_animation: Option<usize>,
    /// The IK layer: targets (pins, limb ends) that hold while the clip plays or is scrubbed.
    pub ik_layer: super::ik::IkLayer,
    /// The pose library: named poses saved in the project.
    pub poses: Vec<super::animation::LibraryPose>,

    /// The glTF node index of each bone, for documents read from glTF (empty otherwise, and
    /// meaningless once bones are added or removed).
    pub source_nodes: Vec<usize>,

    /// How the BVH file this document came from read its position channels (`None` for other
    /// sources); the BVH export writes them the same way.
    pub bvh_positions: Option<PositionChannels>,
    /// The foot plants of the clip and the last cleanup's result; saved in the project file.
    pub plant_track: super::plant_track::PlantTrack,
    /// The axes and unit the document's numbers are in, when a file said they differ from
    /// ossa's (+Y up, metres; FBX files record theirs). `None`: ossa's own. Positions stay in
    /// the file's space; the editor turns the view upright and the glTF export converts
    /// (`ossa_model::space::to_gltf_space`).
    pub space: Option<super::space::FileSpace>,
}

/// How a BVH file's position channels relate to its joints' OFFSETs.
#[derive(Copy, Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PositionChannels {
    /// The channels are added to the OFFSET (three.js, anim_utils files).
    Add,
    /// The channels replace the OFFSET (Blender, bvhio, BVH.py; Bandai Namco and PyMO files).
    Replace,
}

impl PositionChannels {
    /// `add` or `replace`, as the CLI writes it.
    pub fn name(self) -> &'static str {
        match self {
            PositionChannels::Add => "add",
            PositionChannels::Replace => "replace",
        }
    }

    /// Parses `add` or `replace` (any case).
    pub fn parse(text: &str) -> Option<PositionChannels> {
        match text.trim().to_ascii_lowercase().as_str() {
            "add" => Some(PositionChannels::Add),
            "replace" => Some(PositionChannels::Replace),
            _ => None,
        }
    }

    /// The rule for files that do not say: the channels replace the offsets when, over the
    /// `(channel, offset)` pairs of frame 0, they lie nearer the offsets than zero
    /// (Σ|c − o| < Σ|c|); otherwise they are added.
    pub fn detect(pairs: impl IntoIterator<Item = (f64, f64)>) -> PositionChannels {
        let (to_offset, to_zero) = pairs.into_iter().fold((0.0, 0.0), |(a, b), (c, o)| {
            (a + (c - o).abs(), b + c.abs())
        });
        if to_offset < to_zero {
            PositionChannels::Replace
        } else {
            PositionChannels::Add
        }
    }
}

impl Document {
    /// A document showing `skeleton` in its rest pose.
    pub fn new(name: &str, skeleton: Skeleton) -> Document {
        let pose = skeleton.rest_pose();
        Document {
            name: name.to_string(),
            skeleton,
            pose,
            pins: Vec::new(),
            meshes: Vec::new(),
            animations: Vec::new(),
            mesh_source: None,
            warnings: Vec::new(),
            clip: None,
            time: 0.0,
            shown_animation: None,
            ik_layer: super::ik::IkLayer::default(),
            poses: Vec::new(),

            source_nodes: Vec::new(),

            bvh_positions: None,
            plant_track: Default::default(),
            space: None,
        }
    }
}
