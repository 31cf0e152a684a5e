//! `ossa retarget`: the CMU walk onto the built-in humanoid from the command line, its JSON, the
//! output files, a map file, and the errors (a target the map cannot fill, a map naming a bone
//! that is not there).

use serde_json::Value;

fn shared(name: &str) -> String {
    format!(
        "{}/../shared/data/{name}",
        concat!(env!("CARGO_MANIFEST_DIR"), "/../..")
    )
}

fn run(args: &[&str]) -> Result<String, ossa_cli::CliError> {
    let args: Vec<String> = std::iter::once("retarget")
        .chain(args.iter().copied())
        .map(String::from)
        .collect();
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out)?;
    Ok(String::from_utf8(out).unwrap())
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-cli-retarget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn the_walk_goes_onto_the_humanoid_and_the_glb_reloads() {
    let walk = shared("bvh/cmu_131_01.bvh");
    let out = temp("walk_humanoid.glb");
    let text = run(&[&walk, "builtin:humanoid", out.to_str().unwrap(), "--json"]).unwrap();
    let report: Value = serde_json::from_str(text.trim()).unwrap();
    for key in [
        "pairs",
        "unmapped_source",
        "unmapped_target",
        "scale",
        "frames",
        "plants",
        "seconds",
    ] {
        assert!(report.get(key).is_some(), "{key}: {report}");
    }
    assert_eq!(report["pairs"]["LeftKnee"], "knee_l");
    assert_eq!(report["frames"], 994);
    assert!(report["plants"].as_u64().unwrap() > 4);
    let back = ossa_io::load_document(out.to_str().unwrap()).unwrap();
    assert_eq!(back.skeleton.len(), 21);
    assert_eq!(back.animations.len(), 1, "the new clip, exported");
    // The same map given as a file gives the same pairs; --no-plants holds none.
    let map = temp("map.json");
    let pairs = serde_json::json!({"pairs": report["pairs"]});
    std::fs::write(&map, pairs.to_string()).unwrap();
    let again = temp("walk_humanoid.ossa");
    let text = run(&[
        &walk,
        "builtin:humanoid",
        again.to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
        "--no-plants",
        "--json",
    ])
    .unwrap();
    let second: Value = serde_json::from_str(text.trim()).unwrap();
    assert_eq!(second["pairs"], report["pairs"]);
    assert_eq!(second["plants"], 0);
    let project = ossa_io::load_document(again.to_str().unwrap()).unwrap();
    assert!(project.clip.is_some());
}

#[test]
fn a_target_without_legs_and_a_bad_map_are_refused_with_what_is_wrong() {
    let walk = shared("bvh/cmu_131_01.bvh");
    let out = temp("never.glb");
    let err = run(&[
        &walk,
        &shared("gltf/RiggedSimple.glb"),
        out.to_str().unwrap(),
    ])
    .unwrap_err();
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("left thigh"), "{err}");
    assert!(!out.exists(), "nothing written");
    let map = temp("bad_map.json");
    std::fs::write(&map, r#"{"pairs": {"Hips": "pelvis"}}"#).unwrap();
    let err = run(&[
        &walk,
        "builtin:humanoid",
        out.to_str().unwrap(),
        "--map",
        map.to_str().unwrap(),
    ])
    .unwrap_err();
    assert!(err.to_string().contains("'pelvis'"), "{err}");
    assert!(
        run(&[&walk, "builtin:humanoid"])
            .unwrap_err()
            .to_string()
            .contains("usage")
    );
}
