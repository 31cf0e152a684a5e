//! The G / R modal transform in the viewport: which bones it moves and their frames when it
//! began, the cursor, and the pose it asks for. The state machine (keys, typed values, axes) is
//! [`super::transform_modal`]; the joint arithmetic (charts, hinge projection, limits) is
//! [`crate::model::posing`]. The app starts it (R / G with the pointer over the viewport), feeds
//! it the modal's keys and turns its pose into edits of one gesture (one undo step; Esc cancels
//! the gesture).

use glam::{Mat3A, Quat, Vec2, Vec3};

use super::ViewportState;
use super::frames::{world_from_joint, world_from_parent};
use super::transform_modal::{
    Constraint, ModalKey, Outcome, TransformModal, TransformMode, ViewFrame,
};
use crate::app::camera::Camera;
use crate::app::panels::ViewContext;
use crate::app::render::{LineList, palette};
use crate::model::document::Document;
use crate::model::joint::Joint;
use crate::model::posing::{rotate_joint, translate_joint, translates};

/// One bone the transform moves, with its frames when the transform began.
#[derive(Clone, Debug, PartialEq)]
struct Moved {
    bone: usize,
    /// World rotation of the joint frame (where the rotation axes live).
    joint_rotation: Quat,
    /// World axes of the bone's own frame (the local constraint).
    local: [Vec3; 3],
    /// Turns world vectors into the parent frame (where translation coordinates live).
    parent_from_world: Mat3A,
}

/// A running G / R modal.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct ActiveTransform {
    modal: TransformModal,
    bones: Vec<Moved>,
    /// The pose when the transform began.
    start: Vec<f64>,
    /// The active bone's joint center, world.
    pivot: Vec3,
}

/// Whether `joint` can turn.
fn rotates(joint: &Joint) -> bool {
    matches!(
        joint,
        Joint::Hinge { .. } | Joint::Ball { .. } | Joint::Free { .. }
    )
}

/// Why no bone of `bones` can do `mode` (the status line's message).
fn refusal(doc: &Document, mode: TransformMode, bones: &[usize]) -> String {
    let Some(bone) = bones.first().and_then(|&b| doc.skeleton.bones().get(b)) else {
        return "Select a bone first (click it), then press R or G over the viewport".into();
    };
    let kind = bone.joint.kind_name();
    match mode {
        TransformMode::Rotate => format!(
            "R: {} cannot rotate (a {kind} joint); G moves it when it slides",
            bone.name
        ),
        TransformMode::Grab => format!(
            "G: {} has no translation (a {kind} joint): R rotates it, or drag its tip to pose it \
             with IK",
            bone.name
        ),
    }
}

impl ViewportState {
    /// Whether a G / R modal is running.
    pub fn transforming(&self) -> bool {
        self.transform.is_some()
    }

    /// Starts a G / R modal on `bones` (the active one first) with the cursor at `cursor`
    /// (screen points). Returns the undo step's label, or why it cannot start.
    pub fn start_transform(
        &mut self,
        mode: TransformMode,
        view: &ViewContext,
        bones: &[usize],
        cursor: Vec2,
    ) -> Result<String, String> {
        let doc = view.document;
        let world = view.world_from_bone;
        let Some(viewport) = self.viewport.filter(|_| world.len() == doc.skeleton.len()) else {
            return Err("The viewport is not drawn yet".into());
        };
        if self.drag.is_some() || self.transform.is_some() {
            return Err("Finish the drag first".into());
        }
        let fits = |b: &usize| {
            doc.skeleton.bones().get(*b).is_some_and(|bone| match mode {
                TransformMode::Rotate => rotates(&bone.joint),
                TransformMode::Grab => translates(&bone.joint),
            })
        };
        let moved: Vec<Moved> = bones
            .iter()
            .filter(|b| fits(b))
            .map(|&bone| {
                let (_, joint_rotation, _) =
                    world_from_joint(&doc.skeleton, world, &doc.pose, bone)
                        .to_scale_rotation_translation();
                let frame = world[bone].matrix3;
                Moved {
                    bone,
                    joint_rotation,
                    local: [frame.x_axis, frame.y_axis, frame.z_axis].map(Vec3::from),
                    parent_from_world: world_from_parent(&doc.skeleton, world, bone)
                        .matrix3
                        .inverse(),
                }
            })
            .collect();
        let Some(active) = moved.first() else {
            return Err(refusal(doc, mode, bones));
        };
        let pivot = Vec3::from(world[active.bone].translation);
        let pivot_px = self
            .options
            .camera
            .world_to_screen(pivot, viewport)
            .unwrap_or(viewport.center());
        let label = match (mode, &moved[..]) {
            (TransformMode::Rotate, [one]) => {
                format!("Rotate {}", doc.skeleton.bones()[one.bone].name)
            }
            (TransformMode::Grab, [one]) => format!("Move {}", doc.skeleton.bones()[one.bone].name),
            (TransformMode::Rotate, many) => format!("Rotate {} bones", many.len()),
            (TransformMode::Grab, many) => format!("Move {} bones", many.len()),
        };
        self.transform = Some(ActiveTransform {
            modal: TransformModal::new(mode, pivot_px, cursor),
            bones: moved,
            start: doc.pose.clone(),
            pivot,
        });
        Ok(label)
    }

    /// Hands a modal key to the running transform (`Cancelled` when none runs). A switch to a
    /// mode no moved bone can do is refused (the mode stays).
    pub fn transform_key(&mut self, doc: &Document, key: ModalKey) -> Outcome {
        let Some(t) = &mut self.transform else {
            return Outcome::Cancelled;
        };
        if let ModalKey::Mode(mode) = key {
            let able = t.bones.iter().any(|m| {
                let joint = &doc.skeleton.bones()[m.bone].joint;
                match mode {
                    TransformMode::Rotate => rotates(joint),
                    TransformMode::Grab => translates(joint),
                }
            });
            if !able {
                return Outcome::Running;
            }
        }
        let outcome = t.modal.key(key);
        if outcome != Outcome::Running {
            self.transform = None;
            self.swallow_click = true;
        }
        outcome
    }

    /// Moves the running transform's cursor; returns whether it moved.
    pub(super) fn transform_mouse(&mut self, cursor: Vec2) -> bool {
        match &mut self.transform {
            Some(t) => {
                let moved = t.modal.cursor() != cursor;
                t.modal.mouse(cursor);
                moved
            }
            None => false,
        }
    }

    /// The camera's axes at the pivot.
    fn view_frame(&self, pivot: Vec3) -> ViewFrame {
        let camera = &self.options.camera;
        let height = self.viewport.map_or(1.0, |v| v.size.y);
        ViewFrame {
            right: camera.right(),
            up: camera.up(),
            back: camera.back(),
            meters_per_point: camera.world_per_pixel(pivot, height),
        }
    }

    /// The pose the running transform asks for (from the pose when it began) and the status
    /// line's text; `None` when no transform runs or the document changed under it.
    pub fn transform_pose(
        &self,
        doc: &Document,
        enforce_limits: bool,
    ) -> Option<(Vec<f64>, String)> {
        let t = self.transform.as_ref()?;
        if t.start.len() != doc.pose.len() {
            return None;
        }
        let view = self.view_frame(t.pivot);
        let mut pose = t.start.clone();
        let layout = doc.skeleton.layout();
        for m in &t.bones {
            let range = layout.bone_dofs(m.bone);
            let joint = &doc.skeleton.bones().get(m.bone)?.joint;
            let start = &t.start[range.clone()];
            let out = &mut pose[range];
            match t.modal.mode {
                TransformMode::Rotate => {
                    let (axis, angle) = t.modal.rotation(&view, &m.local);
                    let axis_joint = (m.joint_rotation.inverse() * axis).as_dvec3();
                    rotate_joint(joint, start, (axis_joint, angle), enforce_limits, out);
                }
                TransformMode::Grab => {
                    let delta = m.parent_from_world * t.modal.translation(&view, &m.local);
                    translate_joint(joint, start, delta.as_dvec3(), enforce_limits, out);
                }
            }
        }
        let active = t.bones.first()?;
        let status = format!(
            "{} · {}",
            t.modal.status(&view, &active.local),
            super::transform_modal::HINT
        );
        Some((pose, status))
    }

    /// The short value of the running transform for the status line ("Rotate X 45°").
    pub fn transform_summary(&self) -> Option<String> {
        let t = self.transform.as_ref()?;
        let view = self.view_frame(t.pivot);
        Some(t.modal.status(&view, &t.bones.first()?.local))
    }

    /// Ends the running transform without a key (the document was replaced).
    pub fn abort_transform(&mut self) {
        self.transform = None;
    }
}

/// The constraint axis through the pivot while a transform runs.
pub(super) fn draw_axis(
    lines: &mut LineList,
    transform: Option<&ActiveTransform>,
    camera: &Camera,
) {
    let Some(t) = transform else {
        return;
    };
    let (axis, index) = match t.modal.constraint {
        Constraint::View => return,
        Constraint::World(a) => (a.world(), a.index()),
        Constraint::Local(a) => match t.bones.first() {
            Some(m) => (m.local[a.index()].normalize_or(a.world()), a.index()),
            None => return,
        },
    };
    let color = [palette::AXIS_X, palette::AXIS_Y, palette::AXIS_Z][index];
    let span = camera.distance.max(0.1) * 2.0;
    lines.wide_line(t.pivot - axis * span, t.pivot + axis * span, color, 1.5);
}
