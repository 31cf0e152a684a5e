//! BVH (Biovision hierarchy) import. HIERARCHY becomes the skeleton: a joint with position
//! channels becomes a free joint (translation = OFFSET + channel values), one with three rotation
//! channels a ball joint on the Euler chart of the file's channel order (`Zrotation Xrotation
//! Yrotation` is intrinsic ZXY: R = Rz·Rx·Ry), one rotation channel a hinge, none a fixed joint;
//! an End Site gives the bone its tail and makes it an end effector. MOTION becomes a clip with a
//! linear key per channel and frame (frame k at k / frame rate seconds; degrees become radians).
//! Broken or truncated files are refused with a message naming the line.

use std::path::Path;

use glam::Vec3;

use super::IoError;
use ossa_model::animation::{Clip, Curve, Interpolation, Key};
use ossa_model::document::Document;
use ossa_model::joint::{Chart, Joint};
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::{Bone, Skeleton};

/// Loads a `.bvh` file.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or("bvh");
    parse(&text, &source, name)
}

/// A word of the file and the line it is on (1-based).
#[derive(Copy, Clone, Debug)]
struct Token<'a> {
    text: &'a str,
    line: usize,
}

/// Reads words one by one, remembering lines.
struct Tokens<'a> {
    words: Vec<Token<'a>>,
    next: usize,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Tokens<'a> {
        let mut words = Vec::new();
        for (i, line) in text.lines().enumerate() {
            for word in line.split_whitespace() {
                // Braces may touch names ("Hips{"); split them off.
                let mut rest = word;
                while !rest.is_empty() {
                    let cut = rest.find(['{', '}']).unwrap_or(rest.len());
                    let (head, tail) = rest.split_at(if cut == 0 { 1 } else { cut });
                    words.push(Token {
                        text: head,
                        line: i + 1,
                    });
                    rest = tail;
                }
            }
        }
        let last_line = text.lines().count().max(1);
        Tokens {
            words,
            next: 0,
            last_line,
        }
    }

    fn peek(&self) -> Option<Token<'a>> {
        self.words.get(self.next).copied()
    }

    /// The line of the next word (or the last line at the end of the file).
    fn line(&self) -> usize {
        self.peek().map_or(self.last_line, |t| t.line)
    }

    fn take(&mut self, what: &str) -> Result<Token<'a>, String> {
        let t = self.peek().ok_or_else(|| {
            format!(
                "line {}: the file ends where {what} was expected",
                self.last_line
            )
        })?;
        self.next += 1;
        Ok(t)
    }

    fn expect(&mut self, word: &str) -> Result<Token<'a>, String> {
        let t = self.take(&format!("'{word}'"))?;
        if t.text.eq_ignore_ascii_case(word) {
            Ok(t)
        } else {
            Err(format!(
                "line {}: expected '{word}', found '{}'",
                t.line, t.text
            ))
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, String> {
        let t = self.take(what)?;
        t.text
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("line {}: {what}: '{}' is not a number", t.line, t.text))
    }

    /// The rest of the words on the current word's line (a joint name may contain spaces).
    fn rest_of_line(&mut self, what: &str) -> Result<String, String> {
        let first = self.take(what)?;
        let mut name = first.text.to_string();
        while let Some(t) = self
            .peek()
            .filter(|t| t.line == first.line && t.text != "{")
        {
            name.push(' ');
            name.push_str(t.text);
            self.next += 1;
        }
        Ok(name)
    }
}

/// What one channel drives.
#[derive(Copy, Clone, Debug, PartialEq)]
enum ChannelKind {
    /// Position along axis 0..3 (added to the joint's OFFSET).
    Position(usize),
    /// Rotation about axis 0..3, degrees.
    Rotation(usize),
}

/// A joint as read from HIERARCHY.
struct JointSpec {
    name: String,
    parent: Option<usize>,
    offset: Vec3,
    channels: Vec<ChannelKind>,
    channels_line: usize,
    end_site: Option<Vec3>,
}

fn parse_joint(
    tokens: &mut Tokens,
    parent: Option<usize>,
    joints: &mut Vec<JointSpec>,
) -> Result<(), String> {
    let name = tokens.rest_of_line("a joint name")?;
    tokens.expect("{")?;
    let index = joints.len();
    joints.push(JointSpec {
        name,
        parent,
        offset: Vec3::ZERO,
        channels: Vec::new(),
        channels_line: tokens.line(),
        end_site: None,
    });
    loop {
        let t = tokens.take("'}' closing joint")?;
        match t.text.to_ascii_uppercase().as_str() {
            "OFFSET" => joints[index].offset = read_vec3(tokens, "OFFSET")?,
            "CHANNELS" => {
                joints[index].channels_line = t.line;
                let count = tokens.number("CHANNELS count")?;
                if count < 0.0 || count.fract() != 0.0 || count > 6.0 {
                    return Err(format!(
                        "line {}: CHANNELS count {count} is not 0 to 6",
                        t.line
                    ));
                }
                let mut channels = Vec::with_capacity(count as usize);
                for _ in 0..count as usize {
                    let c = tokens.take("a channel name")?;
                    let axis = match c.text.chars().next().map(|ch| ch.to_ascii_lowercase()) {
                        Some('x') => 0,
                        Some('y') => 1,
                        Some('z') => 2,
                        _ => return Err(format!("line {}: unknown channel '{}'", c.line, c.text)),
                    };
                    let kind = match c.text[1..].to_ascii_lowercase().as_str() {
                        "position" => ChannelKind::Position(axis),
                        "rotation" => ChannelKind::Rotation(axis),
                        _ => return Err(format!("line {}: unknown channel '{}'", c.line, c.text)),
                    };
                    if channels.contains(&kind) {
                        return Err(format!(
                            "line {}: channel '{}' is listed twice",
                            c.line, c.text
                        ));
                    }
                    channels.push(kind);
                }
                joints[index].channels = channels;
            }
            "JOINT" => parse_joint(tokens, Some(index), joints)?,
            "END" => {
                tokens.expect("Site")?;
                tokens.expect("{")?;
                tokens.expect("OFFSET")?;
                joints[index].end_site = Some(read_vec3(tokens, "End Site OFFSET")?);
                tokens.expect("}")?;
            }
            "}" => return Ok(()),
            other => {
                return Err(format!(
                    "line {}: unexpected '{other}' in joint '{}'",
                    t.line, joints[index].name
                ));
            }
        }
    }
}

fn read_vec3(tokens: &mut Tokens, what: &str) -> Result<Vec3, String> {
    let x = tokens.number(what)?;
    let y = tokens.number(what)?;
    let z = tokens.number(what)?;
    Ok(Vec3::new(x as f32, y as f32, z as f32))
}

/// The joint for a channel list, and for each channel the index of its coordinate in the joint.
fn joint_for(spec: &JointSpec) -> Result<(Joint, Vec<usize>), String> {
    let line = spec.channels_line;
    let rotations: Vec<usize> = spec
        .channels
        .iter()
        .filter_map(|c| {
            if let ChannelKind::Rotation(a) = c {
                Some(*a)
            } else {
                None
            }
        })
        .collect();
    let has_position = spec
        .channels
        .iter()
        .any(|c| matches!(c, ChannelKind::Position(_)));
    let mut axes = rotations.clone();
    if !has_position && axes.len() == 1 {
        let mut axis = [0.0; 3];
        axis[axes[0]] = 1.0;
        return Ok((
            Joint::Hinge { axis, limit: None },
            vec![0; spec.channels.len()],
        ));
    }
    for a in 0..3 {
        if axes.len() < 3 && !axes.contains(&a) {
            axes.push(a);
        }
    }
    let order = EulerOrder {
        axes: [axes[0], axes[1], axes[2]],
        intrinsic: true,
    };
    if axes.len() != 3 || !order.is_valid() {
        return Err(format!(
            "line {line}: rotation channels {rotations:?} are not an Euler order"
        ));
    }
    let chart = Chart::Euler { order };
    let joint = match (has_position, rotations.is_empty()) {
        (true, _) => Joint::Free { chart },
        (false, true) => Joint::Fixed,
        (false, false) => Joint::Ball {
            chart,
            limits: Default::default(),
        },
    };
    let lead = if has_position { 3 } else { 0 };
    let mut rotation_index = 0;
    let slots = spec
        .channels
        .iter()
        .map(|c| match c {
            ChannelKind::Position(a) => *a,
            ChannelKind::Rotation(_) => {
                rotation_index += 1;
                lead + rotation_index - 1
            }
        })
        .collect();
    Ok((joint, slots))
}

/// Parses BVH `text`; `source` names the file in errors, `name` becomes the document name.
pub fn parse(text: &str, source: &str, name: &str) -> Result<Document, IoError> {
    parse_inner(text, name).map_err(|m| IoError::new(source, m))
}

fn parse_inner(text: &str, name: &str) -> Result<Document, String> {
    let mut tokens = Tokens::new(text);
    tokens.expect("HIERARCHY")?;
    let mut joints = Vec::new();
    while tokens
        .peek()
        .is_some_and(|t| t.text.eq_ignore_ascii_case("ROOT"))
    {
        tokens.next += 1;
        parse_joint(&mut tokens, None, &mut joints)?;
    }
    if joints.is_empty() {
        return Err(format!("line {}: expected 'ROOT'", tokens.line()));
    }
    // Bones, with unique names; each channel's coordinate in q.
    let mut bones = Vec::with_capacity(joints.len());
    let mut slots = Vec::with_capacity(joints.len());
    let mut used = std::collections::HashSet::new();
    for (i, j) in joints.iter().enumerate() {
        let (joint, joint_slots) = joint_for(j)?;
        let mut unique = j.name.clone();
        let mut k = 2;
        while !used.insert(unique.clone()) {
            unique = format!("{}_{k}", j.name);
            k += 1;
        }
        let first_child = joints.iter().skip(i + 1).find(|c| c.parent == Some(i));
        let tail = j
            .end_site
            .or(first_child.map(|c| c.offset))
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
    let skeleton =
        Skeleton::with_effectors(bones, &effectors).map_err(|e| format!("skeleton: {e}"))?;
    let layout = skeleton.layout();
    // (coordinate in q, rest value, is a rotation in degrees) for every channel, in file order.
    let mut channel_dofs = Vec::new();
    for (b, (j, joint_slots)) in joints.iter().zip(&slots).enumerate() {
        let start = layout.bone_dofs(b).start;
        for (c, &slot) in j.channels.iter().zip(joint_slots) {
            let dof = start + slot;
            let rotation = matches!(c, ChannelKind::Rotation(_));
            let base = if rotation {
                0.0
            } else {
                skeleton.bones()[b].rest[slot]
            };
            channel_dofs.push((dof, base, rotation));
        }
    }

    let motion_line = tokens.line();
    tokens.expect("MOTION").map_err(|e| {
        if tokens.peek().is_none() {
            format!("line {motion_line}: the file ends before MOTION")
        } else {
            e
        }
    })?;
    tokens.expect("Frames:")?;
    let frames_line = tokens.line();
    let frames = tokens.number("Frames")?;
    if frames < 0.0 || frames.fract() != 0.0 || frames > 1e7 {
        return Err(format!(
            "line {frames_line}: Frames {frames} is not a frame count"
        ));
    }
    let frames = frames as usize;
    tokens.expect("Frame")?;
    tokens.expect("Time:")?;
    let time_line = tokens.line();
    let frame_time = tokens.number("Frame Time")?;
    if frame_time.is_nan() || frame_time <= 0.0 {
        return Err(format!(
            "line {time_line}: Frame Time {frame_time} is not positive"
        ));
    }
    let per_frame = channel_dofs.len();
    let frame_rate = 1.0 / frame_time;
    let mut keys: Vec<Vec<Key>> = vec![Vec::with_capacity(frames); layout.len()];
    for f in 0..frames {
        // The same formula as `Clip::time_of_frame`, so that sampling frame k hits key k exactly.
        let time = f as f64 / frame_rate;
        for (c, &(dof, base, rotation)) in channel_dofs.iter().enumerate() {
            let line = tokens.line();
            let value = tokens.number(&format!("frame {} of {frames}, channel {} of {per_frame}", f + 1, c + 1)).map_err(|e| {
                if tokens.peek().is_none() && e.contains("ends") {
                    format!("line {line}: the file ends in frame {} of {frames} (channel {} of {per_frame})", f + 1, c + 1)
                } else {
                    e
                }
            })?;
            let v = if rotation {
                value.to_radians()
            } else {
                base + value
            };
            keys[dof].push(Key::new(time, v).with_interpolation(Interpolation::Linear));
        }
    }
    if let Some(t) = tokens.peek() {
        return Err(format!(
            "line {}: more values than {frames} frames of {per_frame} channels",
            t.line
        ));
    }
    let mut doc = Document::new(name, skeleton);
    if frames > 0 {
        let mut clip = Clip::new(name, &doc.skeleton);
        clip.frame_rate = frame_rate;
        clip.duration = (frames - 1) as f64 * frame_time;
        clip.looping = true;
        for (dof, list) in keys.into_iter().enumerate() {
            if !list.is_empty()
                && let Some(curve) = clip.curve_mut(dof)
            {
                *curve = Curve::from_keys(list).map_err(|e| format!("MOTION: {e}"))?;
            }
        }
        doc.clip = Some(clip);
    }
    Ok(doc)
}
