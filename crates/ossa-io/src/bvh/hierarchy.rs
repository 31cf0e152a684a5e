//! HIERARCHY: joints with their OFFSET, CHANNELS and End Site, and the joint each channel list
//! becomes.

use glam::Vec3;

use super::error::ParseError;
use super::tokens::Tokens;
use ossa_model::joint::{Chart, Joint};
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::MAX_BONES;

/// What one channel drives.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) enum ChannelKind {
    /// Position along axis 0..3 (added to the joint's OFFSET).
    Position(usize),
    /// Rotation about axis 0..3, degrees.
    Rotation(usize),
}

/// A joint as read from HIERARCHY.
pub(super) struct JointSpec {
    /// The name as written (may contain spaces).
    pub name: String,
    /// The parent joint's index.
    pub parent: Option<usize>,
    /// OFFSET.
    pub offset: Vec3,
    /// CHANNELS, in file order.
    pub channels: Vec<ChannelKind>,
    /// The line of CHANNELS (or of the joint's `{`).
    pub channels_line: usize,
    /// The End Site's OFFSET, if the joint has one.
    pub end_site: Option<Vec3>,
}

/// Every ROOT block of HIERARCHY (after the `HIERARCHY` keyword), joints parents first.
pub(super) fn parse_roots(tokens: &mut Tokens) -> Result<Vec<JointSpec>, ParseError> {
    let mut joints = Vec::new();
    while tokens
        .peek()
        .is_some_and(|t| t.text.eq_ignore_ascii_case("ROOT"))
    {
        tokens.skip();
        parse_tree(tokens, &mut joints)?;
    }
    if joints.is_empty() {
        return Err(ParseError::NoRoot(tokens.line()));
    }
    Ok(joints)
}

/// The joint block after `ROOT`/`JOINT` up to its `{`, appended to `joints`; returns its index.
/// Refuses more than [`MAX_BONES`] joints.
fn open_joint(
    tokens: &mut Tokens,
    parent: Option<usize>,
    joints: &mut Vec<JointSpec>,
) -> Result<usize, ParseError> {
    if joints.len() >= MAX_BONES {
        return Err(ParseError::TooManyJoints(tokens.line()));
    }
    let name = tokens.rest_of_line("a joint name")?;
    tokens.expect("{")?;
    joints.push(JointSpec {
        name,
        parent,
        offset: Vec3::ZERO,
        channels: Vec::new(),
        channels_line: tokens.line(),
        end_site: None,
    });
    Ok(joints.len() - 1)
}

/// One root's joint block (after `ROOT`) and all its descendants, appended to `joints`. Read
/// with a stack of open joints, not recursion: nesting depth is the file's to choose.
fn parse_tree(tokens: &mut Tokens, joints: &mut Vec<JointSpec>) -> Result<(), ParseError> {
    let mut open = vec![open_joint(tokens, None, joints)?];
    while let Some(&index) = open.last() {
        let t = tokens.take("'}' closing joint")?;
        match t.text.to_ascii_uppercase().as_str() {
            "OFFSET" => joints[index].offset = read_vec3(tokens, "OFFSET")?,
            "CHANNELS" => {
                joints[index].channels_line = t.line;
                joints[index].channels = parse_channels(tokens, t.line)?;
            }
            "JOINT" => open.push(open_joint(tokens, Some(index), joints)?),
            "END" => {
                tokens.expect("Site")?;
                tokens.expect("{")?;
                tokens.expect("OFFSET")?;
                joints[index].end_site = Some(read_vec3(tokens, "End Site OFFSET")?);
                tokens.expect("}")?;
            }
            "}" => {
                open.pop();
            }
            other => {
                return Err(ParseError::UnexpectedInJoint {
                    line: t.line,
                    word: other.to_string(),
                    joint: joints[index].name.clone(),
                });
            }
        }
    }
    Ok(())
}

/// The count and names after `CHANNELS` (on line `line`).
fn parse_channels(tokens: &mut Tokens, line: usize) -> Result<Vec<ChannelKind>, ParseError> {
    let count = tokens.number("CHANNELS count")?;
    if count < 0.0 || count.fract() != 0.0 || count > 6.0 {
        return Err(ParseError::ChannelCount { line, count });
    }
    let mut channels = Vec::with_capacity(count as usize);
    for _ in 0..count as usize {
        let c = tokens.take("a channel name")?;
        let unknown = || ParseError::UnknownChannel {
            line: c.line,
            name: c.text.to_string(),
        };
        let axis = match c.text.chars().next().map(|ch| ch.to_ascii_lowercase()) {
            Some('x') => 0,
            Some('y') => 1,
            Some('z') => 2,
            _ => return Err(unknown()),
        };
        let kind = match c.text[1..].to_ascii_lowercase().as_str() {
            "position" => ChannelKind::Position(axis),
            "rotation" => ChannelKind::Rotation(axis),
            _ => return Err(unknown()),
        };
        if channels.contains(&kind) {
            return Err(ParseError::DuplicateChannel {
                line: c.line,
                name: c.text.to_string(),
            });
        }
        channels.push(kind);
    }
    Ok(channels)
}

fn read_vec3(tokens: &mut Tokens, what: &str) -> Result<Vec3, ParseError> {
    let x = tokens.number(what)?;
    let y = tokens.number(what)?;
    let z = tokens.number(what)?;
    Ok(Vec3::new(x as f32, y as f32, z as f32))
}

/// The joint for a channel list, and for each channel the index of its coordinate in the joint.
pub(super) fn joint_for(spec: &JointSpec) -> Result<(Joint, Vec<usize>), ParseError> {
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
    let order = match axes.as_slice() {
        [a, b, c] => EulerOrder::from_axes([*a, *b, *c], true),
        _ => None,
    };
    let Some(order) = order else {
        return Err(ParseError::NotAnEulerOrder {
            line,
            axes: rotations,
        });
    };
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
