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
    println!("weight 1: worst foot drift over 31 frames {:.4} mm", worst * 1e3);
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
        e.apply(EditCommand::IkLayer(LayerEdit::SetWeight { index, weight: 0.5 }))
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
        e.apply(EditCommand::IkLayer(LayerEdit::SetWeight { index, weight: 0.0 }))
            .unwrap_or_else(|err| panic!("{err}"));
    }
    set_time(&mut e, 0.5);
    let pure = origin(e.document(), foot);
    assert!(pure.distance(animated) < 1e-5, "weight 0 is pure animation: {pure}");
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
    e.apply(EditCommand::IkLayer(LayerEdit::SetWeight { index: 0, weight: 0.5 }))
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
    assert!(matches!(err, Err(LayerError::Weight { index: 0, .. })), "{err:?}");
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
