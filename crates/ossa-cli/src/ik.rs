//! `ossa ik FILE --target BONE=X,Y,Z [--target ...] [--pin BONE ...] [--pole BONE=X,Y,Z ...]
//! [--solver dls|ccd|fabrik|two-bone] [--pose START.json] [--tolerance T] [--max-iterations N]
//! [--chain-length N] [--restarts N] [--free-root] [--json]`:
//! moves the origin of each targeted bone to its world-space target and prints the pose.
//!
//! `--pole BONE=X,Y,Z` turns the middle joint of BONE's limb (the elbow for a hand, the knee for
//! a foot) towards that world point: the two-bone solver takes it as the effector's pole (and is
//! the default with poles when every target ends a ball + hinge limb); the other solvers solve,
//! swing the limb about its root-to-end line towards the pole, and solve again from there.
//!
//! A one-shot solve may restart from other poses when it settles short (default 4 restarts,
//! `--restarts 0` for the plain local solve the editor uses while dragging).

use std::io::{BufRead, Write};

use glam::{Affine3A, Vec3};
use serde_json::{Map, Value, json};

use super::CliError;
use super::args::{Args, parse_number};
use crate::model::document::Document;
use crate::model::fk;
use crate::model::ik::limb::swivel_to_pole;
use crate::model::ik::{Effector, IkReport, IkSettings, IkSolver, Limb, Solver, limb_of};

const USAGE: &str = "usage: ossa ik FILE --target BONE=X,Y,Z [--target ...] [--pin BONE ...] [--pole BONE=X,Y,Z ...] [--solver dls|ccd|fabrik|two-bone] \
                     [--pose START.json] [--tolerance T] [--max-iterations N] [--chain-length N] [--restarts N] [--free-root] [--json]";

/// Restarts of a one-shot solve that settles short of its targets.
const DEFAULT_RESTARTS: usize = 4;

/// Runs `ossa ik`.
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let mut flags = super::POSE_FLAGS.to_vec();
    flags.extend([
        "--target",
        "--pin",
        "--pole",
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
    let mut settings = settings(&a)?;
    let doc = super::load_with(file, &a.load_options()?)?;
    let mut effectors = a
        .values("--target")
        .map(|t| target(&doc, "--target", t))
        .collect::<Result<Vec<_>, _>>()?;
    let poles = a
        .values("--pole")
        .map(|t| pole(&doc, t))
        .collect::<Result<Vec<_>, _>>()?;
    if !poles.is_empty()
        && a.value("--solver").is_none()
        && effectors.iter().all(|e| ends_hinge_limb(&doc, e.bone))
    {
        settings.solver = Solver::TwoBone;
    }
    if settings.solver == Solver::TwoBone {
        for (limb, at) in &poles {
            for e in effectors
                .iter_mut()
                .filter(|e| limb_of(&doc.skeleton, e.bone) == Some(*limb))
            {
                e.pole = Some(*at);
            }
        }
    }
    let mut pins = doc.pins.clone();
    for name in a.values("--pin") {
        pins.push(bone(&doc, "--pin", name)?);
    }
    let mut q = super::posed(&doc, &a)?;
    let mut solver = IkSolver::new(&doc.skeleton);
    let problem = Problem {
        effectors: &effectors,
        pins: &pins,
        poles: &poles,
    };
    let report = solve(&doc, &mut solver, &mut q, &problem, &settings)
        .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let solved = Solved {
        doc: &doc,
        settings: &settings,
        effectors: &effectors,
        pins: &pins,
        report: &report,
        q: &q,
    };
    if a.has("--json") {
        write_json(out, &solved)
    } else {
        write_table(out, &solved)
    }
}

/// What `ossa ik` asks for: effectors, pinned bones, limb poles.
struct Problem<'a> {
    effectors: &'a [Effector],
    pins: &'a [usize],
    poles: &'a [(Limb, Vec3)],
}

/// Solves `problem` from `q`. With poles and a solver other than two-bone (which takes them as
/// effector poles): solve, swing each limb about its root-to-end line towards its pole, solve
/// again from there (without restarts, so the limb stays on the pole's side).
fn solve(
    doc: &Document,
    solver: &mut IkSolver,
    q: &mut [f64],
    problem: &Problem,
    settings: &IkSettings,
) -> Result<IkReport, crate::model::ik::IkError> {
    let skeleton = &doc.skeleton;
    let (effectors, pins) = (problem.effectors, problem.pins);
    let report = solver.solve(skeleton, Affine3A::IDENTITY, q, effectors, pins, settings)?;
    if settings.solver == Solver::TwoBone || problem.poles.is_empty() {
        return Ok(report.clone());
    }
    let mut world = fk::world_transforms(skeleton, q);
    for (limb, at) in problem.poles {
        swivel_to_pole(
            skeleton,
            Affine3A::IDENTITY,
            q,
            &mut world,
            *limb,
            *at,
            false,
        );
    }
    let again = IkSettings {
        restarts: 0,
        ..*settings
    };
    Ok(solver
        .solve(skeleton, Affine3A::IDENTITY, q, effectors, pins, &again)?
        .clone())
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

/// Largest target coordinate: far beyond any rig, and small enough that squared distances and
/// the `f32` world transforms stay finite.
const MAX_TARGET: f64 = 1e15;

/// Parses `BONE=X,Y,Z` (the value of `flag`) into an effector on the bone's origin.
fn target(doc: &Document, flag: &str, text: &str) -> Result<Effector, CliError> {
    let (name, coords) = text
        .split_once('=')
        .ok_or_else(|| CliError::Input(format!("{flag}: '{text}' is not BONE=X,Y,Z")))?;
    let b = bone(doc, flag, name)?;
    let values = coords
        .split(',')
        .map(|c| parse_number(&format!("{flag} {name}"), c))
        .collect::<Result<Vec<_>, _>>()?;
    let [x, y, z] = values[..] else {
        return Err(CliError::Input(format!(
            "{flag} {name}: expected three numbers X,Y,Z, got {}",
            values.len()
        )));
    };
    if let Some(v) = [x, y, z].into_iter().find(|v| v.abs() > MAX_TARGET) {
        return Err(CliError::Input(format!(
            "{flag} {name}: {v:e} is out of range (world coordinates are at most {MAX_TARGET:e})"
        )));
    }
    Ok(Effector::new(b, Vec3::new(x as f32, y as f32, z as f32)))
}

/// Whether `bone` ends a limb whose middle joint is a hinge (what two-bone IK solves).
fn ends_hinge_limb(doc: &Document, bone: usize) -> bool {
    limb_of(&doc.skeleton, bone).is_some_and(|l| {
        l.end == bone
            && matches!(
                doc.skeleton.bones()[l.middle].joint,
                crate::model::joint::Joint::Hinge { .. }
            )
    })
}

/// Parses `--pole BONE=X,Y,Z` into BONE's limb and the world point its middle joint faces.
fn pole(doc: &Document, text: &str) -> Result<(Limb, Vec3), CliError> {
    let e = target(doc, "--pole", text)?;
    let limb = limb_of(&doc.skeleton, e.bone).ok_or_else(|| {
        CliError::Input(format!(
            "--pole: '{}' is not in a limb (shoulder, elbow, hand or thigh, knee, foot)",
            doc.skeleton.bones()[e.bone].name
        ))
    })?;
    Ok((limb, e.target))
}
