//! The joints that touch the floor, found by name: per side a toe (`LeftToe`, `Toes_L`, `toe_l`,
//! `LeftToeBase`, `mixamorig:LeftToeBase`) and a heel (a `heel` joint, else the ankle or foot:
//! `LeftAnkle`, `LeftFoot`, `foot_l`), each planted on its own.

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
    feet.sort_by_key(|f| f.bone);
    feet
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
