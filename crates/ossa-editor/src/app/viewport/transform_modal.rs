//! The state machine of the G / R modal transforms (Blender's pose mode), free of egui: it takes
//! the modal's keys ([`ModalKey`]) and the cursor, and says what rotation or translation they
//! ask for, in world space, and what the status line shows.
//!
//! - **R** rotates about the view axis by the angle the cursor sweeps around the pivot (the
//!   active bone's joint, on screen), counted across turns; **G** moves in the view plane by the
//!   cursor's motion at the pivot's depth.
//! - **X / Y / Z** constrain to that world axis; the same key again to the bone's local axis,
//!   a third time back to the view (Blender's cycle). With an axis, R follows the cursor's sweep
//!   as seen (its sign flips when the axis points away from the viewer), G takes the part of the
//!   motion along the axis.
//! - Typed digits, `-` and `.` (Backspace deletes) set the exact value: degrees for R (about the
//!   axis by the right-hand rule; the view axis without one), meters for G (along world X
//!   without an axis, like Blender).
//! - **Enter** confirms, **Esc** cancels; the viewport maps left and right clicks to these.

use glam::{Vec2, Vec3};

/// The keys of a running modal, for the status line after its value.
pub const HINT: &str =
    "X Y Z: axis · type a value · Enter or click: confirm · Esc or right click: cancel";

/// Longest typed value kept (characters); more digits are ignored.
const MAX_TYPED: usize = 12;

/// What the modal does.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TransformMode {
    /// R: rotate each bone about its own joint.
    Rotate,
    /// G: move bones with translation coordinates (roots, sliders).
    Grab,
}

/// A coordinate axis.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Axis {
    /// X.
    X,
    /// Y.
    Y,
    /// Z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// The world unit vector.
    pub fn world(self) -> Vec3 {
        [Vec3::X, Vec3::Y, Vec3::Z][self.index()]
    }

    fn name(self) -> &'static str {
        ["X", "Y", "Z"][self.index()]
    }
}

/// Which axis the transform is held to.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Constraint {
    /// None: about the view axis (R) or in the view plane (G).
    #[default]
    View,
    /// A world axis.
    World(Axis),
    /// An axis of each bone's own frame.
    Local(Axis),
}

/// A key the running modal takes (the key reader turns presses into these).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ModalKey {
    /// X, Y or Z: constrain (again: local axis, a third time: none).
    Axis(Axis),
    /// A digit of the typed value.
    Digit(u8),
    /// `-`: negate the typed value.
    Minus,
    /// `.`: the decimal point.
    Point,
    /// Backspace: delete the last typed character.
    Backspace,
    /// Enter: confirm.
    Confirm,
    /// Esc: cancel.
    Cancel,
    /// R or G during the modal: switch to that mode.
    Mode(TransformMode),
}

/// What a key did to the modal.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Still running (the value may have changed).
    Running,
    /// Confirmed: the current value stands.
    Confirmed,
    /// Cancelled: back to the pose before the modal.
    Cancelled,
}

/// The camera's axes and scale at the pivot, for turning screen motion into world motion.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ViewFrame {
    /// World direction of screen right.
    pub right: Vec3,
    /// World direction of screen up.
    pub up: Vec3,
    /// World direction towards the viewer.
    pub back: Vec3,
    /// World meters per screen point at the pivot's depth.
    pub meters_per_point: f32,
}

/// A running G or R modal.
#[derive(Clone, Debug, PartialEq)]
pub struct TransformModal {
    /// Rotate or grab.
    pub mode: TransformMode,
    /// The axis constraint.
    pub constraint: Constraint,
    typed: String,
    /// The pivot on screen (points).
    pivot: Vec2,
    /// The cursor when the modal started.
    start: Vec2,
    /// The cursor now.
    cursor: Vec2,
    /// The angle swept around the pivot so far, radians, counter-clockwise as seen.
    swept: f64,
}

/// The counter-clockwise (as seen on a y-down screen) angle from `a` to `b`, radians.
fn screen_angle(a: Vec2, b: Vec2) -> f64 {
    let cross = f64::from(a.x * b.y - a.y * b.x);
    let dot = f64::from(a.dot(b));
    -cross.atan2(dot)
}

impl TransformModal {
    /// A modal in `mode` about the screen point `pivot`, with the cursor at `cursor`.
    pub fn new(mode: TransformMode, pivot: Vec2, cursor: Vec2) -> TransformModal {
        TransformModal {
            mode,
            constraint: Constraint::View,
            typed: String::new(),
            pivot,
            start: cursor,
            cursor,
            swept: 0.0,
        }
    }

    /// Takes one key; says whether the modal goes on, was confirmed or cancelled.
    pub fn key(&mut self, key: ModalKey) -> Outcome {
        match key {
            ModalKey::Axis(axis) => {
                self.constraint = match self.constraint {
                    Constraint::World(a) if a == axis => Constraint::Local(axis),
                    Constraint::Local(a) if a == axis => Constraint::View,
                    _ => Constraint::World(axis),
                };
            }
            ModalKey::Digit(d) if d <= 9 => {
                if self.typed.len() < MAX_TYPED {
                    self.typed.push(char::from(b'0' + d));
                }
            }
            ModalKey::Digit(_) => {}
            ModalKey::Minus => match self.typed.strip_prefix('-') {
                Some(rest) => self.typed = rest.to_string(),
                None => self.typed.insert(0, '-'),
            },
            ModalKey::Point => {
                if !self.typed.contains('.') && self.typed.len() < MAX_TYPED {
                    self.typed.push('.');
                }
            }
            ModalKey::Backspace => {
                self.typed.pop();
            }
            ModalKey::Confirm => return Outcome::Confirmed,
            ModalKey::Cancel => return Outcome::Cancelled,
            ModalKey::Mode(mode) => self.mode = mode,
        }
        Outcome::Running
    }

    /// The cursor as last moved (screen points).
    pub fn cursor(&self) -> Vec2 {
        self.cursor
    }

    /// Moves the cursor to `cursor` (screen points); R counts the sweep across turns.
    pub fn mouse(&mut self, cursor: Vec2) {
        let (a, b) = (self.cursor - self.pivot, cursor - self.pivot);
        if a.length_squared() > 1e-6 && b.length_squared() > 1e-6 {
            self.swept += screen_angle(a, b);
        }
        self.cursor = cursor;
    }

    /// The typed value (`None` while nothing is typed; a lone `-` or `.` is 0).
    pub fn typed(&self) -> Option<f64> {
        if self.typed.is_empty() {
            return None;
        }
        let number: f64 = self.typed.trim_start_matches('-').parse().unwrap_or(0.0);
        let value = if self.typed.starts_with('-') {
            -number
        } else {
            number
        };
        Some(value).filter(|v| v.is_finite())
    }

    /// The world axis of the constraint for a bone whose frame has the world axes `local`.
    fn axis(&self, view: &ViewFrame, local: &[Vec3; 3]) -> Vec3 {
        match self.constraint {
            Constraint::View => view.back,
            Constraint::World(a) => a.world(),
            Constraint::Local(a) => local[a.index()].normalize_or(a.world()),
        }
    }

    /// The world rotation (unit axis, radians) asked for, for a bone whose frame has the world
    /// axes `local`.
    pub fn rotation(&self, view: &ViewFrame, local: &[Vec3; 3]) -> (Vec3, f64) {
        let axis = self.axis(view, local);
        if let Some(degrees) = self.typed() {
            return (axis, degrees.to_radians());
        }
        let facing = if axis.dot(view.back) < 0.0 { -1.0 } else { 1.0 };
        (axis, self.swept * facing)
    }

    /// The world translation (meters) asked for, for a bone whose frame has the world axes
    /// `local`.
    pub fn translation(&self, view: &ViewFrame, local: &[Vec3; 3]) -> Vec3 {
        let along = match self.constraint {
            Constraint::View => None,
            _ => Some(self.axis(view, local)),
        };
        if let Some(meters) = self.typed() {
            return along.unwrap_or(Vec3::X) * meters as f32;
        }
        let d = (self.cursor - self.start) * view.meters_per_point;
        let motion = view.right * d.x - view.up * d.y;
        match along {
            Some(a) => a * motion.dot(a),
            None => motion,
        }
    }

    /// What the status line shows ("Rotate X 45°", "Grab local Y 0.120 m").
    pub fn status(&self, view: &ViewFrame, local: &[Vec3; 3]) -> String {
        let axis = match self.constraint {
            Constraint::View => String::new(),
            Constraint::World(a) => format!(" {}", a.name()),
            Constraint::Local(a) => format!(" local {}", a.name()),
        };
        let typed = (!self.typed.is_empty()).then_some(self.typed.as_str());
        let (verb, value) = match self.mode {
            TransformMode::Rotate => {
                let value = match typed {
                    Some(t) => format!("{t}°"),
                    None => format!("{:.1}°", self.rotation(view, local).1.to_degrees()),
                };
                ("Rotate", value)
            }
            TransformMode::Grab => {
                let value = match typed {
                    Some(t) => format!("{t} m"),
                    None => format!("{:.3} m", self.translation(view, local).length()),
                };
                ("Grab", value)
            }
        };
        let view_note = if self.constraint == Constraint::View {
            " (view)"
        } else {
            ""
        };
        format!("{verb}{axis} {value}{view_note}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Looking along -Z (front view): right +X, up +Y, towards the viewer +Z.
    const FRONT: ViewFrame = ViewFrame {
        right: Vec3::X,
        up: Vec3::Y,
        back: Vec3::Z,
        meters_per_point: 0.01,
    };
    const LOCAL: [Vec3; 3] = [Vec3::Y, Vec3::Z, Vec3::X];

    fn typed(modal: &mut TransformModal, keys: &[ModalKey]) {
        for &k in keys {
            assert_eq!(modal.key(k), Outcome::Running);
        }
    }

    #[test]
    fn r_x_45_is_45_degrees_about_world_x() {
        let mut m = TransformModal::new(TransformMode::Rotate, Vec2::ZERO, Vec2::new(100.0, 0.0));
        typed(
            &mut m,
            &[
                ModalKey::Axis(Axis::X),
                ModalKey::Digit(4),
                ModalKey::Digit(5),
            ],
        );
        m.mouse(Vec2::new(0.0, -100.0)); // the typed value wins over the cursor
        let (axis, angle) = m.rotation(&FRONT, &LOCAL);
        assert_eq!(axis, Vec3::X);
        assert!((angle - 45f64.to_radians()).abs() < 1e-12);
        assert!(m.status(&FRONT, &LOCAL).starts_with("Rotate X 45°"));
        assert_eq!(m.key(ModalKey::Confirm), Outcome::Confirmed);
    }

    #[test]
    fn the_same_axis_again_is_local_then_none() {
        let mut m = TransformModal::new(TransformMode::Rotate, Vec2::ZERO, Vec2::X);
        m.key(ModalKey::Axis(Axis::Y));
        assert_eq!(m.constraint, Constraint::World(Axis::Y));
        m.key(ModalKey::Axis(Axis::Y));
        assert_eq!(m.constraint, Constraint::Local(Axis::Y));
        assert_eq!(m.rotation(&FRONT, &LOCAL).0, LOCAL[1]);
        assert!(m.status(&FRONT, &LOCAL).starts_with("Rotate local Y"));
        m.key(ModalKey::Axis(Axis::Z));
        assert_eq!(m.constraint, Constraint::World(Axis::Z));
        m.key(ModalKey::Axis(Axis::Z));
        m.key(ModalKey::Axis(Axis::Z));
        assert_eq!(m.constraint, Constraint::View);
    }

    #[test]
    fn typing_minus_point_and_backspace() {
        let mut m = TransformModal::new(TransformMode::Grab, Vec2::ZERO, Vec2::ZERO);
        assert_eq!(m.typed(), None);
        typed(
            &mut m,
            &[
                ModalKey::Digit(1),
                ModalKey::Point,
                ModalKey::Point,
                ModalKey::Digit(2),
                ModalKey::Digit(5),
                ModalKey::Minus,
            ],
        );
        assert_eq!(m.typed(), Some(-1.25));
        m.key(ModalKey::Backspace);
        assert_eq!(m.typed(), Some(-1.2));
        m.key(ModalKey::Minus);
        assert_eq!(m.typed(), Some(1.2));
        // Without an axis a typed grab goes along world X.
        assert_eq!(m.translation(&FRONT, &LOCAL), Vec3::X * 1.2);
        for _ in 0..3 {
            m.key(ModalKey::Backspace);
        }
        assert_eq!(m.typed(), None, "all deleted: the cursor drives again");
        for _ in 0..40 {
            m.key(ModalKey::Digit(9));
        }
        assert_eq!(m.typed.len(), MAX_TYPED);
        assert!(m.typed().is_some_and(f64::is_finite));
    }

    #[test]
    fn the_cursor_sweep_drives_the_angle_across_turns() {
        let mut m = TransformModal::new(TransformMode::Rotate, Vec2::ZERO, Vec2::new(100.0, 0.0));
        // Up on a y-down screen is counter-clockwise as seen: a positive turn about the view.
        for k in 1..=12 {
            let a = k as f32 * std::f32::consts::FRAC_PI_4;
            m.mouse(Vec2::new(a.cos(), -a.sin()) * 100.0);
        }
        let (axis, angle) = m.rotation(&FRONT, &LOCAL);
        assert_eq!(axis, Vec3::Z);
        assert!((angle - 3.0 * std::f64::consts::PI).abs() < 1e-5, "{angle}");
        // About an axis pointing away from the viewer the same sweep is the opposite angle.
        m.constraint = Constraint::World(Axis::Z);
        let mut away = FRONT;
        away.back = -Vec3::Z;
        assert!((m.rotation(&away, &LOCAL).1 + 3.0 * std::f64::consts::PI).abs() < 1e-5);
        // The cursor on the pivot adds nothing.
        m.mouse(Vec2::ZERO);
        m.mouse(Vec2::new(0.0, 50.0));
        assert!(m.rotation(&FRONT, &LOCAL).1.is_finite());
    }

    #[test]
    fn grab_follows_the_cursor_in_the_view_plane_or_along_the_axis() {
        let mut m = TransformModal::new(TransformMode::Grab, Vec2::ZERO, Vec2::new(10.0, 10.0));
        m.mouse(Vec2::new(30.0, -20.0));
        let t = m.translation(&FRONT, &LOCAL);
        assert!((t - Vec3::new(0.2, 0.3, 0.0)).length() < 1e-6, "{t}");
        m.key(ModalKey::Axis(Axis::Y));
        let t = m.translation(&FRONT, &LOCAL);
        assert!((t - Vec3::new(0.0, 0.3, 0.0)).length() < 1e-6, "{t}");
        assert!(m.status(&FRONT, &LOCAL).starts_with("Grab Y 0.300 m"));
        assert_eq!(m.key(ModalKey::Cancel), Outcome::Cancelled);
    }
}
