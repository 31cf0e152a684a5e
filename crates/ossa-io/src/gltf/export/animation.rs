//! The clip as one glTF animation: per bone, translation and rotation channels written exactly
//! where glTF can express them ([`super::exact`]) and baked otherwise ([`super::bake`]).

use std::collections::HashMap;

use super::ExportError;
use super::json::{Animation, Channel, Target};
use super::writer::Writer;
use ossa_model::animation::Clip;
use ossa_model::joint::Joint;
use ossa_model::skeleton::Skeleton;

/// One output of the animation: node, path, interpolation, times and values.
pub(super) struct Sampler {
    /// The node (bone) animated.
    pub node: usize,
    /// `"translation"`, `"rotation"` or `"scale"`.
    pub path: &'static str,
    /// `"STEP"`, `"LINEAR"` or `"CUBICSPLINE"`.
    pub interpolation: &'static str,
    /// Key times, seconds.
    pub times: Vec<f32>,
    /// Key values (with in and out tangents for CUBICSPLINE).
    pub values: Vec<f32>,
}

/// The clip to write, with what it moves: the skeleton, the pose its unanimated coordinates
/// keep, and the length scale.
#[derive(Clone, Copy)]
pub(super) struct Motion<'a> {
    /// The skeleton the clip animates.
    pub skeleton: &'a Skeleton,
    /// The pose q of coordinates the clip leaves alone.
    pub base: &'a [f64],
    /// The clip.
    pub clip: &'a Clip,
    /// Factor applied to every length.
    pub scale: f32,
}

/// A bone some of whose channels are baked.
#[derive(Clone, Copy, Debug)]
pub(super) struct BakedBone {
    /// The bone.
    pub bone: usize,
    /// Its translation is baked.
    pub translation: bool,
    /// Its rotation is baked.
    pub rotation: bool,
}

/// The glTF animation of `motion.clip` (its `channels` may be empty).
pub(super) fn write_animation(w: &mut Writer, motion: Motion) -> Result<Animation, ExportError> {
    let clip = motion.clip;
    let name = if clip.name.is_empty() {
        "Action"
    } else {
        clip.name.as_str()
    };
    write_samplers(w, motion.samplers()?, name)
}

/// The glTF animation `name` of `samplers`: one accessor per distinct key-time list, one per
/// output, one channel per sampler.
pub(super) fn write_samplers(
    w: &mut Writer,
    samplers: Vec<Sampler>,
    name: &str,
) -> Result<Animation, ExportError> {
    let mut gltf_samplers = Vec::with_capacity(samplers.len());
    let mut channels = Vec::with_capacity(samplers.len());
    // One accessor per distinct time list, found by its bits (a list per sampler was a scan).
    let mut inputs: HashMap<Vec<u32>, usize> = HashMap::new();
    for s in samplers {
        let components = if s.path == "rotation" { 4 } else { 3 };
        let per_key = if s.interpolation == "CUBICSPLINE" {
            3
        } else {
            1
        };
        if s.times.is_empty() || s.values.len() != s.times.len() * components * per_key {
            return Err(ExportError::Internal(format!(
                "sampler for node {} {} has {} values for {} times",
                s.node,
                s.path,
                s.values.len(),
                s.times.len()
            )));
        }
        let bits: Vec<u32> = s.times.iter().map(|t| t.to_bits()).collect();
        let input = *inputs
            .entry(bits)
            .or_insert_with(|| w.floats(&s.times, "SCALAR", 1, true, None));
        let output = w.floats(
            &s.values,
            if components == 4 { "VEC4" } else { "VEC3" },
            components,
            false,
            None,
        );
        gltf_samplers.push(super::json::Sampler {
            input,
            output,
            interpolation: s.interpolation,
        });
        channels.push(Channel {
            sampler: gltf_samplers.len() - 1,
            target: Target {
                node: s.node,
                path: s.path,
            },
        });
    }
    Ok(Animation {
        name: name.to_string(),
        samplers: gltf_samplers,
        channels,
        extras: None,
    })
}

impl Motion<'_> {
    /// Every animated channel as a sampler: exact ones bone by bone, then the baked ones.
    fn samplers(&self) -> Result<Vec<Sampler>, ExportError> {
        let (skeleton, clip) = (self.skeleton, self.clip);
        let layout = skeleton.layout();
        let mut samplers: Vec<Sampler> = Vec::new();
        let mut baked_bones: Vec<BakedBone> = Vec::new();
        for (bone, b) in skeleton.bones().iter().enumerate() {
            let range = layout.bone_dofs(bone);
            let animated =
                |dofs: std::ops::Range<usize>| dofs.into_iter().any(|d| clip.is_animated(d));
            let (translation_dofs, rotation_dofs) = match &b.joint {
                Joint::Fixed => continue,
                Joint::Slider { .. } => (range.clone(), range.end..range.end),
                Joint::Hinge { .. } | Joint::Ball { .. } => {
                    (range.start..range.start, range.clone())
                }
                Joint::Free { .. } => (range.start..range.start + 3, range.start + 3..range.end),
            };
            let mut baked = BakedBone {
                bone,
                translation: false,
                rotation: false,
            };
            if animated(translation_dofs) {
                match self.exact_translation(bone) {
                    Some(s) => samplers.push(s),
                    None => baked.translation = true,
                }
            }
            if animated(rotation_dofs) {
                match self.exact_rotation(bone) {
                    Some(s) => samplers.push(s),
                    None => baked.rotation = true,
                }
            }
            if baked.translation || baked.rotation {
                baked_bones.push(baked);
            }
        }
        if !baked_bones.is_empty() {
            samplers.extend(self.bake(&baked_bones)?);
        }
        Ok(samplers)
    }
}
