//! The lab's commands, handled by the app (`command_handling.rs` hands them here): opening the
//! workspace, running lessons (their one-click set-ups become ordinary edits) and the projector
//! preferences.

use eframe::egui;
use glam::DQuat;

use super::{LabTab, lab_bone, set_coords};
use crate::app::app::OssaApp;
use crate::app::command::Command;
use crate::app::layout::view_context;
use crate::app::panels::notifications::Level;
use crate::model::edit::EditCommand;
use crate::model::joint::Chart;
use crate::model::lesson::{LessonRun, Setup, parse_chart};
use crate::model::rotation::{self, EulerOrder};

/// Black panels, white text, thick bright strokes: legible on a washed-out projector.
pub fn high_contrast_visuals() -> egui::Visuals {
    use egui::{Color32, Stroke};
    let mut v = egui::Visuals::dark();
    v.override_text_color = Some(Color32::WHITE);
    v.panel_fill = Color32::BLACK;
    v.window_fill = Color32::BLACK;
    v.extreme_bg_color = Color32::BLACK;
    v.faint_bg_color = Color32::from_gray(30);
    v.hyperlink_color = Color32::from_rgb(120, 200, 255);
    v.selection.bg_fill = Color32::from_rgb(0, 90, 200);
    v.selection.stroke = Stroke::new(2.0, Color32::WHITE);
    for w in [
        &mut v.widgets.noninteractive,
        &mut v.widgets.inactive,
        &mut v.widgets.hovered,
        &mut v.widgets.active,
        &mut v.widgets.open,
    ] {
        w.fg_stroke = Stroke::new(2.0, Color32::WHITE);
        w.bg_stroke = Stroke::new(1.5, Color32::from_gray(200));
    }
    v.widgets.inactive.bg_fill = Color32::from_gray(25);
    v.widgets.inactive.weak_bg_fill = Color32::from_gray(25);
    v.widgets.hovered.bg_fill = Color32::from_gray(60);
    v.widgets.active.bg_fill = Color32::from_gray(90);
    v
}

/// The interface scales projector mode offers.
pub const UI_SCALES: [f32; 4] = [1.0, 1.25, 1.5, 2.0];

impl OssaApp {
    /// Handles one of the lab's commands.
    pub(in crate::app) fn handle_lab(&mut self, ctx: &egui::Context, command: Command) {
        let lesson = &mut self.panels.lab.lesson;
        match command {
            Command::ToggleLab => self.panels.lab.open ^= true,
            Command::OpenLesson(name) => self.open_lesson(ctx, &name),
            Command::LessonNext if lesson.run.as_mut().is_some_and(LessonRun::next_step) => {
                self.set_up_step();
            }
            Command::LessonPrevious
                if lesson.run.as_mut().is_some_and(LessonRun::previous_step) =>
            {
                self.set_up_step();
            }
            Command::LessonReset => {
                if let Some(run) = lesson.run.as_mut() {
                    run.reset();
                    self.open_lesson_document(ctx);
                    self.set_up_step();
                }
            }
            Command::LessonSetUp => self.set_up_step(),
            Command::LessonDone => {
                if let Some(run) = lesson.run.as_mut() {
                    run.acknowledged = true;
                }
            }
            Command::CloseLesson => lesson.run = None,
            Command::SetUiScale(scale) => {
                self.prefs.ui_scale = scale.clamp(0.5, 3.0);
            }
            Command::ToggleHighContrast => self.prefs.high_contrast ^= true,
            _ => {}
        }
    }

    /// Applies the projector preferences (interface scale, high contrast) when they changed.
    pub(in crate::app) fn apply_projector(&mut self, ctx: &egui::Context) {
        let wanted = (self.prefs.ui_scale.to_bits(), self.prefs.high_contrast);
        if self.panels.lab.projector_applied == Some(wanted) {
            return;
        }
        self.panels.lab.projector_applied = Some(wanted);
        let scale = self.prefs.ui_scale.clamp(0.5, 3.0);
        if (ctx.zoom_factor() - scale).abs() > 1e-4 {
            ctx.set_zoom_factor(scale);
        }
        ctx.set_visuals(if self.prefs.high_contrast {
            high_contrast_visuals()
        } else {
            egui::Visuals::dark()
        });
    }

    /// The lab's state (open, page, lesson).
    pub fn lab(&self) -> &super::LabState {
        &self.panels.lab
    }

    /// The lab's state, mutable (tests set fields a user would type).
    pub fn lab_mut(&mut self) -> &mut super::LabState {
        &mut self.panels.lab
    }

    /// Starts lesson `name` (a built-in id or a file) at step 1, set up.
    fn open_lesson(&mut self, ctx: &egui::Context, name: &str) {
        match super::lesson::load_lesson(name) {
            Ok(lesson) => {
                self.panels.lab.open = true;
                self.panels.lab.lesson.run = Some(LessonRun::new(lesson));
                self.open_lesson_document(ctx);
                self.set_up_step();
            }
            Err(e) => self.notify(Level::Error, e.to_string()),
        }
    }

    /// Opens the document the lesson asks for, unless it is already open.
    fn open_lesson_document(&mut self, ctx: &egui::Context) {
        let Some(doc) = self
            .panels
            .lab
            .lesson
            .run
            .as_ref()
            .and_then(|r| r.lesson.document.clone())
        else {
            return;
        };
        let name = doc.strip_prefix("builtin:").unwrap_or(&doc);
        if self.workspace.document().name != name || self.editor().is_modified() {
            self.handle(ctx, Command::Open(doc));
        }
        self.session.selection = None;
    }

    /// Puts the lab in the state the shown step starts from.
    fn set_up_step(&mut self) {
        let Some(run) = self.panels.lab.lesson.run.as_ref() else {
            return;
        };
        let setup = run.current().setup.clone();
        let lab = &mut self.panels.lab;
        lab.gimbal.challenge = None;
        lab.representations.typed = None;
        if let Some(tab) = setup.tab.as_deref().and_then(LabTab::parse) {
            lab.tab = tab;
        }
        if let Some(keys) = &setup.keys_zyx_deg {
            lab.comparator.keys = keys
                .iter()
                .map(|k| rotation::euler_to_quat(EulerOrder::ZYX, k.map(f64::to_radians)))
                .collect();
        }
        if let Some(on) = setup.shortest_arc {
            lab.comparator.shortest_arc = on;
        }
        self.set_up_joint(&setup);
    }

    /// The chart and angles of the step's set-up, as edits of the lab joint.
    fn set_up_joint(&mut self, setup: &Setup) {
        self.update_fk_for_lab();
        let view = view_context(&self.workspace, &self.prefs, &self.session, None);
        let Some(bone) = lab_bone(&view) else {
            return;
        };
        let chart = setup.chart.as_deref().and_then(parse_chart);
        let (index, current) = (bone.bone, bone.chart);
        if let Some(chart) = chart.filter(|c| *c != current) {
            self.apply(EditCommand::SetChart { bone: index, chart });
            self.update_fk_for_lab();
        }
        let Some(angles) = setup.euler_deg else {
            return;
        };
        let view = view_context(&self.workspace, &self.prefs, &self.session, None);
        let Some(bone) = lab_bone(&view) else {
            return;
        };
        let command = match bone.chart {
            Chart::Euler { .. } => set_coords(&view, &bone, &angles.map(f64::to_radians), "Lesson"),
            _ => super::set_rotation(&view, &bone, DQuat::IDENTITY, "Lesson"),
        };
        if let Command::Edit(edit) = command {
            self.apply(edit);
        }
    }

    /// Recomputes FK after a set-up edit (the lab joint's frame reads it).
    fn update_fk_for_lab(&mut self) {
        self.workspace.update();
    }
}
