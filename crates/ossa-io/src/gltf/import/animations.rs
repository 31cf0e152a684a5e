//! glTF animations → [`ImportedAnimation`]s: one channel per (node, path), keyframe times from
//! the sampler input, values from its output (rotations may be normalized integers). Morph-target
//! weight channels and channels on nodes outside the scene are skipped with a warning; animated
//! scale is kept (it is not a joint coordinate: `ImportedAnimation::sample_scales` gives it to
//! the skeleton), which the warnings say.

use glam::Vec4;
use gltf::json::Root;
use gltf::json::accessor::{ComponentType, Type};
use gltf::json::animation::{Interpolation as GltfInterpolation, Property};
use gltf::json::validation::Checked;

use super::accessor::Reader;
use super::error::ImportError;
use super::nodes::{Animated, SceneGraph};
use ossa_model::animation::imported::{
    AnimationChannel, ChannelTarget, ImportedAnimation, Interpolation,
};

/// Which properties of each node some channel of the animations `counts` accepts drives (read
/// before the skeleton is built, since the joint kind depends on it). Bad references are ignored
/// here and reported by [`import`].
pub(super) fn animated_nodes(
    root: &Root,
    counts: impl Fn(&gltf::json::Animation) -> bool,
) -> Vec<Animated> {
    let mut out = vec![Animated::default(); root.nodes.len()];
    for channel in root
        .animations
        .iter()
        .filter(|a| counts(a))
        .flat_map(|a| &a.channels)
    {
        let Some(a) = out.get_mut(channel.target.node.value()) else {
            continue;
        };
        match channel.target.path {
            Checked::Valid(Property::Translation) => a.translation = true,
            Checked::Valid(Property::Rotation) => a.rotation = true,
            _ => {}
        }
    }
    out
}

/// Imports every animation; errors (broken accessors, bad times) name the animation and channel.
pub(super) fn import(
    root: &Root,
    reader: &Reader,
    graph: &SceneGraph,
    warnings: &mut Vec<String>,
) -> Result<Vec<ImportedAnimation>, ImportError> {
    let mut out = Vec::with_capacity(root.animations.len());
    for (a, animation) in root.animations.iter().enumerate() {
        let name = animation
            .name
            .as_deref()
            .filter(|s| !s.is_empty())
            .map_or_else(|| format!("animation{a}"), str::to_string);
        let mut channels = Vec::with_capacity(animation.channels.len());
        let mut scaled_nodes = Vec::new();
        for (c, channel) in animation.channels.iter().enumerate() {
            let place = format!("animation {a} ('{name}') channel {c}");
            let broken = |m: String| ImportError::Broken(format!("{place}: {m}"));
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                return Err(broken(format!(
                    "node {node} does not exist (the file has {} nodes)",
                    root.nodes.len()
                )));
            }
            let Some(target) = target_of(channel, &place, warnings) else {
                continue;
            };
            let Some(bone) = graph.bone_of_node[node] else {
                warnings.push(format!(
                    "{place}: node {node} is outside the default scene; skipped"
                ));
                continue;
            };
            let s = channel.sampler.value();
            let sampler = animation
                .samplers
                .get(s)
                .ok_or_else(|| broken(format!("sampler {s} does not exist")))?;
            let Some(interpolation) = interpolation_of(sampler, &place, warnings) else {
                continue;
            };
            let (times, values) =
                read_keys(reader, sampler, target).map_err(|e| broken(e.to_string()))?;
            let channel = AnimationChannel::new(bone, target, interpolation, times, values)
                .map_err(|e| {
                    ImportError::Broken(format!(
                        "{place} (accessors {} and {}): {e}",
                        sampler.input.value(),
                        sampler.output.value()
                    ))
                })?;
            if target == ChannelTarget::Scale && scale_moves(&channel, graph) {
                scaled_nodes.push(node);
            }
            channels.push(channel);
        }
        if !scaled_nodes.is_empty() {
            warnings.push(scale_warning(a, &name, &scaled_nodes));
        }
        out.push(ImportedAnimation { name, channels });
    }
    Ok(out)
}

/// What `channel` drives; `None` (with a warning) for morph weights and unknown paths.
fn target_of(
    channel: &gltf::json::animation::Channel,
    place: &str,
    warnings: &mut Vec<String>,
) -> Option<ChannelTarget> {
    match channel.target.path {
        Checked::Valid(Property::Translation) => Some(ChannelTarget::Translation),
        Checked::Valid(Property::Rotation) => Some(ChannelTarget::Rotation),
        Checked::Valid(Property::Scale) => Some(ChannelTarget::Scale),
        Checked::Valid(Property::MorphTargetWeights) => {
            warnings.push(format!(
                "{place}: morph target weights are not supported; skipped"
            ));
            None
        }
        Checked::Invalid => {
            warnings.push(format!("{place}: unknown target path; skipped"));
            None
        }
    }
}

/// The interpolation of `sampler`; `None` (with a warning) when unknown.
fn interpolation_of(
    sampler: &gltf::json::animation::Sampler,
    place: &str,
    warnings: &mut Vec<String>,
) -> Option<Interpolation> {
    match sampler.interpolation {
        Checked::Valid(GltfInterpolation::Step) => Some(Interpolation::Step),
        Checked::Valid(GltfInterpolation::Linear) => Some(Interpolation::Linear),
        Checked::Valid(GltfInterpolation::CubicSpline) => Some(Interpolation::CubicSpline),
        Checked::Invalid => {
            warnings.push(format!("{place}: unknown interpolation; skipped"));
            None
        }
    }
}

/// The key times (input) and values (output, as `Vec4`s: `w` is 0 for 3-vectors) of `sampler`.
fn read_keys(
    reader: &Reader,
    sampler: &gltf::json::animation::Sampler,
    target: ChannelTarget,
) -> Result<(Vec<f32>, Vec<Vec4>), ImportError> {
    let inputs = reader.read_as(
        sampler.input.value(),
        "animation input",
        &[Type::Scalar],
        &[ComponentType::F32],
    )?;
    let (types, components): (&[Type], &[ComponentType]) = match target {
        ChannelTarget::Rotation => (
            &[Type::Vec4],
            &[
                ComponentType::F32,
                ComponentType::I8,
                ComponentType::U8,
                ComponentType::I16,
                ComponentType::U16,
            ],
        ),
        _ => (&[Type::Vec3], &[ComponentType::F32]),
    };
    let outputs = reader.read_as(
        sampler.output.value(),
        &format!("{} output", target.name()),
        types,
        components,
    )?;
    let times: Vec<f32> = inputs.data.iter().map(|&t| t as f32).collect();
    let values: Vec<Vec4> = (0..outputs.count)
        .map(|i| {
            let e = outputs.element(i);
            Vec4::new(
                e[0] as f32,
                e[1] as f32,
                e[2] as f32,
                e.get(3).map_or(0.0, |&w| w as f32),
            )
        })
        .collect();
    Ok((times, values))
}

/// Whether a scale channel moves away from the bone's rest scale: it plays, but a clip made
/// from the animation (Convert to keys) cannot hold it.
fn scale_moves(channel: &AnimationChannel, graph: &SceneGraph) -> bool {
    let rest = graph.skeleton.bones()[channel.bone].scale;
    let (skip, step) = if channel.interpolation == Interpolation::CubicSpline {
        (1, 3)
    } else {
        (0, 1)
    };
    channel
        .values()
        .iter()
        .skip(skip)
        .step_by(step)
        .any(|v| !v.truncate().abs_diff_eq(rest, 1e-5))
}

/// Nodes listed by index in the one scale warning of an animation; the rest are counted.
const LISTED_NODES: usize = 8;

/// One warning for every node whose scale animation `a` moves (a rig that scales each of its
/// joints gets one line, not one per joint).
fn scale_warning(a: usize, name: &str, nodes: &[usize]) -> String {
    let mut list: Vec<String> = nodes
        .iter()
        .take(LISTED_NODES)
        .map(usize::to_string)
        .collect();
    if nodes.len() > LISTED_NODES {
        list.push(format!("and {} more", nodes.len() - LISTED_NODES));
    }
    let which = match nodes.len() {
        1 => format!("node {}", list[0]),
        n => format!("{n} nodes ({})", list.join(", ")),
    };
    format!(
        "animation {a} ('{name}'): animated scale of {which} plays in the editor, drives `ossa fk`/`skin` and is written back on export; converting the animation to keys drops it (scale is not a coordinate)"
    )
}

#[cfg(test)]
mod tests {
    use super::scale_warning;

    #[test]
    fn one_scale_warning_names_the_nodes_and_counts_the_rest() {
        let one = scale_warning(0, "Walk", &[3]);
        assert!(one.starts_with("animation 0 ('Walk'): animated scale of node 3 plays"));
        let many: Vec<usize> = (10..20).collect();
        let text = scale_warning(2, "jump", &many);
        assert!(
            text.starts_with(
                "animation 2 ('jump'): animated scale of 10 nodes (10, 11, 12, 13, 14, 15, 16, 17, and 2 more) plays"
            ),
            "{text}"
        );
    }
}
