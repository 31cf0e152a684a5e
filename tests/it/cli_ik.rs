//! `ossa ik` end to end: targets made by FK of a known pose are reached, the printed pose fed
//! back through `ossa fk --pose` puts the hand on the target, the flags do what cli.md says, and
//! bad input exits with status 2, one line on stderr and nothing on stdout.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::cli_support;
use cli_support::ossa;
use std::path::PathBuf;

use ossa_model::{dofs, fk, rigs};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, stdout, stderr) = ossa(args);
    assert_eq!(code, 0, "ossa {args:?} failed: {stderr}");
    serde_json::from_str(&stdout)
        .unwrap_or_else(|e| panic!("ossa {args:?}: not one JSON document ({e}): {stdout}"))
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let path = std::env::temp_dir().join(format!("ossa-cli-ik-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

/// A known pose within limits (the root at rest) and the world origin of `bone` in it.
fn known_target(bone: &str) -> (Vec<f64>, [f32; 3]) {
    let rig = rigs::humanoid();
    let mut q = rig.rest_pose();
    for (name, value) in [
        ("shoulder_l.y", -0.6),
        ("shoulder_l.z", 0.3),
        ("elbow_l.angle", 1.1),
        ("chest.x", 0.15),
        ("shoulder_r.y", 0.4),
        ("elbow_r.angle", 0.7),
    ] {
        q[rig.layout().index(name).unwrap()] = value;
    }
    assert!(dofs::within_limits(rig.layout(), rig.bones(), &q, 0.0));
    let world = fk::world_transforms(&rig, &q);
    let t = world[rig.bone_index(bone).unwrap()].translation;
    (q, [t.x, t.y, t.z])
}

fn target_arg(bone: &str, t: [f32; 3]) -> String {
    format!("{bone}={},{},{}", t[0], t[1], t[2])
}

/// `world` translation of `bone` from `ossa fk --json` output.
fn fk_position(fk_json: &Value, bone: &str) -> [f64; 3] {
    let bones = fk_json["bones"].as_array().unwrap();
    let entry = bones.iter().find(|b| b["name"] == bone).unwrap();
    let m = entry["world"].as_array().unwrap();
    [12, 13, 14].map(|i| m[i].as_f64().unwrap())
}

fn distance(a: [f64; 3], b: [f32; 3]) -> f64 {
    (0..3)
        .map(|i| (a[i] - b[i] as f64).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn reached_pose_round_trips_through_fk() {
    let (_, target) = known_target("hand_l");
    let out = json(&[
        "ik",
        "builtin:humanoid",
        "--target",
        &target_arg("hand_l", target),
        "--json",
    ]);
    assert_eq!(out["reached"], true, "{out}");
    assert!(out["iterations"].as_u64().unwrap() > 0);
    let residual = out["residuals"]["hand_l"].as_f64().unwrap();
    let tolerance = out["tolerance"].as_f64().unwrap();
    assert!(
        residual <= tolerance && tolerance < 1e-3,
        "{residual} vs {tolerance}"
    );
    let rig = rigs::humanoid();
    let dofs = out["pose"]["dofs"].as_object().unwrap();
    assert_eq!(dofs.len(), rig.layout().len());
    let pose_file = temp_file("pose.json", &out["pose"].to_string());
    let fk_out = json(&[
        "fk",
        "builtin:humanoid",
        "--pose",
        pose_file.to_str().unwrap(),
        "--json",
    ]);
    let hand = fk_position(&fk_out, "hand_l");
    assert!(
        distance(hand, target) <= tolerance + 1e-6,
        "hand at {hand:?}, target {target:?}"
    );
    std::fs::remove_file(pose_file).ok();
}

#[test]
fn pins_solvers_start_pose_tolerance_and_iterations() {
    let (truth, target) = known_target("hand_l");
    let target = target_arg("hand_l", target);
    // A pinned right hand stays where it was.
    let out = json(&[
        "ik",
        "builtin:humanoid",
        "--target",
        &target,
        "--pin",
        "hand_r",
        "--json",
    ]);
    assert_eq!(out["reached"], true, "{out}");
    let pin = out["pins"]["hand_r"].as_f64().unwrap();
    assert!(pin <= out["tolerance"].as_f64().unwrap());
    let pose_file = temp_file("pinned.json", &out["pose"].to_string());
    let fk_out = json(&[
        "fk",
        "builtin:humanoid",
        "--pose",
        pose_file.to_str().unwrap(),
        "--json",
    ]);
    let rest = fk::world_transforms(&rigs::humanoid(), &rigs::humanoid().rest_pose());
    let hand_r_rest = rest[rigs::humanoid().bone_index("hand_r").unwrap()].translation;
    assert!(
        distance(
            fk_position(&fk_out, "hand_r"),
            [hand_r_rest.x, hand_r_rest.y, hand_r_rest.z]
        ) < 1e-3
    );
    std::fs::remove_file(pose_file).ok();
    // Every solver runs and names itself; the analytic limb solver reaches a limb target.
    for solver in ["dls", "ccd", "fabrik", "two-bone"] {
        let out = json(&[
            "ik",
            "builtin:humanoid",
            "--target",
            &target,
            "--solver",
            solver,
            "--json",
        ]);
        assert_eq!(out["solver"], solver);
        assert!(out["residuals"]["hand_l"].as_f64().unwrap().is_finite());
        if solver == "dls" || solver == "two-bone" {
            assert_eq!(out["reached"], true, "{solver}: {out}");
        }
    }
    // Starting from the known pose: already there, no iterations.
    let rig = rigs::humanoid();
    let start = temp_file(
        "start.json",
        &ossa_io::pose::to_json(rig.layout(), &truth).to_string(),
    );
    let out = json(&[
        "ik",
        "builtin:humanoid",
        "--target",
        &target,
        "--pose",
        start.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out["iterations"], 0);
    assert_eq!(out["reached"], true);
    std::fs::remove_file(start).ok();
    // A loose tolerance is met sooner; one iteration towards a far target is not enough.
    let loose = json(&[
        "ik",
        "builtin:humanoid",
        "--target",
        &target,
        "--tolerance",
        "0.05",
        "--json",
    ]);
    let tight = json(&["ik", "builtin:humanoid", "--target", &target, "--json"]);
    assert!(loose["iterations"].as_u64() < tight["iterations"].as_u64());
    assert_eq!(loose["tolerance"], 0.05);
    let (code, stdout, _) = ossa(&[
        "ik",
        "builtin:humanoid",
        "--target",
        "hand_l=3,1,0",
        "--max-iterations",
        "1",
        "--restarts",
        "0",
        "--json",
    ]);
    assert_eq!(code, 0, "unreached still exits 0");
    let out: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(out["reached"], false);
    assert!(out["iterations"].as_u64().unwrap() <= 1);
}

#[test]
fn free_root_lets_the_hip_move() {
    // The head 30 cm lower with the feet pinned: a locked root cannot crouch, a free one can.
    let rig = rigs::humanoid();
    let rest = fk::world_transforms(&rig, &rig.rest_pose());
    let head = rest[rig.bone_index("head").unwrap()].translation;
    let target = target_arg("head", [head.x, head.y - 0.3, head.z + 0.05]);
    let pinned = ["--pin", "foot_l", "--pin", "foot_r"];
    let mut args = vec!["ik", "builtin:humanoid", "--target", &target, "--json"];
    args.extend(pinned);
    let locked = json(&args);
    args.push("--free-root");
    let free = json(&args);
    assert_eq!(locked["pose"]["dofs"]["hip.ty"], 0.95);
    assert_eq!(free["reached"], true, "{free}");
    assert!(free["pose"]["dofs"]["hip.ty"].as_f64().unwrap() < 0.9);
    assert!(locked["residuals"]["head"].as_f64() > free["residuals"]["head"].as_f64());
}

#[test]
fn table_output_without_json() {
    let (_, target) = known_target("hand_l");
    let (code, stdout, _) = ossa(&[
        "ik",
        "builtin:humanoid",
        "--target",
        &target_arg("hand_l", target),
    ]);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("reached after") && stdout.contains("hand_l"),
        "{stdout}"
    );
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_output() {
    let cases: &[&[&str]] = &[
        &["ik", "builtin:humanoid", "--target", "nose=0,1,0", "--json"],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=NaN,1,0",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=inf,1,0",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=1e39,1,0",
            "--json",
        ],
        &["ik", "builtin:humanoid", "--target", "hand_l=0,1", "--json"],
        &["ik", "builtin:humanoid", "--target", "hand_l", "--json"],
        &["ik", "builtin:humanoid", "--json"],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--pin",
            "tail",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--solver",
            "magic",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "head=0,1,0",
            "--solver",
            "two-bone",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--tolerance",
            "-1",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--max-iterations",
            "many",
            "--json",
        ],
        &[
            "ik",
            "builtin:nothing",
            "--target",
            "hand_l=0,1,0",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--pose",
            "/nonexistent/pose.json",
            "--json",
        ],
        &[
            "ik",
            "builtin:humanoid",
            "--target",
            "hand_l=0,1,0",
            "--bogus",
        ],
    ];
    for args in cases {
        let (code, stdout, stderr) = ossa(args);
        assert_eq!(code, 2, "{args:?}: exit {code}, stderr {stderr}");
        assert!(stdout.is_empty(), "{args:?}: printed {stdout}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
    }
}

/// `ossa ik --pole`: the hand reaches its target and the elbow ends on the pole's side of the
/// shoulder–hand line (in front of it or behind it), with the default solver and with two-bone.
#[test]
fn a_pole_in_front_or_behind_puts_the_elbow_on_that_side() {
    let rig = rigs::humanoid();
    let bone = |n: &str| rig.bone_index(n).unwrap();
    let target = "hand_l=0.5,1.25,0.15";
    for solver in [None, Some("two-bone")] {
        let mut sides = Vec::new();
        for z in [0.5, -0.5] {
            let pole = format!("hand_l=0.35,1.3,{z}");
            let mut args = vec!["ik", "builtin:humanoid", "--target", target];
            args.extend(["--pole", &pole, "--json"]);
            if let Some(s) = solver {
                args.extend(["--solver", s]);
            }
            let out = json(&args);
            assert_eq!(out["reached"], true, "{solver:?} {z}: {out}");
            assert_eq!(
                out["solver"], "two-bone",
                "poles on limbs default to two-bone"
            );
            let mut q = rig.rest_pose();
            ossa_io::pose::apply_json(&rig, &out["pose"], &mut q).unwrap();
            let world = fk::world_transforms(&rig, &q);
            let at = |n: &str| glam::Vec3::from(world[bone(n)].translation);
            let (shoulder, elbow, hand) = (at("shoulder_l"), at("elbow_l"), at("hand_l"));
            assert!(hand.distance(glam::Vec3::new(0.5, 1.25, 0.15)) < 1e-3);
            let line = (hand - shoulder).normalize();
            let off = elbow - shoulder;
            let side = off - line * line.dot(off);
            assert!(
                side.z * z > 0.0,
                "{solver:?}: pole at z {z}, elbow offset {side} from the shoulder–hand line"
            );
            sides.push(side);
        }
        assert!(sides[0].z - sides[1].z > 0.1, "{sides:?}");
    }
    // A bone outside any limb is refused.
    let (code, stdout, stderr) = ossa(&[
        "ik",
        "builtin:humanoid",
        "--target",
        target,
        "--pole",
        "head=0,2,1",
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stdout.is_empty() && stderr.contains("head"), "{stderr}");
}
