//! `ossa skin`, and the glTF side of `ossa inspect` and `ossa fk --anim`, through the real
//! command line (library entry point and the built binary).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use ossa_test_support::gltf as gltf_common;

use std::process::Command;

use gltf_common::{Builder, data};
use serde_json::{Value, json};

fn run(args: &[&str]) -> Result<String, ossa_cli::CliError> {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out)?;
    Ok(String::from_utf8(out).expect("utf-8"))
}

fn run_json(args: &[&str]) -> Value {
    serde_json::from_str(&run(args).expect("command succeeds")).expect("one JSON document")
}

fn position(out: &Value, mesh: usize, vertex: usize) -> [f64; 3] {
    let p = &out["meshes"][mesh]["positions"][vertex];
    [0, 1, 2].map(|i| p[i].as_f64().expect("number"))
}

#[test]
fn fox_walk_vertex_zero_matches_three_js() {
    let fox = data("Fox.glb");
    let out = run_json(&["skin", &fox, "--anim", "Walk", "--time", "0.5", "--json"]);
    let meshes = out["meshes"].as_array().expect("meshes");
    assert_eq!(meshes.len(), 1);
    assert_eq!(meshes[0]["primitive"], 0);
    assert_eq!(
        meshes[0]["positions"].as_array().expect("positions").len(),
        1728
    );
    // three.js r187 (../shared/data/CREDITS.md).
    let expected = [0.81834, 37.43045, -17.79130];
    let got = position(&out, 0, 0);
    for k in 0..3 {
        assert!(
            (got[k] - expected[k]).abs() < 1e-4,
            "vertex 0: {got:?} vs {expected:?}"
        );
    }
    // The animation is picked by index too, and DQS stays close on this gently bending rig.
    let by_index = run_json(&["skin", &fox, "--anim", "1", "--time", "0.5", "--json"]);
    assert_eq!(by_index["meshes"], out["meshes"]);
    let dqs = run_json(&[
        "skin", &fox, "--anim", "Walk", "--time", "0.5", "--method", "dqs", "--json",
    ]);
    let d = position(&dqs, 0, 0);
    assert!(
        (0..3).map(|k| (d[k] - got[k]).powi(2)).sum::<f64>().sqrt() < 2.0,
        "{d:?}"
    );
    assert_eq!(dqs["method"], "dqs");
}

#[test]
fn inspect_lists_fox_meshes_and_animations() {
    let out = run_json(&["inspect", &data("Fox.glb"), "--json"]);
    assert_eq!(out["meshes"].as_array().expect("meshes").len(), 1);
    let mesh = &out["meshes"][0];
    assert_eq!(
        (
            mesh["vertices"].as_u64(),
            mesh["triangles"].as_u64(),
            mesh["skinned"].as_bool()
        ),
        (Some(1728), Some(576), Some(true))
    );
    let animations: Vec<(String, f64)> = out["animations"]
        .as_array()
        .expect("animations")
        .iter()
        .map(|a| {
            (
                a["name"].as_str().expect("name").to_string(),
                a["duration"].as_f64().expect("duration"),
            )
        })
        .collect();
    let names: Vec<&str> = animations.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    assert!((animations[1].1 - 0.7083).abs() < 1e-4);
    let table = run(&["inspect", &data("Fox.glb")]).expect("table");
    assert!(
        table.contains("1728 vertices, 576 triangles, skinned"),
        "{table}"
    );
}

#[test]
fn fk_samples_animations_and_lists_joints_by_name() {
    let fox = data("Fox.glb");
    let rest = run_json(&["fk", &fox, "--json"]);
    let walk = run_json(&["fk", &fox, "--anim", "Walk", "--time", "0.25", "--json"]);
    let head = |v: &Value| {
        v["bones"]
            .as_array()
            .expect("bones")
            .iter()
            .find(|b| b["name"] == "b_Head_05")
            .expect("head")["world"]
            .clone()
    };
    assert_ne!(head(&rest), head(&walk));
    // Past the end the last keyframe holds.
    assert_eq!(
        run_json(&["fk", &fox, "--anim", "Walk", "--time", "0.71", "--json"]),
        run_json(&["fk", &fox, "--anim", "Walk", "--time", "50", "--json"])
    );
    let err = run(&["fk", &fox, "--anim", "Dance"]).expect_err("unknown animation");
    assert!(
        matches!(&err, ossa_cli::CliError::Input { file, error: ossa_cli::InputError::NoAnimation { spec, available } }
            if *file == fox && spec == "Dance" && *available == ["Survey", "Walk", "Run"]),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
    let err = run(&["fk", "builtin:arm", "--anim", "0"]).expect_err("no animations");
    assert!(
        matches!(&err, ossa_cli::CliError::Input { error: ossa_cli::InputError::NoAnimation { available, .. }, .. } if available.is_empty()),
        "{err}"
    );
}

#[test]
fn obj_output_and_table() {
    let dir = std::env::temp_dir().join(format!("ossa-cli-skin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let obj = dir.join("fox.obj");
    let obj_path = obj.to_str().expect("utf-8 path");
    let message = run(&[
        "skin",
        &data("Fox.glb"),
        "--anim",
        "Run",
        "--time",
        "0.3",
        "--obj",
        obj_path,
    ])
    .expect("writes");
    assert!(message.contains("1728 vertices"), "{message}");
    let text = std::fs::read_to_string(&obj).expect("obj written");
    assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 1728);
    assert_eq!(text.lines().filter(|l| l.starts_with("vn ")).count(), 1728);
    assert_eq!(text.lines().filter(|l| l.starts_with("f ")).count(), 576);
    assert!(text.lines().any(|l| l == "o fox1_0"));
    let table = run(&["skin", "builtin:humanoid"]).expect("table");
    assert!(table.contains("body"), "{table}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn built_in_bodies_skin_and_methods_differ_under_twist() {
    let humanoid = run_json(&["skin", "builtin:humanoid", "--json"]);
    assert_eq!(humanoid["meshes"][0]["name"], "body");
    let dir = std::env::temp_dir().join(format!("ossa-cli-twist-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let pose = dir.join("pose.json");
    std::fs::write(
        &pose,
        json!({"dofs": {"twist.angle": std::f64::consts::PI}}).to_string(),
    )
    .expect("pose");
    let pose = pose.to_str().expect("utf-8");
    let lbs = run_json(&["skin", "builtin:twist", "--pose", pose, "--json"]);
    let dqs = run_json(&[
        "skin",
        "builtin:twist",
        "--pose",
        pose,
        "--method",
        "dqs",
        "--json",
    ]);
    // The widest point of the tube at the base–twist joint (x = 1): collapsed by LBS, kept by DQS.
    let radius_at_joint = |out: &Value| {
        out["meshes"][0]["positions"]
            .as_array()
            .expect("positions")
            .iter()
            .filter(|p| (p[0].as_f64().expect("x") - 1.0).abs() < 1e-4)
            .map(|p| p[1].as_f64().expect("y").hypot(p[2].as_f64().expect("z")))
            .fold(0.0, f64::max)
    };
    assert!(
        radius_at_joint(&lbs) < 1e-3,
        "LBS radius {}",
        radius_at_joint(&lbs)
    );
    assert!(
        (radius_at_joint(&dqs) - 0.25).abs() < 1e-4,
        "DQS radius {}",
        radius_at_joint(&dqs)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_exit_status_2_with_nothing_on_stdout() {
    let fox = data("Fox.glb");
    let err = run(&["skin", &fox, "--method", "linear"]).expect_err("bad method");
    assert_eq!(err.exit_code(), 2);
    let err = run(&["skin", &fox, "--json", "--obj", "x.obj"]).expect_err("exclusive");
    assert_eq!(err.exit_code(), 2);
    // A truncated file through the binary: one line on stderr naming the file, stdout empty.
    let dir = std::env::temp_dir().join(format!("ossa-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let cut = dir.join("cut.glb");
    let bytes = std::fs::read(&fox).expect("Fox");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).expect("write");
    let output = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(["skin", cut.to_str().expect("utf-8"), "--json"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(2));
    assert!(output.stdout.is_empty());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("cut.glb") && stderr.contains("truncated"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn warnings_go_to_stderr_and_the_rest_loads() {
    let mut b = Builder::new();
    let p = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], "VEC3");
    b.json["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
    b.mesh(json!({"name": "m", "primitives": [{"attributes": {"POSITION": p}, "mode": 1}, {"attributes": {"POSITION": p}}]}));
    let n = b.node(json!({"mesh": 0, "translation": [0.0, 0.0, 2.0]}));
    b.root(n);
    let dir = std::env::temp_dir().join(format!("ossa-cli-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("warn.gltf");
    std::fs::write(&file, b.gltf()).expect("write");
    let output = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(["skin", file.to_str().expect("utf-8"), "--json"])
        .output()
        .expect("runs");
    assert_eq!(output.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("warning")
            && stderr.contains("KHR_draco_mesh_compression")
            && stderr.contains("Lines"),
        "{stderr}"
    );
    let out: Value = serde_json::from_slice(&output.stdout).expect("JSON");
    assert_eq!(out["meshes"].as_array().expect("meshes").len(), 1);
    assert_eq!(out["meshes"][0]["primitive"], 1);
    // An unskinned mesh follows its node: world(node) · v.
    let p: Vec<f64> = out["meshes"][0]["positions"][1]
        .as_array()
        .expect("vertex")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    assert_eq!(p, [1.0, 0.0, 2.0]);
    std::fs::remove_dir_all(&dir).ok();
}
