//! Canonical humanoid roles from bone names: every naming scheme ossa knows (its own humanoid,
//! CMU `LeftUpLeg`/`LeftHip`, Bandai Namco `UpperLeg_L`, Mixamo `mixamorig:LeftArm`, Unreal's
//! mannequin `thigh_l`/`calf_l`/`upperarm_l`, VRM `leftUpperLeg`) normalised to a [`Role`]:
//! a body part and, for limbs, a side.

use serde::{Deserialize, Serialize};

use crate::mocap::Side;
use crate::mocap::feet::side_of;

/// A part of a humanoid body. Several bones may share a part (a spine of three bones, CMU's
/// `lowerneck` and `Neck`): they form a chain, ordered from the root outwards.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyPart {
    /// The pelvis, where legs and spine meet.
    Hips,
    /// The spine and chest bones between hips and neck.
    Spine,
    /// The neck.
    Neck,
    /// The head.
    Head,
    /// The clavicle (collar, Mixamo's `Shoulder`).
    Clavicle,
    /// The upper arm (`shoulder` joint when a clavicle is there too).
    UpperArm,
    /// The forearm (`elbow` joint).
    LowerArm,
    /// The hand (`wrist` joint).
    Hand,
    /// The thumb's first joint.
    Thumb,
    /// The index (or CMU's single `Fingers`) first joint.
    Index,
    /// The thigh (`hip` joint with a side, `UpLeg`).
    UpperLeg,
    /// The shin (`knee` joint, `calf`, Mixamo's `Leg`).
    LowerLeg,
    /// The foot (`ankle` joint).
    Foot,
    /// The toes (`ToeBase`, Unreal's `ball`).
    Toes,
}

impl BodyPart {
    /// Whether the part comes in a left and a right one.
    pub fn is_lateral(self) -> bool {
        !matches!(
            self,
            BodyPart::Hips | BodyPart::Spine | BodyPart::Neck | BodyPart::Head
        )
    }

    /// The part in words (`upper arm`), for messages.
    pub fn label(self) -> &'static str {
        match self {
            BodyPart::Hips => "hips",
            BodyPart::Spine => "spine",
            BodyPart::Neck => "neck",
            BodyPart::Head => "head",
            BodyPart::Clavicle => "clavicle",
            BodyPart::UpperArm => "upper arm",
            BodyPart::LowerArm => "forearm",
            BodyPart::Hand => "hand",
            BodyPart::Thumb => "thumb",
            BodyPart::Index => "index finger",
            BodyPart::UpperLeg => "thigh",
            BodyPart::LowerLeg => "shin",
            BodyPart::Foot => "foot",
            BodyPart::Toes => "toes",
        }
    }
}

/// What a bone is in a humanoid: its body part and, for a lateral part, its side (`None` when
/// the name does not say; the rest pose's x decides later).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Role {
    /// The body part.
    pub part: BodyPart,
    /// Left or right (lateral parts only).
    pub side: Option<Side>,
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.side {
            Some(Side::Left) => write!(f, "left {}", self.part.label()),
            Some(Side::Right) => write!(f, "right {}", self.part.label()),
            None => f.write_str(self.part.label()),
        }
    }
}

/// The name without a namespace (`mixamorig:LeftArm` → `LeftArm`, `Armature|Hips` → `Hips`) and
/// without a glued `mixamorig` prefix.
pub fn base_name(name: &str) -> &str {
    let base = name.rsplit([':', '|']).next().unwrap_or(name);
    let lower_prefix = base.get(..9).map(str::to_ascii_lowercase);
    if lower_prefix.as_deref() == Some("mixamorig") && base.len() > 9 {
        base[9..].trim_start_matches(['_', '.'])
    } else {
        base
    }
}

/// The base name in lower case with separators and the side marker removed (`UpperLeg_L` →
/// `upperleg`, `LeftUpLeg` → `upleg`, `LHipJoint` → `hipjoint`, `spine_01` → `spine01`).
pub fn part_word(name: &str) -> String {
    let base = base_name(name);
    let lower = base.to_ascii_lowercase();
    let mut word: &str = &lower;
    for prefix in ["left", "right", "l_", "r_", "l.", "r."] {
        if let Some(rest) = word.strip_prefix(prefix) {
            word = rest;
            break;
        }
    }
    for suffix in ["_l", "_r", ".l", ".r", " l", " r", "_left", "_right"] {
        if let Some(rest) = word.strip_suffix(suffix) {
            word = rest;
            break;
        }
    }
    // `LFoot`, `RThumb`: an upper-case L or R before another upper-case letter.
    let mut chars = base.chars();
    if word.len() == lower.len()
        && matches!(chars.next(), Some('L' | 'R'))
        && chars.next().is_some_and(|c| c.is_ascii_uppercase())
    {
        word = &word[1..];
    }
    word.chars().filter(char::is_ascii_alphanumeric).collect()
}

/// The body part a lateral bone's word names, if any (checked longest word first, so
/// `forearm` is not an `arm` and `lowerleg` not a `leg`).
fn lateral_part(word: &str) -> Option<BodyPart> {
    const WORDS: [(&str, BodyPart); 22] = [
        ("thumb", BodyPart::Thumb),
        ("index", BodyPart::Index),
        ("finger", BodyPart::Index),
        ("clavicle", BodyPart::Clavicle),
        ("collar", BodyPart::Clavicle),
        ("forearm", BodyPart::LowerArm),
        ("lowerarm", BodyPart::LowerArm),
        ("elbow", BodyPart::LowerArm),
        ("upperarm", BodyPart::UpperArm),
        ("shoulder", BodyPart::UpperArm),
        ("hand", BodyPart::Hand),
        ("wrist", BodyPart::Hand),
        ("upleg", BodyPart::UpperLeg),
        ("upperleg", BodyPart::UpperLeg),
        ("thigh", BodyPart::UpperLeg),
        ("lowerleg", BodyPart::LowerLeg),
        ("calf", BodyPart::LowerLeg),
        ("shin", BodyPart::LowerLeg),
        ("knee", BodyPart::LowerLeg),
        ("toe", BodyPart::Toes),
        ("ankle", BodyPart::Foot),
        ("foot", BodyPart::Foot),
    ];
    if let Some((_, part)) = WORDS.iter().find(|(w, _)| word.contains(w)) {
        return Some(*part);
    }
    match word.trim_end_matches(|c: char| c.is_ascii_digit()) {
        "arm" => Some(BodyPart::UpperArm),
        "leg" => Some(BodyPart::LowerLeg),
        "hip" | "hips" => Some(BodyPart::UpperLeg),
        "ball" => Some(BodyPart::Toes),
        _ => None,
    }
}

/// The body part a middle bone's word names, if any.
fn middle_part(word: &str) -> Option<BodyPart> {
    let stem = word.trim_end_matches(|c: char| c.is_ascii_digit());
    if matches!(stem, "hips" | "hip" | "pelvis") {
        Some(BodyPart::Hips)
    } else if [
        "spine",
        "chest",
        "lowerback",
        "upperback",
        "torso",
        "abdomen",
    ]
    .iter()
    .any(|w| word.contains(w))
    {
        Some(BodyPart::Spine)
    } else if word.contains("neck") {
        Some(BodyPart::Neck)
    } else if word.contains("head") {
        Some(BodyPart::Head)
    } else {
        None
    }
}

/// The role `name` says, if it says one. End bones (`_End`, `Nub`, `Tip`, `Site`), fingers
/// other than thumb and index, and CMU's zero-length `LHipJoint` have none.
pub fn role_of(name: &str) -> Option<Role> {
    let word = part_word(name);
    let skipped = [
        "end", "nub", "tip", "site", "hipjoint", "middle", "ring", "pinky",
    ];
    if word.is_empty() || skipped.iter().any(|w| word.contains(w)) {
        return None;
    }
    let side = side_of(name);
    if let Some(part) = middle_part(&word).filter(|_| side.is_none() || word.contains("head")) {
        return Some(Role { part, side: None });
    }
    // `lhand`, `rhand`: a side letter glued on in lower case.
    let glued = word
        .strip_prefix('l')
        .map(|w| (w, Side::Left))
        .or_else(|| word.strip_prefix('r').map(|w| (w, Side::Right)))
        .filter(|_| side.is_none())
        .and_then(|(rest, side)| lateral_part(rest).map(|part| (part, side)));
    if let Some((part, side)) = glued {
        return Some(Role {
            part,
            side: Some(side),
        });
    }
    lateral_part(&word).map(|part| Role { part, side })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn role(part: BodyPart, side: Option<Side>) -> Option<Role> {
        Some(Role { part, side })
    }

    #[test]
    fn every_naming_scheme_names_the_thigh() {
        let left = role(BodyPart::UpperLeg, Some(Side::Left));
        for name in [
            "thigh_l",
            "LeftUpLeg",
            "LeftHip",
            "UpperLeg_L",
            "mixamorig:LeftUpLeg",
            "leftUpperLeg",
        ] {
            assert_eq!(role_of(name), left, "{name}");
        }
        assert_eq!(
            role_of("RightUpLeg"),
            role(BodyPart::UpperLeg, Some(Side::Right))
        );
    }

    #[test]
    fn shins_arms_and_the_middle() {
        let l = Some(Side::Left);
        assert_eq!(role_of("calf_l"), role(BodyPart::LowerLeg, l));
        assert_eq!(role_of("mixamorig:LeftLeg"), role(BodyPart::LowerLeg, l));
        assert_eq!(role_of("LeftKnee"), role(BodyPart::LowerLeg, l));
        assert_eq!(role_of("leftLowerLeg"), role(BodyPart::LowerLeg, l));
        assert_eq!(
            role_of("mixamorig:LeftForeArm"),
            role(BodyPart::LowerArm, l)
        );
        assert_eq!(role_of("upperarm_l"), role(BodyPart::UpperArm, l));
        assert_eq!(role_of("mixamorig:LeftArm"), role(BodyPart::UpperArm, l));
        assert_eq!(role_of("LeftCollar"), role(BodyPart::Clavicle, l));
        assert_eq!(role_of("ball_l"), role(BodyPart::Toes, l));
        assert_eq!(role_of("Toes_L"), role(BodyPart::Toes, l));
        assert_eq!(role_of("lhand"), role(BodyPart::Hand, l));
        assert_eq!(role_of("RThumb"), role(BodyPart::Thumb, Some(Side::Right)));
        assert_eq!(role_of("hip"), role(BodyPart::Hips, None));
        assert_eq!(role_of("mixamorig:Hips"), role(BodyPart::Hips, None));
        assert_eq!(role_of("spine_03"), role(BodyPart::Spine, None));
        assert_eq!(role_of("Chest2"), role(BodyPart::Spine, None));
        assert_eq!(role_of("lowerneck"), role(BodyPart::Neck, None));
        assert_eq!(role_of("mixamorig:HeadTop_End"), None);
        assert_eq!(role_of("LHipJoint"), None);
        assert_eq!(role_of("mixamorig:LeftToe_End"), None);
        assert_eq!(role_of("Cylinder"), None);
        assert_eq!(
            role_of("thumb_01_r"),
            role(BodyPart::Thumb, Some(Side::Right))
        );
    }
}
