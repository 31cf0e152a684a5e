//! The built-in rigs under `assets/` are exactly what the code in `model::rigs` makes.
//! Run with `OSSA_REGENERATE=1` to rewrite them after changing a rig.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use ossa_io::{builtin_document, project};
use ossa_model::document::Document;
use ossa_model::ik::{HoldKind, HoldTarget};
use ossa_model::rigs::Rig;

#[test]
fn assets_match_the_rig_code() {
    let regenerate = std::env::var("OSSA_REGENERATE").is_ok_and(|v| v == "1");
    for rig in Rig::ALL {
        let name = rig.name();
        let made = Document::new(name, rig.skeleton());
        let text = project::to_string(&made) + "\n";
        let path = ossa_test_support::repo_path(&format!("assets/{name}.ossa"));
        if regenerate {
            std::fs::write(&path, &text).expect("write asset");
            continue;
        }
        let stored = std::fs::read_to_string(&path).expect("asset exists");
        assert_eq!(
            stored, text,
            "assets/{name}.ossa is stale: run OSSA_REGENERATE=1 cargo test -p ossa-io --test it assets"
        );
        let loaded = builtin_document(rig).expect("builtin parses");
        assert_eq!(loaded, made, "builtin:{name} loads to the same document");
    }
}

#[test]
fn project_round_trip_is_exact() {
    for rig in Rig::ALL {
        let mut doc = builtin_document(rig).expect("builtin");
        // A non-rest pose and a pin must survive too.
        for (i, v) in doc.pose.iter_mut().enumerate() {
            *v += 0.01 * (i as f64 % 3.0);
        }
        ossa_model::dofs::enforce_limits(
            doc.skeleton.layout(),
            doc.skeleton.bones(),
            &mut doc.pose,
        );
        // A pin holds its bone where it is (the editor records that place with the pin).
        let pinned = doc.skeleton.len() - 1;
        doc.pins.push(pinned);
        let world = ossa_model::fk::world_transforms(&doc.skeleton, &doc.pose);
        doc.ik_layer.targets.push(HoldTarget::new(
            pinned,
            glam::Vec3::from(world[pinned].translation),
            HoldKind::Pin,
        ));
        let text = project::to_string(&doc);
        let again = project::parse(&text, "memory").expect("parses");
        assert_eq!(again, doc);
        assert_eq!(
            project::to_string(&again),
            text,
            "load → save is byte-identical"
        );
    }
}

#[test]
fn unknown_fields_are_tolerated_and_errors_name_the_place() {
    let doc = builtin_document(Rig::Arm).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&project::to_string(&doc)).unwrap();
    value["future_feature"] = serde_json::json!({"anything": [1, 2, 3]});
    value["skeleton"]["bones"][1]["future_bone_field"] = serde_json::json!(true);
    let loaded = project::parse(&value.to_string(), "future.ossa").expect("unknown fields ignored");
    assert_eq!(loaded.skeleton, doc.skeleton);

    let err = project::parse("{\"format\": \"ossa\", \"version\": 1,", "broken.ossa").unwrap_err();
    assert_eq!(err.file, "broken.ossa");
    assert!(err.message.contains("line 1"), "{}", err.message);

    value["skeleton"]["bones"][2]["parent"] = serde_json::json!(5);
    let err = project::parse(&value.to_string(), "cycle.ossa").unwrap_err();
    assert!(
        err.to_string().starts_with("cycle.ossa: skeleton: bone 2"),
        "{err}"
    );
}
