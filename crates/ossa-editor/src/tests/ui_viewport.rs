//! The 3D viewport driven through the real editor: picking along a bone, IK dragging a hand with
//! pinned feet (one undo step), rotating a ball joint with its gizmo ring (about that axis, within
//! limits), and the GPU path (skipped without a wgpu adapter unless `OSSA_REQUIRE_GPU=1`).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::command::Command;
use crate::app::render::testing::test_gpu;
use crate::app::{AppConfig, OssaApp};
use eframe::egui::{self, Modifiers, Pos2, pos2};
use egui_kittest::Harness;
use glam::Vec3;
use ossa_model::edit::EditCommand;
use ui_support::{SIZE, bone, drag, gpu_harness, screen_of};

/// The screen point relative to the viewport's top-left corner (panels may change width between
/// frames, which moves the whole viewport).
fn in_viewport(app: &OssaApp, world: Vec3) -> egui::Vec2 {
    let vp = app.viewport().viewport().expect("the viewport was drawn");
    screen_of(app, world) - pos2(vp.min.x, vp.min.y)
}

/// World head and tail of bone `b`.
fn segment(app: &OssaApp, b: usize) -> (Vec3, Vec3) {
    let world = app.world_from_bone()[b];
    let tail = app.editor().document().skeleton.bones()[b].tail;
    (Vec3::from(world.translation), world.transform_point3(tail))
}

fn button(h: &Harness<'_, OssaApp>, pos: Pos2, pressed: bool) {
    ui_support::primary_button(h, pos, pressed, Modifiers::NONE);
}

fn click(h: &mut Harness<'_, OssaApp>, pos: Pos2) {
    h.hover_at(pos);
    h.step();
    button(h, pos, true);
    h.step();
    button(h, pos, false);
    h.step();
    h.run();
}

fn started() -> Harness<'static, OssaApp> {
    ui_support::started_without_side_panels()
}

#[test]
fn clicking_a_bone_selects_it_and_clicking_empty_space_deselects() {
    let mut h = started();
    let head = bone(h.state(), "head");
    let (a, b) = segment(h.state(), head);
    let at = screen_of(h.state(), a.lerp(b, 0.6));
    click(&mut h, at);
    assert_eq!(h.state().selection(), Some(head));
    let vp = h.state().viewport().viewport().expect("drawn");
    // Bottom right: the bottom left holds the first-run hint line.
    click(
        &mut h,
        pos2(vp.min.x + vp.size.x - 30.0, vp.min.y + vp.size.y - 30.0),
    );
    assert_eq!(h.state().selection(), None);
}

#[test]
fn picking_works_along_the_whole_bone() {
    let mut h = started();
    // The front view: in the default three-quarter view the upper right knee lies behind the
    // left thigh on screen, and the bone in front is (rightly) the one picked there.
    h.key_press(egui::Key::Num1);
    h.run();
    for name in ["thigh_l", "knee_r", "shoulder_l"] {
        let b = bone(h.state(), name);
        let (head, tail) = segment(h.state(), b);
        for along in [0.3, 0.5, 0.8] {
            let at = screen_of(h.state(), head.lerp(tail, along)) + egui::vec2(2.0, 2.0);
            click(&mut h, at);
            assert_eq!(h.state().selection(), Some(b), "{name} at {along}");
        }
    }
}

#[test]
fn dragging_a_hand_follows_the_cursor_holds_pinned_feet_and_is_one_undo_step() {
    let mut h = started();
    let (hand, foot_l, foot_r) = (
        bone(h.state(), "hand_l"),
        bone(h.state(), "foot_l"),
        bone(h.state(), "foot_r"),
    );
    h.state_mut()
        .queue(Command::Edit(EditCommand::TogglePin { bone: foot_l }));
    h.state_mut()
        .queue(Command::Edit(EditCommand::TogglePin { bone: foot_r }));
    h.state_mut().viewport_mut().options.ik.lock_root = false;
    h.run();
    assert_eq!(h.state().editor().document().pins, vec![foot_l, foot_r]);
    let feet_before =
        [foot_l, foot_r].map(|f| Vec3::from(h.state().world_from_bone()[f].translation));
    let undo_before = h.state().editor().undo_len();
    let (head, tail) = segment(h.state(), hand);
    let grab = screen_of(h.state(), head.lerp(tail, 0.7));
    let tail_px = in_viewport(h.state(), tail);
    let motion = egui::vec2(-30.0, -70.0);
    drag(&mut h, grab, grab + motion, 12);

    let app = h.state();
    assert_eq!(app.selection(), Some(hand));
    let (_, tail_after) = segment(app, hand);
    let followed = in_viewport(app, tail_after);
    let wanted = tail_px + motion;
    let readout = app.viewport().ik_readout().copied().expect("IK ran");
    assert!(
        (followed - wanted).length() < 2.0,
        "hand tail at {followed:?}, cursor target {wanted:?}, {readout:?}, target {:?} tail {tail_after:?}",
        app.viewport().ik_target()
    );
    assert!(readout.residual < 2e-3, "{readout:?}");
    for (f, before) in [foot_l, foot_r].into_iter().zip(feet_before) {
        let after = Vec3::from(app.world_from_bone()[f].translation);
        assert!(
            after.distance(before) < 2e-3,
            "pinned foot moved {} m",
            after.distance(before)
        );
    }
    let hip_moved =
        Vec3::from(app.world_from_bone()[0].translation).distance(Vec3::new(0.0, 0.95, 0.0));
    assert!(
        hip_moved > 1e-4 || readout.chain_joints > 0,
        "the root took part"
    );
    assert_eq!(
        app.editor().undo_len(),
        undo_before + 1,
        "the whole drag is one undo step"
    );
    assert!(
        app.editor()
            .undo_label()
            .is_some_and(|l| l.contains("hand_l")),
        "{:?}",
        app.editor().undo_label()
    );
    assert!(!app.viewport().dragging());
    h.state_mut().queue(Command::Undo);
    h.run();
    let (_, tail_undone) = segment(h.state(), hand);
    assert!(tail_undone.distance(tail) < 1e-5, "undo restores the pose");
}

/// Where to grab ring `ring` of `gizmo` (on the side facing the camera, between the other two
/// rings) and the screen direction along the ring there.
fn ring_grab(
    app: &OssaApp,
    gizmo: &crate::app::viewport::gizmo::Gizmo,
    camera: &crate::app::camera::Camera,
    ring: usize,
) -> (Pos2, egui::Vec2) {
    let axis = gizmo.rings[ring];
    let between = (gizmo.rings[(ring + 1) % 3] + gizmo.rings[(ring + 2) % 3]).normalize();
    let between = if between.dot(camera.back()) < 0.0 {
        -between
    } else {
        between
    };
    let grab_world = gizmo.center + gizmo.radius * between;
    let grab = screen_of(app, grab_world);
    let tangent_tip = screen_of(app, grab_world + axis.cross(between) * gizmo.radius * 0.05);
    (grab, (tangent_tip - grab).normalized())
}

#[test]
fn a_gizmo_ring_drag_rotates_the_ball_joint_about_that_axis_within_limits() {
    let mut h = started();
    let shoulder = bone(h.state(), "shoulder_l");
    h.state_mut().queue(Command::Select(Some(shoulder)));
    h.run();
    h.run();
    let gizmo = h
        .state()
        .viewport()
        .gizmo()
        .cloned()
        .expect("the selected ball joint has a gizmo");
    let camera = *h.state().viewport().camera();
    let dofs = h
        .state()
        .editor()
        .document()
        .skeleton
        .layout()
        .bone_dofs(shoulder);
    let joint = h.state().editor().document().skeleton.bones()[shoulder]
        .joint
        .clone();
    for ring in 0..3 {
        let start_pose = h.state().editor().document().pose.clone();
        let axis = gizmo.rings[ring];
        let (grab, dir) = ring_grab(h.state(), &gizmo, &camera, ring);
        let undo_before = h.state().editor().undo_len();
        drag(&mut h, grab, grab + dir * 30.0, 6);

        let doc = h.state().editor().document();
        let before = joint.rotation(&start_pose[dofs.clone()]);
        let after = joint.rotation(&doc.pose[dofs.clone()]);
        let (turn_axis, angle) = (after * before.inverse()).to_axis_angle();
        let expected = 30.0 / crate::app::viewport::gizmo::RING_RADIUS_PX;
        assert!(
            (angle as f32 - expected).abs() < 0.03,
            "ring {ring}: turned {angle} rad, expected {expected}"
        );
        let local = (gizmo.joint_rotation.inverse() * axis).as_dvec3();
        assert!(
            turn_axis.dot(local) > 0.995,
            "ring {ring}: about {turn_axis:?}, ring axis {local:?}"
        );
        assert_eq!(
            h.state().editor().undo_len(),
            undo_before + 1,
            "one undo step per drag"
        );
        assert_eq!(
            h.state().selection(),
            Some(shoulder),
            "the drag kept the selection"
        );
    }
    // A long drag on the first ring stops at the joint's limit.
    let (grab, dir) = ring_grab(h.state(), &gizmo, &camera, 0);
    drag(&mut h, grab, grab + dir * 250.0, 20);
    let doc = h.state().editor().document();
    let coords = &doc.pose[dofs.clone()];
    assert!(joint.within_limits(coords, 1e-9), "{coords:?}");
    let limit_hit = coords
        .iter()
        .zip(doc.skeleton.layout().dofs()[dofs].iter())
        .any(|(c, d)| {
            [d.min, d.max]
                .into_iter()
                .flatten()
                .any(|l| (c - l).abs() < 1e-6)
        });
    assert!(
        limit_hit,
        "a 250 px drag (2.8 rad) reaches a limit: {coords:?}"
    );
}

#[test]
fn pin_key_and_frame_keys_act_on_the_viewport() {
    let mut h = started();
    let knee = bone(h.state(), "knee_l");
    h.state_mut().queue(Command::Select(Some(knee)));
    h.run();
    h.key_press(egui::Key::P);
    h.run();
    assert_eq!(h.state().editor().document().pins, vec![knee]);
    h.key_press(egui::Key::Num5);
    h.run();
    assert!(h.state().viewport().camera().orthographic);
    let before = *h.state().viewport().camera();
    h.key_press(egui::Key::F);
    h.run();
    let after = *h.state().viewport().camera();
    assert!(
        after.distance < before.distance,
        "framing one bone zooms in"
    );
    let (head, tail) = segment(h.state(), knee);
    assert!(after.target.distance((head + tail) * 0.5) < 1e-4);
}

#[test]
fn frame_all_fits_the_lbs_and_dqs_copies_side_by_side() {
    let Some(mut h) = gpu_harness("builtin:twist") else {
        return;
    };
    h.state_mut().viewport_mut().options.compare = true;
    h.run();
    let (lo, hi) = h.state().viewport().mesh_bounds().expect("meshes drawn");
    let vp = h
        .state()
        .viewport()
        .viewport()
        .expect("the viewport was drawn");
    h.hover_at(pos2(vp.min.x + 0.5 * vp.size.x, vp.min.y + 0.5 * vp.size.y));
    h.key_press(egui::Key::Home);
    h.run();
    let vp = h
        .state()
        .viewport()
        .viewport()
        .expect("the viewport was drawn");
    for corner in 0..8 {
        let pick = |bit: usize, a: f32, b: f32| if corner & bit == 0 { a } else { b };
        let p = Vec3::new(
            pick(1, lo.x, hi.x),
            pick(2, lo.y, hi.y),
            pick(4, lo.z, hi.z),
        );
        let at = screen_of(h.state(), p);
        let inside = at.x >= vp.min.x
            && at.y >= vp.min.y
            && at.x <= vp.min.x + vp.size.x
            && at.y <= vp.min.y + vp.size.y;
        assert!(
            inside,
            "corner {p} of both copies is at {at}, outside {vp:?}"
        );
    }
}

#[test]
fn the_gpu_viewport_renders_the_selected_bone_and_a_skinned_body() {
    let Some(mut h) = gpu_harness("builtin:humanoid") else {
        return;
    };
    assert!(
        !h.state().editor().document().meshes.is_empty(),
        "builtin:humanoid has a body"
    );
    assert!(
        h.state().viewport().options.in_front,
        "bones are drawn in front of the body by default"
    );
    let thigh = bone(h.state(), "thigh_l");
    let (a, b) = segment(h.state(), thigh);
    let at = screen_of(h.state(), a.lerp(b, 0.5));
    click(&mut h, at);
    assert_eq!(h.state().selection(), Some(thigh));
    h.remove_cursor();
    h.run();
    let image = h.render().expect("render");
    if let Err(e) = image.save(std::env::temp_dir().join("ossa_ui_viewport.png")) {
        println!("could not save the screenshot: {e}");
    }
    let at = screen_of(h.state(), a.lerp(b, 0.5));
    let pixel = image.get_pixel(at.x as u32, at.y as u32).0;
    assert!(
        pixel[2] > pixel[0] + 40,
        "the selected bone is drawn light blue over the body: {pixel:?}"
    );
    // Turned off, the body hides the bone.
    h.state_mut().viewport_mut().options.in_front = false;
    h.run();
    let hidden = h.render().expect("render");
    let pixel = hidden.get_pixel(at.x as u32, at.y as u32).0;
    assert!(
        pixel[2] <= pixel[0] + 40,
        "without in front the body covers the bone: {pixel:?}"
    );
    let timings = h.state().viewport().timings();
    assert!(timings.frames > 0 && timings.fill_ms.is_finite());
    println!(
        "viewport CPU per frame: fill {:.3} ms, render encode {:.3} ms",
        timings.fill_ms, timings.render_ms
    );
}

/// The humanoid with its body repeated until it has at least `min_vertices` vertices.
fn humanoid_with_big_mesh(min_vertices: usize) -> ossa_model::document::Document {
    use ossa_model::mesh::{Geometry, Influences, SkinnedMesh};
    let mut doc = ossa_io::load_document("builtin:humanoid").expect("built-in humanoid");
    let body = doc
        .meshes
        .first()
        .cloned()
        .expect("the humanoid has a body");
    let copies = min_vertices.div_ceil(body.vertex_count());
    let n = body.vertex_count();
    let mut geometry = Geometry {
        positions: Vec::new(),
        normals: Some(Vec::new()),
        indices: Vec::new(),
    };
    let mut lists: Vec<Vec<(u16, f32)>> = Vec::new();
    for c in 0..copies {
        geometry.positions.extend(
            body.positions()
                .iter()
                .map(|p| *p + Vec3::new(0.0, 0.0, -0.002 * c as f32)),
        );
        if let Some(normals) = &mut geometry.normals {
            normals.extend_from_slice(body.normals());
        }
        geometry
            .indices
            .extend(body.indices().iter().map(|i| i + (c * n) as u32));
        lists.extend((0..n).map(|v| body.influences().of_vertex(v).collect::<Vec<_>>()));
    }
    let (influences, _) = Influences::from_lists(&lists, 4);
    let big = SkinnedMesh::skinned("big", 0, 0, geometry, body.skin().clone(), influences)
        .expect("valid mesh");
    doc.meshes = vec![big];
    doc
}

/// Measures the viewport's CPU time per frame (`cargo test --release --test ui_viewport -- --ignored
/// --nocapture`): the humanoid alone, and a 50k-vertex skinned mesh while a hand is dragged by IK.
#[test]
#[ignore = "timing measurement; run by hand"]
fn measure_viewport_frame_times() {
    let Some(state) = test_gpu() else { return };
    let doc = humanoid_with_big_mesh(50_000);
    let vertices = doc.meshes[0].vertex_count();
    let mut h: Harness<'static, OssaApp> = Harness::builder()
        .with_size(SIZE)
        .allow_missing_glyphs()
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            state,
        ))
        .build_eframe(|cc| {
            let mut app = OssaApp::from_creation_context(cc, AppConfig::default());
            app.viewport_mut().single_sampled = true;
            app
        });
    h.run();
    for _ in 0..30 {
        h.step();
    }
    let t = h.state().viewport().timings();
    println!(
        "humanoid, no mesh: fill {:.3} ms, render encode {:.3} ms (smoothed)",
        t.fill_ms, t.render_ms
    );
    h.state_mut()
        .queue(Command::Edit(EditCommand::ReplaceDocument {
            document: Box::new(doc),
            file: None,
        }));
    h.run();
    let hand = bone(h.state(), "hand_l");
    let (head, tail) = segment(h.state(), hand);
    let grab = screen_of(h.state(), head.lerp(tail, 0.7));
    h.hover_at(grab);
    h.step();
    button(&h, grab, true);
    h.step();
    let (mut per_frame, mut whole_frame) = (Vec::new(), Vec::new());
    for i in 1..=60 {
        let at = grab + egui::vec2(-(i as f32), -(i as f32) * 1.5);
        h.hover_at(at);
        let started = std::time::Instant::now();
        h.step();
        let step_ms = started.elapsed().as_secs_f32() * 1e3;
        let t = h.state().viewport().timings();
        per_frame.push(t.last_ms.fill + t.last_ms.skin);
        // The frame without the render submit, which on lavapipe is the software GPU's work.
        whole_frame.push(step_ms - t.last_ms.render);
    }
    button(&h, grab, false);
    h.step();
    per_frame.sort_by(f32::total_cmp);
    whole_frame.sort_by(f32::total_cmp);
    let t = h.state().viewport().timings();
    println!(
        "{vertices}-vertex skinned mesh under IK drag: fill {:.3} ms, skinning + vertex upload {:.3} ms, render submit {:.3} ms (smoothed); median fill + skinning {:.3} ms; median frame without the render submit (UI, IK, FK, skinning, drawing) {:.3} ms",
        t.fill_ms,
        t.skin_ms,
        t.render_ms,
        per_frame[per_frame.len() / 2],
        whole_frame[whole_frame.len() / 2]
    );
}

#[test]
fn the_lbs_and_dqs_copies_sit_side_by_side_in_any_view_and_are_labelled() {
    use crate::app::camera::StandardView;
    let Some(mut h) = gpu_harness("builtin:humanoid") else {
        return;
    };
    h.state_mut().viewport_mut().options.compare = true;
    for view in [StandardView::Right, StandardView::Front, StandardView::Left] {
        h.state_mut().viewport_mut().set_view(view);
        h.run_steps(3);
        let camera = *h.state().viewport().camera();
        let [lbs, dqs] = h
            .state()
            .viewport()
            .compare_anchors()
            .expect("both copies are labelled");
        let apart = dqs - lbs;
        assert!(
            apart.dot(camera.right()) > 0.3,
            "{view:?}: DQS is {apart} from LBS, the view's right is {}",
            camera.right()
        );
        assert!(
            apart.dot(camera.forward()).abs() < 1e-4,
            "{view:?}: not in depth"
        );
        let (a, b) = (screen_of(h.state(), lbs), screen_of(h.state(), dqs));
        assert!(b.x - a.x > 80.0, "{view:?}: labels at {a} and {b}");
        assert!((b.y - a.y).abs() < 1.0);
        // The DQS copy's bounds reach past the LBS copy's along the view's right.
        let (lo, hi) = h.state().viewport().mesh_bounds().expect("meshes drawn");
        let span = (hi - lo).abs().dot(camera.right().abs());
        assert!(span > 2.0 * apart.length() * 0.8, "{view:?}: span {span}");
    }
}

#[test]
fn dragging_a_gizmo_ring_shows_the_coordinate_and_its_angle() {
    let mut h = started();
    let elbow = bone(h.state(), "elbow_l");
    let angle = ui_support::dof(h.state(), "elbow_l.angle");
    h.state_mut().queue(Command::Select(Some(elbow)));
    h.run();
    h.run();
    let gizmo = h.state().viewport().gizmo().cloned().expect("hinge gizmo");
    let camera = *h.state().viewport().camera();
    assert_eq!(h.state().viewport().readout(), None, "nothing while idle");
    let axis = gizmo.rings[0];
    let side = axis.cross(camera.forward()).normalize();
    let grab_world = gizmo.center + gizmo.radius * side;
    let grab = screen_of(h.state(), grab_world);
    let tip = screen_of(
        h.state(),
        grab_world + axis.cross(side) * gizmo.radius * 0.05,
    );
    let dir = (tip - grab).normalized();
    h.hover_at(grab);
    h.step();
    button(&h, grab, true);
    h.step();
    for i in 1..=6 {
        h.hover_at(grab + dir * (8.0 * i as f32));
        h.step();
    }
    h.step();
    let value = h.state().editor().document().pose[angle].to_degrees();
    assert!(value.abs() > 5.0, "the ring turned the elbow: {value}");
    assert_eq!(
        h.state().viewport().readout(),
        Some(format!("elbow_l.angle {value:.1}°").as_str())
    );
    button(&h, grab + dir * 48.0, false);
    h.step();
    h.run();
    assert_eq!(h.state().viewport().readout(), None, "gone after the drag");
}

#[test]
fn keying_after_an_ik_drag_keys_every_coordinate_the_drag_moved() {
    let mut h = started();
    // Key the rest pose of every bone at frame 0, then pose at frame 12.
    h.key_press(egui::Key::I);
    h.run();
    let frame_rate = ossa_model::animation::DEFAULT_FRAME_RATE;
    h.state_mut().queue(Command::SetTime(12.0 / frame_rate));
    let hand = bone(h.state(), "hand_r");
    h.run();
    let (head, tail) = segment(h.state(), hand);
    let grab = screen_of(h.state(), head.lerp(tail, 0.7));
    drag(&mut h, grab, grab + egui::vec2(40.0, -90.0), 12);
    assert_eq!(
        h.state().selection(),
        Some(hand),
        "the drag selected the hand"
    );
    let posed = h.state().editor().document().pose.clone();
    let doc = h.state().editor().document();
    let rest = doc.skeleton.rest_pose();
    let mut moved: Vec<usize> = (0..posed.len())
        .filter(|&d| (posed[d] - rest[d]).abs() > 1e-6)
        .map(|d| doc.skeleton.layout().dofs()[d].bone)
        .filter(|&b| b != hand)
        .collect();
    moved.dedup();
    assert!(
        moved.len() >= 2,
        "the drag moved the arm above the hand: {moved:?}"
    );
    h.key_press(egui::Key::I);
    h.run();
    let status = h.state().status().unwrap_or_default().to_string();
    assert!(
        status.starts_with("Keyed ") && status.ends_with("at frame 12"),
        "{status}"
    );
    assert!(
        !status.contains(" on 1 bone "),
        "more than the hand: {status}"
    );
    h.key_press(egui::Key::ArrowLeft);
    h.run();
    let time = h.state().editor().document().time;
    assert!(
        (time - 11.0 / frame_rate).abs() < 1e-9,
        "stepped back without unkeyed changes to ask about: {time}"
    );
    h.key_press(egui::Key::ArrowRight);
    h.run();
    let doc = h.state().editor().document();
    assert!((doc.time - 12.0 / frame_rate).abs() < 1e-9);
    for (d, (a, b)) in doc.pose.iter().zip(&posed).enumerate() {
        assert!(
            (a - b).abs() < 1e-6,
            "{} lost: {a} vs {b}",
            doc.skeleton.layout().dofs()[d].name
        );
    }
}

#[test]
fn dragging_the_root_with_the_root_locked_says_why_nothing_moves() {
    let mut h = started();
    assert!(h.state().viewport().options.ik.lock_root);
    let hip = bone(h.state(), "hip");
    let (head, tail) = segment(h.state(), hip);
    let grab = screen_of(h.state(), head.lerp(tail, 0.6));
    drag(&mut h, grab, grab + egui::vec2(30.0, 40.0), 6);
    let status = h.state().status().unwrap_or_default().to_string();
    assert!(
        status.contains("hip") && status.contains("root is locked"),
        "{status}"
    );
}

#[test]
fn pinned_feet_hold_while_the_hip_gizmo_arrow_pulls_the_hip_down() {
    let mut h = started();
    let (hip, foot_l, foot_r) = (
        bone(h.state(), "hip"),
        bone(h.state(), "foot_l"),
        bone(h.state(), "foot_r"),
    );
    for foot in [foot_l, foot_r] {
        h.state_mut()
            .queue(Command::Edit(EditCommand::TogglePin { bone: foot }));
    }
    h.state_mut().queue(Command::Select(Some(hip)));
    h.run();
    h.run();
    let feet = [foot_l, foot_r].map(|f| Vec3::from(h.state().world_from_bone()[f].translation));
    let gizmo = h
        .state()
        .viewport()
        .gizmo()
        .cloned()
        .expect("the selected root has a gizmo");
    assert_eq!(gizmo.arrow_count, 3);
    let up = gizmo.arrows[1];
    assert!(up.y > 0.99, "the second arrow is world Y: {up}");
    let grab = screen_of(h.state(), gizmo.center + up * gizmo.radius * 1.6);
    let down = screen_of(h.state(), gizmo.center - up * 0.2) - screen_of(h.state(), gizmo.center);
    drag(&mut h, grab, grab + down, 10);

    let app = h.state();
    let doc = app.editor().document();
    let world = app.world_from_bone();
    let hip_y = world[hip].translation.y;
    assert!(
        (hip_y - 0.75).abs() < 0.04,
        "the arrow pulled the hip down about 20 cm: {hip_y}"
    );
    for (f, before) in [foot_l, foot_r].into_iter().zip(feet) {
        let moved = Vec3::from(world[f].translation).distance(before);
        assert!(moved < 1e-3, "pinned foot {f} moved {moved} m");
    }
    for knee in ["knee_l.angle", "knee_r.angle"] {
        let angle = doc.pose[ui_support::dof(app, knee)];
        assert!(angle > 0.3, "{knee} bends into a crouch: {angle}");
    }
}

/// The coordinates of `bones` in the editor's pose.
fn coords_of(app: &OssaApp, bones: &[&str]) -> Vec<f64> {
    let doc = app.editor().document();
    bones
        .iter()
        .flat_map(|name| {
            let b = doc.skeleton.bone_index(name).unwrap();
            doc.pose[doc.skeleton.layout().bone_dofs(b)].to_vec()
        })
        .collect()
}

#[test]
fn dragging_a_hand_moves_its_limb_only_and_whole_chain_is_one_click_away() {
    use egui_kittest::kittest::Queryable;
    let mut h = started();
    let hand = bone(h.state(), "hand_l");
    let torso = ["hip", "spine", "chest", "neck", "head"];
    let drag_hand = |h: &mut Harness<'static, OssaApp>| {
        let (head, tail) = segment(h.state(), hand);
        let grab = screen_of(h.state(), head.lerp(tail, 0.7));
        drag(h, grab, grab + egui::vec2(-60.0, -90.0), 12);
    };
    let before = coords_of(h.state(), &torso);
    let arm_before = coords_of(h.state(), &["shoulder_l", "elbow_l"]);
    drag_hand(&mut h);
    let readout = h.state().viewport().ik_readout().copied().expect("IK ran");
    assert_eq!(readout.chain_joints, 4, "hand, elbow, shoulder, clavicle");
    assert!(readout.residual < 2e-3, "{readout:?}");
    assert_eq!(
        coords_of(h.state(), &torso),
        before,
        "no spine or chest coordinate moves"
    );
    assert_ne!(coords_of(h.state(), &["shoulder_l", "elbow_l"]), arm_before);
    // One click in the IK panel: the whole chain, spine and chest included.
    h.key_press(egui::Key::T);
    h.run();
    h.get_by_label("Whole chain").click();
    h.run();
    h.key_press(egui::Key::T);
    h.run();
    assert_eq!(
        h.state().viewport().options.ik.chain,
        crate::app::viewport::ik_drag::ChainLength::Whole
    );
    h.state_mut().queue(Command::Select(None));
    h.run();
    drag_hand(&mut h);
    assert_ne!(
        coords_of(h.state(), &["spine", "chest"]),
        before[3..9].to_vec()
    );
}

#[test]
fn dragging_the_pole_handle_swings_the_elbow_towards_it_and_the_hand_stays() {
    let mut h = started();
    let hand = bone(h.state(), "hand_l");
    let elbow_dof = ui_support::dof(h.state(), "elbow_l.angle");
    let mut pose = h.state().editor().document().pose.clone();
    pose[elbow_dof] = 0.7;
    h.state_mut().queue(Command::Edit(EditCommand::SetPose {
        pose,
        label: "bend".into(),
    }));
    h.state_mut().queue(Command::Select(Some(hand)));
    h.run();
    let handle = |app: &OssaApp| ui_support::pole_handle(app, hand);
    let (limb, at, placed) = handle(h.state());
    assert!(!placed, "a suggestion until dragged");
    let world = |app: &OssaApp, b: usize| Vec3::from(app.world_from_bone()[b].translation);
    let (elbow_before, hand_before) = (world(h.state(), limb.middle), world(h.state(), hand));
    let from = screen_of(h.state(), at);
    drag(&mut h, from, from + egui::vec2(0.0, 120.0), 10);
    let app = h.state();
    let (_, pole_at, placed) = handle(app);
    assert!(
        placed,
        "the pole is placed; {:?}",
        app.editor().undo_label()
    );
    assert_eq!(
        app.editor().document().ik_layer.pole(limb.end),
        Some(pole_at)
    );
    assert!(pole_at.y < at.y - 0.05, "dragged down: {at} → {pole_at}");
    let (elbow, hand_at) = (world(app, limb.middle), world(app, hand));
    assert!(
        elbow.distance(pole_at) < elbow_before.distance(pole_at) - 0.02,
        "the elbow moves towards the pole: {elbow_before} → {elbow}, pole {pole_at}"
    );
    assert!(
        hand_at.distance(hand_before) < 1e-4,
        "the hand stays: {hand_before} → {hand_at}"
    );
    assert_eq!(
        app.selection(),
        Some(hand),
        "grabbing the handle keeps the selection"
    );
    assert!(
        app.editor()
            .undo_label()
            .is_some_and(|l| l.contains("pole")),
        "{:?}",
        app.editor().undo_label()
    );
}

#[test]
fn pole_to_fk_and_fk_to_pole_snap_without_a_jump() {
    use egui_kittest::kittest::Queryable;
    use ossa_model::ik::limb::limb_points;
    let mut h = started();
    let hand = bone(h.state(), "hand_l");
    let elbow_dof = ui_support::dof(h.state(), "elbow_l.angle");
    let twist_dof = ui_support::dof(h.state(), "shoulder_l.x");
    let set = |h: &mut Harness<'static, OssaApp>, dof: usize, delta: f64| {
        let mut pose = h.state().editor().document().pose.clone();
        pose[dof] += delta;
        h.state_mut().queue(Command::Edit(EditCommand::SetPose {
            pose,
            label: "FK".into(),
        }));
        h.run();
    };
    let click_in_panel = |h: &mut Harness<'static, OssaApp>, label: &str| {
        h.key_press(egui::Key::T);
        h.run();
        h.get_by_label(label).click();
        h.run();
        h.key_press(egui::Key::T);
        h.run();
    };
    let world = |app: &OssaApp, b: usize| Vec3::from(app.world_from_bone()[b].translation);
    set(&mut h, elbow_dof, 0.7);
    h.state_mut().queue(Command::Select(Some(hand)));
    h.run();
    let (limb, at, _) = ui_support::pole_handle(h.state(), hand);
    let from = screen_of(h.state(), at);
    drag(&mut h, from, from + egui::vec2(0.0, 120.0), 10);
    let pole_at = h
        .state()
        .editor()
        .document()
        .ik_layer
        .pole(limb.end)
        .expect("placed");

    // An FK twist turns the elbow away from the pole; FK to pole swings it back, the hand stays.
    set(&mut h, twist_dof, 0.5);
    // The angle about the shoulder–hand line between where the elbow points and the pole.
    let off_pole = |app: &OssaApp| {
        let [root, middle, end] = limb_points(app.world_from_bone(), limb);
        let line = (end - root).normalize();
        let perp = |v: Vec3| v - line * line.dot(v);
        perp(middle - root).angle_between(perp(pole_at - root))
    };
    let (before, hand_fk) = (off_pole(h.state()), world(h.state(), hand));
    click_in_panel(&mut h, "FK to pole");
    let after = off_pole(h.state());
    assert!(
        before > 0.1 && after < before - 0.1,
        "FK to pole: {before} → {after} rad off the pole"
    );
    assert!(world(h.state(), hand).distance(hand_fk) < 1e-4);

    // Twist again: a small IK drag of the hand now jumps the elbow back to the pole (undone).
    set(&mut h, twist_dof, 0.5);
    let small_drag = |h: &mut Harness<'static, OssaApp>| {
        h.state_mut().queue(Command::Select(None));
        h.run();
        let elbow_before = world(h.state(), limb.middle);
        let (head, tail) = segment(h.state(), hand);
        let grab = screen_of(h.state(), head.lerp(tail, 0.7));
        drag(h, grab, grab + egui::vec2(3.0, 3.0), 3);
        assert!(h.state().viewport().ik_readout().is_some(), "IK ran");
        world(h.state(), limb.middle).distance(elbow_before)
    };
    let jump = small_drag(&mut h);
    h.state_mut().queue(Command::Undo);
    h.state_mut().queue(Command::Select(Some(hand)));
    h.run();
    // Pole to FK: the pose stays, the pole moves to where the elbow points, and the same drag
    // starts where the arm is.
    let pose = h.state().editor().document().pose.clone();
    click_in_panel(&mut h, "Pole to FK");
    assert_eq!(h.state().editor().document().pose, pose, "no jump");
    let snapped = h
        .state()
        .editor()
        .document()
        .ik_layer
        .pole(limb.end)
        .unwrap();
    assert!(snapped.distance(pole_at) > 0.02, "the pole moved");
    let moved = small_drag(&mut h);
    assert!(
        jump > 0.04 && moved < jump * 0.5,
        "elbow moved {moved} m after Pole to FK, {jump} m without"
    );
}
