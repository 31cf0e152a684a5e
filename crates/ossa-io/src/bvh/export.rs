//! BVH export: HIERARCHY from the skeleton, MOTION sampled from the clip (see the module
//! [`super`] for the channels written).

use std::fmt::Write as _;
use std::path::Path;

use glam::Vec3;

use crate::IoError;
use ossa_model::document::{Document, PositionChannels};
use ossa_model::joint::{Chart, Joint};
use ossa_model::rotation::{EulerOrder, quat_to_euler_nearest};
use ossa_model::skeleton::{Bone, Skeleton};

/// Euler order for bones whose own chart is not an intrinsic Tait–Bryan order.
const DEFAULT_ORDER: EulerOrder = EulerOrder::ZXY;

/// Writes `doc` as a `.bvh` file at `path` (atomically).
pub fn save(doc: &Document, path: &Path) -> Result<(), IoError> {
    let source = path.display().to_string();
    let text = to_bvh(doc).map_err(|e| IoError::new(&source, e.to_string()))?;
    crate::project::write_atomic(path, text.as_bytes())
}

/// Why a document cannot be written as BVH.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// BVH has no scale channel, and no scaled bones (scale within [`SCALE_TOLERANCE`] of 1
    /// is float noise, written as 1).
    #[error(
        "bone '{bone}' is scaled by {scale} ({:.3}% off 1, more than the {:.2}% of float noise ossa writes as 1); BVH has no scale",
        100.0 * scale_off(*scale),
        100.0 * SCALE_TOLERANCE
    )]
    Scaled {
        /// The bone's name.
        bone: String,
        /// Its scale.
        scale: Vec3,
    },
    /// The clip spans more frames than ossa handles.
    #[error("{0}")]
    TooManyFrames(#[from] ossa_model::animation::TooManyFrames),
    /// The MOTION section would hold more numbers than a file ossa writes may.
    #[error(
        "the clip's {frames} frames of {channels} channels are {values} numbers, more than the limit of {MAX_MOTION_VALUES}; shorten the clip or lower its frame rate"
    )]
    TooManyValues {
        /// Frames.
        frames: usize,
        /// Numbers per frame.
        channels: usize,
        /// Their product.
        values: usize,
    },
}

/// How far (relative) a bone's scale may be from 1 and still be written as 1: exported files
/// carry float noise such as `[1, 0.99999994, 0.99999833]`.
pub const SCALE_TOLERANCE: f32 = 1e-4;

/// The largest relative distance of a scale's components from 1.
pub fn scale_off(scale: Vec3) -> f32 {
    (scale - Vec3::ONE).abs().max_element()
}

/// The most numbers a written MOTION section holds (2^26, about 600 MB of text).
pub const MAX_MOTION_VALUES: usize = 1 << 26;

/// Whether `doc` can be written as BVH: the error [`to_bvh`] would give (a scaled bone), found
/// without writing anything. The input is at fault then, not the output.
pub fn check(doc: &Document) -> Result<(), ExportError> {
    Plan::of(&doc.skeleton)?;
    frames(doc).map(|_| ())
}

/// The BVH text of `doc`, or why the skeleton cannot be written as BVH.
pub fn to_bvh(doc: &Document) -> Result<String, ExportError> {
    let skeleton = &doc.skeleton;
    let plan = Plan::of(skeleton)?;
    let mut out = String::from("HIERARCHY\n");
    write_hierarchy(&mut out, skeleton, &plan);
    let (frames, frame_time) = frames(doc)?;
    let _ = writeln!(out, "MOTION\nFrames: {frames}\nFrame Time: {frame_time:.9}");
    let mut q = doc.pose.clone();
    if let Some(clip) = &doc.clip {
        clip.sample_into(0.0, &mut q);
    }
    let mode = positions_mode(doc, &plan, &q);
    let mut previous: Vec<[f64; 3]> = vec![[0.0; 3]; skeleton.len()];
    let mut line = String::new();
    for frame in 0..frames {
        if let Some(clip) = &doc.clip {
            q.copy_from_slice(&doc.pose);
            clip.sample_into(frame as f64 * frame_time, &mut q);
        }
        line.clear();
        for &b in &plan.order {
            let bone = &skeleton.bones()[b];
            let coords = &q[skeleton.layout().bone_dofs(b)];
            if plan.positions[b] {
                for v in position_channels(bone, coords, mode) {
                    push_number(&mut line, v);
                }
            }
            let rotation = bone.pre_rotation.as_dquat() * bone.joint.rotation(coords);
            let angles = quat_to_euler_nearest(plan.orders[b], rotation, previous[b]).angles;
            previous[b] = angles;
            for a in angles {
                push_number(&mut line, a.to_degrees());
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    Ok(out)
}

/// The position channels of `bone` at `coords`: its translation, less its OFFSET when the
/// channels add to it.
fn position_channels(bone: &Bone, coords: &[f64], mode: PositionChannels) -> [f64; 3] {
    let t = bone.joint.translation(bone.offset, coords).as_dvec3();
    let t = match mode {
        PositionChannels::Add => t - bone.offset.as_dvec3(),
        PositionChannels::Replace => t,
    };
    t.to_array()
}

/// How to write the position channels: as the document's BVH file had them (added for other
/// documents), unless the reading rule would take frame 0 (`q0`) the other way — then the other
/// way, which the rule always reads back correctly (by the triangle inequality, at least one of
/// the two is read as written).
fn positions_mode(doc: &Document, plan: &Plan, q0: &[f64]) -> PositionChannels {
    let skeleton = &doc.skeleton;
    let read_as =
        |mode: PositionChannels| {
            PositionChannels::detect(plan.order.iter().filter(|&&b| plan.positions[b]).flat_map(
                |&b| {
                    let bone = &skeleton.bones()[b];
                    let c = position_channels(bone, &q0[skeleton.layout().bone_dofs(b)], mode);
                    let o = bone.offset.as_dvec3().to_array();
                    c.into_iter().zip(o)
                },
            ))
        };
    let wanted = doc.bvh_positions.unwrap_or(PositionChannels::Add);
    let other = match wanted {
        PositionChannels::Add => PositionChannels::Replace,
        PositionChannels::Replace => PositionChannels::Add,
    };
    if read_as(wanted) == wanted || read_as(other) != other {
        wanted
    } else {
        other
    }
}

/// The MOTION frame count and frame time of `doc`: its clip from 0 to its duration at its frame
/// rate, or one frame of the current pose; refused past the limits of frames and numbers.
pub fn frames(doc: &Document) -> Result<(usize, f64), ExportError> {
    let (frames, frame_time) = match &doc.clip {
        Some(clip) if clip.duration > 0.0 && clip.frame_rate > 0.0 => {
            (clip.frame_count()?, 1.0 / clip.frame_rate)
        }
        _ => (1, 1.0 / ossa_model::animation::DEFAULT_FRAME_RATE),
    };
    // At most 6 channels per joint (positions and rotations).
    let channels = 6 * doc.skeleton.len();
    let values = frames.saturating_mul(channels);
    if values > MAX_MOTION_VALUES {
        return Err(ExportError::TooManyValues {
            frames,
            channels,
            values,
        });
    }
    Ok((frames, frame_time))
}

/// What the writer decided per bone: the roots, the channel order of the bones (depth first, as
/// HIERARCHY lists them), which bones have position channels, and each bone's Euler order.
struct Plan {
    roots: Vec<usize>,
    children: Vec<Vec<usize>>,
    order: Vec<usize>,
    positions: Vec<bool>,
    orders: Vec<EulerOrder>,
}

impl Plan {
    fn of(skeleton: &Skeleton) -> Result<Plan, ExportError> {
        let bones = skeleton.bones();
        // NaN scale counts as scaled.
        let scaled = |b: &&ossa_model::skeleton::Bone| {
            let off = scale_off(b.scale);
            off.is_nan() || off > SCALE_TOLERANCE
        };
        if let Some(b) = bones.iter().find(scaled) {
            return Err(ExportError::Scaled {
                bone: b.name.clone(),
                scale: b.scale,
            });
        }
        let mut children = vec![Vec::new(); bones.len()];
        for (i, b) in bones.iter().enumerate() {
            if let Some(p) = b.parent {
                children[p].push(i);
            }
        }
        let roots: Vec<usize> = (0..bones.len())
            .filter(|&b| bones[b].parent.is_none())
            .collect();
        let mut order = Vec::with_capacity(bones.len());
        let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
        while let Some(b) = stack.pop() {
            order.push(b);
            stack.extend(children[b].iter().rev());
        }
        let positions = bones
            .iter()
            .map(|b| {
                b.parent.is_none() || matches!(b.joint, Joint::Free { .. } | Joint::Slider { .. })
            })
            .collect();
        let orders = bones
            .iter()
            .map(|b| match b.joint.chart() {
                Some(Chart::Euler { order }) if order.is_intrinsic() && !order.is_proper() => order,
                _ => DEFAULT_ORDER,
            })
            .collect();
        Ok(Plan {
            roots,
            children,
            order,
            positions,
            orders,
        })
    }
}

/// Deepest nesting that is indented: a 10,000-deep chain would otherwise write 500 MB of spaces.
const MAX_INDENT_DEPTH: usize = 16;

/// Appends every root block and its subtree to the HIERARCHY text, with a stack rather than
/// recursion (a chain may be tens of thousands of bones deep).
fn write_hierarchy(out: &mut String, skeleton: &Skeleton, plan: &Plan) {
    enum Step {
        Open { bone: usize, depth: usize },
        Close { depth: usize },
    }
    let mut stack: Vec<Step> = plan
        .roots
        .iter()
        .rev()
        .map(|&bone| Step::Open { bone, depth: 0 })
        .collect();
    while let Some(step) = stack.pop() {
        match step {
            Step::Open { bone, depth } => {
                write_bone(out, skeleton, plan, bone, depth);
                stack.push(Step::Close { depth });
                let children = plan.children[bone].iter().rev();
                stack.extend(children.map(|&c| Step::Open {
                    bone: c,
                    depth: depth + 1,
                }));
            }
            Step::Close { depth } => {
                let _ = writeln!(out, "{}{CLOSE}", indent(depth));
            }
        }
    }
}

/// A block's braces, written as arguments: an unmatched brace inside a format string reads
/// as an unclosed block to tools that count them.
const OPEN: char = '{';
/// See [`OPEN`].
const CLOSE: char = '}';

/// The indentation of nesting `depth` (capped at [`MAX_INDENT_DEPTH`]).
fn indent(depth: usize) -> String {
    "  ".repeat(depth.min(MAX_INDENT_DEPTH))
}

/// Appends bone `b`'s block up to its children (its name, OFFSET, CHANNELS and End Site).
fn write_bone(out: &mut String, skeleton: &Skeleton, plan: &Plan, b: usize, depth: usize) {
    let bone = &skeleton.bones()[b];
    let indent = indent(depth);
    let kind = if depth == 0 { "ROOT" } else { "JOINT" };
    let _ = writeln!(
        out,
        "{indent}{kind} {}\n{indent}{OPEN}",
        bvh_name(&bone.name, b)
    );
    let _ = writeln!(out, "{indent}  OFFSET {}", vector(bone.offset));
    let axes = plan.orders[b].axes().map(|a| ["X", "Y", "Z"][a]);
    let rotations = axes.map(|a| format!("{a}rotation")).join(" ");
    if plan.positions[b] {
        let _ = writeln!(
            out,
            "{indent}  CHANNELS 6 Xposition Yposition Zposition {rotations}"
        );
    } else {
        let _ = writeln!(out, "{indent}  CHANNELS 3 {rotations}");
    }
    if plan.children[b].is_empty() {
        let _ = writeln!(
            out,
            "{indent}  End Site\n{indent}  {{\n{indent}    OFFSET {}\n{indent}  }}",
            vector(bone.tail)
        );
    }
}

/// `name` as one BVH word: whitespace becomes `_` (`bone<INDEX>` when empty).
fn bvh_name(name: &str, index: usize) -> String {
    let word = name.split_whitespace().collect::<Vec<_>>().join("_");
    if word.is_empty() {
        format!("bone{index}")
    } else {
        word
    }
}

/// `x y z` with enough digits to round-trip single precision.
fn vector(v: Vec3) -> String {
    let v = v.as_dvec3();
    let mut s = String::new();
    for c in [v.x, v.y, v.z] {
        push_number(&mut s, c);
    }
    s.trim_end().to_string()
}

/// Appends `v` and a space: 9 significant digits, no `-0`.
fn push_number(out: &mut String, v: f64) {
    let v = if v == 0.0 { 0.0 } else { v };
    let _ = write!(out, "{} ", format_number(v));
}

/// `v` with 9 significant digits and no trailing zeros (`1.5`, `-0.000123456789`).
fn format_number(v: f64) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let magnitude = if v == 0.0 {
        0
    } else {
        v.abs().log10().floor() as i32
    };
    let decimals = (8 - magnitude).clamp(0, 12) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(format_number(1.5), "1.5");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(-90.0), "-90");
        assert_eq!(format_number(12.345678912345), "12.3456789");
        assert_eq!(format_number(-0.000123456789123), "-0.000123456789");
        let mut s = String::new();
        push_number(&mut s, -0.0);
        assert_eq!(s, "0 ");
    }
}
