//! The joints that touch the floor, found by name: per side a toe (`LeftToe`, `Toes_L`, `toe_l`,
//! `LeftToeBase`, `mixamorig:LeftToeBase`) and a heel (a `heel` joint, else the ankle or foot:
//! `LeftAnkle`, `LeftFoot`, `foot_l`), each planted on its own.
//!
//! And by structure, where the names leave a side without a toe or a heel (a capture whose feet
//! end in `L_toe_tip_jnt`: tips, ends and nubs are no toes by name): the leg chains end in the
//! lowest leaf joint of each side in the rest pose (below a joint the names found); that leaf is
//! the toe and the joint two above it (tip → ball → ankle) the heel. [`Foot::found_by`] says which way each was found.

use serde::{Deserialize, Serialize};

use super::MocapError;
use crate::skeleton::Skeleton;

/// Which side of the body a joint is on.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The left side.
    Left,
    /// The right side.
    Right,
}

/// What part of the foot a contact joint is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// The toe (ball of the foot): its joint's origin.
    Toe,
    /// The heel: a heel joint's origin, or the ankle's where the rig has no heel joint.
    Heel,
}

/// A joint that touches the floor: a toe or a heel (or ankle).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Foot {
    /// The bone whose origin touches the floor.
    pub bone: usize,
    /// Its name.
    pub name: String,
    /// Its side, when the name says.
    pub side: Option<Side>,
    /// Toe or heel.
    pub kind: ContactKind,
    /// Whether its name or the skeleton's structure chose it.
    #[serde(default)]
    pub found_by: FoundBy,
}

/// How a contact joint was chosen.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FoundBy {
    /// Its name says toe, heel, ankle or foot (or the user named it).
    #[default]
    Name,
    /// It ends a leg chain (the lowest leaf of its side), or sits two joints above that end.
    Structure,
}

impl Foot {
    /// `L_toe_tip_jnt (left toe, by structure)`, for reports.
    pub fn describe(&self) -> String {
        let side = match self.side {
            Some(Side::Left) => "left ",
            Some(Side::Right) => "right ",
            None => "",
        };
        let kind = match self.kind {
            ContactKind::Toe => "toe",
            ContactKind::Heel => "heel",
        };
        let by = match self.found_by {
            FoundBy::Name => "name",
            FoundBy::Structure => "structure",
        };
        format!("{} ({side}{kind}, by {by})", self.name)
    }
}

/// The name without a namespace (`mixamorig:LeftFoot` → `LeftFoot`).
fn base_name(name: &str) -> &str {
    name.rsplit([':', '|']).next().unwrap_or(name)
}

/// The side a bone name says: `Left…`, `L_…`, `…_L`, `….L`, `LFoot` (an upper-case L before an
/// upper-case letter), and the same for right.
pub fn side_of(name: &str) -> Option<Side> {
    let base = base_name(name);
    let lower = base.to_ascii_lowercase();
    let says = |word: &str, letter: char| {
        let upper = letter.to_ascii_uppercase();
        let mut chars = base.chars();
        lower.starts_with(word)
            || lower.contains(&format!("_{word}"))
            || [format!("{letter}_"), format!("{letter}.")]
                .iter()
                .any(|p| lower.starts_with(p.as_str()))
            || [
                format!("_{letter}"),
                format!(".{letter}"),
                format!(" {letter}"),
            ]
            .iter()
            .any(|s| lower.ends_with(s.as_str()))
            || (chars.next() == Some(upper) && chars.next().is_some_and(|c| c.is_ascii_uppercase()))
    };
    match (says("left", 'l'), says("right", 'r')) {
        (true, false) => Some(Side::Left),
        (false, true) => Some(Side::Right),
        _ => None,
    }
}

/// What a bone name says it is: a toe, a heel (heel joints rank above ankles), or neither.
/// Returns the kind and a rank (lower is better).
fn contact_of(name: &str) -> Option<(ContactKind, u8)> {
    let lower = base_name(name).to_ascii_lowercase();
    if lower.contains("end") || lower.contains("tip") || lower.contains("nub") {
        return None;
    }
    if lower.contains("toe") {
        Some((ContactKind::Toe, 0))
    } else if lower.contains("heel") {
        Some((ContactKind::Heel, 0))
    } else if lower.contains("ankle") || lower.contains("foot") {
        Some((ContactKind::Heel, 1))
    } else {
        None
    }
}

/// The contact joints of `skeleton` by name: per side the first toe and the best heel (a heel
/// joint, else the first ankle or foot), in bone order.
pub fn find_feet(skeleton: &Skeleton) -> Vec<Foot> {
    let mut best: Vec<(Foot, u8)> = Vec::new();
    for (bone, b) in skeleton.bones().iter().enumerate() {
        let Some((kind, rank)) = contact_of(&b.name) else {
            continue;
        };
        let side = side_of(&b.name);
        let foot = Foot {
            bone,
            name: b.name.clone(),
            side,
            kind,
            found_by: FoundBy::Name,
        };
        match best
            .iter_mut()
            .find(|(f, _)| f.side == side && f.kind == kind)
        {
            Some(slot) if rank < slot.1 => *slot = (foot, rank),
            Some(_) => {}
            None => best.push((foot, rank)),
        }
    }
    let mut feet: Vec<Foot> = best.into_iter().map(|(f, _)| f).collect();
    add_leg_ends(skeleton, &mut feet);
    feet.sort_by_key(|f| f.bone);
    feet
}

/// The side of `bone`: what its name or an ancestor's says, else where it lies (`x` beyond the
/// root's: +X is the left of a character facing +Z).
fn side_by_structure(skeleton: &Skeleton, bone: usize, world_x: &[f32]) -> Side {
    skeleton
        .ancestors(bone)
        .find_map(|b| side_of(&skeleton.bones()[b].name))
        .unwrap_or_else(|| {
            let root = skeleton.ancestors(bone).last().unwrap_or(bone);
            if world_x[bone] >= world_x[root] {
                Side::Left
            } else {
                Side::Right
            }
        })
}

/// Fills in, per side, a toe and a heel the names did not give: the lowest leaf of the side in
/// the rest pose (the end of its leg chain) and the joint two above it, for a side whose names
/// gave a contact joint above that leaf (so arms and tails are never taken for legs).
fn add_leg_ends(skeleton: &Skeleton, feet: &mut Vec<Foot>) {
    let bones = skeleton.bones();
    let mut has_child = vec![false; bones.len()];
    for b in bones {
        if let Some(p) = b.parent {
            has_child[p] = true;
        }
    }
    let world = crate::fk::world_transforms(skeleton, &skeleton.rest_pose());
    let x: Vec<f32> = world.iter().map(|m| m.translation.x).collect();
    for side in [Side::Left, Side::Right] {
        let lowest = (0..bones.len())
            .filter(|&b| !has_child[b] && bones[b].parent.is_some())
            .filter(|&b| side_by_structure(skeleton, b, &x) == side)
            .min_by(|&a, &b| world[a].translation.y.total_cmp(&world[b].translation.y));
        let Some(leaf) = lowest else {
            continue;
        };
        // Only a leg: the names found a contact joint of this side above the leaf.
        let named_above = feet
            .iter()
            .any(|f| f.side == Some(side) && skeleton.ancestors(leaf).any(|a| a == f.bone));
        if !named_above {
            continue;
        }
        let has = |feet: &[Foot], kind| feet.iter().any(|f| f.side == Some(side) && f.kind == kind);
        let wanted = [
            (!has(feet, ContactKind::Toe)).then_some((leaf, ContactKind::Toe)),
            skeleton
                .ancestors(leaf)
                .nth(2)
                .filter(|_| !has(feet, ContactKind::Heel))
                .map(|heel| (heel, ContactKind::Heel)),
        ];
        for (bone, kind) in wanted.into_iter().flatten() {
            if !feet.iter().any(|f| f.bone == bone) {
                feet.push(Foot {
                    bone,
                    name: bones[bone].name.clone(),
                    side: Some(side),
                    kind,
                    found_by: FoundBy::Structure,
                });
            }
        }
    }
}

/// The contact joints named `names` (kind and side from the name; a name that says neither toe
/// nor heel counts as a heel).
pub fn feet_named(skeleton: &Skeleton, names: &[&str]) -> Result<Vec<Foot>, MocapError> {
    names
        .iter()
        .map(|&name| {
            let bone = skeleton
                .bone_index(name.trim())
                .ok_or_else(|| MocapError::UnknownBone(name.trim().to_string()))?;
            let kind = contact_of(name).map_or(ContactKind::Heel, |(k, _)| k);
            Ok(Foot {
                bone,
                name: skeleton.bones()[bone].name.clone(),
                side: side_of(name),
                kind,
                found_by: FoundBy::Name,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_in_the_usual_spellings() {
        for left in [
            "LeftToe",
            "Toes_L",
            "toe_l",
            "LeftToeBase",
            "mixamorig:LeftToeBase",
            "L_Foot",
            "LFoot",
            "foot.L",
        ] {
            assert_eq!(side_of(left), Some(Side::Left), "{left}");
        }
        for right in [
            "RightToe",
            "Toes_R",
            "toe_r",
            "mixamorig:RightFoot",
            "RAnkle",
        ] {
            assert_eq!(side_of(right), Some(Side::Right), "{right}");
        }
        assert_eq!(side_of("Hips"), None);
        assert_eq!(
            side_of("LowerBack"),
            None,
            "an L before a lower-case letter"
        );
    }

    #[test]
    fn toes_heels_and_ankles() {
        assert_eq!(contact_of("LeftToeBase"), Some((ContactKind::Toe, 0)));
        assert_eq!(contact_of("mixamorig:LeftToe_End"), None);
        assert_eq!(contact_of("LeftAnkle"), Some((ContactKind::Heel, 1)));
        assert_eq!(contact_of("heel_l"), Some((ContactKind::Heel, 0)));
        assert_eq!(contact_of("LeftKnee"), None);
    }
}
