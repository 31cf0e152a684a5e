//! Posing gaps found by using the editor: a dragged pole handle is a document edit (undone,
//! saved and reloaded), the IK layer shows over q(t) after key, slider and weight edits too,
//! pasted keys become the selection, and a key just below the curve plot's top edge is picked.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::command::Command;
use crate::app::{AppConfig, OssaApp};
use eframe::egui::{self, Key, Modifiers, Pos2};
use egui_kittest::Harness;
use glam::Vec3;
use ossa_model::animation::{AnimationEdit, KeyMode};
use ossa_model::edit::{EditCommand, LayerEdit};
use ui_support::{bone, dof, drag, primary_button as button, screen_of};

fn started() -> Harness<'static, OssaApp> {
    ui_support::started_without_side_panels()
}

fn click_at(h: &mut Harness<'static, OssaApp>, at: Pos2, modifiers: Modifiers) {
    h.hover_at(at);
    h.run();
    for pressed in [true, false] {
        button(h, at, pressed, modifiers);
        h.run();
    }
}

fn edit(h: &mut Harness<'static, OssaApp>, command: EditCommand) {
    h.state_mut().queue(Command::Edit(command));
    h.run();
}

#[test]
fn a_dragged_pole_is_one_undo_step_and_is_saved_and_reloaded_with_the_project() {
    let mut h = started();
    let hand = bone(h.state(), "hand_l");
    let elbow = dof(h.state(), "elbow_l.angle");
    let mut pose = h.state().editor().document().pose.clone();
    pose[elbow] = 0.7;
    edit(
        &mut h,
        EditCommand::SetPose {
            pose,
            label: "bend".into(),
        },
    );
    h.state_mut().queue(Command::Select(Some(hand)));
    h.run();
    let (_, at, placed) = ui_support::pole_handle(h.state(), hand);
    assert!(!placed);
    let pose_before = h.state().editor().document().pose.clone();
    let steps = h.state().editor().undo_len();
    let from = screen_of(h.state(), at);
    drag(&mut h, from, from + egui::vec2(0.0, 120.0), 10);
    let doc = h.state().editor().document();
    let placed = doc
        .ik_layer
        .pole(hand)
        .expect("the document holds the dragged pole");
    assert!(placed.y < at.y - 0.05, "dragged down: {at} → {placed}");
    assert_eq!(h.state().editor().undo_len(), steps + 1, "one undo step");
    let pose_after = doc.pose.clone();

    h.state_mut().queue(Command::Undo);
    h.run();
    let doc = h.state().editor().document();
    assert_eq!(doc.ik_layer.pole(hand), None, "undo removes the pole");
    assert_eq!(doc.pose, pose_before, "and the swing");
    h.state_mut().queue(Command::Redo);
    h.run();
    assert_eq!(
        h.state().editor().document().ik_layer.pole(hand),
        Some(placed)
    );

    let path = ui_support::temp_dir("pole").join("pole.ossa");
    h.state_mut().queue(Command::SaveAs(path.clone()));
    h.run();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("limb_poles"), "{text}");
    let mut reopened = ui_support::harness(AppConfig {
        open: Some(path.display().to_string()),
        ..Default::default()
    });
    reopened.run();
    let doc = reopened.state().editor().document();
    assert_eq!(doc.ik_layer.pole(hand), Some(placed), "reloaded");
    assert_eq!(doc.pose, pose_after);
}

fn set_time(h: &mut Harness<'static, OssaApp>, time: f64) {
    edit(h, EditCommand::Animation(AnimationEdit::SetTime { time }));
}

/// World origin of bone `b` in the document's shown pose.
fn shown_at(app: &OssaApp, b: usize) -> Vec3 {
    let doc = app.editor().document();
    Vec3::from(ossa_model::fk::world_transforms(&doc.skeleton, &doc.pose)[b].translation)
}

/// The humanoid with the hip keyed at rest (0 s) and 10 cm lower (1 s), the left foot pinned
/// at 0 s; shown at 0.5 s. Returns the harness, the hip's height coordinate, the foot and its
/// pin's place.
fn bobbing_hip_with_a_pinned_foot() -> (Harness<'static, OssaApp>, usize, usize, Vec3) {
    let mut h = ui_support::humanoid();
    h.run();
    let hip = dof(h.state(), "hip.ty");
    let foot = bone(h.state(), "foot_l");
    let rest = h.state().editor().document().pose[hip];
    for (time, dy) in [(0.0, 0.0), (1.0, -0.1)] {
        ui_support::set_coordinates(&mut h, &[("hip.ty", rest + dy)]);
        edit(
            &mut h,
            EditCommand::Animation(AnimationEdit::InsertKeys {
                time,
                dofs: vec![hip],
                mode: KeyMode::Nearest,
            }),
        );
    }
    set_time(&mut h, 0.0);
    edit(&mut h, EditCommand::TogglePin { bone: foot });
    let pin = h.state().editor().document().ik_layer.targets[0].at;
    set_time(&mut h, 0.5);
    assert!(shown_at(h.state(), foot).distance(pin) < 1e-3, "held");
    (h, hip, foot, pin)
}

#[test]
fn the_ik_layer_shows_again_after_slider_weight_and_key_edits_at_the_current_time() {
    let (mut h, hip, foot, pin) = bobbing_hip_with_a_pinned_foot();
    let hip_at = h.state().editor().document().pose[hip];
    // A slider edit of an unrelated joint, then half the weight: the foot sits halfway between
    // where the animation puts it (5 cm lower) and its pin.
    ui_support::set_coordinates(&mut h, &[("head.y", 0.3)]);
    edit(
        &mut h,
        EditCommand::IkLayer(LayerEdit::SetWeight {
            index: 0,
            weight: 0.5,
        }),
    );
    let half = shown_at(h.state(), foot);
    assert!(
        (pin.y - half.y - 0.025).abs() < 1e-3,
        "halfway: pin {pin}, shown {half}"
    );
    assert_eq!(h.state().editor().document().pose[hip], hip_at);
    // Scrubbing away and back shows the same pose (the half weight does not compound).
    set_time(&mut h, 0.0);
    set_time(&mut h, 0.5);
    assert!(
        shown_at(h.state(), foot).distance(half) < 1e-4,
        "{half} → {}",
        shown_at(h.state(), foot)
    );
    assert_eq!(
        h.state().editor().document().pose[dof(h.state(), "head.y")],
        0.3
    );
    // A key edit changes q(t): the hip goes back to rest and the layer shows over it at once.
    edit(
        &mut h,
        EditCommand::IkLayer(LayerEdit::SetWeight {
            index: 0,
            weight: 1.0,
        }),
    );
    edit(
        &mut h,
        EditCommand::Animation(AnimationEdit::DeleteKeysAt {
            time: 1.0,
            dofs: vec![hip],
        }),
    );
    let doc = h.state().editor().document();
    assert!(
        (doc.pose[hip] - (hip_at + 0.05)).abs() < 1e-9,
        "q(t) is the one key left"
    );
    assert!(
        shown_at(h.state(), foot).distance(pin) < 1e-3,
        "the pin holds after the key edit: {pin} vs {}",
        shown_at(h.state(), foot)
    );
    // Keying the shown pose (visual keying) keeps it shown.
    let shown = h.state().editor().document().pose.clone();
    let all: Vec<usize> = (0..shown.len()).collect();
    edit(
        &mut h,
        EditCommand::Animation(AnimationEdit::InsertKeys {
            time: 0.5,
            dofs: all,
            mode: KeyMode::Nearest,
        }),
    );
    let after = &h.state().editor().document().pose;
    let worst = shown
        .iter()
        .zip(after)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "keying changes the shown pose by {worst}");
}

/// The humanoid with the left knee keyed at 0 s (0.5 rad) and 0.5 s (1.0 rad), the knee selected.
fn keyed_knee() -> (Harness<'static, OssaApp>, usize, usize) {
    let (mut h, knee_bone, knee) = ui_support::keyed_knee();
    h.state_mut().queue(Command::Select(Some(knee_bone)));
    h.run();
    h.run();
    (h, knee_bone, knee)
}

#[test]
fn a_key_just_below_the_plots_top_edge_is_picked_by_a_click() {
    use ossa_model::animation::Channel;
    let (mut h, _, knee) = keyed_knee();
    let curves = &h.state().animation_panels().curves;
    let plot = curves.plot_rect;
    let top = *curves
        .drawn_keys
        .iter()
        .filter(|k| k.key.channel == Channel::Curve(knee))
        .min_by(|a, b| a.screen.y.total_cmp(&b.screen.y))
        .expect("the knee's keys are drawn");
    println!("plot {plot:?}, top key at {:?}", top.screen);
    assert!(
        top.screen.y - plot.top() < 20.0,
        "framing puts the highest key near the top edge"
    );
    // Cause: the bottom area grew by the item spacing every frame, so the keys moved between
    // the press and the release (most near the top). The plot now keeps its place.
    for _ in 0..3 {
        h.hover_at(top.screen);
        h.run();
    }
    assert_eq!(
        h.state().animation_panels().curves.plot_rect,
        plot,
        "the plot stays put"
    );
    click_at(&mut h, top.screen, Modifiers::NONE);
    assert_eq!(
        h.state().animation_panels().curves.selected,
        [(Channel::Curve(knee), top.at[0])]
    );
}

#[test]
fn pasted_keys_become_the_selection_of_the_dope_sheet_and_the_curve_editor() {
    use egui_kittest::kittest::Queryable;
    use ossa_model::animation::Channel;
    let (mut h, knee_bone, knee) = keyed_knee();
    h.get_by_label("Dope sheet").click();
    h.run();
    let first = h
        .state()
        .animation_panels()
        .dope_sheet
        .diamond_position(Some(knee_bone), 0.0)
        .expect("the knee row is drawn");
    click_at(&mut h, first, Modifiers::NONE);
    h.key_press_modifiers(Modifiers::COMMAND, Key::C);
    h.run();
    set_time(&mut h, 1.0);
    h.key_press_modifiers(Modifiers::COMMAND, Key::V);
    h.run();
    let panels = h.state().animation_panels();
    assert_eq!(panels.dope_sheet.selected, [(Some(knee_bone), 1.0)]);
    assert_eq!(panels.curves.selected, [(Channel::Curve(knee), 1.0)]);
    let doc = h.state().editor().document();
    let clip = doc.clip.as_ref().unwrap();
    let refs = panels.selected_keys(doc, clip);
    assert_eq!(refs.len(), 1);
    assert_eq!(clip.curve(knee).unwrap().keys()[refs[0].index].time, 1.0);
    // Copying again copies the pasted key (the selection is real keys, ready to move).
    h.key_press_modifiers(Modifiers::COMMAND, Key::C);
    h.run();
    let status = h.state().status().unwrap_or_default().to_string();
    assert!(status.starts_with("Copied 1 key "), "{status}");
}
