//! Hostile input (issue 15): every reproducer found by fuzzing and by hand is refused cleanly —
//! an error message, exit status 2 from the CLI — never a panic, an abort, a hang or an
//! allocation without bound. Inputs that would abort (stack overflow, huge allocations) run in
//! a child `ossa` process so that the failure is a status, not a dead test harness.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use ossa::io;
use serde_json::{Value, json};

/// Runs `ossa ARGS`; (status, stdout, stderr). A signal (abort, stack overflow) is status -1.
fn ossa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .output()
        .expect("run ossa");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh directory for this test's files.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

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
    let err = import_err(&gltf_with(buffers, a));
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
    let mut solver = ossa::model::ik::IkSolver::default();
    let rig = ossa::model::rigs::arm();
    let mut q = rig.rest_pose();
    let hand = rig.bone_index("tool").unwrap();
    let settings = ossa::model::ik::IkSettings {
        max_iterations: usize::MAX,
        restarts: 2,
        ..Default::default()
    };
    let effectors = [ossa::model::ik::Effector::new(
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
fn gltf_with_buffer_uri(dir: &std::path::Path, uri: &str, byte_length: usize) -> PathBuf {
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
