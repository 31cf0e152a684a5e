//! The detection settings of the Mocap tab: the height, speed and acceleration thresholds (as
//! fractions of the skeleton's height H, per second and per second²) and the shortest plant in
//! seconds, typed as text; Re-detect parses and checks them ([`DetectionForm::settings`], pure)
//! and detects with them, or says which value is refused and why (NaN, out of range, not a
//! number); "Detect on selected" detects with them on the selected bones as the contact joints
//! instead of the feet found by name. Each field's accessible label is `"detection: <name>"`.

use eframe::egui::{self, Ui};

use crate::app::command::Command;
use crate::model::edit::EditCommand;
use crate::model::mocap::PlantSettings;
use crate::model::plant_track::PlantEdit;

/// How one setting is reached in the settings.
type Field = fn(&mut PlantSettings) -> &mut f64;

/// The settings' names as shown, and how each one is read from and written to the settings.
const FIELDS: [(&str, Field); 6] = [
    ("start below height (H)", |s| &mut s.height_on),
    ("hold below height (H)", |s| &mut s.height_off),
    ("start below speed (H/s)", |s| &mut s.speed_on),
    ("hold below speed (H/s)", |s| &mut s.speed_off),
    ("start below acceleration (H/s²)", |s| {
        &mut s.acceleration_on
    }),
    ("shortest plant (s)", |s| &mut s.min_duration),
];

/// The settings as typed, and the message of the last refused Re-detect.
#[derive(Clone, Debug)]
pub struct DetectionForm {
    /// The text of each setting, in the order the form shows them.
    pub texts: [String; 6],
    /// Why the last Re-detect was refused.
    pub error: Option<String>,
}

impl Default for DetectionForm {
    fn default() -> Self {
        let mut defaults = PlantSettings::default();
        DetectionForm {
            texts: FIELDS.map(|(_, field)| field(&mut defaults).to_string()),
            error: None,
        }
    }
}

impl DetectionForm {
    /// The settings the texts say (the others default), or which text is refused and why.
    pub fn settings(&self) -> Result<PlantSettings, String> {
        let mut settings = PlantSettings::default();
        for ((name, field), text) in FIELDS.iter().zip(&self.texts) {
            let value: f64 = text
                .trim()
                .parse()
                .map_err(|_| format!("{name}: \"{}\" is not a number", text.trim()))?;
            if !value.is_finite() {
                return Err(format!("{name}: {value} is not a finite number"));
            }
            *field(&mut settings) = value;
        }
        settings.validate().map_err(|e| e.to_string())?;
        Ok(settings)
    }

    /// The fields, Re-detect, Detect on selected (the `selected` bones) and the refusal
    /// message, if any.
    pub fn ui(&mut self, ui: &mut Ui, has_clip: bool, selected: &[usize], out: &mut Vec<Command>) {
        egui::CollapsingHeader::new("Detection settings")
            .id_salt("ossa.mocap.detection")
            .show(ui, |ui| {
                egui::Grid::new("ossa.mocap.detection.grid").show(ui, |ui| {
                    for ((name, _), text) in FIELDS.iter().zip(&mut self.texts) {
                        ui.label(*name);
                        let field = ui.add(egui::TextEdit::singleline(text).desired_width(70.0));
                        ui.ctx().accesskit_node_builder(field.id, |node| {
                            node.set_label(format!("detection: {name}"));
                        });
                        ui.end_row();
                    }
                });
                ui.horizontal(|ui| {
                    let redetect = ui.add_enabled(has_clip, egui::Button::new("Re-detect"));
                    let on_selected = ui
                        .add_enabled(
                            has_clip && !selected.is_empty(),
                            egui::Button::new("Detect on selected"),
                        )
                        .on_hover_text("The selected bones are the contact joints");
                    let bones = if on_selected.clicked() {
                        Some(selected.to_vec())
                    } else if redetect.clicked() {
                        Some(Vec::new())
                    } else {
                        None
                    };
                    if let Some(bones) = bones {
                        self.detect(bones, out);
                    }
                });
                if let Some(message) = &self.error {
                    ui.colored_label(ui.visuals().error_fg_color, message);
                }
            });
    }

    /// Detects with the typed settings on `bones` (the feet found by name when empty), or notes
    /// why the settings are refused.
    fn detect(&mut self, bones: Vec<usize>, out: &mut Vec<Command>) {
        match self.settings() {
            Ok(settings) => {
                self.error = None;
                let edit = if bones.is_empty() {
                    PlantEdit::Detect(settings)
                } else {
                    PlantEdit::DetectOn { bones, settings }
                };
                out.push(Command::Edit(EditCommand::Plants(edit)));
            }
            Err(message) => self.error = Some(message),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_settings_are_read_and_bad_ones_refused() {
        let form = DetectionForm::default();
        assert_eq!(form.settings(), Ok(PlantSettings::default()));
        let mut form = DetectionForm::default();
        form.texts[0] = " 0.03 ".into();
        form.texts[5] = "0.2".into();
        let s = form.settings().unwrap();
        assert_eq!((s.height_on, s.min_duration), (0.03, 0.2));
        form.texts[2] = "NaN".into();
        let e = form.settings().unwrap_err();
        assert!(e.contains("start below speed") && e.contains("NaN"), "{e}");
        form.texts[2] = "fast".into();
        assert!(form.settings().unwrap_err().contains("not a number"));
        // Hold below a smaller height than the start: refused by the settings' own check.
        form.texts[2] = "0.15".into();
        form.texts[1] = "0.01".into();
        assert!(form.settings().unwrap_err().contains("height_off"));
    }
}
