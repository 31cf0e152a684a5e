//! Edits of the IK layer ([`LayerEdit`]) and [`LayerRun`], with which the [`Editor`](super::Editor)
//! shows the layer while the clip plays or is scrubbed: after a change of time the animated pose
//! q(t) goes through the [`IkLayerJob`] and the document shows its result.
//!
//! The layer's input on coordinates the clip does not animate is the pose after the last edit
//! (the base), not what the layer showed on the previous frame, so that a weight below 1 does not
//! compound from frame to frame. A pose edit that moves a held bone (the user dragged a pinned foot)
//! moves its target with it.

use glam::{Affine3A, Quat, Vec3};

use crate::document::Document;
use crate::fk;
use crate::ik::layer::turn_angle;
use crate::ik::{HoldKind, HoldTarget, IkLayerJob, LayerError, LayerReport, LayerScratch, limb_of};

/// A change to the document's IK layer.
#[derive(Clone, Debug, PartialEq)]
pub enum LayerEdit {
    /// Holds the end of `bone`'s limb (hand, foot) where it is now, by two-bone IK with `pole`
    /// (world); an existing limb target of that bone moves there.
    HoldLimb {
        /// A bone of the limb (its end, middle or upper bone).
        bone: usize,
        /// Where the middle joint turns, world meters.
        pole: Option<Vec3>,
    },
    /// Places (`Some`) or removes the pole of `bone`'s limb (its handle was dragged); a held
    /// target of that limb takes the same pole.
    SetPole {
        /// A bone of the limb (its end, middle or upper bone).
        bone: usize,
        /// Where the middle joint turns, world meters.
        pole: Option<Vec3>,
    },
    /// Removes target `index` (a pin's target unpins its bone).
    Release {
        /// Index into the layer's targets.
        index: usize,
    },
    /// Removes every target and every pin.
    Clear,
    /// Sets target `index`'s weight (0 = pure animation, 1 = fully held).
    SetWeight {
        /// Index into the layer's targets.
        index: usize,
        /// The weight, 0–1.
        weight: f64,
    },
    /// Makes pin target `index` hold only its bone's origin (`true`), or its whole transform
    /// (`false`: the orientation the bone has now).
    SetPositionOnly {
        /// Index into the layer's targets (a pin's).
        index: usize,
        /// Hold the origin alone.
        position_only: bool,
    },
}

/// Why a layer edit was refused; the document is unchanged.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LayerEditError {
    /// The layer has no such target.
    #[error("the IK layer has no target {0}")]
    NoSuchTarget(usize),
    /// A weight outside [0, 1].
    #[error("IK weight {0} is not between 0 and 1")]
    Weight(f64),
    /// The bone belongs to no limb (shoulder, elbow, hand; thigh, knee, foot).
    #[error("bone '{0}' is not part of a limb")]
    NoLimb(String),
    /// The bone index is out of range.
    #[error("there is no bone {0}")]
    NoSuchBone(usize),
    /// A pole is not finite.
    #[error("the pole is not a finite point")]
    PoleNotFinite,
    /// The target is a limb target, which holds no orientation.
    #[error("IK target {0} is not a pin")]
    NotAPin(usize),
}

impl LayerEdit {
    /// A short description for the undo menu.
    pub fn label(&self, doc: &Document) -> String {
        let bone = |t: usize| {
            doc.ik_layer
                .targets
                .get(t)
                .and_then(|t| doc.skeleton.bones().get(t.bone))
                .map_or("?", |b| b.name.as_str())
        };
        let name = |b: usize| doc.skeleton.bones().get(b).map_or("?", |b| b.name.as_str());
        match self {
            LayerEdit::HoldLimb { bone, .. } => format!("Hold limb of {}", name(*bone)),
            LayerEdit::SetPole { bone, .. } => format!("Move pole of {}", name(*bone)),
            LayerEdit::Release { index } => format!("Release {}", bone(*index)),
            LayerEdit::Clear => "Clear IK targets".into(),
            LayerEdit::SetWeight { index, .. } => format!("IK weight of {}", bone(*index)),
            LayerEdit::SetPositionOnly {
                index,
                position_only: true,
            } => format!("Pin {} by position only", bone(*index)),
            LayerEdit::SetPositionOnly { index, .. } => {
                format!("Pin {} by its whole transform", bone(*index))
            }
        }
    }
}

/// World origin of `bone` in `doc`'s pose.
fn place(doc: &Document, bone: usize) -> Vec3 {
    Vec3::from(world_from(doc, bone).translation)
}

/// `world_from_bone` of `bone` in `doc`'s pose (identity for a missing bone).
fn world_from(doc: &Document, bone: usize) -> Affine3A {
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    world.get(bone).copied().unwrap_or(Affine3A::IDENTITY)
}

/// Applies `edit`. Returns whether anything changed; on error nothing changed.
pub(super) fn apply(doc: &mut Document, edit: LayerEdit) -> Result<bool, LayerEditError> {
    let count = doc.ik_layer.targets.len();
    let check = |index: usize| {
        if index < count {
            Ok(index)
        } else {
            Err(LayerEditError::NoSuchTarget(index))
        }
    };
    match edit {
        LayerEdit::HoldLimb { bone, pole } => {
            let end = limb_end(doc, bone, pole)?;
            let mut target = HoldTarget::new(end, place(doc, end), HoldKind::Limb);
            target.pole = pole;
            match doc.ik_layer.find(end, HoldKind::Limb) {
                Some(i) if doc.ik_layer.targets[i] == target => return Ok(false),
                Some(i) => doc.ik_layer.targets[i] = target,
                None => doc.ik_layer.targets.push(target),
            }
            Ok(true)
        }
        LayerEdit::SetPole { bone, pole } => set_pole(doc, limb_end(doc, bone, pole)?, pole),
        LayerEdit::Release { index } => {
            let t = doc.ik_layer.targets.remove(check(index)?);
            if t.kind == HoldKind::Pin {
                doc.pins.retain(|&p| p != t.bone);
            }
            Ok(true)
        }
        LayerEdit::Clear => {
            let changed = !doc.ik_layer.targets.is_empty() || !doc.pins.is_empty();
            doc.ik_layer.targets.clear();
            doc.pins.clear();
            Ok(changed)
        }
        LayerEdit::SetWeight { index, weight } => {
            if !(0.0..=1.0).contains(&weight) {
                return Err(LayerEditError::Weight(weight));
            }
            let t = &mut doc.ik_layer.targets[check(index)?];
            let changed = t.weight != weight;
            t.weight = weight;
            Ok(changed)
        }
        LayerEdit::SetPositionOnly {
            index,
            position_only,
        } => {
            let t = doc.ik_layer.targets[check(index)?];
            if t.kind != HoldKind::Pin {
                return Err(LayerEditError::NotAPin(index));
            }
            if t.position_only() == position_only {
                return Ok(false);
            }
            let mut pin = HoldTarget::pin(t.bone, world_from(doc, t.bone), position_only);
            pin.at = t.at;
            pin.weight = t.weight;
            doc.ik_layer.targets[index] = pin;
            Ok(true)
        }
    }
}

/// The end bone of `bone`'s limb, checking `pole` is finite.
fn limb_end(doc: &Document, bone: usize, pole: Option<Vec3>) -> Result<usize, LayerEditError> {
    let name = &doc
        .skeleton
        .bones()
        .get(bone)
        .ok_or(LayerEditError::NoSuchBone(bone))?
        .name;
    if pole.is_some_and(|p| !p.is_finite()) {
        return Err(LayerEditError::PoleNotFinite);
    }
    limb_of(&doc.skeleton, bone)
        .map(|l| l.end)
        .ok_or_else(|| LayerEditError::NoLimb(name.clone()))
}

/// Places or removes the pole of the limb ending at `end`, and of its held target.
fn set_pole(doc: &mut Document, end: usize, pole: Option<Vec3>) -> Result<bool, LayerEditError> {
    let layer = &mut doc.ik_layer;
    let before = (
        layer.pole(end),
        layer
            .find(end, HoldKind::Limb)
            .map(|i| layer.targets[i].pole),
    );
    layer.poles.retain(|p| p.0 != end);
    if let Some(at) = pole {
        layer.poles.push((end, at));
    }
    if let Some(i) = layer.find(end, HoldKind::Limb) {
        layer.targets[i].pole = pole;
    }
    let after = (
        layer.pole(end),
        layer
            .find(end, HoldKind::Limb)
            .map(|i| layer.targets[i].pole),
    );
    Ok(before != after)
}

/// Pinning `bone` (`pinned`) adds a pin target where it is now; unpinning removes it.
pub(super) fn sync_pin(doc: &mut Document, bone: usize, pinned: bool) {
    let existing = doc.ik_layer.find(bone, HoldKind::Pin);
    match (pinned, existing) {
        (true, None) => {
            let pin = HoldTarget::pin(bone, world_from(doc, bone), false);
            doc.ik_layer.targets.push(pin);
        }
        (false, Some(i)) => {
            doc.ik_layer.targets.remove(i);
        }
        _ => {}
    }
}

/// The editor's IK layer runner: the job's buffers, the base pose, and the held bones' places
/// before a pose edit.
#[derive(Clone, Debug, Default)]
pub(super) struct LayerRun {
    scratch: LayerScratch,
    /// The pose the last run started from (q(t) on the animated coordinates).
    base: Vec<f64>,
    /// Whether `base` is still the pose after the last edit (no edit since the last run).
    base_valid: bool,
    out: Vec<f64>,
    world: Vec<Affine3A>,
    /// Held bones and their world origins and rotations before the pose edit in progress.
    before: Vec<(usize, Vec3, Quat)>,
    report: Option<Result<LayerReport, LayerError>>,
}

impl LayerRun {
    /// The result of the last run (`None` before the first, or when the layer has no target).
    pub(super) fn report(&self) -> Option<&Result<LayerReport, LayerError>> {
        self.report.as_ref()
    }

    /// An edit that may change the pose happened: the pose after it is the base of the next run.
    pub(super) fn invalidate(&mut self) {
        self.base_valid = false;
    }

    /// The pose under the layer (q(t) and the last edit's values elsewhere), while valid.
    pub(super) fn base(&self) -> Option<&[f64]> {
        self.base_valid.then_some(self.base.as_slice())
    }

    /// Before a change of time: puts back the base where the layer changed the pose.
    pub(super) fn before_show(&mut self, doc: &mut Document) {
        if self.base_valid && self.base.len() == doc.pose.len() {
            doc.pose.copy_from_slice(&self.base);
        }
    }

    /// After a change of time: runs the layer on the shown q(t) and shows its result.
    pub(super) fn after_show(&mut self, doc: &mut Document) {
        if !doc.ik_layer.is_active() {
            self.report = None;
            self.base_valid = false;
            return;
        }
        self.base.clear();
        self.base.extend_from_slice(&doc.pose);
        self.base_valid = true;
        self.out.resize(doc.pose.len(), 0.0);
        let result = IkLayerJob {
            skeleton: &doc.skeleton,
            animated: &self.base,
            targets: &doc.ik_layer.targets,
            out: &mut self.out,
            scratch: &mut self.scratch,
        }
        .run();
        if result.is_ok() {
            doc.pose.copy_from_slice(&self.out);
        }
        self.report = Some(result);
    }

    /// After a change of the layer's targets or weights: shows the layer again over the same
    /// base (the shown pose is the base when the layer was not showing).
    pub(super) fn reshow(&mut self, doc: &mut Document) {
        self.before_show(doc);
        self.after_show(doc);
    }

    /// After a pose edit from `before` (the shown pose): the coordinates it changed take their
    /// new values in the base (the others keep the base's, not what the layer showed, so a
    /// weight below 1 does not compound), and the layer shows again over it.
    /// Only while the layer shows over a time (pose edits without a shown time are held by the
    /// pin hold and the IK drag themselves).
    pub(super) fn after_edit(&mut self, doc: &mut Document, before: &[f64]) {
        let n = doc.pose.len();
        if !(self.base_valid && self.base.len() == n && before.len() == n) {
            self.base_valid = false;
            return;
        }
        for ((b, &now), &was) in self.base.iter_mut().zip(&doc.pose).zip(before) {
            if now != was {
                *b = now;
            }
        }
        doc.pose.copy_from_slice(&self.base);
        self.after_show(doc);
    }

    /// After keys were inserted on `dofs` at the shown time (from the shown pose): q(t) on them
    /// is now the keyed value, so the base takes it, and the layer shows again over it.
    pub(super) fn keyed(&mut self, doc: &mut Document, dofs: &[usize]) {
        if self.base_valid && self.base.len() == doc.pose.len() {
            for &d in dofs {
                if let (Some(b), Some(&v)) = (self.base.get_mut(d), doc.pose.get(d)) {
                    *b = v;
                }
            }
        }
        self.reshow(doc);
    }

    /// Before a pose edit: records where the held bones are.
    pub(super) fn note_places(&mut self, doc: &Document) {
        self.before.clear();
        if doc.ik_layer.targets.is_empty() {
            return;
        }
        fk::forward_into(&doc.skeleton, &doc.pose, &mut self.world);
        for t in &doc.ik_layer.targets {
            let (at, rotation) = self.world.get(t.bone).map_or(
                (t.at, t.orientation.unwrap_or(Quat::IDENTITY)),
                |w| {
                    let (_, rotation, at) = w.to_scale_rotation_translation();
                    (at, rotation)
                },
            );
            self.before.push((t.bone, at, rotation));
        }
    }

    /// After a pose edit (or an undo or redo of one): a held bone it moved or turned takes its
    /// target along.
    pub(super) fn follow_moved(&mut self, doc: &mut Document) {
        if self.before.len() != doc.ik_layer.targets.len() || self.before.is_empty() {
            return;
        }
        fk::forward(
            &doc.skeleton,
            &doc.pose,
            Affine3A::IDENTITY,
            &mut self.world,
        );
        for (t, &(bone, was, was_rotation)) in doc.ik_layer.targets.iter_mut().zip(&self.before) {
            let Some(w) = self.world.get(t.bone).filter(|_| bone == t.bone) else {
                continue;
            };
            let (_, rotation, at) = w.to_scale_rotation_translation();
            let moved = at - was;
            if f64::from(moved.length()) > 1e-5 {
                t.at += moved;
            }
            if let Some(o) = t.orientation.filter(|_| t.kind == HoldKind::Pin)
                && turn_angle(rotation, was_rotation) > 1e-5
            {
                t.orientation = Some((rotation * was_rotation.conjugate() * o).normalize());
            }
        }
    }
}
