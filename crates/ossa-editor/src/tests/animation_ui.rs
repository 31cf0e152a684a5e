//! The animation editors in the real app (kittest): I keys the selected bone (or only the
//! coordinate whose slider is under the pointer) and the key shows
//! in the curve plot; dragging a key in the plot changes the pose at that time; Space plays and
//! the time advances; the curve editor with 20 curves × 2,000 keys stays above 60 fps.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::command::Command;
use crate::app::panels::curve_editor::{CurveEditorState, show as show_curves};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};
use ossa_model::animation::{AnimationEdit, Channel, Clip, Curve, Key, clip_from_imported};
use ossa_model::document::Document;
use ossa_model::edit::EditCommand;
use ossa_model::joint::{Chart, Joint};
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::{Bone, Skeleton};

/// Runs frames until the editor is idle (a fixed number: the app may keep repainting briefly).
fn doc_of<'h>(h: &'h Harness<'static, crate::app::OssaApp>) -> &'h Document {
    h.state().editor().document()
}

/// The humanoid with `knee_l` selected, keyed at 0 s (0.5 rad) and 1 s (1.0 rad) by pressing I.
fn keyed_knee() -> (Harness<'static, crate::app::OssaApp>, usize) {
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    let knee_bone = ui_support::bone(h.state(), "knee_l");
    let knee = ui_support::dof(h.state(), "knee_l.angle");
    h.state_mut().queue(Command::Select(Some(knee_bone)));
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.5,
            clamp: true,
        }));
    ui_support::settle(&mut h);
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time: 1.0 },
    )));
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 1.0,
            clamp: true,
        }));
    ui_support::settle(&mut h);
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    (h, knee)
}

#[test]
fn pressing_i_keys_the_selected_bone_and_the_key_shows_in_the_plot() {
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    let knee_bone = ui_support::bone(h.state(), "knee_l");
    let knee = ui_support::dof(h.state(), "knee_l.angle");
    h.state_mut().queue(Command::Select(Some(knee_bone)));
    h.state_mut()
        .queue(Command::Edit(EditCommand::SetCoordinate {
            dof: knee,
            value: 0.5,
            clamp: true,
        }));
    ui_support::settle(&mut h);
    assert!(doc_of(&h).clip.is_none());
    assert!(h.state().animation_panels().curves.drawn_keys.is_empty());
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    let clip = doc_of(&h)
        .clip
        .as_ref()
        .unwrap_or_else(|| panic!("I made a clip"));
    assert_eq!(clip.curve(knee).map(Curve::len), Some(1));
    // Only the selected bone was keyed.
    assert_eq!(clip.key_count(), 1);
    let drawn = &h.state().animation_panels().curves.drawn_keys;
    let knee_key = drawn
        .iter()
        .find(|k| k.key.channel == Channel::Curve(knee))
        .unwrap_or_else(|| panic!("the key is drawn: {drawn:?}"));
    assert_eq!(knee_key.at[0], 0.0);
    assert!(
        (knee_key.at[1] - 0.5f64.to_degrees()).abs() < 1e-9,
        "degrees in the plot"
    );
    // Alt+I deletes it again.
    h.key_press_modifiers(egui::Modifiers::ALT, egui::Key::I);
    ui_support::settle(&mut h);
    assert_eq!(doc_of(&h).clip.as_ref().map(Clip::key_count), Some(0));
}

#[test]
fn dragging_a_key_in_the_plot_changes_the_pose_at_that_time() {
    let (mut h, knee) = keyed_knee();
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time: 0.0 },
    )));
    ui_support::settle(&mut h);
    assert_eq!(doc_of(&h).pose[knee], 0.5);
    let key = *h
        .state()
        .animation_panels()
        .curves
        .drawn_keys
        .iter()
        .find(|k| k.key.channel == Channel::Curve(knee) && k.at[0] == 0.0)
        .unwrap_or_else(|| panic!("the key at 0 s is drawn"));
    let start = key.screen;
    h.hover_at(start);
    ui_support::settle(&mut h);
    h.drag_at(start);
    h.step();
    for i in 1..=6 {
        h.hover_at(start + egui::vec2(0.0, -8.0 * i as f32));
        h.step();
    }
    h.drop_at(start + egui::vec2(0.0, -48.0));
    ui_support::settle(&mut h);
    let doc = doc_of(&h);
    let value = doc.pose[knee];
    assert!(
        value > 0.5 + 1e-3,
        "dragging the key up raised the knee at 0 s: {value}"
    );
    let clip = doc.clip.as_ref().unwrap_or_else(|| unreachable!());
    assert_eq!(clip.curve(knee).map(|c| c.keys()[0].value), Some(value));
    assert_eq!(
        clip.curve(knee).map(|c| c.keys()[0].time),
        Some(0.0),
        "time unchanged for a vertical drag"
    );
    // One undo step puts it back.
    let before_undo = h.state().editor().undo_len();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    ui_support::settle(&mut h);
    assert_eq!(h.state().editor().undo_len(), before_undo - 1);
    assert_eq!(doc_of(&h).pose[knee], 0.5);
}

#[test]
fn space_plays_and_the_time_advances() {
    let (mut h, knee) = keyed_knee();
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time: 0.0 },
    )));
    ui_support::settle(&mut h);
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().animation_panels().timeline.playing);
    for _ in 0..20 {
        h.step();
    }
    let t = doc_of(&h).time;
    assert!(t > 0.1 && t < 1.0, "about 20 frames at 60 Hz: {t}");
    let expected = doc_of(&h)
        .clip
        .as_ref()
        .and_then(|c| c.curve(knee))
        .and_then(|c| c.sample(t))
        .unwrap_or(f64::NAN);
    assert_eq!(doc_of(&h).pose[knee], expected, "the pose follows the clip");
    h.key_press(egui::Key::Space);
    h.step();
    let paused = doc_of(&h).time;
    h.run_steps(5);
    assert_eq!(doc_of(&h).time, paused, "paused");
    // → steps one frame.
    h.key_press(egui::Key::ArrowRight);
    h.step();
    let frame = (paused * 30.0).round();
    assert!((doc_of(&h).time - (frame + 1.0) / 30.0).abs() < 1e-9);
}

/// A document with 20 animated coordinates of 2,000 keys each.
fn big_document() -> Document {
    let chart = Chart::Euler {
        order: EulerOrder::XYZ,
    };
    let bones: Vec<Bone> = (0..7usize)
        .map(|i| {
            Bone::new(
                &format!("b{i}"),
                i.checked_sub(1),
                glam::Vec3::Y,
                Joint::Ball {
                    chart,
                    limits: Default::default(),
                },
            )
        })
        .collect();
    let skeleton = Skeleton::new(bones).unwrap_or_else(|e| panic!("{e}"));
    let mut doc = Document::new("big", skeleton);
    let mut clip = Clip::new("big", &doc.skeleton);
    for d in 0..20 {
        let keys: Vec<Key> = (0..2000)
            .map(|k| Key::new(k as f64 / 30.0, ((k as f64) * 0.05 + d as f64).sin()))
            .collect();
        if let (Some(c), Ok(curve)) = (clip.curve_mut(d), Curve::from_keys(keys)) {
            *c = curve;
        }
    }
    clip.extend_to_keys();
    doc.clip = Some(clip);
    doc
}

/// The curve editor over 20 curves of 2000 keys: 120 frames with the pointer moving over the
/// plot; asserts every line and key marker is there and returns the median frame, ms.
fn big_curve_editor_median_ms() -> f64 {
    let doc = big_document();
    let state = (
        CurveEditorState::default(),
        Vec::<std::time::Duration>::new(),
    );
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 600.0))
        .build_ui_state(
            move |ui, (editor, times): &mut (CurveEditorState, Vec<std::time::Duration>)| {
                let started = std::time::Instant::now();
                let _ = show_curves(ui, editor, &doc, None, 0);
                times.push(started.elapsed());
                ui.ctx().request_repaint();
            },
            state,
        );
    h.run_steps(10);
    h.state_mut().1.clear();
    // Whole frames (layout, plot, tessellation), the pointer moving over the plot.
    let mut frames = Vec::new();
    for i in 0..120 {
        h.hover_at(egui::pos2(600.0 + (i % 20) as f32, 300.0));
        let started = std::time::Instant::now();
        h.step();
        frames.push(started.elapsed());
    }
    let (editor, panel_times) = h.state();
    let panel_median = {
        let mut p: Vec<f64> = panel_times.iter().map(|d| d.as_secs_f64() * 1e3).collect();
        p.sort_by(f64::total_cmp);
        p[p.len() / 2]
    };
    println!("curve editor panel alone: median {panel_median:.2} ms");
    let times = &frames;
    assert_eq!(editor.lines.len(), 20);
    assert!(!editor.drawn_keys.is_empty());
    let mut sorted: Vec<f64> = times.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    println!(
        "curve editor, 20 curves x 2000 keys: median {median:.2} ms, max {:.2} ms over {} frames ({} samples, {} key markers drawn)",
        sorted[sorted.len() - 1],
        sorted.len(),
        editor.samples_drawn,
        editor.drawn_keys.len()
    );
    median
}

#[test]
fn the_curve_editor_draws_20_curves_of_2000_keys() {
    big_curve_editor_median_ms();
}

#[cfg(not(debug_assertions))]
#[test]
fn the_curve_editor_draws_20_curves_of_2000_keys_at_60_fps() {
    let median = big_curve_editor_median_ms();
    assert!(median <= 16.0, "median frame {median} ms");
}

#[test]
fn i_over_a_slider_keys_only_that_coordinate_and_alt_i_deletes_it() {
    use egui_kittest::kittest::Queryable;
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    // thigh_l is selected (a ball: three coordinates), but I over one slider keys only that one.
    ui_support::reveal(&mut h, "thigh_l");
    ui_support::settle(&mut h);
    let thigh = ui_support::bone(h.state(), "thigh_l");
    let dofs = ossa_model::animation::bone_dofs(&doc_of(&h).skeleton, &[thigh]);
    assert_eq!(dofs.len(), 3);
    let name = doc_of(&h).skeleton.layout().dofs()[dofs[1]].name.clone();
    let slider = h.get_by_label(&name).rect().center();
    h.hover_at(slider);
    ui_support::settle(&mut h);
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    let keyed = |h: &Harness<'static, crate::app::OssaApp>| -> Vec<usize> {
        let doc = doc_of(h);
        (0..doc.pose.len())
            .filter(|&d| {
                doc.clip
                    .as_ref()
                    .is_some_and(|c| c.curve(d).is_some_and(|c| !c.is_empty()))
            })
            .collect()
    };
    assert_eq!(
        keyed(&h),
        [dofs[1]],
        "only the hovered coordinate ({name}) is keyed"
    );
    // Away from the sliders, I keys the whole selected bone.
    h.hover_at(egui::pos2(5.0, 5.0));
    ui_support::settle(&mut h);
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    assert_eq!(keyed(&h), dofs, "the selected bone's coordinates");
    // Over the slider again, Alt+I deletes only that coordinate's key.
    h.hover_at(slider);
    ui_support::settle(&mut h);
    h.key_press_modifiers(egui::Modifiers::ALT, egui::Key::I);
    ui_support::settle(&mut h);
    assert_eq!(keyed(&h), [dofs[0], dofs[2]]);
}

#[test]
fn a_reopened_project_shows_the_pose_at_the_frame_the_timeline_shows() {
    // Trap: saved at frame 54, reopened, the timeline said frame 0 but showed frame 54's pose.
    let (mut h, knee) = keyed_knee();
    let at_54 = 54.0 / 30.0;
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time: at_54 },
    )));
    ui_support::settle(&mut h);
    let shown_at_54 = doc_of(&h).pose[knee];
    assert!((shown_at_54 - 1.0).abs() < 1e-9, "held after the last key");
    let dir = ui_support::temp_dir("reopen-time");
    let path = dir.join("walk.ossa");
    h.state_mut().queue(Command::SaveAs(path.clone()));
    ui_support::settle(&mut h);
    h.state_mut()
        .queue(Command::Open(path.display().to_string()));
    ui_support::settle(&mut h);
    let doc = doc_of(&h);
    assert_eq!(doc.time, 0.0, "reopened at time 0");
    assert!(
        h.query_by_label_contains("frame 0 ").is_some(),
        "the timeline says frame 0"
    );
    assert!(
        (doc_of(&h).pose[knee] - 0.5).abs() < 1e-9,
        "frame 0 shows q(0) = 0.5, not frame 54's {}",
        doc_of(&h).pose[knee]
    );
    assert!(!h.state().editor().is_modified());
    let _ = std::fs::remove_dir_all(dir);
}

fn shared(path: &str) -> String {
    ossa_test_support::shared_data(path)
}

#[test]
fn an_imported_animation_plays_as_is_and_converts_to_reduced_keys_on_request() {
    // Trap: imported animations hid behind "Edit imported…", which keyed every frame and marked
    // the document modified.
    let mut h = ui_support::harness(crate::app::AppConfig {
        open: Some(shared("gltf/Fox.glb")),
        ..Default::default()
    });
    ui_support::settle(&mut h);
    let names: Vec<String> = doc_of(&h)
        .animations
        .iter()
        .map(|a| a.name.clone())
        .collect();
    let walk = names.iter().position(|n| n == "Walk").unwrap();
    assert!(!h.state().editor().is_modified());
    h.get_by_label("clip").click();
    ui_support::settle(&mut h);
    h.get_by_label("Walk (imported)").click();
    ui_support::settle(&mut h);
    let doc = doc_of(&h);
    assert_eq!(doc.shown_animation, Some(walk));
    assert!(doc.clip.is_none(), "playing does not make a clip");
    assert!(!h.state().editor().is_modified(), "playing is not a change");
    // Space plays the imported animation; the pose is the animation sampled at the time.
    h.key_press(egui::Key::Space);
    // Each step advances egui's input time by the harness's step (no wall-clock wait).
    for _ in 0..3 {
        h.step();
    }
    h.key_press(egui::Key::Space);
    ui_support::settle(&mut h);
    let doc = doc_of(&h);
    assert!(doc.time > 0.0, "the time advanced");
    let expected = doc.animations[walk].sample(&doc.skeleton, doc.time);
    let worst = expected
        .iter()
        .zip(&doc.pose)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-9,
        "pose is Walk at {} s (off by {worst})",
        doc.time
    );
    assert!(!h.state().editor().is_modified(), "still not modified");
    // Converting on request: an undoable change with reduced keys.
    let per_frame = clip_from_imported(&doc.skeleton, &doc.animations[walk]).key_count();
    h.get_by_label("convert animation to keys").click();
    ui_support::settle(&mut h);
    let doc = doc_of(&h);
    let clip = doc.clip.as_ref().expect("a clip");
    println!(
        "Fox Walk: {per_frame} keys as imported, {} after reduction",
        clip.key_count()
    );
    assert!(clip.key_count() < per_frame, "keys were reduced");
    assert_eq!(doc.shown_animation, None, "the clip is shown now");
    assert!(h.state().editor().is_modified());
    // The converted clip stays close to the imported animation at every frame.
    let fk = |q: &[f64]| ossa_model::fk::world_transforms(&doc.skeleton, q);
    let rest = fk(&doc.skeleton.rest_pose());
    let extent = rest
        .iter()
        .map(|x| (x.translation - rest[0].translation).length())
        .fold(0.0, f32::max);
    let mut worst = 0.0f32;
    for f in 0..=(doc.animations[walk].duration() * 30.0) as usize {
        let t = f as f64 / 30.0;
        let imported = doc.animations[walk].sample(&doc.skeleton, t);
        let (a, b) = (fk(&imported), fk(&clip.sample(&imported, t)));
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x.translation - y.translation).length());
        }
    }
    println!("worst bone distance {worst} (rig extent {extent})");
    assert!(
        worst < 0.01 * extent,
        "converted clip strays {worst} from Walk"
    );
}

#[test]
fn the_curve_editor_has_room_units_and_a_readable_range_after_one_key() {
    // Trap: about 80 px high, a "0" on the value axis, the legend over the curves, ±0.005 after
    // one key.
    let mut h = ui_support::humanoid();
    ui_support::settle(&mut h);
    let knee_bone = ui_support::bone(h.state(), "knee_l");
    h.state_mut().queue(Command::Select(Some(knee_bone)));
    ui_support::settle(&mut h);
    h.key_press(egui::Key::I);
    ui_support::settle(&mut h);
    let curves = &h.state().animation_panels().curves;
    let plot = curves.plot_rect;
    assert!(
        plot.height() >= 150.0,
        "plot {:.0} px high in a {:.0} px window",
        plot.height(),
        ui_support::SIZE.y
    );
    let [min, max] = curves.shown_bounds().unwrap();
    assert!(
        max[1] - min[1] >= 10.0,
        "one key frames at least ±5°: {min:?}..{max:?}"
    );
    // The legend is beside the plot, not over it.
    let legend: Vec<egui::Rect> = h
        .query_all_by_label("knee_l.angle (°)")
        .map(|n| n.rect())
        .collect();
    assert!(!legend.is_empty(), "the legend names the curve");
    for r in legend {
        assert!(!r.intersects(plot), "legend {r:?} over the plot {plot:?}");
    }
    // Value ticks carry the unit.
    assert!(h.query_by_label_contains("angle (°)").is_some());
}

/// One real click on `label`: the pointer moves there (one frame, as a mouse would hover),
/// then the press and the release arrive in the same frame, as xdotool and a quick click do.
fn click_in_one_frame(h: &mut Harness<'static, crate::app::OssaApp>, label: &str) {
    let pos = h.get_by_label(label).rect().center();
    h.input_mut().events.push(egui::Event::PointerMoved(pos));
    ui_support::settle(h);
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    }
}

#[test]
fn a_click_in_the_animation_panel_shows_its_effect_in_the_frame_it_is_painted_in() {
    // Trap: under a slow renderer (Xvfb + lavapipe, ~0.5 s a frame) a click on the "Dope sheet"
    // tab or the clip picker seemed to do nothing: the frame painted after the click still drew
    // the old tab and no popup (the widgets drew before the click changed their state, and a
    // popup's first frame is an invisible sizing pass); only the next frame showed the change.
    let mut h = ui_support::harness(crate::app::AppConfig {
        open: Some(shared("gltf/Fox.glb")),
        ..Default::default()
    });
    ui_support::settle(&mut h);
    click_in_one_frame(&mut h, "Dope sheet");
    h.step();
    assert_eq!(
        h.get_by_label("Dope sheet").accesskit_node().toggled(),
        Some(egui::accesskit::Toggled::True),
        "the frame of the click shows the dope sheet tab selected"
    );
    click_in_one_frame(&mut h, "clip");
    h.step();
    assert!(
        h.query_by_label("Walk (imported)").is_some(),
        "the frame of the click shows the clip picker open"
    );
    click_in_one_frame(&mut h, "Walk (imported)");
    h.step();
    assert!(doc_of(&h).shown_animation.is_some(), "one click chose Walk");
    assert!(
        h.query_by_label("convert animation to keys").is_some(),
        "the frame of the click shows the chosen animation's tools"
    );
}
