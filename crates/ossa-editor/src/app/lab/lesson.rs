//! The guided lesson: the banner at the top of the lab (step sentence, Set up, the "done when"
//! check turning green, previous / next / reset, all on keys too) and the lesson picker page.
//! Lessons are data (`assets/lessons/*.json`, format and checks in [`crate::model::lesson`]).

use eframe::egui::{self, Color32, RichText, Ui};

use super::LabTab;
use crate::app::command::Command;
use crate::model::lesson::{Facts, Lesson, LessonError, LessonRun};

/// The lessons that ship with ossa: (id, JSON).
pub const BUILT_IN: [(&str, &str); 1] = [(
    "gimbal-lock",
    include_str!("../../../../../assets/lessons/gimbal-lock.json"),
)];

/// The lesson named `name`: a built-in id, else a file path.
pub fn load_lesson(name: &str) -> Result<Lesson, LessonError> {
    if let Some((id, text)) = BUILT_IN.iter().find(|(id, _)| *id == name) {
        return Lesson::from_json(text, id);
    }
    let text = std::fs::read_to_string(name).map_err(|e| LessonError::Format {
        source_name: name.to_string(),
        message: format!(
            "cannot read it ({e}); built-in lessons: {}",
            built_in_names()
        ),
    })?;
    Lesson::from_json(&text, name)
}

/// The built-in lesson ids, comma separated.
fn built_in_names() -> String {
    BUILT_IN.map(|(id, _)| id).join(", ")
}

/// The lesson's state.
#[derive(Clone, Debug, Default)]
pub struct LessonLab {
    /// The lesson in progress.
    pub run: Option<LessonRun>,
}

impl LessonLab {
    /// The page the shown step sets up, if any.
    pub fn tab(&self) -> Option<LabTab> {
        let run = self.run.as_ref()?;
        run.current().setup.tab.as_deref().and_then(LabTab::parse)
    }

    /// Evaluates the shown step's check; returns whether it is done.
    pub fn update(&mut self, facts: &Facts) -> bool {
        self.run.as_mut().is_some_and(|r| r.update(facts))
    }

    /// The banner over the lab's pages while a lesson runs.
    pub fn banner(&mut self, ui: &mut Ui, facts: &Facts, out: &mut Vec<Command>) {
        let done = self.update(facts);
        let Some(run) = &self.run else {
            return;
        };
        let step = run.current();
        let n = run.lesson.steps.len();
        egui::Frame::group(ui.style()).show(ui, |ui| {
            ui.horizontal(|ui| {
                ui.strong(&run.lesson.title);
                ui.label(format!("step {} of {n}", run.step + 1));
            });
            if !step.title.is_empty() {
                ui.heading(&step.title);
            }
            ui.add(egui::Label::new(RichText::new(&step.text).size(16.0)).wrap());
            ui.horizontal_wrapped(|ui| {
                button(ui, Command::LessonSetUp, out);
                if step.done_when.asks_acknowledgement() && !done {
                    button(ui, Command::LessonDone, out);
                }
                let (text, color) = if done {
                    ("Step done", Color32::from_rgb(90, 220, 120))
                } else {
                    ("Not yet", Color32::from_rgb(240, 190, 60))
                };
                ui.label(RichText::new(text).strong().color(color));
            });
            ui.horizontal(|ui| {
                button(ui, Command::LessonPrevious, out);
                button(ui, Command::LessonNext, out);
                button(ui, Command::LessonReset, out);
                button(ui, Command::CloseLesson, out);
            });
        });
    }

    /// The lesson page: pick a lesson.
    pub fn ui(&mut self, ui: &mut Ui, out: &mut Vec<Command>) {
        ui.heading("Guided lessons");
        ui.label(
            "A lesson is a JSON file (assets/lessons/): a sentence per step, a one-click set-up \
             and a check the lab verifies. Keys: Alt+Right next, Alt+Left previous, Alt+Enter set up, \
             Alt+Backspace reset.",
        );
        for (id, text) in BUILT_IN {
            let title = Lesson::from_json(text, id).map_or_else(|e| e.to_string(), |l| l.title);
            if ui.button(format!("Start: {title}")).clicked() {
                out.push(Command::OpenLesson(id.to_string()));
            }
        }
    }
}

/// A button for `command` with its keys in the tooltip.
fn button(ui: &mut Ui, command: Command, out: &mut Vec<Command>) {
    let keys = command.keys_text(ui.ctx());
    let tip = if keys.is_empty() {
        command.tooltip().to_string()
    } else {
        format!("{} ({keys})", command.tooltip())
    };
    if ui.button(command.label()).on_hover_text(tip).clicked() {
        out.push(command);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_lesson_parses_and_names_known_tabs() {
        for (id, text) in BUILT_IN {
            let lesson = Lesson::from_json(text, id).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(lesson.id, id);
            for step in &lesson.steps {
                if let Some(tab) = &step.setup.tab {
                    assert!(LabTab::parse(tab).is_some(), "{tab}");
                }
            }
        }
        for tab in crate::model::lesson::TABS {
            assert!(LabTab::parse(tab).is_some(), "{tab}");
        }
        assert!(load_lesson("no-such-lesson").is_err());
    }
}
