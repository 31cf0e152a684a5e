//! glTF export: round trips (glTF import → clip → export → import samples the same q(t); BVH and
//! keyed built-in rigs re-import with the same world transforms at every frame), `ossa convert`,
//! and the Khronos glTF-Validator (no errors, no warnings) when Node and `gltf-validator` are
//! installed (`npm install -g gltf-validator`; the test sets NODE_PATH from `npm root -g`).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use ossa_test_support::gltf as gltf_common;

use glam::DQuat;
use gltf_common::validator::{assert_valid, out_dir};
use ossa_io::gltf::{ExportOptions, export};
use ossa_model::animation::{Clip, KeyMode, clip_from_imported};
use ossa_model::document::Document;
use ossa_model::fk::world_transforms;

fn data(path: &str) -> String {
    ossa_test_support::shared_data(path)
}

fn reimport(bytes: &[u8], name: &str) -> Document {
    ossa_io::gltf::import(bytes, None, name, name).unwrap_or_else(|e| panic!("re-import: {e}"))
}

/// The world transforms of both documents' same-named bones agree at `times`.
fn assert_same_motion(
    a: &Document,
    clip_a: &Clip,
    b: &Document,
    clip_b: &Clip,
    times: &[f64],
    tolerance: f32,
) {
    for &t in times {
        let wa = world_transforms(&a.skeleton, &clip_a.sample(&a.skeleton.rest_pose(), t));
        let wb = world_transforms(&b.skeleton, &clip_b.sample(&b.skeleton.rest_pose(), t));
        for (i, bone) in a.skeleton.bones().iter().enumerate() {
            let j = b
                .skeleton
                .bone_index(&bone.name)
                .unwrap_or_else(|| panic!("bone {} lost", bone.name));
            let size = wa[i].translation.length().max(1.0);
            assert!(
                wa[i].abs_diff_eq(wb[j], tolerance * size),
                "{} at t = {t}: {:?} vs {:?}",
                bone.name,
                wa[i],
                wb[j]
            );
        }
    }
}

#[test]
fn gltf_animations_survive_import_export_import() {
    for (file, anim) in [
        ("gltf/Fox.glb", "Walk"),
        ("gltf/SimpleSkin.gltf", "animation0"),
        ("gltf/RiggedSimple.glb", "animation0"),
    ] {
        let doc = ossa_io::load_document(&data(file)).unwrap_or_else(|e| panic!("{e}"));
        let index =
            ossa_model::animation::imported::find_animation(&doc.animations, anim).unwrap_or(0);
        let clip = clip_from_imported(&doc.skeleton, &doc.animations[index]);
        for binary in [true, false] {
            let bytes = export(&doc, Some(&clip), ExportOptions { scale: 1.0, binary })
                .unwrap_or_else(|e| panic!("{file}: {e}"));
            let name = format!(
                "{}.{}",
                file.replace('/', "_"),
                if binary { "glb" } else { "gltf" }
            );
            assert_valid(&bytes, &name);
            let back = reimport(&bytes, &name);
            assert_eq!(back.animations.len(), 1, "{file}");
            let back_clip = clip_from_imported(&back.skeleton, &back.animations[0]);
            // q(t) by coordinate name (the re-imported rig has one more node, the mesh's).
            let (la, lb) = (doc.skeleton.layout(), back.skeleton.layout());
            for s in 0..=60 {
                let t = clip.duration * s as f64 / 60.0;
                let qa = clip.sample(&doc.skeleton.rest_pose(), t);
                let qb = back_clip.sample(&back.skeleton.rest_pose(), t);
                for bone in 0..doc.skeleton.len() {
                    let name = &doc.skeleton.bones()[bone].name;
                    let ob = back
                        .skeleton
                        .bone_index(name)
                        .unwrap_or_else(|| panic!("{name} lost"));
                    let (ra, rb) = (la.bone_dofs(bone), lb.bone_dofs(ob));
                    assert_eq!(ra.len(), rb.len(), "{file}: {name} changed joint");
                    let (ca, cb) = (&qa[ra.clone()], &qb[rb]);
                    // Quaternions may come back with the other sign.
                    let sign = if ra.len() >= 4
                        && ca[ra.len() - 4..]
                            .iter()
                            .zip(&cb[ra.len() - 4..])
                            .map(|(x, y)| x * y)
                            .sum::<f64>()
                            < 0.0
                    {
                        -1.0
                    } else {
                        1.0
                    };
                    for (k, (x, y)) in ca.iter().zip(cb).enumerate() {
                        let y = if k + 4 >= ra.len() && ra.len() >= 4 {
                            y * sign
                        } else {
                            *y
                        };
                        let tol = 1e-5 * x.abs().max(1.0);
                        assert!(
                            (x - y).abs() <= tol,
                            "{file} {} at {t}: {x} vs {y}",
                            la.dofs()[ra.start + k].name
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn bvh_exports_and_reimports_the_same_motion() {
    let doc =
        ossa_io::load_document(&data("bvh/test_simple.bvh")).unwrap_or_else(|e| panic!("{e}"));
    let clip = doc.clip.clone().unwrap_or_else(|| panic!("a clip"));
    let bytes =
        export(&doc, Some(&clip), ExportOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_valid(&bytes, "test_simple.glb");
    let back = reimport(&bytes, "test_simple.glb");
    let back_clip = clip_from_imported(&back.skeleton, &back.animations[0]);
    let frames: Vec<f64> = (0..2).map(|f| clip.time_of_frame(f)).collect();
    assert_same_motion(&doc, &clip, &back, &back_clip, &frames, 1e-5);
}

#[test]
fn keyed_builtin_rigs_export_valid_files_with_the_same_motion() {
    // Humanoid: Euler balls, hinges, free root (all baked); tentacle: squad tracks (baked) and a
    // slerp track (exact); arm: a slider.
    for (rig, interpolation) in [
        ("humanoid", None),
        (
            "tentacle",
            Some(ossa_model::animation::Interpolation::Linear),
        ),
        ("tentacle", None),
        ("arm", None),
    ] {
        let mut doc =
            ossa_io::load_document(&format!("builtin:{rig}")).unwrap_or_else(|e| panic!("{e}"));
        let mut clip = Clip::new("keyed", &doc.skeleton);
        let all: Vec<usize> = (0..doc.pose.len()).collect();
        for k in 0..4 {
            let mut pose = doc.skeleton.rest_pose();
            for (d, info) in doc.skeleton.layout().dofs().iter().enumerate() {
                let wave = (0.7 * k as f64 + d as f64).sin() * 0.4;
                match info.kind {
                    ossa_model::joint::DofKind::QuaternionComponent => {}
                    _ => {
                        pose[d] += wave
                            * if info.kind == ossa_model::joint::DofKind::Translation {
                                0.1
                            } else {
                                1.0
                            }
                    }
                }
            }
            for b in 0..doc.skeleton.len() {
                if let Some(t) = clip.track_of_bone(b) {
                    let first = clip.tracks()[t].first_dof;
                    let q = DQuat::from_rotation_z(0.3 * (k as f64 + b as f64).sin())
                        * DQuat::from_rotation_x(0.2 * k as f64);
                    pose[first..first + 4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
                }
            }
            ossa_model::dofs::enforce_limits(
                doc.skeleton.layout(),
                doc.skeleton.bones(),
                &mut pose,
            );
            clip.key_pose(&doc.skeleton, &pose, k as f64 * 0.5, &all, KeyMode::Nearest);
        }
        if let Some(i) = interpolation {
            let keys: Vec<_> = (0..clip.tracks().len())
                .flat_map(|t| {
                    (0..4).map(move |index| ossa_model::animation::KeyRef {
                        channel: ossa_model::animation::Channel::Rotation(t),
                        index,
                    })
                })
                .collect();
            clip.set_interpolation(&keys, i);
        }
        doc.clip = Some(clip.clone());
        let bytes = export(&doc, Some(&clip), ExportOptions::default())
            .unwrap_or_else(|e| panic!("{rig}: {e}"));
        assert_valid(&bytes, &format!("{rig}.glb"));
        let back = reimport(&bytes, rig);
        let back_clip = clip_from_imported(&back.skeleton, &back.animations[0]);
        let frames: Vec<f64> = (0..=45).map(|f| clip.time_of_frame(f)).collect();
        assert_same_motion(&doc, &clip, &back, &back_clip, &frames, 2e-5);
    }
}

#[test]
fn convert_writes_glb_and_projects() {
    let dir = out_dir();
    let run = |args: &[&str]| {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let mut out = Vec::new();
        ossa_cli::run(&args, &mut std::io::empty(), &mut out)
            .map(|()| String::from_utf8_lossy(&out).into_owned())
    };
    let glb = dir.join("simple_m.glb");
    let text = run(&[
        "convert",
        &data("bvh/test_simple.bvh"),
        &glb.display().to_string(),
        "--scale",
        "0.01",
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("wrote"), "{text}");
    let bytes = std::fs::read(&glb).unwrap_or_else(|e| panic!("{e}"));
    assert_valid(&bytes, "simple_m_check.glb");
    let back = reimport(&bytes, "simple_m.glb");
    let end = back
        .skeleton
        .bone_index("End")
        .expect("the exported chain has End");
    assert!(
        (back.skeleton.bones()[end].offset.z - 0.15).abs() < 1e-6,
        "scaled to meters"
    );
    // glTF → project with the Walk clip, then project → glTF.
    let project = dir.join("fox.ossa");
    run(&[
        "convert",
        &data("gltf/Fox.glb"),
        &project.display().to_string(),
        "--anim",
        "Walk",
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    let doc =
        ossa_io::load_document(&project.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(doc.clip.as_ref().map(|c| c.name.as_str()), Some("Walk"));
    let err = run(&["convert", &data("gltf/Fox.glb"), "x.glb", "--anim", "Dance"])
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("Dance") && err.contains("Walk"), "{err}");
    let err = run(&["convert", &data("gltf/Fox.glb"), "x.fbx"])
        .err()
        .map(|e| (e.exit_code(), e.to_string()));
    assert!(err.is_some_and(|(code, m)| code == 2 && m.contains(".fbx")));
}
