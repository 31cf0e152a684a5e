//! Every panel of the editor through the one contract, [`Panel::ui`]: each is drawn alone in a
//! kittest harness over the humanoid (knee_l selected, a keyed clip), draws without panicking,
//! exposes its accessible labels, and answers a click with a command instead of changing
//! anything itself.

use super::ui_support;

use crate::app::command::Command;
use crate::app::panels::animation::AnimationPanels;
use crate::app::panels::bone_tree::BoneTree;
use crate::app::panels::coordinates::CoordinatesPanel;
use crate::app::panels::dialogs::{RecoverModal, UnsavedChangesModal};
use crate::app::panels::dope_sheet::DopeSheetState;
use crate::app::panels::menu_bar::MenuBar;
use crate::app::panels::notifications::{Level, Notifications};
use crate::app::panels::paste_pose::PastePoseWindow;
use crate::app::panels::path_prompt::{PathPrompt, PathPromptWindow, PathPurpose};
use crate::app::panels::shortcuts_help::ShortcutsHelp;
use crate::app::panels::status_bar::StatusBar;
use crate::app::panels::timeline::TimelineState;
use crate::app::panels::{Panel, ViewContext};
use crate::app::state::Preferences;
use crate::app::viewport::ViewportState;
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::Affine3A;
use ossa_model::animation::{AnimationEdit, KeyMode};
use ossa_model::edit::{EditCommand, Editor};
use ossa_model::fk;

/// The IK panel is a view onto the viewport's IK state; this owns that state for the walk.
#[derive(Default)]
struct IkPanelOfViewport(ViewportState);

impl Panel for IkPanelOfViewport {
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        self.0.ik_panel().ui(ui, view, out);
    }
}

/// What every panel reads: the humanoid with a clip keyed at 0 s, knee_l selected.
struct Scene {
    editor: Editor,
    prefs: Preferences,
    world_from_bone: Vec<Affine3A>,
    selection: usize,
}

fn scene() -> Scene {
    let doc = ossa_io::load_document("builtin:humanoid").expect("the built-in humanoid");
    let selection = doc.skeleton.bone_index("knee_l").expect("knee_l");
    let mut editor = Editor::new(doc, None);
    let dofs = (0..editor.document().pose.len()).collect();
    let key = EditCommand::Animation(AnimationEdit::InsertKeys {
        time: 0.0,
        dofs,
        mode: KeyMode::Nearest,
    });
    assert_eq!(editor.apply(key), Ok(true), "the pose is keyed");
    let doc = editor.document();
    let world_from_bone = fk::world_transforms(&doc.skeleton, &doc.pose);
    Scene {
        editor,
        prefs: Preferences::default(),
        world_from_bone,
        selection,
    }
}

/// A harness drawing `panel` alone over the scene; the commands it pushed are kept beside it.
type PanelHarness = Harness<'static, (Box<dyn Panel>, Scene, Vec<Command>)>;

fn harness(panel: Box<dyn Panel>) -> PanelHarness {
    Harness::builder()
        .with_size(ui_support::SIZE)
        .with_max_steps(16)
        .build_ui_state(
            |ui, (panel, scene, out): &mut (Box<dyn Panel>, Scene, Vec<Command>)| {
                let view = ViewContext {
                    selection: Some(scene.selection),
                    ..ViewContext::new(&scene.editor, &scene.prefs, &scene.world_from_bone)
                };
                panel.ui(ui, &view, out);
            },
            (panel, scene(), Vec::new()),
        )
}

/// A panel under a name, with accessible labels it must expose.
type Walked = (&'static str, Box<dyn Panel>, &'static [&'static str]);

/// Every docked panel and the viewport.
fn docked_panels() -> Vec<Walked> {
    vec![
        (
            "menu bar",
            Box::new(MenuBar),
            &["File", "Edit", "View", "Rig", "Help"],
        ),
        (
            "status bar",
            Box::new(StatusBar),
            &["selected: knee_l", "1 undo steps"],
        ),
        ("bone tree", Box::new(BoneTree), &["Bones", "hip", "knee_l"]),
        (
            "coordinates",
            Box::<CoordinatesPanel>::default(),
            &["filter", "Reset pose", "hip coordinates", "hip.tx"],
        ),
        (
            "IK",
            Box::<IkPanelOfViewport>::default(),
            &["IK solver", "Lock root"],
        ),
        (
            "viewport",
            Box::<ViewportState>::default(),
            &["View", "In front", "Trail"],
        ),
        (
            "animation",
            Box::<AnimationPanels>::default(),
            &["play", "insert key", "scrubber", "Curves", "Dope sheet"],
        ),
        (
            "timeline",
            Box::<TimelineState>::default(),
            &["play", "next key", "loop"],
        ),
        (
            "dope sheet",
            Box::<DopeSheetState>::default(),
            &["dope sheet summary", "dope sheet knee_l"],
        ),
    ]
}

/// Every window, toast and modal question (open).
fn windows() -> Vec<Walked> {
    let mut notifications = Notifications::default();
    notifications.push(Level::Info, "Saved the rig", 0.0);
    let prompt = PathPrompt::new(PathPurpose::Open, String::new(), None);
    let recover = RecoverModal {
        name: "rig".into(),
        file: None,
        age: Some("3 minutes ago".into()),
    };
    vec![
        (
            "keyboard shortcuts",
            Box::new(ShortcutsHelp { open: true }),
            &["Keyboard shortcuts", "Frame the whole rig"],
        ),
        (
            "paste pose",
            Box::new(PastePoseWindow {
                text: Some(String::new()),
            }),
            &["Paste pose", "pose json"],
        ),
        (
            "path field",
            Box::new(PathPromptWindow {
                prompt: Some(prompt),
            }),
            &["Open file", "file path", "humanoid"],
        ),
        (
            "notifications",
            Box::new(notifications),
            &["Info", "Saved the rig"],
        ),
        (
            "unsaved changes",
            Box::new(UnsavedChangesModal::default()),
            &["Save", "Don't save", "Cancel"],
        ),
        (
            "recover",
            Box::new(recover),
            &["Recover", "Discard", "Later"],
        ),
    ]
}

#[test]
fn every_panel_draws_over_the_humanoid_and_exposes_its_labels() {
    for (name, panel, labels) in docked_panels().into_iter().chain(windows()) {
        let mut h = harness(panel);
        h.run();
        for label in labels {
            assert!(
                h.query_all_by_label(label).next().is_some(),
                "the {name} panel shows \"{label}\""
            );
        }
        assert!(
            h.state().2.iter().all(|c| !matches!(c, Command::Edit(_))),
            "the {name} panel changes nothing by drawing: {:?}",
            h.state().2
        );
    }
}

#[test]
fn clicks_become_commands() {
    for (panel, label, expected) in [
        (
            Box::<TimelineState>::default() as Box<dyn Panel>,
            "play",
            Command::PlayPause,
        ),
        (Box::new(BoneTree), "hip", Command::Select(Some(0))),
        (
            Box::new(UnsavedChangesModal::default()),
            "Don't save",
            Command::CloseWithoutSaving,
        ),
        (
            Box::<DopeSheetState>::default(),
            "dope sheet knee_l",
            Command::Select(Some(scene().selection)),
        ),
    ] {
        let mut h = harness(panel);
        h.run();
        h.get_by_label(label).click();
        h.run();
        assert!(
            h.state().2.contains(&expected),
            "a click on \"{label}\" pushes {expected:?}: {:?}",
            h.state().2
        );
    }
}
