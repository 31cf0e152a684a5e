//! Notifications: short messages (a file that would not open, a refused value, a saved file)
//! shown as toasts in the bottom-right corner until they expire or are dismissed.
//!
//! One event is one toast: a message that is already on screen is not stacked again (its toast
//! is refreshed and counts the repeats), and at most [`MAX_SHOWN`] toasts are kept, the oldest
//! dropped first, in a stack that never grows past [`MAX_STACK_HEIGHT`] of the window.

use eframe::egui;

use eframe::egui::{Align2, Color32, RichText};

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// How serious a notification is; decides its color and how long it stays.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Level {
    /// Something happened as asked (saved, recovered).
    Info,
    /// Something was refused or adjusted (a NaN typed into a field).
    Warning,
    /// Something failed (a file that would not open or save).
    Error,
}

impl Level {
    /// Seconds the notification stays on screen.
    pub fn lifetime(self) -> f64 {
        match self {
            Level::Info => 5.0,
            Level::Warning => 10.0,
            Level::Error => 30.0,
        }
    }

    fn color(self) -> Color32 {
        match self {
            Level::Info => Color32::from_rgb(120, 190, 255),
            Level::Warning => Color32::from_rgb(240, 190, 60),
            Level::Error => Color32::from_rgb(255, 100, 90),
        }
    }

    fn title(self) -> &'static str {
        match self {
            Level::Info => "Info",
            Level::Warning => "Warning",
            Level::Error => "Error",
        }
    }
}

/// One message.
#[derive(Clone, Debug, PartialEq)]
pub struct Notice {
    /// How serious it is.
    pub level: Level,
    /// The message (for file errors: `file: what is wrong where`).
    pub text: String,
    /// egui time (seconds) when it was posted (last repeated).
    pub posted: f64,
    /// How many times the same message was posted while on screen (1: once).
    pub count: usize,
}

/// The messages currently shown, oldest first.
#[derive(Clone, Debug, Default)]
pub struct Notifications {
    items: Vec<Notice>,
}

/// Most messages kept on screen at once (older ones are dropped).
pub const MAX_SHOWN: usize = 5;

/// The stack's height at most, as a fraction of the window's height (more scrolls).
pub const MAX_STACK_HEIGHT: f32 = 0.6;

impl Notifications {
    /// Posts a message at egui time `now`. The same message (level and text) already on screen
    /// is not shown twice: it moves to the top, its lifetime restarts and its count goes up.
    pub fn push(&mut self, level: Level, text: impl Into<String>, now: f64) {
        let text = text.into();
        let mut count = 1;
        if let Some(i) = self
            .items
            .iter()
            .position(|n| n.level == level && n.text == text)
        {
            count += self.items.remove(i).count;
        }
        self.items.push(Notice {
            level,
            text,
            posted: now,
            count,
        });
        if self.items.len() > MAX_SHOWN {
            self.items.remove(0);
        }
    }

    /// The messages on screen, oldest first.
    pub fn items(&self) -> &[Notice] {
        &self.items
    }

    /// Draws the toasts and drops expired or dismissed ones.
    pub fn show(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        self.items.retain(|n| now - n.posted < n.level.lifetime());
        let Some(next_expiry) = self
            .items
            .iter()
            .map(|n| n.posted + n.level.lifetime() - now)
            .reduce(f64::min)
        else {
            return;
        };
        ctx.request_repaint_after(std::time::Duration::from_secs_f64(next_expiry.max(0.0)));
        let mut dismissed = None;
        egui::Area::new(egui::Id::unique("ossa.notifications"))
            .anchor(Align2::RIGHT_BOTTOM, egui::vec2(-12.0, -36.0))
            .order(egui::Order::Foreground)
            .interactable(true)
            .show(ctx, |ui| {
                ui.set_max_width(420.0);
                let max_height = ctx.content_rect().height() * MAX_STACK_HEIGHT;
                egui::ScrollArea::vertical()
                    .max_height(max_height)
                    .stick_to_bottom(true)
                    .show(ui, |ui| self.toasts(ui, &mut dismissed));
            });
        if let Some(i) = dismissed {
            self.items.remove(i);
        }
    }

    /// The toasts, oldest first; sets `dismissed` to the one whose × was clicked.
    fn toasts(&self, ui: &mut egui::Ui, dismissed: &mut Option<usize>) {
        for (i, n) in self.items.iter().enumerate() {
            egui::Frame::popup(ui.style())
                .stroke(egui::Stroke::new(1.0, n.level.color()))
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        ui.label(
                            RichText::new(n.level.title())
                                .strong()
                                .color(n.level.color()),
                        );
                        if n.count > 1 {
                            ui.label(RichText::new(format!("×{}", n.count)).weak());
                        }
                        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                            if ui.small_button("×").on_hover_text("Dismiss").clicked() {
                                *dismissed = Some(i);
                            }
                        });
                    });
                    ui.add(egui::Label::new(&n.text).wrap());
                });
            ui.add_space(4.0);
        }
    }
}

impl Panel for Notifications {
    fn ui(&mut self, ui: &mut egui::Ui, _view: &ViewContext, _out: &mut Vec<Command>) {
        self.show(ui.ctx());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_newest_messages() {
        let mut n = Notifications::default();
        for i in 0..10 {
            n.push(Level::Info, format!("m{i}"), 0.0);
        }
        assert_eq!(n.items().len(), MAX_SHOWN);
        assert_eq!(n.items()[0].text, format!("m{}", 10 - MAX_SHOWN));
        assert_eq!(n.items().last().map(|m| m.text.as_str()), Some("m9"));
    }

    #[test]
    fn the_same_message_twice_is_one_toast() {
        let mut n = Notifications::default();
        n.push(Level::Warning, "x.y: \"abc\" is not a finite number", 1.0);
        n.push(Level::Info, "other", 1.5);
        n.push(Level::Warning, "x.y: \"abc\" is not a finite number", 2.0);
        assert_eq!(n.items().len(), 2);
        let last = &n.items()[1];
        assert_eq!(
            (last.count, last.posted),
            (2, 2.0),
            "moved to the top, refreshed"
        );
        n.push(Level::Error, "x.y: \"abc\" is not a finite number", 2.0);
        assert_eq!(n.items().len(), 3, "another level is another message");
    }
}
