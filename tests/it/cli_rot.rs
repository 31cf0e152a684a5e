//! End-to-end tests of `ossa rot`, running the built binary.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn ossa(args: &[&str], stdin: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the ossa binary runs");
    child
        .stdin
        .take()
        .expect("stdin is piped")
        .write_all(stdin.as_bytes())
        .expect("stdin accepts input");
    child.wait_with_output().expect("ossa finishes")
}

fn json_lines(output: &Output) -> Vec<serde_json::Value> {
    assert!(
        output.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .map(|line| serde_json::from_str(line).expect("each line is one JSON document"))
        .collect()
}

fn numbers(value: &serde_json::Value) -> Vec<f64> {
    value
        .as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn assert_close(actual: &[f64], expected: &[f64], tolerance: f64) {
    assert_eq!(actual.len(), expected.len(), "{actual:?} vs {expected:?}");
    for (a, e) in actual.iter().zip(expected) {
        assert!((a - e).abs() <= tolerance, "{actual:?} vs {expected:?}");
    }
}

#[test]
fn batch_euler_to_quat_matches_scipy() {
    // scipy.spatial.transform.Rotation.from_euler("ZYX", [10, 20, 30], degrees=True), scalar first;
    // also checked by hand: qz(10°) * qy(20°) * qx(30°) with the Hamilton product.
    let docs = json_lines(&ossa(
        &["rot", "euler-ZYX", "--to", "quat", "--json"],
        "10 20 30\n",
    ));
    assert_eq!(docs.len(), 1);
    let expected = [0.95154852, 0.23929834, 0.18930786, 0.03813458];
    assert_close(&numbers(&docs[0]["quat"]), &expected, 1e-8);
    assert_close(&numbers(&docs[0]["to"]), &expected, 1e-8);
    assert_eq!(docs[0]["gimbal_lock"], false);
    let rows = docs[0]["matrix"].as_array().expect("matrix rows");
    assert_eq!(rows.len(), 3);
}

#[test]
fn batch_converts_every_line() {
    let docs = json_lines(&ossa(
        &["rot", "rotvec", "--to", "axis-angle"],
        "0 0 1.5707963267948966\n3 0 0\n",
    ));
    assert_eq!(docs.len(), 2);
    assert_close(&numbers(&docs[0]["to"]), &[0.0, 0.0, 1.0, 90.0], 1e-12);
    assert_close(
        &numbers(&docs[1]["to"]),
        &[1.0, 0.0, 0.0, 3f64.to_degrees()],
        1e-9,
    );
}

#[test]
fn gimbal_lock_sets_the_third_angle_to_zero_and_reproduces() {
    // Rz(10°) Ry(90°) Rx(30°) = Rz(-20°) Ry(90°).
    let docs = json_lines(&ossa(
        &[
            "rot",
            "euler-ZYX",
            "10",
            "90",
            "30",
            "--to",
            "euler-ZYX",
            "--json",
        ],
        "",
    ));
    assert_eq!(docs[0]["gimbal_lock"], true);
    let angles = numbers(&docs[0]["to"]);
    assert_close(&angles, &[-20.0, 90.0, 0.0], 1e-9);
    let values: Vec<String> = angles.iter().map(|a| a.to_string()).collect();
    let mut args = vec!["rot", "euler-ZYX"];
    args.extend(values.iter().map(String::as_str));
    args.extend(["--to", "quat", "--json"]);
    let again = json_lines(&ossa(&args, ""));
    assert_close(
        &numbers(&again[0]["quat"]),
        &numbers(&docs[0]["quat"]),
        1e-12,
    );
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_stdout() {
    for (args, stdin, needle) in [
        (
            vec!["rot", "euler-ZYX", "10", "20", "--to", "quat", "--json"],
            "",
            "euler-ZYX needs 3 values, got 2",
        ),
        (
            vec!["rot", "euler-ZYX", "--to", "quat"],
            "10 20 30\n1 2 nan\n",
            "stdin line 2",
        ),
        (
            vec!["rot", "euler-QYX", "1", "2", "3", "--to", "quat"],
            "",
            "unknown representation",
        ),
        (
            vec!["rot", "quat", "0", "0", "0", "0", "--to", "matrix"],
            "",
            "zero length",
        ),
        (
            vec![
                "rot",
                "quat",
                "1",
                "0",
                "0",
                "0",
                "--to",
                "matrix",
                "--degrees",
            ],
            "",
            "'--degrees'",
        ),
    ] {
        let output = ossa(&args, stdin);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        assert!(
            output.stdout.is_empty(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stdout)
        );
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(stderr.trim_end().lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn human_readable_output_without_json() {
    let output = ossa(
        &["rot", "quat", "1", "0", "0", "0", "--to", "euler-zxz"],
        "",
    );
    assert!(output.status.success());
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.contains("quat (w x y z)") && text.contains("euler-zxz (deg)"),
        "{text}"
    );
    assert!(serde_json::from_str::<serde_json::Value>(&text).is_err());
}
