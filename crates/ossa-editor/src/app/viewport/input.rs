//! Viewport pointer input: navigation, hover, click to select, gizmo and IK drags. (The
//! viewport's keys arrive as commands; see [`crate::app::keys`].)

use eframe::egui::{self, PointerButton};
use glam::{Vec2, Vec3};

use super::gizmo::{GizmoDrag, Handle};
use super::ik_drag::IkDrag;
use super::transform_modal::ModalKey;
use super::{Drag, ViewportState, pick, pole};
use crate::app::camera::ViewportRect;
use crate::app::command::Command;
use crate::app::panels::ViewContext;
use crate::app::render;
use crate::model::edit::EditCommand;
use crate::model::ik::limb_of;

/// Scroll distance in points that counts as one wheel notch (egui's line scroll step).
const POINTS_PER_NOTCH: f32 = 40.0;

/// Navigation, hover, selection and drags on the viewport's `response`.
pub(super) fn pointer(
    ui: &egui::Ui,
    response: &egui::Response,
    state: &mut ViewportState,
    ctx: &ViewContext,
    viewport: ViewportRect,
    out: &mut Vec<Command>,
) {
    if transform_input(ui, state, out) {
        return;
    }
    let modifiers = ui.input(|i| i.modifiers);
    ik_wheel(ui, state);
    let camera = &mut state.options.camera;
    if response.dragged_by(PointerButton::Secondary) {
        let delta = response.drag_delta();
        if modifiers.shift {
            camera.pan(Vec2::new(delta.x, delta.y), viewport.size);
        } else {
            camera.orbit(delta.x, delta.y);
        }
    }
    render::camera_controls(ui, response, camera, viewport);
    let camera = state.options.camera;
    let doc = ctx.document;
    let bones = doc.skeleton.bones();
    let consistent = ctx.world_from_bone.len() == bones.len();
    let cursor = response
        .hover_pos()
        .or_else(|| response.interact_pointer_pos())
        .map(|p| Vec2::new(p.x, p.y));

    if state.drag.is_none() {
        update_hover(state, ctx, viewport, cursor);
    }

    if response.drag_started_by(PointerButton::Primary) && !modifiers.alt && consistent {
        let press = ui
            .input(|i| i.pointer.press_origin())
            .map(|p| Vec2::new(p.x, p.y))
            .or(cursor);
        if let Some(press) = press {
            start_drag(state, ctx, viewport, press, out);
        }
    }
    if let (Some(c), true) = (cursor, response.dragged_by(PointerButton::Primary)) {
        continue_drag(state, ctx, viewport, c, out);
    }
    if state.drag.is_some() && (response.drag_stopped() || !ui.input(|i| i.pointer.primary_down()))
    {
        match state.drag.take() {
            Some(Drag::Box(a, b)) => out.push(Command::SelectBones {
                bones: pick::bones_in_box(&camera, viewport, ctx.world_from_bone, bones, (a, b)),
                add: modifiers.shift,
            }),
            _ => out.push(Command::EndGesture),
        }
    }
    if response.clicked_by(PointerButton::Primary) && !modifiers.alt && consistent {
        let on_gizmo = cursor.is_some_and(|c| {
            state
                .gizmo
                .as_ref()
                .is_some_and(|g| g.hit(&camera, viewport, c).is_some())
                || on_pole(state, ctx, viewport, c)
        });
        if !on_gizmo {
            let picked = cursor
                .and_then(|c| pick::pick_bone(&camera, viewport, ctx.world_from_bone, bones, c));
            match (picked, modifiers.shift) {
                (Some(p), true) => out.push(Command::ToggleSelect(p.bone)),
                (None, true) => {}
                (picked, false) => out.push(Command::Select(picked.map(|p| p.bone))),
            }
        }
    }
}

/// While a modal transform runs, the pointer drives it: motion follows, a left press confirms,
/// a right press cancels. After a click ended one, the pointer is ignored until its buttons are
/// up (the release must not select or start a drag). Returns whether the pointer was taken.
fn transform_input(ui: &egui::Ui, state: &mut ViewportState, out: &mut Vec<Command>) -> bool {
    if state.swallow_click {
        if ui.input(|i| i.pointer.any_down() || i.pointer.any_released()) {
            return true;
        }
        state.swallow_click = false;
    }
    if !state.transforming() {
        return false;
    }
    let (confirm, cancel, cursor) = ui.input(|i| {
        (
            i.pointer.button_pressed(PointerButton::Primary),
            i.pointer.button_pressed(PointerButton::Secondary),
            i.pointer.latest_pos(),
        )
    });
    if let Some(c) = cursor
        && state.transform_mouse(Vec2::new(c.x, c.y))
    {
        out.push(Command::TransformFollow);
    }
    if confirm {
        out.push(Command::TransformKey(ModalKey::Confirm));
    } else if cancel {
        out.push(Command::TransformKey(ModalKey::Cancel));
    }
    true
}

/// While dragging by IK, the wheel sets the chain length (and does not zoom).
fn ik_wheel(ui: &egui::Ui, state: &mut ViewportState) {
    let Some(Drag::Ik(drag)) = &mut state.drag else {
        return;
    };
    let scroll = ui
        .ctx()
        .input_mut(|i| std::mem::take(&mut i.smooth_scroll_delta).y);
    drag.wheel += scroll / POINTS_PER_NOTCH;
    let steps = drag.wheel.trunc();
    if steps != 0.0 {
        drag.wheel -= steps;
        let ik = &mut state.options.ik;
        ik.chain = ik
            .chain
            .stepped(drag.limb_joints, state.chain_total, steps as i64);
        drag.dirty = true;
    }
}

/// The gizmo handle or bone under `cursor`.
fn update_hover(
    state: &mut ViewportState,
    ctx: &ViewContext,
    viewport: ViewportRect,
    cursor: Option<Vec2>,
) {
    let camera = state.options.camera;
    let bones = ctx.document.skeleton.bones();
    let consistent = ctx.world_from_bone.len() == bones.len();
    let hit = cursor.and_then(|c| {
        state
            .gizmo
            .as_ref()
            .and_then(|g| g.hit(&camera, viewport, c))
    });
    state.hover_handle = hit.map(|(h, _)| h);
    state.hover = match (cursor, hit, consistent) {
        (Some(c), None, true) => {
            pick::pick_bone(&camera, viewport, ctx.world_from_bone, bones, c).map(|p| p.bone)
        }
        _ => None,
    };
}

/// Begins a gizmo drag (on a handle of the selection's gizmo) or an IK drag (on a bone).
fn start_drag(
    state: &mut ViewportState,
    ctx: &ViewContext,
    viewport: ViewportRect,
    press: Vec2,
    out: &mut Vec<Command>,
) {
    let camera = state.options.camera;
    let doc = ctx.document;
    if start_pole_drag(state, ctx, viewport, press, out) {
        return;
    }
    if let Some(g) = &state.gizmo
        && let Some((handle, point)) = g.hit(&camera, viewport, press)
    {
        let range = doc.skeleton.layout().bone_dofs(g.bone);
        let verb = if matches!(handle, Handle::Arrow(_)) {
            "Move"
        } else {
            "Rotate"
        };
        out.push(Command::BeginGesture(format!(
            "{verb} {}",
            doc.skeleton.bones()[g.bone].name
        )));
        state.drag = Some(Drag::Gizmo(GizmoDrag::new(
            g.clone(),
            handle,
            point,
            press,
            &doc.pose[range],
        )));
        return;
    }
    let Some(picked) = pick::pick_bone(
        &camera,
        viewport,
        ctx.world_from_bone,
        doc.skeleton.bones(),
        press,
    ) else {
        // Empty space: a selection box.
        state.drag = Some(Drag::Box(press, press));
        return;
    };
    if ctx.selection != Some(picked.bone) {
        out.push(Command::Select(Some(picked.bone)));
    }
    out.push(Command::BeginGesture(format!(
        "IK drag {}",
        doc.skeleton.bones()[picked.bone].name
    )));
    let drag = IkDrag::new(
        ctx.shown_skeleton,
        ctx.world_from_bone,
        picked.bone,
        &camera,
        viewport,
        press,
    );
    state.chain_total = super::ik_drag::chain_bones(
        &doc.skeleton,
        (drag.bone, drag.point),
        (state.options.ik.chain, drag.limb_joints),
        state.options.ik.lock_root,
        &mut state.chain,
    );
    if state.chain.is_empty() {
        out.push(Command::Status(cannot_drag_reason(
            &doc.skeleton,
            drag.bone,
            drag.point,
            state.options.ik.lock_root,
        )));
    }
    state.drag = Some(Drag::Ik(drag));
    state.readout = None;
}

/// Why an IK drag of `bone` (at `point`) has no joint to move: the root is locked, or no joint
/// above the bone can move that point.
pub(super) fn cannot_drag_reason(
    skeleton: &crate::model::skeleton::Skeleton,
    bone: usize,
    point: glam::Vec3,
    lock_root: bool,
) -> String {
    let name = &skeleton.bones()[bone].name;
    let mut unlocked = Vec::new();
    let with_root = lock_root
        && super::ik_drag::chain_bones(
            skeleton,
            (bone, point),
            (super::ik_drag::ChainLength::Whole, 0),
            false,
            &mut unlocked,
        ) > 0;
    if with_root {
        format!(
            "Cannot drag {name}: only the root can move it and the root is locked (turn off \
             Lock root in the IK panel, or move it with its gizmo)"
        )
    } else {
        format!("Cannot drag {name}: no joint above it can move it")
    }
}

/// Updates the drag in progress for the cursor at `cursor` and emits the new pose.
fn continue_drag(
    state: &mut ViewportState,
    ctx: &ViewContext,
    viewport: ViewportRect,
    cursor: Vec2,
    out: &mut Vec<Command>,
) {
    let camera = state.options.camera;
    let doc = ctx.document;
    match &mut state.drag {
        Some(Drag::Gizmo(drag)) => {
            let bone = drag.gizmo.bone;
            let Some(joint) = doc.skeleton.bones().get(bone).map(|b| &b.joint) else {
                return;
            };
            state.pose.clear();
            state.pose.extend_from_slice(&doc.pose);
            let range = doc.skeleton.layout().bone_dofs(bone);
            if drag.apply(
                joint,
                &camera,
                viewport,
                cursor,
                ctx.enforce_limits(),
                &mut state.pose[range],
            ) && state.pose != doc.pose
            {
                out.push(Command::Edit(EditCommand::SetPose {
                    pose: state.pose.clone(),
                    label: "Gizmo".into(),
                }));
            }
        }
        Some(Drag::Ik(drag)) => {
            drag.follow(&camera, viewport, cursor);
            let settled = state.readout.is_some_and(|r| r.reached) && !drag.dirty;
            if settled {
                return;
            }
            let pole = limb_of(&doc.skeleton, drag.bone).and_then(|l| doc.ik_layer.pole(l.end));
            if let Some(readout) = state.ik.solve(
                doc,
                ctx.shown_skeleton,
                drag,
                &state.options.ik,
                &state.chain,
                pole,
            ) {
                state.readout = Some(readout);
                if state.ik.pose != doc.pose {
                    out.push(Command::Edit(EditCommand::SetPose {
                        pose: state.ik.pose.clone(),
                        label: "IK".into(),
                    }));
                }
            }
        }
        Some(Drag::Box(_, now)) => *now = cursor,
        Some(Drag::Pole(drag)) => {
            if !drag.follow(&camera, viewport, cursor) {
                return;
            }
            out.push(set_pole(drag.limb, drag.at));
            if state.ik.swing(doc, ctx.shown_skeleton, drag.limb, drag.at) {
                out.push(Command::Edit(EditCommand::SetPose {
                    pose: state.ik.pose.clone(),
                    label: "Pole".into(),
                }));
            }
        }
        None => {}
    }
}

/// Whether `cursor` is on the selected limb's pole handle.
fn on_pole(state: &ViewportState, ctx: &ViewContext, viewport: ViewportRect, cursor: Vec2) -> bool {
    ctx.selection
        .and_then(|b| {
            let doc = ctx.document;
            pole::handle(&doc.skeleton, ctx.world_from_bone, &doc.ik_layer, b)
        })
        .is_some_and(|(_, at, _)| pole::hit(&state.options.camera, viewport, at, cursor))
}

/// Begins dragging the selected limb's pole handle if `press` is on it.
fn start_pole_drag(
    state: &mut ViewportState,
    ctx: &ViewContext,
    viewport: ViewportRect,
    press: Vec2,
    out: &mut Vec<Command>,
) -> bool {
    let camera = state.options.camera;
    let skeleton = &ctx.document.skeleton;
    let Some((limb, at, _)) = ctx
        .selection
        .and_then(|b| pole::handle(skeleton, ctx.world_from_bone, &ctx.document.ik_layer, b))
    else {
        return false;
    };
    if !pole::hit(&camera, viewport, at, press) {
        return false;
    }
    out.push(Command::BeginGesture(format!(
        "Move pole of {}",
        skeleton.bones()[limb.end].name
    )));
    let offset = at - super::ik_drag::view_plane_point(&camera, viewport, at, press);
    state.drag = Some(Drag::Pole(pole::PoleDrag { limb, offset, at }));
    out.push(set_pole(limb, at));
    true
}

/// The edit placing `limb`'s pole at `at` (undoable, saved with the project).
fn set_pole(limb: crate::model::ik::Limb, at: Vec3) -> Command {
    Command::Edit(EditCommand::IkLayer(
        crate::model::edit::LayerEdit::SetPole {
            bone: limb.end,
            pole: Some(at),
        },
    ))
}
