//! Inverse kinematics against known truths: targets made by FK of random poses within limits
//! are reached by every solver on every built-in rig, from rest and from random warm starts;
//! results stay within limits; several effectors and pins hold together; unreachable targets
//! settle without oscillation; two-bone IK matches the law of cosines; every key case repeats
//! under scaled and mirrored root transforms.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, Quat, Vec3};
use ossa_model::dofs;
use ossa_model::fk;
use ossa_model::ik::{Effector, IkError, IkSettings, IkSolver, Solver, two_bone};
use ossa_model::joint::Joint;
use ossa_model::random::Rng;
use ossa_model::rigs;
use ossa_model::skeleton::{Bone, Skeleton};

/// A random pose within limits; `free` joints (the root) stay at rest so that a locked root can
/// reach it.
fn random_pose(s: &Skeleton, rng: &mut Rng) -> Vec<f64> {
    ossa_model::random::random_pose(s, rng, true)
}

/// The point each effector bone drags: its origin, or its tail when no joint moves the origin.
fn effector_point(s: &Skeleton, bone: usize) -> Vec3 {
    let moved = s.ancestors(bone).skip(1).any(|j| {
        !s.layout().bone_dofs(j).is_empty() && !matches!(s.bones()[j].joint, Joint::Free { .. })
    });
    if moved {
        Vec3::ZERO
    } else {
        s.bones()[bone].tail
    }
}

fn world_point(s: &Skeleton, root: Affine3A, q: &[f64], bone: usize, point: Vec3) -> Vec3 {
    let mut world = vec![Affine3A::IDENTITY; s.len()];
    fk::forward(s, q, root, &mut world);
    world[bone].transform_point3(point)
}

fn settings(solver: Solver) -> IkSettings {
    IkSettings {
        solver,
        max_iterations: if solver == Solver::Dls { 100 } else { 400 },
        ..IkSettings::default()
    }
}

fn with_restarts(solver: Solver, restarts: usize) -> IkSettings {
    IkSettings {
        restarts,
        ..settings(solver)
    }
}

const ROOTS: [Affine3A; 3] = [
    Affine3A::IDENTITY,
    Affine3A::from_cols(
        glam::Vec3A::new(2.5, 0.0, 0.0),
        glam::Vec3A::new(0.0, 2.5, 0.0),
        glam::Vec3A::new(0.0, 0.0, 2.5),
        glam::Vec3A::new(1.0, -2.0, 0.5),
    ),
    Affine3A::from_cols(
        glam::Vec3A::new(-1.0, 0.0, 0.0),
        glam::Vec3A::new(0.0, 1.0, 0.0),
        glam::Vec3A::new(0.0, 0.0, 1.0),
        glam::Vec3A::ZERO,
    ),
];

/// Success rate of `solver` on random reachable single-effector targets of `rig`, from rest
/// (`warm = false`) or from random poses; every result must respect every limit.
fn success_rate(
    rig: &Skeleton,
    settings: IkSettings,
    root: Affine3A,
    warm: bool,
    trials: usize,
    seed: u64,
) -> f64 {
    let solver = settings.solver;
    let mut rng = Rng::new(seed);
    let mut ik = IkSolver::new(rig);
    let mut reached = 0;
    let mut total = 0;
    for _ in 0..trials {
        for &bone in rig.effectors() {
            let point = effector_point(rig, bone);
            let truth = random_pose(rig, &mut rng);
            let target = world_point(rig, root, &truth, bone, point);
            let mut q = if warm {
                random_pose(rig, &mut rng)
            } else {
                rig.rest_pose()
            };
            let effector = Effector::new(bone, target).with_point(point);
            let report = ik
                .solve(rig, root, &mut q, &[effector], &[], &settings)
                .unwrap();
            assert!(
                q.iter().all(|v| v.is_finite()),
                "{solver:?}: non-finite pose"
            );
            assert!(
                dofs::within_limits(rig.layout(), rig.bones(), &q, 1e-9),
                "{solver:?}: limits violated"
            );
            let residual = (world_point(rig, root, &q, bone, point) - target).length() as f64;
            assert!(
                (residual - report.residuals[0]).abs() < 1e-5,
                "report residual {} vs {residual}",
                report.residuals[0]
            );
            if report.reached {
                assert!(residual <= report.tolerance * 1.0001 + 1e-6);
                reached += 1;
            }
            total += 1;
        }
    }
    reached as f64 / total as f64
}

/// Lowest success rates over the built-in rigs (measured: see the printed table and the report).
/// DLS from rest and with restarts is essentially perfect; the local CCD and FABRIK miss some
/// targets that need a straight, limited knee or elbow to bend first (their known weakness).
fn floor(solver: Solver, warm: bool, restarts: usize) -> f64 {
    match (solver, warm, restarts > 0) {
        (Solver::Dls, _, true) => 0.99,
        (Solver::Dls, false, false) => 0.95,
        (Solver::Dls, true, false) => 0.65,
        (Solver::Ccd, _, true) => 0.95,
        (Solver::Ccd, _, false) => 0.75,
        (Solver::Fabrik, _, true) => 0.85,
        (Solver::Fabrik, _, false) => 0.6,
        (Solver::TwoBone, _, _) => 0.99,
    }
}

#[test]
fn every_solver_reaches_random_targets_on_every_rig() {
    for name in rigs::BUILTIN_RIGS {
        let rig = rigs::builtin(name).unwrap();
        for solver in [Solver::Dls, Solver::Ccd, Solver::Fabrik] {
            for warm in [false, true] {
                for restarts in [0, 6] {
                    let rate = success_rate(
                        &rig,
                        with_restarts(solver, restarts),
                        Affine3A::IDENTITY,
                        warm,
                        40,
                        17,
                    );
                    println!(
                        "{name:>9} {:>6} from {:>4} restarts {restarts}: {:5.1}%",
                        solver.name(),
                        if warm { "warm" } else { "rest" },
                        rate * 100.0
                    );
                    assert!(
                        rate >= floor(solver, warm, restarts),
                        "{name} {solver:?} warm={warm} restarts={restarts}: {rate}"
                    );
                }
            }
        }
    }
}

#[test]
fn scaled_and_mirrored_roots_change_nothing() {
    for name in ["humanoid", "arm", "tentacle"] {
        let rig = rigs::builtin(name).unwrap();
        for root in ROOTS {
            for solver in [Solver::Dls, Solver::Ccd, Solver::Fabrik] {
                for warm in [false, true] {
                    let rate = success_rate(&rig, with_restarts(solver, 6), root, warm, 10, 99);
                    assert!(
                        rate >= floor(solver, warm, 6) - 0.05,
                        "{name} {solver:?} root {root:?}: {rate}"
                    );
                }
            }
        }
    }
}

/// Truth and start poses differing only in the given bones' joints.
fn perturbed(rig: &Skeleton, truth: &[f64], bones: &[&str], rng: &mut Rng) -> Vec<f64> {
    let other = random_pose(rig, rng);
    let mut start = truth.to_vec();
    for name in bones {
        let range = rig.layout().bone_dofs(rig.bone_index(name).unwrap());
        start[range.clone()].copy_from_slice(&other[range]);
    }
    start
}

#[test]
fn two_effectors_and_a_pin_hold_together() {
    let rig = rigs::humanoid();
    let [hand_l, foot_r, hand_r] =
        ["hand_l", "foot_r", "hand_r"].map(|n| rig.bone_index(n).unwrap());
    let mut ik = IkSolver::new(&rig);
    let mut rng = Rng::new(23);
    for root in ROOTS {
        let mut reached = 0;
        let trials = 30;
        for _ in 0..trials {
            let truth = random_pose(&rig, &mut rng);
            let mut q = perturbed(
                &rig,
                &truth,
                &["clavicle_l", "shoulder_l", "elbow_l", "thigh_r", "knee_r"],
                &mut rng,
            );
            let pinned_at = world_point(&rig, root, &q, hand_r, Vec3::ZERO);
            let effectors = [hand_l, foot_r]
                .map(|b| Effector::new(b, world_point(&rig, root, &truth, b, Vec3::ZERO)));
            let report = ik
                .solve(
                    &rig,
                    root,
                    &mut q,
                    &effectors,
                    &[hand_r],
                    &with_restarts(Solver::Dls, 4),
                )
                .unwrap();
            assert!(dofs::within_limits(rig.layout(), rig.bones(), &q, 1e-9));
            let pin_moved =
                (world_point(&rig, root, &q, hand_r, Vec3::ZERO) - pinned_at).length() as f64;
            assert!((pin_moved - report.pin_residuals[0]).abs() < 1e-5);
            if report.reached {
                assert!(
                    report
                        .residuals
                        .iter()
                        .chain(&report.pin_residuals)
                        .all(|&r| r <= report.tolerance)
                );
                reached += 1;
            }
        }
        assert!(
            reached as f64 >= 0.95 * trials as f64,
            "root {root:?}: {reached}/{trials}"
        );
    }
}

#[test]
fn pins_hold_the_feet_while_a_free_root_crouches() {
    let rig = rigs::humanoid();
    let [head, foot_l, foot_r] = ["head", "foot_l", "foot_r"].map(|n| rig.bone_index(n).unwrap());
    let mut ik = IkSolver::new(&rig);
    let rest = rig.rest_pose();
    let feet =
        [foot_l, foot_r].map(|b| world_point(&rig, Affine3A::IDENTITY, &rest, b, Vec3::ZERO));
    let head_at = world_point(&rig, Affine3A::IDENTITY, &rest, head, Vec3::ZERO);
    let target = head_at - Vec3::new(0.0, 0.25, -0.05);
    let mut q = rest.clone();
    let settings = IkSettings {
        lock_root: false,
        ..IkSettings::default()
    };
    let report = ik
        .solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(head, target)],
            &[foot_l, foot_r],
            &settings,
        )
        .unwrap();
    assert!(report.reached, "{report:?}");
    for (b, at) in [foot_l, foot_r].iter().zip(feet) {
        assert!(
            (world_point(&rig, Affine3A::IDENTITY, &q, *b, Vec3::ZERO) - at).length()
                <= report.tolerance as f32 * 1.01
        );
    }
    let hip = rig.layout().bone_dofs(0);
    assert!(
        (q[hip.start + 1] - rest[hip.start + 1]).abs() > 0.01,
        "the hip moved down: {}",
        q[hip.start + 1]
    );
    // The same drag with the root locked leaves the root's coordinates exactly alone.
    let mut locked = rest.clone();
    ik.solve(
        &rig,
        Affine3A::IDENTITY,
        &mut locked,
        &[Effector::new(head, target)],
        &[foot_l, foot_r],
        &IkSettings::default(),
    )
    .unwrap();
    assert_eq!(locked[hip.clone()], rest[hip]);
}

#[test]
fn chain_length_limits_the_joints_that_move() {
    let rig = rigs::humanoid();
    let hand = rig.bone_index("hand_l").unwrap();
    let allowed: Vec<usize> = ["elbow_l", "shoulder_l"]
        .iter()
        .flat_map(|n| rig.layout().bone_dofs(rig.bone_index(n).unwrap()))
        .collect();
    let mut rng = Rng::new(8);
    let mut ik = IkSolver::new(&rig);
    for _ in 0..20 {
        let truth = random_pose(&rig, &mut rng);
        let mut q = perturbed(&rig, &truth, &["shoulder_l", "elbow_l"], &mut rng);
        let start = q.clone();
        let target = world_point(&rig, Affine3A::IDENTITY, &truth, hand, Vec3::ZERO);
        let settings = IkSettings {
            chain_length: 2,
            restarts: 4,
            ..IkSettings::default()
        };
        let report = ik
            .solve(
                &rig,
                Affine3A::IDENTITY,
                &mut q,
                &[Effector::new(hand, target)],
                &[],
                &settings,
            )
            .unwrap();
        assert!(report.reached, "{:?}", report.residuals);
        for (k, (a, b)) in q.iter().zip(&start).enumerate() {
            assert!(
                allowed.contains(&k) || a == b,
                "{} changed",
                rig.layout().dofs()[k].name
            );
        }
    }
}

#[test]
fn orientation_targets_and_tail_points() {
    let rig = rigs::humanoid();
    let hand = rig.bone_index("hand_l").unwrap();
    let mut rng = Rng::new(31);
    let mut ik = IkSolver::new(&rig);
    let mut reached = 0;
    for _ in 0..20 {
        let truth = random_pose(&rig, &mut rng);
        let world = fk::world_transforms(&rig, &truth);
        let (_, rotation, position) = world[hand].to_scale_rotation_translation();
        let mut q = rig.rest_pose();
        let effector = Effector::new(hand, position).with_orientation(rotation);
        let report = ik
            .solve(
                &rig,
                Affine3A::IDENTITY,
                &mut q,
                &[effector],
                &[],
                &with_restarts(Solver::Dls, 6),
            )
            .unwrap();
        if report.reached {
            reached += 1;
            assert!(
                report.orientation_residuals[0] < 1e-3,
                "{:?}",
                report.orientation_residuals
            );
        }
        // The editor drags a bone's tail: an effector point in bone coordinates.
        let tail = rig.bones()[hand].tail;
        let target = world[hand].transform_point3(tail);
        let mut q = rig.rest_pose();
        let report = ik
            .solve(
                &rig,
                Affine3A::IDENTITY,
                &mut q,
                &[Effector::new(hand, target).with_point(tail)],
                &[],
                &with_restarts(Solver::Dls, 6),
            )
            .unwrap();
        assert!(report.reached);
        assert!(
            (world_point(&rig, Affine3A::IDENTITY, &q, hand, tail) - target).length() as f64
                <= report.tolerance * 1.01
        );
    }
    assert!(reached >= 19, "{reached}/20 orientation targets");
}

/// A solve from `q` towards an unreachable target: finite, within limits, the error never
/// grows (DLS and CCD) and the pose settles (solving again changes nothing).
fn settles(rig: &Skeleton, bone: usize, target: Vec3, solver: Solver, root: Affine3A) {
    let mut ik = IkSolver::new(rig);
    let mut q = rig.rest_pose();
    let s = settings(solver);
    let report = ik
        .solve(rig, root, &mut q, &[Effector::new(bone, target)], &[], &s)
        .unwrap()
        .clone();
    assert!(!report.reached);
    assert!(q.iter().all(|v| v.is_finite()));
    assert!(dofs::within_limits(rig.layout(), rig.bones(), &q, 1e-9));
    let history = &report.residual_history;
    if solver != Solver::Fabrik {
        for w in history.windows(2) {
            assert!(
                w[1] <= w[0] + 1e-12,
                "{solver:?}: error grew {} -> {}",
                w[0],
                w[1]
            );
        }
    }
    assert!(report.residuals[0] <= history[0] + 1e-12);
    assert!(
        report.iterations < s.max_iterations,
        "{solver:?} settled before the iteration cap"
    );
    let settled = q.clone();
    let again = ik
        .solve(rig, root, &mut q, &[Effector::new(bone, target)], &[], &s)
        .unwrap();
    // Relative to the residual: FK runs in single precision, so a target 5 units away is
    // known to a few 1e-7 units, and a second solve may move that much.
    assert!(
        (again.residuals[0] - report.residuals[0]).abs() < 1e-6 * report.residuals[0].max(1.0),
        "{solver:?} {}: no drift {} -> {} ({} iterations, then {}; history {:?})",
        rig.bones()[bone].name,
        report.residuals[0],
        again.residuals[0],
        report.iterations,
        again.iterations,
        &report.residual_history[report.residual_history.len().saturating_sub(5)..]
    );
    let moved = q
        .iter()
        .zip(&settled)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        moved < 1e-3,
        "{solver:?}: the settled pose moved by {moved}"
    );
}

#[test]
fn unreachable_targets_stretch_and_settle() {
    let humanoid = rigs::humanoid();
    let arm = rigs::arm();
    let tentacle = rigs::tentacle();
    for root in ROOTS {
        for solver in [Solver::Dls, Solver::Ccd, Solver::Fabrik] {
            let far = |v: Vec3| root.transform_point3(v);
            settles(
                &humanoid,
                humanoid.bone_index("hand_l").unwrap(),
                far(Vec3::new(3.0, 1.2, 0.5)),
                solver,
                root,
            );
            // Behind a locked root: the foot cannot rise above the head.
            settles(
                &humanoid,
                humanoid.bone_index("foot_l").unwrap(),
                far(Vec3::new(0.1, 3.0, 0.0)),
                solver,
                root,
            );
            settles(
                &arm,
                arm.bone_index("tool").unwrap(),
                far(Vec3::new(4.0, 3.0, -2.0)),
                solver,
                root,
            );
            settles(
                &tentacle,
                tentacle.bone_index("tip").unwrap(),
                far(Vec3::new(1.0, -3.0, 2.0)),
                solver,
                root,
            );
        }
    }
}

#[test]
fn a_thousand_drag_steps_out_of_reach_and_back_never_jump() {
    let rig = rigs::humanoid();
    let hand = rig.bone_index("hand_l").unwrap();
    let mut ik = IkSolver::new(&rig);
    let mut q = rig.rest_pose();
    let start =
        world_point(&rig, Affine3A::IDENTITY, &q, hand, Vec3::ZERO) + Vec3::new(-0.25, -0.05, 0.15);
    let steps = 1000;
    let path = |k: usize| {
        let t = k as f32 / steps as f32;
        let out = 1.0 - (2.0 * t - 1.0).abs(); // 0 → 1 → 0
        start
            + Vec3::new(
                0.9 * out,
                0.15 * (std::f32::consts::TAU * t).sin(),
                0.2 * (std::f32::consts::TAU * 2.0 * t).sin(),
            )
    };
    let mut previous_hand = world_point(&rig, Affine3A::IDENTITY, &q, hand, Vec3::ZERO);
    // Targets this close to the resting shoulder are surely within the arm's reach (0.53 m).
    let shoulder = world_point(
        &rig,
        Affine3A::IDENTITY,
        &q,
        rig.bone_index("shoulder_l").unwrap(),
        Vec3::ZERO,
    );
    let (mut max_dq, mut max_jump, mut max_step, mut reached) = (0.0f64, 0.0f32, 0.0f32, 0);
    let mut sure_frames = 0;
    for k in 0..=steps {
        let before = q.clone();
        let report = ik
            .solve(
                &rig,
                Affine3A::IDENTITY,
                &mut q,
                &[Effector::new(hand, path(k))],
                &[],
                &IkSettings::default(),
            )
            .unwrap();
        reached += report.reached as usize;
        let sure = (path(k) - shoulder).length() < 0.45;
        assert!(
            report.reached || !sure,
            "frame {k}: a reachable target was missed"
        );
        sure_frames += sure as usize;
        assert!(
            q.iter().all(|v| v.is_finite())
                && dofs::within_limits(rig.layout(), rig.bones(), &q, 1e-9)
        );
        let now = world_point(&rig, Affine3A::IDENTITY, &q, hand, Vec3::ZERO);
        if k > 0 {
            max_dq = max_dq.max(
                q.iter()
                    .zip(&before)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max),
            );
            max_jump = max_jump.max((now - previous_hand).length());
            max_step = max_step.max((path(k) - path(k - 1)).length());
        }
        previous_hand = now;
    }
    println!(
        "drag: max |dq| {max_dq:.4} rad, max hand jump {max_jump:.4} m, max target step {max_step:.4} m, reached {reached}/{}",
        steps + 1
    );
    // Near the edge of reach a joint may need to move fast to keep the hand on the target
    // (measured up to 0.17 rad in one frame on paths grazing the edge of reach at 3 mm steps);
    // nothing flips.
    assert!(max_dq < 0.25, "a joint jumped by {max_dq} rad in one frame");
    assert!(
        max_jump < 3.0 * max_step,
        "the hand jumped {max_jump} m (target steps {max_step} m)"
    );
    assert!(
        sure_frames > 100 && reached >= sure_frames,
        "{sure_frames} surely reachable frames, {reached} reached"
    );
}

#[test]
fn bad_input_is_refused_and_leaves_the_pose() {
    let rig = rigs::humanoid();
    let hand = rig.bone_index("hand_l").unwrap();
    let mut ik = IkSolver::new(&rig);
    let rest = rig.rest_pose();
    let ok = Effector::new(hand, Vec3::new(0.5, 1.2, 0.3));
    let cases: Vec<(Vec<Effector>, Vec<usize>, IkSettings)> = vec![
        (
            vec![Effector::new(hand, Vec3::new(f32::NAN, 0.0, 0.0))],
            vec![],
            IkSettings::default(),
        ),
        (
            vec![Effector::new(hand, Vec3::new(0.0, f32::INFINITY, 0.0))],
            vec![],
            IkSettings::default(),
        ),
        (
            vec![ok.with_point(Vec3::splat(f32::NAN))],
            vec![],
            IkSettings::default(),
        ),
        (
            vec![ok.with_orientation(Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0))],
            vec![],
            IkSettings::default(),
        ),
        (
            vec![ok.with_orientation(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0))],
            vec![],
            IkSettings::default(),
        ),
        (vec![ok.with_weight(0.0)], vec![], IkSettings::default()),
        (
            vec![ok.with_weight(f64::NAN)],
            vec![],
            IkSettings::default(),
        ),
        (vec![ok.with_pole(Vec3::NAN)], vec![], IkSettings::default()),
        (
            vec![Effector::new(99, Vec3::ZERO)],
            vec![],
            IkSettings::default(),
        ),
        (vec![ok], vec![99], IkSettings::default()),
        (
            vec![ok],
            vec![],
            IkSettings {
                tolerance: Some(f64::NAN),
                ..IkSettings::default()
            },
        ),
        (
            vec![ok],
            vec![],
            IkSettings {
                max_step: Some(0.0),
                ..IkSettings::default()
            },
        ),
        (
            vec![Effector::new(rig.bone_index("head").unwrap(), Vec3::ZERO)],
            vec![],
            IkSettings {
                solver: Solver::TwoBone,
                ..IkSettings::default()
            },
        ),
    ];
    for (effectors, pins, settings) in cases {
        let mut q = rest.clone();
        let result = ik.solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &effectors,
            &pins,
            &settings,
        );
        assert!(result.is_err(), "{effectors:?} {pins:?} was accepted");
        assert_eq!(q, rest);
    }
    let mut q = rest.clone();
    q[3] = f64::NAN;
    assert_eq!(
        ik.solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &[ok],
            &[],
            &IkSettings::default()
        )
        .unwrap_err(),
        IkError::PoseNotFinite { dof: 3 }
    );
    let mut short = vec![0.0; 3];
    assert!(matches!(
        ik.solve(
            &rig,
            Affine3A::IDENTITY,
            &mut short,
            &[ok],
            &[],
            &IkSettings::default()
        ),
        Err(IkError::PoseLength { .. })
    ));
    let mut q = rest.clone();
    assert_eq!(
        ik.solve(
            &rig,
            Affine3A::from_scale(Vec3::ZERO),
            &mut q,
            &[ok],
            &[],
            &IkSettings::default()
        )
        .unwrap_err(),
        IkError::BadRoot
    );
    // One solver serves skeletons of any size.
    let arm = rigs::arm();
    let mut q = arm.rest_pose();
    assert!(
        ik.solve(
            &arm,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(
                arm.bone_index("tool").unwrap(),
                Vec3::new(0.4, 0.8, 0.2)
            )],
            &[],
            &IkSettings::default()
        )
        .is_ok()
    );
}

/// An upper ball (quaternion chart, no limits) + hinge about Z + fixed end, lengths `l1`, `l2`.
fn limb_rig(l1: f32, l2: f32) -> Skeleton {
    let ball = Joint::Ball {
        chart: ossa_model::joint::Chart::Quaternion,
        limits: Default::default(),
    };
    let hinge = Joint::Hinge {
        axis: [0.0, 0.0, 1.0],
        limit: None,
    };
    Skeleton::new(vec![
        Bone::new("upper", None, Vec3::ZERO, ball),
        Bone::new("lower", Some(0), Vec3::X * l1, hinge),
        Bone::new("end", Some(1), Vec3::X * l2, Joint::Fixed),
    ])
    .unwrap()
}

#[test]
fn two_bone_matches_the_law_of_cosines() {
    let (l1, l2) = (0.6f32, 0.4f32);
    let rig = limb_rig(l1, l2);
    let mut ik = IkSolver::new(&rig);
    let mut rng = Rng::new(5);
    let settings = IkSettings {
        solver: Solver::TwoBone,
        ..IkSettings::default()
    };
    for root in ROOTS {
        let scale = root.matrix3.x_axis.length() as f64;
        for _ in 0..50 {
            let direction = Vec3::new(
                rng.range(-1.0, 1.0) as f32,
                rng.range(-1.0, 1.0) as f32,
                rng.range(-1.0, 1.0) as f32,
            )
            .normalize();
            let d = rng.range(0.25, 0.99) as f32;
            let target = root.transform_point3(direction * d);
            let mut q = rig.rest_pose();
            // A slight bend picks the bend plane (a straight limb's plane is the hinge's).
            q[4] = 0.3;
            let report = ik
                .solve(
                    &rig,
                    root,
                    &mut q,
                    &[Effector::new(2, target)],
                    &[],
                    &settings,
                )
                .unwrap();
            assert!(report.reached, "{:?}", report.residuals);
            assert_eq!(report.iterations, 1, "closed form, no refinement");
            let world = {
                let mut w = vec![Affine3A::IDENTITY; 3];
                fk::forward(&rig, &q, root, &mut w);
                w
            };
            let [a, b, c] = [0, 1, 2].map(|i| world[i].translation.as_dvec3());
            let interior = (a - b).angle_between(c - b);
            let expected = two_bone::interior_angle(l1 as f64, l2 as f64, d as f64);
            assert!(
                (interior - expected).abs() < 1e-4,
                "interior {interior} vs law of cosines {expected}"
            );
            assert!(((a - b).length() / scale - l1 as f64).abs() < 1e-5);
        }
    }
}

#[test]
fn two_bone_pole_soft_reach_and_degenerate_inputs() {
    let rig = limb_rig(0.6, 0.4);
    let mut ik = IkSolver::new(&rig);
    let two_bone = IkSettings {
        solver: Solver::TwoBone,
        ..IkSettings::default()
    };
    let bent = |q: &mut Vec<f64>| q[4] = 0.3;
    // Pole: the middle joint lies in the plane of start, target and pole, on the pole's side.
    let target = Vec3::new(0.3, 0.5, 0.2);
    let pole = Vec3::new(0.0, 0.0, 1.0);
    let mut q = rig.rest_pose();
    bent(&mut q);
    let report = ik
        .solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(2, target).with_pole(pole)],
            &[],
            &two_bone,
        )
        .unwrap();
    assert!(report.reached);
    let world = fk::world_transforms(&rig, &q);
    let b = world[1].translation.as_dvec3();
    let axis = target.as_dvec3().normalize();
    let (b_perp, p_perp) = (
        b - axis * axis.dot(b),
        pole.as_dvec3() - axis * axis.dot(pole.as_dvec3()),
    );
    assert!(
        b_perp.normalize().dot(p_perp.normalize()) > 1.0 - 1e-6,
        "elbow towards the pole"
    );
    // Soft reach: beyond the soft start the limb stays bent and the end lies on the target line.
    for d in [0.95f32, 1.0, 1.2] {
        let target = Vec3::new(0.0, d, 0.0);
        let mut q = rig.rest_pose();
        bent(&mut q);
        let soft = IkSettings {
            soft_reach: Some(0.9),
            ..two_bone
        };
        let report = ik
            .solve(
                &rig,
                Affine3A::IDENTITY,
                &mut q,
                &[Effector::new(2, target)],
                &[],
                &soft,
            )
            .unwrap();
        let end = fk::world_transforms(&rig, &q)[2].translation.as_dvec3();
        let expected = two_bone::soft_distance(d as f64, 1.0, 0.9);
        assert!(
            (end.length() - expected).abs() < 1e-5 && end.x.abs() < 1e-5,
            "d {d}: end {end}"
        );
        assert!(
            end.length() < 1.0 && report.residuals[0] > 0.0,
            "d {d}: end {end} residual {}",
            report.residuals[0]
        );
    }
    // Degenerate: target at the start (folds), a zero-length lower bone, a pole on the target line.
    let cases = [
        (limb_rig(0.6, 0.4), Vec3::ZERO, None),
        (limb_rig(0.6, 0.0), Vec3::new(0.1, 0.5, 0.0), None),
        (
            limb_rig(0.6, 0.4),
            Vec3::new(0.0, 0.7, 0.0),
            Some(Vec3::new(0.0, 2.0, 0.0)),
        ),
    ];
    for (rig, target, pole) in cases {
        let mut q = rig.rest_pose();
        let mut e = Effector::new(2, target);
        e.pole = pole;
        let report = ik
            .solve(&rig, Affine3A::IDENTITY, &mut q, &[e], &[], &two_bone)
            .unwrap();
        assert!(
            q.iter().all(|v| v.is_finite()) && report.residuals[0].is_finite(),
            "{q:?}"
        );
    }
    // The folded case ends |l1 − l2| from the start.
    let rig = limb_rig(0.6, 0.4);
    let mut q = rig.rest_pose();
    bent(&mut q);
    ik.solve(
        &rig,
        Affine3A::IDENTITY,
        &mut q,
        &[Effector::new(2, Vec3::ZERO)],
        &[],
        &IkSettings {
            max_iterations: 1,
            ..two_bone
        },
    )
    .unwrap();
    let end = fk::world_transforms(&rig, &q)[2].translation;
    assert!((end.length() - 0.2).abs() < 1e-5, "{end}");
}

#[test]
fn two_bone_reaches_humanoid_limb_targets() {
    let rig = rigs::humanoid();
    let mut ik = IkSolver::new(&rig);
    let mut rng = Rng::new(77);
    let limbs = [
        ("hand_l", ["shoulder_l", "elbow_l"]),
        ("hand_r", ["shoulder_r", "elbow_r"]),
        ("foot_l", ["thigh_l", "knee_l"]),
        ("foot_r", ["thigh_r", "knee_r"]),
    ];
    for root in ROOTS {
        let (mut reached, mut analytic, mut total) = (0, 0, 0);
        for _ in 0..25 {
            for (effector, joints) in limbs {
                let bone = rig.bone_index(effector).unwrap();
                let truth = perturbed(&rig, &rig.rest_pose(), &joints, &mut rng);
                let target = world_point(&rig, root, &truth, bone, Vec3::ZERO);
                let mut q = rig.rest_pose();
                let settings = IkSettings {
                    solver: Solver::TwoBone,
                    ..IkSettings::default()
                };
                let report = ik
                    .solve(
                        &rig,
                        root,
                        &mut q,
                        &[Effector::new(bone, target)],
                        &[],
                        &settings,
                    )
                    .unwrap();
                assert!(dofs::within_limits(rig.layout(), rig.bones(), &q, 1e-9));
                reached += report.reached as usize;
                analytic += (report.iterations == 1) as usize;
                total += 1;
            }
        }
        println!(
            "two-bone humanoid limbs, root {:?}: reached {reached}/{total}, closed form alone {analytic}/{total}",
            root.matrix3.x_axis.x
        );
        assert!(
            reached as f64 >= floor(Solver::TwoBone, false, 0) * total as f64,
            "{reached}/{total}"
        );
    }
}

#[test]
fn reports_say_what_happened() {
    let rig = rigs::tentacle();
    let tip = rig.bone_index("tip").unwrap();
    let mut rng = Rng::new(4);
    let truth = random_pose(&rig, &mut rng);
    let target = world_point(&rig, Affine3A::IDENTITY, &truth, tip, Vec3::ZERO);
    let mut ik = IkSolver::new(&rig);
    let mut q = rig.rest_pose();
    let report = ik
        .solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(tip, target)],
            &[],
            &IkSettings::default(),
        )
        .unwrap();
    assert!(report.reached && report.iterations > 0);
    assert_eq!(report.residual_history.len(), report.iterations + 1);
    assert!(
        report.residual_history[0] > 0.1
            && *report.residual_history.last().unwrap() <= report.tolerance
    );
    assert!(
        (report.chain_length - 2.0 * (0.2 * 12.0 - 0.008 * 66.0) / 2.0).abs() < 1e-5,
        "{}",
        report.chain_length
    );
    assert!((report.tolerance - 1e-4 * report.chain_length).abs() < 1e-15);
    assert!(report.elapsed.as_nanos() > 0);
    // Already there: zero iterations.
    let again = ik
        .solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(tip, target)],
            &[],
            &IkSettings::default(),
        )
        .unwrap();
    assert_eq!(again.iterations, 0);
}
