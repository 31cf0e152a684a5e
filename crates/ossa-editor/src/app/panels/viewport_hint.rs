//! The first-run hint line at the foot of the viewport: how to pose, select and find the keys.
//! Its × dismisses it for good (a preference; View → Viewport hint brings it back).

use eframe::egui;

use super::{Panel, ViewContext};
use crate::app::command::Command;

/// The hint's text.
pub const HINT: &str = "drag a bone's tip to pose with IK · click to select · F1 for keys";

/// The hint line over the viewport's rectangle.
#[derive(Copy, Clone, Debug)]
pub struct ViewportHint {
    /// The viewport's rectangle (screen points).
    pub viewport: egui::Rect,
}

impl Panel for ViewportHint {
    fn ui(&mut self, ui: &mut egui::Ui, _view: &ViewContext, out: &mut Vec<Command>) {
        let anchor = self.viewport.left_bottom() + egui::vec2(10.0, -10.0);
        egui::Area::new(egui::Id::unique("ossa.viewport_hint"))
            .fixed_pos(anchor)
            .pivot(egui::Align2::LEFT_BOTTOM)
            .order(egui::Order::Middle)
            .show(ui.ctx(), |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.horizontal(|ui| {
                        ui.label(egui::RichText::new(HINT).weak());
                        let close = ui
                            .small_button("×")
                            .on_hover_text("Hide this hint (View, Viewport hint shows it again)");
                        ui.ctx().accesskit_node_builder(close.id, |node| {
                            node.set_label("dismiss the viewport hint")
                        });
                        if close.clicked() {
                            out.push(Command::ToggleViewportHint);
                        }
                    });
                });
            });
    }
}
