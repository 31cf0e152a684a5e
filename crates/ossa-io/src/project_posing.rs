//! The posing parts of a project file: the IK layer's targets (pins' places and weights, limb
//! targets with their poles) and the pose library. Files without them (older versions) still
//! load: their pins then hold where the opened pose puts them.
//!
//! A pin holds its bone's whole transform unless its target says `"position_only": true`; its
//! held orientation is stored as `"orientation": [x, y, z, w]` (world). A pin target without an
//! orientation (files written before pins held orientation) reads as a whole-transform pin
//! holding the orientation the opened pose gives the bone, as its place does for a pin without
//! a target.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use ossa_model::animation::{LibraryBone, LibraryPose};
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::ik::{HoldKind, HoldTarget};

/// One IK layer target as stored.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct HoldTargetFile {
    /// The held bone's name.
    pub bone: String,
    /// `"pin"` or `"limb"`.
    pub kind: String,
    /// Where its origin belongs, world meters.
    pub at: [f32; 3],
    /// Weight 0–1 (absent: 1).
    #[serde(default = "one")]
    pub weight: f64,
    /// Limb targets: where the middle joint turns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pole: Option<[f32; 3]>,
    /// Pins: the held world orientation, quaternion `[x, y, z, w]` (absent: the opened pose's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<[f32; 4]>,
    /// Pins: hold only the origin (absent: false, the whole transform).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub position_only: bool,
}

/// One limb's placed pole as stored.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct LimbPoleFile {
    /// The limb's end bone (hand, foot), by name.
    pub bone: String,
    /// Where its middle joint turns, world meters.
    pub at: [f32; 3],
}

/// The limbs' placed poles of `doc` as stored.
pub fn limb_poles_to_file(doc: &Document) -> Vec<LimbPoleFile> {
    let bones = doc.skeleton.bones();
    doc.ik_layer
        .poles
        .iter()
        .filter(|p| p.0 < bones.len())
        .map(|&(end, at)| LimbPoleFile {
            bone: bones[end].name.clone(),
            at: at.to_array(),
        })
        .collect()
}

/// Reads the stored limb poles into `doc`. Errors name the entry and what is wrong with it.
pub fn read_limb_poles(doc: &mut Document, poles: &[LimbPoleFile]) -> Result<(), String> {
    for (i, p) in poles.iter().enumerate() {
        let bone = doc
            .skeleton
            .bone_index(&p.bone)
            .ok_or_else(|| format!("limb_poles[{i}]: no bone '{}'", p.bone))?;
        let end = ossa_model::ik::limb_of(&doc.skeleton, bone)
            .filter(|l| l.end == bone)
            .ok_or_else(|| format!("limb_poles[{i}]: '{}' does not end a limb", p.bone))?
            .end;
        let at = Vec3::from_array(p.at);
        if !at.is_finite() {
            return Err(format!("limb_poles[{i}]: the point is not finite"));
        }
        doc.ik_layer.poles.retain(|q| q.0 != end);
        doc.ik_layer.poles.push((end, at));
    }
    Ok(())
}

fn one() -> f64 {
    1.0
}

/// One library pose as stored.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct PoseFile {
    /// Its name.
    pub name: String,
    /// Per bone (by name), its joint coordinates.
    pub bones: Vec<PoseBoneFile>,
}

/// One bone's part of a stored library pose.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct PoseBoneFile {
    /// The bone's name.
    pub bone: String,
    /// Its coordinates.
    pub values: Vec<f64>,
}

/// The IK layer's targets of `doc` as stored.
pub fn targets_to_file(doc: &Document) -> Vec<HoldTargetFile> {
    let bones = doc.skeleton.bones();
    doc.ik_layer
        .targets
        .iter()
        .filter(|t| t.bone < bones.len())
        .map(|t| HoldTargetFile {
            bone: bones[t.bone].name.clone(),
            kind: match t.kind {
                HoldKind::Pin => "pin",
                HoldKind::Limb => "limb",
            }
            .into(),
            at: t.at.to_array(),
            weight: t.weight,
            pole: t.pole.map(|p| p.to_array()),
            orientation: t
                .orientation
                .filter(|_| t.kind == HoldKind::Pin)
                .map(|o| o.to_array()),
            position_only: t.position_only(),
        })
        .collect()
}

/// The pose library of `doc` as stored.
pub fn poses_to_file(doc: &Document) -> Vec<PoseFile> {
    doc.poses
        .iter()
        .map(|p| PoseFile {
            name: p.name.clone(),
            bones: p
                .bones
                .iter()
                .map(|b| PoseBoneFile {
                    bone: b.bone.clone(),
                    values: b.values.clone(),
                })
                .collect(),
        })
        .collect()
}

/// Reads the stored targets and poses into `doc` (after its pins and pose are read); a pin
/// without a stored target holds where the pose puts it. Errors name the part and the bone.
pub fn read_posing(
    doc: &mut Document,
    targets: &[HoldTargetFile],
    poses: &[PoseFile],
) -> Result<(), String> {
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    for (i, t) in targets.iter().enumerate() {
        let bone = doc
            .skeleton
            .bone_index(&t.bone)
            .ok_or_else(|| format!("ik_targets[{i}]: no bone '{}'", t.bone))?;
        let kind = match t.kind.as_str() {
            "pin" => HoldKind::Pin,
            "limb" => HoldKind::Limb,
            other => {
                return Err(format!(
                    "ik_targets[{i}]: kind \"{other}\", expected \"pin\" or \"limb\""
                ));
            }
        };
        let at = Vec3::from_array(t.at);
        let pole = t.pole.map(Vec3::from_array);
        if !at.is_finite() || pole.is_some_and(|p| !p.is_finite()) {
            return Err(format!("ik_targets[{i}]: a point is not finite"));
        }
        if !(0.0..=1.0).contains(&t.weight) {
            return Err(format!(
                "ik_targets[{i}]: weight {} is not between 0 and 1",
                t.weight
            ));
        }
        let orientation = t.orientation.map(Quat::from_array);
        if orientation.is_some_and(|o| !o.is_finite() || o.length() < 1e-6) {
            return Err(format!(
                "ik_targets[{i}]: the orientation is not a finite, non-zero quaternion"
            ));
        }
        let mut target = match kind {
            HoldKind::Pin => HoldTarget::pin(bone, world[bone], t.position_only),
            HoldKind::Limb => HoldTarget::new(bone, at, kind),
        };
        target.at = at;
        if !t.position_only && kind == HoldKind::Pin {
            target.orientation = orientation.map(Quat::normalize).or(target.orientation);
        }
        target.weight = t.weight;
        target.pole = pole;
        doc.ik_layer.targets.push(target);
    }
    for &p in &doc.pins {
        if doc.ik_layer.find(p, HoldKind::Pin).is_none() {
            doc.ik_layer
                .targets
                .push(HoldTarget::pin(p, world[p], false));
        }
    }
    doc.poses = poses
        .iter()
        .map(|p| LibraryPose {
            name: p.name.clone(),
            bones: p
                .bones
                .iter()
                .map(|b| LibraryBone {
                    bone: b.bone.clone(),
                    values: b.values.clone(),
                })
                .collect(),
        })
        .collect();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::project::{parse, to_string};
    use ossa_model::rigs;

    fn humanoid() -> Document {
        Document::new("h", rigs::humanoid())
    }

    #[test]
    fn targets_weights_poles_and_library_poses_survive_a_project_round_trip() {
        let mut doc = humanoid();
        let foot = doc.skeleton.bone_index("foot_l").unwrap_or(0);
        let hand = doc.skeleton.bone_index("hand_r").unwrap_or(0);
        doc.pins.push(foot);
        let mut pin = HoldTarget::new(foot, Vec3::new(0.1, 0.05, 0.02), HoldKind::Pin);
        pin.weight = 0.25;
        let mut limb = HoldTarget::new(hand, Vec3::new(-0.5, 1.2, 0.1), HoldKind::Limb);
        limb.pole = Some(Vec3::new(-0.4, 1.1, -0.6));
        doc.ik_layer.targets = vec![pin, limb];
        doc.ik_layer.poles = vec![(hand, Vec3::new(-0.4, 1.1, -0.6))];
        doc.pose[3] = 0.4;
        doc.poses
            .push(ossa_model::animation::pose_library::capture_pose(
                &doc,
                "lean",
                &[0, hand],
            ));
        let text = to_string(&doc);
        let back = parse(&text, "round.ossa").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.ik_layer, doc.ik_layer);
        assert_eq!(back.poses, doc.poses);
        assert_eq!(back.pins, doc.pins);
        assert_eq!(to_string(&back), text, "load → save is exact");
    }

    #[test]
    fn an_old_project_without_targets_loads_with_its_pins_held_where_they_are() {
        let mut doc = humanoid();
        let foot = doc.skeleton.bone_index("foot_r").unwrap_or(0);
        doc.pins.push(foot);
        let text = to_string(&doc);
        assert!(!text.contains("ik_targets") && !text.contains("\"poses\""));
        let back = parse(&text, "old.ossa").unwrap_or_else(|e| panic!("{e}"));
        let world = fk::world_transforms(&back.skeleton, &back.pose);
        assert_eq!(
            back.ik_layer.targets,
            vec![HoldTarget::pin(foot, world[foot], false)]
        );
        assert!(back.poses.is_empty());
        let bad = text.replacen("\"pins\"", "\"ik_targets\": [{\"bone\": \"nope\", \"kind\": \"pin\", \"at\": [0, 0, 0]}], \"pins\"", 1);
        let err = parse(&bad, "bad.ossa").map(|_| ()).unwrap_err();
        assert!(
            err.to_string().contains("ik_targets[0]: no bone 'nope'"),
            "{err}"
        );
    }
}
