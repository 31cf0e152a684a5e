//! The headless command line (the contract is `docs/cli.md`): every subcommand runs on the same
//! `ossa-model` and `ossa-io` code as the editor and prints JSON with `--json`. This crate has no
//! UI dependency, so scripts and graders can use ossa without a window or a GPU.
//!
//! The arguments are read by clap ([`Cli`], one typed struct per subcommand); [`run`] parses and
//! runs, [`parse`] only parses (the `ossa` binary opens the editor for [`Command::Lab`]).

#![forbid(unsafe_code)]

pub mod bind;
pub mod convert;
pub mod error;
pub mod fk;
pub mod ik;
pub mod inspect;
pub mod interp;
pub mod lab;
pub mod mocap;
pub mod options;
pub mod pose;
pub mod retarget;
pub mod rot;
pub mod skin;

use std::io::{BufRead, Write};

use clap::{CommandFactory, Parser, Subcommand};

pub use error::{CliError, InputError, UsageError, UsageKind};
pub use pose::{apply_animated_scale, posed};

/// The file formats (crate `ossa-io`), under the name the subcommands use.
pub(crate) use ossa_io as io;
/// The UI-free kinematics (crate `ossa-model`), under the name the subcommands use.
pub(crate) use ossa_model as model;

/// The usage lines of `ossa` as a whole: the editor, the lab and the headless subcommands.
const USAGE: &str =
    "ossa [FILE | builtin:NAME]            open the editor (on the built-in humanoid without FILE)
       ossa lab [FILE] [--lesson NAME|FILE]  open the editor's rotation lab
       ossa <COMMAND> [OPTIONS]              run headless (no window, no GPU)";

/// Units and conventions, under every help text.
const AFTER_HELP: &str =
    "Angles on the command line are degrees unless --radians; angles in JSON are radians.
Lengths are in the file's own units (glTF: metres). Times are seconds.
The contract of every subcommand, its flags and JSON: docs/cli.md.";

/// `ossa`'s command line.
#[derive(Parser, Debug)]
#[command(
    name = "ossa",
    version,
    about = "ossa: a skeletal rig editor (FK, IK, skinning); its subcommands run headless",
    override_usage = USAGE,
    after_help = AFTER_HELP,
    subcommand_required = true,
    disable_help_subcommand = true
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// Every subcommand of `ossa`.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Bones, generalized coordinates (the editor's sliders), meshes and animations of FILE
    Inspect(inspect::InspectArgs),
    /// Forward kinematics: every bone's world transform at a pose
    Fk(fk::FkArgs),
    /// Every mesh primitive skinned into world space at a pose (LBS or DQS)
    Skin(skin::SkinArgs),
    /// Inverse kinematics: move bones' origins to world-space targets
    Ik(ik::IkArgs),
    /// Convert a rotation between Euler angles, quaternion, axis-angle, rotation vector, matrix
    Rot(rot::RotArgs),
    /// Convert a file between formats by extension (project, glTF, BVH, OBJ)
    Convert(convert::ConvertArgs),
    /// Compute skinning weights from geometry (bone heat or envelopes) and write the bound file
    Bind(bind::BindArgs),
    /// Interpolate between orientations (Euler lerp, matrix lerp, nlerp, slerp, squad)
    Interp(interp::InterpArgs),
    /// Find foot plants in a motion
    Plants(mocap::PlantsArgs),
    /// Remove footskate from a motion (or from every motion file of a folder)
    Cleanup(mocap::CleanupArgs),
    /// Put a motion onto another skeleton, the feet still planted (or every motion of a folder)
    Retarget(retarget::RetargetArgs),
    /// Open the editor with the rotation lab (needs the editor; not headless)
    Lab(lab::LabArgs),
}

impl Command {
    /// Runs the subcommand: output to `out`, batch input (for `rot`) from `input`.
    pub fn run(self, input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
        match self {
            // Subcommands register here, one arm each.
            Command::Inspect(a) => inspect::run(&a, out),
            Command::Fk(a) => fk::run(&a, out),
            Command::Skin(a) => skin::run(&a, out),
            Command::Ik(a) => ik::run(&a, out),
            Command::Rot(a) => rot::run(&a, input, out),
            Command::Convert(a) => convert::run(&a, out),
            Command::Bind(a) => bind::run(&a, out),
            Command::Interp(a) => interp::run(&a, out),
            Command::Plants(a) => mocap::run_plants(&a, out),
            Command::Cleanup(a) => mocap::run_cleanup(&a, out),
            Command::Retarget(a) => retarget::run(&a, out),
            Command::Lab(_) => Err(CliError::NeedsEditor),
        }
    }
}

/// The subcommands of [`Command`], by name; anything else on the command line is a file for
/// the editor.
pub const SUBCOMMANDS: &[&str] = &[
    "inspect", "fk", "skin", "ik", "rot", "convert", "bind", "interp", "plants", "cleanup",
    "retarget", "lab",
];

/// The flags that print help or the version (`ossa --help`, `ossa -V`).
pub const INFO_FLAGS: &[&str] = &["--help", "-h", "--version", "-V"];

/// What the command line asks for.
#[derive(Debug)]
pub enum Parsed {
    /// Run this (boxed: the parsed arguments of the largest subcommand are large).
    Run(Box<Cli>),
    /// Print this text on stdout and exit 0 (`--help`, `--version`).
    Print(String),
}

/// Parses `args` (without the program name).
pub fn parse(args: &[String]) -> Result<Parsed, CliError> {
    let argv = std::iter::once("ossa".to_string()).chain(options::protect_negative_values(args));
    match Cli::try_parse_from(argv) {
        Ok(cli) => Ok(Parsed::Run(Box::new(cli))),
        Err(e) if e.kind().is_help_or_version() => Ok(Parsed::Print(e.render().to_string())),
        Err(error) => Err(CliError::Usage(UsageError {
            error,
            usage: usage_of(args.first().map(String::as_str)),
        })),
    }
}

/// Whether a clap error is help or the version, which go to stdout with exit status 0.
trait HelpOrVersion {
    fn is_help_or_version(&self) -> bool;
}

impl HelpOrVersion for clap::error::ErrorKind {
    fn is_help_or_version(&self) -> bool {
        matches!(
            self,
            clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion
        )
    }
}

/// The usage line of `subcommand` (or of `ossa`), one line.
fn usage_of(subcommand: Option<&str>) -> String {
    let mut cli = Cli::command();
    cli.build();
    let usage = match subcommand.and_then(|name| cli.find_subcommand_mut(name)) {
        Some(sub) => sub.render_usage().to_string(),
        None => cli.render_usage().to_string(),
    };
    let usage = usage.strip_prefix("Usage: ").unwrap_or(&usage);
    let lines: Vec<&str> = usage.lines().map(str::trim).collect();
    format!("{} (see --help)", lines.join(" | "))
}

/// Runs the subcommand `args` names (`args` excludes the program name). Output goes to `out`
/// (help and the version too); batch input (for `rot`) comes from `input`.
pub fn run(args: &[String], input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    match parse(args)? {
        Parsed::Run(cli) => cli.command.run(input, out),
        Parsed::Print(text) => Ok(out.write_all(text.as_bytes())?),
    }
}

/// Loads FILE (or `builtin:NAME`) as a document; failures are input errors (exit status 2).
pub fn load(spec: &str) -> Result<crate::model::document::Document, CliError> {
    load_with(spec, &crate::io::LoadOptions::default())
}

/// [`load`] as the command line's `--bvh-positions` says (see [`options::LoadFlags`]).
pub fn load_with(
    spec: &str,
    options: &crate::io::LoadOptions,
) -> Result<crate::model::document::Document, CliError> {
    let doc = crate::io::load_document_with(spec, options)?;
    for warning in &doc.warnings {
        eprintln!("ossa: warning: {spec}: {warning}");
    }
    Ok(doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_subcommand_list_is_the_command_enum() {
        let names: Vec<String> = Cli::command()
            .get_subcommands()
            .map(|c| c.get_name().to_string())
            .collect();
        assert_eq!(names, SUBCOMMANDS);
        Cli::command().debug_assert();
    }
}
