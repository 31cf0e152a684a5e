//! The skeleton as glTF nodes: one node per bone at its rest transform, children by index.

use glam::{Quat, Vec3};
use serde_json::{Value, json};

use ossa_model::skeleton::Skeleton;

/// The translation, rotation and scale of `bone`'s node for its coordinates `coords` (lengths
/// scaled).
pub(super) fn bone_trs(
    skeleton: &Skeleton,
    bone: usize,
    coords: &[f64],
    scale: f32,
) -> (Vec3, Quat, Vec3) {
    let b = &skeleton.bones()[bone];
    let t = b.joint.translation(b.offset, coords) * scale;
    let r = (b.pre_rotation.as_dquat() * b.joint.rotation(coords))
        .normalize()
        .as_quat()
        .normalize();
    (t, r, b.scale)
}

/// One node per bone, in bone order, at rest; identity parts are left out.
pub(super) fn skeleton_nodes(skeleton: &Skeleton, scale: f32) -> Vec<Value> {
    let mut nodes = Vec::with_capacity(skeleton.len());
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); skeleton.len()];
    for (i, b) in skeleton.bones().iter().enumerate() {
        if let Some(p) = b.parent {
            children[p].push(i);
        }
    }
    for (i, b) in skeleton.bones().iter().enumerate() {
        let (t, r, s) = bone_trs(skeleton, i, &b.rest, scale);
        let mut node = json!({"name": b.name});
        if t != Vec3::ZERO {
            node["translation"] = json!(t.to_array());
        }
        if r != Quat::IDENTITY {
            node["rotation"] = json!(r.to_array());
        }
        if s != Vec3::ONE {
            node["scale"] = json!(s.to_array());
        }
        if !children[i].is_empty() {
            node["children"] = json!(children[i]);
        }
        nodes.push(node);
    }
    nodes
}
