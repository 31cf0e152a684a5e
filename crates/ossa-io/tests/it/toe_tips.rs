//! Issue 23 ("Smaller"): a BVH capture whose feet end in toe-tip joints gets its toes from the
//! skeleton's structure (the names give only the ankles).

use ossa_io::bvh::parse_document;
use ossa_model::mocap::{FoundBy, find_feet};

/// One leg's joints, nested, as the toolkit writes them.
fn leg(side: &str, x: f32) -> String {
    let names = ["hip", "knee", "ankle", "ball", "toe_tip"];
    let offsets = [
        format!("{x} -5 0"),
        "0 -40 0".into(),
        "0 -40 0".into(),
        "0 -5 10".into(),
        "0 0 5".into(),
    ];
    let mut text = String::new();
    for (n, o) in names.iter().zip(&offsets) {
        text.push_str(&format!(
            "JOINT {side}_{n}_jnt\n{{\nOFFSET {o}\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
        ));
    }
    text.push_str("End Site\n{\nOFFSET 0 0 2\n}\n");
    text.push_str(&"}\n".repeat(names.len()));
    text
}

#[test]
fn a_bvh_with_toe_tip_joints_plants_the_tips() {
    let mut text = String::from(
        "HIERARCHY\nROOT Hips\n{\nOFFSET 0 90 0\nCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
    );
    text.push_str(&leg("L", 10.0));
    text.push_str(&leg("R", -10.0));
    text.push_str("}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n");
    text.push_str(&"0 ".repeat(6 + 2 * 5 * 3));
    text.push('\n');
    let doc = parse_document(&text, "walk", None).unwrap();
    let feet = find_feet(&doc.skeleton);
    let used: Vec<String> = feet.iter().map(|f| f.describe()).collect();
    assert_eq!(
        used,
        [
            "L_ankle_jnt (left heel, by name)",
            "L_toe_tip_jnt (left toe, by structure)",
            "R_ankle_jnt (right heel, by name)",
            "R_toe_tip_jnt (right toe, by structure)",
        ]
    );
    assert_eq!(
        feet.iter()
            .filter(|f| f.found_by == FoundBy::Structure)
            .count(),
        2
    );
}
