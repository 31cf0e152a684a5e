//! The file's axes and unit (FBX `GlobalSettings`: UpAxis, FrontAxis, CoordAxis,
//! UnitScaleFactor) as a [`FileSpace`].

use ossa_model::space::{AxisDirection, FileSpace};

fn axis(a: ufbx::CoordinateAxis) -> Option<AxisDirection> {
    Some(match a {
        ufbx::CoordinateAxis::PositiveX => AxisDirection::PositiveX,
        ufbx::CoordinateAxis::NegativeX => AxisDirection::NegativeX,
        ufbx::CoordinateAxis::PositiveY => AxisDirection::PositiveY,
        ufbx::CoordinateAxis::NegativeY => AxisDirection::NegativeY,
        ufbx::CoordinateAxis::PositiveZ => AxisDirection::PositiveZ,
        ufbx::CoordinateAxis::NegativeZ => AxisDirection::NegativeZ,
        ufbx::CoordinateAxis::Unknown => return None,
    })
}

/// The scene's space; `None` (with a warning) when the file leaves an axis unknown or gives a
/// unit that is not a positive length.
pub(super) fn of_scene(scene: &ufbx::Scene, warnings: &mut Vec<String>) -> Option<FileSpace> {
    let axes = &scene.settings.axes;
    let unit = scene.settings.unit_meters;
    let space = match (axis(axes.right), axis(axes.up), axis(axes.front)) {
        (Some(right), Some(up), Some(front)) => FileSpace {
            right,
            up,
            front,
            unit_meters: unit,
        },
        _ => {
            warnings.push(
                "the file does not say which way its axes point; read as +Y up (no conversion)"
                    .to_string(),
            );
            return None;
        }
    };
    if space.metres_per_unit().is_none() {
        warnings.push(format!(
            "the file's unit ({unit} m) is not a positive length; read as metres"
        ));
        return Some(FileSpace {
            unit_meters: 1.0,
            ..space
        });
    }
    Some(space)
}
