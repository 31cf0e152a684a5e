//! The posing tools through the real editor: G / R modal transforms (typed values, axis
//! constraints, mouse, confirm as one undo step, cancel restoring the pose exactly, pins holding,
//! hinges taking only their axis), copy / paste of keys, and multi-selection of bones.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::OssaApp;
use crate::app::command::Command;
use eframe::egui::{self, Event, Key, Modifiers, PointerButton, Pos2, pos2};
use egui_kittest::Harness;
use glam::{Quat, Vec3};
use ossa_model::edit::EditCommand;
use ui_support::{bone, dof, screen_of};

fn started() -> Harness<'static, OssaApp> {
    ui_support::started_without_side_panels()
}

/// The middle of the viewport.
fn viewport_center(app: &OssaApp) -> Pos2 {
    let vp = app.viewport().viewport().expect("the viewport was drawn");
    let c = vp.min + vp.size * 0.5;
    pos2(c.x, c.y)
}

fn select(h: &mut Harness<'static, OssaApp>, name: &str) -> usize {
    let b = bone(h.state(), name);
    h.state_mut().queue(Command::Select(Some(b)));
    h.run();
    b
}

/// Presses `keys` one frame each, the pointer resting at `at`.
fn keys(h: &mut Harness<'static, OssaApp>, at: Pos2, keys: &[Key]) {
    for &k in keys {
        h.hover_at(at);
        h.key_press(k);
        h.run();
    }
}

fn rotation(app: &OssaApp, b: usize) -> Quat {
    app.world_from_bone()[b].to_scale_rotation_translation().1
}

fn status(app: &OssaApp) -> String {
    app.status().unwrap_or_default().to_string()
}

fn press(h: &Harness<'_, OssaApp>, pos: Pos2, button: PointerButton, pressed: bool) {
    h.event(Event::PointerButton {
        pos,
        button,
        pressed,
        modifiers: Modifiers::NONE,
    });
}

/// The angle (degrees) and axis of the world rotation from `before` to `after`.
fn turn(before: Quat, after: Quat) -> (f32, Vec3) {
    let (axis, angle) = (after * before.inverse()).to_axis_angle();
    let (axis, angle) = if angle > std::f32::consts::PI {
        (-axis, std::f32::consts::TAU - angle)
    } else {
        (axis, angle)
    };
    (angle.to_degrees(), axis)
}

#[test]
fn r_x_30_enter_turns_the_shoulder_30_degrees_about_world_x_as_one_undo_step() {
    let mut h = started();
    let shoulder = select(&mut h, "shoulder_l");
    let at = viewport_center(h.state());
    let (before_pose, before_rot) = (
        h.state().editor().document().pose.clone(),
        rotation(h.state(), shoulder),
    );
    let camera = *h.state().viewport().camera();
    let steps = h.state().editor().undo_len();
    keys(&mut h, at, &[Key::R]);
    assert!(h.state().viewport().transforming(), "R starts the modal");
    assert!(
        status(h.state()).starts_with("Rotate 0.0° (view)"),
        "{}",
        status(h.state())
    );
    keys(&mut h, at, &[Key::X, Key::Num3, Key::Num0]);
    assert!(
        status(h.state()).starts_with("Rotate X 30°"),
        "the status shows the modal: {}",
        status(h.state())
    );
    // Live: the pose already shows the typed value.
    let (live, _) = turn(before_rot, rotation(h.state(), shoulder));
    assert!((live - 30.0).abs() < 0.05, "live {live}°");
    keys(&mut h, at, &[Key::Enter]);
    let app = h.state();
    assert!(!app.viewport().transforming() && !app.editor().in_gesture());
    let (angle, axis) = turn(before_rot, rotation(app, shoulder));
    assert!((angle - 30.0).abs() < 0.05, "turned {angle}°");
    assert!(axis.dot(Vec3::X) > 0.999, "about world +X: {axis}");
    assert_eq!(
        *app.viewport().camera(),
        camera,
        "the typed 3 did not switch to the right view"
    );
    assert_eq!(app.editor().undo_len(), steps + 1, "one undo step");
    assert!(status(app).contains("Rotate X 30°"), "{}", status(app));
    // Only the shoulder's coordinates changed.
    let range = app
        .editor()
        .document()
        .skeleton
        .layout()
        .bone_dofs(shoulder);
    for (i, (a, b)) in before_pose
        .iter()
        .zip(&app.editor().document().pose)
        .enumerate()
    {
        if !range.contains(&i) {
            assert_eq!(a, b, "coordinate {i} outside the shoulder moved");
        }
    }
    h.state_mut().queue(Command::Undo);
    h.run();
    assert_eq!(h.state().editor().document().pose, before_pose);
}

#[test]
fn the_same_axis_twice_turns_about_the_bones_own_axis() {
    let mut h = started();
    let spine = select(&mut h, "chest");
    // A turned chest, so that its own X is not world X.
    ui_support::set_coordinates(&mut h, &[("chest.z", 0.4), ("chest.y", 0.3)]);
    let before = rotation(h.state(), spine);
    let local_x = before * Vec3::X;
    assert!(local_x.dot(Vec3::X) < 0.95, "{local_x}");
    let at = viewport_center(h.state());
    keys(
        &mut h,
        at,
        &[Key::R, Key::X, Key::X, Key::Num2, Key::Num0, Key::Enter],
    );
    let (angle, axis) = turn(before, rotation(h.state(), spine));
    assert!((angle - 20.0).abs() < 0.05, "turned {angle}°");
    assert!(
        axis.dot(local_x) > 0.999,
        "about the chest's X {local_x}: {axis}"
    );
}

#[test]
fn esc_and_right_click_cancel_and_restore_the_pose_exactly() {
    let mut h = started();
    let shoulder = select(&mut h, "shoulder_l");
    let before = h.state().editor().document().pose.clone();
    let steps = h.state().editor().undo_len();
    let pivot = screen_of(
        h.state(),
        Vec3::from(h.state().world_from_bone()[shoulder].translation),
    );
    let start = pivot + egui::vec2(120.0, 0.0);
    for cancel in ["esc", "right click"] {
        keys(&mut h, start, &[Key::R]);
        // Sweep the cursor around the joint: the pose follows live.
        for k in 1..=6 {
            let a = k as f32 * 0.12;
            h.hover_at(pivot + egui::vec2(a.cos(), -a.sin()) * 120.0);
            h.run();
        }
        assert_ne!(
            h.state().editor().document().pose,
            before,
            "{cancel}: the mouse drives the rotation live"
        );
        assert!(status(h.state()).starts_with("Rotate "));
        if cancel == "esc" {
            keys(&mut h, start, &[Key::Escape]);
        } else {
            let at = pivot + egui::vec2(0.7f32.cos(), -0.7f32.sin()) * 120.0;
            press(&h, at, PointerButton::Secondary, true);
            h.run();
            press(&h, at, PointerButton::Secondary, false);
            h.run();
        }
        let app = h.state();
        assert!(!app.viewport().transforming(), "{cancel}");
        assert_eq!(
            app.editor().document().pose,
            before,
            "{cancel}: pose restored"
        );
        assert_eq!(app.editor().undo_len(), steps, "{cancel}: no undo step");
        assert_eq!(app.selection(), Some(shoulder), "{cancel}: selection kept");
        assert!(status(app).contains("cancelled"), "{}", status(app));
    }
}

#[test]
fn the_mouse_sweep_turns_about_the_view_and_a_click_confirms_without_selecting() {
    let mut h = started();
    h.state_mut().queue(Command::ToggleEnforceLimits);
    let shoulder = select(&mut h, "shoulder_l");
    let before = rotation(h.state(), shoulder);
    let steps = h.state().editor().undo_len();
    let pivot = screen_of(
        h.state(),
        Vec3::from(h.state().world_from_bone()[shoulder].translation),
    );
    let start = pivot + egui::vec2(150.0, 0.0);
    keys(&mut h, start, &[Key::R]);
    let end_angle = 40f32.to_radians();
    let mut at = start;
    for k in 1..=8 {
        let a = end_angle * k as f32 / 8.0;
        at = pivot + egui::vec2(a.cos(), -a.sin()) * 150.0;
        h.hover_at(at);
        h.run();
    }
    press(&h, at, PointerButton::Primary, true);
    h.run();
    press(&h, at, PointerButton::Primary, false);
    h.run();
    h.run();
    let app = h.state();
    assert!(!app.viewport().transforming());
    let (angle, axis) = turn(before, rotation(app, shoulder));
    let back = app.viewport().camera().back();
    assert!((angle - 40.0).abs() < 0.5, "swept 40°, turned {angle}°");
    assert!(
        axis.dot(back) > 0.999,
        "counter-clockwise about the view: {axis} vs {back}"
    );
    assert_eq!(app.editor().undo_len(), steps + 1, "one undo step");
    assert_eq!(
        app.selection(),
        Some(shoulder),
        "the confirming click does not select"
    );
}

#[test]
fn a_hinge_takes_only_the_turn_about_its_axis_within_its_limits() {
    let mut h = started();
    select(&mut h, "knee_l");
    let knee = dof(h.state(), "knee_l.angle");
    let at = viewport_center(h.state());
    // About world Z (perpendicular to the knee's axis): nothing.
    keys(
        &mut h,
        at,
        &[Key::R, Key::Z, Key::Num4, Key::Num0, Key::Enter],
    );
    let angle = h.state().editor().document().pose[knee];
    assert!(angle.abs() < 1e-9, "{angle}");
    // About world X (the knee's axis at rest): the whole turn.
    keys(
        &mut h,
        at,
        &[Key::R, Key::X, Key::Num4, Key::Num0, Key::Enter],
    );
    let angle = h.state().editor().document().pose[knee].to_degrees();
    assert!((angle - 40.0).abs() < 1e-6, "{angle}");
    // Beyond the limit (0..150°): clamped, as with the sliders.
    keys(
        &mut h,
        at,
        &[Key::R, Key::X, Key::Num2, Key::Num0, Key::Num0, Key::Enter],
    );
    let angle = h.state().editor().document().pose[knee].to_degrees();
    assert!((angle - 150.0).abs() < 1e-6, "{angle}");
}

#[test]
fn g_y_minus_0_2_lowers_the_hip_and_the_pinned_feet_hold() {
    let mut h = started();
    let (foot_l, foot_r) = (bone(h.state(), "foot_l"), bone(h.state(), "foot_r"));
    for foot in [foot_l, foot_r] {
        h.state_mut()
            .queue(Command::Edit(EditCommand::TogglePin { bone: foot }));
    }
    h.run();
    let hip = select(&mut h, "hip");
    let feet = [foot_l, foot_r].map(|f| Vec3::from(h.state().world_from_bone()[f].translation));
    let hip_y = h.state().world_from_bone()[hip].translation.y;
    let steps = h.state().editor().undo_len();
    let at = viewport_center(h.state());
    keys(
        &mut h,
        at,
        &[
            Key::G,
            Key::Y,
            Key::Minus,
            Key::Num0,
            Key::Period,
            Key::Num2,
        ],
    );
    assert!(
        status(h.state()).starts_with("Grab Y -0.2 m"),
        "{}",
        status(h.state())
    );
    keys(&mut h, at, &[Key::Enter]);
    let app = h.state();
    let world = app.world_from_bone();
    let dy = world[hip].translation.y - hip_y;
    assert!((dy + 0.2).abs() < 1e-5, "the hip moved {dy} m");
    for (f, before) in [foot_l, foot_r].into_iter().zip(feet) {
        let moved = Vec3::from(world[f].translation).distance(before);
        assert!(moved < 1e-3, "pinned foot {f} moved {moved} m");
    }
    for k in ["knee_l.angle", "knee_r.angle"] {
        let angle = app.editor().document().pose[dof(app, k)];
        assert!(angle > 0.3, "{k} bends into a crouch: {angle}");
    }
    assert_eq!(app.editor().undo_len(), steps + 1, "one undo step");
}

#[test]
fn g_on_a_ball_joint_and_s_say_why_and_change_nothing() {
    let mut h = started();
    select(&mut h, "shoulder_l");
    let before = h.state().editor().document().pose.clone();
    let at = viewport_center(h.state());
    keys(&mut h, at, &[Key::G]);
    let app = h.state();
    assert!(!app.viewport().transforming() && !app.editor().in_gesture());
    assert!(
        status(app).contains("has no translation"),
        "{}",
        status(app)
    );
    keys(&mut h, at, &[Key::S]);
    assert!(
        status(h.state()).contains("no scale"),
        "{}",
        status(h.state())
    );
    // Off the viewport R does not start.
    h.hover_at(pos2(2.0, 2.0));
    h.key_press(Key::R);
    h.run();
    assert!(!h.state().viewport().transforming());
    assert!(status(h.state()).contains("move the pointer over it"));
    // Without a selection R says what to do.
    h.state_mut().queue(Command::Select(None));
    h.run();
    keys(&mut h, at, &[Key::R]);
    assert!(!h.state().viewport().transforming());
    assert!(status(h.state()).contains("Select a bone first"));
    assert_eq!(h.state().editor().document().pose, before);
}

fn keyed_knee() -> (Harness<'static, OssaApp>, usize, usize) {
    ui_support::keyed_knee()
}

fn set_time(h: &mut Harness<'static, OssaApp>, time: f64) {
    use ossa_model::animation::AnimationEdit;
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time },
    )));
    h.run();
}

fn knee_keys(app: &OssaApp, knee: usize) -> Vec<ossa_model::animation::Key> {
    let clip = app.editor().document().clip.as_ref();
    clip.and_then(|c| c.curve(knee))
        .map(|c| c.keys().to_vec())
        .unwrap_or_default()
}

fn click_at(h: &mut Harness<'static, OssaApp>, at: Pos2, modifiers: Modifiers) {
    h.hover_at(at);
    h.run();
    h.event(Event::ModifiersChanged(modifiers));
    h.run();
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos: at,
            button: PointerButton::Primary,
            pressed,
            modifiers,
        });
        h.run();
    }
    h.event(Event::ModifiersChanged(Modifiers::NONE));
    h.run();
}

#[test]
fn dope_sheet_keys_select_by_click_shift_click_and_box_and_paste_at_the_current_frame() {
    use egui_kittest::kittest::Queryable;
    let (mut h, knee_bone, knee) = keyed_knee();
    h.get_by_label("Dope sheet").click();
    h.run();
    let sheet = |app: &OssaApp| app.animation_panels().dope_sheet.clone();
    let first = sheet(h.state())
        .diamond_position(Some(knee_bone), 0.0)
        .expect("the knee row is drawn");
    let second = sheet(h.state())
        .diamond_position(Some(knee_bone), 0.5)
        .expect("the knee row is drawn");
    click_at(&mut h, first, Modifiers::NONE);
    assert_eq!(sheet(h.state()).selected, [(Some(knee_bone), 0.0)]);
    click_at(&mut h, second, Modifiers::SHIFT);
    assert_eq!(
        sheet(h.state()).selected,
        [(Some(knee_bone), 0.0), (Some(knee_bone), 0.5)]
    );
    click_at(&mut h, second, Modifiers::SHIFT);
    assert_eq!(
        sheet(h.state()).selected,
        [(Some(knee_bone), 0.0)],
        "Shift-click removes"
    );
    click_at(&mut h, second, Modifiers::SHIFT);
    h.key_press_modifiers(Modifiers::COMMAND, Key::C);
    h.run();
    assert!(
        status(h.state()).starts_with("Copied 2 keys"),
        "{}",
        status(h.state())
    );
    set_time(&mut h, 1.0);
    let steps = h.state().editor().undo_len();
    h.key_press_modifiers(Modifiers::COMMAND, Key::V);
    h.run();
    assert_eq!(status(h.state()), "Pasted 2 keys at frame 30");
    let keys = knee_keys(h.state(), knee);
    let times: Vec<f64> = keys.iter().map(|k| k.time).collect();
    let values: Vec<f64> = keys.iter().map(|k| k.value).collect();
    assert_eq!(times, [0.0, 0.5, 1.0, 1.5], "relative timing kept");
    assert_eq!(values, [0.5, 1.0, 0.5, 1.0]);
    assert_eq!(h.state().editor().undo_len(), steps + 1, "one undo step");
    let clip_end = h
        .state()
        .editor()
        .document()
        .clip
        .as_ref()
        .map(|c| c.duration);
    assert_eq!(clip_end, Some(1.5), "the clip grew to hold the pasted keys");
    h.key_press_modifiers(Modifiers::COMMAND, Key::Z);
    h.run();
    assert_eq!(knee_keys(h.state(), knee).len(), 2, "undone in one step");

    // A box from a free spot left of the first diamond to between the two selects the first.
    let first = sheet(h.state())
        .diamond_position(Some(knee_bone), 0.0)
        .expect("drawn");
    let start = first - egui::vec2(30.0, 0.0);
    let end = first.lerp(second, 0.5) + egui::vec2(0.0, 6.0);
    h.hover_at(start);
    h.run();
    h.drag_at(start);
    h.step();
    for i in 1..=5 {
        h.hover_at(start + (end - start) * (i as f32 / 5.0));
        h.step();
    }
    h.drop_at(end);
    h.run();
    assert_eq!(sheet(h.state()).selected, [(Some(knee_bone), 0.0)]);
    assert_eq!(knee_keys(h.state(), knee).len(), 2, "a box moves no key");
}

#[test]
fn curve_editor_keys_copy_with_their_interpolation_and_paste_through_the_clipboard_events() {
    use ossa_model::animation::{AnimationEdit, Channel, Interpolation};
    let (mut h, knee_bone, knee) = keyed_knee();
    h.state_mut().queue(Command::Select(Some(knee_bone)));
    h.run();
    let clip = h.state().editor().document().clip.clone().expect("keyed");
    let first = clip
        .key_ref_at(Channel::Curve(knee), 0.0)
        .expect("the key at 0 s");
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetInterpolation {
            keys: vec![first],
            interpolation: Interpolation::Linear,
        },
    )));
    h.run();
    h.run();
    let key = *h
        .state()
        .animation_panels()
        .curves
        .drawn_keys
        .iter()
        .find(|k| k.key.channel == Channel::Curve(knee) && k.at[0] == 0.0)
        .expect("the key at 0 s is drawn");
    click_at(&mut h, key.screen, Modifiers::NONE);
    assert_eq!(
        h.state().animation_panels().curves.selected,
        [(Channel::Curve(knee), 0.0)]
    );
    // What egui-winit sends for Ctrl+C and for Ctrl+V of the text the copy put on the clipboard.
    h.event(Event::Copy);
    h.run();
    assert!(
        status(h.state()).starts_with("Copied 1 key "),
        "{}",
        status(h.state())
    );
    set_time(&mut h, 0.8);
    h.event(Event::Paste(crate::app::keys::COPIED_KEYS_TEXT.into()));
    h.run();
    assert_eq!(status(h.state()), "Pasted 1 key at frame 24");
    let keys = knee_keys(h.state(), knee);
    assert_eq!(keys.len(), 3);
    assert!((keys[2].time - 0.8).abs() < 1e-12);
    assert_eq!(
        (keys[2].value, keys[2].interpolation, keys[2].handle_type),
        (keys[0].value, Interpolation::Linear, keys[0].handle_type)
    );
    // Nothing selected: Ctrl+C says how to select.
    click_at(
        &mut h,
        key.screen + egui::vec2(60.0, -40.0),
        Modifiers::NONE,
    );
    h.key_press_modifiers(Modifiers::COMMAND, Key::C);
    h.run();
    assert!(
        status(h.state()).starts_with("No keys selected"),
        "{}",
        status(h.state())
    );
}

/// World head and tip of bone `b`.
fn segment(app: &OssaApp, b: usize) -> (Vec3, Vec3) {
    let world = app.world_from_bone()[b];
    let tail = app.editor().document().skeleton.bones()[b].tail;
    (Vec3::from(world.translation), world.transform_point3(tail))
}

/// A point of bone `b` on screen (60% along it).
fn on_bone(app: &OssaApp, b: usize) -> Pos2 {
    let (a, t) = segment(app, b);
    screen_of(app, a.lerp(t, 0.6))
}

fn click_bone(h: &mut Harness<'static, OssaApp>, b: usize, modifiers: Modifiers) {
    let at = on_bone(h.state(), b);
    click_at(h, at, modifiers);
}

fn selected(app: &OssaApp) -> Vec<usize> {
    let mut s = app.selected_bones().to_vec();
    s.sort_unstable();
    s
}

#[test]
fn shift_click_adds_and_removes_bones_and_the_last_added_is_active() {
    let mut h = started();
    h.state_mut()
        .queue(Command::SetView(crate::app::camera::StandardView::Front));
    h.run();
    let (l, r) = (bone(h.state(), "elbow_l"), bone(h.state(), "elbow_r"));
    click_bone(&mut h, l, Modifiers::NONE);
    assert_eq!(
        (h.state().selection(), selected(h.state())),
        (Some(l), vec![l])
    );
    click_bone(&mut h, r, Modifiers::SHIFT);
    let mut both = vec![l, r];
    both.sort_unstable();
    assert_eq!(
        (h.state().selection(), selected(h.state())),
        (Some(r), both)
    );
    click_bone(&mut h, r, Modifiers::SHIFT);
    assert_eq!(
        (h.state().selection(), selected(h.state())),
        (Some(l), vec![l])
    );
    // A plain click selects one again.
    click_bone(&mut h, r, Modifiers::SHIFT);
    click_bone(&mut h, l, Modifiers::NONE);
    assert_eq!(selected(h.state()), [l]);
}

#[test]
fn a_box_from_empty_space_selects_every_bone_with_head_or_tip_inside() {
    let mut h = started();
    h.state_mut()
        .queue(Command::SetView(crate::app::camera::StandardView::Front));
    h.run();
    let names = ["foot_l", "foot_r", "toe_l", "toe_r"];
    let feet: Vec<usize> = names.iter().map(|n| bone(h.state(), n)).collect();
    let mut lo = Pos2::new(f32::MAX, f32::MAX);
    let mut hi = Pos2::new(f32::MIN, f32::MIN);
    for &f in &feet {
        let (a, t) = segment(h.state(), f);
        for p in [screen_of(h.state(), a), screen_of(h.state(), t)] {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    // From below right of the feet (empty floor) to above left of them.
    let start = hi + egui::vec2(40.0, 40.0);
    let end = lo - egui::vec2(40.0, 4.0);
    h.hover_at(start);
    h.run();
    h.drag_at(start);
    h.step();
    for i in 1..=6 {
        h.hover_at(start + (end - start) * (i as f32 / 6.0));
        h.step();
    }
    h.drop_at(end);
    h.run();
    let app = h.state();
    let got = selected(app);
    for f in &feet {
        assert!(got.contains(f), "{f} in {got:?}");
    }
    let (blo, bhi) = (start.min(end), start.max(end));
    for &b in &got {
        let (a, t) = segment(app, b);
        let inside = [a, t].iter().any(|&p| {
            let s = screen_of(app, p);
            s.x >= blo.x && s.x <= bhi.x && s.y >= blo.y && s.y <= bhi.y
        });
        assert!(inside, "bone {b} has neither end in the box");
    }
    assert!(got.len() < 10, "only the feet region: {got:?}");
    assert!(
        app.selection().is_some_and(|a| got.contains(&a)),
        "an active bone"
    );
    assert!(status(app).contains("bones selected"), "{}", status(app));
}

#[test]
fn with_two_bones_selected_r_rotates_both_and_i_keys_both() {
    let mut h = started();
    h.state_mut().queue(Command::ToggleEnforceLimits);
    let (l, r) = (bone(h.state(), "hand_l"), bone(h.state(), "hand_r"));
    h.state_mut().queue(Command::Select(Some(l)));
    h.state_mut().queue(Command::ToggleSelect(r));
    h.run();
    let before = [l, r].map(|b| rotation(h.state(), b));
    let steps = h.state().editor().undo_len();
    let at = viewport_center(h.state());
    keys(
        &mut h,
        at,
        &[Key::R, Key::X, Key::Num2, Key::Num5, Key::Enter],
    );
    for (b, q) in [l, r].into_iter().zip(before) {
        let (angle, axis) = turn(q, rotation(h.state(), b));
        assert!((angle - 25.0).abs() < 0.05, "bone {b} turned {angle}°");
        assert!(axis.dot(Vec3::X) > 0.999, "bone {b} about X: {axis}");
    }
    assert_eq!(
        h.state().editor().undo_len(),
        steps + 1,
        "one undo step for both"
    );
    h.key_press(Key::I);
    h.run();
    let doc = h.state().editor().document();
    let clip = doc.clip.as_ref().expect("I made a clip");
    for b in [l, r] {
        for d in doc.skeleton.layout().bone_dofs(b) {
            assert!(clip.is_animated(d), "coordinate {d} of bone {b} keyed");
        }
    }
    let other = dof(h.state(), "knee_l.angle");
    assert!(!clip.is_animated(other), "an unselected bone is not keyed");
}
