//! Pose files: JSON `{"dofs": {"DOF_NAME": value, ...}}`; coordinates not named keep their value.

use serde_json::{Map, Value, json};

use ossa_model::dofs::{self, DofLayout};
use ossa_model::skeleton::Skeleton;

/// Why a pose document could not be applied; messages name the offending key.
#[derive(Debug, thiserror::Error)]
pub enum PoseError {
    /// The text is not JSON.
    #[error("line {line}, column {column}: {source}")]
    Json {
        /// Where.
        line: usize,
        /// Where on the line.
        column: usize,
        /// What the JSON parser says.
        source: serde_json::Error,
    },
    /// No `"dofs"` object.
    #[error("a pose needs an object \"dofs\": {{\"NAME\": value, ...}}")]
    NoDofs,
    /// A key that is no coordinate of the skeleton.
    #[error("dofs.{0}: no such coordinate")]
    UnknownCoordinate(String),
    /// A value that is a number, but NaN or infinite (written as a string: `"NaN"`, `"inf"`).
    #[error("dofs.{name}: {value} is not a finite number")]
    NotFinite {
        /// The coordinate.
        name: String,
        /// The value given.
        value: Value,
    },
    /// A value that is not a number at all (`"abc"`, `true`, `null`, an object).
    #[error("dofs.{name}: {value} is not a number")]
    NotANumber {
        /// The coordinate.
        name: String,
        /// The value given.
        value: Value,
    },
}

/// The number `v` holds: a JSON number, or a string that reads as one (`"0.5"`, `"NaN"`);
/// `Err(true)` when it is a number but not finite, `Err(false)` when it is no number.
fn number_of(v: &Value) -> Result<f64, bool> {
    let x = match v {
        Value::Number(n) => n.as_f64().ok_or(false)?,
        Value::String(s) => s.trim().parse::<f64>().map_err(|_| false)?,
        _ => return Err(false),
    };
    if x.is_finite() { Ok(x) } else { Err(true) }
}

/// The pose `q` as `{"dofs": {...}}` in layout order (radians, file length units).
pub fn to_json(layout: &DofLayout, q: &[f64]) -> Value {
    let dofs: Map<String, Value> = layout
        .dofs()
        .iter()
        .zip(q)
        .map(|(d, v)| (d.name.clone(), json!(v)))
        .collect();
    json!({ "dofs": dofs })
}

/// Applies a pose document to `q`: every named coordinate is set (quaternions kept unit length,
/// values clamped to limits); others keep their value. Errors name the offending key.
pub fn apply_json(skeleton: &Skeleton, value: &Value, q: &mut [f64]) -> Result<(), PoseError> {
    let dofs = value
        .get("dofs")
        .and_then(Value::as_object)
        .ok_or(PoseError::NoDofs)?;
    let layout = skeleton.layout();
    let mut updated = q.to_vec();
    for (name, v) in dofs {
        let index = layout
            .index(name)
            .ok_or_else(|| PoseError::UnknownCoordinate(name.clone()))?;
        let (name, value) = (name.clone(), v.clone());
        let x = number_of(v).map_err(|not_finite| {
            if not_finite {
                PoseError::NotFinite { name, value }
            } else {
                PoseError::NotANumber { name, value }
            }
        })?;
        updated[index] = x;
    }
    // Quaternions given component by component are normalized as a whole, then limits applied.
    dofs::enforce_limits(layout, skeleton.bones(), &mut updated);
    q.copy_from_slice(&updated);
    Ok(())
}

/// Parses pose JSON text and applies it to `q` (see [`apply_json`]).
pub fn apply_text(skeleton: &Skeleton, text: &str, q: &mut [f64]) -> Result<(), PoseError> {
    let value: Value = serde_json::from_str(text).map_err(|source| PoseError::Json {
        line: source.line(),
        column: source.column(),
        source,
    })?;
    apply_json(skeleton, &value, q)
}
