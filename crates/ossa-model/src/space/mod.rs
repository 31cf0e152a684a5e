//! The coordinate system a file's numbers are in: which way its axes point and how long its
//! unit is. ossa keeps an imported file's positions in the file's own units and axes (so the
//! command line prints the numbers the authoring tool shows); [`FileSpace`] on the document
//! remembers what they are, so the editor can show the model upright and the glTF export can
//! convert to glTF's +Y up, metres ([`to_gltf_space`]).
//!
//! ossa's (and glTF's) own space is [`FileSpace::GLTF`]: right-handed, right = +X, up = +Y,
//! front = +Z, one unit = one metre.

mod convert;

pub use convert::{SpaceError, to_gltf_space};

use glam::{DMat3, DQuat, DVec3};
use serde::{Deserialize, Serialize};

/// A signed coordinate axis.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisDirection {
    /// +X.
    PositiveX,
    /// −X.
    NegativeX,
    /// +Y.
    PositiveY,
    /// −Y.
    NegativeY,
    /// +Z.
    PositiveZ,
    /// −Z.
    NegativeZ,
}

impl AxisDirection {
    /// The unit vector of the axis.
    pub fn vector(self) -> DVec3 {
        match self {
            AxisDirection::PositiveX => DVec3::X,
            AxisDirection::NegativeX => DVec3::NEG_X,
            AxisDirection::PositiveY => DVec3::Y,
            AxisDirection::NegativeY => DVec3::NEG_Y,
            AxisDirection::PositiveZ => DVec3::Z,
            AxisDirection::NegativeZ => DVec3::NEG_Z,
        }
    }

    /// `+x`, `-x`, `+y`, `-y`, `+z` or `-z`, as the command line writes it.
    pub fn name(self) -> &'static str {
        match self {
            AxisDirection::PositiveX => "+x",
            AxisDirection::NegativeX => "-x",
            AxisDirection::PositiveY => "+y",
            AxisDirection::NegativeY => "-y",
            AxisDirection::PositiveZ => "+z",
            AxisDirection::NegativeZ => "-z",
        }
    }
}

/// Which file axes point right, up and towards the viewer (front), and the length of one file
/// unit in metres.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FileSpace {
    /// The file axis that points right.
    pub right: AxisDirection,
    /// The file axis that points up.
    pub up: AxisDirection,
    /// The file axis that points to the front (towards the viewer).
    pub front: AxisDirection,
    /// One file unit in metres (0.01 for centimetres).
    pub unit_meters: f64,
}

impl FileSpace {
    /// ossa's and glTF's space: right +X, up +Y, front +Z, metres.
    pub const GLTF: FileSpace = FileSpace {
        right: AxisDirection::PositiveX,
        up: AxisDirection::PositiveY,
        front: AxisDirection::PositiveZ,
        unit_meters: 1.0,
    };

    /// Whether the space is glTF's (axes and unit).
    pub fn is_gltf(&self) -> bool {
        *self == FileSpace::GLTF
    }

    /// The rotation that takes file coordinates to glTF axes (right → +X, up → +Y, front → +Z);
    /// `None` when the three axes are not perpendicular or make a left-handed frame (a mirror,
    /// not a rotation, would be needed).
    pub fn rotation_to_gltf(&self) -> Option<DQuat> {
        let (r, u, f) = (self.right.vector(), self.up.vector(), self.front.vector());
        if r.dot(u) != 0.0 || r.dot(f) != 0.0 || u.dot(f) != 0.0 || r.cross(u) != f {
            return None;
        }
        // Rows are the file's right, up and front: (row i) · v is v's glTF coordinate i.
        let gltf_from_file = DMat3::from_cols(r, u, f).transpose();
        Some(DQuat::from_mat3(&gltf_from_file))
    }

    /// The scale that takes file units to metres, when it is positive and finite.
    pub fn metres_per_unit(&self) -> Option<f64> {
        (self.unit_meters.is_finite() && self.unit_meters > 0.0).then_some(self.unit_meters)
    }

    /// One line for the command line and the editor: `up +z, front -y, right +x, 0.01 m per unit`.
    pub fn describe(&self) -> String {
        format!(
            "up {}, front {}, right {}, {} m per unit",
            self.up.name(),
            self.front.name(),
            self.right.name(),
            self.unit_meters
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_up_becomes_y_up_and_left_handed_is_refused() {
        let z_up = FileSpace {
            right: AxisDirection::PositiveX,
            up: AxisDirection::PositiveZ,
            front: AxisDirection::NegativeY,
            unit_meters: 0.01,
        };
        let r = z_up.rotation_to_gltf().unwrap();
        assert!((r * DVec3::Z - DVec3::Y).length() < 1e-12);
        assert!((r * DVec3::NEG_Y - DVec3::Z).length() < 1e-12);
        assert!((r * DVec3::X - DVec3::X).length() < 1e-12);
        assert_eq!(FileSpace::GLTF.rotation_to_gltf(), Some(DQuat::IDENTITY));
        let mirrored = FileSpace {
            front: AxisDirection::PositiveY,
            ..z_up
        };
        assert_eq!(mirrored.rotation_to_gltf(), None);
        let degenerate = FileSpace {
            front: AxisDirection::PositiveZ,
            ..z_up
        };
        assert_eq!(degenerate.rotation_to_gltf(), None);
        assert_eq!(z_up.metres_per_unit(), Some(0.01));
        assert_eq!(
            z_up.describe(),
            "up +z, front -y, right +x, 0.01 m per unit"
        );
    }
}
