//! The node hierarchy of the default scene becomes the skeleton: one bone per node, depth-first
//! from the scene roots, named by the node's name (`node<INDEX>` when unnamed, made unique).
//! Node TRS (or a decomposed matrix) is the rest transform; the joint is chosen by this rule:
//! - scene roots and nodes whose translation is animated: free joint (quaternion chart);
//! - skin joints, nodes with a non-identity rotation and nodes whose rotation is animated: ball
//!   joint (quaternion chart), rest = the node's rotation;
//! - every other node: fixed.
//!
//! So `parent_from_bone = T(t) · R(r) · S(s)`, exactly glTF's local matrix.

use std::collections::HashSet;

use glam::{Mat4, Quat, Vec3};
use gltf::json::Root;

use super::error::ImportError;
use ossa_model::joint::{Chart, Joint};
use ossa_model::skeleton::{Bone, MAX_BONES, Skeleton};

/// Which properties of each node some animation drives.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Animated {
    /// Translation is animated.
    pub translation: bool,
    /// Rotation is animated.
    pub rotation: bool,
}

/// Which properties of each node are animated: by any animation (for the plain joint rule), and
/// by animations other than an ossa clip (what an ossa joint description must be able to take).
pub(super) struct AnimatedNodes {
    /// Over every animation.
    pub all: Vec<Animated>,
    /// Over the animations without an ossa clip in their extras.
    pub plain: Vec<Animated>,
}

/// The skeleton and where each node went.
pub(super) struct SceneGraph {
    /// The skeleton, one bone per node of the default scene.
    pub skeleton: Skeleton,
    /// Bone index of each node (`None` for nodes outside the default scene; a mesh node ossa
    /// added has its owner's bone).
    pub bone_of_node: Vec<Option<usize>>,
    /// The node of each bone.
    pub node_of_bone: Vec<usize>,
}

/// A node's local transform as translation, rotation, scale.
struct Trs {
    translation: Vec3,
    rotation: Quat,
    scale: Vec3,
}

fn node_trs(
    index: usize,
    node: &gltf::json::Node,
    warnings: &mut Vec<String>,
) -> Result<Trs, ImportError> {
    let message = |m: &str| format!("node {index}: {m}");
    let err = |m: &str| ImportError::broken(message(m));
    if let Some(m) = node.matrix {
        if m.iter().any(|v| !v.is_finite()) {
            return Err(err("matrix is not finite"));
        }
        let matrix = Mat4::from_cols_array(&m);
        if matrix.row(3).abs_diff_eq(glam::Vec4::W, 1e-6) {
            let (scale, rotation, translation) = matrix.to_scale_rotation_translation();
            let rebuilt = Mat4::from_scale_rotation_translation(scale, rotation, translation);
            let size = matrix
                .to_cols_array()
                .iter()
                .fold(1.0f32, |a, v| a.max(v.abs()));
            if !rebuilt.abs_diff_eq(matrix, 1e-5 * size) {
                warnings.push(message(
                    "matrix has shear; imported as the nearest translation, rotation and scale",
                ));
            }
            return Ok(Trs {
                translation,
                rotation: rotation.normalize(),
                scale,
            });
        }
        return Err(err("matrix is not affine (last row is not 0 0 0 1)"));
    }
    let translation = Vec3::from(node.translation.unwrap_or([0.0; 3]));
    let [x, y, z, w] = node.rotation.map_or([0.0, 0.0, 0.0, 1.0], |r| r.0);
    let rotation = Quat::from_xyzw(x, y, z, w);
    let scale = Vec3::from(node.scale.unwrap_or([1.0; 3]));
    if !translation.is_finite() {
        return Err(err("translation is not finite"));
    }
    if !scale.is_finite() {
        return Err(err("scale is not finite"));
    }
    if !rotation.is_finite() || rotation.length() < 1e-6 {
        return Err(err("rotation is not a finite, non-zero quaternion"));
    }
    if (rotation.length() - 1.0).abs() > 1e-3 {
        warnings.push(message("rotation is not a unit quaternion; normalized"));
    }
    Ok(Trs {
        translation,
        rotation: rotation.normalize(),
        scale,
    })
}

/// Parent of each node, checking that no node has two parents or is its own child.
fn parents(root: &Root) -> Result<Vec<Option<usize>>, ImportError> {
    let n = root.nodes.len();
    let mut parent = vec![None; n];
    for (p, node) in root.nodes.iter().enumerate() {
        for child in node.children.iter().flatten() {
            let c = child.value();
            if c >= n {
                return Err(ImportError::broken(format!(
                    "node {p}: child {c} does not exist (the file has {n} nodes)"
                )));
            }
            if c == p {
                return Err(ImportError::broken(format!("node {p}: is its own child")));
            }
            if let Some(q) = parent[c] {
                return Err(ImportError::broken(format!(
                    "node {c}: has two parents (nodes {q} and {p})"
                )));
            }
            parent[c] = Some(p);
        }
    }
    Ok(parent)
}

/// The root nodes of the default scene (`scene`, else the first scene, else every node without a
/// parent).
fn scene_roots(
    root: &Root,
    parent: &[Option<usize>],
    warnings: &mut Vec<String>,
) -> Result<Vec<usize>, ImportError> {
    let scene = match root.scene {
        Some(s) => Some(root.scenes.get(s.value()).ok_or_else(|| {
            ImportError::broken(format!(
                "scene {} does not exist (the file has {})",
                s.value(),
                root.scenes.len()
            ))
        })?),
        None => root.scenes.first(),
    };
    let Some(scene) = scene else {
        return Ok((0..root.nodes.len())
            .filter(|&i| parent[i].is_none())
            .collect());
    };
    if root.scenes.len() > 1 {
        warnings.push(format!(
            "the file has {} scenes; only the default scene is imported",
            root.scenes.len()
        ));
    }
    let mut roots = Vec::with_capacity(scene.nodes.len().min(root.nodes.len()));
    let mut listed = vec![false; root.nodes.len()];
    for node in &scene.nodes {
        let i = node.value();
        if i >= root.nodes.len() {
            return Err(ImportError::broken(format!(
                "scene: node {i} does not exist (the file has {} nodes)",
                root.nodes.len()
            )));
        }
        if let Some(p) = parent[i] {
            return Err(ImportError::broken(format!(
                "scene: node {i} is listed as a root but is a child of node {p}"
            )));
        }
        if std::mem::replace(&mut listed[i], true) {
            return Err(ImportError::broken(format!(
                "scene: node {i} is listed twice"
            )));
        }
        roots.push(i);
    }
    Ok(roots)
}

/// A unique bone name for node `index`.
fn unique_name(index: usize, node: &gltf::json::Node, used: &mut HashSet<String>) -> String {
    let base = node
        .name
        .as_deref()
        .filter(|n| !n.is_empty())
        .map_or_else(|| format!("node{index}"), str::to_string);
    let mut name = base.clone();
    let mut k = 1;
    while used.contains(&name) {
        name = if k == 1 {
            format!("{base}_{index}")
        } else {
            format!("{base}_{index}_{k}")
        };
        k += 1;
    }
    used.insert(name.clone());
    name
}

/// The bone name of each node in `order`: skin joints first keep their node names (the `fk`
/// contract lists them so), then the other nodes (meshes, cameras, groups) take theirs where
/// still free and a `_INDEX` suffix where not.
fn bone_names(root: &Root, order: &[usize], skin_joints: &HashSet<usize>) -> Vec<String> {
    let mut used = HashSet::with_capacity(order.len());
    let mut names = vec![String::new(); order.len()];
    for joints_first in [true, false] {
        for (b, &i) in order.iter().enumerate() {
            if skin_joints.contains(&i) == joints_first {
                names[b] = unique_name(i, &root.nodes[i], &mut used);
            }
        }
    }
    names
}

/// Builds the skeleton of the default scene. `animated[node]` says which properties are
/// animated; `skin_joints` holds every node that is a joint of some skin.
pub(super) fn build(
    root: &Root,
    animated: &AnimatedNodes,
    skin_joints: &HashSet<usize>,
    warnings: &mut Vec<String>,
) -> Result<SceneGraph, ImportError> {
    check_node_count(root)?;
    let parent = parents(root)?;
    let roots = scene_roots(root, &parent, warnings)?;
    if roots.is_empty() {
        return Err(ImportError::broken("the default scene has no nodes"));
    }
    let owners = super::ossa_extras::mesh_owners(root, &parent, warnings);
    let (order, mut bone_of_node, attached) = depth_first(root, &roots, &owners)?;
    let outside = root.nodes.len() - order.len() - attached.len();
    if outside > 0 {
        warnings.push(format!(
            "{outside} node(s) outside the default scene are not imported"
        ));
    }
    let mut trs = Vec::with_capacity(order.len());
    for &i in &order {
        trs.push(node_trs(i, &root.nodes[i], warnings)?);
    }
    let names = bone_names(root, &order, skin_joints);
    let mut bones: Vec<Bone> = Vec::with_capacity(order.len());
    let mut described: Vec<Option<Bone>> = Vec::with_capacity(order.len());
    for (b, &i) in order.iter().enumerate() {
        let node = &root.nodes[i];
        let parent_bone = parent[i].and_then(|p| bone_of_node[p]);
        let is_animated = animated.all.get(i).copied().unwrap_or_default();
        let joint = joint_of(&trs[b], parent_bone, is_animated, skin_joints.contains(&i));
        let rest = rest_of(&joint, &trs[b]);
        let first_child = node
            .children
            .iter()
            .flatten()
            .next()
            .and_then(|c| bone_of_node[c.value()]);
        let tail = tail_of(&trs, b, first_child, parent_bone.map(|p| &bones[p]));
        let plain = Bone {
            name: names[b].clone(),
            parent: parent_bone,
            offset: trs[b].translation,
            pre_rotation: Quat::IDENTITY,
            scale: trs[b].scale,
            joint,
            rest,
            tail,
        };
        let plain_animated = animated.plain.get(i).copied().unwrap_or_default();
        described.push(super::ossa_extras::described_bone(
            i,
            node,
            &plain,
            plain_animated,
            warnings,
        ));
        bones.push(plain);
    }
    for &i in &attached {
        bone_of_node[i] = owners[i].and_then(|j| bone_of_node[j]);
    }
    let effectors = skin_leaves(root, &order, skin_joints, &bones);
    let skeleton = with_descriptions(bones, described, &effectors, warnings)?;
    Ok(SceneGraph {
        skeleton,
        bone_of_node,
        node_of_bone: order,
    })
}

/// Refuses a file without nodes or with more than [`MAX_BONES`].
fn check_node_count(root: &Root) -> Result<(), ImportError> {
    if root.nodes.is_empty() {
        return Err(ImportError::broken("the file has no nodes"));
    }
    if root.nodes.len() > MAX_BONES {
        return Err(ImportError::broken(format!(
            "the file has {} nodes, more than the limit of {MAX_BONES} bones",
            root.nodes.len()
        )));
    }
    Ok(())
}

/// The end effectors: the names of the skins' leaf joints (hands, feet, head of a character);
/// bone `b` is node `order[b]`.
fn skin_leaves(
    root: &Root,
    order: &[usize],
    skin_joints: &HashSet<usize>,
    bones: &[Bone],
) -> Vec<String> {
    order
        .iter()
        .enumerate()
        .filter(|(_, i)| {
            skin_joints.contains(i) && root.nodes[**i].children.as_ref().is_none_or(Vec::is_empty)
        })
        .map(|(b, _)| bones[b].name.clone())
        .collect()
}

/// The skeleton of `plain` bones with each bone's ossa description (where there is one) in its
/// place; when the described bones do not make a valid skeleton, a warning and the plain one.
fn with_descriptions(
    plain: Vec<Bone>,
    described: Vec<Option<Bone>>,
    effectors: &[String],
    warnings: &mut Vec<String>,
) -> Result<Skeleton, ImportError> {
    if described.iter().any(Option::is_some) {
        let bones: Vec<Bone> = plain
            .iter()
            .zip(described)
            .map(|(p, d)| d.unwrap_or_else(|| p.clone()))
            .collect();
        match Skeleton::with_effectors(bones, effectors) {
            Ok(s) => return Ok(s),
            Err(e) => warnings.push(format!(
                "ossa extras: {e}; the skeleton is read as plain glTF"
            )),
        }
    }
    Skeleton::with_effectors(plain, effectors)
        .map_err(|e| ImportError::broken(format!("skeleton: {e}")))
}

/// The nodes reachable from `roots`, depth first (children in file order), each node's place in
/// that order (its bone), and the reached nodes `owners` attaches to another node's bone (mesh
/// nodes ossa added), which are left out of the order.
type DepthFirst = (Vec<usize>, Vec<Option<usize>>, Vec<usize>);

/// See [`DepthFirst`].
fn depth_first(
    root: &Root,
    roots: &[usize],
    owners: &[Option<usize>],
) -> Result<DepthFirst, ImportError> {
    let mut order = Vec::with_capacity(root.nodes.len());
    let mut bone_of_node = vec![None; root.nodes.len()];
    let mut attached = Vec::new();
    let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
    while let Some(i) = stack.pop() {
        if bone_of_node[i].is_some() {
            return Err(ImportError::broken(format!(
                "node {i}: reached twice (the node hierarchy has a cycle)"
            )));
        }
        if owners.get(i).is_some_and(Option::is_some) {
            attached.push(i);
            continue;
        }
        bone_of_node[i] = Some(order.len());
        order.push(i);
        stack.extend(
            root.nodes[i]
                .children
                .iter()
                .flatten()
                .rev()
                .map(|c| c.value()),
        );
    }
    Ok((order, bone_of_node, attached))
}

/// The joint of a node by the rule in the module docs.
fn joint_of(trs: &Trs, parent_bone: Option<usize>, animated: Animated, skin_joint: bool) -> Joint {
    if parent_bone.is_none() || animated.translation {
        Joint::Free {
            chart: Chart::Quaternion,
        }
    } else if skin_joint || animated.rotation || trs.rotation != Quat::IDENTITY {
        Joint::Ball {
            chart: Chart::Quaternion,
            limits: Default::default(),
        }
    } else {
        Joint::Fixed
    }
}

/// The rest coordinates of `joint` that reproduce the node's `trs`.
fn rest_of(joint: &Joint, trs: &Trs) -> Vec<f64> {
    let r = trs.rotation.as_dquat();
    match joint {
        Joint::Free { .. } => vec![
            f64::from(trs.translation.x),
            f64::from(trs.translation.y),
            f64::from(trs.translation.z),
            r.w,
            r.x,
            r.y,
            r.z,
        ],
        Joint::Ball { .. } => vec![r.w, r.x, r.y, r.z],
        _ => Vec::new(),
    }
}

/// The tail of bone `b` (node transforms `trs` in bone order): towards its first child, else
/// continuing its parent's direction at half the length.
fn tail_of(trs: &[Trs], b: usize, first_child: Option<usize>, parent: Option<&Bone>) -> Vec3 {
    let t = &trs[b];
    match (first_child, parent) {
        (Some(c), _) => trs[c].translation,
        (None, Some(p)) if p.tail != Vec3::ZERO && t.scale.min_element().abs() > 1e-12 => {
            t.rotation.inverse() * p.tail * 0.5 / t.scale
        }
        _ => Vec3::ZERO,
    }
}
