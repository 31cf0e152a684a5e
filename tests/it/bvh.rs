//! BVH import: the shared test file's hierarchy, channels and frames, FK against a hand
//! computation, the CLI's `--frame`, and broken files refused with the line named.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Mat3, Vec3};
use ossa_io::bvh;
use ossa_model::fk::world_transforms;
use ossa_model::joint::{Chart, Joint};

fn path() -> String {
    ossa_test_support::shared_data("bvh/test_simple.bvh")
}

fn text() -> String {
    std::fs::read_to_string(path()).unwrap_or_else(|e| panic!("{}: {e}", path()))
}

#[test]
fn test_simple_imports_two_joints_and_two_frames() {
    let doc = ossa_io::load_document(&path()).unwrap_or_else(|e| panic!("{e}"));
    let s = &doc.skeleton;
    let names: Vec<&str> = s.bones().iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["Base", "End"]);
    let order_zxy = ossa_model::rotation::EulerOrder::ZXY;
    assert_eq!(
        s.bones()[0].joint,
        Joint::Free {
            chart: Chart::Euler { order: order_zxy }
        }
    );
    assert!(
        matches!(s.bones()[1].joint, Joint::Ball { chart: Chart::Euler { order }, .. } if order == order_zxy)
    );
    assert_eq!(s.bones()[1].parent, Some(0));
    assert_eq!(s.bones()[1].offset, Vec3::new(0.0, 0.0, 15.0));
    assert_eq!(s.bones()[1].tail, Vec3::new(0.0, 0.0, 30.0), "End Site");
    assert_eq!(s.bones()[0].tail, Vec3::new(0.0, 0.0, 15.0), "first child");
    assert_eq!(s.effectors(), &[1]);
    let dof_names: Vec<&str> = s.layout().dofs().iter().map(|d| d.name.as_str()).collect();
    assert_eq!(
        dof_names,
        [
            "Base.tx", "Base.ty", "Base.tz", "Base.z", "Base.x", "Base.y", "End.z", "End.x",
            "End.y"
        ]
    );
    let clip = doc.clip.as_ref().unwrap_or_else(|| panic!("a clip"));
    assert!((clip.frame_rate - 30.0).abs() < 1e-6);
    assert!((clip.duration - 0.033333333).abs() < 1e-12);
    for (d, name) in dof_names.iter().enumerate().take(9) {
        assert_eq!(clip.curve(d).map(|c| c.len()), Some(2), "{name}");
    }
    // Frame 1: every channel is 1 (positions in file units, rotations 1° → radians).
    let q = clip.sample(&doc.pose, clip.time_of_frame(1));
    assert_eq!(&q[..3], &[1.0, 1.0, 1.0]);
    for v in &q[3..] {
        assert_eq!(*v, 1f64.to_radians());
    }
}

#[test]
fn fk_of_frame_1_matches_a_hand_computation() {
    let doc = ossa_io::load_document(&path()).unwrap_or_else(|e| panic!("{e}"));
    let clip = doc.clip.as_ref().unwrap_or_else(|| panic!("a clip"));
    let q = clip.sample(&doc.pose, clip.time_of_frame(1));
    let world = world_transforms(&doc.skeleton, &q);
    // BVH: v_parent = T(offset + position) · Rz(z) · Rx(x) · Ry(y) · v, channel order Z X Y.
    let a = 1f32.to_radians();
    let r = Mat3::from_rotation_z(a) * Mat3::from_rotation_x(a) * Mat3::from_rotation_y(a);
    let base = Vec3::new(1.0, 1.0, 1.0);
    let end = base + r * Vec3::new(0.0, 0.0, 15.0);
    let tip = end + r * r * Vec3::new(0.0, 0.0, 30.0);
    assert!(
        world[0].translation.abs_diff_eq(base.into(), 1e-5),
        "{:?}",
        world[0].translation
    );
    assert!(Mat3::from(world[0].matrix3).abs_diff_eq(r, 1e-6));
    assert!(
        world[1].translation.abs_diff_eq(end.into(), 1e-5),
        "{:?} vs {end:?}",
        world[1].translation
    );
    let tip_fk = world[1].transform_point3(doc.skeleton.bones()[1].tail);
    assert!(tip_fk.abs_diff_eq(tip, 1e-4), "{tip_fk:?} vs {tip:?}");
    // Frame 0 is the rest pose: everything along +Z.
    let q0 = clip.sample(&doc.pose, 0.0);
    let w0 = world_transforms(&doc.skeleton, &q0);
    assert_eq!(Vec3::from(w0[1].translation), Vec3::new(0.0, 0.0, 15.0));
}

fn run_cli(args: &[&str]) -> Result<String, ossa_cli::CliError> {
    let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    let mut out = Vec::new();
    ossa_cli::run(&args, &mut std::io::empty(), &mut out)?;
    Ok(String::from_utf8_lossy(&out).into_owned())
}

#[test]
fn the_cli_samples_frames() {
    let p = path();
    let text = run_cli(&["fk", &p, "--frame", "1", "--json"]).unwrap_or_else(|e| panic!("{e}"));
    let json: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    let world = &json["bones"][0]["world"];
    assert_eq!(
        [world[12].as_f64(), world[13].as_f64(), world[14].as_f64()],
        [Some(1.0), Some(1.0), Some(1.0)]
    );
    let err = run_cli(&["fk", &p, "--frame", "2"]);
    assert!(
        matches!(
            err,
            Err(ossa_cli::CliError::Input {
                error: ossa_cli::InputError::FrameOutOfRange { frame: 2, last: 1 },
                ..
            })
        ),
        "{err:?}"
    );
}

fn error_of(text: &str) -> String {
    match bvh::parse(text, "broken.bvh", "broken") {
        Ok(_) => String::from("no error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn broken_files_name_the_line() {
    let good = text();
    // Truncated in the last frame (line 20 holds frame 2).
    let cut = good
        .trim_end()
        .rsplit_once(' ')
        .map(|(head, _)| head.rsplit_once(' ').map_or(head, |h| h.0))
        .unwrap_or("")
        .to_string();
    let e = error_of(&cut);
    assert!(
        e.starts_with("broken.bvh: line 20:") && e.contains("frame 2 of 2"),
        "{e}"
    );
    // Truncated inside the hierarchy.
    let head: String = good.lines().take(9).collect::<Vec<_>>().join("\n");
    let e = error_of(&head);
    assert!(e.contains("line 9") && e.contains("ends"), "{e}");
    // A bad number.
    let e = error_of(&good.replace("OFFSET 0.0 0.0 15.0", "OFFSET 0.0 zero 15.0"));
    assert!(e.contains("line 8") && e.contains("'zero'"), "{e}");
    // An unknown channel, and a frame count that does not match the data.
    let e = error_of(&good.replace("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"));
    assert!(e.contains("line 9") && e.contains("Wrotation"), "{e}");
    let e = error_of(&good.replace("Frames: 2", "Frames: 1"));
    assert!(e.contains("line 20") && e.contains("more values"), "{e}");
    assert!(error_of("").contains("line 1"));
}
