//! Import of the shared glTF test files (see ../shared/data/CREDITS.md): node global transforms
//! through `ossa fk` against an independent computation from the JSON, meshes, skins, animations,
//! and hand-computed skinning of SimpleSkin.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use ossa_test_support::gltf as gltf_common;

use glam::Vec3;
use gltf_common::{data, global_matrices, json_of, node_name};
use ossa_io::load_document;
use ossa_model::fk;
use ossa_model::skinning::{Skinner, SkinningMethod};

fn run_cli(args: &[&str]) -> String {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out).expect("command succeeds");
    String::from_utf8(out).expect("utf-8")
}

#[test]
fn fk_reproduces_every_node_global_transform() {
    for file in ["SimpleSkin.gltf", "RiggedSimple.glb", "Fox.glb"] {
        let path = data(file);
        let json = json_of(&std::fs::read(&path).expect("test file"));
        let expected = global_matrices(&json);
        let output: serde_json::Value =
            serde_json::from_str(&run_cli(&["fk", &path, "--json"])).expect("JSON");
        let bones = output["bones"].as_array().expect("bones");
        let mut checked = 0;
        let mut worst = 0.0f64;
        for (i, m) in expected.iter().enumerate() {
            let Some(m) = m else { continue };
            let name = node_name(&json, i);
            let bone = bones
                .iter()
                .find(|b| b["name"] == name.as_str())
                .unwrap_or_else(|| panic!("{file}: node {i} '{name}' missing from fk"));
            let world: Vec<f64> = bone["world"]
                .as_array()
                .expect("world")
                .iter()
                .map(|v| v.as_f64().expect("number"))
                .collect();
            for k in 0..16 {
                // 1e-5 relative to the magnitude (Fox is in centimetres: translations up to ~70).
                let err = (world[k] - m[k]).abs() / m[k].abs().max(1.0);
                worst = worst.max(err);
                assert!(
                    err < 1e-5,
                    "{file}: node {i} '{name}' element {k}: {} vs {}",
                    world[k],
                    m[k]
                );
            }
            checked += 1;
        }
        let joints: usize = json["skins"]
            .as_array()
            .expect("skins")
            .iter()
            .map(|s| s["joints"].as_array().expect("joints").len())
            .sum();
        assert!(checked >= joints, "{file}: every joint node is checked");
        eprintln!("{file}: {checked} nodes, worst relative error {worst:.2e}");
    }
}

#[test]
fn fox_meshes_skins_and_animations() {
    let doc = load_document(&data("Fox.glb")).expect("Fox loads");
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    assert_eq!(doc.meshes.len(), 1);
    let mesh = &doc.meshes[0];
    assert_eq!(
        (
            mesh.vertex_count(),
            mesh.triangle_count(),
            mesh.is_skinned()
        ),
        (1728, 576, true)
    );
    assert!(
        mesh.computed_normals(),
        "Fox has no NORMAL: normals are computed"
    );
    assert_eq!(mesh.skin().bones.len(), 24);
    // Skin joint 0 is node 2 (`_rootJoint`, also the skin's `skeleton`).
    assert_eq!(
        doc.skeleton.bones()[mesh.skin().bones[0]].name,
        "_rootJoint"
    );
    let names: Vec<&str> = doc.animations.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    for (animation, duration) in doc.animations.iter().zip([3.4167, 0.7083, 1.1583]) {
        assert_eq!(animation.channels.len(), 21);
        assert!(
            (animation.duration() - duration).abs() < 1e-4,
            "{} lasts {}",
            animation.name,
            animation.duration()
        );
    }
    // Flat normals: each vertex of the unwelded mesh has its own triangle's normal.
    let p = mesh.positions();
    for t in mesh.indices().chunks_exact(3).take(50) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        let face = (p[b] - p[a]).cross(p[c] - p[a]).normalize();
        for v in [a, b, c] {
            assert!((mesh.normals()[v] - face).length() < 1e-5);
        }
    }
}

#[test]
fn rest_pose_reproduces_bind_positions_of_the_shared_files() {
    // In these files the inverse bind matrices invert the joints' rest transforms, and the mesh
    // nodes sit at the identity, so skinning at rest must give back the bind positions.
    for file in ["RiggedSimple.glb", "Fox.glb", "SimpleSkin.gltf"] {
        let doc = load_document(&data(file)).expect("loads");
        let world = fk::world_transforms(&doc.skeleton, &doc.pose);
        for mesh in &doc.meshes {
            let size = mesh
                .positions()
                .iter()
                .fold(1.0f32, |a, p| a.max(p.abs().max_element()));
            for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
                let mut s = Skinner::new();
                s.update(mesh, &world, method).expect("skins");
                let shift = if file == "SimpleSkin.gltf" {
                    Vec3::new(-0.5, 0.0, 0.0)
                } else {
                    Vec3::ZERO
                };
                for (v, (a, b)) in s.positions.iter().zip(mesh.positions()).enumerate() {
                    assert!(
                        (*a - (*b + shift)).length() < 2e-5 * size,
                        "{file} {method:?} vertex {v}: {a} vs {b}"
                    );
                }
            }
        }
    }
}

/// SimpleSkin (the glTF tutorial's example): joint 0 at (0, 1, 0), joint 1 its child, both
/// inverse bind matrices T(−0.5, −1, 0); the animation turns joint 1 about Z: 45° at t = 0.5 s,
/// 90° at t = 1 s. Vertex 8 (0, 2, 0) follows joint 1 only; vertex 4 (0, 1, 0) is half-half.
#[test]
fn simple_skin_by_hand() {
    let doc = load_document(&data("SimpleSkin.gltf")).expect("loads");
    assert_eq!(doc.animations.len(), 1);
    let names: Vec<&str> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(names, ["node0", "node1", "node2"]);
    let animation = &doc.animations[0];
    let skinned = |time: f64, method| {
        let q = animation.sample(&doc.skeleton, time);
        let world = fk::world_transforms(&doc.skeleton, &q);
        let mut s = Skinner::new();
        s.update(&doc.meshes[0], &world, method).expect("skins");
        s.positions
    };
    let close = |a: Vec3, b: Vec3| (a - b).length() < 2e-3;
    // t = 0.25: halfway between identity and 45° → 22.5° (slerp).
    let q = animation.sample(&doc.skeleton, 0.25);
    let world = fk::world_transforms(&doc.skeleton, &q);
    let angle = world[2].matrix3.x_axis.y.atan2(world[2].matrix3.x_axis.x);
    assert!(
        (angle.to_degrees() - 22.5).abs() < 0.1,
        "{}",
        angle.to_degrees()
    );
    // The file stores 0.707 for sin 45°, so the hand values hold to ~1e-3.
    let lbs = skinned(1.0, SkinningMethod::Lbs);
    assert!(close(lbs[8], Vec3::new(-1.0, 0.5, 0.0)), "{}", lbs[8]);
    assert!(close(lbs[4], Vec3::new(-0.25, 0.75, 0.0)), "{}", lbs[4]);
    assert!(close(lbs[0], Vec3::new(-0.5, 0.0, 0.0)), "{}", lbs[0]);
    let dqs = skinned(1.0, SkinningMethod::Dqs);
    assert!(close(dqs[8], Vec3::new(-1.0, 0.5, 0.0)), "{}", dqs[8]);
    // Half of a 90° turn about (0, 1): (−0.5, 1) turns by 45° about it.
    let h = 0.5 * std::f32::consts::FRAC_1_SQRT_2;
    assert!(close(dqs[4], Vec3::new(-h, 1.0 - h, 0.0)), "{}", dqs[4]);
}

#[test]
fn rigged_simple_mesh_node_is_not_at_the_root() {
    let doc = load_document(&data("RiggedSimple.glb")).expect("loads");
    let mesh = &doc.meshes[0];
    let node = &doc.skeleton.bones()[mesh.node];
    assert_eq!(node.name, "Cylinder");
    assert_eq!(
        node.parent.map(|p| doc.skeleton.bones()[p].name.as_str()),
        Some("Armature")
    );
    assert_eq!(mesh.skin().bones.len(), 4);
    assert_eq!(doc.animations[0].channels.len(), 12);
    // Bending: at t = 3.3 s the top of the cylinder has left the Y axis.
    let q = doc.animations[0].sample(&doc.skeleton, 3.3);
    let world = fk::world_transforms(&doc.skeleton, &q);
    let mut s = Skinner::new();
    s.update(mesh, &world, SkinningMethod::Lbs).expect("skins");
    let top = s
        .positions
        .iter()
        .zip(mesh.positions())
        .max_by(|a, b| a.1.y.total_cmp(&b.1.y))
        .map(|(p, _)| *p)
        .expect("vertices");
    assert!(top.x.hypot(top.z) > 1.0, "top of the cylinder at {top}");
}

#[test]
fn truncated_files_are_refused_without_panic() {
    let bytes = std::fs::read(data("Fox.glb")).expect("Fox");
    for cut in [
        0,
        3,
        11,
        12,
        19,
        20,
        100,
        1000,
        5000,
        bytes.len() / 3,
        bytes.len() / 2,
        bytes.len() - 1,
    ] {
        let err = ossa_io::gltf::import(&bytes[..cut], None, "Fox.glb", "Fox")
            .expect_err("truncated file refused");
        assert_eq!(err.file, "Fox.glb");
        assert!(!err.message.is_empty());
    }
    let text = std::fs::read(data("SimpleSkin.gltf")).expect("SimpleSkin");
    for cut in [1, 50, 200, text.len() - 2] {
        assert!(ossa_io::gltf::import(&text[..cut], None, "SimpleSkin.gltf", "s").is_err());
    }
}

#[test]
fn animations_drive_joints_in_any_chart() {
    // Switching a joint to an Euler chart keeps every sampled world transform.
    let doc = load_document(&data("Fox.glb")).expect("loads");
    let walk = &doc.animations[1];
    let neck = doc.skeleton.bone_index("b_Neck_04").expect("neck");
    let hip = doc.skeleton.bone_index("b_Hip_01").expect("hip");
    let order = ossa_model::rotation::EulerOrder::XYZ;
    let (euler, _) = doc
        .skeleton
        .with_chart(neck, ossa_model::joint::Chart::Euler { order }, &doc.pose)
        .expect("chart");
    let (euler, _) = euler
        .with_chart(
            hip,
            ossa_model::joint::Chart::RotationVector,
            &euler.rest_pose(),
        )
        .expect("chart");
    for t in [0.0, 0.3, 0.61] {
        let a = fk::world_transforms(&doc.skeleton, &walk.sample(&doc.skeleton, t));
        let b = fk::world_transforms(&euler, &walk.sample(&euler, t));
        for (x, y) in a.iter().zip(&b) {
            assert!(x.abs_diff_eq(*y, 1e-3), "t = {t}");
        }
    }
}
