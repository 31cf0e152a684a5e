//! End-to-end tests of `ossa interp`, running the built binary: the lecture's analytic truths
//! about interpolating rotations, checked through the command line.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use std::f64::consts::{PI, TAU};
use std::process::{Command, Output};

use serde_json::Value;

use super::cli_support;

fn ossa(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ossa"))
        .arg("interp")
        .args(args)
        .output()
        .expect("the ossa binary runs")
}

/// Runs `ossa interp ARGS --json` and parses its one document.
fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.push("--json");
    let output = ossa(&all);
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).unwrap();
    assert_eq!(text.lines().count(), 1, "{text}");
    serde_json::from_str(&text).unwrap()
}

fn numbers(value: &Value) -> Vec<f64> {
    value
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn samples(doc: &Value) -> &Vec<Value> {
    doc["samples"].as_array().unwrap()
}

fn field(sample: &Value, name: &str) -> f64 {
    sample[name].as_f64().unwrap()
}

/// The rotation angle between two printed quaternions `[w, x, y, z]`.
fn angle_between(a: &Value, b: &Value) -> f64 {
    let dot: f64 = numbers(a).iter().zip(numbers(b)).map(|(x, y)| x * y).sum();
    2.0 * dot.abs().min(1.0).acos()
}

/// Runs a bad command and returns its stderr, checking status 2 and an empty stdout.
fn refused(args: &[&str]) -> String {
    let output = ossa(args);
    assert_eq!(output.status.code(), Some(2), "{args:?}");
    assert!(output.stdout.is_empty(), "{args:?}");
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    stderr
}

#[test]
fn slerp_follows_the_contract_and_turns_at_constant_speed() {
    // Rx(30°) to Rz(90°): the speed is the angle between the keys.
    let doc = json(&["euler-XYZ", "--from", "30,0,0", "--to", "0,0,90"]);
    assert_eq!(doc["method"], "slerp");
    assert_eq!(doc["shortest_arc"], true);
    let s = samples(&doc);
    assert_eq!(s.len(), 11, "default --steps 10");
    // The angle between Rx(30°) and Rz(90°): cos(θ/2) = cos 15° cos 45°.
    let omega = 2.0 * (15f64.to_radians().cos() * 45f64.to_radians().cos()).acos();
    for (k, sample) in s.iter().enumerate() {
        assert!((field(sample, "t") - k as f64 / 10.0).abs() < 1e-15);
        assert!(
            (field(sample, "angular_speed") - omega).abs() < 1e-9,
            "{sample}"
        );
        assert!((field(sample, "angle_from_start") - omega * k as f64 / 10.0).abs() < 1e-9);
        assert!((field(sample, "det") - 1.0).abs() < 1e-12);
        assert!(field(sample, "orthogonality_error") < 1e-12);
        assert_eq!(numbers(&sample["quat"]).len(), 4);
    }
    // Matrix rows: the first sample is Rx(30°), whose second row is (0, cos 30°, −sin 30°).
    let rows = s[0]["matrix"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let row1 = numbers(&rows[1]);
    let expected = [0.0, 30f64.to_radians().cos(), -0.5];
    assert!(
        row1.iter()
            .zip(expected)
            .all(|(a, e)| (a - e).abs() < 1e-15),
        "{row1:?}"
    );
}

#[test]
fn both_slerp_formulas_and_nlerp_meet_at_the_midpoint() {
    let keys = [
        "quat",
        "--from",
        "0.9,0.1,-0.3,0.2",
        "--to",
        "0.1,0.8,0.4,-0.3",
    ];
    let with = |method: &str| {
        let mut args = keys.to_vec();
        args.extend(["--method", method, "--steps", "8"]);
        json(&args)
    };
    let (slerp, power, nlerp) = (with("slerp"), with("slerp-power"), with("nlerp"));
    for (a, b) in samples(&slerp).iter().zip(samples(&power)) {
        let gap: f64 = numbers(&a["quat"])
            .iter()
            .zip(numbers(&b["quat"]))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(gap < 1e-12, "{a} vs {b}");
    }
    assert!(angle_between(&samples(&slerp)[4]["quat"], &samples(&nlerp)[4]["quat"]) < 1e-7);
    // nlerp is faster in the middle than at the ends; slerp is not.
    let speed = |doc: &Value, k: usize| field(&samples(doc)[k], "angular_speed");
    assert!(speed(&nlerp, 4) > 1.05 * speed(&nlerp, 0));
    assert!((speed(&slerp, 4) - speed(&slerp, 0)).abs() < 1e-9);
}

#[test]
fn euler_lerp_from_the_locked_key_misses_slerp_by_asin_one_third() {
    // XYZ (0, 90°, 0) → (90°, 0, 0): Euler lerp's midpoint Rx(45°) Ry(45°) is asin(1/3) = 19.47°
    // from slerp's (worked out in the model crate's rotation::path tests).
    let keys = [
        "euler-XYZ",
        "--from",
        "0,90,0",
        "--to",
        "90,0,0",
        "--steps",
        "2",
    ];
    let mut euler_args = keys.to_vec();
    euler_args.extend(["--method", "euler"]);
    let euler = json(&euler_args);
    assert_eq!(euler["method"], "euler");
    assert_eq!(euler["order"], "XYZ", "REP's order by default");
    let slerp = json(&keys);
    let gap = angle_between(&samples(&euler)[1]["quat"], &samples(&slerp)[1]["quat"]);
    assert!((gap - (1.0f64 / 3.0).asin()).abs() < 1e-7, "{gap}");
    // --order picks another chart for the same keys.
    euler_args.extend(["--order", "zxz"]);
    assert_eq!(json(&euler_args)["order"], "zxz");
}

#[test]
fn matrix_lerp_of_a_half_turn_is_singular_halfway() {
    let doc = json(&[
        "axis-angle",
        "--from",
        "0,0,1,0",
        "--to",
        "0,0,1,180",
        "--method",
        "matrix",
        "--steps",
        "4",
    ]);
    assert_eq!(doc["method"], "matrix");
    let s = samples(&doc);
    let mid = &s[2];
    assert!(field(mid, "det").abs() < 1e-12, "{mid}");
    // ½(I + Rz(180°)) = diag(0, 0, 1): rank 1, far from orthogonal (‖diag(−1, −1, 0)‖ = √2).
    let rows: Vec<Vec<f64>> = mid["matrix"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    let expected = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    for (row, e) in rows.iter().zip(expected) {
        assert!(
            row.iter().zip(e).all(|(a, b)| (a - b).abs() < 1e-15),
            "{rows:?}"
        );
    }
    assert!((field(mid, "orthogonality_error") - 2f64.sqrt()).abs() < 1e-12);
    // It has no polar factor (rounding noise of ~1e-16 would pick one): the previous sample's
    // orientation, the identity, stays; the next jumps to the half turn.
    assert_eq!(mid["quat"], s[1]["quat"]);
    assert!(angle_between(&mid["quat"], &serde_json::json!([1.0, 0.0, 0.0, 0.0])) < 1e-12);
    assert!(angle_between(&s[3]["quat"], &s[4]["quat"]) < 1e-12);
    // Elsewhere det = (1 − 2t)².
    assert!((field(&s[1], "det") - 0.25).abs() < 1e-12);
}

#[test]
fn the_long_way_turns_two_pi_minus_omega() {
    // 300° about z is −60° the short way: Ω = 60°, the long way 2π − Ω = 300°.
    let keys = ["euler-XYZ", "--from", "0,0,0", "--to", "0,0,300"];
    for method in ["slerp", "slerp-power"] {
        let mut args = keys.to_vec();
        args.extend(["--method", method]);
        let short = json(&args);
        args.push("--long-way");
        let long = json(&args);
        assert_eq!(long["shortest_arc"], false);
        for (a, b) in samples(&short).iter().zip(samples(&long)) {
            assert!((field(a, "angular_speed") - PI / 3.0).abs() < 1e-9, "{a}");
            assert!(
                (field(b, "angular_speed") - (TAU - PI / 3.0)).abs() < 1e-9,
                "{b}"
            );
        }
        // Halfway the long way has turned 150°, the short way 30° (the other way).
        let mid = &samples(&long)[5];
        assert!(
            (field(mid, "angle_from_start") - 5.0 * PI / 6.0).abs() < 1e-9,
            "{mid}"
        );
        let mid = &samples(&short)[5];
        assert!(
            (field(mid, "angle_from_start") - PI / 6.0).abs() < 1e-9,
            "{mid}"
        );
    }
}

#[test]
fn squad_passes_through_its_via_keys() {
    let doc = json(&[
        "rotvec",
        "--from",
        "0,0,0",
        "--via",
        "1,0,0",
        "--via",
        "1,1,0",
        "--to",
        "0,0,1",
        "--method",
        "squad",
        "--steps",
        "6",
        "--radians",
    ]);
    let s = samples(&doc);
    assert_eq!(s.len(), 7);
    // Key 1 (rotvec (1, 0, 0)) at t = 1/3: the quaternion (cos ½, sin ½, 0, 0).
    let q = numbers(&s[2]["quat"]);
    let expected = [0.5f64.cos(), 0.5f64.sin(), 0.0, 0.0];
    let dot: f64 = q.iter().zip(expected).map(|(a, b)| a * b).sum();
    assert!((dot.abs() - 1.0).abs() < 1e-12, "{q:?}");
    refused(&[
        "rotvec", "--from", "0,0,0", "--to", "0,0,1", "--method", "squad",
    ]);
    let error = cli_support::run(&[
        "interp", "rotvec", "--from", "0,0,0", "--to", "0,0,1", "--method", "squad",
    ]);
    assert!(
        matches!(
            error,
            Err(ossa_cli::CliError::Interp(
                ossa_cli::error::InterpInputError::Method {
                    method: "squad",
                    source: ossa_model::rotation::InterpError::TooFewKeys {
                        needed: 3,
                        got: 2,
                        ..
                    },
                    needs_more_keys: true,
                }
            ))
        ),
        "{error:?}"
    );
}

#[test]
fn bad_input_names_the_flag() {
    use ossa_cli::error::{InterpInputError, Key};
    use ossa_cli::options::NumberError;
    use ossa_cli::rot::RotError;
    use ossa_cli::{CliError, UsageKind};
    let interp = |args: &[&str]| {
        let mut all = vec!["interp"];
        all.extend_from_slice(args);
        cli_support::run(&all)
    };
    let base = ["euler-XYZ", "--from", "0,0,0", "--to", "10,20,30"];
    let with = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        interp(&args)
    };
    let zero_steps = with(&["--steps", "0"]);
    assert!(
        matches!(
            cli_support::refused_value::<NumberError>(&zero_steps),
            Some(NumberError::OutOfRange { value, min, max }) if *value == 0.0 && *min == 1.0 && *max == 100_000.0
        ),
        "{zero_steps:?}"
    );
    assert!(matches!(
        cli_support::refused_value::<NumberError>(&with(&["--steps", "many"])),
        Some(NumberError::NotWhole { text }) if text == "many"
    ));
    assert!(matches!(
        cli_support::refused_value::<NumberError>(&with(&["--steps", "100000000"])),
        Some(NumberError::OutOfRange { .. })
    ));
    assert!(matches!(
        cli_support::refused_value::<ossa_model::rotation::ParseInterpMethodError>(&with(&[
            "--method", "lerp"
        ])),
        Some(e) if e.0 == "lerp"
    ));
    assert!(matches!(
        cli_support::refused_value::<ossa_model::rotation::ParseEulerOrderError>(&with(&[
            "--method", "euler", "--order", "XXY"
        ])),
        Some(e) if e.0 == "XXY"
    ));
    let via = with(&["--via", "1,2"]);
    assert!(
        matches!(
            via,
            Err(CliError::Interp(InterpInputError::Key {
                key: Key::Via(1),
                source: RotError::ValueCount {
                    needed: 3,
                    got: 2,
                    ..
                }
            }))
        ),
        "{via:?}"
    );
    let nan = interp(&["euler-XYZ", "--from", "1,NaN,3", "--to", "0,0,0"]);
    assert!(
        matches!(
            nan,
            Err(CliError::Interp(InterpInputError::Key {
                key: Key::From,
                source: RotError::Number {
                    index: 2,
                    source: NumberError::NotFinite { .. },
                    ..
                }
            }))
        ),
        "{nan:?}"
    );
    let count = interp(&["quat", "--from", "1,0,0,0", "--to", "1,0,0"]);
    assert!(matches!(
        count,
        Err(CliError::Interp(InterpInputError::Key {
            key: Key::To,
            source: RotError::ValueCount {
                needed: 4,
                got: 3,
                ..
            }
        }))
    ));
    let zero = interp(&["quat", "--from", "0,0,0,0", "--to", "1,0,0,0"]);
    assert!(matches!(
        zero,
        Err(CliError::Interp(InterpInputError::Key {
            key: Key::From,
            source: RotError::ZeroQuaternion
        }))
    ));
    for missing in [
        &["euler-XYZ", "--from", "0,0,0"][..],
        &["euler-XYZ", "--to", "0,0,0"],
        &["--from", "0,0,0", "--to", "0,0,0"],
    ] {
        let result = interp(missing);
        assert!(
            cli_support::is_usage(&result, UsageKind::MissingRequiredArgument),
            "{missing:?}: {result:?}"
        );
    }
    assert!(matches!(
        cli_support::refused_value::<ossa_cli::rot::UnknownRepresentation>(&interp(&[
            "euler-XXZ", "--from", "0,0,0", "--to", "0,0,0"
        ])),
        Some(e) if e.name == "euler-XXZ"
    ));
    assert!(cli_support::is_usage(
        &with(&["--bogus"]),
        UsageKind::UnknownArgument
    ));
    // Spawned, a refusal is one line on stderr, nothing on stdout, exit status 2.
    let line = refused(&[
        "euler-XYZ",
        "--from",
        "0,0,0",
        "--to",
        "0,0,0",
        "--steps",
        "0",
    ]);
    assert!(
        line.starts_with("ossa: ") && line.contains("--steps"),
        "{line}"
    );
}

#[test]
fn table_without_json() {
    let output = ossa(&[
        "euler-ZYX",
        "--from",
        "0,0,0",
        "--to",
        "90,0,0",
        "--steps",
        "4",
    ]);
    assert!(output.status.success());
    let text = String::from_utf8(output.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 2 + 5, "{text}");
    assert!(lines[0].contains("method slerp"), "{text}");
    assert!(lines[1].contains("speed (deg/t)"), "{text}");
    // Rz(90°) over t in [0, 1]: 90 degrees per unit t on every row, 45° at t = ½.
    assert!(
        lines[4].contains("45.000000") && lines[4].contains("90.000000"),
        "{text}"
    );
}
