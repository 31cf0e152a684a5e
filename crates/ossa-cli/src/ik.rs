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

use std::io::Write;

use glam::{Affine3A, Vec3};
use serde_json::{Map, Value, json};

use super::CliError;
use crate::error::InputError;
use crate::model::document::Document;
use crate::model::fk;
use crate::model::ik::limb::swivel_to_pole;
use crate::model::ik::{Effector, IkReport, IkSettings, IkSolver, Limb, Solver, limb_of};
use crate::options::{Input, JsonFlag, PoseArgs, count, finite, non_negative};

/// Restarts of a one-shot solve that settles short of its targets.
const DEFAULT_RESTARTS: usize = 4;

/// The IK algorithm of `--solver`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SolverName {
    /// Damped least squares on the Jacobian (the default).
    Dls,
    /// Cyclic coordinate descent.
    Ccd,
    /// Forward and backward reaching.
    Fabrik,
    /// The analytic two-bone solver (shoulder, elbow, hand; thigh, knee, foot).
    #[value(name = "two-bone")]
    TwoBone,
}

impl From<SolverName> for Solver {
    fn from(s: SolverName) -> Solver {
        match s {
            SolverName::Dls => Solver::Dls,
            SolverName::Ccd => Solver::Ccd,
            SolverName::Fabrik => Solver::Fabrik,
            SolverName::TwoBone => Solver::TwoBone,
        }
    }
}

/// `ossa ik FILE --target BONE=X,Y,Z [--target ...] [--pin BONE ...] [--pole BONE=X,Y,Z ...]
/// [--solver dls|ccd|fabrik|two-bone] [--pose START.json] [--tolerance T] [--max-iterations N]
/// [--chain-length N] [--restarts N] [--free-root] [--json]`.
#[derive(clap::Args, Debug)]
pub struct IkArgs {
    /// The file.
    #[command(flatten)]
    pub input: Input,
    /// Move BONE's origin to (X, Y, Z) in world space, in the file's units (repeatable)
    #[arg(long, value_name = "BONE=X,Y,Z", required = true)]
    pub target: Vec<String>,
    /// Keep BONE where it is (repeatable)
    #[arg(long, value_name = "BONE")]
    pub pin: Vec<String>,
    /// Turn the middle joint of BONE's limb (elbow, knee) towards the world point (X, Y, Z), in
    /// the file's units (repeatable)
    #[arg(long, value_name = "BONE=X,Y,Z")]
    pub pole: Vec<String>,
    /// The solver (default dls; two-bone when every target ends a limb with a pole)
    #[arg(long, value_enum)]
    pub solver: Option<SolverName>,
    /// The starting pose (and the pose selection of the file's animations)
    #[command(flatten)]
    pub pose: PoseArgs,
    /// The largest accepted distance from each target, in the file's units (default 1e-4 × the
    /// longest effector chain)
    #[arg(long, value_name = "T", value_parser = non_negative)]
    pub tolerance: Option<f64>,
    /// The most iterations (default 100 for dls, 500 for the others)
    #[arg(long, value_name = "N", value_parser = count)]
    pub max_iterations: Option<usize>,
    /// How many joints above each target take part (default: the whole chain)
    #[arg(long, value_name = "N", value_parser = count)]
    pub chain_length: Option<usize>,
    /// Restarts from other poses when a solve settles short (default 4; 0 for the plain local
    /// solve the editor uses while dragging)
    #[arg(long, value_name = "N", value_parser = count)]
    pub restarts: Option<usize>,
    /// Let the root move and turn (default: the root stays locked)
    #[arg(long)]
    pub free_root: bool,
    /// `--json`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// Runs `ossa ik`.
pub fn run(a: &IkArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let file = &a.input.file;
    let mut settings = settings(a);
    let doc = super::load_with(file, &a.input.load.options())?;
    let in_file = |e: InputError| CliError::input(file, e);
    let mut effectors = a
        .target
        .iter()
        .map(|t| target(&doc, "--target", t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(in_file)?;
    let poles = a
        .pole
        .iter()
        .map(|t| pole(&doc, t))
        .collect::<Result<Vec<_>, _>>()
        .map_err(in_file)?;
    if !poles.is_empty()
        && a.solver.is_none()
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
    for name in &a.pin {
        pins.push(bone(&doc, "--pin", name).map_err(in_file)?);
    }
    let mut q = super::posed(&doc, file, &a.pose)?;
    let mut solver = IkSolver::new(&doc.skeleton);
    let problem = Problem {
        effectors: &effectors,
        pins: &pins,
        poles: &poles,
    };
    let report = solve(&doc, &mut solver, &mut q, &problem, &settings)
        .map_err(|e| in_file(InputError::Ik(e)))?;
    let solved = Solved {
        doc: &doc,
        settings: &settings,
        effectors: &effectors,
        pins: &pins,
        report: &report,
        q: &q,
    };
    if a.json.json {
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
fn settings(a: &IkArgs) -> IkSettings {
    let mut settings = IkSettings {
        restarts: DEFAULT_RESTARTS,
        ..IkSettings::default()
    };
    if let Some(name) = a.solver {
        settings.solver = Solver::from(name);
    }
    if settings.solver != Solver::Dls {
        settings.max_iterations = 500;
    }
    if let Some(t) = a.tolerance {
        settings.tolerance = Some(t);
    }
    if let Some(n) = a.max_iterations {
        settings.max_iterations = n;
    }
    if let Some(n) = a.chain_length {
        settings.chain_length = n;
    }
    if let Some(n) = a.restarts {
        settings.restarts = n;
    }
    settings.lock_root = !a.free_root;
    settings
}

fn bone(doc: &Document, flag: &'static str, name: &str) -> Result<usize, InputError> {
    doc.skeleton
        .bone_index(name)
        .ok_or_else(|| InputError::NoBone {
            flag,
            name: name.to_string(),
        })
}

/// Largest target coordinate: far beyond any rig, and small enough that squared distances and
/// the `f32` world transforms stay finite.
const MAX_TARGET: f64 = 1e15;

/// Parses `BONE=X,Y,Z` (the value of `flag`) into an effector on the bone's origin.
fn target(doc: &Document, flag: &'static str, text: &str) -> Result<Effector, InputError> {
    let (name, coords) = text.split_once('=').ok_or_else(|| InputError::NotATarget {
        flag,
        text: text.to_string(),
    })?;
    let b = bone(doc, flag, name)?;
    let values = coords
        .split(',')
        .map(finite)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|source| InputError::TargetNumber {
            flag,
            bone: name.to_string(),
            source,
        })?;
    let [x, y, z] = values[..] else {
        return Err(InputError::TargetCount {
            flag,
            bone: name.to_string(),
            got: values.len(),
        });
    };
    if let Some(value) = [x, y, z].into_iter().find(|v| v.abs() > MAX_TARGET) {
        return Err(InputError::TargetOutOfRange {
            flag,
            bone: name.to_string(),
            value,
            max: MAX_TARGET,
        });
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
fn pole(doc: &Document, text: &str) -> Result<(Limb, Vec3), InputError> {
    let e = target(doc, "--pole", text)?;
    let limb = limb_of(&doc.skeleton, e.bone).ok_or_else(|| InputError::NotInLimb {
        bone: doc.skeleton.bones()[e.bone].name.clone(),
    })?;
    Ok((limb, e.target))
}
