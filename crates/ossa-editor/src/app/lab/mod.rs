//! The rotation lab (issue 13): a workspace of the editor for teaching gimbal lock versus
//! quaternions by showing. View → Rotation lab (or `ossa lab`, `ossa builtin:gimbal`) replaces
//! the bone tree and the timeline by the lab panel; the coordinates panel and the viewport stay.
//!
//! One panel per file, all following the editor's [`Panel`] contract: they read the
//! [`ViewContext`], keep their own UI state, and push [`Command`]s (document edits go through
//! `Command::Edit`). All rotation math comes from [`crate::model::rotation`]; the lab only chooses
//! what to show. Before the viewport draws, [`LabState::fill_scene`] writes what the active panel
//! shows in 3D (rings, paths, ghost bones) into the viewport's [`LabScene`].

pub mod algebra;
pub mod comparator;
pub mod gimbal;
mod handling;
pub mod lesson;
pub mod representations;
pub mod rings;

pub use handling::UI_SCALES;

use std::ops::Range;

use eframe::egui;
use glam::{Affine3A, DQuat};

use super::camera::Camera;
use super::command::Command;
use super::panels::{Panel, ViewContext};
use super::viewport::frames::world_from_joint;
use super::viewport::lab_scene::LabScene;
use crate::model::edit::EditCommand;
use crate::model::joint::{Chart, Joint};

/// The lab's pages.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum LabTab {
    /// Gimbal rings, the reachable-directions gauge and the missing-axis challenge.
    #[default]
    Gimbal,
    /// One rotation in five representations.
    Representations,
    /// The interpolation comparator.
    Interpolation,
    /// Quaternion algebra: the table, non-commutativity, the sandwich, the 2D warm-up.
    Algebra,
    /// The guided lesson.
    Lesson,
}

impl LabTab {
    /// Every page, in tab order.
    pub const ALL: [LabTab; 5] = [
        LabTab::Gimbal,
        LabTab::Representations,
        LabTab::Interpolation,
        LabTab::Algebra,
        LabTab::Lesson,
    ];

    /// The tab's label (also its name in lesson files, lower case).
    pub fn label(self) -> &'static str {
        match self {
            LabTab::Gimbal => "Gimbal",
            LabTab::Representations => "Representations",
            LabTab::Interpolation => "Interpolation",
            LabTab::Algebra => "Algebra",
            LabTab::Lesson => "Lesson",
        }
    }

    /// The tab named `name` (case-insensitive), as lesson files spell it.
    pub fn parse(name: &str) -> Option<LabTab> {
        LabTab::ALL
            .into_iter()
            .find(|t| t.label().eq_ignore_ascii_case(name))
    }
}

/// The lab's state (runtime only, owned by the app).
#[derive(Default)]
pub struct LabState {
    /// Whether the lab workspace is shown.
    pub open: bool,
    /// The page shown.
    pub tab: LabTab,
    /// The gimbal page.
    pub gimbal: gimbal::GimbalLab,
    /// The representations page.
    pub representations: representations::RepresentationsLab,
    /// The interpolation comparator.
    pub comparator: comparator::ComparatorLab,
    /// The quaternion algebra page.
    pub algebra: algebra::AlgebraLab,
    /// The guided lesson.
    pub lesson: lesson::LessonLab,
    /// The projector preferences last applied (scale bits, high contrast).
    projector_applied: Option<(u32, bool)>,
}

impl Panel for LabState {
    fn ui(&mut self, ui: &mut egui::Ui, view: &ViewContext, out: &mut Vec<Command>) {
        ui.horizontal_wrapped(|ui| {
            for tab in LabTab::ALL {
                ui.selectable_value(&mut self.tab, tab, tab.label());
            }
        });
        ui.separator();
        let bone = lab_bone(view);
        if self.lesson.run.is_some() {
            let facts = self.facts(view, bone.as_ref());
            self.lesson.banner(ui, &facts, out);
        }
        egui::ScrollArea::vertical()
            .id_salt("ossa.lab.scroll")
            .auto_shrink([false, false])
            .show(ui, |ui| match self.tab {
                LabTab::Gimbal => self.gimbal.ui(ui, view, bone.as_ref(), out),
                LabTab::Representations => {
                    self.representations.ui(ui, view, bone.as_ref(), out);
                }
                LabTab::Interpolation => self.comparator.ui(ui, view, bone.as_ref(), out),
                LabTab::Algebra => self.algebra.ui(ui, view, out),
                LabTab::Lesson => self.lesson.ui(ui, out),
            });
    }
}

impl LabState {
    /// Writes what the active page shows in 3D into `scene` (cleared first).
    pub fn fill_scene(&mut self, view: &ViewContext, camera: &Camera, scene: &mut LabScene) {
        scene.clear();
        if !self.open {
            return;
        }
        let Some(bone) = lab_bone(view) else {
            return;
        };
        match self.tab {
            LabTab::Gimbal | LabTab::Representations | LabTab::Lesson => {
                gimbal::draw_rings(view, &bone, camera, scene);
            }
            LabTab::Interpolation => self.comparator.draw(view, &bone, camera, scene),
            LabTab::Algebra => self.algebra.draw(view, &bone, scene),
        }
    }

    /// What the lesson's checks read this frame.
    pub fn facts(&self, view: &ViewContext, bone: Option<&LabBone>) -> crate::model::lesson::Facts {
        let mut facts = crate::model::lesson::Facts {
            tab: self.tab.label().to_ascii_lowercase(),
            ..Default::default()
        };
        if let Some(b) = bone {
            facts.rotation = Some(b.rotation);
            facts.chart = Some(b.chart);
            facts.coords = view.document.pose[b.dofs.clone()].to_vec();
            if let Some(ch) = &self.gimbal.challenge {
                facts.missing_axis_turned_deg = ch.progress(b.rotation).to_degrees();
            }
        }
        self.comparator.facts(&mut facts);
        self.algebra.facts(&mut facts);
        self.representations.facts(&mut facts);
        facts
    }
}

/// The ball joint the lab works on, as of this frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LabBone {
    /// The bone.
    pub bone: usize,
    /// Its joint's chart.
    pub chart: Chart,
    /// Its coordinates in q.
    pub dofs: Range<usize>,
    /// The joint rotation (in the joint frame).
    pub rotation: DQuat,
    /// The joint frame in the world (where the rotation axes live).
    pub world_from_joint: Affine3A,
    /// The bone's length (head to tail), meters (at least a small positive size).
    pub length: f32,
}

impl LabBone {
    /// The Euler order, when the joint is on an Euler chart.
    pub fn euler_order(&self) -> Option<crate::model::rotation::EulerOrder> {
        match self.chart {
            Chart::Euler { order } => Some(order),
            _ => None,
        }
    }

    /// The joint's coordinates.
    pub fn coords<'a>(&self, view: &ViewContext<'a>) -> &'a [f64] {
        &view.document.pose[self.dofs.clone()]
    }
}

/// The ball joint the lab shows: the selected bone when it is a ball joint, else the first ball
/// joint of the document (the `gimbal` bone of `builtin:gimbal`).
pub fn lab_bone(view: &ViewContext) -> Option<LabBone> {
    let doc = view.document;
    let bones = doc.skeleton.bones();
    let is_ball = |b: usize| matches!(bones.get(b).map(|b| &b.joint), Some(Joint::Ball { .. }));
    let bone = view
        .selection
        .filter(|&b| is_ball(b))
        .or_else(|| (0..bones.len()).find(|&b| is_ball(b)))?;
    let b = &bones[bone];
    let chart = b.joint.chart()?;
    let dofs = doc.skeleton.layout().bone_dofs(bone);
    let rotation = b.joint.rotation(&doc.pose[dofs.clone()]);
    let world_from_joint = if view.world_from_bone.len() == bones.len() {
        world_from_joint(&doc.skeleton, view.world_from_bone, &doc.pose, bone)
    } else {
        Affine3A::IDENTITY
    };
    Some(LabBone {
        bone,
        chart,
        dofs,
        rotation,
        world_from_joint,
        length: b.tail.length().max(0.05),
    })
}

/// The edit that gives `bone` the joint rotation `q` (coordinates nearest to the current ones,
/// so the sliders do not jump).
pub fn set_rotation(view: &ViewContext, bone: &LabBone, q: DQuat, label: &str) -> Command {
    let mut pose = view.document.pose.clone();
    let range = bone.dofs.clone();
    let current = pose[range.clone()].to_vec();
    bone.chart
        .from_quat_nearest(q.normalize(), &current, &mut pose[range]);
    Command::Edit(EditCommand::SetPose {
        pose,
        label: label.to_string(),
    })
}

/// The edit that sets the joint coordinates of `bone` to `coords` (chart order).
pub fn set_coords(view: &ViewContext, bone: &LabBone, coords: &[f64], label: &str) -> Command {
    let mut pose = view.document.pose.clone();
    let range = bone.dofs.clone();
    let n = range.len().min(coords.len());
    pose[range.start..range.start + n].copy_from_slice(&coords[..n]);
    Command::Edit(EditCommand::SetPose {
        pose,
        label: label.to_string(),
    })
}

/// A lab plot: `height` points high, a legend, no panning or scrolling (the page scrolls).
pub fn lab_plot(id: &str, height: f32) -> egui_plot::Plot<'_> {
    egui_plot::Plot::new(id)
        .height(height)
        .allow_drag(false)
        .allow_scroll(false)
        .legend(egui_plot::Legend::default())
}

/// A numeric field labelled `name` for accessibility (and tests) showing `value`; returns whether
/// the user committed a new finite value into it (typed and Enter, or dragged).
pub fn number_field(
    ui: &mut egui::Ui,
    name: &str,
    value: &mut f64,
    decimals: usize,
    unit: &str,
) -> bool {
    let before = *value;
    let response = ui
        .add(
            egui::DragValue::new(value)
                .speed(0.01)
                .fixed_decimals(decimals)
                .suffix(unit.to_string())
                .update_while_editing(false),
        )
        .on_hover_text(name);
    ui.ctx()
        .accesskit_node_builder(response.id, |node| node.set_label(name));
    response.changed() && value.is_finite() && *value != before
}
