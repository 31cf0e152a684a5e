//! Gimbal-lock teaching for Euler-chart joints: the note that explains, near or in lock, what
//! the model's [`GimbalState`] means (the state itself is computed in `ossa-model`).

use eframe::egui;

use eframe::egui::{Color32, RichText, Ui};

use crate::model::rotation::EulerOrder;
pub use crate::model::rotation::{GimbalState, gimbal_state};

/// The angle value (degrees) at which `order` locks, as text: `±90°` or `0° / 180°`.
fn lock_value(order: EulerOrder) -> &'static str {
    if order.is_proper() {
        "0° or 180°"
    } else {
        "±90°"
    }
}

/// Shows the gimbal state of a joint and, near or in lock, what it means.
pub fn gimbal_note(ui: &mut Ui, order: EulerOrder, names: &[&str; 4], state: GimbalState) {
    let (first, middle, last) = (&names[0], &names[1], &names[2]);
    let explain = format!(
        "With {middle} at {}, the {first} and {last} rotation axes line up: turning {first} or {last} \
         does the same thing, one degree of freedom is lost, and only their sum (or difference) is defined. \
         A quaternion chart has no such point.",
        lock_value(order),
    );
    match state {
        GimbalState::Free => {}
        GimbalState::Near(deg) => {
            let color = Color32::from_rgb(240, 190, 60);
            ui.label(
                RichText::new(format!(
                    "Near gimbal lock: {middle} is {deg:.1}° from {}",
                    lock_value(order)
                ))
                .color(color),
            )
            .on_hover_text(&explain);
            ui.add(egui::Label::new(RichText::new(explain).small().weak()).wrap());
        }
        GimbalState::Locked => {
            let color = Color32::from_rgb(255, 110, 90);
            ui.label(
                RichText::new(format!("Gimbal lock: {middle} = {}", lock_value(order)))
                    .strong()
                    .color(color),
            )
            .on_hover_text(&explain);
            ui.add(egui::Label::new(RichText::new(explain).small().weak()).wrap());
        }
    }
}
