//! Imported animations written back as they came: every channel with its own key times,
//! interpolation and values (translations scaled, rotations of STEP and LINEAR channels
//! renormalized), so nothing is resampled and scale channels go through too.

use super::ExportError;
use super::animation::{Sampler, write_samplers};
use super::json::Animation;
use super::writer::Writer;
use ossa_model::animation::imported::{ChannelTarget, ImportedAnimation, Interpolation};

/// The glTF animation of `animation` on a skeleton of `bones` bones (node = bone index).
pub(super) fn write_imported(
    w: &mut Writer,
    animation: &ImportedAnimation,
    bones: usize,
) -> Result<Animation, ExportError> {
    let scale = w.scale;
    let samplers = animation
        .channels
        .iter()
        .filter(|c| c.bone < bones)
        .map(|c| {
            let interpolation = match c.interpolation {
                Interpolation::Step => "STEP",
                Interpolation::Linear => "LINEAR",
                Interpolation::CubicSpline => "CUBICSPLINE",
            };
            let values = match c.target {
                ChannelTarget::Translation => c
                    .values()
                    .iter()
                    .flat_map(|v| (v.truncate() * scale).to_array())
                    .collect(),
                ChannelTarget::Scale => c
                    .values()
                    .iter()
                    .flat_map(|v| v.truncate().to_array())
                    .collect(),
                ChannelTarget::Rotation if c.interpolation == Interpolation::CubicSpline => {
                    c.values().iter().flat_map(|v| v.to_array()).collect()
                }
                ChannelTarget::Rotation => c
                    .values()
                    .iter()
                    .flat_map(|v| v.normalize_or(glam::Vec4::W).to_array())
                    .collect(),
            };
            Sampler {
                node: c.bone,
                path: c.target.name(),
                interpolation,
                times: c.times().to_vec(),
                values,
            }
        })
        .collect();
    write_samplers(w, samplers, &animation.name)
}
