//! The 3D viewport driven through the real editor: picking along a bone, IK dragging a hand with
//! pinned feet (one undo step), rotating a ball joint with its gizmo ring (about that axis, within
//! limits), and the GPU path (skipped without a wgpu adapter unless `OSSA_REQUIRE_GPU=1`).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

mod ui_support;

use eframe::egui::{self, Event, Modifiers, PointerButton, Pos2, pos2};
use egui_kittest::Harness;
use glam::Vec3;
use ossa::app::Command;
use ossa::app::render::testing::test_gpu;
use ossa::app::{AppConfig, OssaApp};
use ossa::model::edit::EditCommand;
use ui_support::{SIZE, bone};

/// The screen point (egui points) of a world point in the editor's viewport.
fn screen_of(app: &OssaApp, world: Vec3) -> Pos2 {
    let vp = app.viewport().viewport().expect("the viewport was drawn");
    let p = app
        .viewport()
        .camera()
        .world_to_screen(world, vp)
        .expect("in front of the camera");
    pos2(p.x, p.y)
}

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
    h.event(Event::PointerButton {
        pos,
        button: PointerButton::Primary,
        pressed,
        modifiers: Modifiers::NONE,
    });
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

/// Presses at `from`, moves to `to` in `steps` frames, holds a few frames there, releases.
fn drag(h: &mut Harness<'_, OssaApp>, from: Pos2, to: Pos2, steps: usize) {
    h.hover_at(from);
    h.step();
    button(h, from, true);
    h.step();
    for i in 1..=steps {
        h.hover_at(from + (to - from) * (i as f32 / steps as f32));
        h.step();
    }
    for _ in 0..5 {
        h.hover_at(to);
        h.step();
    }
    button(h, to, false);
    h.step();
    h.run();
}

fn started() -> Harness<'static, OssaApp> {
    // Tofu instead of a panic for glyphs the test fonts lack (the bone tree's pin marker).
    let mut h = Harness::builder()
        .with_size(SIZE)
        .allow_missing_glyphs()
        .build_eframe(|cc| OssaApp::from_creation_context(cc, AppConfig::default()));
    h.run();
    // Hide the side panels: their width follows their contents (e.g. wider numbers once a pose
    // changes), which would move the viewport under the cursor in the middle of a check.
    h.key_press(egui::Key::N);
    h.key_press(egui::Key::T);
    h.run();
    h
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
    gizmo: &ossa::app::viewport::gizmo::Gizmo,
    camera: &ossa::app::camera::Camera,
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
        let expected = 30.0 / ossa::app::viewport::gizmo::RING_RADIUS_PX;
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

/// The editor on `open` rendering through wgpu (`None`, and the test skips, without an adapter).
fn gpu_harness(open: &str) -> Option<Harness<'static, OssaApp>> {
    let state = test_gpu()?;
    let config = AppConfig {
        open: Some(open.into()),
        ..AppConfig::default()
    };
    let mut h: Harness<'static, OssaApp> = Harness::builder()
        .with_size(SIZE)
        .allow_missing_glyphs()
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            state,
        ))
        .build_eframe(move |cc| {
            let mut app = OssaApp::from_creation_context(cc, config);
            app.viewport_mut().single_sampled = true;
            app
        });
    h.run();
    Some(h)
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
    h.state_mut().viewport_mut().options.xray = true;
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
    let timings = h.state().viewport().timings();
    assert!(timings.frames > 0 && timings.fill_ms.is_finite());
    println!(
        "viewport CPU per frame: fill {:.3} ms, render encode {:.3} ms",
        timings.fill_ms, timings.render_ms
    );
}

/// The humanoid with its body repeated until it has at least `min_vertices` vertices.
fn humanoid_with_big_mesh(min_vertices: usize) -> ossa::model::document::Document {
    use ossa::model::mesh::{Geometry, Influences, SkinnedMesh};
    let mut doc = ossa::io::load_document("builtin:humanoid").expect("built-in humanoid");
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
