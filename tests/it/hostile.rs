//! Hostile input (issue 15): every reproducer found by fuzzing and by hand is refused cleanly —
//! an error message, exit status 2 from the CLI — never a panic, an abort, a hang or an
//! allocation without bound. Inputs that would abort (stack overflow, huge allocations) run in
//! a child `ossa` process so that the failure is a status, not a dead test harness.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::cli_support;
use cli_support::ossa;
use std::time::{Duration, Instant};

use ossa_io as io;
use serde_json::{Value, json};

use ossa_test_support::alloc::largest_allocation;
use ossa_test_support::temp_dir;

/// A minimal glTF JSON: one node, `buffers`, one buffer view over all of buffer 0 and the
/// given `accessors`, used by a mesh on the node as POSITION.
fn gltf_with(buffers: Value, accessor: Value) -> Vec<u8> {
    json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "root", "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": buffers,
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [accessor],
    })
    .to_string()
    .into_bytes()
}

/// A data URI of `n` zero bytes.
fn zeros_uri(n: usize) -> String {
    format!(
        "data:application/octet-stream;base64,{}",
        "A".repeat(n / 3 * 4)
    )
}

fn import_err(bytes: &[u8]) -> String {
    match io::gltf::import(bytes, None, "hostile.gltf", "hostile") {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn item1_accessor_offsets_and_strides_near_u64_max_are_refused() {
    let buffers = json!([{"byteLength": 36, "uri": zeros_uri(36)}]);
    let position = |extra: Value| {
        let mut a = json!({"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"});
        a.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        gltf_with(buffers.clone(), a)
    };
    for offset in [u64::MAX, u64::MAX - 11, 1 << 63, u64::MAX / 12 * 12] {
        let err = import_err(&position(json!({"byteOffset": offset})));
        assert!(err.contains("accessor 0"), "{err}");
    }
    // A count whose byte size wraps.
    let err = import_err(&position(json!({"count": u64::MAX / 6})));
    assert!(err.contains("accessor 0"), "{err}");
    // Buffer views at the edge of u64, and a stride near usize::MAX.
    for view in [
        json!({"buffer": 0, "byteOffset": u64::MAX, "byteLength": 36}),
        json!({"buffer": 0, "byteOffset": 1, "byteLength": u64::MAX}),
        json!({"buffer": 0, "byteLength": 36, "byteStride": 252}),
    ] {
        let mut root: Value = serde_json::from_slice(&position(json!({}))).unwrap();
        root["bufferViews"] = json!([view]);
        let err = import_err(root.to_string().as_bytes());
        assert!(
            err.contains("bufferView 0") || err.contains("accessor 0"),
            "{err}"
        );
    }
    // Sparse offsets near u64::MAX.
    for (index_offset, value_offset) in [(u64::MAX, 0), (0, u64::MAX), (u64::MAX - 3, 0)] {
        let sparse = json!({"count": 1,
            "indices": {"bufferView": 0, "byteOffset": index_offset, "componentType": 5125},
            "values": {"bufferView": 0, "byteOffset": value_offset}});
        let err = import_err(&position(json!({"sparse": sparse})));
        assert!(err.contains("sparse"), "{err}");
    }
}

#[test]
fn item1_zero_filled_accessors_cannot_ask_for_gigabytes() {
    // No buffer view: zeros. 2^28 / 3 VEC3 elements were 2 GiB of f64 and more for the mesh.
    let buffers = json!([{"byteLength": 36, "uri": zeros_uri(36)}]);
    let a = json!({"componentType": 5126, "count": (1u64 << 28) / 3, "type": "VEC3"});
    let (largest, err) = largest_allocation(|| import_err(&gltf_with(buffers, a)));
    assert!(largest < 1 << 20, "{largest} bytes allocated at once");
    assert!(
        err.contains("accessor 0") && err.contains("too large"),
        "{err}"
    );
}

#[test]
fn item3_huge_max_iterations_neither_panics_nor_reserves_gigabytes() {
    for n in ["1000000000", "9223372036854775807", "18446744073709551615"] {
        let started = Instant::now();
        let (code, stdout, stderr) = ossa(&[
            "ik",
            "builtin:arm",
            "--target",
            "tool=0.3,0.2,0.1",
            "--max-iterations",
            n,
            "--json",
        ]);
        assert_eq!(code, 0, "--max-iterations {n}: {stderr}");
        let v: Value = serde_json::from_str(&stdout).unwrap();
        assert!(v.is_object(), "{stdout}");
        assert!(started.elapsed() < Duration::from_secs(20), "{n}");
    }
    let mut solver = ossa_model::ik::IkSolver::default();
    let rig = ossa_model::rigs::arm();
    let mut q = rig.rest_pose();
    let hand = rig.bone_index("tool").unwrap();
    let settings = ossa_model::ik::IkSettings {
        max_iterations: usize::MAX,
        restarts: 2,
        ..Default::default()
    };
    let effectors = [ossa_model::ik::Effector::new(
        hand,
        glam::Vec3::new(0.3, 0.2, 0.1),
    )];
    let report = solver
        .solve(
            &rig,
            glam::Affine3A::IDENTITY,
            &mut q,
            &effectors,
            &[],
            &settings,
        )
        .unwrap();
    assert!(report.residual_history.capacity() < 1 << 20);
}

#[test]
fn item8_bvh_of_a_bone_scaled_by_zero_or_minus_one_is_bad_input() {
    let dir = temp_dir("scaled");
    for (k, scale) in [[0.0, 0.0, 0.0], [-1.0, -1.0, -1.0], [1.0, 0.0, 1.0]]
        .iter()
        .enumerate()
    {
        let gltf = json!({
            "asset": {"version": "2.0"},
            "scenes": [{"nodes": [0]}],
            "nodes": [{"name": "root", "children": [1]}, {"name": "b", "scale": scale, "translation": [0, 1, 0]}],
        });
        let input = dir.join(format!("scaled{k}.gltf"));
        std::fs::write(&input, gltf.to_string()).unwrap();
        let output = dir.join(format!("out{k}.bvh"));
        let (code, stdout, stderr) =
            ossa(&["convert", input.to_str().unwrap(), output.to_str().unwrap()]);
        assert_eq!(code, 2, "scale {scale:?}: {stderr}");
        assert!(
            stderr.contains("'b'") && stderr.contains("BVH has no scale"),
            "{stderr}"
        );
        assert!(stdout.is_empty() && !output.exists());
    }
}

/// A .gltf in `dir` with one buffer of `byte_length` bytes at `uri`.
fn gltf_with_buffer_uri(
    dir: &std::path::Path,
    uri: &str,
    byte_length: usize,
) -> std::path::PathBuf {
    let path = dir.join("model.gltf");
    let root = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "root"}],
        "buffers": [{"byteLength": byte_length, "uri": uri}],
    });
    std::fs::write(&path, root.to_string()).unwrap();
    path
}

#[test]
fn item9_buffer_uris_stay_inside_the_files_folder() {
    let dir = temp_dir("uris");
    let inner = dir.join("inner");
    std::fs::create_dir_all(inner.join("sub")).unwrap();
    std::fs::write(dir.join("outside.bin"), [0u8; 16]).unwrap();
    std::fs::write(inner.join("sub/ok.bin"), [0u8; 16]).unwrap();
    std::fs::write(inner.join("ok.bin"), [0u8; 64]).unwrap();
    let refused = [
        "/etc/passwd",
        "../../../../dev/zero",
        "../outside.bin",
        "sub/../../outside.bin",
        "file:///etc/passwd",
        "FILE:///etc/passwd",
        "http://example.com/a.bin",
        "%2Fetc%2Fpasswd",
        "sub/%2E%2E/%2E%2E/outside.bin",
        "\\etc\\passwd",
        "C:/Windows/win.ini",
        "sub", // a directory
    ];
    for uri in refused {
        let path = gltf_with_buffer_uri(&inner, uri, 16);
        let err = io::gltf::load(&path)
            .err()
            .unwrap_or_else(|| panic!("{uri} accepted"));
        assert!(err.message.contains("buffer 0"), "{uri}: {err}");
    }
    for uri in [
        "ok.bin",
        "./ok.bin",
        "sub/ok.bin",
        "sub/../ok.bin",
        "sub%2Fok.bin",
    ] {
        let path = gltf_with_buffer_uri(&inner, uri, 16);
        assert!(io::gltf::load(&path).is_ok(), "{uri} refused");
    }
    // Only byteLength bytes are read, and a file shorter than that is truncated.
    let path = gltf_with_buffer_uri(&inner, "ok.bin", 65);
    let err = io::gltf::load(&path).err().unwrap().message;
    assert!(err.contains("truncated"), "{err}");
    #[cfg(unix)]
    {
        // A device (endless, not a regular file) is refused before anything is read.
        let dev = inner.join("zero.bin");
        let _ = std::os::unix::fs::symlink("/dev/zero", &dev);
        let path = gltf_with_buffer_uri(&inner, "zero.bin", 16);
        let err = io::gltf::load(&path).err().unwrap().message;
        assert!(err.contains("not a regular file"), "{err}");
    }
}

/// A BVH joint block header (`ROOT`/`JOINT` name, OFFSET, three rotation channels).
fn bvh_joint(out: &mut String, kind: &str, name: &str) {
    out.push_str(kind);
    out.push(' ');
    out.push_str(name);
    out.push_str("\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n");
}

/// A chain of `depth` joints, each nested in the previous one, and no frames.
fn nested_bvh(depth: usize) -> String {
    let mut text = String::from("HIERARCHY\n");
    for i in 0..depth {
        bvh_joint(
            &mut text,
            if i == 0 { "ROOT" } else { "JOINT" },
            &format!("j{i}"),
        );
    }
    text.push_str("End Site\n{\nOFFSET 0 1 0\n}\n");
    text.push_str(&"}\n".repeat(depth));
    text.push_str("MOTION\nFrames: 1\nFrame Time: 0.033333\n");
    text.push_str(&"0 ".repeat(3 * depth));
    text.push('\n');
    text
}

#[test]
fn item2_deep_bvh_nesting_is_read_and_written_without_recursion() {
    let dir = temp_dir("deep");
    let deep = dir.join("deep.bvh");
    std::fs::write(&deep, nested_bvh(17_000)).unwrap();
    let (code, stdout, stderr) = ossa(&["inspect", deep.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.starts_with("deep: 17000 bones"), "{}", &stdout[..80]);
    // A 30,000-bone chain is written in size linear in the bones (indentation is capped).
    let chain = dir.join("chain.bvh");
    std::fs::write(&chain, nested_bvh(30_000)).unwrap();
    let out = dir.join("out.bvh");
    let (code, _, stderr) = ossa(&["convert", chain.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let size = std::fs::metadata(&out).unwrap().len();
    assert!(size < 30_000 * 250, "{size} bytes for 30,000 bones");
    let again = io::bvh::load(&out).unwrap();
    assert_eq!(again.skeleton.len(), 30_000);
    assert_eq!(again.skeleton.bones()[29_999].parent, Some(29_998));
}

#[test]
fn item6_every_loader_refuses_more_than_the_bone_limit() {
    let n = ossa_model::skeleton::MAX_BONES + 1;
    // BVH: n leaves under one root.
    let mut text = String::from("HIERARCHY\n");
    bvh_joint(&mut text, "ROOT", "root");
    for i in 1..n {
        bvh_joint(&mut text, "JOINT", &format!("j{i}"));
        text.push_str("}\n");
    }
    text.push_str("}\nMOTION\nFrames: 0\nFrame Time: 0.03\n");
    let err = io::bvh::parse(&text, "many.bvh", "many")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("more than 100000 joints"), "{err}");
    // glTF: n root nodes.
    let nodes: Vec<Value> = (0..n).map(|i| json!({"name": format!("n{i}")})).collect();
    let root = json!({"asset": {"version": "2.0"}, "nodes": nodes});
    let err = import_err(root.to_string().as_bytes());
    assert!(
        err.contains("100001 nodes") && err.contains("100000"),
        "{err}"
    );
    // Project: n bones.
    let bone = |i: usize| {
        json!({"name": format!("b{i}"), "parent": if i == 0 { Value::Null } else { json!(0) },
               "offset": [0, 1, 0], "joint": {"type": "fixed"}, "rest": []})
    };
    let bones: Vec<Value> = (0..n).map(bone).collect();
    let project = json!({"format": "ossa", "version": 1, "skeleton": {"bones": bones}});
    let err = io::project::parse(&project.to_string(), "many.ossa")
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("more than 100000 bones"), "{err}");
}

#[test]
fn item6_counts_in_headers_are_checked_against_the_data_before_allocating() {
    // A BVH that claims ten million frames but holds none: refused at its `Frames:` line (the
    // 10^6-frame limit is checked once, on loading), before any frame is allocated.
    let mut text = String::from("HIERARCHY\n");
    bvh_joint(&mut text, "ROOT", "root");
    text.push_str("}\nMOTION\nFrames: 10000000\nFrame Time: 0.03\n0 0 0\n");
    let (largest, result) = largest_allocation(|| io::bvh::parse(&text, "claims.bvh", "claims"));
    let err = result.err().unwrap().to_string();
    assert!(
        err.contains("line 8") && err.contains("more than the limit of 1000000"),
        "{err}"
    );
    assert!(largest < 1 << 20, "{largest} bytes allocated at once");
}

#[test]
fn item4_dls_with_200_targets_solves_the_small_system() {
    use glam::{Affine3A, Vec3};
    use ossa_model::ik::{Effector, IkSettings, IkSolver};
    let rig = ossa_model::rigs::humanoid();
    let mut known = rig.rest_pose();
    for (i, v) in known.iter_mut().enumerate().skip(6) {
        *v += 0.03 * ((i % 7) as f64 - 3.0);
    }
    // Some of these values are past their limits: the solve settles short, after many steps.
    let mut world = vec![Affine3A::IDENTITY; rig.len()];
    ossa_model::fk::forward(&rig, &known, Affine3A::IDENTITY, &mut world);
    let effectors: Vec<Effector> = (0..200)
        .map(|i| {
            let bone = 1 + i % (rig.len() - 1);
            let point = Vec3::new(0.005 * (i / 20) as f32, 0.002 * (i % 3) as f32, 0.0);
            Effector::new(bone, world[bone].transform_point3(point)).with_point(point)
        })
        .collect();
    let mut q = rig.rest_pose();
    let mut solver = IkSolver::default();
    let started = Instant::now();
    let report = solver
        .solve(
            &rig,
            Affine3A::IDENTITY,
            &mut q,
            &effectors,
            &[],
            &IkSettings::default(),
        )
        .unwrap();
    let elapsed = started.elapsed();
    eprintln!("200 targets: {elapsed:?}, {} iterations", report.iterations);
    let bound = if cfg!(debug_assertions) { 4.0 } else { 0.5 };
    assert!(
        elapsed.as_secs_f64() < bound,
        "200 targets took {elapsed:?}"
    );
    let history = &report.residual_history;
    assert!(history.last().unwrap() * 5.0 < history[0], "{history:?}");
}

/// Every number in `v`, recursively; panics on a `null` (a number JSON could not hold).
fn assert_no_null(v: &Value, context: &str) {
    match v {
        Value::Null => panic!("{context}: null in the output"),
        Value::Array(a) => a.iter().for_each(|x| assert_no_null(x, context)),
        Value::Object(o) => o.values().for_each(|x| assert_no_null(x, context)),
        _ => {}
    }
}

#[test]
fn item7_poses_whose_fk_is_not_finite_are_refused_naming_the_coordinate() {
    let dir = temp_dir("finite");
    for (pose, coordinate) in [
        (r#"{"dofs": {"hip.tx": 1e308}}"#, "hip.tx"),
        (r#"{"dofs": {"hip.ty": 1e39}}"#, "hip.ty"),
    ] {
        let path = dir.join("pose.json");
        std::fs::write(&path, pose).unwrap();
        for command in ["fk", "skin"] {
            let (code, stdout, stderr) = ossa(&[
                command,
                "builtin:humanoid",
                "--pose",
                path.to_str().unwrap(),
                "--json",
            ]);
            assert_eq!(code, 2, "{command} {pose}: {stdout}");
            assert_eq!(stderr.lines().count(), 1, "{stderr}");
            assert!(stderr.starts_with("ossa: builtin:humanoid: "), "{stderr}");
            assert!(stdout.is_empty());
            let err = cli_support::run(&[
                command,
                "builtin:humanoid",
                "--pose",
                path.to_str().unwrap(),
            ]);
            assert!(
                matches!(&err, Err(ossa_cli::CliError::Input {
                    error: ossa_cli::InputError::NotFiniteCoordinate { coordinate: c, .. }, ..
                }) if c == coordinate),
                "{err:?}"
            );
        }
    }
    // A BVH whose MOTION holds a value too large for the world transforms.
    let bvh = dir.join("huge.bvh");
    let mut text = String::from("HIERARCHY\n");
    bvh_joint(&mut text, "ROOT", "root");
    text.push_str("}\nMOTION\nFrames: 2\nFrame Time: 0.5\n0 0 0\n0 0 0\n");
    text = text.replace(
        "CHANNELS 3 Zrotation",
        "CHANNELS 6 Xposition Yposition Zposition Zrotation",
    );
    text = text.replace("0 0 0\n0 0 0\n", "0 0 0 0 0 0\n1e300 0 0 0 0 0\n");
    std::fs::write(&bvh, &text).unwrap();
    let (code, stdout, _) = ossa(&["fk", bvh.to_str().unwrap(), "--frame", "1", "--json"]);
    assert_eq!(code, 2, "{stdout}");
    let err = cli_support::run(&["fk", bvh.to_str().unwrap(), "--frame", "1"]);
    assert!(
        matches!(&err, Err(ossa_cli::CliError::Input {
            error: ossa_cli::InputError::NotFiniteCoordinate { coordinate, value, .. }, ..
        }) if coordinate == "root.tx" && *value == 1e300),
        "{err:?}"
    );
    // Frame 0 is fine, and its JSON holds numbers only.
    let (code, stdout, stderr) = ossa(&["fk", bvh.to_str().unwrap(), "--frame", "0", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert_no_null(&serde_json::from_str(&stdout).unwrap(), "fk --frame 0");
    // IK targets too large are out of range, not "not finite".
    let (code, _, stderr) = ossa(&[
        "ik",
        "builtin:humanoid",
        "--target",
        "hand_l=1e300,0,0",
        "--json",
    ]);
    assert_eq!(code, 2);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let err = cli_support::run(&["ik", "builtin:humanoid", "--target", "hand_l=1e300,0,0"]);
    assert!(
        matches!(&err, Err(ossa_cli::CliError::Input {
            error: ossa_cli::InputError::TargetOutOfRange { flag: "--target", value, .. }, ..
        }) if *value == 1e300),
        "{err:?}"
    );
    let (code, stdout, stderr) = ossa(&[
        "ik",
        "builtin:humanoid",
        "--target",
        "hand_l=1e15,0,0",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_no_null(&serde_json::from_str(&stdout).unwrap(), "ik far target");
}

/// The arm's project JSON with a clip keying its first hinge from 0 to `duration` s at
/// `frame_rate`.
fn arm_project_with_clip(frame_rate: f64, duration: f64) -> String {
    let doc = io::load_document("builtin:arm").unwrap();
    let mut project: Value = serde_json::from_str(&io::project::to_string(&doc)).unwrap();
    project["clip"] = json!({
        "name": "long", "frame_rate": frame_rate, "duration": duration,
        "curves": {"turret.angle": [{"time": 0.0, "value": 0.0}, {"time": duration, "value": 1.0}]},
    });
    project.to_string()
}

#[test]
fn item6_clips_spanning_more_frames_than_the_limit_are_refused_not_baked() {
    let dir = temp_dir("frames");
    // 10^18 frames, 3·10^10, 10^300 and 1.2·10^8: each was a hang, an abort or a panic.
    for (k, (frame_rate, duration)) in [(1e6, 1e12), (30.0, 1e9), (1e300, 1.0), (30.0, 4e6)]
        .into_iter()
        .enumerate()
    {
        let input = dir.join(format!("long{k}.ossa"));
        std::fs::write(&input, arm_project_with_clip(frame_rate, duration)).unwrap();
        for ext in ["bvh", "glb", "ossa"] {
            let output = dir.join(format!("out{k}.{ext}"));
            let started = Instant::now();
            let (code, _, stderr) =
                ossa(&["convert", input.to_str().unwrap(), output.to_str().unwrap()]);
            assert_eq!(
                code, 2,
                "{frame_rate} fps × {duration} s → .{ext}: {stderr}"
            );
            assert!(
                stderr.contains("clip") && stderr.contains("more than the limit of 1000000"),
                "{stderr}"
            );
            // Numbers stay short: "1.000e12 s at 1.000e6 fps", never 300 digits.
            assert!(stderr.len() < 200, "{stderr}");
            assert!(!output.exists());
            assert!(started.elapsed() < Duration::from_secs(20));
        }
    }
    // Just under the limit is a clip like any other.
    let input = dir.join("under.ossa");
    std::fs::write(&input, arm_project_with_clip(30.0, 33_000.0)).unwrap();
    let doc = io::load_document(input.to_str().unwrap()).unwrap();
    assert_eq!(doc.clip.unwrap().frame_count(), Ok(990_001));
}

#[test]
fn item6_clip_settings_past_the_frame_limit_are_refused_and_change_nothing() {
    use ossa_model::animation::{AnimationEdit, AnimationEditError, Clip, apply};
    let mut doc = io::load_document("builtin:arm").unwrap();
    doc.clip = Some(Clip::new("c", &doc.skeleton));
    let before = doc.clip.clone();
    let edit = AnimationEdit::SetSettings {
        frame_rate: 120.0,
        duration: 1e5,
        looping: false,
    };
    let err = apply(&mut doc, edit).unwrap_err();
    assert!(matches!(err, AnimationEditError::TooManyFrames(_)), "{err}");
    assert!(err.to_string().contains("1.200e7 frames"), "{err}");
    assert_eq!(doc.clip, before);
}
