//! Limb IK: the default chain of a drag stops at the limb (humanoid and Fox), the pole turns the
//! elbow without moving the hand, and two-bone IK with a pole never flips the elbow to the other
//! side while the target sweeps through the shoulder.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use glam::{Affine3A, Vec3};
use ossa_io::load_document;
use ossa_model::fk::world_transforms;
use ossa_model::ik::limb::{default_pole, limb_top, swivel_to_pole};
use ossa_model::ik::{Effector, IkSettings, IkSolver, Solver, limb_chain_length, limb_of};
use ossa_model::rigs;

fn shared(path: &str) -> String {
    ossa_test_support::shared_data(path)
}

#[test]
fn fox_limbs_stop_at_the_neck_and_the_upper_arm() {
    let doc = load_document(&shared("gltf/Fox.glb")).unwrap();
    let s = &doc.skeleton;
    let b = |n: &str| s.bone_index(n).unwrap();
    let tail = |n: &str| s.bones()[b(n)].tail;
    assert_eq!(limb_top(s, b("b_Head_05")), b("b_Neck_04"));
    assert_eq!(limb_top(s, b("b_LeftHand_011")), b("b_LeftUpperArm_09"));
    assert_eq!(limb_top(s, b("b_RightFoot02_022")), b("b_RightLeg01_019"));
    // Head and neck only: the spine, the hip and the root stay (the whole chain has 5 joints).
    assert_eq!(
        limb_chain_length(s, b("b_Head_05"), tail("b_Head_05"), true),
        2
    );
    assert_eq!(
        limb_chain_length(s, b("b_LeftHand_011"), tail("b_LeftHand_011"), true),
        3
    );
    let arm = limb_of(s, b("b_LeftHand_011")).unwrap();
    assert_eq!(
        [arm.upper, arm.middle, arm.end],
        [
            b("b_LeftUpperArm_09"),
            b("b_LeftForeArm_010"),
            b("b_LeftHand_011")
        ]
    );
    assert_eq!(limb_of(s, b("b_Head_05")), None);
}

/// The arm bent a little (elbow 40°) so that it has a bend plane.
fn bent_arm() -> (ossa_model::skeleton::Skeleton, Vec<f64>) {
    let s = rigs::humanoid();
    let mut q = s.rest_pose();
    q[s.layout().index("elbow_l.angle").unwrap()] = 0.7;
    (s, q)
}

#[test]
fn the_pole_swings_the_elbow_and_the_hand_stays() {
    let (s, mut q) = bent_arm();
    let limb = limb_of(&s, s.bone_index("hand_l").unwrap()).unwrap();
    let mut world = world_transforms(&s, &q);
    let hand_before = world[limb.end];
    let pole = default_pole(&s, &world, limb).unwrap();
    // A pole straight below the elbow's line.
    let [root, middle, end] = ossa_model::ik::limb::limb_points(&world, limb);
    let line = (end - root).normalize();
    let mut down = -Vec3::Y - line * line.dot(-Vec3::Y);
    down = down.normalize();
    let wanted = middle + down * 0.4;
    assert!(
        pole.distance(wanted) > 0.05,
        "the default pole is elsewhere"
    );
    assert!(swivel_to_pole(
        &s,
        Affine3A::IDENTITY,
        &mut q,
        &mut world,
        limb,
        wanted,
        true
    ));
    assert_eq!(world, world_transforms(&s, &q), "world kept as the FK of q");
    let [root2, middle2, end2] = ossa_model::ik::limb::limb_points(&world, limb);
    assert!(root2.distance(root) < 1e-6 && end2.distance(end) < 1e-5);
    let off = middle2 - root2;
    let side = (off - line * line.dot(off)).normalize();
    let toward = ((wanted - root) - line * line.dot(wanted - root)).normalize();
    assert!(
        side.dot(toward) > 0.9999,
        "elbow points at the pole: {side}"
    );
    let (_, r_before, _) = hand_before.to_scale_rotation_translation();
    let (_, r_after, _) = world[limb.end].to_scale_rotation_translation();
    assert!(
        r_before.angle_between(r_after) < 1e-3,
        "the hand keeps its orientation"
    );
    assert!(middle2.distance(middle) > 0.05, "the elbow moved");
}

/// Sweeps the wrist target along a line through the shoulder in 200 steps, each solve starting
/// from the last (as a drag does): the elbow stays on the pole's side of the shoulder–target
/// line throughout.
#[test]
fn two_bone_with_a_pole_never_flips_when_the_target_passes_the_shoulder() {
    let (s, mut q) = bent_arm();
    let hand = s.bone_index("hand_l").unwrap();
    let limb = limb_of(&s, hand).unwrap();
    let world = world_transforms(&s, &q);
    let shoulder = Vec3::from(world[limb.upper].translation);
    let pole_dir = Vec3::new(0.0, -0.3, -1.0).normalize();
    let pole = shoulder + Vec3::new(0.2, -0.2, 0.0) + pole_dir * 0.5;
    let settings = IkSettings {
        solver: Solver::TwoBone,
        chain_length: 2,
        ..IkSettings::default()
    };
    let mut solver = IkSolver::new(&s);
    let (from, to) = (
        shoulder + Vec3::new(0.45, 0.12, 0.1),
        shoulder + Vec3::new(-0.15, -0.04, -0.033),
    );
    let mut reached = 0;
    for i in 0..200 {
        let target = from.lerp(to, i as f32 / 199.0);
        let effector = Effector::new(hand, target).with_pole(pole);
        let report = solver
            .solve(&s, Affine3A::IDENTITY, &mut q, &[effector], &[], &settings)
            .unwrap();
        reached += usize::from(report.residuals[0] < 1e-3);
        let w = world_transforms(&s, &q);
        let [root, middle, end] = ossa_model::ik::limb::limb_points(&w, limb);
        let line = (end - root).normalize_or_zero();
        let off = middle - root;
        let side = off - line * line.dot(off);
        let toward = (pole - root) - line * line.dot(pole - root);
        assert!(
            side.length() < 1e-4 || side.dot(toward) > 0.0,
            "step {i}: target {target}, elbow on the far side ({side} vs {toward})"
        );
    }
    assert!(reached > 100, "reached {reached} of 200");
}
