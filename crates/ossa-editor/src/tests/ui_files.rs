//! Files through the editor's command path (no native dialog): broken files, save and reopen,
//! the path-field fallback, autosave recovery and the unsaved-changes question on close.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::AppConfig;
use crate::app::command::Command;
use eframe::egui;
use egui_kittest::kittest::Queryable;
use ossa_model::edit::EditCommand;
use ui_support::{dof, harness, humanoid, notices, temp_dir};

#[test]
fn opening_a_broken_file_shows_what_is_wrong_and_where_and_keeps_the_document() {
    let dir = temp_dir("broken");
    let broken = dir.join("broken.ossa");
    std::fs::write(
        &broken,
        "{\n  \"format\": \"ossa\",\n  \"version\": 1,\n  \"skeleton\": {\"bones\": [oops]}\n}\n",
    )
    .unwrap_or_default();
    let mut h = humanoid();
    let knee = dof(h.state(), "knee_l.angle");
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.5,
            clamp: true,
        }));
    h.run();
    let before = h.state().editor().document().clone();

    h.state_mut()
        .queue(Command::Open(broken.display().to_string()));
    h.run();
    assert_eq!(
        h.state().editor().document(),
        &before,
        "the document is unchanged"
    );
    let messages = notices(h.state());
    let message = messages
        .iter()
        .find(|m| m.contains("broken.ossa"))
        .unwrap_or_else(|| panic!("no error notification: {messages:?}"));
    assert!(message.contains("line 4"), "says where: {message}");
    assert!(
        h.query_by_label_contains("broken.ossa").is_some(),
        "the notification is on screen"
    );

    h.state_mut().queue(Command::Open(
        dir.join("missing.ossa").display().to_string(),
    ));
    h.run();
    assert!(
        notices(h.state())
            .iter()
            .any(|m| m.contains("missing.ossa") && m.contains("cannot read"))
    );
    assert_eq!(h.state().editor().document(), &before);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn save_then_reopen_gives_the_same_pose() {
    let dir = temp_dir("save");
    let path = dir.join("posed.ossa");
    let mut h = humanoid();
    ui_support::set_coordinates(
        &mut h,
        &[
            ("knee_l.angle", 0.9),
            ("shoulder_r.z", -0.6),
            ("hip.ty", 0.8),
            ("hip.y", 0.25),
        ],
    );
    let saved = h.state().editor().document().clone();
    assert!(h.state().editor().is_modified());
    h.state_mut().queue(Command::SaveAs(path.clone()));
    h.run();
    assert!(!h.state().editor().is_modified(), "saved");
    assert_eq!(h.state().editor().file(), Some(&path));
    assert_eq!(
        h.state().preferences().recent_files.first(),
        Some(&path.display().to_string())
    );

    let mut reopened = harness(AppConfig {
        open: Some(path.display().to_string()),
        ..Default::default()
    });
    reopened.run();
    assert_eq!(
        reopened.state().editor().document().pose,
        saved.pose,
        "the same q, bit for bit"
    );
    assert_eq!(
        reopened.state().editor().document().skeleton,
        saved.skeleton
    );
    assert!(!reopened.state().editor().is_modified());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn without_a_dialog_open_falls_back_to_a_path_field() {
    let dir = temp_dir("prompt");
    let path = dir.join("arm.ossa");
    let arm = ossa_io::load_document("builtin:arm").unwrap_or_else(|e| panic!("{e}"));
    ossa_io::project::save(&arm, &path).unwrap_or_else(|e| panic!("{e}"));
    let mut h = humanoid();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.run();
    h.get_by_label("file path").click();
    h.run();
    h.get_by_label("file path")
        .type_text(&path.display().to_string());
    h.run();
    h.get_by_label("Open").click();
    h.run();
    assert_eq!(h.state().editor().document().name, "arm");
    assert_eq!(h.state().editor().file(), Some(&path));
    // Undo brings the humanoid back (opening is an undoable step).
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.run();
    assert_eq!(h.state().editor().document().name, "humanoid");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn autosaved_work_is_offered_for_recovery_after_a_crash() {
    let dir = temp_dir("autosave");
    let autosave = dir.join("autosave.ossa");
    let config = AppConfig {
        autosave_path: Some(autosave.clone()),
        ..Default::default()
    };
    let mut h = harness(config.clone());
    let knee = dof(h.state(), "knee_r.angle");
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 1.1,
            clamp: true,
        }));
    h.run();
    let edited = h.state().editor().document().clone();
    // A minute of egui time passes: the autosave is written.
    let t = h.ctx.input(|i| i.time);
    h.input_mut().time = Some(t + 61.0);
    h.step();
    h.input_mut().time = Some(t + 122.0);
    h.step();
    assert!(autosave.exists(), "autosave written after a minute");
    drop(h); // the session "crashes": no clean exit

    let mut h = harness(config.clone());
    h.run();
    assert!(h.state().recovery_pending());
    assert_eq!(
        h.state().editor().document().pose,
        h.state().editor().document().skeleton.rest_pose(),
        "not yet recovered"
    );
    h.get_by_label("Recover").click();
    h.run();
    assert_eq!(
        h.state().editor().document().pose,
        edited.pose,
        "the work is back"
    );
    assert!(
        h.state().editor().is_modified(),
        "recovered work is unsaved"
    );
    assert!(!h.state().recovery_pending());

    // Discarding deletes the autosave.
    drop(h);
    let mut h = harness(config);
    h.run();
    h.get_by_label("Discard").click();
    h.run();
    assert!(!autosave.exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn closing_with_unsaved_changes_asks_first() {
    let mut h = humanoid();
    let close = |h: &mut egui_kittest::Harness<'static, crate::app::OssaApp>| {
        h.input_mut()
            .viewports
            .entry(egui::ViewportId::ROOT)
            .or_default()
            .events
            .push(egui::ViewportEvent::Close);
        h.step();
    };
    let sent = |h: &egui_kittest::Harness<'static, crate::app::OssaApp>,
                wanted: egui::ViewportCommand| {
        h.output()
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| v.commands.contains(&wanted))
    };
    close(&mut h);
    assert!(
        !sent(&h, egui::ViewportCommand::CancelClose),
        "nothing to save: the window may close"
    );

    let knee = dof(h.state(), "knee_l.angle");
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.4,
            clamp: true,
        }));
    h.run();
    close(&mut h);
    assert!(
        sent(&h, egui::ViewportCommand::CancelClose),
        "unsaved changes: the close is held back"
    );
    h.run();
    assert!(
        h.query_by_label("Unsaved changes").is_some(),
        "and the question is asked"
    );
    h.get_by_label("Cancel").click();
    h.run();
    assert!(h.query_by_label("Unsaved changes").is_none());
    close(&mut h);
    h.run();
    h.get_by_label("Don't save").click();
    h.step();
    assert!(
        sent(&h, egui::ViewportCommand::Close),
        "the window closes without saving"
    );
}

/// A file dropped onto the window, as the windowing backend hands it to egui.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }

    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn dropping_a_file_on_the_window_opens_it() {
    let dir = temp_dir("drop");
    let path = dir.join("tentacle.ossa");
    let tentacle = ossa_io::load_document("builtin:tentacle").unwrap_or_else(|e| panic!("{e}"));
    ossa_io::project::save(&tentacle, &path).unwrap_or_else(|e| panic!("{e}"));
    let mut h = humanoid();
    h.input_mut()
        .dropped_files
        .push(std::sync::Arc::new(Dropped(path.clone())));
    h.run();
    assert_eq!(h.state().editor().document().name, "tentacle");
    assert_eq!(h.state().editor().file(), Some(&path));
    assert!(
        h.query_by_label("seg03.qw").is_some(),
        "the tentacle's quaternion coordinates are shown"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn file_export_writes_gltf_and_bvh_through_the_path_field_and_refuses_other_types() {
    let dir = temp_dir("export");
    let mut h = humanoid();
    // The menu item opens the path field (no native dialog in tests), starting with a .glb name.
    h.get_by_label("File").click();
    h.run_steps(3);
    h.get_by_label("Export glTF / BVH…").click();
    h.run();
    let glb = dir.join("humanoid.glb");
    h.get_by_label("file path").click();
    h.run();
    let suggested = h.get_by_label("file path").value().unwrap_or_default();
    assert!(suggested.ends_with("humanoid.glb"), "{suggested}");
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_label("file path")
        .type_text(&glb.display().to_string());
    h.run();
    h.get_by_label("Export").click();
    h.run();
    let back = ossa_io::load_document(&glb.display().to_string())
        .unwrap_or_else(|e| panic!("the exported glTF opens: {e}"));
    let skeleton = &h.state().editor().document().skeleton;
    assert!(
        skeleton
            .bones()
            .iter()
            .all(|b| back.skeleton.bone_index(&b.name).is_some()),
        "every bone is in the glTF (which also has a node for the mesh)"
    );
    assert!(!back.meshes.is_empty(), "the body goes with it");
    // Straight through the action: BVH, then a type that is not exported.
    let bvh = dir.join("humanoid.bvh");
    h.state_mut().queue(Command::Export(bvh.clone()));
    h.run();
    let back = ossa_io::load_document(&bvh.display().to_string())
        .unwrap_or_else(|e| panic!("the exported BVH opens: {e}"));
    assert_eq!(back.skeleton.len(), 21);
    let txt = dir.join("humanoid.txt");
    h.state_mut().queue(Command::Export(txt.clone()));
    h.run();
    assert!(!txt.exists());
    let said = notices(h.state());
    assert!(
        said.iter()
            .any(|n| n.contains("Exported") && n.contains("humanoid.bvh")),
        "{said:?}"
    );
    assert!(
        said.iter()
            .any(|n| n.contains("choose .glb, .gltf or .bvh")),
        "{said:?}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn opening_a_project_whose_meshes_are_gone_warns_and_opens_the_rig() {
    let dir = temp_dir("meshes-gone");
    let path = dir.join("gone.ossa");
    let mut doc = ossa_io::load_document("builtin:humanoid").expect("built in");
    doc.mesh_source = Some(dir.join("body.glb").display().to_string());
    ossa_io::project::save(&doc, &path).expect("saves");
    let mut h = humanoid();
    h.state_mut()
        .queue(Command::Open(path.display().to_string()));
    h.run();
    assert_eq!(
        h.state().editor().document().skeleton,
        doc.skeleton,
        "the rig opened"
    );
    assert!(h.state().editor().document().meshes.is_empty());
    let messages = notices(h.state());
    let warned = |messages: &[String]| {
        messages
            .iter()
            .any(|m| m.contains("body.glb") && m.contains("opened without them"))
    };
    assert!(warned(&messages), "{messages:?}");
    // The same when the file is given on the command line.
    let mut started = harness(AppConfig {
        open: Some(path.display().to_string()),
        ..Default::default()
    });
    started.run();
    let messages = notices(started.state());
    assert!(warned(&messages), "{messages:?}");
    let _ = std::fs::remove_dir_all(dir);
}
