//! The node hierarchy becomes the skeleton: one bone per node under ufbx's root, depth first,
//! named by the node (`node<ID>` when unnamed, made unique). Each bone's `parent_from_bone` is
//! the node's local `T · R · S` as ufbx normalised it. Joints:
//! - top-level nodes and nodes whose translation some stack animates: free (Euler chart in the
//!   node's rotation order, quaternion for `Spheric`);
//! - limb nodes, skin-cluster nodes and nodes whose rotation some stack animates: ball in the
//!   node's own Euler order;
//! - other nodes (meshes, groups): fixed, their rotation in the pre-rotation.
//!
//! A rotating joint's pre-rotation is the part of the node's rotation that is not its Euler
//! angles (FBX's pre-rotation, and post-rotation where there is one), so the rest coordinates
//! are the node's own Euler angles (`Lcl Rotation`).

use std::collections::HashSet;

use glam::{DQuat, Vec3};
use ossa_model::joint::{Chart, Joint};
use ossa_model::skeleton::{Bone, MAX_BONES, Skeleton};

use super::animations::Animated;
use super::convert::{chart_of, dquat, dvec3, euler_coords, vec3};

/// The skeleton and where each node went.
pub(super) struct Rig {
    /// One bone per node below the root.
    pub skeleton: Skeleton,
    /// The bone of each node (`typed_id`); `None` for ufbx's root.
    pub bone_of_node: Vec<Option<usize>>,
}

/// The nodes below the root, depth first (children in file order).
fn depth_first(scene: &ufbx::Scene) -> Result<Vec<usize>, String> {
    let n = scene.nodes.len();
    let root = scene.root_node.element.typed_id as usize;
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<usize> = vec![root];
    while let Some(i) = stack.pop() {
        let node = scene
            .nodes
            .get(i)
            .ok_or("a node refers to a node that does not exist")?;
        if std::mem::replace(&mut seen[i], true) {
            return Err(format!(
                "node {i}: reached twice (the hierarchy has a cycle)"
            ));
        }
        if i != root {
            order.push(i);
        }
        stack.extend(
            node.children
                .iter()
                .rev()
                .map(|c| c.element.typed_id as usize),
        );
    }
    Ok(order)
}

/// A unique bone name for `node`.
fn unique_name(node: &ufbx::Node, used: &mut HashSet<String>) -> String {
    let name: &str = &node.element.name;
    let base = if name.is_empty() {
        format!("node{}", node.element.typed_id)
    } else {
        name.to_string()
    };
    let mut name = base.clone();
    let mut k = 1;
    while used.contains(&name) {
        name = format!("{base}_{k}");
        k += 1;
    }
    used.insert(name.clone());
    name
}

/// The joint of `node` by the rule in the module docs.
fn joint_of(node: &ufbx::Node, top: bool, animated: Animated, skin_joint: bool) -> Joint {
    let chart = chart_of(node.rotation_order);
    let limb = node.attrib_type == ufbx::ElementType::Bone;
    if top || animated.translation {
        Joint::Free { chart }
    } else if animated.rotation || limb || skin_joint {
        Joint::Ball {
            chart,
            limits: Default::default(),
        }
    } else {
        Joint::Fixed
    }
}

/// The pre-rotation and the joint's rest rotation coordinates of a node whose local rotation
/// is `rotation`: the Euler angles are the node's own (`euler_rotation`, degrees) and the
/// pre-rotation the rest, `rotation = pre · R(angles)`.
fn split_rotation(node: &ufbx::Node, chart: Chart, rotation: DQuat) -> (DQuat, Vec<f64>) {
    let mut coords = vec![0.0; chart.len()];
    if let Chart::Euler { .. } = chart {
        let angles = dvec3(node.euler_rotation) * std::f64::consts::PI / 180.0;
        if angles.is_finite() {
            let euler = euler_coords(chart, angles.to_array());
            let pre = rotation * chart.to_quat(&euler).inverse();
            coords.copy_from_slice(&euler);
            return (pre.normalize(), coords);
        }
    }
    chart.from_quat_nearest(rotation, chart.identity_coords(), &mut coords);
    (DQuat::IDENTITY, coords)
}

/// The bone of `node` (`parent`: its parent's bone).
fn bone_of(
    node: &ufbx::Node,
    name: String,
    parent: Option<usize>,
    joint: Joint,
) -> Result<Bone, String> {
    let t = &node.local_transform;
    let (translation, rotation, scale) = (vec3(t.translation), dquat(t.rotation), vec3(t.scale));
    if !translation.is_finite() || !scale.is_finite() {
        return Err(format!("node '{name}': transform is not finite"));
    }
    let (pre, rest) = match &joint {
        Joint::Free { chart } => {
            let (pre, coords) = split_rotation(node, *chart, rotation);
            let mut rest = translation.as_dvec3().to_array().to_vec();
            rest.extend(coords);
            (pre, rest)
        }
        Joint::Ball { chart, .. } => split_rotation(node, *chart, rotation),
        _ => (rotation, Vec::new()),
    };
    Ok(Bone {
        name,
        parent,
        offset: translation,
        pre_rotation: pre.as_quat().normalize(),
        scale,
        joint,
        rest,
        tail: Vec3::ZERO,
    })
}

/// Builds the skeleton of `scene`; `animated[node]` says what the stacks animate.
pub(super) fn build(
    scene: &ufbx::Scene,
    animated: &[Animated],
    warnings: &mut Vec<String>,
) -> Result<Rig, String> {
    if scene.nodes.len() > MAX_BONES {
        return Err(format!(
            "the file has {} nodes, more than the limit of {MAX_BONES} bones",
            scene.nodes.len()
        ));
    }
    let order = depth_first(scene)?;
    if order.is_empty() {
        return Err("the file has no nodes".to_string());
    }
    let skin_joints: HashSet<usize> = scene
        .skin_clusters
        .iter()
        .filter_map(|c| c.bone_node.as_ref().map(|n| n.element.typed_id as usize))
        .collect();
    let mut bone_of_node = vec![None; scene.nodes.len()];
    let mut used = HashSet::with_capacity(order.len());
    let mut bones: Vec<Bone> = Vec::with_capacity(order.len());
    for &i in &order {
        let node = &scene.nodes[i];
        let parent = node.parent.as_ref().and_then(|p| {
            bone_of_node
                .get(p.element.typed_id as usize)
                .copied()
                .flatten()
        });
        let a = animated.get(i).copied().unwrap_or_default();
        let joint = joint_of(node, parent.is_none(), a, skin_joints.contains(&i));
        let name = unique_name(node, &mut used);
        bone_of_node[i] = Some(bones.len());
        bones.push(bone_of(node, name, parent, joint)?);
    }
    set_tails(&mut bones);
    if scene
        .nodes
        .iter()
        .any(|n| n.inherit_mode != ufbx::InheritMode::Normal)
    {
        warnings.push(
            "some nodes inherit their parent's scale in an FBX way ossa does not model; they follow glTF's rule"
                .to_string(),
        );
    }
    let effectors = leaves(&bones, &order, &skin_joints);
    let skeleton =
        Skeleton::with_effectors(bones, &effectors).map_err(|e| format!("skeleton: {e}"))?;
    Ok(Rig {
        skeleton,
        bone_of_node,
    })
}

/// Each bone's tail: towards its first child; a leaf continues its parent's direction at half
/// its length (zero at a root leaf).
fn set_tails(bones: &mut [Bone]) {
    for b in 1..bones.len() {
        if let Some(p) = bones[b].parent.filter(|&p| p + 1 == b) {
            bones[p].tail = bones[b].offset;
        }
    }
    for b in 0..bones.len() {
        let has_child = bones.get(b + 1).is_some_and(|c| c.parent == Some(b));
        let Some(p) = bones[b].parent.filter(|_| !has_child) else {
            continue;
        };
        let linear = bones[b].parent_from_bone(&bones[b].rest).matrix3;
        if linear.determinant().abs() > 1e-12 {
            bones[b].tail = linear.inverse() * bones[p].tail * 0.5;
        }
    }
}

/// The names of the leaf skin joints (leaf nodes when nothing is skinned): the end effectors.
fn leaves(bones: &[Bone], order: &[usize], skin_joints: &HashSet<usize>) -> Vec<String> {
    let leaf = |b: usize| bones.get(b + 1).is_none_or(|c| c.parent != Some(b));
    let joint = |b: usize| skin_joints.is_empty() || skin_joints.contains(&order[b]);
    (0..bones.len())
        .filter(|&b| leaf(b) && joint(b) && bones[b].parent.is_some())
        .map(|b| bones[b].name.clone())
        .collect()
}
