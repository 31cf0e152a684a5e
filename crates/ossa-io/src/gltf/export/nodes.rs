//! The skeleton as glTF nodes: one node per bone at its rest transform, children by index.

use glam::{Quat, Vec3};

use super::json::Node;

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
pub(super) fn skeleton_nodes(skeleton: &Skeleton, scale: f32) -> Vec<Node> {
    let mut nodes: Vec<Node> = skeleton
        .bones()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let (t, r, s) = bone_trs(skeleton, i, &b.rest, scale);
            Node {
                name: b.name.clone(),
                translation: (t != Vec3::ZERO).then(|| t.to_array()),
                rotation: (r != Quat::IDENTITY).then(|| r.to_array()),
                scale: (s != Vec3::ONE).then(|| s.to_array()),
                ..Node::default()
            }
        })
        .collect();
    for (i, b) in skeleton.bones().iter().enumerate() {
        if let Some(p) = b.parent {
            nodes[p].children.push(i);
        }
    }
    nodes
}
