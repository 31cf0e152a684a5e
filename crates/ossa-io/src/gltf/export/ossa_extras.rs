//! ossa's own description of the rig, written where glTF has no word for it, as `extras.ossa`
//! objects other tools ignore: per bone node the joint (kind, axis, limits, chart, rest, joint
//! frame, tail); on the scene the document name, end effectors, pins and pose; on the clip's
//! animation the clip itself (keys, interpolation, handles). Mesh nodes say which bone they
//! belong to (see `meshes`). The importer reads these back, so ossa → glTF → ossa is exact.

use serde_json::{Value, json};

use glam::Quat;

use super::json::{BoneDescription, ClipExtras, Extras, Node, NodeExtras};
use ossa_model::animation::{Clip, ClipFile};
use ossa_model::document::Document;

/// The key of ossa's object inside `extras`.
pub(super) const KEY: &str = "ossa";

/// `{"ossa": value}`, the `extras` of an object.
pub(super) fn extras(value: Value) -> Value {
    json!({ KEY: value })
}

/// Adds each bone's description to its node (`nodes[b]` is bone `b`'s node).
pub(super) fn describe_bones(doc: &Document, nodes: &mut [Node]) {
    for (bone, node) in doc.skeleton.bones().iter().zip(nodes.iter_mut()) {
        // The node's own name, place in the tree and scale are what the importer reads.
        let offset = bone.offset.to_array();
        let (w, x, y, z) = (
            bone.pre_rotation.w,
            bone.pre_rotation.x,
            bone.pre_rotation.y,
            bone.pre_rotation.z,
        );
        let description = BoneDescription {
            offset: (offset != node.translation.unwrap_or_default()).then_some(offset),
            pre_rotation: (bone.pre_rotation != Quat::IDENTITY).then_some([w, x, y, z]),
            joint: bone.joint.clone(),
            rest: bone.rest.clone(),
            tail: bone.tail.to_array(),
        };
        node.extras = Some(Extras {
            ossa: NodeExtras::Bone(Box::new(description)),
        });
    }
}

/// The scene's description: document name, end effectors, pins and the current pose.
pub(super) fn describe_scene(doc: &Document) -> Value {
    let s = &doc.skeleton;
    let names = |list: &[usize]| -> Vec<String> {
        list.iter()
            .filter_map(|&b| s.bones().get(b).map(|b| b.name.clone()))
            .collect()
    };
    let mut value = json!({
        "name": doc.name,
        "effectors": names(s.effectors()),
        "pins": names(&doc.pins),
    });
    if doc.pose != s.rest_pose() {
        value["pose"] = crate::pose::to_json(s.layout(), &doc.pose);
    }
    extras(value)
}

/// The clip's description, for the extras of the animation it was written as.
pub(super) fn describe_clip(doc: &Document, clip: &Clip) -> Extras<ClipExtras> {
    Extras {
        ossa: ClipExtras {
            clip: ClipFile::from_clip(clip, &doc.skeleton),
        },
    }
}
