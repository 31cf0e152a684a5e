//! Gimbal-lock teaching for Euler-chart joints: how far the middle angle is from the value at
//! which the first and third rotation axes line up, and a short explanation when it is close.

use eframe::egui;

use eframe::egui::{Color32, RichText, Ui};

use crate::model::rotation::{self, EulerOrder};

/// Within this many degrees of the lock value a joint counts as *near* gimbal lock.
pub const NEAR_LOCK_DEGREES: f64 = 8.0;

/// Where a joint on an Euler chart stands with respect to gimbal lock.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum GimbalState {
    /// Far from lock.
    Free,
    /// The middle angle is within [`NEAR_LOCK_DEGREES`] of its lock value (degrees away).
    Near(f64),
    /// In lock (as `rotation::quat_to_euler` reports it).
    Locked,
}

/// The gimbal state of the rotation given by Euler `angles` (radians) in `order`.
pub fn gimbal_state(order: EulerOrder, angles: [f64; 3]) -> GimbalState {
    let q = rotation::euler_to_quat(order, angles);
    let principal = rotation::quat_to_euler(order, q);
    if principal.gimbal_lock {
        return GimbalState::Locked;
    }
    let middle = principal.angles[1];
    let margin = if order.is_proper() {
        middle.min(std::f64::consts::PI - middle)
    } else {
        std::f64::consts::FRAC_PI_2 - middle.abs()
    };
    let margin_deg = margin.to_degrees();
    if margin_deg <= NEAR_LOCK_DEGREES {
        GimbalState::Near(margin_deg)
    } else {
        GimbalState::Free
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tait_bryan_locks_at_ninety_degrees() {
        let zyx = EulerOrder::ZYX;
        assert_eq!(gimbal_state(zyx, [0.3, 0.2, -0.4]), GimbalState::Free);
        assert_eq!(
            gimbal_state(zyx, [0.3, std::f64::consts::FRAC_PI_2, -0.4]),
            GimbalState::Locked
        );
        match gimbal_state(zyx, [0.3, 85f64.to_radians(), -0.4]) {
            GimbalState::Near(d) => assert!((d - 5.0).abs() < 1e-6, "{d}"),
            other => panic!("{other:?}"),
        }
        // The middle angle beyond 90° is the same rotation as one below it: still near.
        assert!(matches!(
            gimbal_state(zyx, [0.0, 95f64.to_radians(), 0.0]),
            GimbalState::Near(_)
        ));
    }

    #[test]
    fn proper_euler_locks_at_zero() {
        let zxz = EulerOrder::zxz;
        assert_eq!(gimbal_state(zxz, [0.3, 0.0, 0.2]), GimbalState::Locked);
        assert!(matches!(
            gimbal_state(zxz, [0.3, 3f64.to_radians(), 0.2]),
            GimbalState::Near(_)
        ));
        assert_eq!(gimbal_state(zxz, [0.3, 1.0, 0.2]), GimbalState::Free);
    }
}
