//! Files dragged over the window: the hint painted while they hover (what a drop opens is the
//! platform's: `native::dropped_paths`, `web::dropped_paths`).

use eframe::egui::{self, Color32};

/// Whether files are being dragged over the window.
pub fn files_hovering(ctx: &egui::Context) -> bool {
    ctx.input(|i| !i.raw.hovered_files.is_empty())
}

/// Darkens `ui`'s area and says "Drop to open" (while files hover over the window).
pub fn paint_drop_hint(ui: &egui::Ui) {
    let rect = ui.max_rect();
    ui.painter()
        .rect_filled(rect, 0.0, Color32::from_black_alpha(160));
    ui.painter().text(
        rect.center(),
        egui::Align2::CENTER_CENTER,
        "Drop to open",
        egui::FontId::proportional(28.0),
        Color32::WHITE,
    );
}
