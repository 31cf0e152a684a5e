//! Issue 15, real-file fidelity: every mesh vertex ossa skins agrees with three.js (r187:
//! GLTFLoader, AnimationMixer, SkinnedMesh) to 1e-4 of the model's size, for every animation
//! of every glTF file in ../shared/data (files added later too), at every keyframe time,
//! halfway between keyframes and at every frame of a 30 fps playback. A rig built here stands
//! in for Warrior and BrainStem (not in ../shared/data): non-uniform animated scale down a
//! chain under a scaled, rotated armature node, joint and mesh nodes that share names, a rigid
//! mesh on a joint, and LINEAR, STEP and CUBICSPLINE channels.
//!
//! three.js runs in Node (`tests/support/three_skin.mjs`; `npm install -g three@0.187.0`). The
//! comparison skips without it, unless `OSSA_REQUIRE_THREE=1` (CI sets it).
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use ossa_test_support::gltf as gltf_common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::Vec3;
use gltf_common::{Builder, data};
use ossa_model::document::Document;
use ossa_model::skinning::SkinningMethod;
use serde_json::{Value, json};

/// Largest vertex distance from three.js allowed, as a fraction of the model's size.
const TOLERANCE: f64 = 1e-4;

/// A path in this test process's output folder.
fn out_file(name: &str) -> PathBuf {
    gltf_common::validator::out_dir().join(name)
}

/// (animation, time) at every keyframe time of each animation, halfway between keyframes and
/// at every frame of a 30 fps playback; the rest pose (no animation) for a file without any.
fn key_times(doc: &Document) -> Vec<(Option<usize>, f64)> {
    let mut samples = Vec::new();
    if doc.animations.is_empty() {
        samples.push((None, 0.0));
    }
    for (a, animation) in doc.animations.iter().enumerate() {
        let mut times: Vec<f64> = animation
            .channels
            .iter()
            .flat_map(|c| c.times().iter().map(|&t| f64::from(t)))
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        let halfway: Vec<f64> = times.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        let frames = (animation.duration() * 30.0).floor() as usize;
        let playback = (0..=frames).map(|k| k as f64 / 30.0);
        samples.extend(
            times
                .iter()
                .chain(&halfway)
                .copied()
                .chain(playback)
                .map(|t| (Some(a), t)),
        );
    }
    samples
}

/// World positions of every mesh primitive ossa skins (LBS) at `time` of `animation` (the
/// rest pose for none), keyed by (glTF node, primitive).
fn ossa_positions(
    doc: &Document,
    animation: Option<usize>,
    time: f64,
) -> BTreeMap<(u64, u64), Vec<Vec3>> {
    let mut q = doc.pose.clone();
    let mut posed = doc.clone();
    if let Some(clip) = animation.map(|a| &doc.animations[a]) {
        clip.sample_into(&doc.skeleton, time, &mut q);
        if let Some(scales) = clip.sample_scales(&doc.skeleton, time) {
            posed.skeleton = doc.skeleton.with_scales(&scales).unwrap();
        }
    }
    let skinned = ossa_cli::skin::skin_all(&posed, &q, SkinningMethod::Lbs).unwrap();
    doc.meshes
        .iter()
        .zip(skinned)
        .map(|(mesh, s)| {
            let node = doc.source_nodes[mesh.node] as u64;
            ((node, mesh.primitive as u64), s.positions)
        })
        .collect()
}

/// The diagonal of the box around every position three.js gives.
fn size_of(samples: &[Value]) -> f64 {
    let (mut low, mut high) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for mesh in samples.iter().flat_map(|s| s["meshes"].as_array().unwrap()) {
        let p = mesh["positions"].as_array().unwrap();
        for (i, x) in p.iter().enumerate() {
            let x = x.as_f64().unwrap();
            low[i % 3] = low[i % 3].min(x);
            high[i % 3] = high[i % 3].max(x);
        }
    }
    (0..3)
        .map(|k| (high[k] - low[k]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// What the comparison of one file found.
struct Agreement {
    /// Samples (animation, time) compared.
    samples: usize,
    /// Vertex positions compared.
    vertices: usize,
    /// Largest distance from three.js over the model's size.
    worst: f64,
    /// Where the largest distance is.
    worst_at: String,
}

/// Skins `file` with ossa and three.js at every key time; `None` when three.js cannot run.
fn compare_with_three(file: &Path) -> Option<Agreement> {
    let doc = ossa_cli::load(file.to_str().unwrap()).unwrap();
    let samples = key_times(&doc);
    let list = out_file(&format!("{}.samples.json", file.file_name()?.to_str()?));
    std::fs::write(&list, json!(samples).to_string()).unwrap();
    let args = [file.as_os_str(), list.as_os_str()];
    let three = gltf_common::node::run_script("three_skin.mjs", &args, "OSSA_REQUIRE_THREE")?;
    let three = three["samples"].as_array().unwrap();
    assert_eq!(three.len(), samples.len());
    let size = size_of(three);
    let mut found = Agreement {
        samples: samples.len(),
        vertices: 0,
        worst: 0.0,
        worst_at: String::new(),
    };
    for (&(animation, time), sample) in samples.iter().zip(three) {
        let ours = ossa_positions(&doc, animation, time);
        let theirs = sample["meshes"].as_array().unwrap();
        assert_eq!(ours.len(), theirs.len(), "mesh primitives");
        for mesh in theirs {
            let key = (
                mesh["node"].as_u64().unwrap(),
                mesh["primitive"].as_u64().unwrap(),
            );
            let positions = &ours[&key];
            let p = mesh["positions"].as_array().unwrap();
            assert_eq!(p.len(), 3 * positions.len(), "vertices of {key:?}");
            for (v, ours) in positions.iter().enumerate() {
                let d = (0..3)
                    .map(|k| (f64::from(ours[k]) - p[3 * v + k].as_f64().unwrap()).powi(2))
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    d.is_finite(),
                    "vertex {v} of {key:?} at {time} s: {ours} vs three.js"
                );
                if d / size > found.worst {
                    found.worst = d / size;
                    let name = animation.map_or("rest pose", |a| doc.animations[a].name.as_str());
                    found.worst_at = format!("'{name}' at {time} s, node {} vertex {v}", key.0);
                }
            }
            found.vertices += positions.len();
        }
    }
    Some(found)
}

/// Asserts ossa and three.js agree on `file` and prints how closely.
fn assert_agrees(file: &Path) {
    let Some(found) = compare_with_three(file) else {
        return;
    };
    println!(
        "{}: {} samples, {} vertex positions, worst {:.2e} of the size ({})",
        file.display(),
        found.samples,
        found.vertices,
        found.worst,
        found.worst_at
    );
    assert!(
        found.worst < TOLERANCE,
        "{}: {:.3e} of the model's size from three.js at {}",
        file.display(),
        found.worst,
        found.worst_at
    );
}

/// Every glTF file in ../shared/data/gltf, by name.
fn shared_gltf_files() -> Vec<PathBuf> {
    let folder = Path::new(&data("")).to_path_buf();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "glb" || e == "gltf"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shared_gltf_agrees_with_three_js_in_every_animation_at_every_key_time() {
    let files = shared_gltf_files();
    let names: Vec<&str> = files
        .iter()
        .filter_map(|f| f.file_name()?.to_str())
        .collect();
    for known in ["Fox.glb", "RiggedSimple.glb", "SimpleSkin.gltf"] {
        assert!(names.contains(&known), "{known} missing from {names:?}");
    }
    // A file added to ../shared/data later (Warrior, BrainStem) is checked the same way.
    for file in &files {
        assert_agrees(file);
    }
}

#[test]
fn simple_skin_with_a_breathing_scale_agrees_with_three_js_at_every_key_time() {
    let file = out_file("SimpleSkinBreathe.gltf");
    std::fs::write(&file, gltf_common::scaled_simple_skin().to_string()).unwrap();
    assert_agrees(&file);
}

#[test]
fn a_rig_with_animated_non_uniform_scale_agrees_with_three_js_in_every_interpolation() {
    let file = out_file("stretchy.glb");
    std::fs::write(&file, stretchy_rig().glb()).unwrap();
    let doc = ossa_cli::load(file.to_str().unwrap()).unwrap();
    // Skin joints keep their node names; the mesh nodes that share them get a suffix.
    for (node, name) in [(4, "collar"), (5, "hood")] {
        let bone = doc.source_nodes.iter().position(|&n| n == node).unwrap();
        assert_eq!(doc.skeleton.bones()[bone].name, name);
    }
    // One warning per animation about its scale, naming the nodes it scales.
    let scale: Vec<&String> = doc
        .warnings
        .iter()
        .filter(|w| w.contains("animated scale"))
        .collect();
    assert_eq!(scale.len(), 3, "{scale:?}");
    assert!(
        scale[0]
            .starts_with("animation 0 ('jump_lick'): animated scale of 4 nodes (3, 4, 6, 7) plays"),
        "{}",
        scale[0]
    );
    assert!(
        scale[1].starts_with("animation 1 ('steps'): animated scale of node 4 plays"),
        "{}",
        scale[1]
    );
    assert_agrees(&file);
    // Without animations the rest pose is compared.
    let mut still = stretchy_rig();
    still.json["animations"] = json!([]);
    let file = out_file("still.glb");
    std::fs::write(&file, still.glb()).unwrap();
    assert_agrees(&file);
}

/// A unit quaternion (x, y, z, w) of `degrees` about `axis`.
fn quat(axis: [f32; 3], degrees: f32) -> [f32; 4] {
    let q = glam::Quat::from_axis_angle(Vec3::from(axis).normalize(), degrees.to_radians());
    q.to_array()
}

/// One channel of a test animation: the node, its path, key times and values (x, y, z or
/// x, y, z, w per key; three per key for CUBICSPLINE).
type Keys<'a> = (usize, &'a str, &'a [f32], &'a [f32]);

/// An animation named `name` whose samplers all use `interpolation`, one per channel.
fn animation(b: &mut Builder, name: &str, interpolation: &str, channels: &[Keys]) -> Value {
    let mut samplers = Vec::new();
    let mut targets = Vec::new();
    for &(node, path, times, values) in channels {
        let ty = if path == "rotation" { "VEC4" } else { "VEC3" };
        let input = b.floats(times, "SCALAR");
        b.json["accessors"][input]["min"] = json!([times[0]]);
        b.json["accessors"][input]["max"] = json!([times[times.len() - 1]]);
        let output = b.floats(values, ty);
        samplers.push(json!({"input": input, "output": output, "interpolation": interpolation}));
        targets.push(json!({"sampler": targets.len(), "target": {"node": node, "path": path}}));
    }
    json!({"name": name, "samplers": samplers, "channels": targets})
}

/// Skin weights of a tube vertex at height `y` (x > 0 side also follows the arm): up to four
/// joints, summing to 1 (on the arm side the arm takes the hood's place).
fn weights(y: f32, x: f32) -> ([u16; 4], [f32; 4]) {
    let hat = |centre: f32| (1.0 - (y - centre).abs()).max(0.0);
    let arm = if x > 0.0 && (2.0..=3.0).contains(&y) {
        0.5
    } else {
        0.0
    };
    let raw = [hat(0.5).max(0.05), hat(1.5), hat(2.5), hat(3.5) + arm];
    let total: f32 = raw.iter().sum();
    let joints = if arm > 0.0 {
        [0, 1, 2, 4]
    } else {
        [0, 1, 2, 3]
    };
    (joints, raw.map(|r| r / total))
}

/// The Warrior/BrainStem stand-in: a skinned tube on five joints (hips, spine, collar, hood,
/// arm) under a scaled, rotated "rig" node, a skinned mesh node named "collar" with a transform
/// of its own (which glTF says to ignore), a rigid mesh node "hood" on the hood joint, and three
/// animations: LINEAR "jump_lick", STEP "steps" and CUBICSPLINE "smooth", each with animated
/// non-uniform scale.
fn stretchy_rig() -> Builder {
    let mut b = Builder::new();
    let (mut positions, mut joints, mut weight) = (Vec::new(), Vec::new(), Vec::new());
    let mut indices: Vec<u16> = Vec::new();
    let (rings, around) = (9u16, 8u16);
    for ring in 0..rings {
        let y = f32::from(ring) * 0.5;
        for k in 0..around {
            let angle = f32::from(k) * std::f32::consts::TAU / f32::from(around);
            let (x, z) = (0.3 * angle.cos(), 0.3 * angle.sin());
            positions.extend([x, y, z]);
            let (j, w) = weights(y, x);
            joints.extend(j);
            weight.extend(w);
            if ring + 1 < rings {
                let (a, c) = (ring * around + k, ring * around + (k + 1) % around);
                indices.extend([a, c, a + around, c, c + around, a + around]);
            }
        }
    }
    let position = b.floats(&positions, "VEC3");
    let joint = b.u16s(&joints, "VEC4", false);
    let weight = b.floats(&weight, "VEC4");
    let index = b.u16s(&indices, "SCALAR", false);
    b.mesh(json!({"name": "tube", "primitives": [{"attributes": {"POSITION": position, "JOINTS_0": joint, "WEIGHTS_0": weight}, "indices": index}]}));
    let cap = b.floats(&[-0.2, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.4, 0.1], "VEC3");
    b.mesh(json!({"name": "cap", "primitives": [{"attributes": {"POSITION": cap}}]}));
    let joint_y = [0.0f32, 1.0, 2.0, 3.0, 2.5];
    let ibm: Vec<f32> = joint_y
        .iter()
        .enumerate()
        .flat_map(|(j, &y)| {
            let x = if j == 4 { -0.5 } else { 0.0 };
            [
                1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, x, -y, 0.0, 1.0,
            ]
        })
        .collect();
    let ibm = b.floats(&ibm, "MAT4");
    let body = b.node(json!({"name": "collar", "mesh": 0, "skin": 0, "translation": [10.0, 0.0, 0.0], "rotation": quat([0.0, 1.0, 0.0], 30.0)}));
    let rig = b.node(json!({"name": "rig", "children": [2], "scale": [0.5, 0.5, 0.5], "rotation": quat([0.0, 0.0, 1.0], 30.0), "translation": [0.0, 1.0, 0.0]}));
    b.node(json!({"name": "hips", "children": [3]}));
    b.node(json!({"name": "spine", "translation": [0.0, 1.0, 0.0], "children": [4]}));
    b.node(json!({"name": "collar", "translation": [0.0, 1.0, 0.0], "children": [5, 6]}));
    b.node(json!({"name": "hood", "translation": [0.0, 1.0, 0.0], "children": [7]}));
    b.node(json!({"name": "arm", "translation": [0.5, 0.5, 0.0], "rotation": quat([0.0, 0.0, 1.0], -90.0)}));
    b.node(json!({"name": "hood", "mesh": 1, "translation": [0.0, 0.3, 0.0], "scale": [1.0, 2.0, 1.0]}));
    b.root(body);
    b.root(rig);
    b.skin(json!({"joints": [2, 3, 4, 5, 6], "skeleton": 2, "inverseBindMatrices": ibm}));
    let linear = jump_lick(&mut b);
    b.animation(linear);
    let step = steps(&mut b);
    b.animation(step);
    let cubic = smooth(&mut b);
    b.animation(cubic);
    b
}

/// LINEAR channels with keys at different times: hips translation, spine rotation and
/// non-uniform scale, collar scale, a 170° hood turn, a shrinking arm and the rigid cap's scale.
#[rustfmt::skip]
fn jump_lick(b: &mut Builder) -> Value {
    let (x, z) = ([1.0, 0.3, 0.0], [0.0, 0.0, 1.0]);
    let spin = [quat(x, 0.0), quat(x, 40.0), quat(x, -20.0)].concat();
    let turn = [quat(z, 0.0), quat(z, 170.0)].concat();
    animation(b, "jump_lick", "LINEAR", &[
        (2, "translation", &[0.0, 0.37, 0.8, 1.2],
         &[0.0, 0.0, 0.0, 0.0, 0.6, 0.2, 0.1, 0.3, 0.0, 0.0, 0.0, 0.0]),
        (3, "rotation", &[0.0, 0.5, 1.2], &spin),
        (3, "scale", &[0.1, 0.6, 1.0], &[1.0, 1.0, 1.0, 1.3, 0.7, 1.1, 0.8, 1.2, 1.0]),
        (4, "scale", &[0.0, 0.37, 1.2], &[1.0, 1.0, 1.0, 2.0, 0.5, 1.5, 1.0, 1.0, 1.0]),
        (5, "rotation", &[0.0, 1.2], &turn),
        (6, "scale", &[0.0, 0.6, 1.2], &[1.0, 1.0, 1.0, 0.2, 0.2, 0.2, 1.0, 1.0, 1.0]),
        (7, "scale", &[0.2, 0.9], &[1.0, 2.0, 1.0, 3.0, 0.5, 1.0]),
    ])
}

/// STEP channels: the value of the last key until the next.
#[rustfmt::skip]
fn steps(b: &mut Builder) -> Value {
    let t = [0.0, 0.25, 0.5, 0.75];
    let y = [0.0, 1.0, 0.0];
    let turn = [quat(y, 0.0), quat(y, 60.0), quat(y, 120.0), quat(y, 30.0)].concat();
    animation(b, "steps", "STEP", &[
        (2, "translation", &t, &[0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0, 0.4, 0.0, 0.0, 0.0, 0.3]),
        (3, "rotation", &t, &turn),
        (4, "scale", &t, &[1.0, 1.0, 1.0, 1.5, 1.0, 0.7, 0.6, 1.4, 1.0, 1.0, 2.0, 1.0]),
    ])
}

/// CUBICSPLINE channels with non-zero tangents (in-tangent, value, out-tangent per key).
#[rustfmt::skip]
fn smooth(b: &mut Builder) -> Value {
    let t = [0.0, 0.4, 1.0];
    let x = [1.0, 0.0, 0.0];
    let translation = [
        0.0, 0.0, 0.0,  0.0, 0.0, 0.0,  0.5, 0.2, 0.0,
        -0.3, 0.1, 0.0,  0.2, 0.5, 0.1,  0.4, -0.2, 0.0,
        0.0, 0.3, 0.0,  0.0, 0.0, 0.0,  0.0, 0.0, 0.0,
    ];
    let (q0, q1, q2) = (quat(x, 0.0), quat(x, 50.0), quat(x, -30.0));
    let tangent = [0.3, 0.1, 0.0, 0.0];
    let rotation =
        [[0.0; 4], q0, tangent, tangent, q1, [-0.2, 0.0, 0.1, 0.0], tangent, q2, [0.0; 4]].concat();
    let scale = [
        0.0, 0.0, 0.0,  1.0, 1.0, 1.0,  1.0, -0.5, 0.5,
        0.5, 0.5, -1.0,  1.6, 0.6, 1.2,  -0.8, 0.3, 0.0,
        0.0, 0.0, 0.0,  0.9, 1.1, 1.0,  0.0, 0.0, 0.0,
    ];
    animation(b, "smooth", "CUBICSPLINE", &[
        (2, "translation", &t, &translation),
        (3, "rotation", &t, &rotation),
        (4, "scale", &t, &scale),
    ])
}
