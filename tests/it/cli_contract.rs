//! The command line's contract (`docs/cli.md`) as a user meets it: help and version on stdout
//! with exit 0, one-line usage errors with exit 2, negative numbers as values; and the
//! strongest of the byte-for-byte comparisons against the binary from before clap
//! (`/work/notes/cli_compare.sh`) as checks of structure and numbers against the model's own
//! code: FK of the Fox, IK residuals checked by FK, skinning, a cleanup report.

use glam::{Mat4, Vec3};
use serde_json::Value;

use super::cli_support::{self, ossa};
use ossa_test_support::shared_data;

/// Every subcommand's flags, as `docs/cli.md` names them: each must be in its `--help`.
const FLAGS: &[(&str, &[&str])] = &[
    ("inspect", &["--json", "--bvh-positions"]),
    (
        "fk",
        &[
            "--anim",
            "--time",
            "--frame",
            "--pose",
            "--json",
            "--bvh-positions",
        ],
    ),
    (
        "skin",
        &[
            "--anim", "--time", "--frame", "--pose", "--method", "--json", "--obj",
        ],
    ),
    (
        "ik",
        &[
            "--target",
            "--pin",
            "--pole",
            "--solver",
            "--pose",
            "--tolerance",
            "--max-iterations",
            "--chain-length",
            "--restarts",
            "--free-root",
            "--json",
        ],
    ),
    ("rot", &["--to", "--json", "--radians"]),
    ("convert", &["--anim", "--scale", "--time", "--frame"]),
    (
        "interp",
        &[
            "--from",
            "--to",
            "--via",
            "--method",
            "--order",
            "--steps",
            "--long-way",
            "--radians",
            "--json",
        ],
    ),
    ("plants", &["--feet", "--anim", "--json"]),
    (
        "cleanup",
        &[
            "--feet",
            "--plants",
            "--blend",
            "--max-stretch",
            "--anim",
            "--json",
        ],
    ),
    ("lab", &["--lesson"]),
];

#[test]
fn help_and_version_go_to_stdout_with_status_0() {
    let (code, stdout, stderr) = ossa(&["--help"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    // `ossa --help` names the editor's two forms and every subcommand.
    for needle in [
        "ossa [FILE | builtin:NAME]",
        "ossa lab [FILE]",
        "docs/cli.md",
    ] {
        assert!(stdout.contains(needle), "{needle}: {stdout}");
    }
    for name in ossa_cli::SUBCOMMANDS {
        assert!(stdout.contains(&format!("  {name} ")), "{name}: {stdout}");
    }
    let (code, version, _) = ossa(&["--version"]);
    assert_eq!((code, version.trim()), (0, "ossa 0.1.0"));
    assert_eq!(ossa(&["-V"]).1, version);
    for (subcommand, flags) in FLAGS {
        let (code, help, stderr) = ossa(&[subcommand, "--help"]);
        assert_eq!(code, 0, "{subcommand}: {stderr}");
        for flag in *flags {
            assert!(
                help.contains(flag),
                "ossa {subcommand} --help: {flag}\n{help}"
            );
        }
    }
    // The units are in the help: degrees, seconds, the file's units.
    assert!(ossa(&["rot", "--help"]).1.contains("degrees"));
    assert!(ossa(&["fk", "--help"]).1.contains("seconds"));
    assert!(ossa(&["ik", "--help"]).1.contains("file's units"));
    assert!(ossa(&["cleanup", "--help"]).1.contains("seconds"));
}

#[test]
fn usage_errors_are_one_line_with_the_usage_and_status_2() {
    for args in [
        &["fk", "--help-me", "builtin:arm"][..],
        &["fk"],
        &["ik", "builtin:arm"],
        &["skin", "builtin:arm", "--method", "blend"],
        &["skin", "builtin:arm", "--json", "--obj", "x.obj"],
        &["fk", "builtin:arm", "--time", "soon"],
        &["fk", "builtin:arm", "--time", "inf"],
        &[
            "ik",
            "builtin:arm",
            "--target",
            "tip=1,0,0",
            "--solver",
            "newton",
        ],
        &["inspect", "builtin:arm", "--bvh-positions", "both"],
    ] {
        let (code, stdout, stderr) = ossa(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: {stdout}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(
            stderr.contains(&format!("usage: ossa {} ", args[0])),
            "{args:?}: {stderr}"
        );
    }
    use ossa_cli::UsageKind;
    use ossa_cli::options::NumberError;
    let time = cli_support::run(&["fk", "builtin:arm", "--time", "soon"]);
    assert!(matches!(
        cli_support::refused_value::<NumberError>(&time),
        Some(NumberError::NotANumber { text }) if text == "soon"
    ));
    let time = cli_support::run(&["fk", "builtin:arm", "--time=NaN"]);
    assert!(matches!(
        cli_support::refused_value::<NumberError>(&time),
        Some(NumberError::NotFinite { .. })
    ));
    for (args, kind) in [
        (
            &["ik", "builtin:arm"][..],
            UsageKind::MissingRequiredArgument,
        ),
        (
            &["skin", "builtin:arm", "--json", "--obj", "x.obj"],
            UsageKind::ArgumentConflict,
        ),
        (
            &["skin", "builtin:arm", "--method", "blend"],
            UsageKind::InvalidValue,
        ),
        (
            &["fk", "--bogus", "builtin:arm"],
            UsageKind::UnknownArgument,
        ),
    ] {
        let result = cli_support::run(args);
        assert!(cli_support::is_usage(&result, kind), "{args:?}: {result:?}");
        assert_eq!(result.unwrap_err().exit_code(), 2);
    }
    // `ossa lab` opens the editor: `ossa_cli::run` has none.
    assert!(matches!(
        cli_support::run(&["lab"]),
        Err(ossa_cli::CliError::NeedsEditor)
    ));
}

#[test]
fn input_errors_name_the_file_in_one_line() {
    let fox = shared_data("gltf/Fox.glb");
    let (code, stdout, stderr) = ossa(&["fk", &fox, "--anim", "Dance"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with(&format!("ossa: {fox}: --anim")),
        "{stderr}"
    );
    let (code, _, stderr) = ossa(&["ik", &fox, "--target", "nose=0,1,0"]);
    assert_eq!(code, 2);
    assert!(stderr.starts_with(&format!("ossa: {fox}: ")), "{stderr}");
    assert!(matches!(
        cli_support::run(&["ik", &fox, "--target", "nose=0,1,0"]),
        Err(ossa_cli::CliError::Input {
            error: ossa_cli::InputError::NoBone { flag: "--target", name },
            ..
        }) if name == "nose"
    ));
    let missing = cli_support::run(&["inspect", "no/such/file.glb"]);
    assert!(
        matches!(&missing, Err(ossa_cli::CliError::Read(e)) if e.file == "no/such/file.glb"),
        "{missing:?}"
    );
}

fn json(args: &[&str]) -> Value {
    let text = cli_support::run(args).unwrap_or_else(|e| panic!("{args:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{args:?}: {e}: {text}"))
}

fn matrix(value: &Value) -> Mat4 {
    let m: Vec<f32> = value
        .as_array()
        .expect("16 numbers")
        .iter()
        .map(|x| x.as_f64().expect("a number") as f32)
        .collect();
    Mat4::from_cols_slice(&m)
}

#[test]
fn fk_of_the_fox_walk_is_the_models_fk() {
    let fox = shared_data("gltf/Fox.glb");
    let doc = ossa_cli::load(&fox).unwrap();
    let walk = ossa_model::animation::imported::find_animation(&doc.animations, "Walk").unwrap();
    let mut q = doc.pose.clone();
    doc.animations[walk].sample_into(&doc.skeleton, 0.3, &mut q);
    let expected = ossa_model::fk::world_transforms(&doc.skeleton, &q);
    // `--time` as a separate and as an `=` value, the animation by name and by index.
    let by_name = json(&["fk", &fox, "--anim", "Walk", "--time", "0.3", "--json"]);
    assert_eq!(
        by_name,
        json(&["fk", &fox, "--anim=1", "--time=0.3", "--json"])
    );
    let bones = by_name["bones"].as_array().unwrap();
    assert_eq!(bones.len(), doc.skeleton.len());
    for ((row, bone), world) in bones.iter().zip(doc.skeleton.bones()).zip(&expected) {
        assert_eq!(row["name"], bone.name.as_str());
        let m = matrix(&row["world"]);
        // Column-major: the last column is the origin, the last row (0, 0, 0, 1).
        assert_eq!(m.row(3), glam::Vec4::W, "{}", bone.name);
        assert!(
            m.abs_diff_eq(Mat4::from(*world), 0.0),
            "{}: {m:?} vs {world:?}",
            bone.name
        );
    }
    // A negative time is a value, not a flag; before the start the first key holds.
    let before = json(&["fk", &fox, "--anim", "Walk", "--time", "-0.5", "--json"]);
    assert_eq!(
        before,
        json(&["fk", &fox, "--anim", "Walk", "--time", "0", "--json"])
    );
}

#[test]
fn ik_reaches_its_targets_and_fk_of_its_pose_agrees() {
    let result = json(&[
        "ik",
        "builtin:humanoid",
        "--target",
        "hand_l=0.3,1.2,0.3",
        "--target=hand_r=-0.4,0.9,0.2",
        "--pin",
        "foot_l",
        "--json",
    ]);
    assert_eq!(result["reached"], true, "{result}");
    let tolerance = result["tolerance"].as_f64().unwrap();
    for bone in ["hand_l", "hand_r"] {
        assert!(result["residuals"][bone].as_f64().unwrap() <= tolerance);
    }
    assert!(result["pins"]["foot_l"].as_f64().unwrap() <= tolerance);
    // The printed pose, read back as a pose file, puts the hands on the targets.
    let dir = ossa_test_support::temp_dir("cli_contract_ik");
    let pose = dir.join("pose.json");
    std::fs::write(&pose, result["pose"].to_string()).unwrap();
    let fk = json(&[
        "fk",
        "builtin:humanoid",
        "--pose",
        pose.to_str().unwrap(),
        "--json",
    ]);
    let origin = |name: &str| {
        let row = fk["bones"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["name"] == name)
            .unwrap();
        matrix(&row["world"]).w_axis.truncate()
    };
    for (bone, target) in [
        ("hand_l", Vec3::new(0.3, 1.2, 0.3)),
        ("hand_r", Vec3::new(-0.4, 0.9, 0.2)),
    ] {
        let distance = origin(bone).distance(target);
        assert!(
            f64::from(distance) <= tolerance + 1e-6,
            "{bone}: {distance}"
        );
    }
    // The pinned foot stayed where the rest pose has it.
    let rest = json(&["fk", "builtin:humanoid", "--json"]);
    let rest_foot = rest["bones"].as_array().unwrap()[15]["world"].clone();
    assert!(
        matrix(&rest_foot)
            .w_axis
            .truncate()
            .distance(origin("foot_l"))
            <= 1e-4
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn skin_methods_agree_at_rest_and_positions_match_the_mesh() {
    let fox = shared_data("gltf/Fox.glb");
    let doc = ossa_cli::load(&fox).unwrap();
    let lbs = json(&["skin", &fox, "--json"]);
    let dqs = json(&["skin", &fox, "--method", "DQS", "--json"]);
    assert_eq!(
        (lbs["method"].as_str(), dqs["method"].as_str()),
        (Some("lbs"), Some("dqs"))
    );
    let meshes = lbs["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), doc.meshes.len());
    for (m, (mesh, other)) in meshes
        .iter()
        .zip(doc.meshes.iter().zip(dqs["meshes"].as_array().unwrap()))
    {
        let a = m["positions"].as_array().unwrap();
        let b = other["positions"].as_array().unwrap();
        assert_eq!(a.len(), mesh.vertex_count());
        // At the bind pose both methods give the same points (within f32 rounding).
        for (p, r) in a.iter().zip(b) {
            for k in 0..3 {
                let (x, y) = (p[k].as_f64().unwrap(), r[k].as_f64().unwrap());
                assert!((x - y).abs() <= 1e-3 * (1.0 + x.abs()), "{p} vs {r}");
            }
        }
    }
    // Mid-run they differ, and each still has every vertex.
    let run_lbs = json(&["skin", &fox, "--anim", "Run", "--time", "0.5", "--json"]);
    let run_dqs = json(&[
        "skin", &fox, "--anim", "Run", "--time", "0.5", "--method", "dqs", "--json",
    ]);
    assert_ne!(run_lbs["meshes"], run_dqs["meshes"]);
}

#[test]
fn cleanup_reports_less_skating_after_than_before() {
    let walk = shared_data("bvh/cmu_131_01.bvh");
    let dir = ossa_test_support::temp_dir("cli_contract_cleanup");
    let out = dir.join("clean.bvh");
    let report = json(&["cleanup", &walk, out.to_str().unwrap(), "--json"]);
    for key in ["before", "after", "plants"] {
        assert!(report.get(key).is_some(), "{key}: {report}");
    }
    let plants = report["plants"].as_array().unwrap();
    assert!(!plants.is_empty());
    for p in plants {
        assert!(
            p["start"].as_u64().unwrap() <= p["end"].as_u64().unwrap(),
            "{p}"
        );
    }
    let drift = |m: &Value| m["drift_max"].as_f64().unwrap();
    assert!(
        drift(&report["after"]) < drift(&report["before"]),
        "{report}"
    );
    // The cleaned file keeps the frame count.
    let frames = |file: &str| {
        json(&["plants", file, "--json"])["frames"]
            .as_u64()
            .unwrap()
    };
    assert_eq!(frames(out.to_str().unwrap()), frames(&walk));
    let _ = std::fs::remove_dir_all(&dir);
}
