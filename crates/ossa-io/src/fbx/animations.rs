//! Animation stacks → [`ImportedAnimation`]s. ufbx bakes each stack (every layer with its
//! weight, FBX's constant, linear and cubic curves, Euler rotations in the node's order) into
//! per-node translation, rotation and scale keys: at the file's frame rate where the curves
//! are not linear, at the file's own keys where they are. Each key is ufbx's exact evaluation
//! of the FBX transform at that time; between keys ossa interpolates linearly (slerp for
//! rotations). Times stay on the file's timeline (seconds).
//!
//! A channel is made where a stack moves a node away from its rest transform; what the
//! stacks animate decides each node's joint (see [`super::skeleton`]).

use glam::{DQuat, DVec3, Vec4};
use ossa_model::animation::imported::{
    AnimationChannel, ChannelTarget, ImportedAnimation, Interpolation,
};

use super::convert::{dquat, dvec3};
use super::scene::{allocator, memory_limit};
use super::skeleton::Rig;

/// The most baked keys accepted over all stacks (a hostile file's curves could ask for more).
const MAX_KEYS: usize = 20_000_000;
/// The frame rate used when the file gives none (or an absurd one).
const DEFAULT_RATE: f64 = 30.0;

/// One stack, baked.
pub(super) struct Bake {
    /// The stack's name.
    pub name: String,
    /// ufbx's baked keys.
    pub baked: ufbx::BakedAnimRoot,
}

/// Which properties of a node some stack animates.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Animated {
    /// The translation moves.
    pub translation: bool,
    /// The rotation moves.
    pub rotation: bool,
}

/// Bakes every animation stack of `scene`.
pub(super) fn bake_all(scene: &ufbx::Scene) -> Result<Vec<Bake>, String> {
    let fps = scene.settings.frames_per_second;
    let rate = if fps.is_finite() && (1.0..=1000.0).contains(&fps) {
        fps
    } else {
        DEFAULT_RATE
    };
    let mut out = Vec::with_capacity(scene.anim_stacks.len());
    let mut keys = 0usize;
    for (s, stack) in scene.anim_stacks.iter().enumerate() {
        let opts = ufbx::BakeOpts {
            temp_allocator: allocator(memory_limit(0)),
            result_allocator: allocator(memory_limit(0)),
            resample_rate: rate,
            key_reduction_enabled: true,
            key_reduction_rotation: true,
            ..Default::default()
        };
        let name: &str = &stack.element.name;
        let name = if name.is_empty() {
            format!("animation{s}")
        } else {
            name.to_string()
        };
        let baked = ufbx::bake_anim(scene, &stack.anim, opts).map_err(|e| {
            format!(
                "animation stack {s} ('{name}'): {}",
                super::scene::describe(&e)
            )
        })?;
        keys = baked.nodes.iter().fold(keys, |k, n| {
            k.saturating_add(n.translation_keys.len() + n.rotation_keys.len() + n.scale_keys.len())
        });
        if keys > MAX_KEYS {
            return Err(format!(
                "the animation stacks bake to more than {MAX_KEYS} keys (stack {s} '{name}')"
            ));
        }
        out.push(Bake { name, baked });
    }
    Ok(out)
}

/// Whether vector keys leave `rest`.
fn vec_moves(keys: &[ufbx::BakedVec3], rest: DVec3) -> bool {
    keys.iter().any(|k| {
        let v = dvec3(k.value);
        (v - rest).abs().max_element() > 1e-6 * (1.0 + rest.abs().max_element())
    })
}

/// Whether rotation keys leave `rest`.
fn quat_moves(keys: &[ufbx::BakedQuat], rest: DQuat) -> bool {
    keys.iter()
        .any(|k| dquat(k.value).dot(rest).abs() < 1.0 - 1e-12)
}

/// The node's rest translation, rotation and scale.
fn rest_of(node: &ufbx::Node) -> (DVec3, DQuat, DVec3) {
    let t = &node.local_transform;
    (dvec3(t.translation), dquat(t.rotation), dvec3(t.scale))
}

/// What the stacks animate, per node (`typed_id`).
pub(super) fn animated_nodes(scene: &ufbx::Scene, bakes: &[Bake]) -> Vec<Animated> {
    let mut out = vec![Animated::default(); scene.nodes.len()];
    for n in bakes.iter().flat_map(|b| b.baked.nodes.iter()) {
        let id = n.typed_id as usize;
        let (Some(node), Some(a)) = (scene.nodes.get(id), out.get_mut(id)) else {
            continue;
        };
        let (t, r, _) = rest_of(node);
        a.translation |= vec_moves(&n.translation_keys, t);
        a.rotation |= quat_moves(&n.rotation_keys, r);
    }
    out
}

/// Key times as f32 seconds with their indices, dropping keys that land on the time before
/// them once in single precision.
fn increasing(times: impl Iterator<Item = f64>) -> (Vec<f32>, Vec<usize>) {
    let (mut out, mut kept) = (Vec::new(), Vec::new());
    for (i, t) in times.enumerate() {
        let t = t as f32;
        if out.last().is_none_or(|&last| t > last) {
            out.push(t);
            kept.push(i);
        }
    }
    (out, kept)
}

/// The channels of one baked node driving `bone`.
fn channels_of(
    node: &ufbx::Node,
    baked: &ufbx::BakedNode,
    bone: usize,
) -> Result<Vec<AnimationChannel>, String> {
    let (t, r, s) = rest_of(node);
    let mut out = Vec::new();
    let vec_channel = |target, keys: &[ufbx::BakedVec3]| {
        let (times, kept) = increasing(keys.iter().map(|k| k.time));
        let values = kept
            .iter()
            .map(|&i| dvec3(keys[i].value).as_vec3().extend(0.0))
            .collect();
        AnimationChannel::new(bone, target, Interpolation::Linear, times, values)
    };
    let name: &str = &node.element.name;
    let err = |e: ossa_model::animation::imported::ChannelError| format!("node '{name}': {e}");
    if vec_moves(&baked.translation_keys, t) {
        out.push(vec_channel(ChannelTarget::Translation, &baked.translation_keys).map_err(err)?);
    }
    if quat_moves(&baked.rotation_keys, r) {
        let keys = &baked.rotation_keys;
        let (times, kept) = increasing(keys.iter().map(|k| k.time));
        let values = kept
            .iter()
            .map(|&i| Vec4::from(dquat(keys[i].value).as_quat()))
            .collect();
        let channel = AnimationChannel::new(
            bone,
            ChannelTarget::Rotation,
            Interpolation::Linear,
            times,
            values,
        );
        out.push(channel.map_err(err)?);
    }
    if vec_moves(&baked.scale_keys, s) {
        out.push(vec_channel(ChannelTarget::Scale, &baked.scale_keys).map_err(err)?);
    }
    Ok(out)
}

/// Every stack as an animation of the rig's bones.
pub(super) fn import(
    scene: &ufbx::Scene,
    bakes: &[Bake],
    rig: &Rig,
    warnings: &mut Vec<String>,
) -> Result<Vec<ImportedAnimation>, String> {
    let mut out = Vec::with_capacity(bakes.len());
    for bake in bakes {
        let mut channels = Vec::new();
        let mut scaled = 0usize;
        for baked in bake.baked.nodes.iter() {
            let id = baked.typed_id as usize;
            let (Some(node), Some(Some(bone))) = (scene.nodes.get(id), rig.bone_of_node.get(id))
            else {
                continue;
            };
            let made = channels_of(node, baked, *bone)
                .map_err(|e| format!("animation '{}': {e}", bake.name))?;
            scaled += made
                .iter()
                .filter(|c| c.target == ChannelTarget::Scale)
                .count();
            channels.extend(made);
        }
        if scaled > 0 {
            warnings.push(format!(
                "animation '{}': animated scale of {scaled} node(s) plays in the editor and drives `ossa fk`/`skin`; converting the animation to keys drops it (scale is not a coordinate)",
                bake.name
            ));
        }
        out.push(ImportedAnimation {
            name: bake.name.clone(),
            channels,
        });
    }
    Ok(out)
}
