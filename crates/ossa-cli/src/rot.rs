//! `ossa rot FROM VALUES... --to TO [--json] [--radians]`: converts a rotation between Euler
//! angles (24 orders), quaternion, axis–angle, rotation vector and matrix. Without VALUES it reads
//! one set of values per stdin line and prints one JSON document per line.

use std::io::{BufRead, Write};

use glam::{DMat3, DQuat, DVec3};
use serde::Serialize;

use super::CliError;
use crate::model::rotation::{
    EulerOrder, axis_angle_to_quat, euler_to_quat, orthonormalize_polar, quat_to_axis_angle,
    quat_to_euler, quat_to_rotvec, rotation_defect, rotvec_to_quat,
};
use crate::options::{JsonFlag, NumberError, finite};

/// The largest `‖RᵀR − I‖_F` a `matrix` input may have; smaller errors are repaired by polar
/// decomposition (values typed with 4 decimals are off by ~1e-4).
pub const MATRIX_TOLERANCE: f64 = 1e-3;

/// `ossa rot FROM [VALUES...] --to TO [--json] [--radians]`.
#[derive(clap::Args, Debug)]
pub struct RotArgs {
    /// The representation of VALUES: euler-ORDER (euler-XYZ intrinsic, euler-xyz extrinsic, all
    /// 12 orders each), quat, axis-angle, rotvec or matrix
    #[arg(value_name = "FROM")]
    pub from: Representation,
    /// The values (separated by spaces or commas): euler 3 angles, quat w x y z, axis-angle
    /// x y z angle, rotvec x y z (radians always), matrix 9 numbers row by row; angles in degrees
    /// unless --radians. Without VALUES, one set per stdin line (JSON Lines out)
    #[arg(value_name = "VALUES")]
    pub values: Vec<String>,
    /// The representation to convert to (same names as FROM)
    #[arg(long, value_name = "TO")]
    pub to: Representation,
    /// Angles in and out are radians, not degrees
    #[arg(long)]
    pub radians: bool,
    /// `--json`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// A representation name that is none of `rot`'s.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "unknown representation '{name}' (expected euler-ORDER such as euler-ZYX or euler-zxz, quat, axis-angle, rotvec or matrix)"
)]
pub struct UnknownRepresentation {
    /// The name given.
    pub name: String,
}

/// Why one set of values could not be converted (printed after `rot: `).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RotError {
    /// The representation takes another number of values.
    #[error("{representation} needs {needed} values, got {got}")]
    ValueCount {
        /// The representation's name (`quat`, `euler-XYZ`, …).
        representation: String,
        /// How many values it takes.
        needed: usize,
        /// How many were given.
        got: usize,
    },
    /// A value is not a finite number.
    #[error("{representation} value {index}: {source}")]
    Number {
        /// The representation's name.
        representation: String,
        /// Which value, from 1.
        index: usize,
        /// Why.
        source: NumberError,
    },
    /// A quaternion of length zero (or not finite) cannot be normalized.
    #[error("quat has zero length; cannot normalize")]
    ZeroQuaternion,
    /// An axis–angle with a zero axis and a non-zero angle names no rotation.
    #[error("axis-angle has a zero axis with a non-zero angle")]
    ZeroAxis,
    /// The matrix reflects or is singular.
    #[error(
        "matrix has determinant {determinant:.6} <= 0: a reflection or singular, not a rotation"
    )]
    NotProper {
        /// Its determinant.
        determinant: f64,
    },
    /// The matrix is too far from orthogonal to be a typed rotation.
    #[error(
        "matrix is not a rotation: |R^T R - I|_F = {orthogonality_error:.3e} exceeds the tolerance {MATRIX_TOLERANCE:e} (det {determinant:.6})"
    )]
    NotOrthogonal {
        /// `‖RᵀR − I‖_F`.
        orthogonality_error: f64,
        /// Its determinant.
        determinant: f64,
    },
    /// Polar decomposition failed (a degenerate matrix).
    #[error("matrix cannot be orthonormalized")]
    Degenerate,
}

/// A rotation representation named on the command line (also `interp`'s REP).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Representation {
    /// `euler-ORDER`: three angles.
    Euler(EulerOrder),
    /// `quat`: w x y z.
    Quat,
    /// `axis-angle`: x y z angle.
    AxisAngle,
    /// `rotvec`: x y z, radians.
    Rotvec,
    /// `matrix`: nine numbers, row-major.
    Matrix,
}

impl std::str::FromStr for Representation {
    type Err = UnknownRepresentation;
    fn from_str(name: &str) -> Result<Representation, UnknownRepresentation> {
        let name = name.trim();
        let parsed = match name {
            "quat" => Some(Representation::Quat),
            "axis-angle" => Some(Representation::AxisAngle),
            "rotvec" => Some(Representation::Rotvec),
            "matrix" => Some(Representation::Matrix),
            _ => name
                .strip_prefix("euler-")
                .and_then(EulerOrder::parse)
                .map(Representation::Euler),
        };
        parsed.ok_or_else(|| UnknownRepresentation {
            name: name.to_string(),
        })
    }
}

impl Representation {
    /// The Euler order of an `euler-ORDER` representation.
    pub(super) fn euler_order(self) -> Option<EulerOrder> {
        match self {
            Representation::Euler(order) => Some(order),
            _ => None,
        }
    }

    /// The unit quaternion of one set of values (`tokens` of a value argument), angles in
    /// degrees unless `radians`; the quaternion keeps the sign its values give.
    pub(super) fn to_quat(self, radians: bool, values: &[&str]) -> Result<DQuat, RotError> {
        let numbers = parse_values(self, values)?;
        to_quat(self, Units { radians }, &numbers)
    }

    fn name(self) -> String {
        match self {
            Representation::Euler(order) => format!("euler-{order}"),
            Representation::Quat => "quat".into(),
            Representation::AxisAngle => "axis-angle".into(),
            Representation::Rotvec => "rotvec".into(),
            Representation::Matrix => "matrix".into(),
        }
    }

    fn value_count(self) -> usize {
        match self {
            Representation::Euler(_) | Representation::Rotvec => 3,
            Representation::Quat | Representation::AxisAngle => 4,
            Representation::Matrix => 9,
        }
    }

    /// The unit of angles in this representation, for the human-readable header.
    fn unit(self, radians: bool) -> &'static str {
        match self {
            Representation::Euler(_) | Representation::AxisAngle if !radians => " (deg)",
            Representation::Euler(_) | Representation::AxisAngle | Representation::Rotvec => {
                " (rad)"
            }
            Representation::Quat => " (w x y z)",
            Representation::Matrix => " (rows)",
        }
    }
}

/// Angle units on the command line: degrees unless `--radians`.
#[derive(Copy, Clone, Debug)]
struct Units {
    radians: bool,
}

impl Units {
    fn to_internal(self, angle: f64) -> f64 {
        if self.radians {
            angle
        } else {
            angle.to_radians()
        }
    }
    fn to_external(self, angle: f64) -> f64 {
        if self.radians {
            angle
        } else {
            angle.to_degrees()
        }
    }
}

/// One conversion's output, as printed with `--json`.
#[derive(Debug, Serialize)]
struct Conversion {
    quat: [f64; 4],
    matrix: [[f64; 3]; 3],
    to: Vec<f64>,
    gimbal_lock: bool,
}

/// Runs `ossa rot`.
pub fn run(a: &RotArgs, input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let units = Units { radians: a.radians };
    if a.values.is_empty() {
        return run_batch(a.from, a.to, units, input, out);
    }
    let tokens: Vec<&str> = a.values.iter().flat_map(|v| tokens(v)).collect();
    let conversion = convert(a.from, a.to, units, &tokens)
        .map_err(|source| CliError::Rot { line: None, source })?;
    if a.json.json {
        write_json_line(out, &conversion)
    } else {
        write_table(out, a.to, units, &conversion)
    }
}

/// Splits a value argument or stdin line on whitespace and commas.
pub(super) fn tokens(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
}

fn run_batch(
    from: Representation,
    to: Representation,
    units: Units,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    for (index, line) in input.lines().enumerate() {
        let line = line?;
        let text = line.trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        let values: Vec<&str> = tokens(text).collect();
        let conversion = convert(from, to, units, &values).map_err(|source| CliError::Rot {
            line: Some(index + 1),
            source,
        })?;
        write_json_line(out, &conversion)?;
    }
    Ok(())
}

/// Converts one set of values; the error is a message without the `rot:` prefix.
fn convert(
    from: Representation,
    to: Representation,
    units: Units,
    values: &[&str],
) -> Result<Conversion, RotError> {
    let numbers = parse_values(from, values)?;
    let q = to_quat(from, units, &numbers)?;
    let m = DMat3::from_quat(q);
    let (to_values, gimbal_lock) = from_quat(to, units, q, m);
    let clean = |x: f64| x + 0.0; // turns -0.0 into 0.0
    let rows = [m.row(0), m.row(1), m.row(2)].map(|r| r.to_array().map(clean));
    Ok(Conversion {
        quat: [q.w, q.x, q.y, q.z].map(clean),
        matrix: rows,
        to: to_values.into_iter().map(clean).collect(),
        gimbal_lock,
    })
}

fn parse_values(from: Representation, values: &[&str]) -> Result<Vec<f64>, RotError> {
    let name = from.name();
    if values.len() != from.value_count() {
        return Err(RotError::ValueCount {
            representation: name.to_string(),
            needed: from.value_count(),
            got: values.len(),
        });
    }
    values
        .iter()
        .enumerate()
        .map(|(n, text)| {
            finite(text).map_err(|source| RotError::Number {
                representation: name.clone(),
                index: n + 1,
                source,
            })
        })
        .collect()
}

fn to_quat(from: Representation, units: Units, v: &[f64]) -> Result<DQuat, RotError> {
    match from {
        Representation::Euler(order) => Ok(euler_to_quat(
            order,
            [
                units.to_internal(v[0]),
                units.to_internal(v[1]),
                units.to_internal(v[2]),
            ],
        )),
        Representation::Quat => {
            let q = DQuat::from_xyzw(v[1], v[2], v[3], v[0]);
            let length = q.length();
            if !(length > 0.0 && length.is_finite()) {
                return Err(RotError::ZeroQuaternion);
            }
            Ok(q * (1.0 / length))
        }
        Representation::AxisAngle => {
            let axis = DVec3::new(v[0], v[1], v[2]);
            if axis.length() == 0.0 && v[3] != 0.0 {
                return Err(RotError::ZeroAxis);
            }
            Ok(axis_angle_to_quat(axis, units.to_internal(v[3])))
        }
        Representation::Rotvec => Ok(rotvec_to_quat(DVec3::new(v[0], v[1], v[2]))),
        Representation::Matrix => matrix_to_quat(v),
    }
}

fn matrix_to_quat(row_major: &[f64]) -> Result<DQuat, RotError> {
    let mut cols = [0.0; 9];
    cols.copy_from_slice(row_major);
    let m = DMat3::from_cols_array(&cols).transpose();
    let defect = rotation_defect(m);
    if defect.determinant.is_nan() || defect.determinant <= 0.0 {
        return Err(RotError::NotProper {
            determinant: defect.determinant,
        });
    }
    if defect.orthogonality_error.is_nan() || defect.orthogonality_error > MATRIX_TOLERANCE {
        return Err(RotError::NotOrthogonal {
            orthogonality_error: defect.orthogonality_error,
            determinant: defect.determinant,
        });
    }
    let rotation = orthonormalize_polar(m).ok_or(RotError::Degenerate)?;
    Ok(DQuat::from_mat3(&rotation))
}

/// The TO values and whether they are in gimbal lock.
fn from_quat(to: Representation, units: Units, q: DQuat, m: DMat3) -> (Vec<f64>, bool) {
    match to {
        Representation::Euler(order) => {
            let e = quat_to_euler(order, q);
            (
                e.angles.iter().map(|&a| units.to_external(a)).collect(),
                e.gimbal_lock,
            )
        }
        Representation::Quat => (vec![q.w, q.x, q.y, q.z], false),
        Representation::AxisAngle => {
            let (axis, angle) = quat_to_axis_angle(q);
            (
                vec![axis.x, axis.y, axis.z, units.to_external(angle)],
                false,
            )
        }
        Representation::Rotvec => (quat_to_rotvec(q).to_array().to_vec(), false),
        Representation::Matrix => (m.transpose().to_cols_array().to_vec(), false),
    }
}

fn write_json_line(out: &mut dyn Write, conversion: &Conversion) -> Result<(), CliError> {
    let text = serde_json::to_string(conversion)?;
    writeln!(out, "{text}")?;
    Ok(())
}

fn write_table(
    out: &mut dyn Write,
    to: Representation,
    units: Units,
    c: &Conversion,
) -> Result<(), CliError> {
    let row = |values: &[f64]| {
        values
            .iter()
            .map(|v| format!("{v:>13.8}"))
            .collect::<String>()
    };
    writeln!(out, "{:<20}{}", "quat (w x y z)", row(&c.quat))?;
    for (n, r) in c.matrix.iter().enumerate() {
        writeln!(
            out,
            "{:<20}{}",
            if n == 0 { "matrix (rows)" } else { "" },
            row(r)
        )?;
    }
    let label = format!("{}{}", to.name(), to.unit(units.radians));
    for (n, chunk) in c.to.chunks(4).enumerate() {
        writeln!(
            out,
            "{:<20}{}",
            if n == 0 { label.as_str() } else { "" },
            row(chunk)
        )?;
    }
    if let Representation::Euler(_) = to {
        let lock = if c.gimbal_lock {
            "yes (third angle set to 0)"
        } else {
            "no"
        };
        writeln!(out, "{:<20}{lock}", "gimbal lock")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_strs(args: &[&str], stdin: &str) -> Result<String, CliError> {
        let args: Vec<String> = std::iter::once("rot")
            .chain(args.iter().copied())
            .map(String::from)
            .collect();
        let mut out = Vec::new();
        crate::run(&args, &mut stdin.as_bytes(), &mut out)?;
        Ok(String::from_utf8_lossy(&out).into_owned())
    }

    fn json(args: &[&str]) -> serde_json::Value {
        serde_json::from_str(&run_strs(args, "").unwrap()).unwrap()
    }

    fn numbers(v: &serde_json::Value) -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    }

    #[test]
    fn every_representation_round_trips_through_every_other() {
        let names = [
            "euler-ZYX",
            "euler-xzx",
            "quat",
            "axis-angle",
            "rotvec",
            "matrix",
        ];
        let start = json(&["euler-XYZ", "10", "-40", "75", "--to", "quat", "--json"]);
        let q0 = numbers(&start["quat"]);
        for to in names {
            let there = json(&["euler-XYZ", "10", "-40", "75", "--to", to, "--json"]);
            let values: Vec<String> = numbers(&there["to"])
                .iter()
                .map(|v| format!("{v:e}"))
                .collect();
            let mut args = vec![to];
            args.extend(values.iter().map(String::as_str));
            args.extend(["--to", "quat", "--json"]);
            let back = numbers(&json(&args)["quat"]);
            let dot: f64 = back.iter().zip(&q0).map(|(a, b)| a * b).sum();
            assert!((dot.abs() - 1.0).abs() < 1e-12, "{to}: {back:?} vs {q0:?}");
        }
    }

    #[test]
    fn radians_flag_and_rotvec_units() {
        let deg = json(&[
            "axis-angle",
            "0",
            "0",
            "1",
            "90",
            "--to",
            "rotvec",
            "--json",
        ]);
        let rad = json(&[
            "axis-angle",
            "0",
            "0",
            "1",
            "1.5707963267948966",
            "--to",
            "rotvec",
            "--json",
            "--radians",
        ]);
        assert!((numbers(&deg["to"])[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(deg["to"], rad["to"]);
    }

    #[test]
    fn nearly_orthogonal_matrices_are_repaired_and_bad_ones_refused() {
        let ok = json(&[
            "matrix",
            "1",
            "0",
            "0",
            "0",
            "0.0001",
            "-1",
            "0",
            "1",
            "0",
            "--to",
            "euler-XYZ",
            "--json",
        ]);
        assert!((numbers(&ok["to"])[0] - 90.0).abs() < 1e-2);
        let skew = run_strs(
            &[
                "matrix", "1", "0.5", "0", "0", "1", "0", "0", "0", "1", "--to", "quat",
            ],
            "",
        );
        assert!(
            matches!(skew, Err(CliError::Rot { line: None, source: RotError::NotOrthogonal { orthogonality_error, .. } })
                if (orthogonality_error - 0.75).abs() < 1e-12),
            "{skew:?}"
        );
        let mirror = run_strs(
            &[
                "matrix", "1", "0", "0", "0", "1", "0", "0", "0", "-1", "--to", "quat",
            ],
            "",
        );
        assert!(
            matches!(mirror, Err(CliError::Rot { source: RotError::NotProper { determinant }, .. })
                if determinant == -1.0),
            "{mirror:?}"
        );
    }

    #[test]
    fn errors_name_what_is_wrong() {
        let count = run_strs(&["euler-ZYX", "10", "20", "--to", "quat"], "");
        assert!(
            matches!(
                count,
                Err(CliError::Rot {
                    line: None,
                    source: RotError::ValueCount {
                        needed: 3,
                        got: 2,
                        ..
                    }
                })
            ),
            "{count:?}"
        );
        assert_eq!(
            count.unwrap_err().to_string(),
            "rot: euler-ZYX needs 3 values, got 2"
        );
        let nan = run_strs(&["euler-ZYX", "1", "NaN", "3", "--to", "quat"], "");
        assert!(
            matches!(
                nan,
                Err(CliError::Rot {
                    source: RotError::Number {
                        index: 2,
                        source: NumberError::NotFinite { .. },
                        ..
                    },
                    ..
                })
            ),
            "{nan:?}"
        );
        assert!(matches!(
            run_strs(&["quat", "0", "0", "0", "0", "--to", "matrix"], ""),
            Err(CliError::Rot {
                source: RotError::ZeroQuaternion,
                ..
            })
        ));
        let usage = |args: &[&str], kind: clap::error::ErrorKind| {
            let result = run_strs(args, "");
            assert!(
                matches!(&result, Err(CliError::Usage(u)) if u.error.kind() == kind),
                "{args:?}: {result:?}"
            );
        };
        use clap::error::ErrorKind;
        usage(
            &["euler-ZZX", "1", "2", "3", "--to", "quat"],
            ErrorKind::ValueValidation,
        );
        usage(
            &["quat", "1", "0", "0", "0"],
            ErrorKind::MissingRequiredArgument,
        );
        usage(
            &["quat", "1", "0", "0", "0", "--to", "rotvec", "--bogus"],
            ErrorKind::UnknownArgument,
        );
        usage(&[], ErrorKind::MissingRequiredArgument);
        let line = run_strs(&["rotvec", "--to", "quat"], "0 0 1\n\n1 2\n");
        assert!(
            matches!(
                line,
                Err(CliError::Rot {
                    line: Some(3),
                    source: RotError::ValueCount { got: 2, .. }
                })
            ),
            "{line:?}"
        );
    }

    #[test]
    fn negative_values_are_values() {
        let minus = json(&[
            "euler-ZYX",
            "-10",
            "-.5",
            "-1e-1",
            "--to",
            "euler-ZYX",
            "--json",
        ]);
        let glued = json(&["euler-ZYX", "-10,-0.5,-0.1", "--to", "euler-ZYX", "--json"]);
        let angles = numbers(&minus["to"]);
        assert!(
            (angles[0] + 10.0).abs() < 1e-9 && (angles[1] + 0.5).abs() < 1e-9,
            "{angles:?}"
        );
        assert!((angles[2] + 0.1).abs() < 1e-9, "{angles:?}");
        assert_eq!(minus, glued);
    }

    #[test]
    fn batch_mode_prints_one_document_per_line() {
        let text = run_strs(
            &["euler-zyx", "--to", "quat"],
            "0 0 0\n# comment\n90,0,0\n\n",
        )
        .unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 2);
        let second: serde_json::Value = serde_json::from_str(lines[1]).unwrap();
        let q = numbers(&second["quat"]);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!(
            (q[0] - h).abs() < 1e-15 && (q[3] - h).abs() < 1e-15,
            "{q:?}"
        );
    }

    #[test]
    fn human_readable_table() {
        let text = run_strs(&["euler-ZYX", "10", "90", "30", "--to", "euler-ZYX"], "").unwrap();
        assert!(text.contains("euler-ZYX (deg)"), "{text}");
        assert!(text.contains("gimbal lock         yes"), "{text}");
        assert!(text.contains("  -20.00000000"), "{text}");
    }
}
