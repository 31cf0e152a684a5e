//! Issue 23 item 2 (files): a pin's `position_only` flag and held orientation survive the
//! project file; an older file's pins read as whole-transform pins.

use ossa_io::project::{parse, to_string};
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::ik::{HoldKind, HoldTarget};
use ossa_model::rigs;

fn pinned_humanoid() -> (Document, usize, usize) {
    let mut doc = Document::new("h", rigs::humanoid());
    let (l, r) = (
        doc.skeleton.bone_index("foot_l").unwrap(),
        doc.skeleton.bone_index("foot_r").unwrap(),
    );
    doc.pose[doc.skeleton.layout().index("foot_l.x").unwrap()] = 0.3;
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    doc.pins = vec![l, r];
    doc.ik_layer.targets = vec![
        HoldTarget::pin(l, world[l], false),
        HoldTarget::pin(r, world[r], true),
    ];
    (doc, l, r)
}

#[test]
fn position_only_and_the_held_orientation_round_trip() {
    let (doc, l, r) = pinned_humanoid();
    let text = to_string(&doc);
    assert!(text.contains("\"position_only\": true"), "{text}");
    assert!(text.contains("\"orientation\""));
    let back = parse(&text, "pins.ossa").unwrap();
    assert_eq!(back.ik_layer, doc.ik_layer);
    let find = |b| back.ik_layer.targets[back.ik_layer.find(b, HoldKind::Pin).unwrap()];
    assert!(!find(l).position_only() && find(l).orientation.is_some());
    assert!(find(r).position_only());
    assert_eq!(to_string(&back), text, "load → save is exact");
}

#[test]
fn an_older_files_pins_hold_the_whole_transform_the_opened_pose_gives() {
    let (doc, l, _) = pinned_humanoid();
    let text = to_string(&doc);
    // What an older version wrote: no orientation, no flag.
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut old = value.clone();
    for t in old["ik_targets"].as_array_mut().unwrap() {
        let t = t.as_object_mut().unwrap();
        t.remove("orientation");
        t.remove("position_only");
    }
    let back = parse(&old.to_string(), "old.ossa").unwrap();
    let world = fk::world_transforms(&back.skeleton, &back.pose);
    let (_, rotation, _) = world[l].to_scale_rotation_translation();
    for t in &back.ik_layer.targets {
        assert!(!t.position_only(), "older pins hold the whole transform");
    }
    let held = back.ik_layer.targets[back.ik_layer.find(l, HoldKind::Pin).unwrap()];
    let o = held.orientation.unwrap();
    assert!(o.dot(rotation).abs() > 1.0 - 1e-6, "{o} vs {rotation}");
    // A bad stored orientation is refused with its place.
    let mut bad = value;
    bad["ik_targets"][0]["orientation"] = serde_json::json!([0.0, 0.0, 0.0, 0.0]);
    let err = parse(&bad.to_string(), "bad.ossa").map(|_| ()).unwrap_err();
    assert!(err.to_string().contains("ik_targets[0]"), "{err}");
}
