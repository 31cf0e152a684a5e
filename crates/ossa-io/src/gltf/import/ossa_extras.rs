//! ossa's own description of a rig, read back from the `extras.ossa` objects the exporter writes
//! (see `export::ossa_extras`): a bone node's joint, a mesh node's bone, the scene's name,
//! effectors, pins and pose, the clip of an animation, a mesh's skinning method. Each is checked
//! against what plain glTF says (the node's transform, the tree, the animated properties); one
//! that is malformed or disagrees gets a warning naming its node (scene, animation) and plain
//! glTF reading is used for it instead. Files without these extras read as before.

use glam::Vec3;
use gltf::json::Root;
use gltf::json::extras::Extras;
use serde::Deserialize;
use serde::de::{DeserializeOwned, IgnoredAny};
use serde_json::Value;

use super::nodes::Animated;
use ossa_model::animation::ClipFile;
use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::skeleton::{Bone, Skeleton};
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

/// What ossa writes on a node: a bone's description or the bone a mesh node belongs to.
#[derive(Deserialize)]
struct NodeOssa {
    /// The bone's description.
    #[serde(default)]
    bone: Option<Bone>,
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
    if !raw.get().trim_start().starts_with('{') {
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

/// `read(extras)`, with a warning about `place` when malformed.
fn or_warn<T>(
    read: Result<Option<T>, String>,
    place: &str,
    warnings: &mut Vec<String>,
) -> Option<T> {
    read.unwrap_or_else(|e| {
        warnings.push(format!(
            "{place}: ossa extras are malformed ({e}); read as plain glTF"
        ));
        None
    })
}

/// `ossa_value`, with a warning about `place` when malformed.
fn ossa_or_warn(extras: &Extras, place: &str, warnings: &mut Vec<String>) -> Option<Value> {
    or_warn(ossa_value(extras), place, warnings)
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
        if node.mesh.is_none() && node.extras.is_none() {
            continue;
        }
        let place = format!("node {i}");
        // A bone node's description is read (and warned about) by `described_bone`.
        let Ok(Some(NodeOssa {
            mesh_of: Some(owner),
            ..
        })) = ossa_typed::<NodeOssa>(&node.extras)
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
    let place = format!("node {index} ('{}')", plain.name);
    let description = or_warn(ossa_typed::<NodeOssa>(&node.extras), &place, warnings)?.bone?;
    match bone_from(description, plain, animated) {
        Ok(bone) => Some(bone),
        Err(e) => {
            warnings.push(format!("{place}: ossa extras {e}; read as plain glTF"));
            None
        }
    }
}

/// The described bone, or why it does not fit `plain`.
fn bone_from(mut bone: Bone, plain: &Bone, animated: Animated) -> Result<Bone, String> {
    // The node's name and place in the tree win over what the description says.
    bone.name.clone_from(&plain.name);
    bone.parent = plain.parent;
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

/// Applies the scene's description (name, effectors, pins, pose) to `doc`.
pub(super) fn apply_scene(root: &Root, doc: &mut Document, warnings: &mut Vec<String>) {
    let scene = root
        .scene
        .and_then(|s| root.scenes.get(s.value()))
        .or(root.scenes.first());
    let Some(v) = scene.and_then(|s| ossa_or_warn(&s.extras, "scene", warnings)) else {
        return;
    };
    let mut warn = |m: String| warnings.push(format!("scene: ossa extras: {m}; ignored"));
    if let Some(name) = v.get("name").and_then(Value::as_str) {
        doc.name = name.to_string();
    }
    let names = |key: &str| -> Option<Vec<String>> {
        v.get(key)?
            .as_array()?
            .iter()
            .map(|n| n.as_str().map(str::to_string))
            .collect()
    };
    let current: Vec<&str> = doc
        .skeleton
        .effectors()
        .iter()
        .map(|&e| doc.skeleton.bones()[e].name.as_str())
        .collect();
    // Rebuilding the skeleton only to set the effectors it has is most of a large file's load.
    if let Some(effectors) = names("effectors").filter(|e| *e != current) {
        match Skeleton::with_effectors(doc.skeleton.bones().to_vec(), &effectors) {
            Ok(s) => doc.skeleton = s,
            Err(e) => warn(format!("effectors: {e}")),
        }
    }
    if let Some(pins) = names("pins") {
        let found: Option<Vec<usize>> = pins.iter().map(|p| doc.skeleton.bone_index(p)).collect();
        match found {
            Some(p) => doc.pins = p,
            None => warn(format!(
                "pins {pins:?} name a bone the skeleton does not have"
            )),
        }
    }
    if let Some(pose) = v.get("pose") {
        let mut q = doc.skeleton.rest_pose();
        match crate::pose::apply_json(&doc.skeleton, pose, &mut q) {
            Ok(()) => doc.pose = q,
            Err(e) => warn(format!("pose: {e}")),
        }
    }
}

/// The first clip an animation describes that fits `doc`'s skeleton.
pub(super) fn described_clip(
    root: &Root,
    doc: &Document,
    warnings: &mut Vec<String>,
) -> Option<ossa_model::animation::Clip> {
    for (a, animation) in root.animations.iter().enumerate() {
        if !has_clip(animation) {
            continue;
        }
        let place = format!("animation {a}");
        let result = ossa_typed::<AnimationOssa<ClipFile>>(&animation.extras)
            .map_err(|e| format!("are malformed ({e})"))
            .and_then(|o| {
                let file = o.and_then(|o| o.clip).ok_or("have no clip")?;
                file.to_clip(&doc.skeleton)
                    .map_err(|e| format!("do not fit: {e}"))
            });
        match result {
            Ok(clip) => return Some(clip),
            Err(e) => warnings.push(format!(
                "{place}: ossa clip extras {e}; read as a plain glTF animation"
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
