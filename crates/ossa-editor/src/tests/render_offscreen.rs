//! The viewport renderer on a real wgpu device (lavapipe in CI) and the camera's projections.
//!
//! GPU tests skip with "skipped: no wgpu adapter" when there is none, unless `OSSA_REQUIRE_GPU=1`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use crate::app::camera::{Camera, StandardView, ViewportRect};
use crate::app::render::testing::{
    expected_background_rgba, expected_solid_rgba, read_texture_rgba8, test_gpu,
};
use crate::app::render::uniforms::{FLAG_ENCODE_SRGB, FrameUniforms};
use crate::app::render::{
    MeshDisplay, MeshGpu, RenderFrame, SceneDraw, SolidVertex, TargetFormats, ViewportRenderer,
};
use glam::{Mat4, Vec2, Vec3};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 180;
const BONE_COLOR: [f32; 4] = [0.25, 0.8, 0.35, 1.0];
const LINE_COLOR: [f32; 4] = [1.0, 0.0, 0.0, 1.0];

/// A camera looking at the origin from +Z, 3 m away.
fn front_camera(orthographic: bool) -> Camera {
    let mut camera = Camera {
        target: Vec3::ZERO,
        distance: 3.0,
        orthographic,
        ..Camera::default()
    };
    camera.set_view(StandardView::Front);
    camera
}

/// A 2 m bone standing on the Y axis whose waist (0.4 m wide) is at the origin.
fn add_bone(scene: &mut SceneDraw) {
    scene.solids.octahedral_bone(
        &Mat4::IDENTITY,
        Vec3::new(0.0, -0.2, 0.0),
        Vec3::new(0.0, 1.8, 0.0),
        BONE_COLOR,
    );
}

/// A wide red horizontal line at height `y`, depth `z`.
fn horizontal_line(y: f32, z: f32) -> (Vec3, Vec3) {
    (Vec3::new(-2.0, y, z), Vec3::new(2.0, y, z))
}

/// Where the view ray of pixel (x, y) meets the plane through `point` with `normal`.
fn hit_on_plane(camera: &Camera, pixel: (u32, u32), point: Vec3, normal: Vec3) -> Vec3 {
    let viewport = ViewportRect::from_size(Vec2::new(WIDTH as f32, HEIGHT as f32));
    hit_on_plane_in(camera, viewport, pixel, point, normal)
}

/// [`hit_on_plane`] for a pixel of an arbitrary viewport.
fn hit_on_plane_in(
    camera: &Camera,
    viewport: ViewportRect,
    pixel: (u32, u32),
    point: Vec3,
    normal: Vec3,
) -> Vec3 {
    let (origin, direction) = camera.ray(
        Vec2::new(pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5),
        viewport,
    );
    origin + direction * ((point - origin).dot(normal) / direction.dot(normal))
}

/// The front upper face of the bone: its normal and a point on it.
fn upper_front_face() -> (Vec3, Vec3) {
    let tail = Vec3::new(0.0, 1.8, 0.0);
    let (a, b) = (Vec3::new(0.2, 0.0, 0.2), Vec3::new(-0.2, 0.0, 0.2));
    ((a - tail).cross(b - tail).normalize(), tail)
}

/// Renders and reads back the resolved target.
fn render_pixels(
    renderer: &mut ViewportRenderer,
    state: &eframe::egui_wgpu::RenderState,
    camera: &Camera,
    scene: &SceneDraw,
    meshes: &[&MeshGpu],
) -> Vec<[u8; 4]> {
    let frame = RenderFrame {
        size_px: [WIDTH, HEIGHT],
        pixels_per_point: 1.0,
        camera,
        scene,
        meshes,
    };
    renderer.render(&state.device, &state.queue, &frame);
    let target = renderer.target().expect("a target after rendering");
    read_texture_rgba8(&state.device, &state.queue, target.color_texture()).expect("read-back")
}

fn pixel(pixels: &[[u8; 4]], x: u32, y: u32) -> [u8; 4] {
    pixels[(y * WIDTH + x) as usize]
}

fn assert_close(actual: [u8; 4], expected: [u8; 4], tolerance: u8, what: &str) {
    let worst = actual
        .iter()
        .zip(expected)
        .map(|(a, e)| a.abs_diff(e))
        .max()
        .unwrap_or(0);
    assert!(
        worst <= tolerance,
        "{what}: got {actual:?}, expected {expected:?} (off by {worst})"
    );
}

/// The screen pixel of a world point.
fn project(camera: &Camera, point: Vec3) -> (u32, u32) {
    let viewport = ViewportRect::from_size(Vec2::new(WIDTH as f32, HEIGHT as f32));
    let screen = camera
        .world_to_screen(point, viewport)
        .expect("in front of the camera");
    (screen.x as u32, screen.y as u32)
}

#[test]
fn solid_in_front_hides_the_line_behind_it_and_shades_as_the_reference() {
    let Some(state) = test_gpu() else { return };
    for formats in [
        TargetFormats::for_adapter(&state.adapter),
        TargetFormats {
            render_format: eframe::wgpu::TextureFormat::Rgba8Unorm,
            sample_count: 1,
        },
    ] {
        let mut renderer = ViewportRenderer::with_formats(&state.device, formats);
        let camera = front_camera(false);
        let mut scene = SceneDraw::default();
        add_bone(&mut scene);
        let (a, b) = horizontal_line(0.1, -1.0);
        scene.lines.wide_line(a, b, LINE_COLOR, 5.0);
        let pixels = render_pixels(&mut renderer, &state, &camera, &scene, &[]);

        let overlap = project(&camera, Vec3::new(0.0, 0.1, -1.0));
        let (normal, on_face) = upper_front_face();
        let world = hit_on_plane(&camera, overlap, on_face, normal);
        let flags = if formats.shader_encodes_srgb() {
            FLAG_ENCODE_SRGB
        } else {
            0
        };
        let uniforms = FrameUniforms::new(&camera, &renderer.style, [WIDTH, HEIGHT], 1.0, flags);
        let expected = expected_solid_rgba(&uniforms, world, normal, BONE_COLOR);
        assert_close(
            pixel(&pixels, overlap.0, overlap.1),
            expected,
            2,
            &format!("bone over line ({formats:?})"),
        );

        // Without the bone the line is right there.
        let mut line_only = SceneDraw::default();
        line_only.lines.wide_line(a, b, LINE_COLOR, 5.0);
        let unoccluded = render_pixels(&mut renderer, &state, &camera, &line_only, &[]);
        let [r, g, _, _] = pixel(&unoccluded, overlap.0, overlap.1);
        assert!(
            r > 200 && g < 60,
            "the line passes under the overlap pixel: {:?}",
            [r, g]
        );

        // The same line away from the bone is visible and red.
        let beside = project(&camera, Vec3::new(1.0, 0.1, -1.0));
        let [r, g, b, _] = pixel(&pixels, beside.0, beside.1);
        assert!(
            r > 200 && g < 60 && b < 60,
            "line beside the bone: {:?}",
            [r, g, b]
        );

        // Background on the top row follows the gradient.
        let expected_top = expected_background_rgba(&uniforms, 0, HEIGHT);
        assert_close(pixel(&pixels, 3, 0), expected_top, 1, "background top");
        let expected_bottom = expected_background_rgba(&uniforms, HEIGHT - 1, HEIGHT);
        assert_close(
            pixel(&pixels, 3, HEIGHT - 1),
            expected_bottom,
            1,
            "background bottom",
        );
    }
}

#[test]
fn line_in_front_of_the_solid_is_drawn_over_it_and_overlay_wins_over_depth() {
    let Some(state) = test_gpu() else { return };
    let mut renderer = ViewportRenderer::new(&state.device, &state.adapter);
    let camera = front_camera(false);
    let mut scene = SceneDraw::default();
    add_bone(&mut scene);
    let (a, b) = horizontal_line(0.1, 1.0);
    scene.lines.wide_line(a, b, LINE_COLOR, 5.0);
    let pixels = render_pixels(&mut renderer, &state, &camera, &scene, &[]);
    let center = project(&camera, Vec3::new(0.0, 0.1, 1.0));
    let [r, g, _, _] = pixel(&pixels, center.0, center.1);
    assert!(r > 200 && g < 60, "line in front: {:?}", [r, g]);

    // An overlay line behind the bone still shows.
    let mut scene = SceneDraw::default();
    add_bone(&mut scene);
    let (a, b) = horizontal_line(0.1, -1.0);
    scene
        .overlay_lines
        .wide_line(a, b, [0.0, 0.0, 1.0, 1.0], 5.0);
    let pixels = render_pixels(&mut renderer, &state, &camera, &scene, &[]);
    let overlap = project(&camera, Vec3::new(0.0, 0.1, -1.0));
    let [r, g, b, _] = pixel(&pixels, overlap.0, overlap.1);
    assert!(
        b > 200 && r < 60 && g < 60,
        "overlay over bone: {:?}",
        [r, g, b]
    );
}

#[test]
fn orthographic_depth_is_correct_too() {
    let Some(state) = test_gpu() else { return };
    let mut renderer = ViewportRenderer::new(&state.device, &state.adapter);
    let camera = front_camera(true);
    let mut scene = SceneDraw::default();
    add_bone(&mut scene);
    let (a, b) = horizontal_line(0.1, -1.0);
    scene.lines.wide_line(a, b, LINE_COLOR, 5.0);
    let pixels = render_pixels(&mut renderer, &state, &camera, &scene, &[]);
    let overlap = project(&camera, Vec3::new(0.0, 0.1, -1.0));
    let (normal, on_face) = upper_front_face();
    let world = hit_on_plane(&camera, overlap, on_face, normal);
    let flags = if renderer.formats().shader_encodes_srgb() {
        FLAG_ENCODE_SRGB
    } else {
        0
    };
    let uniforms = FrameUniforms::new(&camera, &renderer.style, [WIDTH, HEIGHT], 1.0, flags);
    assert_close(
        pixel(&pixels, overlap.0, overlap.1),
        expected_solid_rgba(&uniforms, world, normal, BONE_COLOR),
        2,
        "ortho",
    );
}

#[test]
fn a_mesh_is_drawn_with_its_vertex_colors_and_edges() {
    let Some(state) = test_gpu() else { return };
    let mut renderer = ViewportRenderer::new(&state.device, &state.adapter);
    let camera = front_camera(false);
    // A 2 m square facing the camera at z = 0, split into two triangles.
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let color = [0.9, 0.6, 0.2, 1.0];
    let vertices: Vec<SolidVertex> = corners
        .iter()
        .map(|&(x, y)| SolidVertex {
            pos: [x, y, 0.0],
            normal: [0.0, 0.0, 1.0],
            color,
        })
        .collect();
    let mut mesh = MeshGpu::new(
        &state.device,
        renderer.pipelines(),
        &[0, 1, 2, 0, 2, 3, 0, 1, 99],
        4,
    )
    .expect("a small mesh fits");
    let huge = MeshGpu::new(&state.device, renderer.pipelines(), &[], u32::MAX);
    assert!(
        matches!(huge, Err(crate::app::render::MeshGpuError::TooLarge { .. })),
        "a mesh past the buffer limit is an error, not a panic"
    );
    assert_eq!(
        (mesh.triangle_count(), mesh.edge_count()),
        (2, 5),
        "out-of-range triangle dropped"
    );
    mesh.write_vertices(&state.queue, &vertices);
    mesh.display = MeshDisplay::Solid;
    let pixels = render_pixels(
        &mut renderer,
        &state,
        &camera,
        &SceneDraw::default(),
        &[&mesh],
    );
    let inside = project(&camera, Vec3::new(0.5, 0.2, 0.0));
    let world = hit_on_plane(&camera, inside, Vec3::ZERO, Vec3::Z);
    let flags = if renderer.formats().shader_encodes_srgb() {
        FLAG_ENCODE_SRGB
    } else {
        0
    };
    let uniforms = FrameUniforms::new(&camera, &renderer.style, [WIDTH, HEIGHT], 1.0, flags);
    assert_close(
        pixel(&pixels, inside.0, inside.1),
        expected_solid_rgba(&uniforms, world, Vec3::Z, color),
        2,
        "mesh surface",
    );

    // Wireframe only, with a pure white wire: the diagonal edge is white, the face interior is background.
    mesh.display = MeshDisplay::Wireframe;
    mesh.set_wire_color(&state.queue, [1.0, 1.0, 1.0, 1.0]);
    let pixels = render_pixels(
        &mut renderer,
        &state,
        &camera,
        &SceneDraw::default(),
        &[&mesh],
    );
    let edge = project(&camera, Vec3::new(-1.0, 0.0, 0.0));
    let brightest = (edge.0.saturating_sub(1)..=edge.0 + 1)
        .map(|x| pixel(&pixels, x, edge.1)[1])
        .max()
        .unwrap_or(0);
    assert!(
        brightest > 200,
        "left edge of the wireframe is white: {brightest}"
    );
    let [_, g, _, _] = pixel(&pixels, inside.0, inside.1);
    assert!(g < 120, "no surface in wireframe mode: {g}");
}

#[test]
fn buffers_and_target_are_reused_between_frames() {
    let Some(state) = test_gpu() else { return };
    let mut renderer = ViewportRenderer::new(&state.device, &state.adapter);
    let camera = front_camera(false);
    let mut scene = SceneDraw::default();
    let frame =
        |renderer: &mut ViewportRenderer, scene: &mut SceneDraw, lines: usize, size: [u32; 2]| {
            scene.clear();
            scene.lines.grid(10.0, 0.5);
            for i in 0..lines {
                let x = i as f32 * 1e-3;
                scene
                    .lines
                    .line(Vec3::new(x, 0.0, 0.0), Vec3::new(x, 1.0, 0.0), LINE_COLOR);
            }
            add_bone(scene);
            let frame = RenderFrame {
                size_px: size,
                pixels_per_point: 1.0,
                camera: &camera,
                scene,
                meshes: &[],
            };
            renderer.render(&state.device, &state.queue, &frame);
            (
                renderer.target_generation(),
                renderer.dynamic_buffer_bytes(),
            )
        };
    let big = frame(&mut renderer, &mut scene, 20_000, [WIDTH, HEIGHT]);
    let small = frame(&mut renderer, &mut scene, 10, [WIDTH, HEIGHT]);
    assert_eq!(
        big, small,
        "same size, fewer lines: no new target, no new buffers"
    );
    let capacity = scene.lines.vertices.capacity();
    frame(&mut renderer, &mut scene, 20_000, [WIDTH, HEIGHT]);
    assert_eq!(
        scene.lines.vertices.capacity(),
        capacity,
        "CPU list kept its allocation"
    );
    let resized = frame(&mut renderer, &mut scene, 10, [WIDTH + 10, HEIGHT]);
    assert_eq!(resized.0, big.0 + 1, "a resize recreates the target once");
    assert_eq!(
        renderer.target().map(|t| t.size()),
        Some([WIDTH + 10, HEIGHT])
    );
}

#[test]
fn the_viewport_shows_through_egui_in_kittest() {
    let Some(state) = test_gpu() else { return };
    let mut renderer = ViewportRenderer::new(&state.device, &state.adapter);
    let camera = front_camera(false);
    let mut scene = SceneDraw::default();
    add_bone(&mut scene);
    let ui_state = state.clone();
    let mut rect = None;
    let mut harness = egui_kittest::Harness::builder()
        .with_size(eframe::egui::vec2(WIDTH as f32, HEIGHT as f32))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            state.clone(),
        ))
        .build_ui(|ui| {
            let response =
                crate::app::render::show(ui, &ui_state, &mut renderer, &camera, &scene, &[]);
            rect = Some(response.rect);
        });
    harness.run();
    let image = harness.render().expect("kittest render");
    drop(harness);
    let rect = rect.expect("the viewport was laid out");
    assert!(
        rect.width() > 0.5 * WIDTH as f32 && rect.height() > 0.5 * HEIGHT as f32,
        "fills the space: {rect:?}"
    );
    let viewport = crate::app::render::viewport_rect(rect);
    let overlap = camera
        .world_to_screen(Vec3::new(0.0, 0.1, -1.0), viewport)
        .expect("visible");
    let (x, y) = (overlap.x as u32, overlap.y as u32);
    let (normal, on_face) = upper_front_face();
    let world = hit_on_plane_in(&camera, viewport, (x, y), on_face, normal);
    let flags = if renderer.formats().shader_encodes_srgb() {
        FLAG_ENCODE_SRGB
    } else {
        0
    };
    let size_px = [rect.width().round() as u32, rect.height().round() as u32];
    assert_eq!(
        renderer.target().map(|t| t.size()),
        Some(size_px),
        "target matches the rect at 1 px per point"
    );
    let uniforms = FrameUniforms::new(&camera, &renderer.style, size_px, 1.0, flags);
    let expected = expected_solid_rgba(&uniforms, world, normal, BONE_COLOR);
    assert_close(image.get_pixel(x, y).0, expected, 2, "egui shows the bone");
}

// ---------------------------------------------------------------------------------------------
// Camera (no GPU needed)

fn cameras() -> Vec<Camera> {
    let mut list = Vec::new();
    for orthographic in [false, true] {
        for (yaw, pitch) in [(0.0, 0.0), (0.7, 0.3), (-2.0, -1.2), (3.0, 1.5707964)] {
            list.push(Camera {
                target: Vec3::new(0.3, 1.1, -0.4),
                yaw,
                pitch,
                distance: 2.5,
                orthographic,
                fov_y: 0.8,
            });
        }
    }
    list
}

fn viewport() -> ViewportRect {
    ViewportRect {
        min: Vec2::new(40.0, 25.0),
        size: Vec2::new(800.0, 500.0),
    }
}

fn sample_points() -> Vec<Vec3> {
    vec![
        Vec3::new(0.2, 1.0, 0.1),
        Vec3::new(-0.5, 0.6, -0.9),
        Vec3::new(0.31, 1.15, -0.38),
        Vec3::new(1.0, 1.5, 0.4),
    ]
}

#[test]
fn the_target_projects_to_the_viewport_center() {
    for camera in cameras() {
        let screen = camera
            .world_to_screen(camera.target, viewport())
            .expect("target is in front");
        assert!(
            (screen - viewport().center()).length() < 1e-3,
            "{camera:?}: {screen}"
        );
    }
}

#[test]
fn the_ray_through_a_projected_point_passes_through_it() {
    for camera in cameras() {
        for point in sample_points() {
            let Some(screen) = camera.world_to_screen(point, viewport()) else {
                continue;
            };
            let (origin, direction) = camera.ray(screen, viewport());
            assert!((direction.length() - 1.0).abs() < 1e-5);
            let miss = (point - origin).cross(direction).length();
            assert!(miss < 1e-4, "{camera:?} {point}: misses by {miss}");
            assert!(
                (point - origin).dot(direction) > 0.0,
                "the point lies ahead of the ray origin"
            );
        }
    }
}

#[test]
fn zoom_keeps_the_point_under_the_cursor_fixed() {
    for mut camera in cameras() {
        for point in sample_points() {
            let Some(cursor) = camera.world_to_screen(point, viewport()) else {
                continue;
            };
            for wheel in [3.0, -2.0, 0.5] {
                // The point of the target's depth plane under the cursor, which the zoom scales about.
                let focus = camera.point_on_target_plane(cursor, viewport());
                assert!(
                    (camera.world_to_screen(focus, viewport()).expect("focus") - cursor).length()
                        < 1e-3
                );
                camera.zoom_to(wheel, cursor - viewport().min, viewport().size);
                // Every point on the cursor's ray stays put, but zooming in can pass the eye beyond
                // points nearer than the focus plane, and f32 precision limits points right in front
                // of the eye: check the sample point only when it is reasonably deep.
                let depth = (point - camera.eye()).dot(camera.forward());
                let deep_enough = depth > 0.25 * camera.distance;
                for fixed in [focus, point] {
                    if fixed == point && !deep_enough {
                        continue;
                    }
                    let after = camera.world_to_screen(fixed, viewport()).expect("in front");
                    assert!(
                        (after - cursor).length() < 1e-3,
                        "{camera:?} {fixed} wheel {wheel}: {cursor} -> {after}"
                    );
                }
            }
        }
    }
    let mut camera = Camera::default();
    let distance = camera.distance;
    camera.zoom_to(1.0, viewport().size / 2.0, viewport().size);
    assert!(
        (camera.distance - distance / 1.15).abs() < 1e-5,
        "one notch in divides the distance by 1.15"
    );
}

#[test]
fn pan_moves_the_target_plane_with_the_cursor() {
    for mut camera in cameras() {
        let anchor = camera.target;
        let delta = Vec2::new(37.0, -12.0);
        camera.pan(delta, viewport().size);
        let after = camera.world_to_screen(anchor, viewport()).expect("visible");
        assert!(
            (after - (viewport().center() + delta)).length() < 1e-3,
            "{camera:?}: {after}"
        );
    }
}

#[test]
fn world_per_pixel_is_one_pixel_on_screen() {
    for camera in cameras() {
        for point in sample_points() {
            let Some(screen) = camera.world_to_screen(point, viewport()) else {
                continue;
            };
            let step = camera.world_per_pixel(point, viewport().size.y);
            let moved = camera
                .world_to_screen(point + camera.up() * step, viewport())
                .expect("visible");
            // Moving up by one pixel's worth at that depth (exact at the view axis, close nearby).
            assert!(
                ((screen.y - moved.y) - 1.0).abs() < 0.05,
                "{camera:?} {point}: {}",
                screen.y - moved.y
            );
        }
    }
}

#[test]
fn a_point_behind_the_perspective_camera_has_no_screen_position() {
    let camera = front_camera(false);
    assert_eq!(
        camera.world_to_screen(Vec3::new(0.0, 0.0, 5.0), viewport()),
        None
    );
    assert!(
        front_camera(true)
            .world_to_screen(Vec3::new(0.0, 0.0, 5.0), viewport())
            .is_some()
    );
}

#[test]
fn projection_is_reversed_z() {
    for camera in cameras() {
        let clip_from_world = camera.clip_from_world(viewport().aspect());
        let depth = |distance: f32| {
            let clip = clip_from_world * (camera.eye() + camera.forward() * distance).extend(1.0);
            clip.z / clip.w
        };
        if camera.orthographic {
            assert!(depth(0.5) > depth(2.0) && depth(2.0) > depth(50.0));
        } else {
            assert!(
                (depth(camera.near()) - 1.0).abs() < 1e-4,
                "near plane at depth 1"
            );
            assert!(depth(1.0) > depth(10.0) && depth(10.0) > depth(1000.0) && depth(1000.0) > 0.0);
        }
        for d in [0.5, 2.5, 50.0] {
            assert!((0.0..=1.0).contains(&depth(d)), "{d}: {}", depth(d));
        }
    }
}

#[test]
fn standard_views_look_along_the_axes() {
    let cases = [
        (StandardView::Front, -Vec3::Z, Vec3::Y, Vec3::X),
        (StandardView::Back, Vec3::Z, Vec3::Y, -Vec3::X),
        (StandardView::Right, -Vec3::X, Vec3::Y, -Vec3::Z),
        (StandardView::Left, Vec3::X, Vec3::Y, Vec3::Z),
        (StandardView::Top, -Vec3::Y, -Vec3::Z, Vec3::X),
        (StandardView::Bottom, Vec3::Y, Vec3::Z, Vec3::X),
    ];
    for (view, forward, up, right) in cases {
        let mut camera = Camera::default();
        camera.set_view(view);
        assert!(
            camera.forward().abs_diff_eq(forward, 1e-6),
            "{view:?} forward {}",
            camera.forward()
        );
        assert!(
            camera.up().abs_diff_eq(up, 1e-6),
            "{view:?} up {}",
            camera.up()
        );
        assert!(
            camera.right().abs_diff_eq(right, 1e-6),
            "{view:?} right {}",
            camera.right()
        );
        // The basis is right-handed: right × up = back.
        assert!(
            camera
                .right()
                .cross(camera.up())
                .abs_diff_eq(-forward, 1e-6)
        );
    }
}

#[test]
fn orbit_turns_and_clamps_pitch() {
    let mut camera = front_camera(false);
    camera.orbit(-100.0, 0.0);
    assert!(
        (camera.yaw - 0.8).abs() < 1e-5,
        "dragging left swings the eye toward +X"
    );
    camera.orbit(0.0, 1e5);
    assert_eq!(camera.pitch, std::f32::consts::FRAC_PI_2);
    assert!(camera.up().is_finite() && (camera.up().length() - 1.0).abs() < 1e-5);
}

#[test]
fn framing_fits_the_sphere_in_view() {
    for mut camera in cameras() {
        for aspect_size in [Vec2::new(800.0, 500.0), Vec2::new(300.0, 900.0)] {
            let viewport = ViewportRect::from_size(aspect_size);
            let (center, radius) = (Vec3::new(1.0, 2.0, 3.0), 0.75);
            camera.frame(center, radius, viewport.aspect());
            let mut reach = 0.0f32;
            for i in 0..64 {
                for j in 0..32 {
                    let (theta, phi) = (
                        i as f32 / 64.0 * std::f32::consts::TAU,
                        j as f32 / 31.0 * std::f32::consts::PI,
                    );
                    let on_sphere = center
                        + radius
                            * Vec3::new(
                                phi.sin() * theta.cos(),
                                phi.cos(),
                                phi.sin() * theta.sin(),
                            );
                    let screen = camera
                        .world_to_screen(on_sphere, viewport)
                        .expect("in front");
                    let ndc = viewport.ndc_from_screen(screen).abs();
                    reach = reach.max(ndc.x).max(ndc.y);
                }
            }
            assert!(
                reach < 1.0 && reach > 0.8,
                "{camera:?} {aspect_size}: reaches {reach}"
            );
        }
    }
}

#[test]
fn sanitizing_repairs_garbage_and_keeps_good_cameras() {
    for camera in cameras() {
        assert_eq!(camera.sanitized(), camera);
    }
    let garbage = Camera {
        target: Vec3::new(f32::NAN, 0.0, 0.0),
        yaw: f32::INFINITY,
        pitch: 7.0,
        distance: -3.0,
        orthographic: false,
        fov_y: 0.0,
    };
    let repaired = garbage.sanitized();
    assert!(repaired.target.is_finite() && repaired.yaw.is_finite());
    assert_eq!(repaired.pitch, std::f32::consts::FRAC_PI_2);
    assert!(repaired.distance > 0.0 && repaired.fov_y > 0.0);
    let screen = repaired
        .world_to_screen(repaired.target, viewport())
        .expect("in front");
    assert!((screen - viewport().center()).length() < 1e-3);
}

#[test]
fn camera_round_trips_through_json_and_fills_missing_fields() {
    let camera = Camera {
        yaw: 1.0,
        orthographic: true,
        ..Camera::default()
    };
    let json = serde_json::to_string(&camera).expect("serialize");
    let back: Camera = serde_json::from_str(&json).expect("deserialize");
    assert_eq!(back, camera);
    let partial: Camera = serde_json::from_str(r#"{"distance": 7.0}"#).expect("partial");
    assert_eq!(
        partial,
        Camera {
            distance: 7.0,
            ..Camera::default()
        }
    );
}

#[test]
fn navigation_controls_orbit_pan_and_zoom_through_egui_input() {
    use eframe::egui::{self, Event, Modifiers, PointerButton, pos2, vec2};
    let start = Camera {
        yaw: 1.0,
        pitch: 0.2,
        ..Camera::default()
    };
    let mut harness = egui_kittest::Harness::builder()
        .with_size(vec2(400.0, 300.0))
        .build_ui_state(
            |ui, camera: &mut Camera| {
                let (rect, response) =
                    ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
                crate::app::render::camera_controls(
                    ui,
                    &response,
                    camera,
                    crate::app::render::viewport_rect(rect),
                );
            },
            start,
        );
    let center = pos2(200.0, 150.0);
    let drag = |harness: &mut egui_kittest::Harness<'_, Camera>,
                modifiers: Modifiers,
                offset: egui::Vec2| {
        harness.event(Event::PointerMoved(center));
        harness.run();
        harness.event_modifiers(
            Event::PointerButton {
                pos: center,
                button: PointerButton::Middle,
                pressed: true,
                modifiers,
            },
            modifiers,
        );
        harness.run();
        for step in 1..=10 {
            harness.event_modifiers(
                Event::PointerMoved(center + offset * (step as f32 / 10.0)),
                modifiers,
            );
            harness.run();
        }
        harness.event_modifiers(
            Event::PointerButton {
                pos: center + offset,
                button: PointerButton::Middle,
                pressed: false,
                modifiers,
            },
            modifiers,
        );
        harness.run();
    };

    // Dragging right with the middle button swings the eye toward −yaw; pitch is untouched.
    drag(&mut harness, Modifiers::NONE, vec2(60.0, 0.0));
    let orbited = *harness.state();
    assert!(
        orbited.yaw < start.yaw - 0.2 && orbited.yaw > start.yaw - 0.5,
        "yaw {}",
        orbited.yaw
    );
    assert_eq!(orbited.pitch, start.pitch);
    assert_eq!(orbited.target, start.target);

    // Shift + middle drag pans: the target moves, the angles stay.
    drag(&mut harness, Modifiers::SHIFT, vec2(0.0, 40.0));
    let panned = *harness.state();
    assert_eq!(
        (panned.yaw, panned.pitch, panned.distance),
        (orbited.yaw, orbited.pitch, orbited.distance)
    );
    assert!(
        panned.target.distance(orbited.target) > 0.05,
        "target moved {}",
        panned.target.distance(orbited.target)
    );

    // One wheel line at the center zooms in by one notch toward the target.
    harness.event(Event::PointerMoved(center));
    harness.run();
    harness.event(Event::MouseWheel {
        unit: egui::MouseWheelUnit::Line,
        delta: vec2(0.0, 1.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: Modifiers::NONE,
    });
    harness.run();
    let zoomed = *harness.state();
    assert!(
        (zoomed.distance - panned.distance / 1.15).abs() < 1e-3 * panned.distance,
        "distance {}",
        zoomed.distance
    );
    assert!(
        zoomed.target.distance(panned.target) < 1e-4,
        "zoom at the center keeps the target"
    );

    // Number keys pick standard views.
    harness.key_press(egui::Key::Num7);
    harness.run();
    assert_eq!(
        (harness.state().yaw, harness.state().pitch),
        StandardView::Top.yaw_pitch()
    );
}

// ---------------------------------------------------------------------------------------------
// Measurement (run with `--ignored --nocapture`): a 50k-vertex mesh plus 2k lines at 1280×720.

#[test]
#[ignore = "timing report, not a check"]
fn measure_frame_times() {
    let Some(state) = test_gpu() else { return };
    let renderer = ViewportRenderer::new(&state.device, &state.adapter);
    println!(
        "adapter: {:?}, formats {:?}",
        state.adapter.get_info().name,
        renderer.formats()
    );
    let camera = Camera::default();
    let (rings, sides) = (224u32, 224u32);
    let mut indices = Vec::new();
    for ring in 0..rings - 1 {
        for side in 0..sides {
            let next = (side + 1) % sides;
            let (a, b) = (ring * sides + side, ring * sides + next);
            indices.extend_from_slice(&[a, b, b + sides, a, b + sides, a + sides]);
        }
    }
    let mut mesh = MeshGpu::new(&state.device, renderer.pipelines(), &indices, rings * sides)
        .expect("50k vertices fit");
    mesh.display = MeshDisplay::SolidAndWireframe;
    let vertices: Vec<SolidVertex> = (0..rings * sides)
        .map(|i| {
            let (ring, side) = (
                (i / sides) as f32 / (rings - 1) as f32,
                (i % sides) as f32 / sides as f32,
            );
            let (theta, phi) = (side * std::f32::consts::TAU, ring * std::f32::consts::PI);
            let normal = Vec3::new(phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin());
            SolidVertex {
                pos: (Vec3::new(0.0, 1.0, 0.0) + 0.6 * normal).to_array(),
                normal: normal.to_array(),
                color: [0.7, 0.7, 0.7, 1.0],
            }
        })
        .collect();
    let mut scene = SceneDraw::default();
    let fill = |scene: &mut SceneDraw| {
        scene.clear();
        scene.lines.grid(10.0, 0.5);
        let grid_segments = scene.lines.segment_count();
        for i in 0..2000usize.saturating_sub(grid_segments) {
            let x = i as f32 * 1e-3;
            scene
                .lines
                .line(Vec3::new(x, 0.0, 1.0), Vec3::new(x, 1.0, 1.0), LINE_COLOR);
        }
        for i in 0..60 {
            let x = i as f32 * 0.05;
            scene.solids.octahedral_bone(
                &Mat4::from_translation(Vec3::new(x, 0.0, 0.5)),
                Vec3::ZERO,
                Vec3::Y * 0.3,
                BONE_COLOR,
            );
            scene
                .solids
                .sphere(Vec3::new(x, 0.0, 0.5), 0.02, BONE_COLOR);
        }
    };
    let frames = 20;
    let sampled = renderer.formats();
    let single = TargetFormats {
        sample_count: 1,
        ..sampled
    };
    for (formats, display) in [
        (sampled, MeshDisplay::SolidAndWireframe),
        (sampled, MeshDisplay::Solid),
        (sampled, MeshDisplay::Hidden),
        (single, MeshDisplay::SolidAndWireframe),
        (single, MeshDisplay::Hidden),
    ] {
        let mut renderer = ViewportRenderer::with_formats(&state.device, formats);
        mesh.display = display;
        let (mut fill_s, mut encode_s, mut upload_s, mut total_s) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for frame in 0..frames + 3 {
            let started = std::time::Instant::now();
            fill(&mut scene);
            let filled = std::time::Instant::now();
            mesh.write_vertices(&state.queue, &vertices);
            let uploaded = std::time::Instant::now();
            let render_frame = RenderFrame {
                size_px: [1280, 720],
                pixels_per_point: 1.0,
                camera: &camera,
                scene: &scene,
                meshes: &[&mesh],
            };
            renderer.render(&state.device, &state.queue, &render_frame);
            let submitted = std::time::Instant::now();
            crate::app::render::testing::wait_idle(&state.device).expect("gpu finished");
            let done = std::time::Instant::now();
            if frame >= 3 {
                fill_s += (filled - started).as_secs_f64();
                upload_s += (uploaded - filled).as_secs_f64();
                encode_s += (submitted - uploaded).as_secs_f64();
                total_s += (done - started).as_secs_f64();
            }
        }
        let ms = |seconds: f64| seconds * 1000.0 / frames as f64;
        println!(
            "{}x MSAA, mesh {display:?}: fill {:.3} ms, mesh upload {:.3} ms, upload+encode+submit {:.3} ms, frame incl. GPU {:.1} ms",
            formats.sample_count,
            ms(fill_s),
            ms(upload_s),
            ms(encode_s),
            ms(total_s)
        );
    }
    println!(
        "{} line segments, {} solid vertices, mesh {} vertices / {} triangles / {} edges",
        scene.lines.segment_count(),
        scene.solids.vertex_count(),
        mesh.vertex_count(),
        mesh.triangle_count(),
        mesh.edge_count()
    );
}
