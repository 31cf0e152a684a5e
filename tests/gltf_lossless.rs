//! Lossless conversion (issue 15): every animation goes through `ossa convert` and File → Export;
//! ossa's joint description, pins, effectors and clip survive ossa → glTF → ossa; skin joints keep
//! their node names; animated scale drives FK, skinning and export.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion

mod gltf_common;

use std::process::Command;

use gltf_common::validator::{assert_valid, out_dir};
use serde_json::Value;

fn shared(path: &str) -> String {
    format!("{}/../shared/data/{path}", env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `ossa` binary; returns (exit code, stdout, stderr).
fn ossa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `ossa inspect FILE --json`.
fn inspect(file: &str) -> Value {
    let (code, stdout, stderr) = ossa(&["inspect", file, "--json"]);
    assert_eq!(code, 0, "{file}: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn convert_keeps_every_animation_and_anim_limits_to_one() {
    let dir = out_dir();
    let fox = shared("gltf/Fox.glb");
    let input = inspect(&fox);
    assert_eq!(input["animations"].as_array().map(Vec::len), Some(3));
    for ext in ["glb", "gltf"] {
        let out = dir.join(format!("fox_all.{ext}")).display().to_string();
        let (code, stdout, stderr) = ossa(&["convert", &fox, &out]);
        assert_eq!(code, 0, "{stderr}");
        assert!(
            stdout.contains("3 animations (Survey, Walk, Run)"),
            "{stdout}"
        );
        assert_valid(
            &std::fs::read(&out).unwrap(),
            &format!("fox_all_check.{ext}"),
        );
        // Names, durations and channel counts equal the input's.
        assert_eq!(inspect(&out)["animations"], input["animations"], "{ext}");
    }
    let out = dir.join("fox_walk.glb").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &out, "--anim", "Walk"]);
    assert_eq!(code, 0, "{stderr}");
    let walk = &input["animations"][1];
    assert_eq!(
        inspect(&out)["animations"],
        Value::Array(vec![walk.clone()])
    );
    // The same motion: fk of the output at a time inside Walk equals the input's.
    let fk = |file: &str| {
        let (code, stdout, stderr) =
            ossa(&["fk", file, "--anim", "Walk", "--time", "0.3", "--json"]);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<Value>(&stdout).unwrap()
    };
    let (a, b) = (fk(&fox), fk(&out));
    for bone in a["bones"].as_array().unwrap() {
        let other = b["bones"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == bone["name"])
            .unwrap_or_else(|| panic!("{} lost", bone["name"]));
        for (x, y) in bone["world"]
            .as_array()
            .unwrap()
            .iter()
            .zip(other["world"].as_array().unwrap())
        {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() < 1e-4 * (1.0 + x.abs()),
                "{}: {x} vs {y}",
                bone["name"]
            );
        }
    }
}

#[test]
fn one_clip_targets_say_which_clip_they_wrote() {
    let dir = out_dir();
    let fox = shared("gltf/Fox.glb");
    let bvh = dir.join("fox.bvh").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &bvh]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("wrote 'Survey'") && stderr.contains("Survey, Walk, Run"),
        "{stderr}"
    );
    let (code, _, stderr) = ossa(&["convert", &fox, &bvh, "--anim", "Run"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("wrote 'Run'"), "{stderr}");
    let obj = dir.join("fox.obj").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &obj, "--anim", "Walk", "--time", "0.2"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("wrote 'Walk'"), "{stderr}");
}

#[test]
fn editor_export_writes_every_animation() {
    let fox = shared("gltf/Fox.glb");
    let doc = ossa::io::load_document(&fox).unwrap();
    let out = out_dir().join("fox_export.glb");
    // File → Export goes through `io::export`.
    ossa::io::export(&doc, &out).unwrap();
    let back = ossa::io::load_document(&out.display().to_string()).unwrap();
    let summary = |d: &ossa::model::document::Document| -> Vec<(String, f64, usize)> {
        d.animations
            .iter()
            .map(|a| (a.name.clone(), a.duration(), a.channels.len()))
            .collect()
    };
    assert_eq!(summary(&back), summary(&doc));
}
