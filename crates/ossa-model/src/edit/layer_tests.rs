//! Tests of the IK layer over an animation, Bake IK and the pose library, with known truths.

use glam::{Affine3A, Vec3};

use super::*;
use crate::animation::{AnimationEdit, KeyMode};
use crate::document::Document;
use crate::fk::world_transforms;
use crate::ik::{HoldKind, HoldTarget, IkLayerJob, LayerError, LayerScratch};
use crate::rigs;

fn dof(e: &Editor, name: &str) -> usize {
    e.document()
        .skeleton
        .layout()
        .index(name)
        .unwrap_or_else(|| panic!("no dof {name}"))
}

fn bone(e: &Editor, name: &str) -> usize {
    e.document()
        .skeleton
        .bone_index(name)
        .unwrap_or_else(|| panic!("no bone {name}"))
}

fn origin(doc: &Document, bone: usize) -> Vec3 {
    Vec3::from(world_transforms(&doc.skeleton, &doc.pose)[bone].translation)
}

fn set_time(e: &mut Editor, time: f64) {
    e.apply(EditCommand::Animation(AnimationEdit::SetTime { time }))
        .unwrap_or_else(|err| panic!("{err}"));
}

/// A one-second, 30 fps humanoid clip whose hip bobs 10 cm down and up (frames 0, 15, 30), then
/// both feet pinned at frame 0.
pub(super) fn bobbing_with_pinned_feet() -> Editor {
    let mut e = Editor::new(Document::new("humanoid", rigs::humanoid()), None);
    let ty = dof(&e, "hip.ty");
    let rest = e.document().pose[ty];
    for (time, value) in [(0.0, rest), (0.5, rest - 0.1), (1.0, rest)] {
        set_time(&mut e, time);
        e.apply(EditCommand::SetCoordinate {
            dof: ty,
            value,
            clamp: true,
        })
        .unwrap_or_else(|err| panic!("{err}"));
        e.apply(EditCommand::Animation(AnimationEdit::InsertKeys {
            time,
            dofs: vec![ty],
            mode: KeyMode::Nearest,
        }))
        .unwrap_or_else(|err| panic!("{err}"));
    }
    set_time(&mut e, 0.0);
    for name in ["foot_l", "foot_r"] {
        let b = bone(&e, name);
        e.apply(EditCommand::TogglePin { bone: b })
            .unwrap_or_else(|err| panic!("{err}"));
    }
    e
}

/// Largest distance of the feet from their pins over every frame, and the hip's lowest height.
fn worst_over_frames(e: &mut Editor) -> (f64, f32) {
    let feet = [bone(e, "foot_l"), bone(e, "foot_r")];
    let hip = bone(e, "hip");
    let pins: Vec<Vec3> = feet.iter().map(|&f| origin(e.document(), f)).collect();
    let (mut worst, mut lowest) = (0.0_f64, f32::MAX);
    for frame in 0..=30 {
        set_time(e, f64::from(frame) / 30.0);
        for (&f, &p) in feet.iter().zip(&pins) {
            worst = worst.max(f64::from(origin(e.document(), f).distance(p)));
        }
        lowest = lowest.min(origin(e.document(), hip).y);
    }
    (worst, lowest)
}

#[test]
fn pinned_feet_hold_within_a_millimetre_while_the_hip_bobs() {
    let mut e = bobbing_with_pinned_feet();
    let hip = bone(&e, "hip");
    let hip_at_rest = origin(e.document(), hip).y;
    let (worst, lowest) = worst_over_frames(&mut e);
    println!(
        "weight 1: worst foot drift over 31 frames {:.4} mm",
        worst * 1e3
    );
    assert!(worst < 1e-3, "feet drifted {worst} m");
    assert!(
        (hip_at_rest - lowest - 0.1).abs() < 1e-4,
        "the hip still bobs 10 cm (lowest {lowest}, rest {hip_at_rest})"
    );
    let knee = dof(&e, "knee_l.angle");
    set_time(&mut e, 0.5);
    assert!(e.document().pose[knee].abs() > 0.3, "the knees bend");
    assert!(matches!(e.layer_report(), Some(Ok(r)) if r.targets == 2 && r.solved));
}

#[test]
fn at_weight_one_half_the_foot_sits_halfway() {
    let mut e = bobbing_with_pinned_feet();
    let foot = bone(&e, "foot_l");
    let pinned = origin(e.document(), foot);
    for index in 0..2 {
        e.apply(EditCommand::IkLayer(LayerEdit::SetWeight {
            index,
            weight: 0.5,
        }))
        .unwrap_or_else(|err| panic!("{err}"));
    }
    set_time(&mut e, 0.5);
    let shown = origin(e.document(), foot);
    // Pure animation puts the foot 10 cm below its pin at frame 15.
    let animated = pinned - Vec3::new(0.0, 0.1, 0.0);
    let halfway = (pinned + animated) * 0.5;
    let miss = f64::from(shown.distance(halfway));
    println!(
        "weight 0.5: foot {:.2} mm below its pin (halfway: 50 mm), {:.3} mm from the midpoint",
        f64::from(pinned.y - shown.y) * 1e3,
        miss * 1e3
    );
    assert!(miss < 3e-3, "foot {shown} vs halfway {halfway}");
    for index in 0..2 {
        e.apply(EditCommand::IkLayer(LayerEdit::SetWeight {
            index,
            weight: 0.0,
        }))
        .unwrap_or_else(|err| panic!("{err}"));
    }
    set_time(&mut e, 0.5);
    let pure = origin(e.document(), foot);
    assert!(
        pure.distance(animated) < 1e-5,
        "weight 0 is pure animation: {pure}"
    );
}

#[test]
fn limb_targets_hold_with_two_bone_ik_and_weights_do_not_compound() {
    let mut e = bobbing_with_pinned_feet();
    e.apply(EditCommand::IkLayer(LayerEdit::Clear))
        .unwrap_or_else(|err| panic!("{err}"));
    let foot = bone(&e, "foot_l");
    e.apply(EditCommand::IkLayer(LayerEdit::HoldLimb {
        bone: foot,
        pole: Some(Vec3::new(0.1, 0.5, 1.0)),
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    let held = origin(e.document(), foot);
    set_time(&mut e, 0.5);
    let d = f64::from(origin(e.document(), foot).distance(held));
    assert!(d < 1e-3, "limb target off by {d} m");
    e.apply(EditCommand::IkLayer(LayerEdit::SetWeight {
        index: 0,
        weight: 0.5,
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    set_time(&mut e, 0.5);
    let once = origin(e.document(), foot);
    for _ in 0..5 {
        set_time(&mut e, 0.5);
    }
    assert_eq!(origin(e.document(), foot), once, "same time, same pose");
}

#[test]
fn the_layer_job_refuses_bad_input_and_leaves_its_output() {
    let s = rigs::humanoid();
    let q = s.rest_pose();
    let mut out = vec![7.0; q.len()];
    let mut scratch = LayerScratch::default();
    let mut target = HoldTarget::new(0, Vec3::ZERO, HoldKind::Pin);
    target.weight = 1.5;
    let err = IkLayerJob {
        skeleton: &s,
        animated: &q,
        targets: &[target],
        out: &mut out,
        scratch: &mut scratch,
    }
    .run();
    assert!(
        matches!(err, Err(LayerError::Weight { index: 0, .. })),
        "{err:?}"
    );
    target.weight = 1.0;
    target.at = Vec3::NAN;
    let err = IkLayerJob {
        skeleton: &s,
        animated: &q,
        targets: &[target],
        out: &mut out,
        scratch: &mut scratch,
    }
    .run();
    assert!(matches!(err, Err(LayerError::NotFinite(0))), "{err:?}");
    let short = [0.0; 3];
    let err = IkLayerJob {
        skeleton: &s,
        animated: &short,
        targets: &[],
        out: &mut out,
        scratch: &mut scratch,
    }
    .run();
    assert!(matches!(err, Err(LayerError::PoseLength { .. })), "{err:?}");
    assert!(out.iter().all(|&v| v == 7.0));
    let _ = Affine3A::IDENTITY;
}

#[test]
fn dragging_a_pinned_foot_moves_its_target_and_undo_moves_it_back() {
    let mut e = bobbing_with_pinned_feet();
    let (foot, thigh) = (bone(&e, "foot_l"), dof(&e, "thigh_l.x"));
    let before = e.document().ik_layer.targets[0].at;
    e.apply(EditCommand::SetCoordinate {
        dof: thigh,
        value: -0.4,
        clamp: true,
    })
    .unwrap_or_else(|err| panic!("{err}"));
    let moved = origin(e.document(), foot);
    assert!(moved.distance(before) > 0.05);
    assert!(e.document().ik_layer.targets[0].at.distance(moved) < 1e-5);
    assert!(e.undo());
    assert!(e.document().ik_layer.targets[0].at.distance(before) < 1e-5);
}

#[test]
fn baking_the_layer_then_removing_the_targets_keeps_the_feet_held() {
    let mut e = bobbing_with_pinned_feet();
    let feet = [bone(&e, "foot_l"), bone(&e, "foot_r")];
    let pins: Vec<Vec3> = feet.iter().map(|&f| origin(e.document(), f)).collect();
    let (clip, report) = crate::animation::bake_ik(e.document(), e.pose_under_layer(), None, None)
        .unwrap_or_else(|err| panic!("{err}"));
    // Both legs: knee (1 hinge angle), thigh and foot (3 Euler angles each: the pins hold the
    // feet's orientation too) per leg, 31 frames.
    assert_eq!((report.first, report.last, report.bones), (0, 30, 6));
    assert_eq!(report.keys, 31 * 14);
    assert_eq!(
        report.status(),
        "Baked IK into 434 keys on 6 bones, frames 0–30"
    );
    e.apply(EditCommand::Animation(AnimationEdit::SetClip {
        clip: Some(Box::new(clip)),
        label: "Bake IK".into(),
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    e.apply(EditCommand::IkLayer(LayerEdit::Clear))
        .unwrap_or_else(|err| panic!("{err}"));
    assert!(e.document().pins.is_empty() && e.document().ik_layer.targets.is_empty());
    let mut worst = 0.0_f64;
    for frame in 0..=30 {
        set_time(&mut e, f64::from(frame) / 30.0);
        for (&f, &p) in feet.iter().zip(&pins) {
            worst = worst.max(f64::from(origin(e.document(), f).distance(p)));
        }
    }
    println!(
        "baked, targets removed: worst foot drift {:.4} mm",
        worst * 1e3
    );
    assert!(worst < 1e-3, "{worst}");
    assert!(e.undo(), "undo the clear");
    assert!(e.undo(), "undo the bake: one step");
    let range = crate::animation::bake_ik(e.document(), e.pose_under_layer(), Some(10), Some(40));
    assert!(matches!(
        range,
        Err(crate::animation::BakeError::Range { .. })
    ));
}

fn library(edit: crate::animation::PoseLibraryEdit) -> EditCommand {
    EditCommand::PoseLibrary(edit)
}

fn apply_pose(name: &str, bones: Vec<usize>, factor: f64, mirrored: bool) -> EditCommand {
    library(crate::animation::PoseLibraryEdit::Apply {
        name: name.into(),
        bones,
        factor,
        mirrored,
    })
}

/// A humanoid editor whose left arm is raised and bent (shoulder on a quaternion chart).
fn posed_left_arm() -> Editor {
    let mut e = Editor::new(Document::new("humanoid", rigs::humanoid()), None);
    let shoulder = bone(&e, "shoulder_l");
    e.apply(EditCommand::SetChart {
        bone: shoulder,
        chart: crate::joint::Chart::Quaternion,
    })
    .unwrap_or_else(|err| panic!("{err}"));
    let q = glam::DQuat::from_euler(glam::EulerRot::XYZ, 0.3, -0.4, 0.9);
    let first = e.document().skeleton.layout().bone_dofs(shoulder).start;
    let mut pose = e.document().pose.clone();
    pose[first..first + 4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
    pose[dof(&e, "elbow_l.angle")] = 1.2;
    e.apply(EditCommand::SetPose {
        pose,
        label: "arm".into(),
    })
    .unwrap_or_else(|err| panic!("{err}"));
    e
}

#[test]
fn a_saved_pose_applies_back_exactly_and_in_one_undo_step() {
    let mut e = posed_left_arm();
    let posed = e.document().pose.clone();
    e.apply(library(crate::animation::PoseLibraryEdit::Save {
        name: "reach".into(),
        bones: Vec::new(),
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    e.apply(EditCommand::ResetPose)
        .unwrap_or_else(|err| panic!("{err}"));
    let steps = e.undo_len();
    assert_eq!(
        e.apply(apply_pose("reach", Vec::new(), 1.0, false)),
        Ok(true)
    );
    assert_eq!(e.document().pose, posed);
    assert_eq!(e.undo_len(), steps + 1);
    assert_eq!(e.undo_label(), Some("Apply pose 'reach'"));
    assert!(e.undo());
    assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
    // Only the selected bones change.
    let elbow = bone(&e, "elbow_l");
    e.apply(apply_pose("reach", vec![elbow], 1.0, false))
        .unwrap_or_else(|err| panic!("{err}"));
    let changed: Vec<usize> = (0..posed.len())
        .filter(|&d| e.document().pose[d] != e.document().skeleton.rest_pose()[d])
        .collect();
    assert_eq!(changed, vec![dof(&e, "elbow_l.angle")]);
    assert!(e.apply(apply_pose("nope", Vec::new(), 1.0, false)).is_err());
    assert!(
        e.apply(apply_pose("reach", Vec::new(), 1.5, false))
            .is_err()
    );
}

#[test]
fn blending_half_a_pose_is_the_slerp_midpoint() {
    let mut e = posed_left_arm();
    let shoulder = bone(&e, "shoulder_l");
    let first = e.document().skeleton.layout().bone_dofs(shoulder).start;
    let p = &e.document().pose;
    let stored = glam::DQuat::from_xyzw(p[first + 1], p[first + 2], p[first + 3], p[first]);
    e.apply(library(crate::animation::PoseLibraryEdit::Save {
        name: "reach".into(),
        bones: Vec::new(),
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    e.apply(EditCommand::ResetPose)
        .unwrap_or_else(|err| panic!("{err}"));
    e.apply(apply_pose("reach", Vec::new(), 0.5, false))
        .unwrap_or_else(|err| panic!("{err}"));
    let p = &e.document().pose;
    let got = glam::DQuat::from_xyzw(p[first + 1], p[first + 2], p[first + 3], p[first]);
    let mid = glam::DQuat::IDENTITY.slerp(stored, 0.5);
    assert!(got.dot(mid).abs() > 1.0 - 1e-12, "{got:?} vs {mid:?}");
    assert!(
        (p[dof(&e, "elbow_l.angle")] - 0.6).abs() < 1e-12,
        "lerp of the hinge"
    );
}

#[test]
fn a_mirrored_left_arm_pose_moves_the_right_arm() {
    let mut e = posed_left_arm();
    let left: Vec<usize> = ["clavicle_l", "shoulder_l", "elbow_l", "hand_l"]
        .iter()
        .map(|n| bone(&e, n))
        .collect();
    let expected = crate::animation::mirror_pose(&e.document().skeleton, &e.document().pose);
    e.apply(library(crate::animation::PoseLibraryEdit::Save {
        name: "left".into(),
        bones: left,
    }))
    .unwrap_or_else(|err| panic!("{err}"));
    e.apply(EditCommand::ResetPose)
        .unwrap_or_else(|err| panic!("{err}"));
    e.apply(apply_pose("left", Vec::new(), 1.0, true))
        .unwrap_or_else(|err| panic!("{err}"));
    let doc = e.document();
    let layout = doc.skeleton.layout();
    let rest = doc.skeleton.rest_pose();
    let elbow_r = dof(&e, "elbow_r.angle");
    assert!((doc.pose[elbow_r] - expected[elbow_r]).abs() < 1e-12);
    assert!(doc.pose[elbow_r].abs() > 1.0, "the right elbow bends");
    let shoulder_r = layout.bone_dofs(bone(&e, "shoulder_r"));
    for d in shoulder_r {
        assert!(
            (doc.pose[d] - expected[d]).abs() < 1e-9,
            "{}",
            layout.dofs()[d].name
        );
    }
    for d in layout.bone_dofs(bone(&e, "shoulder_l")) {
        assert_eq!(doc.pose[d], rest[d], "the left arm stays at rest");
    }
    // The right hand ends up at the mirror image of where the left hand was.
    let hand_r = origin(doc, bone(&e, "hand_r"));
    let mut left_posed = doc.clone();
    left_posed.pose = crate::animation::mirror_pose(&doc.skeleton, &doc.pose);
    let hand_l = origin(&left_posed, bone(&e, "hand_l"));
    assert!(hand_r.distance(Vec3::new(-hand_l.x, hand_l.y, hand_l.z)) < 1e-4);
}
