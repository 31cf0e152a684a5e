//! Synthetic BVH files for scaling tests and benchmarks: a wide, flat rig ([`fan`]), and a
//! chain or a binary tree ([`shaped`]) of any size.

use std::fmt::Write;

/// A root (6 channels) with `joints - 1` leaf joints one unit above it (3 rotation channels and
/// an end site each), all named `name` (`j1`, `j2`, … when `None`), and one frame keying every
/// channel (0 to 6 degrees or units).
pub fn fan(joints: usize, name: Option<&str>) -> String {
    let mut text = String::with_capacity(80 * joints.max(1));
    text.push_str("HIERARCHY\nROOT root\n{\nOFFSET 0 0 0\n");
    text.push_str("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n");
    for i in 1..joints {
        let _ = match name {
            Some(n) => writeln!(text, "JOINT {n}"),
            None => writeln!(text, "JOINT j{i}"),
        };
        text.push_str("{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n");
        text.push_str("End Site\n{\nOFFSET 0 1 0\n}\n}\n");
    }
    text.push_str("}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n");
    for k in 0..6 + 3 * joints.saturating_sub(1) {
        let _ = write!(text, "{} ", k % 7);
    }
    text.push('\n');
    text
}

/// The shape of a [`shaped`] rig.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Every joint a child of the root ([`fan`]).
    Fan,
    /// Each joint the child of the one before (depth = joints).
    Chain,
    /// Joint `i`'s parent is joint `(i - 1) / 2` (depth ≈ log₂ joints).
    BinaryTree,
}

/// A BVH of `joints` joints (`j0` the root with 6 channels, the others 3 rotation channels and
/// an end site where they have no child) in `shape`, with one frame keying every channel.
pub fn shaped(shape: Shape, joints: usize) -> String {
    let joints = joints.max(1);
    if shape == Shape::Fan {
        return fan(joints, None);
    }
    let parent = |i: usize| match shape {
        Shape::Chain => i - 1,
        _ => (i - 1) / 2,
    };
    let mut children = vec![Vec::new(); joints];
    for i in 1..joints {
        children[parent(i)].push(i);
    }
    let mut text = String::with_capacity(80 * joints);
    text.push_str("HIERARCHY\n");
    // Depth first without recursion (a chain is 10^5 deep): (joint, whether it is being closed).
    let mut stack = vec![(0usize, false)];
    while let Some((j, close)) = stack.pop() {
        if close {
            text.push_str("}\n");
            continue;
        }
        if j == 0 {
            text.push_str("ROOT j0\n{\nOFFSET 0 0 0\n");
            text.push_str(
                "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
            );
        } else {
            let _ = writeln!(
                text,
                "JOINT j{j}\n{{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation"
            );
        }
        if children[j].is_empty() {
            text.push_str("End Site\n{\nOFFSET 0 1 0\n}\n");
        }
        stack.push((j, true));
        stack.extend(children[j].iter().rev().map(|&c| (c, false)));
    }
    text.push_str("MOTION\nFrames: 1\nFrame Time: 0.033333\n");
    for k in 0..6 + 3 * (joints - 1) {
        let _ = write!(text, "{} ", k % 7);
    }
    text.push('\n');
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fan_parses_to_its_joints_and_keys_every_coordinate() {
        let doc =
            crate::bvh::parse(&fan(5, None), "fan.bvh", "fan").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(doc.skeleton.len(), 5);
        assert_eq!(doc.skeleton.bones()[4].name, "j4");
        let clip = doc.clip.unwrap_or_else(|| panic!("a clip"));
        assert_eq!(clip.key_count(), 6 + 3 * 4);
        let same = crate::bvh::parse(&fan(3, Some("same")), "same.bvh", "same");
        assert_eq!(
            same.map(|d| d.skeleton.bones()[2].name.clone())
                .ok()
                .as_deref(),
            Some("same_2")
        );
    }
}
