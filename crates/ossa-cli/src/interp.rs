//! `ossa interp REP --from V,V,V --to V,V,V [--via V,V,V ...] [--method M] [--order XYZ]
//! [--steps N] [--long-way] [--radians] [--json]`: samples an interpolation between key
//! orientations (Euler lerp, matrix lerp, nlerp, slerp, squad) with what the rotation lab plots:
//! the produced matrix, its determinant and orthogonality error, the angle from the start and the
//! angular speed.

use std::io::Write;

use glam::{DMat3, DQuat};
use serde::Serialize;

use super::CliError;
use super::rot::{Representation, tokens};
use crate::error::{InterpInputError, Key};
use crate::model::rotation::{
    EulerOrder, InterpMethod, InterpSample, InterpolationJob, ParseInterpMethodError,
};
use crate::options::{JsonFlag, NumberError, count};

/// The most steps `--steps` accepts (each is one sample in memory and one line of output).
pub const MAX_STEPS: usize = 100_000;

/// `ossa interp REP --from V,V,V --to V,V,V [--via V,V,V ...] [--method M] [--order XYZ]
/// [--steps N] [--long-way] [--radians] [--json]`.
#[derive(clap::Args, Debug)]
pub struct InterpArgs {
    /// The representation of the keys: euler-ORDER, quat, axis-angle, rotvec or matrix
    #[arg(value_name = "REP")]
    pub rep: Representation,
    /// The first key: REP's values, comma-separated (angles in degrees unless --radians)
    #[arg(long, value_name = "V,V,V")]
    pub from: String,
    /// The last key, as --from
    #[arg(long, value_name = "V,V,V")]
    pub to: String,
    /// A key between, as --from (repeatable, in order; squad goes through them)
    #[arg(long, value_name = "V,V,V")]
    pub via: Vec<String>,
    /// The method: euler (lerp of the angles), euler-ORDER, matrix (element-wise lerp), nlerp,
    /// slerp, slerp-power or squad
    #[arg(long, value_name = "M", default_value = "slerp")]
    pub method: MethodArg,
    /// The Euler order of --method euler (default REP's order, else XYZ)
    #[arg(long, value_name = "XYZ")]
    pub order: Option<EulerOrder>,
    /// N+1 samples at t = k/N, N from 1 to 100000
    #[arg(long, value_name = "N", default_value = "10", value_parser = steps)]
    pub steps: usize,
    /// Turn off the hemisphere fix (q vs -q): take the long way round
    #[arg(long)]
    pub long_way: bool,
    /// Key angles in radians, not degrees (the table's too)
    #[arg(long)]
    pub radians: bool,
    /// `--json` (angles in radians, angular speed in radians per unit t).
    #[command(flatten)]
    pub json: JsonFlag,
}

/// `--method`: the method, and whether it was plain `euler` (which takes `--order`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct MethodArg {
    /// The method as named.
    pub method: InterpMethod,
    /// Plain `euler`, whose order is `--order`'s or REP's.
    pub plain_euler: bool,
}

impl std::str::FromStr for MethodArg {
    type Err = ParseInterpMethodError;
    fn from_str(text: &str) -> Result<MethodArg, ParseInterpMethodError> {
        let text = text.trim();
        Ok(MethodArg {
            method: text.parse()?,
            plain_euler: text == "euler",
        })
    }
}

/// `--steps N`: a whole number from 1 to [`MAX_STEPS`].
fn steps(text: &str) -> Result<usize, NumberError> {
    let n = count(text)?;
    if !(1..=MAX_STEPS).contains(&n) {
        return Err(NumberError::OutOfRange {
            value: n as f64,
            min: 1.0,
            max: MAX_STEPS as f64,
        });
    }
    Ok(n)
}

/// One sample as printed with `--json`.
#[derive(Debug, Serialize)]
struct SampleJson {
    t: f64,
    quat: [f64; 4],
    matrix: [[f64; 3]; 3],
    det: f64,
    orthogonality_error: f64,
    angle_from_start: f64,
    angular_speed: f64,
}

/// The whole `--json` document.
#[derive(Debug, Serialize)]
struct InterpJson {
    method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    order: Option<String>,
    shortest_arc: bool,
    samples: Vec<SampleJson>,
}

/// Runs `ossa interp`.
pub fn run(a: &InterpArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let method = match a.method.method {
        // `euler-ORDER` names its own order; plain `euler` takes --order or REP's.
        InterpMethod::Euler(_) if a.method.plain_euler => {
            InterpMethod::Euler(a.order.or(a.rep.euler_order()).unwrap_or(EulerOrder::XYZ))
        }
        other => other,
    };
    let job = InterpolationJob {
        keys: keys(a)?,
        method,
        shortest_arc: !a.long_way,
    };
    job.validate().map_err(|source| InterpInputError::Method {
        method: method.name(),
        source,
        needs_more_keys: job.keys.len() < method.min_keys(),
    })?;
    let mut samples = Vec::new();
    job.run(a.steps, &mut samples);
    if a.json.json {
        write_json(out, &job, &samples)
    } else {
        write_table(out, &job, &samples, a.radians)
    }
}

/// The keys `--from`, every `--via` in order, `--to`, each parsed as REP.
fn keys(a: &InterpArgs) -> Result<Vec<DQuat>, InterpInputError> {
    let named = std::iter::once((Key::From, &a.from))
        .chain(a.via.iter().enumerate().map(|(n, v)| (Key::Via(n + 1), v)))
        .chain(std::iter::once((Key::To, &a.to)));
    named
        .map(|(key, text)| {
            let values: Vec<&str> = tokens(text).collect();
            a.rep
                .to_quat(a.radians, &values)
                .map_err(|source| InterpInputError::Key { key, source })
        })
        .collect()
}

/// `-0.0` printed as `0.0`.
fn clean(x: f64) -> f64 {
    x + 0.0
}

fn quat_array(q: DQuat) -> [f64; 4] {
    [q.w, q.x, q.y, q.z].map(clean)
}

/// The matrix as three rows, as `ossa rot` prints it.
fn rows(m: DMat3) -> [[f64; 3]; 3] {
    [m.row(0), m.row(1), m.row(2)].map(|r| r.to_array().map(clean))
}

fn write_json(
    out: &mut dyn Write,
    job: &InterpolationJob,
    samples: &[InterpSample],
) -> Result<(), CliError> {
    let doc = InterpJson {
        method: job.method.name(),
        order: match job.method {
            InterpMethod::Euler(order) => Some(order.name()),
            _ => None,
        },
        shortest_arc: job.shortest_arc,
        samples: samples
            .iter()
            .map(|s| SampleJson {
                t: s.t,
                quat: quat_array(s.quat),
                matrix: rows(s.matrix),
                det: clean(s.det),
                orthogonality_error: s.orthogonality_error,
                angle_from_start: s.angle_from_start,
                angular_speed: s.angular_speed,
            })
            .collect(),
    };
    let text = serde_json::to_string(&doc)?;
    writeln!(out, "{text}")?;
    Ok(())
}

fn write_table(
    out: &mut dyn Write,
    job: &InterpolationJob,
    samples: &[InterpSample],
    radians: bool,
) -> Result<(), CliError> {
    let (unit, scale) = if radians {
        ("rad", 1.0)
    } else {
        ("deg", 180.0 / std::f64::consts::PI)
    };
    writeln!(
        out,
        "method {}{}",
        job.method,
        if job.shortest_arc { "" } else { " (long way)" }
    )?;
    writeln!(
        out,
        "{:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>10} {:>12} {:>12}",
        "t",
        "w",
        "x",
        "y",
        "z",
        "det",
        "|RtR-I|",
        format!("angle ({unit})"),
        format!("speed ({unit}/t)"),
    )?;
    for s in samples {
        let q = quat_array(s.quat);
        writeln!(
            out,
            "{:>8.4} {:>10.6} {:>10.6} {:>10.6} {:>10.6} {:>10.6} {:>10.3e} {:>12.6} {:>12.6}",
            s.t,
            q[0],
            q[1],
            q[2],
            q[3],
            clean(s.det),
            s.orthogonality_error,
            s.angle_from_start * scale,
            s.angular_speed * scale,
        )?;
    }
    Ok(())
}
