//! Tests of the edit commands and the undo history.

use std::path::PathBuf;

use super::*;
use crate::animation::AnimationEdit;
use crate::document::Document;
use crate::fk::world_transforms;
use crate::joint::Chart;
use crate::rigs;
use crate::rotation::EulerOrder;

fn humanoid() -> Editor {
    Editor::new(Document::new("humanoid", rigs::humanoid()), None)
}

fn dof(editor: &Editor, name: &str) -> usize {
    editor
        .document()
        .skeleton
        .layout()
        .index(name)
        .unwrap_or_else(|| panic!("no dof {name}"))
}

#[test]
fn set_coordinate_then_undo_and_redo_are_exact() {
    let mut e = humanoid();
    let rest = e.document().pose.clone();
    let knee = dof(&e, "knee_l.angle");
    assert_eq!(
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.7,
            clamp: true
        }),
        Ok(true)
    );
    assert_eq!(e.document().pose[knee], 0.7);
    assert!(e.is_modified());
    let posed = e.document().pose.clone();
    assert!(e.undo());
    assert_eq!(e.document().pose, rest);
    assert!(!e.is_modified());
    assert!(e.redo());
    assert_eq!(e.document().pose, posed);
    assert!(!e.redo());
}

#[test]
fn clamping_respects_limits_and_nan_is_refused() {
    let mut e = humanoid();
    let knee = dof(&e, "knee_l.angle");
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: -1.0,
        clamp: true,
    })
    .ok();
    assert_eq!(e.document().pose[knee], 0.0, "knee limit starts at 0");
    assert_eq!(
        e.undo_len(),
        0,
        "clamped to the value it had: no change, no step"
    );
    let err = e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: f64::NAN,
        clamp: true,
    });
    assert!(matches!(err, Err(EditError::NotFinite { .. })), "{err:?}");
    assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
    let bad_pose = vec![f64::INFINITY; e.document().pose.len()];
    assert!(
        e.apply(EditCommand::SetPose {
            pose: bad_pose,
            label: "x".into()
        })
        .is_err()
    );
    assert!(
        e.apply(EditCommand::SetPose {
            pose: vec![0.0; 3],
            label: "x".into()
        })
        .is_err()
    );
    assert_eq!(e.undo_len(), 0);
}

#[test]
fn a_gesture_is_one_undo_step() {
    let mut e = humanoid();
    let rest = e.document().pose.clone();
    let knee = dof(&e, "knee_l.angle");
    e.begin_gesture("Drag knee");
    for i in 1..=60 {
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: i as f64 * 0.02,
            clamp: true,
        })
        .ok();
    }
    assert_eq!(e.undo_len(), 0, "no step while the gesture is open");
    e.end_gesture();
    assert_eq!(e.undo_len(), 1);
    assert_eq!(e.undo_label(), Some("Drag knee"));
    assert!((e.document().pose[knee] - 1.2).abs() < 1e-12);
    e.undo();
    assert_eq!(e.document().pose, rest);
    // A gesture that changes nothing leaves no step.
    e.begin_gesture("Nothing");
    e.end_gesture();
    assert_eq!(e.undo_len(), 0);
    assert_eq!(e.redo_len(), 1);
}

#[test]
fn chart_switch_keeps_world_transforms_and_undoes_exactly() {
    let mut e = humanoid();
    let shoulder = e
        .document()
        .skeleton
        .bone_index("shoulder_l")
        .expect("the rig has shoulder_l");
    for (name, v) in [
        ("shoulder_l.x", 0.3),
        ("shoulder_l.y", -0.5),
        ("shoulder_l.z", 0.9),
    ] {
        let d = dof(&e, name);
        e.apply(EditCommand::SetCoordinate {
            dof: d,
            value: v,
            clamp: true,
        })
        .ok();
    }
    let before_doc = e.document().clone();
    let world_before = world_transforms(&before_doc.skeleton, &before_doc.pose);
    for chart in [
        Chart::Quaternion,
        Chart::RotationVector,
        Chart::Euler {
            order: EulerOrder::zyx,
        },
    ] {
        assert_eq!(
            e.apply(EditCommand::SetChart {
                bone: shoulder,
                chart
            }),
            Ok(true)
        );
        let doc = e.document();
        assert_eq!(doc.skeleton.bones()[shoulder].joint.chart(), Some(chart));
        let world_after = world_transforms(&doc.skeleton, &doc.pose);
        for (a, b) in world_before.iter().zip(&world_after) {
            assert!(a.abs_diff_eq(*b, 1e-5), "{chart:?}: {a:?} vs {b:?}");
        }
    }
    for _ in 0..3 {
        e.undo();
    }
    assert_eq!(e.document(), &before_doc);
    let elbow = e
        .document()
        .skeleton
        .bone_index("elbow_l")
        .expect("the rig has elbow_l");
    assert!(matches!(
        e.apply(EditCommand::SetChart {
            bone: elbow,
            chart: Chart::Quaternion
        }),
        Err(EditError::NoChart(_))
    ));
}

#[test]
fn gesture_mixing_scopes_restores_the_start_state() {
    let mut e = humanoid();
    let start = e.document().clone();
    let knee = dof(&e, "knee_l.angle");
    e.begin_gesture("mixed");
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 0.5,
        clamp: true,
    })
    .ok();
    e.apply(EditCommand::TogglePin { bone: 3 }).ok();
    let other = Document::new("arm", rigs::arm());
    e.apply(EditCommand::ReplaceDocument {
        document: Box::new(other.clone()),
        file: Some("a.ossa".into()),
    })
    .ok();
    e.apply(EditCommand::ResetPose).ok();
    e.end_gesture();
    assert_eq!(e.document().name, "arm");
    assert_eq!(e.file(), Some(&PathBuf::from("a.ossa")));
    e.undo();
    assert_eq!(e.document(), &start);
    assert_eq!(e.file(), None);
    e.redo();
    assert_eq!(e.document(), &other);
}

#[test]
fn history_is_bounded_by_steps_and_bytes() {
    let limits = HistoryLimits {
        max_steps: 10,
        max_bytes: usize::MAX,
    };
    let mut e = Editor::with_limits(Document::new("humanoid", rigs::humanoid()), None, limits);
    let knee = dof(&e, "knee_l.angle");
    for i in 0..50 {
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.01 * (i + 1) as f64,
            clamp: true,
        })
        .ok();
    }
    assert_eq!(e.undo_len(), 10);
    while e.undo() {}
    assert!(
        (e.document().pose[knee] - 0.40).abs() < 1e-12,
        "oldest kept step starts at 0.40"
    );
    assert!(e.is_modified(), "the saved state fell off the history");

    let pose_bytes = e.document().pose.len() * 8;
    let limits = HistoryLimits {
        max_steps: 1000,
        max_bytes: 5 * 2 * pose_bytes,
    };
    let mut e = Editor::with_limits(Document::new("humanoid", rigs::humanoid()), None, limits);
    for i in 0..50 {
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.01 * (i + 1) as f64,
            clamp: true,
        })
        .ok();
    }
    assert_eq!(e.undo_len(), 5);
    assert!(e.history_bytes() <= limits.max_bytes);
}

#[test]
fn a_new_change_clears_redo_and_saved_state_tracks_undo() {
    let mut e = humanoid();
    let knee = dof(&e, "knee_l.angle");
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 0.3,
        clamp: true,
    })
    .ok();
    e.mark_saved(Some("x.ossa".into()));
    assert!(!e.is_modified());
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 0.4,
        clamp: true,
    })
    .ok();
    assert!(e.is_modified());
    e.undo();
    assert!(!e.is_modified(), "back at the saved state");
    e.undo();
    assert!(e.is_modified());
    e.redo();
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 0.9,
        clamp: true,
    })
    .ok();
    assert_eq!(e.redo_len(), 0);
    assert!(e.is_modified());
}

#[test]
fn quaternion_components_stay_unit_and_pins_toggle() {
    let mut e = Editor::new(Document::new("tentacle", rigs::tentacle()), None);
    let qx = dof(&e, "seg03.qx");
    e.apply(EditCommand::SetCoordinate {
        dof: qx,
        value: 0.3,
        clamp: false,
    })
    .ok();
    let r = e.document().skeleton.layout().bone_dofs(3);
    let n: f64 = e.document().pose[r].iter().map(|c| c * c).sum();
    assert!((n - 1.0).abs() < 1e-12);
    e.apply(EditCommand::TogglePin { bone: 12 }).ok();
    assert_eq!(e.document().pins, vec![12]);
    e.apply(EditCommand::TogglePin { bone: 12 }).ok();
    assert!(e.document().pins.is_empty());
    e.undo();
    assert_eq!(e.document().pins, vec![12]);
    assert_eq!(
        e.apply(EditCommand::TogglePin { bone: 99 }),
        Err(EditError::NoSuchBone(99))
    );
    assert_eq!(e.apply(EditCommand::ResetBone { bone: 3 }), Ok(true));
    assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
}

#[test]
fn document_bytes_count_meshes_and_imported_animations() {
    use crate::animation::imported::{
        AnimationChannel, ChannelTarget, ImportedAnimation, Interpolation,
    };
    use glam::{Vec3, Vec4};

    let bare = Document::new("humanoid", rigs::humanoid());
    let mut full = bare.clone();
    full.meshes = crate::body::for_rig(rigs::Rig::Humanoid, &full.skeleton);
    assert!(!full.meshes.is_empty(), "the humanoid has a body");
    let keys = 1000;
    let channel = AnimationChannel::new(
        0,
        ChannelTarget::Translation,
        Interpolation::Linear,
        (0..keys).map(|k| k as f32 / 30.0).collect(),
        vec![Vec4::ZERO; keys],
    )
    .unwrap();
    full.animations = vec![ImportedAnimation {
        name: "walk".into(),
        channels: vec![channel],
    }];
    // The buffers themselves: positions and normals, indices, influences, keyframes.
    let mesh_buffers: usize = full
        .meshes
        .iter()
        .map(|m| {
            2 * m.vertex_count() * std::mem::size_of::<Vec3>()
                + m.indices().len() * 4
                + m.influences().joints().len() * 2
                + m.influences().weights().len() * 4
        })
        .sum();
    let animation_buffers = keys * (4 + 16);
    let extra = bytes::document_bytes(&full) - bytes::document_bytes(&bare);
    let buffers = mesh_buffers + animation_buffers;
    assert!(
        extra >= buffers,
        "{extra} bytes counted for {buffers} bytes of buffers"
    );
    assert!(
        extra < buffers + buffers / 10,
        "{extra} bytes counted for {buffers} bytes of buffers"
    );
}

fn set(e: &mut Editor, name: &str, value: f64) -> Result<bool, EditError> {
    let dof = dof(e, name);
    e.apply(EditCommand::SetCoordinate {
        dof,
        value,
        clamp: true,
    })
}

fn bone_origin(e: &Editor, name: &str) -> glam::Vec3 {
    let doc = e.document();
    let b = doc
        .skeleton
        .bone_index(name)
        .unwrap_or_else(|| panic!("{name}"));
    glam::Vec3::from(world_transforms(&doc.skeleton, &doc.pose)[b].translation)
}

fn pinned_feet() -> Editor {
    let mut e = humanoid();
    for foot in ["foot_l", "foot_r"] {
        let bone = e.document().skeleton.bone_index(foot).unwrap_or(0);
        assert_eq!(e.apply(EditCommand::TogglePin { bone }), Ok(true));
    }
    e.set_hold_pins(true);
    e
}

#[test]
fn changed_coordinates_are_remembered_until_keyed_or_the_time_changes() {
    let mut e = humanoid();
    assert_eq!(e.changed_since_key().count(), 0);
    let (knee, spine) = (dof(&e, "knee_l.angle"), dof(&e, "spine.x"));
    set(&mut e, "knee_l.angle", 0.4).ok();
    let mut pose = e.document().pose.clone();
    pose[spine] = 0.2;
    e.apply(EditCommand::SetPose {
        pose,
        label: "IK".into(),
    })
    .ok();
    assert_eq!(e.changed_since_key().collect::<Vec<_>>(), [spine, knee]);
    let key = AnimationEdit::InsertKeys {
        time: 0.0,
        dofs: vec![knee],
        mode: crate::animation::KeyMode::Nearest,
    };
    assert_eq!(e.apply(EditCommand::Animation(key)), Ok(true));
    assert_eq!(e.changed_since_key().collect::<Vec<_>>(), [spine]);
    e.apply(EditCommand::Animation(AnimationEdit::SetTime { time: 0.5 }))
        .ok();
    assert_eq!(e.changed_since_key().count(), 0, "a new time starts afresh");
    set(&mut e, "knee_l.angle", 0.9).ok();
    assert!(e.undo());
    assert_eq!(
        e.changed_since_key().collect::<Vec<_>>(),
        [knee],
        "undo changes the pose too"
    );
}

#[test]
fn pulling_the_hip_down_with_pinned_feet_bends_the_knees() {
    let mut e = pinned_feet();
    let feet = [bone_origin(&e, "foot_l"), bone_origin(&e, "foot_r")];
    let ty = dof(&e, "hip.ty");
    let target = e.document().pose[ty] - 0.2;
    assert_eq!(set(&mut e, "hip.ty", target), Ok(true));
    let doc = e.document();
    assert_eq!(doc.pose[ty], target, "the user's value stands");
    for (foot, before) in ["foot_l", "foot_r"].into_iter().zip(feet) {
        let moved = bone_origin(&e, foot).distance(before);
        assert!(moved < 1e-3, "{foot} moved {moved} m");
    }
    for knee in ["knee_l.angle", "knee_r.angle"] {
        assert!(
            doc.pose[dof(&e, knee)] > 0.3,
            "{knee} bends: {}",
            doc.pose[dof(&e, knee)]
        );
    }
    let report = e.pin_hold_report().cloned().unwrap_or_default();
    assert_eq!(report.pins, 2);
    assert!(
        report.stuck.is_empty() && report.residual < 1e-3,
        "{report:?}"
    );
    assert_eq!(e.undo_label(), Some("Set hip.ty"), "one step with the hold");
    assert!(e.undo());
    assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
}

#[test]
fn a_slider_drag_holds_the_pins_where_they_were_when_it_began() {
    let mut e = pinned_feet();
    let feet = [bone_origin(&e, "foot_l"), bone_origin(&e, "foot_r")];
    let ty = dof(&e, "hip.ty");
    let start = e.document().pose[ty];
    e.begin_gesture("Drag hip.ty");
    for i in 1..=40 {
        set(&mut e, "hip.ty", start - 0.25 * f64::from(i) / 40.0).ok();
    }
    e.end_gesture();
    assert_eq!(e.undo_len(), 3, "two pins and the drag");
    for (foot, before) in ["foot_l", "foot_r"].into_iter().zip(feet) {
        let moved = bone_origin(&e, foot).distance(before);
        assert!(moved < 1e-3, "{foot} crept {moved} m over the drag");
    }
    // Rotating the spine moves no pin: the legs stay as they are.
    let legs = e.document().pose.clone();
    set(&mut e, "spine.x", 0.3).ok();
    let knee = dof(&e, "knee_l.angle");
    assert_eq!(e.document().pose[knee], legs[knee]);
}

#[test]
fn a_pin_below_an_edited_joint_is_reported_stuck() {
    let mut e = pinned_feet();
    set(&mut e, "knee_l.angle", 0.8).ok();
    let report = e.pin_hold_report().cloned().unwrap_or_default();
    let foot_l = e.document().skeleton.bone_index("foot_l");
    assert_eq!(report.stuck, foot_l.into_iter().collect::<Vec<_>>());
    assert_eq!(e.document().pose[dof(&e, "knee_l.angle")], 0.8);
    // Without holding, nothing is solved.
    e.set_hold_pins(false);
    assert!(e.pin_hold_report().is_none());
}

#[test]
fn a_gizmo_or_pasted_pose_of_the_hip_alone_keeps_pinned_feet() {
    let mut e = pinned_feet();
    let feet = [bone_origin(&e, "foot_l"), bone_origin(&e, "foot_r")];
    let (ty, tx) = (dof(&e, "hip.ty"), dof(&e, "hip.tx"));
    let mut pose = e.document().pose.clone();
    pose[ty] -= 0.15;
    pose[tx] += 0.05;
    let wanted = pose.clone();
    e.apply(EditCommand::SetPose {
        pose,
        label: "Gizmo".into(),
    })
    .ok();
    let doc = e.document();
    assert_eq!((doc.pose[ty], doc.pose[tx]), (wanted[ty], wanted[tx]));
    for (foot, before) in ["foot_l", "foot_r"].into_iter().zip(feet) {
        let moved = bone_origin(&e, foot).distance(before);
        assert!(moved < 1e-3, "{foot} moved {moved} m");
    }
}

#[test]
fn a_cancelled_gesture_restores_the_pose_exactly_and_leaves_no_step() {
    let mut e = humanoid();
    let knee = dof(&e, "knee_l.angle");
    let set = |e: &mut Editor, value| {
        e.apply(EditCommand::SetCoordinate {
            dof: knee,
            value,
            clamp: true,
        })
        .ok()
    };
    set(&mut e, 0.3);
    let before = e.document().pose.clone();
    let steps = e.undo_len();
    e.begin_gesture("Rotate");
    for v in [0.5, 0.9, 1.1] {
        set(&mut e, v);
    }
    assert!(e.cancel_gesture());
    assert_eq!(e.document().pose, before);
    assert_eq!(e.undo_len(), steps, "no undo step for a cancelled gesture");
    assert!(!e.in_gesture() && !e.cancel_gesture());
    assert!(e.undo());
    assert_eq!(
        e.document().pose[knee],
        0.0,
        "the earlier step is still there"
    );
}
