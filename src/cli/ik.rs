//! `ossa ik FILE --target BONE=X,Y,Z [--target ...] [--pin BONE ...] [--solver dls|ccd|fabrik|two-bone]
//! [--pose START.json] [--tolerance T] [--max-iterations N] [--chain-length N] [--restarts N] [--free-root] [--json]`:
//! moves the origin of each targeted bone to its world-space target and prints the pose.
//!
//! A one-shot solve may restart from other poses when it settles short (default 4 restarts,
//! `--restarts 0` for the plain local solve the editor uses while dragging).

use std::io::{BufRead, Write};

use glam::{Affine3A, Vec3};
use serde_json::{Map, Value, json};

use super::CliError;
use super::args::{Args, parse_number};
use crate::model::document::Document;
use crate::model::ik::{Effector, IkReport, IkSettings, IkSolver, Solver};

const USAGE: &str = "usage: ossa ik FILE --target BONE=X,Y,Z [--target ...] [--pin BONE ...] [--solver dls|ccd|fabrik|two-bone] \
                     [--pose START.json] [--tolerance T] [--max-iterations N] [--chain-length N] [--restarts N] [--free-root] [--json]";

/// Restarts of a one-shot solve that settles short of its targets.
const DEFAULT_RESTARTS: usize = 4;

/// Runs `ossa ik`.
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let mut flags = super::POSE_FLAGS.to_vec();
    flags.extend([
        "--target",
        "--pin",
        "--solver",
        "--tolerance",
        "--max-iterations",
        "--chain-length",
        "--restarts",
    ]);
    let a = Args::parse(args, &flags, &["--json", "--free-root"])?;
    let [file] = a.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    if a.values("--target").next().is_none() {
        return Err(CliError::Usage(format!(
            "ossa ik needs at least one --target; {USAGE}"
        )));
    }
    let settings = settings(&a)?;
    let doc = super::load(file)?;
    let effectors = a
        .values("--target")
        .map(|t| target(&doc, t))
        .collect::<Result<Vec<_>, _>>()?;
    let mut pins = doc.pins.clone();
    for name in a.values("--pin") {
        pins.push(bone(&doc, "--pin", name)?);
    }
    let mut q = super::posed(&doc, &a)?;
    let mut solver = IkSolver::new(&doc.skeleton);
    let report = solver
        .solve(
            &doc.skeleton,
            Affine3A::IDENTITY,
            &mut q,
            &effectors,
            &pins,
            &settings,
        )
        .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let solved = Solved {
        doc: &doc,
        settings: &settings,
        effectors: &effectors,
        pins: &pins,
        report,
        q: &q,
    };
    if a.has("--json") {
        write_json(out, &solved)
    } else {
        write_table(out, &solved)
    }
}

/// A finished solve, as the output writers read it.
struct Solved<'a> {
    doc: &'a Document,
    settings: &'a IkSettings,
    effectors: &'a [Effector],
    pins: &'a [usize],
    report: &'a IkReport,
    q: &'a [f64],
}

/// The JSON document of `ossa ik --json`.
fn write_json(out: &mut dyn Write, s: &Solved) -> Result<(), CliError> {
    let bones = s.doc.skeleton.bones();
    let named = |list: &mut dyn Iterator<Item = (usize, f64)>| -> Value {
        Value::Object(
            list.map(|(b, r)| (bones[b].name.clone(), json!(r)))
                .collect::<Map<_, _>>(),
        )
    };
    let residuals = named(
        &mut s
            .effectors
            .iter()
            .map(|e| e.bone)
            .zip(s.report.residuals.iter().copied()),
    );
    let pin_residuals = named(
        &mut s
            .pins
            .iter()
            .copied()
            .zip(s.report.pin_residuals.iter().copied()),
    );
    let document = json!({
        "reached": s.report.reached,
        "iterations": s.report.iterations,
        "residuals": residuals,
        "pose": crate::io::pose::to_json(s.doc.skeleton.layout(), s.q),
        "solver": s.settings.solver.name(),
        "tolerance": s.report.tolerance,
        "pins": pin_residuals,
        "elapsed_us": s.report.elapsed.as_secs_f64() * 1e6,
    });
    writeln!(out, "{document}")?;
    Ok(())
}

/// The plain-text report of `ossa ik`: verdict, residual table, pose JSON.
fn write_table(out: &mut dyn Write, s: &Solved) -> Result<(), CliError> {
    let bones = s.doc.skeleton.bones();
    let verdict = if s.report.reached {
        "reached"
    } else {
        "not reached"
    };
    writeln!(
        out,
        "{}: {verdict} after {} iterations (tolerance {:.3e}, {:.0} µs)",
        s.settings.solver.name(),
        s.report.iterations,
        s.report.tolerance,
        s.report.elapsed.as_secs_f64() * 1e6
    )?;
    writeln!(out, "{:<24} {:>12}", "effector", "residual")?;
    for (e, r) in s.effectors.iter().zip(&s.report.residuals) {
        writeln!(out, "{:<24} {:>12.3e}", bones[e.bone].name, r)?;
    }
    for (&p, r) in s.pins.iter().zip(&s.report.pin_residuals) {
        writeln!(
            out,
            "{:<24} {:>12.3e}",
            format!("{} (pin)", bones[p].name),
            r
        )?;
    }
    writeln!(
        out,
        "{}",
        crate::io::pose::to_json(s.doc.skeleton.layout(), s.q)
    )?;
    Ok(())
}

/// The solver settings the flags ask for.
fn settings(a: &Args) -> Result<IkSettings, CliError> {
    let mut settings = IkSettings {
        restarts: DEFAULT_RESTARTS,
        ..IkSettings::default()
    };
    if let Some(name) = a.value("--solver") {
        settings.solver = Solver::parse(name).ok_or_else(|| {
            CliError::Usage(format!(
                "--solver: '{name}' is not dls, ccd, fabrik or two-bone"
            ))
        })?;
    }
    if settings.solver != Solver::Dls {
        settings.max_iterations = 500;
    }
    if let Some(t) = a.number("--tolerance")? {
        if t < 0.0 {
            return Err(CliError::Input(format!("--tolerance: {t} is negative")));
        }
        settings.tolerance = Some(t);
    }
    if let Some(n) = a.value("--max-iterations") {
        settings.max_iterations = count("--max-iterations", n)?;
    }
    if let Some(n) = a.value("--chain-length") {
        settings.chain_length = count("--chain-length", n)?;
    }
    if let Some(n) = a.value("--restarts") {
        settings.restarts = count("--restarts", n)?;
    }
    settings.lock_root = !a.has("--free-root");
    Ok(settings)
}

fn count(flag: &str, text: &str) -> Result<usize, CliError> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| CliError::Input(format!("{flag}: '{text}' is not a whole number")))
}

fn bone(doc: &Document, flag: &str, name: &str) -> Result<usize, CliError> {
    doc.skeleton
        .bone_index(name)
        .ok_or_else(|| CliError::Input(format!("{flag}: no bone named '{name}' in {}", doc.name)))
}

/// Parses `BONE=X,Y,Z` into an effector on the bone's origin.
fn target(doc: &Document, text: &str) -> Result<Effector, CliError> {
    let (name, coords) = text
        .split_once('=')
        .ok_or_else(|| CliError::Input(format!("--target: '{text}' is not BONE=X,Y,Z")))?;
    let b = bone(doc, "--target", name)?;
    let values = coords
        .split(',')
        .map(|c| parse_number(&format!("--target {name}"), c))
        .collect::<Result<Vec<_>, _>>()?;
    let [x, y, z] = values[..] else {
        return Err(CliError::Input(format!(
            "--target {name}: expected three numbers X,Y,Z, got {}",
            values.len()
        )));
    };
    Ok(Effector::new(b, Vec3::new(x as f32, y as f32, z as f32)))
}
