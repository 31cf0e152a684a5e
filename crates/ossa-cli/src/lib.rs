//! The headless command line (the contract is `docs/cli.md`): every subcommand runs on the same
//! `ossa-model` and `ossa-io` code as the editor and prints JSON with `--json`. This crate has no
//! UI dependency, so scripts and graders can use ossa without a window or a GPU.

#![forbid(unsafe_code)]

pub mod args;
pub mod convert;
pub mod fk;
pub mod ik;
pub mod inspect;
pub mod interp;
pub mod mocap;
pub mod rot;
pub mod skin;

use std::io::{BufRead, Write};

/// The file formats (crate `ossa-io`), under the name the subcommands use.
pub(crate) use ossa_io as io;
/// The UI-free kinematics (crate `ossa-model`), under the name the subcommands use.
pub(crate) use ossa_model as model;

/// A command-line failure: usage and input errors exit with status 2, everything else with 1.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The arguments are malformed (unknown flag, missing value).
    #[error("{0}")]
    Usage(String),
    /// The input (a file, a value) is bad; the message names the file and the place.
    #[error("{0}")]
    Input(String),
    /// Anything else (an I/O failure writing output).
    #[error("{0}")]
    Other(String),
}

impl CliError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) | CliError::Input(_) => 2,
            CliError::Other(_) => 1,
        }
    }
}

impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Other(format!("i/o error: {e}"))
    }
}

/// Runs the subcommand named by `args[0]` (`args` excludes the program name).
/// Output goes to `out`; batch input (for `rot`) comes from `input`.
pub fn run(args: &[String], input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let Some((command, rest)) = args.split_first() else {
        return Err(CliError::Usage(
            "usage: ossa <inspect|fk|skin|ik|rot|convert|interp|plants|cleanup> ...".into(),
        ));
    };
    match command.as_str() {
        // Subcommands register here, one arm each.
        "inspect" => inspect::run(rest, input, out),
        "fk" => fk::run(rest, input, out),
        "skin" => skin::run(rest, input, out),
        "rot" => rot::run(rest, input, out),
        "ik" => ik::run(rest, input, out),
        "convert" => convert::run(rest, input, out),
        "interp" => interp::run(rest, input, out),
        "plants" => mocap::run_plants(rest, input, out),
        "cleanup" => mocap::run_cleanup(rest, input, out),
        _ => Err(CliError::Usage(format!("unknown subcommand '{command}'"))),
    }
}

/// The subcommands this CLI knows; anything else on the command line is a file for the editor.
pub const SUBCOMMANDS: &[&str] = &[
    "inspect", "fk", "skin", "ik", "rot", "convert", "interp", "plants", "cleanup",
];

/// Flags that choose the pose a subcommand evaluates (`--pose`, `--anim`, `--time`, `--frame`).
pub const POSE_FLAGS: [&str; 4] = ["--pose", "--anim", "--time", "--frame"];

/// Loads FILE (or `builtin:NAME`) as a document; failures are input errors (exit status 2).
pub fn load(spec: &str) -> Result<crate::model::document::Document, CliError> {
    load_with(spec, &crate::io::LoadOptions::default())
}

/// [`load`] as the command line's `--bvh-positions` says (see [`args::Args::load_options`]).
pub fn load_with(
    spec: &str,
    options: &crate::io::LoadOptions,
) -> Result<crate::model::document::Document, CliError> {
    let doc =
        crate::io::load_document_with(spec, options).map_err(|e| CliError::Input(e.to_string()))?;
    for warning in &doc.warnings {
        eprintln!("ossa: warning: {spec}: {warning}");
    }
    Ok(doc)
}

/// Sets the bone scales the imported animation `--anim` drives at `--time` into `doc`'s
/// skeleton (scale is not a coordinate of q, so [`posed`] cannot carry it).
pub fn apply_animated_scale(
    doc: &mut crate::model::document::Document,
    a: &args::Args,
) -> Result<(), CliError> {
    let Some(spec) = a.value("--anim") else {
        return Ok(());
    };
    let Some(i) = crate::model::animation::imported::find_animation(&doc.animations, spec) else {
        return Ok(());
    };
    let time = a.number("--time")?.unwrap_or(0.0);
    if let Some(scales) = doc.animations[i].sample_scales(&doc.skeleton, time) {
        doc.skeleton = doc
            .skeleton
            .with_scales(&scales)
            .map_err(|e| CliError::Input(format!("--anim {spec} at {time} s: {e}")))?;
    }
    Ok(())
}

/// The pose q that `--pose` (and, where the file has animations, `--anim/--time/--frame`) select.
pub fn posed(doc: &crate::model::document::Document, a: &args::Args) -> Result<Vec<f64>, CliError> {
    let mut q = doc.pose.clone();
    let own_clip = a.value("--anim").and_then(|spec| {
        let imported = crate::model::animation::imported::find_animation(&doc.animations, spec);
        doc.clip
            .as_ref()
            .filter(|c| imported.is_none() && (c.name == spec || spec.trim() == "0"))
    });
    if let Some(clip) = own_clip {
        let time = a.number("--time")?.unwrap_or(0.0);
        clip.sample_into(time, &mut q);
    } else if let Some(spec) = a.value("--anim") {
        let found = crate::model::animation::imported::find_animation(&doc.animations, spec)
            .ok_or_else(|| {
                let names: Vec<&str> = doc.animations.iter().map(|x| x.name.as_str()).collect();
                CliError::Input(match names.is_empty() {
                    true => "this file has no animations".to_string(),
                    false => format!(
                        "--anim: no animation '{spec}' (the file has: {})",
                        names.join(", ")
                    ),
                })
            })?;
        let time = a.number("--time")?.unwrap_or(0.0);
        doc.animations[found].sample_into(&doc.skeleton, time, &mut q);
    }
    if let Some(text) = a.value("--frame") {
        let Some(clip) = &doc.clip else {
            return Err(CliError::Input(
                "this file has no frames (--frame is for BVH files)".into(),
            ));
        };
        let frames = (clip.duration * clip.frame_rate).round() as i64 + 1;
        let frame = text
            .trim()
            .parse::<i64>()
            .ok()
            .filter(|k| (0..frames).contains(k));
        let frame = frame.ok_or_else(|| {
            CliError::Input(format!(
                "--frame: '{text}' is not a frame index from 0 to {}",
                frames - 1
            ))
        })?;
        clip.sample_into(clip.time_of_frame(frame), &mut q);
    }
    if let Some(path) = a.value("--pose") {
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::Input(format!("{path}: cannot read: {e}")))?;
        crate::io::pose::apply_text(&doc.skeleton, &text, &mut q)
            .map_err(|m| CliError::Input(format!("{path}: {m}")))?;
    }
    refuse_not_finite(doc, &q)?;
    Ok(q)
}

/// An input error naming the coordinate whose value makes the pose's FK not finite (so that no
/// output holds `null` where a number belongs).
fn refuse_not_finite(doc: &crate::model::document::Document, q: &[f64]) -> Result<(), CliError> {
    let Some(found) = crate::model::fk::first_not_finite(&doc.skeleton, q) else {
        return Ok(());
    };
    let bone = &doc.skeleton.bones()[found.bone].name;
    Err(CliError::Input(match found.dof {
        Some(d) => format!(
            "{} = {:e} is out of range: bone '{bone}' would be placed at a non-finite position",
            doc.skeleton.layout().dofs()[d].name,
            q[d]
        ),
        None => format!("bone '{bone}' is placed at a non-finite position (out of range)"),
    }))
}
