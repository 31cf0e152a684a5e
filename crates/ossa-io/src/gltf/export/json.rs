//! The glTF JSON the writer produces, as typed structs serialized straight to text: the lists
//! that grow with the skeleton (nodes, accessors, buffer views, animation channels) never become
//! `serde_json::Value` trees (a 10^5-bone file took seconds and gigabytes that way).

use serde::Serialize;
use serde_json::Value;

use ossa_model::animation::ClipFile;
use ossa_model::joint::Joint;

/// `{"ossa": value}`: the `extras` of an object.
#[derive(Serialize)]
pub(super) struct Extras<T> {
    /// ossa's object.
    pub ossa: T,
}

/// ossa's description of a bone node or a mesh node.
#[derive(Serialize)]
pub(super) enum NodeExtras {
    /// A bone's joint description.
    #[serde(rename = "bone")]
    Bone(Box<BoneDescription>),
    /// A mesh node ossa added for the bone (node) `0`.
    #[serde(rename = "mesh_of")]
    MeshOf(usize),
}

/// What a bone node's own fields cannot say: the joint, its rest coordinates and the tail, and
/// the offset and pre-rotation where they differ from the node's (the name, parent and scale
/// are always the node's).
#[derive(Serialize)]
pub(super) struct BoneDescription {
    /// Joint center in the parent, when not the node's translation (a slider's or free joint's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<[f32; 3]>,
    /// The joint frame's orientation (w, x, y, z), when not the identity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pre_rotation: Option<[f32; 4]>,
    /// The joint.
    pub joint: Joint,
    /// Its rest coordinates.
    pub rest: Vec<f64>,
    /// The bone's end point in its own frame.
    pub tail: [f32; 3],
}

/// A node.
#[derive(Serialize, Default)]
pub(super) struct Node {
    /// The node's name.
    pub name: String,
    /// Translation, when not zero.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub translation: Option<[f32; 3]>,
    /// Rotation (x, y, z, w), when not the identity.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation: Option<[f32; 4]>,
    /// Scale, when not one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<[f32; 3]>,
    /// Child nodes.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub children: Vec<usize>,
    /// The mesh on this node.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<usize>,
    /// The skin of the mesh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skin: Option<usize>,
    /// ossa's description.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extras: Option<Extras<NodeExtras>>,
}

/// A buffer view.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct View {
    /// Always buffer 0.
    pub buffer: usize,
    /// Start in the buffer.
    pub byte_offset: usize,
    /// Length in bytes.
    pub byte_length: usize,
    /// `ARRAY_BUFFER` or `ELEMENT_ARRAY_BUFFER`, when the view holds vertex data.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<u32>,
}

/// An accessor.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct Accessor {
    /// Its buffer view.
    pub buffer_view: usize,
    /// The element component type.
    pub component_type: u32,
    /// Number of elements.
    pub count: usize,
    /// `SCALAR`, `VEC3`, ...
    #[serde(rename = "type")]
    pub ty: &'static str,
    /// Per-component minimum, when required.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min: Option<Vec<f64>>,
    /// Per-component maximum, when required.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max: Option<Vec<f64>>,
}

/// An animation sampler.
#[derive(Serialize)]
pub(super) struct Sampler {
    /// The key times' accessor.
    pub input: usize,
    /// The values' accessor.
    pub output: usize,
    /// `STEP`, `LINEAR` or `CUBICSPLINE`.
    pub interpolation: &'static str,
}

/// What a channel drives.
#[derive(Serialize)]
pub(super) struct Target {
    /// The node.
    pub node: usize,
    /// `translation`, `rotation` or `scale`.
    pub path: &'static str,
}

/// An animation channel.
#[derive(Serialize)]
pub(super) struct Channel {
    /// Its sampler.
    pub sampler: usize,
    /// What it drives.
    pub target: Target,
}

/// ossa's description of the clip an animation was written from.
#[derive(Serialize)]
pub(super) struct ClipExtras {
    /// The clip as the project file stores it.
    pub clip: ClipFile,
}

/// An animation.
#[derive(Serialize)]
pub(super) struct Animation {
    /// Its name.
    pub name: String,
    /// Its samplers.
    pub samplers: Vec<Sampler>,
    /// Its channels.
    pub channels: Vec<Channel>,
    /// The clip it was written from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extras: Option<Extras<ClipExtras>>,
}

/// The file's top level.
#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct Root {
    /// `{"version": "2.0", "generator": ...}`.
    pub asset: Value,
    /// The default scene (0).
    pub scene: usize,
    /// The one scene.
    pub scenes: Value,
    /// Every node.
    pub nodes: Vec<Node>,
    /// Meshes.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<Value>,
    /// Skins.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub skins: Vec<Value>,
    /// Animations.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub animations: Vec<Animation>,
    /// Accessors.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub accessors: Vec<Accessor>,
    /// Buffer views.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub buffer_views: Vec<View>,
    /// The one buffer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub buffers: Option<Value>,
}
