//! One keyframe of a scalar curve: a time, a value, how the segment after it interpolates and the
//! two Bézier handles around it.

use serde::{Deserialize, Serialize};

/// How a curve goes from one key to the next (a property of the segment's first key).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Hold the key's value until the next key.
    Constant,
    /// A straight line to the next key.
    Linear,
    /// A cubic Bézier through this key's right handle and the next key's left handle.
    #[default]
    Bezier,
}

impl Interpolation {
    /// Every interpolation, in menu order.
    pub const ALL: [Interpolation; 3] = [
        Interpolation::Constant,
        Interpolation::Linear,
        Interpolation::Bezier,
    ];

    /// The name shown in menus.
    pub fn name(self) -> &'static str {
        match self {
            Interpolation::Constant => "Constant",
            Interpolation::Linear => "Linear",
            Interpolation::Bezier => "Bézier",
        }
    }
}

/// How a key's Bézier handles are set.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum HandleType {
    /// Computed from the neighbours (Catmull–Rom slope): smooth, may overshoot.
    Auto,
    /// Like `Auto`, but flat at extrema and limited so the curve never leaves the range of the
    /// neighbouring keys (no overshoot).
    #[default]
    AutoClamped,
    /// Set by the user, each side on its own.
    Free,
    /// Set by the user; the two handles stay on one line through the key.
    Aligned,
    /// Each handle points a third of the way to the neighbouring key (a straight segment when
    /// both ends are vector handles).
    Vector,
}

impl HandleType {
    /// Every handle type, in menu order.
    pub const ALL: [HandleType; 5] = [
        HandleType::Auto,
        HandleType::AutoClamped,
        HandleType::Free,
        HandleType::Aligned,
        HandleType::Vector,
    ];

    /// Whether the handles are computed from the neighbouring keys (rather than stored).
    pub fn is_computed(self) -> bool {
        matches!(
            self,
            HandleType::Auto | HandleType::AutoClamped | HandleType::Vector
        )
    }

    /// The name shown in menus.
    pub fn name(self) -> &'static str {
        match self {
            HandleType::Auto => "Auto",
            HandleType::AutoClamped => "Auto clamped",
            HandleType::Free => "Free",
            HandleType::Aligned => "Aligned",
            HandleType::Vector => "Vector",
        }
    }
}

/// A Bézier handle as an offset from its key: `dt` seconds (≤ 0 on the left, ≥ 0 on the right)
/// and `dv` in the curve's unit.
#[derive(Copy, Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Handle {
    /// Time offset from the key, seconds.
    pub dt: f64,
    /// Value offset from the key.
    pub dv: f64,
}

impl Handle {
    /// A handle `dt` seconds away with slope `slope` (value per second).
    pub fn with_slope(dt: f64, slope: f64) -> Handle {
        Handle { dt, dv: dt * slope }
    }

    /// Whether both numbers are finite.
    pub fn is_finite(self) -> bool {
        self.dt.is_finite() && self.dv.is_finite()
    }
}

/// Which handle of a key.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// The handle before the key in time.
    Left,
    /// The handle after the key in time.
    Right,
}

/// One keyframe of a [`Curve`](super::curve::Curve). Stored without its handles when their type
/// is computed (a curve recomputes them on reading, so nothing is lost; a BVH clip's file was
/// mostly handles).
#[derive(Copy, Clone, Debug, PartialEq, Deserialize)]
pub struct Key {
    /// Time, seconds.
    pub time: f64,
    /// Value (radians for angles, file units for lengths).
    pub value: f64,
    /// Interpolation of the segment from this key to the next.
    #[serde(default)]
    pub interpolation: Interpolation,
    /// How the handles are set.
    #[serde(default)]
    pub handle_type: HandleType,
    /// The left handle (offset, `dt ≤ 0`); recomputed for computed handle types.
    #[serde(default)]
    pub left: Handle,
    /// The right handle (offset, `dt ≥ 0`); recomputed for computed handle types.
    #[serde(default)]
    pub right: Handle,
}

impl Serialize for Key {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let stored = !self.handle_type.is_computed();
        // Defaults (Bézier, auto clamped) are left out: most keys of a clip have them.
        let interpolation = self.interpolation != Interpolation::default();
        let handle_type = self.handle_type != HandleType::default();
        let fields =
            2 + usize::from(interpolation) + usize::from(handle_type) + 2 * usize::from(stored);
        let mut st = s.serialize_struct("Key", fields)?;
        st.serialize_field("time", &self.time)?;
        st.serialize_field("value", &self.value)?;
        if interpolation {
            st.serialize_field("interpolation", &self.interpolation)?;
        } else {
            st.skip_field("interpolation")?;
        }
        if handle_type {
            st.serialize_field("handle_type", &self.handle_type)?;
        } else {
            st.skip_field("handle_type")?;
        }
        if stored {
            st.serialize_field("left", &self.left)?;
            st.serialize_field("right", &self.right)?;
        } else {
            st.skip_field("left")?;
            st.skip_field("right")?;
        }
        st.end()
    }
}

impl Key {
    /// A key with the default interpolation (Bézier) and auto-clamped handles.
    pub fn new(time: f64, value: f64) -> Key {
        Key {
            time,
            value,
            interpolation: Interpolation::default(),
            handle_type: HandleType::default(),
            left: Handle::default(),
            right: Handle::default(),
        }
    }

    /// The same key with `interpolation`.
    pub fn with_interpolation(mut self, interpolation: Interpolation) -> Key {
        self.interpolation = interpolation;
        self
    }

    /// The handle on `side`.
    pub fn handle(&self, side: Side) -> Handle {
        match side {
            Side::Left => self.left,
            Side::Right => self.right,
        }
    }

    /// Whether every number of the key is finite.
    pub fn is_finite(&self) -> bool {
        self.time.is_finite()
            && self.value.is_finite()
            && self.left.is_finite()
            && self.right.is_finite()
    }
}
