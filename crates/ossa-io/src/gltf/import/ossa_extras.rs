//! ossa's own description of a rig, read back from the `extras.ossa` objects the exporter writes
//! (see `export::ossa_extras`): a bone node's joint, a mesh node's bone, the scene's name,
//! effectors, pins and pose, the clip of an animation, a mesh's skinning method. Each is checked
//! against what plain glTF says (the node's transform, the tree, the animated properties); one
//! that is malformed or disagrees gets a warning naming its node (scene, animation) and plain
//! glTF reading is used for it instead. Files without these extras read as before.

use glam::{Quat, Vec3};
use gltf::json::Root;
use gltf::json::extras::Extras;
use serde::Deserialize;
use serde::de::{DeserializeOwned, IgnoredAny};
use serde_json::Value;

use super::nodes::Animated;
use ossa_model::animation::ClipFile;
use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::skeleton::Bone;
use ossa_model::skinning::SkinningMethod;

/// The key of ossa's object inside `extras`.
const KEY: &str = "ossa";

/// An `extras` object, of which only ossa's key is read.
#[derive(Deserialize)]
struct Holder<T> {
    /// ossa's object.
    #[serde(default = "none")]
    ossa: Option<T>,
}

fn none<T>() -> Option<T> {
    None
}

/// What ossa writes on a bone node: the bone's description.
#[derive(Deserialize)]
struct BoneOssa {
    /// The bone's description.
    #[serde(default)]
    bone: Option<BoneDescription>,
}

/// A bone's description (`export::json::BoneDescription`; older files wrote the whole bone,
/// whose name and parent are ignored here as the node's win). What is left out is the node's.
#[derive(Deserialize)]
struct BoneDescription {
    /// Joint center in the parent, when not the node's translation.
    #[serde(default)]
    offset: Option<Vec3>,
    /// The joint frame's orientation (w, x, y, z), when not the identity.
    #[serde(default)]
    pre_rotation: Option<[f32; 4]>,
    /// Scale, when not the node's.
    #[serde(default)]
    scale: Option<Vec3>,
    /// The joint.
    joint: Joint,
    /// Its rest coordinates.
    rest: Vec<f64>,
    /// The bone's end point in its own frame, when not the one the node tree gives.
    #[serde(default)]
    tail: Option<Vec3>,
}

impl BoneDescription {
    /// The bone it describes, named and placed in the tree like `plain`.
    fn into_bone(self, plain: &Bone) -> Bone {
        Bone {
            name: plain.name.clone(),
            parent: plain.parent,
            offset: self.offset.unwrap_or(plain.offset),
            pre_rotation: self
                .pre_rotation
                .map_or(Quat::IDENTITY, |[w, x, y, z]| Quat::from_xyzw(x, y, z, w)),
            scale: self.scale.unwrap_or(plain.scale),
            joint: self.joint,
            rest: self.rest,
            tail: self.tail.unwrap_or(plain.tail),
        }
    }
}

/// What ossa writes on a mesh node it added: the node whose bone the mesh belongs to (the
/// bone description other nodes carry is skipped, not built).
#[derive(Deserialize)]
struct MeshOssa {
    /// The node whose bone this mesh node belongs to.
    #[serde(default)]
    mesh_of: Option<Value>,
}

/// What ossa writes on an animation: the clip it was written from.
#[derive(Deserialize)]
struct AnimationOssa<C> {
    /// The clip.
    #[serde(default = "none")]
    clip: Option<C>,
}

/// ossa's object in `extras`, read straight into `T` (no `Value` tree: a 10^5-node file has
/// 10^5 of them): `Ok(None)` when there is none (or `extras` is not an object, which is
/// another tool's business), `Err` when it is malformed.
fn ossa_typed<T: DeserializeOwned>(extras: &Extras) -> Result<Option<T>, String> {
    let Some(raw) = extras else {
        return Ok(None);
    };
    if !crate::gltf::container::looks_like_json(raw.get().as_bytes()) {
        return Ok(None);
    }
    let holder: Holder<T> = serde_json::from_str(raw.get()).map_err(|e| e.to_string())?;
    Ok(holder.ossa)
}

/// ossa's object in `extras` (see [`ossa_typed`]), which must be an object.
fn ossa_value(extras: &Extras) -> Result<Option<Value>, String> {
    match ossa_typed::<Value>(extras)? {
        Some(v) if !v.is_object() => Err(format!("extras.{KEY} is not an object")),
        v => Ok(v),
    }
}

/// `read(extras)`, with a warning about `place` (made only then) when malformed.
fn or_warn<T>(
    read: Result<Option<T>, String>,
    place: impl FnOnce() -> String,
    warnings: &mut Vec<String>,
) -> Option<T> {
    read.unwrap_or_else(|e| {
        warnings.push(format!(
            "{}: ossa extras are malformed ({e}); read as plain glTF",
            place()
        ));
        None
    })
}

/// For each node, the node whose bone it belongs to when it is a mesh node ossa added
/// (`extras.ossa.mesh_of`): a leaf with a mesh, and for a rigid mesh a child of that node with
/// the identity transform. Such nodes are not bones.
pub(super) fn mesh_owners(
    root: &Root,
    parent: &[Option<usize>],
    warnings: &mut Vec<String>,
) -> Vec<Option<usize>> {
    let n = root.nodes.len();
    let mut owners = vec![None; n];
    for (i, node) in root.nodes.iter().enumerate() {
        // Only a node with a mesh can be one (a bone node's description is not even scanned).
        if node.mesh.is_none() || node.extras.is_none() {
            continue;
        }
        let place = format!("node {i}");
        // A bone node's description is read (and warned about) by `described_bone`.
        let Ok(Some(MeshOssa {
            mesh_of: Some(owner),
        })) = ossa_typed::<MeshOssa>(&node.extras)
        else {
            continue;
        };
        let identity = node.matrix.is_none()
            && node.translation.is_none_or(|t| t == [0.0; 3])
            && node.rotation.is_none_or(|r| r.0 == [0.0, 0.0, 0.0, 1.0])
            && node.scale.is_none_or(|s| s == [1.0; 3]);
        let fits = |j: usize| {
            j < n
                && j != i
                && node.mesh.is_some()
                && node.children.as_ref().is_none_or(Vec::is_empty)
                && (node.skin.is_some() || (parent[i] == Some(j) && identity))
        };
        match owner.as_u64().map(|j| j as usize).filter(|&j| fits(j)) {
            Some(j) => owners[i] = Some(j),
            None => warnings.push(format!(
                "{place}: ossa extras say it is the mesh of node {owner}, which does not fit the node tree; read as plain glTF"
            )),
        }
    }
    // A mesh node cannot own another.
    for i in 0..n {
        if owners[i].is_some_and(|j| owners[j].is_some()) {
            owners[i] = None;
        }
    }
    owners
}

/// The bone node `index` describes in its extras (named and placed like `plain`, its plain
/// glTF reading), when that agrees with the node's transform and animated properties.
pub(super) fn described_bone(
    index: usize,
    node: &gltf::json::Node,
    plain: &Bone,
    animated: Animated,
    warnings: &mut Vec<String>,
) -> Option<Bone> {
    node.extras.as_ref()?;
    // Only a warning needs the place spelled out (10^5 nodes are read without one).
    let place = || format!("node {index} ('{}')", plain.name);
    let description = or_warn(ossa_typed::<BoneOssa>(&node.extras), place, warnings)?.bone?;
    match bone_from(description, plain, animated) {
        Ok(bone) => Some(bone),
        Err(e) => {
            warnings.push(format!("{}: ossa extras {e}; read as plain glTF", place()));
            None
        }
    }
}

/// The described bone, or why it does not fit `plain`.
fn bone_from(
    description: BoneDescription,
    plain: &Bone,
    animated: Animated,
) -> Result<Bone, String> {
    let bone = description.into_bone(plain);
    if bone.rest.len() != bone.joint.dof_count() {
        return Err(format!(
            "give {} rest values for a {} joint",
            bone.rest.len(),
            bone.joint.kind_name()
        ));
    }
    let (r, t) = bone.parent_rotation_translation(&bone.rest);
    let (r0, t0) = plain.parent_rotation_translation(&plain.rest);
    let agrees = (t - t0).length() <= 1e-5 * (1.0 + t0.length())
        && r.dot(r0).abs() >= 1.0 - 1e-6
        && (bone.scale - plain.scale).abs().max_element()
            <= 1e-6 * plain.scale.abs().max(Vec3::ONE).max_element();
    if !agrees {
        return Err("disagree with the node's transform".into());
    }
    let free = matches!(bone.joint, Joint::Free { .. });
    let rotates = free || matches!(bone.joint, Joint::Ball { .. });
    if (animated.translation && !free) || (animated.rotation && !rotates) {
        return Err(format!(
            "describe a {} joint, which cannot take the node's animated {}",
            bone.joint.kind_name(),
            if animated.translation && !free {
                "translation"
            } else {
                "rotation"
            }
        ));
    }
    Ok(bone)
}

/// What ossa writes on the scene: the document's name, effectors, pins and pose.
#[derive(Deserialize)]
struct SceneOssa {
    /// The document's name.
    #[serde(default)]
    name: Option<String>,
    /// The end effectors' bone names.
    #[serde(default)]
    effectors: Option<Vec<String>>,
    /// The pinned bones' names.
    #[serde(default)]
    pins: Option<Vec<String>>,
    /// The pose, as a pose file's object.
    #[serde(default)]
    pose: Option<Value>,
}

/// Applies the scene's description (name, effectors, pins, pose) to `doc`.
pub(super) fn apply_scene(root: &Root, doc: &mut Document, warnings: &mut Vec<String>) {
    let scene = root
        .scene
        .and_then(|s| root.scenes.get(s.value()))
        .or(root.scenes.first());
    let Some(scene) = scene else {
        return;
    };
    let Some(v) = or_warn(
        ossa_typed::<SceneOssa>(&scene.extras),
        || "scene".into(),
        warnings,
    ) else {
        return;
    };
    let mut warn = |m: String| warnings.push(format!("scene: ossa extras: {m}; ignored"));
    if let Some(name) = v.name {
        doc.name = name;
    }
    if let Some(effectors) = v.effectors
        && let Err(e) = doc.skeleton.set_effectors(&effectors)
    {
        warn(format!("effectors: {e}"));
    }
    if let Some(pins) = v.pins {
        let found: Option<Vec<usize>> = pins.iter().map(|p| doc.skeleton.bone_index(p)).collect();
        match found {
            Some(p) => doc.pins = p,
            None => warn(format!(
                "pins {pins:?} name a bone the skeleton does not have"
            )),
        }
    }
    if let Some(pose) = v.pose {
        let mut q = doc.skeleton.rest_pose();
        match crate::pose::apply_json(&doc.skeleton, &pose, &mut q) {
            Ok(()) => doc.pose = q,
            Err(e) => warn(format!("pose: {e}")),
        }
    }
}

/// The clip each animation's extras hold, parsed (by animation index; an error says how they
/// are malformed). Needs no skeleton, so it runs while the skeleton is built.
pub(super) fn clip_files(root: &Root) -> Vec<(usize, Result<ClipFile, String>)> {
    root.animations
        .iter()
        .enumerate()
        .filter_map(|(a, animation)| {
            match ossa_typed::<AnimationOssa<ClipFile>>(&animation.extras) {
                Ok(o) => o.and_then(|o| o.clip).map(|file| (a, Ok(file))),
                Err(e) => Some((a, Err(e))),
            }
        })
        .collect()
}

/// The first of the parsed `clip_files` that fits `doc`'s skeleton; a warning for each one
/// before it that is malformed or does not fit.
pub(super) fn described_clip(
    clip_files: Vec<(usize, Result<ClipFile, String>)>,
    doc: &Document,
    warnings: &mut Vec<String>,
) -> Option<ossa_model::animation::Clip> {
    for (a, file) in clip_files {
        let result = match file {
            Ok(file) => file
                .into_clip(&doc.skeleton)
                .map_err(|e| format!("do not fit: {e}")),
            Err(e) => Err(format!("are malformed ({e})")),
        };
        match result {
            Ok(clip) => return Some(clip),
            Err(e) => warnings.push(format!(
                "animation {a}: ossa clip extras {e}; read as a plain glTF animation"
            )),
        }
    }
    None
}

/// Whether animation `a` carries an ossa clip (its channels then follow the clip's joints).
pub(super) fn has_clip(animation: &gltf::json::Animation) -> bool {
    ossa_typed::<AnimationOssa<IgnoredAny>>(&animation.extras)
        .ok()
        .flatten()
        .is_some_and(|o| o.clip.is_some())
}

/// The skinning method a mesh's extras name.
pub(super) fn method_of(mesh: &gltf::json::Mesh) -> Option<SkinningMethod> {
    let v = ossa_value(&mesh.extras).ok().flatten()?;
    serde_json::from_value(v.get("method")?.clone()).ok()
}
