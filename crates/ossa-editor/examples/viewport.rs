//! A visual check of the viewport renderer: a ground grid, a swaying chain of octahedral bones
//! with joint spheres, a bending tube mesh rewritten every frame, and a gizmo ring on top.
//!
//! Run: `cargo run --example viewport`. Middle drag (or Alt + drag) orbits, Shift pans, the wheel
//! zooms toward the cursor, 1/3/7 (+Ctrl) pick the standard views and 5 toggles orthographic.
//! Flags for screenshots: `--ortho`, `--xray`, `--wireframe`, `--zoom <points per pixel factor>`.

use std::time::Instant;

use eframe::egui;
use glam::{Mat4, Quat, Vec3};
use ossa_editor::app::camera::Camera;
use ossa_editor::app::render::{
    self, ArcShape, MeshDisplay, MeshGpu, SceneDraw, SolidVertex, ViewportRenderer, palette,
};

/// Rings and segments around the tube.
const TUBE_RINGS: u32 = 64;
const TUBE_SIDES: u32 = 32;
/// Bone lengths of the chain, root first.
const BONE_LENGTHS: [f32; 4] = [0.5, 0.45, 0.4, 0.3];

fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1100.0, 720.0]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(
        "ossa viewport demo",
        options,
        Box::new(|cc| Ok(Box::new(Demo::new(cc)?))),
    )
}

/// The demo's state.
struct Demo {
    camera: Camera,
    renderer: ViewportRenderer,
    scene: SceneDraw,
    tube: MeshGpu,
    tube_vertices: Vec<SolidVertex>,
    start: Instant,
    cpu_ms: f32,
    xray: bool,
}

impl Demo {
    fn new(
        cc: &eframe::CreationContext<'_>,
    ) -> Result<Self, Box<dyn std::error::Error + Send + Sync>> {
        let state = cc
            .wgpu_render_state
            .as_ref()
            .ok_or("the demo needs the wgpu renderer")?;
        let renderer = ViewportRenderer::new(&state.device, &state.adapter);
        let indices = tube_indices();
        let vertex_count = (TUBE_RINGS + 1) * TUBE_SIDES;
        let tube = MeshGpu::new(&state.device, renderer.pipelines(), &indices, vertex_count)?;
        let args: Vec<String> = std::env::args().collect();
        let flag = |name: &str| args.iter().any(|arg| arg == name);
        if let Some(zoom) = args
            .iter()
            .position(|arg| arg == "--zoom")
            .and_then(|i| args.get(i + 1)?.parse().ok())
        {
            cc.egui_ctx.set_zoom_factor(zoom);
        }
        let mut tube = tube;
        if flag("--wireframe") {
            tube.display = MeshDisplay::Wireframe;
            tube.set_wire_color(&state.queue, [0.0; 4]);
        }
        Ok(Self {
            camera: Camera {
                orthographic: flag("--ortho"),
                ..Camera::default()
            },
            renderer,
            scene: SceneDraw::default(),
            tube,
            tube_vertices: Vec::with_capacity(vertex_count as usize),
            start: Instant::now(),
            cpu_ms: 0.0,
            xray: flag("--xray"),
        })
    }

    /// Fills the draw lists for time `t` seconds.
    fn fill_scene(&mut self, t: f32) {
        let scene = &mut self.scene;
        scene.clear();
        scene.lines.grid(10.0, 0.5);
        scene.lines.axes(Vec3::ZERO, 0.3, 2.0);

        // A chain of bones swaying about Z and X.
        let mut world_from_bone = Mat4::from_translation(Vec3::new(-0.8, 0.0, 0.0));
        for (index, &length) in BONE_LENGTHS.iter().enumerate() {
            let phase = t * 1.3 + index as f32 * 0.7;
            let bend = Quat::from_rotation_z(0.35 * phase.sin())
                * Quat::from_rotation_x(0.2 * (0.6 * phase).cos());
            world_from_bone *= Mat4::from_quat(bend);
            let tail = Vec3::new(0.0, length, 0.0);
            let color = if index == 2 {
                palette::BONE_ACTIVE
            } else {
                palette::BONE
            };
            let (lines, solids) = if self.xray {
                (&mut scene.overlay_lines, &mut scene.overlay_solids)
            } else {
                (&mut scene.lines, &mut scene.solids)
            };
            solids.octahedral_bone(&world_from_bone, Vec3::ZERO, tail, color);
            lines.octahedral_bone_outline(
                &world_from_bone,
                Vec3::ZERO,
                tail,
                palette::BONE_OUTLINE,
                1.5,
            );
            solids.sphere(
                world_from_bone.transform_point3(Vec3::ZERO),
                0.025,
                palette::JOINT,
            );
            if index == 2 {
                // A rotate-gizmo ring around the active bone's head, and its hinge range.
                let head = world_from_bone.transform_point3(Vec3::ZERO);
                let axis = world_from_bone.transform_vector3(Vec3::Z).normalize();
                scene
                    .overlay_lines
                    .circle(head, axis, 0.22, palette::AXIS_Z, 3.0);
                let range = ArcShape {
                    center: head,
                    normal: axis,
                    zero_direction: world_from_bone.transform_vector3(Vec3::Y),
                    radius: 0.16,
                    from: -0.6,
                    to: 1.0,
                };
                scene.lines.arc(&range, [1.0, 0.8, 0.2, 1.0], 2.0);
            }
            world_from_bone *= Mat4::from_translation(tail);
        }
        // The gizmo's handle: a cone pointing up from the origin, on top of everything.
        scene.overlay_solids.cone(
            Vec3::new(0.9, 0.9, 0.0),
            Vec3::new(0.9, 1.05, 0.0),
            0.035,
            palette::AXIS_Y,
        );
        scene.overlay_lines.wide_line(
            Vec3::new(0.9, 0.5, 0.0),
            Vec3::new(0.9, 0.9, 0.0),
            palette::AXIS_Y,
            2.5,
        );
        self.fill_tube(t);
    }

    /// The tube's vertices at time `t`: it bends as a skinned mesh would.
    fn fill_tube(&mut self, t: f32) {
        self.tube_vertices.clear();
        let bend = 0.8 * (0.7 * t).sin();
        for ring in 0..=TUBE_RINGS {
            let v = ring as f32 / TUBE_RINGS as f32;
            let angle = bend * v;
            let spine = Vec3::new(0.9 + 0.6 * angle.sin() * 0.5, 0.05 + v * 0.6, -0.6);
            let frame = Quat::from_rotation_z(-angle);
            let weight_color = [0.2 + 0.8 * v, 0.35, 1.0 - 0.8 * v, 1.0];
            for side in 0..TUBE_SIDES {
                let theta = side as f32 / TUBE_SIDES as f32 * std::f32::consts::TAU;
                let normal = frame * Vec3::new(theta.cos(), 0.0, theta.sin());
                self.tube_vertices.push(SolidVertex {
                    pos: (spine + normal * 0.12).to_array(),
                    normal: normal.to_array(),
                    color: weight_color,
                });
            }
        }
    }
}

impl eframe::App for Demo {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let Some(state) = frame.wgpu_render_state().cloned() else {
            return;
        };
        egui::Panel::left("demo controls").show(ui, |ui| {
            ui.heading("Viewport demo");
            ui.checkbox(&mut self.camera.orthographic, "Orthographic");
            ui.checkbox(&mut self.xray, "X-ray bones");
            for (label, display) in [
                ("Solid", MeshDisplay::Solid),
                ("Wireframe", MeshDisplay::Wireframe),
                ("Solid + wire", MeshDisplay::SolidAndWireframe),
            ] {
                ui.radio_value(&mut self.tube.display, display, label);
            }
            ui.label(format!("CPU per frame: {:.2} ms", self.cpu_ms));
            ui.label(format!(
                "{} line segments, {} solid vertices",
                self.scene.lines.segment_count() + self.scene.overlay_lines.segment_count(),
                self.scene.solids.vertex_count() + self.scene.overlay_solids.vertex_count()
            ));
        });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE)
            .show(ui, |ui| {
                let started = Instant::now();
                self.fill_scene(self.start.elapsed().as_secs_f32());
                self.tube.write_vertices(&state.queue, &self.tube_vertices);
                let response = render::show(
                    ui,
                    &state,
                    &mut self.renderer,
                    &self.camera,
                    &self.scene,
                    &[&self.tube],
                );
                self.cpu_ms = started.elapsed().as_secs_f32() * 1000.0;
                render::camera_controls(
                    ui,
                    &response,
                    &mut self.camera,
                    render::viewport_rect(response.rect),
                );
            });
        ui.ctx().request_repaint();
    }
}

/// Triangle indices of a tube of `TUBE_RINGS` × `TUBE_SIDES` quads.
fn tube_indices() -> Vec<u32> {
    let mut indices = Vec::with_capacity((TUBE_RINGS * TUBE_SIDES * 6) as usize);
    for ring in 0..TUBE_RINGS {
        for side in 0..TUBE_SIDES {
            let next = (side + 1) % TUBE_SIDES;
            let (a, b) = (ring * TUBE_SIDES + side, ring * TUBE_SIDES + next);
            let (c, d) = (a + TUBE_SIDES, b + TUBE_SIDES);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    indices
}
