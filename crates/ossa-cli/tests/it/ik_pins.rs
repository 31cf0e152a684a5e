//! Issue 23 item 2 (CLI): `--pin` holds the bone's whole transform, `--pin-position` only its
//! origin.

use serde_json::Value;

/// `ossa ik builtin:humanoid --target hip=0,0.7,0 PINS --free-root --json`.
fn crouch(pins: &[&str]) -> Value {
    let mut args: Vec<String> = ["ik", "builtin:humanoid", "--target", "hip=0,0.7,0"]
        .iter()
        .map(|s| (*s).to_string())
        .collect();
    args.extend(pins.iter().map(|s| (*s).to_string()));
    args.extend(["--free-root".to_string(), "--json".to_string()]);
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out).unwrap();
    serde_json::from_slice(&out).unwrap()
}

#[test]
fn pinned_feet_keep_their_orientation_and_position_only_pins_turn() {
    let whole = crouch(&["--pin", "foot_l", "--pin", "foot_r"]);
    for foot in ["foot_l", "foot_r"] {
        let angle = whole["pin_angles"][foot].as_f64().unwrap().to_degrees();
        assert!(angle < 0.5, "{foot} turned {angle}°: {whole}");
        assert!(whole["pins"][foot].as_f64().unwrap() < 1e-3);
    }
    let loose = crouch(&["--pin-position", "foot_l", "--pin-position", "foot_r"]);
    assert!(loose["pins"]["foot_l"].as_f64().unwrap() < 1e-3);
    // Position-only pins report no angle: the feet turn with the shins (about 40°, the 54.5° of
    // the issue was this behaviour), which the pose shows.
    assert_eq!(loose["pin_angles"]["foot_l"].as_f64(), Some(0.0));
    let q = |v: &Value, d: &str| v["pose"]["dofs"][d].as_f64().unwrap();
    let turned = (q(&loose, "foot_l.x") - q(&whole, "foot_l.x"))
        .abs()
        .to_degrees();
    assert!(turned > 10.0, "the ankle differs by only {turned}°");
}
