//! BVH import: HIERARCHY ([`super::hierarchy`]) becomes the skeleton, MOTION a clip with a
//! linear key per channel and frame.

use std::path::Path;

use glam::Vec3;

use super::error::ParseError;
use super::hierarchy::{self, ChannelKind, JointSpec};
use super::tokens::Tokens;
use crate::IoError;
use ossa_model::animation::{Clip, Curve, Interpolation, Key, MAX_FRAMES, TooManyFrames};
use ossa_model::document::{Document, PositionChannels};
use ossa_model::skeleton::{Bone, Skeleton};

/// Loads a `.bvh` file, reading position channels by the rule of [`PositionChannels::detect`].
pub fn load(path: &Path) -> Result<Document, IoError> {
    load_with(path, None)
}

/// Loads a `.bvh` file; `positions` overrides the rule for position channels.
pub fn load_with(path: &Path, positions: Option<PositionChannels>) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("bvh");
    parse_with(&text, &source, name, positions)
}

/// Parses BVH `text`; `source` names the file in errors, `name` becomes the document name.
pub fn parse(text: &str, source: &str, name: &str) -> Result<Document, IoError> {
    parse_with(text, source, name, None)
}

/// [`parse`], with `positions` overriding the rule for position channels (`None`: the rule).
/// The document's `bvh_positions` says which reading was used.
pub fn parse_with(
    text: &str,
    source: &str,
    name: &str,
    positions: Option<PositionChannels>,
) -> Result<Document, IoError> {
    parse_document(text, name, positions).map_err(|e| IoError::new(source, e.to_string()))
}

/// Reads BVH `text` as a document named `name`, with the typed reason when it is refused
/// ([`parse_with`] puts it into an [`IoError`] with the file's name).
pub fn parse_document(
    text: &str,
    name: &str,
    positions: Option<PositionChannels>,
) -> Result<Document, ParseError> {
    let mut tokens = Tokens::new(text);
    tokens.expect("HIERARCHY")?;
    let joints = hierarchy::parse_roots(&mut tokens)?;
    let (skeleton, slots) = skeleton_of(&joints)?;
    let channels = channel_dofs(&joints, &slots, &skeleton);
    let motion = parse_motion(&mut tokens, &channels, skeleton.layout().len(), positions)?;
    let mut doc = Document::new(name, skeleton);
    doc.bvh_positions = Some(motion.positions);
    if motion.frames > 0 {
        doc.clip = Some(motion.into_clip(name, &doc.skeleton)?);
    }
    Ok(doc)
}

/// The skeleton of `joints` (names made unique, End Sites as effectors) and, per joint, each
/// channel's coordinate in the joint.
fn skeleton_of(joints: &[JointSpec]) -> Result<(Skeleton, Vec<Vec<usize>>), ParseError> {
    let mut bones = Vec::with_capacity(joints.len());
    let mut slots = Vec::with_capacity(joints.len());
    let mut names = UniqueNames::default();
    // Joints are listed parents first, so a joint's first child is the first later joint that
    // names it as parent.
    let mut first_child: Vec<Option<usize>> = vec![None; joints.len()];
    for (i, j) in joints.iter().enumerate().rev() {
        if let Some(p) = j.parent {
            first_child[p] = Some(i);
        }
    }
    for (i, j) in joints.iter().enumerate() {
        let (joint, joint_slots) = hierarchy::joint_for(j)?;
        let unique = names.make_unique(&j.name);
        let tail = j
            .end_site
            .or(first_child[i].map(|c| joints[c].offset))
            .unwrap_or(Vec3::ZERO);
        bones.push(Bone::new(&unique, j.parent, j.offset, joint).with_tail(tail));
        slots.push(joint_slots);
    }
    let effectors: Vec<String> = joints
        .iter()
        .zip(&bones)
        .filter(|(j, _)| j.end_site.is_some())
        .map(|(_, b)| b.name.clone())
        .collect();
    Ok((Skeleton::with_effectors(bones, &effectors)?, slots))
}

/// Names made unique by `_2`, `_3`, … in order of appearance, in time linear in the names (the
/// next suffix to try is kept per name, so 10^4 joints of one name do not rescan 10^4 suffixes).
#[derive(Default)]
struct UniqueNames {
    used: std::collections::HashSet<String>,
    next_suffix: std::collections::HashMap<String, usize>,
}

impl UniqueNames {
    /// `name`, or `name_K` with the smallest K ≥ 2 not used yet (taking that name).
    fn make_unique(&mut self, name: &str) -> String {
        if self.used.insert(name.to_string()) {
            return name.to_string();
        }
        let k = self.next_suffix.entry(name.to_string()).or_insert(2);
        loop {
            let candidate = format!("{name}_{k}");
            *k += 1;
            if self.used.insert(candidate.clone()) {
                return candidate;
            }
        }
    }
}

/// Where one channel's values go.
#[derive(Copy, Clone, Debug)]
struct ChannelDof {
    /// The coordinate in q.
    dof: usize,
    /// The joint's OFFSET along the channel's axis for positions (added to the value when the
    /// channels add to the offsets), 0 for rotations.
    base: f64,
    /// The value is a rotation in degrees.
    rotation: bool,
}

/// Every channel's coordinate, in file order.
fn channel_dofs(
    joints: &[JointSpec],
    slots: &[Vec<usize>],
    skeleton: &Skeleton,
) -> Vec<ChannelDof> {
    let layout = skeleton.layout();
    let mut channel_dofs = Vec::new();
    for (b, (j, joint_slots)) in joints.iter().zip(slots).enumerate() {
        let start = layout.bone_dofs(b).start;
        for (c, &slot) in j.channels.iter().zip(joint_slots) {
            let rotation = matches!(c, ChannelKind::Rotation(_));
            let base = if rotation {
                0.0
            } else {
                skeleton.bones()[b].rest[slot]
            };
            channel_dofs.push(ChannelDof {
                dof: start + slot,
                base,
                rotation,
            });
        }
    }
    channel_dofs
}

/// MOTION as read: the frame count and time, and the keys of every coordinate.
struct Motion {
    frames: usize,
    frame_time: f64,
    /// Per coordinate of q, one linear key per frame (none for coordinates without a channel).
    keys: Vec<Vec<Key>>,
    /// How the position channels were read.
    positions: PositionChannels,
}

/// MOTION: the frame count, the frame time and the values of `channels` frame by frame, keyed
/// into `dofs` coordinates; position channels read as `positions` says, or by the rule on frame 0.
fn parse_motion(
    tokens: &mut Tokens,
    channels: &[ChannelDof],
    dofs: usize,
    positions: Option<PositionChannels>,
) -> Result<Motion, ParseError> {
    let (frames, frame_time) = parse_motion_header(tokens)?;
    let frame_rate = 1.0 / frame_time;
    // Capacity from what the file holds, not from what its header claims.
    let holds = tokens.remaining() / channels.len().max(1);
    let mut keys: Vec<Vec<Key>> = vec![Vec::new(); dofs];
    for channel in channels {
        keys[channel.dof].reserve_exact(frames.min(holds));
    }
    let mut row = vec![0.0; channels.len()];
    let mut mode = positions.unwrap_or(PositionChannels::Add);
    for f in 0..frames {
        read_row(tokens, f, frames, &mut row)?;
        if f == 0 && positions.is_none() {
            mode = PositionChannels::detect(
                channels
                    .iter()
                    .zip(&row)
                    .filter(|(c, _)| !c.rotation)
                    .map(|(c, &v)| (v, c.base)),
            );
        }
        // The same formula as `Clip::time_of_frame`, so that sampling frame k hits key k exactly.
        let time = f as f64 / frame_rate;
        for (channel, &value) in channels.iter().zip(&row) {
            let v = match (channel.rotation, mode) {
                (true, _) => value.to_radians(),
                (false, PositionChannels::Add) => channel.base + value,
                (false, PositionChannels::Replace) => value,
            };
            keys[channel.dof].push(Key::new(time, v).with_interpolation(Interpolation::Linear));
        }
    }
    if let Some(t) = tokens.peek() {
        return Err(ParseError::TrailingValues {
            line: t.line,
            frames,
            channels: channels.len(),
        });
    }
    Ok(Motion {
        frames,
        frame_time,
        keys,
        positions: mode,
    })
}

/// The values of frame `f` (0-based, of `frames`) into `row`, one per channel.
fn read_row(
    tokens: &mut Tokens,
    f: usize,
    frames: usize,
    row: &mut [f64],
) -> Result<(), ParseError> {
    let per_frame = row.len();
    for (c, value) in row.iter_mut().enumerate() {
        let line = tokens.line();
        *value = tokens
            .number_with(|| {
                format!(
                    "frame {} of {frames}, channel {} of {per_frame}",
                    f + 1,
                    c + 1
                )
            })
            .map_err(|e| match e {
                ParseError::UnexpectedEnd { .. } => ParseError::EndsInFrame {
                    line,
                    frame: f + 1,
                    frames,
                    channel: c + 1,
                    channels: per_frame,
                },
                e => e,
            })?;
    }
    Ok(())
}

/// `MOTION`, `Frames: N` and `Frame Time: T`, checked.
fn parse_motion_header(tokens: &mut Tokens) -> Result<(usize, f64), ParseError> {
    let motion_line = tokens.line();
    tokens.expect("MOTION").map_err(|e| {
        if tokens.peek().is_none() {
            ParseError::EndsBeforeMotion(motion_line)
        } else {
            e
        }
    })?;
    tokens.expect("Frames:")?;
    let frames_line = tokens.line();
    let frames = tokens.number("Frames")?;
    if frames < 0.0 || frames.fract() != 0.0 || frames > 1e7 {
        return Err(ParseError::FrameCount {
            line: frames_line,
            frames,
        });
    }
    tokens.expect("Frame")?;
    tokens.expect("Time:")?;
    let time_line = tokens.line();
    let frame_time = tokens.number("Frame Time")?;
    if frame_time.is_nan() || frame_time <= 0.0 {
        return Err(ParseError::FrameTime {
            line: time_line,
            frame_time,
        });
    }
    let frames = frames as usize;
    // The one frame limit of every loaded clip: refused here, not later by whoever reads it.
    if frames > MAX_FRAMES {
        let intervals = (frames - 1) as f64;
        return Err(ParseError::TooManyFrames {
            line: frames_line,
            frames,
            source: TooManyFrames {
                frames: intervals,
                duration: intervals * frame_time,
                frame_rate: 1.0 / frame_time,
            },
        });
    }
    Ok((frames, frame_time))
}

impl Motion {
    /// The looping clip `name` of `skeleton` playing these keys at the file's frame rate.
    fn into_clip(self, name: &str, skeleton: &Skeleton) -> Result<Clip, ParseError> {
        let mut clip = Clip::new(name, skeleton);
        clip.frame_rate = 1.0 / self.frame_time;
        clip.duration = (self.frames - 1) as f64 * self.frame_time;
        clip.looping = true;
        for (dof, list) in self.keys.into_iter().enumerate() {
            if !list.is_empty()
                && let Some(curve) = clip.curve_mut(dof)
            {
                *curve = Curve::from_keys(list).map_err(|e| ParseError::Motion(e.to_string()))?;
            }
        }
        Ok(clip)
    }
}
