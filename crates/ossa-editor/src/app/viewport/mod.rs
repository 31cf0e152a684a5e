//! The editor's 3D viewport: the skeleton (solid octahedral bones, joints, pins, hinge ranges and
//! slider rails of the selection), the skinned meshes, a ground grid, the joint gizmo, IK
//! dragging, and Blender-style navigation.
//!
//! [`ViewportState`] is a [`Panel`] like every other: each frame it fills the reused
//! [`SceneDraw`], renders it through [`crate::app::render`] (or paints a 2D fallback when there
//! is no wgpu render state), turns pointer input into [`Command`]s and paints the egui overlays.
//! Its keys (views, framing, pins) arrive as commands the app hands to its methods
//! ([`ViewportState::set_view`], [`ViewportState::frame_all`], …). All kinematics come from the
//! model (FK from the app, IK from [`crate::model::ik`]).

pub mod cleanup_ghost;
pub mod draw_bones;
pub mod frames;
pub mod gizmo;
pub mod hint;
pub mod ik_drag;
mod input;
pub mod lab_scene;
pub mod mesh_view;
pub mod onion;
pub mod overlays;
pub mod pick;
pub mod pole;
pub mod toolbar;
pub mod trail;
pub mod transform;
pub mod transform_modal;

use crate::model::clock::Instant;

use eframe::egui;
use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use self::draw_bones::BoneStyle;
use self::gizmo::{Gizmo, GizmoDrag, Handle};
use self::hint::CoordinateHint;
use self::ik_drag::{IkBuffers, IkDrag, IkOptions, IkReadout};
use self::mesh_view::{MeshMode, MeshOptions, MeshRevisions, MeshView, WeightView};
use super::camera::{Camera, StandardView, ViewportRect};
use super::command::Command;
use super::panels::ik_panel::IkPanel;
use super::panels::notifications::Level;
use super::panels::{Panel, ViewContext};
use super::render::{self, SceneDraw, TargetFormats, ViewportRenderer};
use crate::model::animation::OnionSpacing;
use crate::model::skinning::SkinningMethod;

/// The key under which [`ViewOptions`] live in eframe's storage.
pub const VIEW_OPTIONS_KEY: &str = "ossa.viewport";

/// The viewport's persisted options (camera, View menu, IK settings).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewOptions {
    /// The camera.
    pub camera: Camera,
    /// Draw the bones in front of the meshes (Blender's "In Front"; on by default, so that bones
    /// inside a skinned body stay visible and clickable).
    pub in_front: bool,
    /// Draw the selected bone's motion trail over the clip.
    pub trail: bool,
    /// Show the hovered bone's name next to the cursor.
    pub names_on_hover: bool,
    /// Draw the ground grid.
    pub grid: bool,
    /// How meshes are drawn.
    pub mesh_mode: MeshMode,
    /// Skinning method of the meshes.
    pub skinning: SkinningMethod,
    /// LBS and DQS side by side.
    pub compare: bool,
    /// What mesh colors show.
    pub weights: WeightView,
    /// Draw onion-skin ghosts of the animation.
    pub onion: bool,
    /// Ghosts on each side.
    pub onion_count: usize,
    /// Ghosts at the neighbouring keys or every frame.
    pub onion_spacing: OnionSpacing,
    /// IK drag settings.
    pub ik: IkOptions,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            camera: Camera::default(),
            in_front: true,
            trail: false,
            names_on_hover: true,
            grid: true,
            mesh_mode: MeshMode::Solid,
            skinning: SkinningMethod::Lbs,
            compare: false,
            weights: WeightView::Off,
            onion: false,
            onion_count: 2,
            onion_spacing: OnionSpacing::Keys,
            ik: IkOptions::default(),
        }
    }
}

/// Smoothed CPU time of the viewport's own work per frame.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct FrameTimings {
    /// Filling the draw lists and skinning, milliseconds.
    pub fill_ms: f32,
    /// Skinning the meshes and writing their vertices, milliseconds.
    pub skin_ms: f32,
    /// Uploading, encoding and submitting the render passes, milliseconds (on a software
    /// rasterizer this includes rendering).
    pub render_ms: f32,
    /// The last frame's `fill_ms`, `skin_ms` and `render_ms`, unsmoothed.
    pub last_ms: LastFrameMs,
    /// Frames measured.
    pub frames: u64,
}

/// One frame's viewport timings, milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LastFrameMs {
    /// Filling the draw lists and skinning.
    pub fill: f32,
    /// Skinning and writing vertices.
    pub skin: f32,
    /// Uploading, encoding and submitting.
    pub render: f32,
}

impl FrameTimings {
    fn add(&mut self, fill_ms: f32, skin_ms: f32, render_ms: f32) {
        let k = if self.frames == 0 { 1.0 } else { 0.05 };
        self.fill_ms += (fill_ms - self.fill_ms) * k;
        self.skin_ms += (skin_ms - self.skin_ms) * k;
        self.render_ms += (render_ms - self.render_ms) * k;
        self.last_ms = LastFrameMs {
            fill: fill_ms,
            skin: skin_ms,
            render: render_ms,
        };
        self.frames += 1;
    }
}

/// A drag in progress.
#[derive(Clone, Debug, PartialEq)]
enum Drag {
    /// Moving a joint with its gizmo.
    Gizmo(GizmoDrag),
    /// Dragging a bone end by IK.
    Ik(IkDrag),
    /// Dragging a limb's pole handle.
    Pole(pole::PoleDrag),
    /// A selection box from empty space: (press, cursor), screen points.
    Box(Vec2, Vec2),
}

/// Everything the viewport keeps between frames (owned by the app).
#[derive(Default)]
pub struct ViewportState {
    /// Persisted options.
    pub options: ViewOptions,
    /// Use a single-sampled target (tests on software rasterizers set this for speed).
    pub single_sampled: bool,
    renderer: Option<ViewportRenderer>,
    scene: SceneDraw,
    viewport: Option<ViewportRect>,
    hover: Option<usize>,
    hover_handle: Option<Handle>,
    gizmo: Option<Gizmo>,
    drag: Option<Drag>,
    ik: IkBuffers,
    chain: Vec<usize>,
    chain_total: usize,
    readout: Option<IkReadout>,
    meshes: MeshView,
    mesh_error_reported: bool,
    framed: Option<(String, usize)>,
    timings: FrameTimings,
    onion: onion::OnionCache,
    cleanup_ghost: cleanup_ghost::CleanupGhost,
    pose: Vec<f64>,
    /// The coordinate whose row the pointer is over (or whose slider is dragged), set by the
    /// app each frame: its ring or arrow is highlighted on its bone.
    pub hovered_dof: Option<usize>,
    hint: Option<CoordinateHint>,
    readout_text: String,
    readout_at: Option<Vec3>,
    trail: trail::TrailView,
    /// What the rotation lab draws this frame (filled by the lab before the viewport draws).
    pub lab: lab_scene::LabScene,

    transform: Option<transform::ActiveTransform>,
    /// A click ended a modal transform: the pointer input is ignored until the buttons are up.
    swallow_click: bool,
}

impl ViewportState {
    /// A viewport with the options saved in `storage` (defaults when absent or unreadable).
    pub fn load(storage: Option<&dyn eframe::Storage>) -> ViewportState {
        let options = storage
            .and_then(|s| eframe::get_value::<ViewOptions>(s, VIEW_OPTIONS_KEY))
            .unwrap_or_default();
        ViewportState {
            options: ViewOptions {
                camera: options.camera.sanitized(),
                ..options
            },
            ..ViewportState::default()
        }
    }

    /// Saves the options into `storage`.
    pub fn save(&self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, VIEW_OPTIONS_KEY, &self.options);
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.options.camera
    }

    /// World-space bounds of the meshes last drawn (both copies when comparing).
    pub fn mesh_bounds(&self) -> Option<(Vec3, Vec3)> {
        self.meshes.bounds()
    }

    /// The viewport rectangle of the last frame (screen points), once drawn.
    pub fn viewport(&self) -> Option<ViewportRect> {
        self.viewport
    }

    /// The bone under the cursor.
    pub fn hovered(&self) -> Option<usize> {
        self.hover
    }

    /// The IK target of the drag in progress, world meters.
    pub fn ik_target(&self) -> Option<Vec3> {
        match &self.drag {
            Some(Drag::Ik(d)) => Some(d.target),
            _ => None,
        }
    }

    /// What the last IK solve did (live during a drag).
    pub fn ik_readout(&self) -> Option<&IkReadout> {
        self.readout.as_ref()
    }

    /// The gizmo of the selection as drawn in the last frame.
    pub fn gizmo(&self) -> Option<&Gizmo> {
        self.gizmo.as_ref()
    }

    /// The highlight of the hovered coordinate (its ring or arrow on its bone), as drawn.
    pub fn coordinate_hint(&self) -> Option<&CoordinateHint> {
        self.hint.as_ref()
    }

    /// The value read-out next to the gizmo ("elbow_l.angle 42.0°") while a coordinate is
    /// hovered or its gizmo dragged.
    pub fn readout(&self) -> Option<&str> {
        self.readout_at
            .is_some()
            .then_some(self.readout_text.as_str())
            .filter(|t| !t.is_empty())
    }

    /// The motion trail samples drawn (empty when the trail is off or nothing is selected).
    pub fn trail(&self) -> &[crate::model::animation::TrailSample] {
        self.trail.samples()
    }

    /// World points above the LBS and the DQS copy where their labels go (`None` unless the
    /// comparison is shown).
    pub fn compare_anchors(&self) -> Option<[Vec3; 2]> {
        self.meshes.compare_anchors()
    }

    /// Whether a gizmo or IK drag is in progress.
    pub fn dragging(&self) -> bool {
        self.drag.is_some()
    }

    /// Smoothed CPU time of the viewport per frame.
    pub fn timings(&self) -> FrameTimings {
        self.timings
    }

    /// Total vertices and triangles of the document's meshes shown (for the status bar).
    pub fn mesh_counts(doc: &crate::model::document::Document) -> (usize, usize) {
        mesh_view::mesh_counts(&doc.meshes)
    }

    /// The ghost of the original motion after a mocap cleanup.
    pub fn cleanup_ghost(&self) -> &cleanup_ghost::CleanupGhost {
        &self.cleanup_ghost
    }

    /// The IK panel (settings, pin button, live read-out) over this viewport's IK state.
    pub fn ik_panel(&mut self) -> IkPanel<'_> {
        let dragging = match &self.drag {
            Some(Drag::Ik(d)) => Some(d.bone),
            _ => None,
        };
        IkPanel {
            options: &mut self.options.ik,
            readout: self.readout.as_ref(),
            dragging,
            chain_total: self.chain_total,
        }
    }

    /// Looks along one of the six axes.
    pub fn set_view(&mut self, view: StandardView) {
        self.options.camera.set_view(view);
    }

    /// Switches between perspective and orthographic projection.
    pub fn toggle_projection(&mut self) {
        let camera = &mut self.options.camera;
        camera.orthographic = !camera.orthographic;
    }

    /// Fits the camera to the whole rig and the shown meshes (once the viewport was drawn).
    pub fn frame_all(&mut self, view: &ViewContext) {
        if let Some(viewport) = self.viewport {
            let meshes = self.meshes.bounds();
            frame_all(&mut self.options.camera, view, viewport, meshes);
        }
    }

    /// Fits the camera to the selected bone (the whole rig when none is selected).
    pub fn frame_selected(&mut self, view: &ViewContext) {
        if let Some(viewport) = self.viewport {
            let meshes = self.meshes.bounds();
            frame_selected(&mut self.options.camera, view, viewport, meshes);
        }
    }
}

impl Panel for ViewportState {
    /// Draws the viewport into the rest of `ui` and pushes what the user asked for.
    ///
    /// `view.render_state` supplies the GPU; without one (headless tests, a GL backend) the bones
    /// are painted as lines and everything else (picking, gizmo, IK) works the same.
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        let state = self;
        ui.spacing_mut().item_spacing.y = 0.0;
        toolbar::toolbar(ui, &mut state.options, view.document);
        let rect = ui.available_rect_before_wrap();
        let viewport = render::viewport_rect(rect);
        state.viewport = Some(viewport);
        frame_new_document(state, view, viewport);

        let started = Instant::now();
        fill(state, view, viewport);
        let filled = Instant::now();
        let (response, skinned) = match view.render_state {
            Some(rs) => render_scene(ui, rs, state, view),
            None => (fallback(ui, state, view, rect, viewport), filled),
        };
        let rendered = Instant::now();
        let ms = |from: Instant, to: Instant| (to - from).as_secs_f32() * 1e3;
        state.timings.add(
            ms(started, filled),
            ms(filled, skinned),
            ms(skinned, rendered),
        );
        if let Some(e) = &state.meshes.error
            && !state.mesh_error_reported
        {
            state.mesh_error_reported = true;
            out.push(Command::Notify(Level::Warning, e.clone()));
        }
        input::pointer(ui, &response, state, view, viewport, out);
        paint_overlays(ui, &response, state, view);
    }
}

/// Skins the meshes and renders the scene through wgpu; returns the viewport's response and when
/// the skinning finished.
fn render_scene(
    ui: &mut egui::Ui,
    rs: &eframe::egui_wgpu::RenderState,
    state: &mut ViewportState,
    view: &ViewContext,
) -> (egui::Response, Instant) {
    let mesh_options = MeshOptions {
        mode: state.options.mesh_mode,
        method: state.options.skinning,
        compare: state.options.compare,
        weights: state.options.weights,
        selection: view.selection,
    };
    let single = state.single_sampled;
    let renderer = state.renderer.get_or_insert_with(|| {
        let formats = TargetFormats::for_adapter(&rs.adapter);
        ViewportRenderer::with_formats(
            &rs.device,
            if single {
                formats.single_sampled()
            } else {
                formats
            },
        )
    });
    state.meshes.update(
        rs,
        renderer,
        &view.document.meshes,
        view.world_from_bone,
        MeshRevisions {
            meshes: view.rig_revision,
            pose: view.revision,
        },
        mesh_options,
        state.options.camera.right(),
    );
    let skinned = Instant::now();
    let camera = state.options.camera;
    let (scene, meshes) = (&state.scene, &state.meshes);
    let response = meshes.with_gpu_meshes(mesh_options.compare, |gpu| {
        render::show(ui, rs, renderer, &camera, scene, gpu)
    });
    (response, skinned)
}

/// Paints the bones as lines (no GPU); returns the viewport's response.
fn fallback(
    ui: &mut egui::Ui,
    state: &ViewportState,
    view: &ViewContext,
    rect: egui::Rect,
    viewport: ViewportRect,
) -> egui::Response {
    let (rect, response) = ui.allocate_exact_size(rect.size(), egui::Sense::click_and_drag());
    let painter = ui.painter_at(rect);
    overlays::fallback_bones(
        &painter,
        viewport,
        &state.options.camera,
        view.document,
        view.world_from_bone,
        view.selection,
        state.hover,
    );
    response
}

/// The view's name, the orientation gizmo and the hovered bone's name over the viewport.
fn paint_overlays(
    ui: &egui::Ui,
    response: &egui::Response,
    state: &ViewportState,
    view: &ViewContext,
) {
    let painter = ui.painter_at(response.rect);
    let pins = if view.document.pins.is_empty() {
        ""
    } else {
        " · pinned bones hold during IK"
    };
    overlays::view_label(&painter, response.rect, &state.options.camera, pins);
    let camera = &state.options.camera;
    let viewport = state.viewport;
    let screen = |p: Vec3| {
        let s = camera.world_to_screen(p, viewport?)?;
        Some(egui::pos2(s.x, s.y))
    };
    if let Some(anchors) = state.meshes.compare_anchors() {
        for (anchor, text) in anchors.into_iter().zip(["LBS", "DQS"]) {
            if let Some(at) = screen(anchor) {
                overlays::tag(&painter, at, text);
            }
        }
    }
    for &(at, text) in &state.lab.tags {
        if let Some(at) = screen(at) {
            overlays::tag(&painter, at, text);
        }
    }
    if let (Some(text), Some(at)) = (state.readout(), state.readout_at.and_then(screen)) {
        overlays::tag(&painter, at, text);
    }
    if let Some(Drag::Box(a, b)) = &state.drag {
        painter.rect_stroke(
            egui::Rect::from_two_pos(egui::pos2(a.x, a.y), egui::pos2(b.x, b.y)),
            0.0,
            egui::Stroke::new(1.0, egui::Color32::from_rgb(120, 170, 255)),
            egui::StrokeKind::Inside,
        );
    }
    overlays::orientation_gizmo(&painter, response.rect, &state.options.camera);
    if state.options.names_on_hover
        && state.drag.is_none()
        && let (Some(b), Some(cursor)) = (state.hover, response.hover_pos())
        && let Some(bone) = view.document.skeleton.bones().get(b)
    {
        overlays::bone_name(&painter, cursor, &bone.name);
    }
}

/// Frames the whole rig when a different document shows up.
fn frame_new_document(state: &mut ViewportState, ctx: &ViewContext, viewport: ViewportRect) {
    let doc = ctx.document;
    let same = state
        .framed
        .as_ref()
        .is_some_and(|(name, n)| *name == doc.name && *n == doc.skeleton.len());
    if same || ctx.world_from_bone.len() != doc.skeleton.len() {
        return;
    }
    state.framed = Some((doc.name.clone(), doc.skeleton.len()));
    state.drag = None;
    state.transform = None;
    state.readout = None;
    // Bones only: the mesh view may still hold the previous document's meshes.
    frame_all(&mut state.options.camera, ctx, viewport, None);
}

/// Fits the camera to every bone and to the shown meshes' bounds `meshes` (`(lo, hi)`).
fn frame_all(
    camera: &mut Camera,
    ctx: &ViewContext,
    viewport: ViewportRect,
    meshes: Option<(Vec3, Vec3)>,
) {
    let (mut lo, mut hi) = meshes.unwrap_or((Vec3::INFINITY, Vec3::NEG_INFINITY));
    for (world, bone) in ctx
        .world_from_bone
        .iter()
        .zip(ctx.document.skeleton.bones())
    {
        let (head, tail) = pick::bone_segment(world, bone);
        lo = lo.min(head).min(tail);
        hi = hi.max(head).max(tail);
    }
    if lo.is_finite() && hi.is_finite() {
        camera.frame(
            (lo + hi) * 0.5,
            ((hi - lo).length() * 0.5).max(0.05),
            viewport.aspect(),
        );
    }
}

/// Fits the camera to the selected bone.
fn frame_selected(
    camera: &mut Camera,
    ctx: &ViewContext,
    viewport: ViewportRect,
    meshes: Option<(Vec3, Vec3)>,
) {
    let Some((world, bone)) = ctx.selection.and_then(|b| {
        Some((
            ctx.world_from_bone.get(b)?,
            ctx.document.skeleton.bones().get(b)?,
        ))
    }) else {
        frame_all(camera, ctx, viewport, meshes);
        return;
    };
    let (head, tail) = pick::bone_segment(world, bone);
    camera.frame(
        (head + tail) * 0.5,
        (head.distance(tail) * 0.75).max(0.08),
        viewport.aspect(),
    );
}

/// Fills the draw lists for this frame (no allocation once the lists have grown).
fn fill(state: &mut ViewportState, ctx: &ViewContext, viewport: ViewportRect) {
    let doc = ctx.document;
    let camera = state.options.camera;
    state.scene.clear();
    if state.options.grid {
        let step = 10f32.powf(camera.distance.max(1e-3).log10().floor()) * 0.25;
        state.scene.lines.grid(step * 40.0, step);
    }
    if ctx.world_from_bone.len() != doc.skeleton.len() {
        state.gizmo = None;
        return;
    }
    if state.options.onion {
        let (count, spacing) = (state.options.onion_count, state.options.onion_spacing);
        state.onion.update(doc, ctx.revision, count, spacing);
        state.onion.draw(&mut state.scene.lines, doc);
    }
    state.cleanup_ghost.update(doc, ctx.revision);
    state.cleanup_ghost.draw(&mut state.scene.lines, doc);
    match &state.drag {
        Some(Drag::Ik(d)) => {
            state.chain_total = ik_drag::chain_bones(
                &doc.skeleton,
                (d.bone, d.point),
                (state.options.ik.chain, d.limb_joints),
                state.options.ik.lock_root,
                &mut state.chain,
            );
        }
        _ => state.chain.clear(),
    }
    let style = BoneStyle {
        selection: ctx.selection,
        selected: ctx.selected,
        hover: state.hover,
        chain: &state.chain,
        xray: state.options.in_front,
    };
    draw_bones::draw_skeleton(&mut state.scene, doc, ctx.world_from_bone, &style);
    state.scene.lines.extend(&state.lab.lines);
    state.scene.overlay_lines.extend(&state.lab.overlay);
    state.gizmo = match &state.drag {
        Some(Drag::Ik(_) | Drag::Pole(_)) => None,
        _ => ctx.selection.and_then(|b| {
            gizmo::layout(
                &doc.skeleton,
                ctx.world_from_bone,
                &doc.pose,
                b,
                &camera,
                viewport,
            )
        }),
    };
    if let Some(g) = &state.gizmo {
        let active = match &state.drag {
            Some(Drag::Gizmo(d)) => Some(d.handle),
            _ => state.hover_handle,
        };
        g.draw(&mut state.scene, &camera, active);
    }
    fill_hints(state, ctx, viewport);
    transform::draw_axis(
        &mut state.scene.overlay_lines,
        state.transform.as_ref(),
        &camera,
    );
    draw_pole(state, ctx, viewport);
    if let Some(Drag::Ik(d)) = &state.drag {
        let effector = ctx.world_from_bone[d.bone].transform_point3(d.point);
        draw_ik_target(
            &mut state.scene.overlay_lines,
            &camera,
            viewport,
            effector,
            d.target,
        );
    }
}

/// The pole handle of the selected (or IK-dragged) bone's limb.
fn draw_pole(state: &mut ViewportState, ctx: &ViewContext, viewport: ViewportRect) {
    let (bone, active) = match &state.drag {
        Some(Drag::Ik(d)) => (Some(d.bone), false),
        Some(Drag::Pole(p)) => (Some(p.limb.end), true),
        _ => (ctx.selection, false),
    };
    let skeleton = &ctx.document.skeleton;
    if let Some(b) = bone
        && let Some((limb, at, placed)) =
            pole::handle(skeleton, ctx.world_from_bone, &ctx.document.ik_layer, b)
    {
        let middle = Vec3::from(ctx.world_from_bone[limb.middle].translation);
        let camera = state.options.camera;
        pole::draw(
            &mut state.scene.overlay_lines,
            &camera,
            viewport,
            (middle, at),
            placed,
            active,
        );
    }
}

/// The hovered coordinate's ring or arrow, the value read-out and the motion trail.
fn fill_hints(state: &mut ViewportState, ctx: &ViewContext, viewport: ViewportRect) {
    let doc = ctx.document;
    let camera = state.options.camera;
    state.hint = state.hovered_dof.and_then(|dof| {
        hint::coordinate_hint(
            &doc.skeleton,
            ctx.world_from_bone,
            &doc.pose,
            dof,
            (&camera, viewport),
        )
    });
    if let Some(h) = &state.hint {
        h.draw(&mut state.scene, &camera);
    }
    let (dof, anchor) = match &state.drag {
        Some(Drag::Gizmo(d)) => (
            hint::dragged_dof(doc, d),
            state
                .gizmo
                .as_ref()
                .map(|g| g.center + camera.up() * g.radius * 1.3),
        ),
        _ => (
            state.hint.map(|h| h.dof),
            state.hint.map(|h| h.label_anchor(&camera)),
        ),
    };
    state.readout_at = None;
    if let (Some(dof), Some(anchor)) = (dof, anchor) {
        hint::coordinate_text(doc, dof, &mut state.readout_text);
        state.readout_at = Some(anchor);
    }
    if state.options.trail {
        state.trail.update(doc, ctx.revision, ctx.selection);
        state
            .trail
            .draw(&mut state.scene.overlay_lines, &camera, viewport, doc.time);
    } else {
        state.trail.clear();
    }
}

/// The line from the dragged point to the IK target, and a cross in a circle at the target.
fn draw_ik_target(
    lines: &mut render::LineList,
    camera: &Camera,
    viewport: ViewportRect,
    effector: Vec3,
    target: Vec3,
) {
    let size = camera.world_per_pixel(target, viewport.size.y) * 7.0;
    lines.wide_line(effector, target, draw_bones::PIN, 1.5);
    for axis in [camera.right() + camera.up(), camera.right() - camera.up()] {
        lines.wide_line(
            target - axis * size,
            target + axis * size,
            [1.0, 1.0, 0.3, 1.0],
            2.0,
        );
    }
    lines.circle(target, camera.back(), size * 1.2, [1.0, 1.0, 0.3, 1.0], 1.5);
}
