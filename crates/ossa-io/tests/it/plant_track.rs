//! The plant track of a document: detect, add, delete and move plants, clean up, each undoable
//! and saved in the project file, on the CMU walk.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use ossa_model::edit::{EditCommand, Editor};
use ossa_model::mocap::{CleanupSettings, PlantSettings};
use ossa_model::plant_track::PlantEdit;

fn walk() -> ossa_model::document::Document {
    let path = ossa_test_support::shared_data("bvh/cmu_131_01.bvh");
    ossa_io::bvh::load(std::path::Path::new(&path)).unwrap()
}

fn plants(edit: PlantEdit) -> EditCommand {
    EditCommand::Plants(edit)
}

fn detected() -> Editor {
    let mut editor = Editor::new(walk(), None);
    assert!(
        editor
            .apply(plants(PlantEdit::Detect(PlantSettings::default())))
            .unwrap()
    );
    editor
}

#[test]
fn detect_finds_plants_on_both_feet_and_undo_clears_them() {
    let mut editor = detected();
    let track = &editor.document().plant_track;
    let sides: Vec<_> = track
        .feet
        .iter()
        .filter(|f| track.plants.iter().any(|p| p.foot == f.bone))
        .filter_map(|f| f.side)
        .collect();
    assert!(sides.contains(&ossa_model::mocap::Side::Left), "{track:?}");
    assert!(sides.contains(&ossa_model::mocap::Side::Right), "{track:?}");
    assert!(editor.undo());
    assert!(editor.document().plant_track.plants.is_empty());
    assert!(editor.redo());
    assert!(!editor.document().plant_track.plants.is_empty());
}

#[test]
fn move_add_delete_are_undoable_and_move_follows_the_position() {
    let mut editor = detected();
    let before = editor.document().plant_track.clone();
    let p = before.plants[0];
    let (start, end) = (p.start, p.end.saturating_sub(5).max(p.start));
    let set = PlantEdit::SetRange {
        index: 0,
        start,
        end,
    };
    assert!(editor.apply(plants(set)).unwrap());
    let moved = editor.document().plant_track.plants[0];
    assert_eq!((moved.start, moved.end), (start, end));
    assert!(editor.undo());
    assert_eq!(editor.document().plant_track, before);

    let free = (0..990)
        .find(|&f| before.plant_at(p.foot, f).is_none())
        .unwrap();
    let add = PlantEdit::Add {
        foot: p.foot,
        start: free,
        end: free,
    };
    assert!(editor.apply(plants(add)).unwrap());
    let track = &editor.document().plant_track;
    assert_eq!(track.plants.len(), before.plants.len() + 1);
    let i = track.plant_at(p.foot, free).unwrap();
    assert_eq!(track.plants[i].confidence, 1.0);
    let starts: Vec<_> = track.plants_of(p.foot).map(|(_, p)| p.start).collect();
    assert!(starts.windows(2).all(|w| w[0] <= w[1]), "{starts:?}");
    assert!(editor.apply(plants(PlantEdit::Delete(i))).unwrap());
    assert_eq!(editor.document().plant_track, before);
    assert!(editor.undo() && editor.undo());
    assert_eq!(editor.document().plant_track, before);

    let bad = PlantEdit::SetRange {
        index: 0,
        start: 10,
        end: 5,
    };
    assert!(editor.apply(plants(bad)).is_err());
    assert!(editor.apply(plants(PlantEdit::Delete(999))).is_err());
    assert_eq!(editor.document().plant_track, before);
}

#[test]
fn clean_makes_a_second_clip_keeps_the_original_and_undoes_in_one_step() {
    let mut editor = detected();
    let original = editor.document().clip.clone().unwrap();
    assert!(
        editor
            .apply(plants(PlantEdit::Clean(CleanupSettings::default())))
            .unwrap()
    );
    let doc = editor.document();
    let cleaned = doc.clip.as_ref().unwrap();
    assert_ne!(cleaned, &original);
    assert_eq!(doc.plant_track.original.as_ref(), Some(&original));
    let unkeyed = ossa_model::animation::unkeyed_changes(cleaned, &doc.pose, doc.time);
    assert!(
        unkeyed.is_empty(),
        "the pose shows the cleaned clip: {unkeyed:?}"
    );
    let report = doc.plant_track.report.as_ref().unwrap();
    assert!(
        report.after.drift_max < report.before.drift_max,
        "{report:?}"
    );
    // Cleaning again starts from the original, not from the cleaned clip.
    let again = editor.document().clone();
    editor
        .apply(plants(PlantEdit::Clean(CleanupSettings::default())))
        .unwrap();
    assert_eq!(
        editor.document().plant_track.original,
        again.plant_track.original
    );
    assert!(editor.undo() && editor.undo());
    assert_eq!(editor.document().clip.as_ref(), Some(&original));
    assert!(editor.document().plant_track.original.is_none());
}

#[test]
fn project_round_trip_keeps_plants_and_cleanup_and_old_files_load() {
    let mut editor = detected();
    let p = editor.document().plant_track.plants[0];
    let add = PlantEdit::SetRange {
        index: 0,
        start: p.start,
        end: p.start + 1,
    };
    editor.apply(plants(add)).unwrap();
    editor
        .apply(plants(PlantEdit::Clean(CleanupSettings::default())))
        .unwrap();
    let doc = editor.document();
    let text = ossa_io::project::to_string(doc);
    let back = ossa_io::project::parse(&text, "test.ossa").unwrap();
    let (a, b) = (&doc.plant_track, &back.plant_track);
    assert_eq!(a.feet, b.feet);
    assert_eq!(a.plants, b.plants);
    assert_eq!(a.report, b.report);
    assert!(b.original.is_some());
    let plants_of =
        |t: &str| serde_json::from_str::<serde_json::Value>(t).unwrap()["plants"].clone();
    assert!(plants_of(&ossa_io::project::to_string(&back)) == plants_of(&text));

    let mut old: serde_json::Value = serde_json::from_str(&text).unwrap();
    old.as_object_mut().unwrap().remove("plants");
    let old = ossa_io::project::parse(&old.to_string(), "old.ossa").unwrap();
    assert!(old.plant_track.is_empty());

    let mut bad: serde_json::Value = serde_json::from_str(&text).unwrap();
    bad["plants"]["plants"][0]["foot"] = "NoSuchToe".into();
    let e = ossa_io::project::parse(&bad.to_string(), "bad.ossa").unwrap_err();
    assert!(e.to_string().contains("NoSuchToe"), "{e}");
}

#[test]
fn detect_on_chosen_joints_refuses_a_bone_that_is_not_there_and_keeps_the_plants() {
    let mut editor = detected();
    let before = editor.document().plant_track.clone();
    let bones = editor.document().skeleton.len();
    let refused = editor.apply(plants(PlantEdit::DetectOn {
        bones: vec![bones + 7],
        settings: PlantSettings::default(),
    }));
    let message = refused.unwrap_err().to_string();
    assert!(
        message.contains(&format!("no bone {}", bones + 7)),
        "{message}"
    );
    assert_eq!(editor.document().plant_track, before, "nothing lost");
    let toe = editor.document().skeleton.bone_index("LeftToe").unwrap();
    editor
        .apply(plants(PlantEdit::DetectOn {
            bones: vec![toe],
            settings: PlantSettings::default(),
        }))
        .unwrap();
    let track = &editor.document().plant_track;
    assert_eq!(track.feet.len(), 1);
    assert!(!track.plants.is_empty() && track.plants.iter().all(|p| p.foot == toe));
    editor.undo();
    assert_eq!(editor.document().plant_track, before, "one undo step");
}
