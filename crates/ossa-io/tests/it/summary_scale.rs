//! Issue 23 item 27 (io): a BVH document's motion is listed among its animations, and a
//! scale whose result is not a usable size is refused with a typed error.

use std::path::Path;

use ossa_io::scale::{ScaleError, scaled};
use ossa_io::summary::{AnimationKind, animations};

fn shared(rel: &str) -> String {
    format!("{}/../../../shared/data/{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_bvh_motion_is_listed_with_its_frames_and_frame_time() {
    let path = shared("bvh/cmu_131_01.bvh");
    let text = std::fs::read_to_string(&path).unwrap();
    // The file's own header, read independently of the importer.
    let line = |key: &str| {
        text.lines()
            .find_map(|l| l.trim().strip_prefix(key).map(|v| v.trim().to_string()))
            .unwrap()
    };
    let frames: usize = line("Frames:").parse().unwrap();
    let frame_time: f64 = line("Frame Time:").parse().unwrap();
    let doc = ossa_io::bvh::load(Path::new(&path)).unwrap();
    let list = animations(&doc);
    assert_eq!(list.len(), 1, "{list:?}");
    let a = &list[0];
    assert_eq!(a.kind, AnimationKind::Clip);
    assert_eq!(a.frames, Some(frames));
    assert!((a.frame_time.unwrap() - frame_time).abs() < 1e-9);
    assert!((a.duration - (frames - 1) as f64 * frame_time).abs() < 1e-6);
    assert!(a.channels > 0);
    let json = serde_json::to_value(a).unwrap();
    assert_eq!(json["kind"], "clip");
    assert_eq!(json["frames"], frames);
}

#[test]
fn the_fox_lists_its_imported_animations_and_no_clip() {
    let doc = ossa_io::gltf::load(Path::new(&shared("gltf/Fox.glb"))).unwrap();
    let list = animations(&doc);
    let names: Vec<&str> = list.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    assert!(
        list.iter()
            .all(|a| a.kind == AnimationKind::Imported && a.frames.is_none())
    );
}

#[test]
fn scales_whose_result_is_not_a_usable_size_are_refused() {
    let doc = ossa_io::builtin_document(ossa_model::rigs::Rig::Humanoid).unwrap();
    for bad in [1e-320, 0.0, -1.0, f64::NAN, f64::INFINITY, 1e-12, 1e12] {
        let err = scaled(&doc, bad).map(|_| ()).unwrap_err();
        assert!(matches!(err, ScaleError::Factor { .. }), "{bad}: {err}");
        assert!(err.to_string().contains("not a usable scale"), "{err}");
    }
    let ok = scaled(&doc, 100.0).unwrap();
    let hand = doc.skeleton.bone_index("hand_l").unwrap();
    let world = |d: &ossa_model::document::Document| {
        glam::Vec3::from(ossa_model::fk::world_transforms(&d.skeleton, &d.pose)[hand].translation)
    };
    assert!((world(&ok) - world(&doc) * 100.0).length() < 1e-3);
}
