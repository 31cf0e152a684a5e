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
    /// A value that is not a finite number.
    #[error("dofs.{name}: {value} is not a finite number")]
    NotFinite {
        /// The coordinate.
        name: String,
        /// The value given.
        value: Value,
    },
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
        let x = v
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| PoseError::NotFinite {
                name: name.clone(),
                value: v.clone(),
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
