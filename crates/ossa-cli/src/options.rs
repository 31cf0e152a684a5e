//! The command-line pieces several subcommands share (each a `#[command(flatten)]` struct): the
//! file and how it is read, the pose selection, `--json`; and the number parsers every numeric
//! flag uses (finite numbers only, so no NaN or infinity reaches the model).

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::model::document::PositionChannels;

/// How BVH position channels are read (`--bvh-positions`).
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum BvhPositions {
    /// The channels are added to the joints' OFFSETs.
    Add,
    /// The channels replace the joints' OFFSETs.
    Replace,
}

impl From<BvhPositions> for PositionChannels {
    fn from(p: BvhPositions) -> PositionChannels {
        match p {
            BvhPositions::Add => PositionChannels::Add,
            BvhPositions::Replace => PositionChannels::Replace,
        }
    }
}

/// How files are read: every subcommand that reads a file takes these.
#[derive(Args, Debug, Clone, Default)]
pub struct LoadFlags {
    /// BVH position channels at frame 0: added to the joints' OFFSETs or replacing them
    /// (default: replace when they lie nearer the offsets than zero, else add)
    #[arg(long, value_enum, ignore_case = true, value_name = "HOW")]
    pub bvh_positions: Option<BvhPositions>,
}

impl LoadFlags {
    /// The options `ossa-io` reads files with.
    #[must_use]
    pub fn options(&self) -> crate::io::LoadOptions {
        crate::io::LoadOptions {
            bvh_positions: self.bvh_positions.map(PositionChannels::from),
        }
    }
}

/// The one file a subcommand reads, and how.
#[derive(Args, Debug, Clone)]
pub struct Input {
    /// The file to read: a project file, .gltf/.glb, .bvh, .fbx, .obj, or builtin:NAME
    /// (builtin:humanoid, builtin:arm, builtin:gimbal, ...)
    #[arg(value_name = "FILE")]
    pub file: String,
    /// How the file is read.
    #[command(flatten)]
    pub load: LoadFlags,
}

/// The pose a subcommand evaluates: rest pose, a time of an animation, a BVH frame, a pose file.
#[derive(Args, Debug, Clone, Default)]
pub struct PoseArgs {
    /// The animation to sample, by name or index (default: none, the rest/bind pose)
    #[arg(long, value_name = "A")]
    pub anim: Option<String>,
    /// The time in the animation, in seconds (default 0)
    #[arg(long, value_name = "SECONDS", value_parser = finite)]
    pub time: Option<f64>,
    /// A frame index of the file's own clip (BVH), from 0
    #[arg(long, value_name = "K", value_parser = integer)]
    pub frame: Option<i64>,
    /// A pose file, JSON {"dofs": {"NAME": value, ...}} (angles in radians, lengths in the file's
    /// units); coordinates it does not name keep their value
    #[arg(long, value_name = "POSE.json")]
    pub pose: Option<PathBuf>,
}

/// `--json`: print one JSON document instead of a table.
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct JsonFlag {
    /// Print exactly one JSON document on stdout (default: a short human-readable table)
    #[arg(long)]
    pub json: bool,
}

/// Why a number on the command line was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumberError {
    /// The text is not a number at all.
    #[error("'{text}' is not a number")]
    NotANumber {
        /// The text given.
        text: String,
    },
    /// NaN or an infinity.
    #[error("'{text}' is not a finite number")]
    NotFinite {
        /// The text given.
        text: String,
    },
    /// Not a whole number (of the range the flag takes).
    #[error("'{text}' is not a whole number")]
    NotWhole {
        /// The text given.
        text: String,
    },
    /// A number outside the range the flag takes.
    #[error("{value} is not from {min} to {max}")]
    OutOfRange {
        /// The value given.
        value: f64,
        /// The smallest accepted.
        min: f64,
        /// The largest accepted.
        max: f64,
    },
}

/// Parses a finite number (surrounding spaces allowed).
pub fn finite(text: &str) -> Result<f64, NumberError> {
    let text = text.trim();
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(NumberError::NotFinite { text: text.into() }),
        Err(_) => Err(NumberError::NotANumber { text: text.into() }),
    }
}

/// Parses a finite number that is not negative.
pub fn non_negative(text: &str) -> Result<f64, NumberError> {
    let v = finite(text)?;
    if v < 0.0 {
        return Err(NumberError::OutOfRange {
            value: v,
            min: 0.0,
            max: f64::INFINITY,
        });
    }
    Ok(v)
}

/// Parses a whole number (negative ones too: a range check follows where it matters).
pub fn integer(text: &str) -> Result<i64, NumberError> {
    let text = text.trim();
    text.parse::<i64>()
        .map_err(|_| NumberError::NotWhole { text: text.into() })
}

/// Parses a count: a whole number from 0.
pub fn count(text: &str) -> Result<usize, NumberError> {
    let text = text.trim();
    text.parse::<usize>()
        .map_err(|_| NumberError::NotWhole { text: text.into() })
}

/// Whether `arg` is a value that starts with `-` (a negative number, `-10,20,30`, `-.5`,
/// `-1e-3`): a `-` followed by a digit or `.`. No flag of `ossa` looks like this.
fn is_negative_value(arg: &str) -> bool {
    let mut chars = arg.chars();
    chars.next() == Some('-')
        && chars.next().is_some_and(|c| c.is_ascii_digit() || c == '.')
        && arg[1..]
            .chars()
            .all(|c| c.is_ascii_digit() || ".,eE+- ".contains(c))
}

/// The arguments as clap is to read them: a negative number (`-10`, `-10,20,30`, `-.5`) is a
/// value, never a flag, wherever it stands (`ossa rot euler-ZYX -10 20 30`, `--from -10,20,30`).
/// clap would read some of these as short flags; a leading space makes them plain values, and
/// every parser of numbers trims it.
pub(crate) fn protect_negative_values(args: &[String]) -> Vec<String> {
    args.iter()
        .map(|a| {
            if is_negative_value(a) {
                format!(" {a}")
            } else {
                a.clone()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_must_be_finite() {
        assert!(matches!(finite("NaN"), Err(NumberError::NotFinite { .. })));
        assert!(matches!(finite("-inf"), Err(NumberError::NotFinite { .. })));
        assert!(matches!(finite("ten"), Err(NumberError::NotANumber { text }) if text == "ten"));
        assert_eq!(finite(" 2.5 "), Ok(2.5));
        assert_eq!(finite(" -1e-3"), Ok(-1e-3));
        assert!(matches!(
            non_negative("-1"),
            Err(NumberError::OutOfRange { value, .. }) if value == -1.0
        ));
        assert_eq!(integer(" -3"), Ok(-3));
        assert!(matches!(count("-3"), Err(NumberError::NotWhole { .. })));
        assert!(matches!(count("2.5"), Err(NumberError::NotWhole { .. })));
    }

    #[test]
    fn negative_numbers_are_values_and_flags_stay_flags() {
        let args: Vec<String> = ["-10", "-10,20,30", "-.5", "-1e-3", "--json", "-h", "-1.glb"]
            .map(String::from)
            .to_vec();
        let protected = protect_negative_values(&args);
        assert_eq!(
            protected,
            [
                " -10",
                " -10,20,30",
                " -.5",
                " -1e-3",
                "--json",
                "-h",
                "-1.glb"
            ]
        );
    }
}
