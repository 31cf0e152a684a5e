//! Issue 23 ("Smaller"): a capture whose feet end in toe-tip joints gets its contact joints from
//! the structure too, and says which were used.

use ossa_model::joint::Joint;
use ossa_model::mocap::{ContactKind, FoundBy, Side, find_feet};
use ossa_model::rigs;
use ossa_model::skeleton::{Bone, Skeleton};

use glam::Vec3;

/// The leg of a capture like the public toolkit's walk: hip, knee, ankle, ball, toe tip.
fn toolkit_rig() -> Skeleton {
    let ball = || Joint::Ball {
        chart: ossa_model::joint::Chart::Quaternion,
        limits: Default::default(),
    };
    let mut bones = vec![Bone::new("Hips", None, Vec3::new(0.0, 0.9, 0.0), ball())];
    for (prefix, x) in [("L", 0.1), ("R", -0.1)] {
        let names = ["hip", "knee", "ankle", "ball", "toe_tip"];
        let offsets = [
            Vec3::new(x, -0.05, 0.0),
            Vec3::new(0.0, -0.4, 0.0),
            Vec3::new(0.0, -0.4, 0.0),
            Vec3::new(0.0, -0.05, 0.1),
            Vec3::new(0.0, -0.0, 0.05),
        ];
        let mut parent = 0;
        for (n, o) in names.iter().zip(offsets) {
            bones.push(Bone::new(
                &format!("{prefix}_{n}_jnt"),
                Some(parent),
                o,
                ball(),
            ));
            parent = bones.len() - 1;
        }
    }
    Skeleton::new(bones).unwrap()
}

#[test]
fn toe_tips_are_found_by_structure_below_the_named_ankles() {
    let s = toolkit_rig();
    let feet = find_feet(&s);
    let described: Vec<String> = feet.iter().map(|f| f.describe()).collect();
    assert_eq!(
        described,
        [
            "L_ankle_jnt (left heel, by name)",
            "L_toe_tip_jnt (left toe, by structure)",
            "R_ankle_jnt (right heel, by name)",
            "R_toe_tip_jnt (right toe, by structure)",
        ]
    );
    let toe = feet.iter().find(|f| f.kind == ContactKind::Toe).unwrap();
    assert_eq!(
        (toe.side, toe.found_by),
        (Some(Side::Left), FoundBy::Structure)
    );
}

#[test]
fn named_feet_are_kept_and_arms_are_never_legs() {
    let h = rigs::humanoid();
    let feet = find_feet(&h);
    assert!(feet.iter().all(|f| f.found_by == FoundBy::Name), "{feet:?}");
    let names: Vec<&str> = feet.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["foot_l", "toe_l", "foot_r", "toe_r"]);
    // A rig without named feet gets none from its structure (its leaves are hands, tools).
    assert!(find_feet(&rigs::arm()).is_empty());
}
