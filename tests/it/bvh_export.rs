//! BVH export round trips: export → import gives the same world transforms at every frame, for
//! an animated humanoid (Euler balls, hinges, a free root), the glTF Fox (quaternion balls with
//! pre-rotations, in centimeters) and the shared BVH file; the CLI writes `.bvh`; scaled bones are
//! refused with the bone named.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, Vec3};
use ossa_io::{bvh, load_document};
use ossa_model::animation::{Clip, KeyMode};
use ossa_model::document::Document;
use ossa_model::fk::world_transforms;
use ossa_model::random::{Rng, random_pose};

fn shared(path: &str) -> String {
    ossa_test_support::shared_data(path)
}

/// The largest distance between the bone origins and between the tips of their unit axes of
/// `a` and `b` at every exported frame, relative to `size`.
fn worst_frame_difference(a: &Document, b: &Document, size: f32) -> f32 {
    let (frames, frame_time) = bvh::frames(a).unwrap();
    assert_eq!(b.skeleton.len(), a.skeleton.len());
    let mut worst = 0.0f32;
    for frame in 0..frames {
        let t = frame as f64 * frame_time;
        let pose = |d: &Document| match &d.clip {
            Some(c) => c.sample(&d.pose, t),
            None => d.pose.clone(),
        };
        let (wa, wb) = (
            world_transforms(&a.skeleton, &pose(a)),
            world_transforms(&b.skeleton, &pose(b)),
        );
        for (x, y) in wa.iter().zip(&wb) {
            let tips = |m: &Affine3A| {
                [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z].map(|v| m.transform_point3(v * size))
            };
            for (p, q) in tips(x).iter().zip(tips(y)) {
                worst = worst.max((*p - q).length() / size);
            }
        }
    }
    eprintln!(
        "{}: {frames} frames, worst relative difference {worst:e}",
        a.name
    );
    worst
}

fn round_trip(doc: &Document) -> Document {
    let text = bvh::to_bvh(doc).unwrap_or_else(|e| panic!("export: {e}"));
    bvh::parse(&text, "exported.bvh", "exported").unwrap_or_else(|e| panic!("re-import: {e}"))
}

#[test]
fn an_animated_humanoid_round_trips_frame_by_frame() {
    let mut doc = load_document("builtin:humanoid").unwrap_or_else(|e| panic!("{e}"));
    // Pre-rotations (as glTF and other rigs have them) go into the rotation channels too.
    let mut bones = doc.skeleton.bones().to_vec();
    for (i, b) in bones.iter_mut().enumerate().skip(1).step_by(3) {
        b.pre_rotation = glam::Quat::from_rotation_z(0.3 + 0.1 * i as f32);
    }
    doc.skeleton = ossa_model::skeleton::Skeleton::new(bones).unwrap_or_else(|e| panic!("{e}"));
    doc.meshes.clear();
    let mut clip = Clip::new("walk", &doc.skeleton);
    let mut rng = Rng::new(12);
    let all: Vec<usize> = (0..doc.pose.len()).collect();
    for time in [0.0, 0.4, 1.0] {
        let q = random_pose(&doc.skeleton, &mut rng, false);
        clip.key_pose(&doc.skeleton, &q, time, &all, KeyMode::Nearest);
    }
    doc.clip = Some(clip);
    let back = round_trip(&doc);
    assert_eq!(bvh::frames(&back).unwrap().0, 31, "1 s at 30 fps");
    let names: Vec<&str> = back
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    let expected: Vec<&str> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(names, expected);
    let worst = worst_frame_difference(&doc, &back, 1.0);
    assert!(worst < 1e-5, "worst difference {worst}");
}

#[test]
fn the_gltf_fox_round_trips_with_its_walk() {
    let mut doc = load_document(&shared("gltf/Fox.glb")).unwrap_or_else(|e| panic!("{e}"));
    let walk = ossa_model::animation::imported::find_animation(&doc.animations, "Walk")
        .unwrap_or_else(|| panic!("Fox has Walk"));
    doc.clip = Some(ossa_model::animation::clip_from_imported(
        &doc.skeleton,
        &doc.animations[walk],
    ));
    let back = round_trip(&doc);
    // Fox is in centimeters: compare axis tips 50 units long, relative.
    let worst = worst_frame_difference(&doc, &back, 50.0);
    assert!(worst < 1e-5, "worst difference {worst}");
}

#[test]
fn the_shared_bvh_file_round_trips() {
    let doc = load_document(&shared("bvh/test_simple.bvh")).unwrap_or_else(|e| panic!("{e}"));
    let text = bvh::to_bvh(&doc).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        text.contains("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation")
    );
    let back = round_trip(&doc);
    assert_eq!(
        back.skeleton.bones()[1].tail,
        doc.skeleton.bones()[1].tail,
        "End Site"
    );
    let worst = worst_frame_difference(&doc, &back, 10.0);
    assert!(worst < 1e-5, "worst difference {worst}");
}

#[test]
fn a_scaled_bone_is_refused_by_name_and_the_cli_writes_bvh() {
    let mut doc = load_document("builtin:arm").unwrap_or_else(|e| panic!("{e}"));
    let mut bones = doc.skeleton.bones().to_vec();
    bones[1].scale = Vec3::splat(2.0);
    let name = bones[1].name.clone();
    doc.skeleton = ossa_model::skeleton::Skeleton::new(bones).unwrap_or_else(|e| panic!("{e}"));
    let error = bvh::to_bvh(&doc)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(error.contains(&name) && error.contains("scale"), "{error}");

    let dir = std::env::temp_dir().join(format!("ossa-bvh-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let out = dir.join("humanoid.bvh");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(["convert", "builtin:humanoid"])
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(status.status.success(), "{status:?}");
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(stdout.contains("21 bones, 1 frames"), "{stdout}");
    let back = load_document(&out.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.skeleton.len(), 21);
    let _ = std::fs::remove_dir_all(&dir);
}
