//! Proof that a warm `IkSolver::solve` does not allocate: a counting global allocator wraps the
//! system one, and every solver runs one warm-up solve, then a counted one with the same sizes.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, Vec3};
use ossa_model::fk;
use ossa_model::ik::{Effector, IkSettings, IkSolver, Solver};
use ossa_model::rigs;

/// Allocations made on this thread while running `f` (the tracking allocator is installed in
/// `main.rs`; the check that it counts at all keeps a 0 from meaning "not measured").
fn allocations(f: impl FnOnce()) -> usize {
    assert!(ossa_test_support::alloc::is_counting());
    ossa_test_support::alloc::allocations(f).0
}

/// The warm paths, one after another on one thread (the counts are per thread).
#[test]
fn warm_paths_do_not_allocate() {
    warm_solves_do_not_allocate();
    a_slider_drag_holding_pinned_feet_does_not_allocate_after_its_first_frames();
    the_ik_layer_does_not_allocate_after_its_first_frame();
    an_animated_scale_shown_does_not_allocate_after_its_first_frame();
}

fn warm_solves_do_not_allocate() {
    let rig = rigs::humanoid();
    let names = ["hand_l", "hand_r", "foot_r"];
    let [hand_l, hand_r, foot_r] = names.map(|n| rig.bone_index(n).unwrap());
    let rest = rig.rest_pose();
    let world = fk::world_transforms(&rig, &rest);
    let at = |b: usize| Vec3::from(world[b].translation);
    // Hands pulled in (elbows must bend, so the saddle escape runs too), one far out of reach.
    let effectors = [
        Effector::new(hand_l, at(hand_l) + Vec3::new(-0.2, 0.1, 0.15)),
        Effector::new(hand_r, at(hand_r) + Vec3::new(2.0, 0.0, 0.0)),
    ];
    let limbs = [
        Effector::new(hand_l, at(hand_l) + Vec3::new(-0.2, -0.1, 0.15)),
        Effector::new(foot_r, at(foot_r) + Vec3::new(0.0, 0.2, 0.1)),
    ];
    let mut ik = IkSolver::new(&rig);
    for solver in Solver::ALL {
        let settings = IkSettings {
            solver,
            max_iterations: 60,
            restarts: 2,
            ..IkSettings::default()
        };
        let (effectors, pins): (&[Effector], &[usize]) = if solver == Solver::TwoBone {
            (&limbs, &[])
        } else {
            (&effectors, &[foot_r])
        };
        let mut q = rest.clone();
        ik.solve(&rig, Affine3A::IDENTITY, &mut q, effectors, pins, &settings)
            .unwrap();
        let mut q = rest.clone();
        let count = allocations(|| {
            ik.solve(&rig, Affine3A::IDENTITY, &mut q, effectors, pins, &settings)
                .unwrap();
        });
        assert_eq!(count, 0, "{solver:?}: {count} allocations in a warm solve");
        assert!(ik.report().iterations > 0, "{solver:?} did some work");
    }
}

fn a_slider_drag_holding_pinned_feet_does_not_allocate_after_its_first_frames() {
    use ossa_model::document::Document;
    use ossa_model::edit::{EditCommand, Editor};
    let rig = rigs::humanoid();
    let ty = rig.layout().index("hip.ty").unwrap();
    let mut doc = Document::new("h", rig);
    let feet = ["foot_l", "foot_r"].map(|n| doc.skeleton.bone_index(n).unwrap());
    doc.pins.extend(feet);
    let start = doc.pose[ty];
    let mut editor = Editor::new(doc, None);
    editor.set_hold_pins(true);
    editor.begin_gesture("Drag hip.ty");
    let mut frame = |i: usize| {
        let value = start - 0.005 * i as f64;
        editor
            .apply(EditCommand::SetCoordinate {
                dof: ty,
                value,
                clamp: true,
            })
            .unwrap();
    };
    for i in 1..=3 {
        frame(i);
    }
    let counted = allocations(|| {
        for i in 4..=40 {
            frame(i);
        }
    });
    assert_eq!(
        counted, 0,
        "37 drag frames with the pins held allocated {counted} times"
    );
    editor.end_gesture();
    let report = editor.pin_hold_report().cloned().unwrap_or_default();
    assert_eq!(report.pins, 2);
    assert!(report.residual < 1e-3, "{report:?}");
}

/// The IK layer job over a bobbing hip with both feet pinned (one at weight 0.5, so both of its
/// solves run): after a warm-up frame, more frames allocate nothing.
fn the_ik_layer_does_not_allocate_after_its_first_frame() {
    use ossa_model::ik::{HoldKind, HoldTarget, IkLayerJob, LayerScratch};
    let s = rigs::humanoid();
    let rest = s.rest_pose();
    let world = fk::world_transforms(&s, &rest);
    let ty = s.layout().index("hip.ty").unwrap();
    let mut targets: Vec<HoldTarget> = ["foot_l", "foot_r"]
        .iter()
        .map(|n| {
            let b = s.bone_index(n).unwrap();
            HoldTarget::new(b, Vec3::from(world[b].translation), HoldKind::Pin)
        })
        .collect();
    targets[1].weight = 0.5;
    let mut scratch = LayerScratch::default();
    let (mut animated, mut out) = (rest.clone(), rest.clone());
    let mut frame = |k: usize, animated: &mut Vec<f64>, out: &mut Vec<f64>| {
        animated[ty] = rest[ty] - 0.1 * (k as f64 / 10.0).sin().abs();
        IkLayerJob {
            skeleton: &s,
            animated,
            targets: &targets,
            out,
            scratch: &mut scratch,
        }
        .run()
        .unwrap();
    };
    frame(3, &mut animated, &mut out);
    let count = allocations(|| {
        for k in 4..40 {
            frame(k, &mut animated, &mut out);
        }
    });
    assert_eq!(count, 0, "IK layer frames allocated {count} times");
}

/// What the editor does per frame while an imported animation that drives scale plays (the
/// workspace's update): sample q and the scales at the time, set the scales into its copy of the
/// skeleton in place, FK. After a warm-up frame, more frames allocate nothing.
fn an_animated_scale_shown_does_not_allocate_after_its_first_frame() {
    use glam::Vec4;
    use ossa_model::animation::imported::{
        AnimationChannel, ChannelTarget, ImportedAnimation, Interpolation,
    };
    use ossa_model::animation::{show_time, shown_scales_into};
    use ossa_model::document::Document;
    let mut doc = Document::new("humanoid", rigs::humanoid());
    let grow = |bone| {
        let (a, b) = (Vec4::new(1.0, 1.0, 1.0, 0.0), Vec4::new(1.3, 0.9, 1.1, 0.0));
        AnimationChannel::new(
            bone,
            ChannelTarget::Scale,
            Interpolation::Linear,
            vec![0.0, 1.0],
            vec![a, b],
        )
        .unwrap()
    };
    doc.animations.push(ImportedAnimation {
        name: "grow".into(),
        channels: vec![grow(1), grow(5)],
    });
    doc.shown_animation = Some(0);
    let mut scaled = doc.skeleton.clone();
    let mut scales = Vec::new();
    let mut world = vec![Affine3A::IDENTITY; doc.skeleton.len()];
    let mut frame = |doc: &mut Document, time: f64| {
        doc.time = time;
        show_time(doc);
        assert!(shown_scales_into(doc, &mut scales));
        scaled.set_scales(&scales).unwrap();
        fk::forward(&scaled, &doc.pose, Affine3A::IDENTITY, &mut world);
    };
    frame(&mut doc, 0.0);
    let count = allocations(|| {
        for i in 1..=30 {
            frame(&mut doc, f64::from(i) / 30.0);
        }
    });
    assert_eq!(
        count, 0,
        "{count} allocations over 30 frames of animated scale"
    );
    let det = world[1].matrix3.determinant()
        / doc.skeleton.bones()[0]
            .scale
            .to_array()
            .iter()
            .product::<f32>();
    assert!(
        (det - 1.3 * 0.9 * 1.1).abs() < 1e-4,
        "the last frame is scaled: det {det}"
    );
}
