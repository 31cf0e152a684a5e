//! Retargeting measured on the CMU walk (issue 25): onto its own hierarchy scaled, in an A-pose,
//! renamed Mixamo-style, onto the built-in humanoid and onto the other capture's skeleton, and a
//! target the map cannot fill.

use std::f64::consts::PI;

use glam::DVec3;
use ossa_model::animation::Clip;
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::joint::Joint;
use ossa_model::mocap::{ClipMetrics, ContactKind, MotionFrames, WorldPositions, skeleton_height};
use ossa_model::retarget::{
    BoneMap, ResolvedMap, RetargetError, RetargetJob, RetargetOutput, RetargetPlan,
    RetargetSettings, direction_errors, guess_map,
};
use ossa_model::skeleton::{Bone, Skeleton};

fn shared(file: &str) -> String {
    format!("{}/../../../shared/data/{file}", env!("CARGO_MANIFEST_DIR"))
}

fn load(file: &str) -> Document {
    ossa_io::load_document(&shared(file)).unwrap()
}

/// The walk and its frames.
fn walk() -> (Document, MotionFrames) {
    let doc = load("bvh/cmu_131_01.bvh");
    let clip: &Clip = doc.clip.as_ref().unwrap();
    let motion = MotionFrames::from_clip(clip, &doc.skeleton.rest_pose()).unwrap();
    (doc, motion)
}

/// `skeleton` with every OFFSET (and tail, and root translation) times `factor`.
fn scaled(skeleton: &Skeleton, factor: f32) -> Skeleton {
    let bones: Vec<Bone> = skeleton
        .bones()
        .iter()
        .map(|b| {
            let mut b = b.clone();
            b.offset *= factor;
            b.tail *= factor;
            if let Joint::Free { .. } = b.joint {
                for r in &mut b.rest[..3] {
                    *r *= f64::from(factor);
                }
            }
            b
        })
        .collect();
    Skeleton::new(bones).unwrap()
}

/// `skeleton` with both arms' rest turned `degrees` down about the body's forward axis: every
/// OFFSET (and tail) below the upper arms turned, as a BVH file with an A-pose rest has them
/// (the capture's rest frames are all the identity, so offsets are in world axes).
fn arms_down(skeleton: &Skeleton, degrees: f64) -> Skeleton {
    let world = fk::world_transforms(skeleton, &skeleton.rest_pose());
    assert!(
        world
            .iter()
            .all(|w| w.matrix3.abs_diff_eq(glam::Mat3A::IDENTITY, 1e-6))
    );
    let mut bones = skeleton.bones().to_vec();
    for (name, sign) in [("LeftShoulder", -1.0), ("RightShoulder", 1.0)] {
        let arm = skeleton.bone_index(name).unwrap();
        let turn = glam::Quat::from_rotation_z((sign * degrees.to_radians()) as f32);
        for b in skeleton.subtree(arm) {
            if b != arm {
                bones[b].offset = turn * bones[b].offset;
            }
            bones[b].tail = turn * bones[b].tail;
        }
    }
    Skeleton::new(bones).unwrap()
}

/// The world direction of `bone` to `child` at rest.
fn rest_direction(skeleton: &Skeleton, bone: &str, child: &str) -> DVec3 {
    let w = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let at = |n: &str| glam::Vec3::from(w[skeleton.bone_index(n).unwrap()].translation).as_dvec3();
    (at(child) - at(bone)).normalize()
}

/// The Mixamo name of each CMU joint (joints Mixamo has no bone for keep their CMU name), with
/// the `mixamorig:` prefix.
fn mixamo_name(cmu: &str) -> String {
    let table = [
        ("LeftHip", "LeftUpLeg"),
        ("LeftKnee", "LeftLeg"),
        ("LeftAnkle", "LeftFoot"),
        ("LeftToe", "LeftToeBase"),
        ("RightHip", "RightUpLeg"),
        ("RightKnee", "RightLeg"),
        ("RightAnkle", "RightFoot"),
        ("RightToe", "RightToeBase"),
        ("lowerback", "Spine"),
        ("Chest", "Spine1"),
        ("Chest2", "Spine2"),
        ("LeftCollar", "LeftShoulder"),
        ("LeftShoulder", "LeftArm"),
        ("LeftElbow", "LeftForeArm"),
        ("LeftWrist", "LeftHand"),
        ("LFingers", "LeftHandIndex1"),
        ("LThumb", "LeftHandThumb1"),
        ("RightCollar", "RightShoulder"),
        ("RightShoulder", "RightArm"),
        ("RightElbow", "RightForeArm"),
        ("RightWrist", "RightHand"),
        ("RFingers", "RightHandIndex1"),
        ("RThumb", "RightHandThumb1"),
    ];
    let name = table
        .iter()
        .find(|(c, _)| *c == cmu)
        .map_or(cmu, |(_, m)| m);
    format!("mixamorig:{name}")
}

fn renamed(skeleton: &Skeleton) -> Skeleton {
    let bones = skeleton
        .bones()
        .iter()
        .map(|b| {
            let mut b = b.clone();
            b.name = mixamo_name(&b.name);
            b
        })
        .collect();
    Skeleton::new(bones).unwrap()
}

fn run(
    source: &Skeleton,
    motion: &MotionFrames,
    target: &Skeleton,
    map: &ResolvedMap,
    plants: bool,
) -> RetargetOutput {
    RetargetJob {
        source,
        motion,
        target,
        map,
        settings: RetargetSettings {
            plants,
            ..Default::default()
        },
    }
    .run()
    .unwrap()
}

fn degrees(radians: &[f64]) -> (f64, f64, f64) {
    let mut d: Vec<f64> = radians.iter().map(|r| r * 180.0 / PI).collect();
    d.sort_by(f64::total_cmp);
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let p95 = d[(d.len() * 95 / 100).min(d.len() - 1)];
    (mean, p95, *d.last().unwrap())
}

#[test]
fn onto_its_own_hierarchy_scaled_every_joint_is_scaled() {
    let (doc, motion) = walk();
    let target = scaled(&doc.skeleton, 1.25);
    let map = guess_map(&doc.skeleton, &target).unwrap();
    assert_eq!(
        map.pairs.len(),
        doc.skeleton.len(),
        "every joint pairs with itself"
    );
    assert!(map.pairs.iter().all(|p| p.source == p.target));
    let out = run(&doc.skeleton, &motion, &target, &map, false);
    assert!((out.scale - 1.25).abs() < 1e-6, "{}", out.scale);
    let (s, t) = (
        WorldPositions::of(&doc.skeleton, &motion),
        WorldPositions::of(&target, &out.motion),
    );
    let height = skeleton_height(&target);
    let worst = s
        .positions
        .iter()
        .zip(&t.positions)
        .map(|(a, b)| f64::from((*a * 1.25 - *b).length()))
        .fold(0.0, f64::max);
    println!(
        "scaled: worst joint error {:.2e} of the height",
        worst / height
    );
    assert!(worst <= 1e-3 * height, "{worst} vs height {height}");
}

#[test]
fn onto_an_a_pose_rest_every_bone_points_where_the_source_points() {
    let (doc, motion) = walk();
    let target = arms_down(&scaled(&doc.skeleton, 1.25), 40.0);
    let turned = rest_direction(&target, "LeftShoulder", "LeftElbow")
        .angle_between(rest_direction(&doc.skeleton, "LeftShoulder", "LeftElbow"));
    assert!(
        (turned.to_degrees() - 40.0).abs() < 1e-3,
        "{}",
        turned.to_degrees()
    );
    let map = guess_map(&doc.skeleton, &target).unwrap();
    let out = run(&doc.skeleton, &motion, &target, &map, false);
    let errors = direction_errors(&doc.skeleton, &motion, &target, &out.motion, &map);
    let (mean, p95, worst) = degrees(&errors);
    println!("A-pose: direction error mean {mean:.4}°, p95 {p95:.4}°, worst {worst:.4}°");
    assert!(mean <= 0.5 && worst <= 2.0, "mean {mean}°, worst {worst}°");
    // Copying local rotations instead is off by the full turn on the upper arms.
    let copied = MotionFrames {
        poses: motion.poses.clone(),
        ..motion.clone()
    };
    let naive = direction_errors(&doc.skeleton, &motion, &target, &copied, &map);
    assert!(degrees(&naive).2 > 30.0);
}

#[test]
fn a_mixamo_renamed_skeleton_pairs_by_the_guess() {
    let (doc, _) = walk();
    let target = renamed(&doc.skeleton);
    let map = guess_map(&doc.skeleton, &target).unwrap();
    let correct = doc
        .skeleton
        .bones()
        .iter()
        .enumerate()
        .filter(|(i, b)| {
            map.target_of_source[*i].is_some_and(|t| target.bones()[t].name == mixamo_name(&b.name))
        })
        .count();
    let share = correct as f64 / doc.skeleton.len() as f64;
    println!(
        "Mixamo names: {correct} of {} paired correctly",
        doc.skeleton.len()
    );
    assert!(share >= 0.9, "{share}");
    let json = BoneMap::of_pairs(&doc.skeleton, &target, &map.pairs).to_json();
    let back = BoneMap::from_json(&json).unwrap();
    assert_eq!(
        back.resolve(&doc.skeleton, &target, 1.0)
            .unwrap()
            .source_of_target,
        map.source_of_target,
        "the map round-trips through JSON"
    );
}

#[test]
fn a_map_naming_a_missing_bone_is_refused_naming_it() {
    let (doc, _) = walk();
    let humanoid = ossa_model::rigs::humanoid();
    let map = BoneMap::from_json(r#"{"pairs": {"Hips": "hip", "LeftKnee": "kneecap_l"}}"#).unwrap();
    let err = map.resolve(&doc.skeleton, &humanoid, 1.0).unwrap_err();
    assert_eq!(err, RetargetError::UnknownTargetBone("kneecap_l".into()));
    assert!(err.to_string().contains("'kneecap_l'"), "{err}");
    let map = BoneMap::from_json(r#"{"pairs": {"Tail": "hip"}}"#).unwrap();
    let err = map.resolve(&doc.skeleton, &humanoid, 1.0).unwrap_err();
    assert!(err.to_string().contains("'Tail'"), "{err}");
    assert!(BoneMap::from_json(r#"{"pairs": ["Hips"]}"#).is_err());
}

/// The largest horizontal drift of the toe plants, as a fraction of the height.
fn toe_drift(
    skeleton: &Skeleton,
    motion: &MotionFrames,
    out_feet: &[ossa_model::mocap::Foot],
    plants: &[ossa_model::mocap::Plant],
) -> f64 {
    let positions = WorldPositions::of(skeleton, motion);
    let metrics = ClipMetrics::measure(
        skeleton,
        &positions,
        motion.frame_time,
        plants,
        out_feet,
        &positions,
        &[],
    );
    let toe = |bone: usize| {
        out_feet
            .iter()
            .any(|f| f.bone == bone && f.kind == ContactKind::Toe)
    };
    plants
        .iter()
        .zip(&metrics.drift)
        .filter(|(p, _)| toe(p.foot))
        .map(|(_, d)| *d)
        .fold(0.0, f64::max)
        / skeleton_height(skeleton)
}

#[test]
fn plants_kept_the_toes_do_not_drift() {
    let (doc, motion) = walk();
    let target = scaled(&doc.skeleton, 1.25);
    let map = guess_map(&doc.skeleton, &target).unwrap();
    let out = run(&doc.skeleton, &motion, &target, &map, true);
    assert!(out.plants.len() >= 4, "{} plants", out.plants.len());
    let feet = ossa_model::mocap::find_feet(&doc.skeleton);
    let source_plants =
        ossa_model::mocap::detect_plants(&doc.skeleton, &motion, &feet, Default::default())
            .unwrap();
    let before = toe_drift(&doc.skeleton, &motion, &feet, &source_plants);
    let after = toe_drift(&target, &out.motion, &out.feet, &out.plants);
    println!(
        "toe drift: source {:.3}%, target {:.3}%",
        before * 100.0,
        after * 100.0
    );
    assert!(after <= 0.003, "{after}");
    let without = run(&doc.skeleton, &motion, &target, &map, false);
    let loose = toe_drift(&target, &without.motion, &out.feet, &out.plants);
    assert!(
        loose > after,
        "without plants the toes drift as the source's: {loose}"
    );
}

/// Mean, 95th percentile and worst direction error (degrees) of the retarget of the walk onto
/// `target`, over every bone's primary aim or only those `only` accepts (by target bone name);
/// checks that the target's limits hold at every frame.
fn follow(
    source: &Document,
    motion: &MotionFrames,
    target: &Skeleton,
    plants: bool,
    only: impl Fn(&str) -> bool,
) -> (f64, f64, f64) {
    let map = guess_map(&source.skeleton, target).unwrap();
    let out = run(&source.skeleton, motion, target, &map, plants);
    let plan = RetargetPlan::new(&source.skeleton, target, &map);
    let aims: Vec<bool> = plan
        .primary_aims()
        .map(|a| only(&target.bones()[a.from].name))
        .collect();
    let errors: Vec<f64> = direction_errors(&source.skeleton, motion, target, &out.motion, &map)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| aims[i % aims.len()])
        .map(|(_, e)| e)
        .collect();
    let limited = (0..out.motion.frames()).all(|f| {
        ossa_model::dofs::within_limits(target.layout(), target.bones(), out.motion.pose(f), 1e-6)
    });
    assert!(limited, "the target's limits hold");
    degrees(&errors)
}

fn assert_follows(source: &Document, motion: &MotionFrames, target: &Skeleton, what: &str) {
    for plants in [false, true] {
        let (mean, p95, worst) = follow(source, motion, target, plants, |_| true);
        println!(
            "{what} (plants {plants}): direction error mean {mean:.3}°, p95 {p95:.3}°, worst {worst:.3}°"
        );
        // The directions are the retarget's; holding the plants then bends the legs on purpose.
        if !plants {
            assert!(
                mean <= 3.0 && p95 <= 8.0,
                "{what}: mean {mean}°, p95 {p95}°"
            );
        }
    }
}

/// The humanoid with every joint limit removed.
fn unlimited(skeleton: &Skeleton) -> Skeleton {
    let bones = skeleton
        .bones()
        .iter()
        .map(|b| {
            let mut b = b.clone();
            match &mut b.joint {
                Joint::Ball { limits, .. } => *limits = Default::default(),
                Joint::Hinge { limit, .. } => *limit = None,
                _ => {}
            }
            b
        })
        .collect();
    Skeleton::new(bones).unwrap()
}

#[test]
fn onto_the_humanoid_with_hinge_knees_and_elbows() {
    let (doc, motion) = walk();
    let humanoid = ossa_model::rigs::humanoid();
    // Its hinges without limits: the two-bone solve follows every captured limb exactly.
    assert_follows(
        &doc,
        &motion,
        &unlimited(&humanoid),
        "humanoid without limits",
    );
    // With its limits: legs, spine and head as the measure asks; the arms are bound by the
    // shoulders' range (the capture's collars rise 25°, its arms hang below the shoulder's
    // −85°), reported, not hidden.
    let not_arm = |n: &str| !(n.starts_with("shoulder") || n.starts_with("elbow"));
    for plants in [false, true] {
        let (mean, p95, worst) = follow(&doc, &motion, &humanoid, plants, not_arm);
        println!(
            "humanoid legs, spine, head (plants {plants}): mean {mean:.3}°, p95 {p95:.3}°, worst {worst:.3}°"
        );
        assert!(
            plants || (mean <= 3.0 && p95 <= 8.0),
            "mean {mean}°, p95 {p95}°"
        );
        let (mean, p95, worst) = follow(&doc, &motion, &humanoid, plants, |_| true);
        println!(
            "humanoid all bones (plants {plants}): mean {mean:.3}°, p95 {p95:.3}°, worst {worst:.3}°"
        );
        assert!(plants || mean <= 4.0, "mean {mean}°");
    }
    let map = guess_map(&doc.skeleton, &humanoid).unwrap();
    let name = |s: &Skeleton, i: usize| s.bones()[i].name.clone();
    let pairs: Vec<(String, String)> = map
        .pairs
        .iter()
        .map(|p| (name(&doc.skeleton, p.source), name(&humanoid, p.target)))
        .collect();
    for (s, t) in [
        ("Hips", "hip"),
        ("LeftHip", "thigh_l"),
        ("RightKnee", "knee_r"),
        ("LeftShoulder", "shoulder_l"),
        ("LeftCollar", "clavicle_l"),
        ("RightWrist", "hand_r"),
        ("Head", "head"),
        ("Chest2", "chest"),
    ] {
        assert!(
            pairs.contains(&(s.into(), t.into())),
            "{s} → {t}: {pairs:?}"
        );
    }
}

#[test]
fn onto_the_other_captures_skeleton() {
    let (doc, motion) = walk();
    let other = load("bvh/cmu_131_03.bvh");
    assert_follows(&doc, &motion, &other.skeleton, "cmu_131_03");
}

#[test]
fn a_target_without_legs_is_refused_clearly() {
    let (doc, _) = walk();
    let rigged = load("gltf/RiggedSimple.glb");
    let err = guess_map(&doc.skeleton, &rigged.skeleton).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, RetargetError::CannotFill(_)), "{text}");
    assert!(
        text.contains("left thigh") && text.contains("hips"),
        "{text}"
    );
}

#[test]
fn unmapped_target_bones_keep_their_rest() {
    let (doc, motion) = walk();
    let humanoid = ossa_model::rigs::humanoid();
    let mut map = guess_map(&doc.skeleton, &humanoid).unwrap();
    let toe = humanoid.bone_index("toe_l").unwrap();
    map.pairs.retain(|p| p.target != toe);
    let map = ResolvedMap::new(&doc.skeleton, &humanoid, map.pairs).unwrap();
    let out = run(&doc.skeleton, &motion, &humanoid, &map, false);
    let range = humanoid.layout().bone_dofs(toe);
    let rest = humanoid.rest_pose();
    for f in 0..out.motion.frames() {
        assert_eq!(&out.motion.pose(f)[range.clone()], &rest[range.clone()]);
    }
}

#[test]
fn cmu_onto_the_humanoid_exports_a_glb_that_reloads_with_the_walk() {
    let (doc, _) = walk();
    let clip = doc.clip.clone().unwrap();
    let humanoid = ossa_io::load_document("builtin:humanoid").unwrap();
    let (out, report) = ossa_io::retarget::retarget_document(
        &doc,
        &clip,
        humanoid.clone(),
        None,
        RetargetSettings::default(),
    )
    .unwrap();
    assert_eq!(report.frames, 994);
    assert_eq!(
        report.pairs.get("LeftHip").map(String::as_str),
        Some("thigh_l")
    );
    assert!(
        report.unmapped_target.is_empty(),
        "{:?}",
        report.unmapped_target
    );
    assert!(report.unmapped_source.contains(&"LHipJoint".to_string()));
    assert!(report.plants > 4, "{}", report.plants);
    assert!(
        report.scale > 0.02 && report.scale < 0.1,
        "inches to meters-ish: {}",
        report.scale
    );
    let json = serde_json::to_value(&report).unwrap();
    for key in [
        "pairs",
        "unmapped_source",
        "unmapped_target",
        "scale",
        "frames",
        "plants",
        "seconds",
    ] {
        assert!(json.get(key).is_some(), "{key}");
    }
    let dir = std::env::temp_dir().join(format!("ossa-retarget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for file in ["walk.glb", "walk.bvh", "walk.ossa"] {
        let path = dir.join(file);
        ossa_io::retarget::save_any(&out, &path).unwrap();
        let back = ossa_io::load_document(path.to_str().unwrap()).unwrap();
        assert_eq!(back.skeleton.len(), humanoid.skeleton.len(), "{file}");
        let clip = back
            .clip
            .clone()
            .or_else(|| {
                back.animations
                    .first()
                    .map(|a| ossa_model::animation::clip_from_imported(&back.skeleton, a))
            })
            .unwrap();
        assert!(
            (clip.duration - 993.0 / 120.0).abs() < 0.02,
            "{file}: {}",
            clip.duration
        );
        // The hips travel as the source's, scaled.
        let hip = back.skeleton.bone_index("hip").unwrap();
        let at = |t: f64| {
            let q = clip.sample(&back.skeleton.rest_pose(), t);
            fk::world_transforms(&back.skeleton, &q)[hip].translation
        };
        let travel = (at(clip.duration) - at(0.0)).length();
        assert!(travel > 1.0, "{file}: the hips travel {travel} m");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The largest per-frame move of any joint (fraction of the height) and turn of any bone
/// (degrees), with the bone and frame of the turn.
fn largest_steps(
    skeleton: &Skeleton,
    motion: &MotionFrames,
    counts: impl Fn(&str) -> bool,
) -> (f64, f64, (usize, usize)) {
    let world = |f: usize| fk::world_transforms(skeleton, motion.pose(f));
    let height = skeleton_height(skeleton);
    let (mut jump, mut turn, mut at) = (0.0f64, 0.0f64, (0, 0));
    let mut before = world(0);
    for f in 1..motion.frames() {
        let now = world(f);
        for (b, (x, y)) in before.iter().zip(&now).enumerate() {
            if !counts(&skeleton.bones()[b].name) {
                continue;
            }
            jump = jump.max(f64::from((x.translation - y.translation).length()) / height);
            let (_, rx, _) = x.to_scale_rotation_translation();
            let (_, ry, _) = y.to_scale_rotation_translation();
            let angle = f64::from(rx.angle_between(ry)).to_degrees();
            if angle > turn {
                (turn, at) = (angle, (f, b));
            }
        }
        before = now;
    }
    (jump, turn, at)
}

#[test]
fn the_humanoid_clip_is_continuous() {
    let (doc, motion) = walk();
    let (source_jump, source_turn, _) = largest_steps(&doc.skeleton, &motion, |_| true);
    println!(
        "source: largest per-frame joint move {:.3}% of the height, turn {source_turn:.2}°",
        source_jump * 100.0
    );
    let humanoid = ossa_model::rigs::humanoid();
    let map = guess_map(&doc.skeleton, &humanoid).unwrap();
    // The arms where the shoulders' limits clip still jump (issue 25's known defect).
    let not_arm = |n: &str| {
        !["shoulder", "elbow", "hand"]
            .iter()
            .any(|a| n.starts_with(a))
    };
    for plants in [false, true] {
        let out = run(&doc.skeleton, &motion, &humanoid, &map, plants);
        let (all, _, _) = largest_steps(&humanoid, &out.motion, |_| true);
        let (jump, turn, at) = largest_steps(&humanoid, &out.motion, not_arm);
        println!(
            "plants {plants}: largest per-frame joint move {:.3}% of the height ({:.3}% with the arms), turn {turn:.2}° ({} at frame {})",
            jump * 100.0,
            all * 100.0,
            humanoid.bones()[at.1].name,
            at.0
        );
        assert!(
            jump <= 1.2 * source_jump,
            "{jump} vs the source's {source_jump}"
        );
        assert!(
            turn < 45.0,
            "{turn}° at {at:?} (the source turns {source_turn}°)"
        );
    }
}
