//! `ossa interp REP --from V,V,V --to V,V,V [--via V,V,V ...] [--method M] [--order XYZ]
//! [--steps N] [--long-way] [--radians] [--json]`: samples an interpolation between key
//! orientations (Euler lerp, matrix lerp, nlerp, slerp, squad) with what the rotation lab plots:
//! the produced matrix, its determinant and orthogonality error, the angle from the start and the
//! angular speed.

use std::io::{BufRead, Write};

use glam::{DMat3, DQuat};
use serde::Serialize;

use super::CliError;
use super::args::Args;
use super::rot::{Representation, tokens};
use crate::model::rotation::{EulerOrder, InterpMethod, InterpSample, InterpolationJob};

/// The most steps `--steps` accepts (each is one sample in memory and one line of output).
pub const MAX_STEPS: usize = 100_000;

/// `--steps` when not given.
const DEFAULT_STEPS: usize = 10;

const USAGE: &str = "usage: ossa interp REP --from V,V,V --to V,V,V [--via V,V,V ...] \
                     [--method euler|matrix|nlerp|slerp|squad] [--order XYZ] [--steps N] \
                     [--long-way] [--radians] [--json] \
                     (REP: euler-ORDER, quat, axis-angle, rotvec, matrix)";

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

/// Runs `ossa interp` with `args` (after the subcommand name).
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let parsed = Args::parse(
        args,
        &["--from", "--to", "--via", "--method", "--order", "--steps"],
        &["--long-way", "--radians", "--json"],
    )?;
    let rep = match parsed.positional.as_slice() {
        [rep] => Representation::parse_for("interp", rep)?,
        [] => return Err(CliError::Usage(format!("interp: missing REP; {USAGE}"))),
        [_, extra, ..] => {
            return Err(CliError::Usage(format!(
                "interp: unexpected argument '{extra}' (key values go after --from, --via, --to); {USAGE}"
            )));
        }
    };
    let radians = parsed.has("--radians");
    let method = method(&parsed, rep)?;
    let steps = steps(&parsed)?;
    let keys = keys(&parsed, rep, radians)?;
    let job = InterpolationJob {
        keys,
        method,
        shortest_arc: !parsed.has("--long-way"),
    };
    job.validate().map_err(|e| {
        let hint = if job.keys.len() < method.min_keys() {
            " (give more keys with --via)"
        } else {
            ""
        };
        CliError::Input(format!("interp: --method {}: {e}{hint}", method.name()))
    })?;
    let mut samples = Vec::new();
    job.run(steps, &mut samples);
    if parsed.has("--json") {
        write_json(out, &job, &samples)
    } else {
        write_table(out, &job, &samples, radians)
    }
}

/// The method of `--method` (default slerp); Euler lerp takes `--order`, else REP's order, else
/// XYZ.
fn method(parsed: &Args, rep: Representation) -> Result<InterpMethod, CliError> {
    let name = parsed.value("--method").unwrap_or("slerp");
    let method: InterpMethod = name
        .parse()
        .map_err(|e| CliError::Input(format!("interp: --method: {e}")))?;
    let order = match parsed.value("--order") {
        Some(text) => Some(
            text.parse::<EulerOrder>()
                .map_err(|e| CliError::Input(format!("interp: --order: {e}")))?,
        ),
        None => None,
    };
    Ok(match method {
        // `euler-ORDER` names its own order; plain `euler` takes --order or REP's.
        InterpMethod::Euler(_) if name == "euler" => {
            InterpMethod::Euler(order.or(rep.euler_order()).unwrap_or(EulerOrder::XYZ))
        }
        other => other,
    })
}

/// `--steps N`: a whole number from 1 to [`MAX_STEPS`] (default 10).
fn steps(parsed: &Args) -> Result<usize, CliError> {
    let Some(text) = parsed.value("--steps") else {
        return Ok(DEFAULT_STEPS);
    };
    text.trim()
        .parse::<usize>()
        .ok()
        .filter(|n| (1..=MAX_STEPS).contains(n))
        .ok_or_else(|| {
            CliError::Input(format!(
                "interp: --steps: '{text}' is not a whole number from 1 to {MAX_STEPS}"
            ))
        })
}

/// The keys `--from`, every `--via` in order, `--to`, each parsed as REP.
fn keys(parsed: &Args, rep: Representation, radians: bool) -> Result<Vec<DQuat>, CliError> {
    let from = parsed
        .value("--from")
        .ok_or_else(|| CliError::Usage(format!("interp: missing --from V,V,V; {USAGE}")))?;
    let to = parsed
        .value("--to")
        .ok_or_else(|| CliError::Usage(format!("interp: missing --to V,V,V; {USAGE}")))?;
    let named = std::iter::once(("--from", from))
        .chain(parsed.values("--via").map(|v| ("--via", v)))
        .chain(std::iter::once(("--to", to)));
    named
        .enumerate()
        .map(|(n, (flag, text))| {
            let values: Vec<&str> = tokens(text).collect();
            rep.to_quat(radians, &values).map_err(|e| {
                let which = if flag == "--via" {
                    format!("--via (key {n})")
                } else {
                    flag.to_string()
                };
                CliError::Input(format!("interp: {which}: {e}"))
            })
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
    let text = serde_json::to_string(&doc).map_err(|e| CliError::Other(format!("interp: {e}")))?;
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
