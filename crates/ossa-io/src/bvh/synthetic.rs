//! A synthetic BVH for scaling tests and benchmarks: a wide, flat rig of any size.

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
