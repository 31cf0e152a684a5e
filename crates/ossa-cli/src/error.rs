//! The command line's errors: one enum at the boundary, with typed sources, so tests match the
//! variant and the messages stay one line naming the file and the place.

/// What kind of usage error clap found (`UnknownArgument`, `ValueValidation`, ...).
pub use clap::error::ErrorKind as UsageKind;

use crate::io::IoError;
use crate::options::NumberError;
use crate::rot::RotError;

/// A command-line failure. Exit status 2 for bad input or usage, 1 for anything else
/// ([`CliError::exit_code`]).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The arguments are malformed (unknown flag, missing or bad value): clap's error.
    #[error("{0}")]
    Usage(#[from] UsageError),
    /// A file (or `builtin:NAME`) could not be read.
    #[error(transparent)]
    Read(#[from] IoError),
    /// A file could not be written.
    #[error("cannot write {0}")]
    Write(#[source] IoError),
    /// The cleaned motion could not be exported (its export refuses it: the input's fault).
    #[error("{0}")]
    Export(#[source] IoError),
    /// The output stream could not be written.
    #[error("cannot write the output: {0}")]
    Output(#[from] std::io::Error),
    /// A JSON document could not be written.
    #[error("cannot write the JSON output: {0}")]
    Json(#[from] serde_json::Error),
    /// The input is bad: which file, and what is wrong where.
    #[error("{file}: {error}")]
    Input {
        /// The file at fault (the model, a pose file, a plants file, an output folder).
        file: String,
        /// What is wrong with it.
        #[source]
        error: InputError,
    },
    /// `ossa rot`: one set of values could not be converted.
    #[error("rot: {}{source}", .line.map(|l| format!("stdin line {l}: ")).unwrap_or_default())]
    Rot {
        /// The stdin line (1-based) in batch mode.
        line: Option<usize>,
        /// Why.
        #[source]
        source: RotError,
    },
    /// `ossa interp`: a key or the method is bad.
    #[error("interp: {0}")]
    Interp(#[from] InterpInputError),
    /// `ossa cleanup`: a setting (`--blend`, `--max-stretch`) is out of range.
    #[error("{0}")]
    Settings(#[source] crate::model::mocap::MocapError),
    /// `ossa lab` opens the editor, which `ossa_cli::run` does not have.
    #[error("lab opens the editor: run it as `ossa lab` from a build with the editor")]
    NeedsEditor,
    /// Several files of a batch (`ossa cleanup DIR OUTDIR`) failed.
    #[error("{}", .0.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Batch(Vec<CliError>),
}

impl CliError {
    /// The process exit status for this error: 2 for bad input or usage, 1 for anything else.
    #[must_use]
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Write(_) | CliError::Output(_) | CliError::Json(_) => 1,
            CliError::Batch(errors) => errors.iter().map(CliError::exit_code).max().unwrap_or(2),
            _ => 2,
        }
    }

    /// An input error about `file`.
    pub fn input(file: impl std::fmt::Display, error: InputError) -> CliError {
        CliError::Input {
            file: file.to_string(),
            error,
        }
    }
}

/// clap's refusal of the arguments, printed as one line with the subcommand's usage.
#[derive(Debug)]
pub struct UsageError {
    /// What clap found wrong (its kind says what: unknown argument, invalid value, ...).
    pub error: clap::Error,
    /// The usage line of the subcommand (or of `ossa`).
    pub usage: String,
}

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let rendered = self.error.render().to_string();
        let first = rendered.lines().next().unwrap_or_default();
        let message = first.strip_prefix("error: ").unwrap_or(first);
        write!(f, "{message}; usage: {}", self.usage)
    }
}

impl UsageError {
    /// What kind of usage error this is.
    #[must_use]
    pub fn kind(&self) -> UsageKind {
        self.error.kind()
    }

    /// The typed error of a refused value (`--steps 0` → its [`NumberError`]), if any.
    #[must_use]
    pub fn value_error<E: std::error::Error + 'static>(&self) -> Option<&E> {
        std::error::Error::source(&self.error)?.downcast_ref::<E>()
    }
}

impl std::error::Error for UsageError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.error)
    }
}

/// What is wrong with an input file (or with what a flag asks of it).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file cannot be read.
    #[error("cannot read: {0}")]
    Unreadable(#[source] std::io::Error),
    /// The output folder cannot be created.
    #[error("cannot create: {0}")]
    Uncreatable(#[source] std::io::Error),
    /// `--anim` names no animation of the file.
    #[error("--anim: {}", match .available.is_empty() {
        true => "the file has no animations".to_string(),
        false => format!("no animation '{spec}' (the file has: {})", .available.join(", ")),
    })]
    NoAnimation {
        /// What `--anim` said.
        spec: String,
        /// The animations the file has.
        available: Vec<String>,
    },
    /// `--frame` on a file without frames.
    #[error("--frame: the file has no frames (--frame is for BVH files)")]
    NoFrames,
    /// `--frame` beyond the clip.
    #[error("--frame: {frame} is not a frame index from 0 to {last}")]
    FrameOutOfRange {
        /// The frame asked for.
        frame: i64,
        /// The last frame.
        last: i64,
    },
    /// A pose file is bad.
    #[error("{0}")]
    Pose(#[from] crate::io::pose::PoseError),
    /// A coordinate's value puts a bone at a non-finite position.
    #[error(
        "{coordinate} = {value:e} is out of range: bone '{bone}' would be placed at a non-finite position"
    )]
    NotFiniteCoordinate {
        /// The coordinate.
        coordinate: String,
        /// Its value.
        value: f64,
        /// The bone it places.
        bone: String,
    },
    /// A bone is placed at a non-finite position by its offset.
    #[error("bone '{bone}' is placed at a non-finite position (out of range)")]
    NotFiniteBone {
        /// The bone.
        bone: String,
    },
    /// The animated scale at `--anim`/`--time` makes an invalid skeleton.
    #[error("--anim {anim} at {time} s: {source}")]
    AnimatedScale {
        /// The animation.
        anim: String,
        /// The time, seconds.
        time: f64,
        /// Why.
        source: crate::model::skeleton::SkeletonError,
    },
    /// A mesh cannot be skinned.
    #[error("{0}")]
    Skinning(#[from] crate::model::skinning::SkinningError),
    /// `ossa bind`: the meshes cannot be bound.
    #[error("{0}")]
    Bind(#[from] crate::model::bind::BindError),
    /// `ossa bind` on a file without meshes.
    #[error("has no meshes to bind")]
    NoMeshes,
    /// A flag names a bone the file does not have.
    #[error("{flag}: no bone named '{name}'")]
    NoBone {
        /// The flag (`--target`, `--pin`, ...).
        flag: &'static str,
        /// The name given.
        name: String,
    },
    /// A target is not `BONE=X,Y,Z`.
    #[error("{flag}: '{text}' is not BONE=X,Y,Z")]
    NotATarget {
        /// The flag.
        flag: &'static str,
        /// The text given.
        text: String,
    },
    /// A target's coordinate is not a number.
    #[error("{flag} {bone}: {source}")]
    TargetNumber {
        /// The flag.
        flag: &'static str,
        /// The bone.
        bone: String,
        /// Why.
        source: NumberError,
    },
    /// A target does not have three coordinates.
    #[error("{flag} {bone}: expected three numbers X,Y,Z, got {got}")]
    TargetCount {
        /// The flag.
        flag: &'static str,
        /// The bone.
        bone: String,
        /// How many numbers were given.
        got: usize,
    },
    /// A target coordinate too large for the world transforms.
    #[error("{flag} {bone}: {value:e} is out of range (world coordinates are at most {max:e})")]
    TargetOutOfRange {
        /// The flag.
        flag: &'static str,
        /// The bone.
        bone: String,
        /// The coordinate.
        value: f64,
        /// The largest accepted.
        max: f64,
    },
    /// `--pole` on a bone outside a limb.
    #[error("--pole: '{bone}' is not in a limb (shoulder, elbow, hand or thigh, knee, foot)")]
    NotInLimb {
        /// The bone.
        bone: String,
    },
    /// The IK solver refused the problem.
    #[error("{0}")]
    Ik(#[from] crate::model::ik::IkError),
    /// `--scale` makes an invalid document.
    #[error("--scale: {0}")]
    Scale(#[from] crate::io::scale::ScaleError),
    /// The document cannot be written as BVH.
    #[error("{0}")]
    Bvh(#[from] crate::io::bvh::ExportError),
    /// OUT's extension names no format `ossa` writes.
    #[error(
        "unsupported output type '.{extension}' (supported: .ossa, .json, .glb, .gltf, .bvh, .obj)"
    )]
    UnsupportedOutput {
        /// The extension.
        extension: String,
    },
    /// The file has no clip and no animation.
    #[error("has no motion (no clip, no animation)")]
    NoMotion,
    /// The motion is too long to sample frame by frame.
    #[error("{0}")]
    MotionTooLarge(#[from] crate::model::mocap::MotionTooLarge),
    /// `--feet` names bones that are no feet.
    #[error("--feet: {0}")]
    Feet(#[source] crate::model::mocap::MocapError),
    /// A mocap job (plant detection, cleanup) refused the motion.
    #[error("{0}")]
    Mocap(#[from] crate::model::mocap::MocapError),
    /// A retarget refused (the map, the target, the motion): says what and names the bone.
    #[error("{0}")]
    Retarget(#[from] crate::model::retarget::RetargetError),
    /// A PLANTS.json is not JSON.
    #[error("not JSON: {0}")]
    NotJson(#[from] serde_json::Error),
    /// A PLANTS.json has no `"plants"` list.
    #[error("no \"plants\" list")]
    NoPlantsList,
    /// One plant of a PLANTS.json is bad.
    #[error("plant {index}: {problem}")]
    Plant {
        /// Its index in the list.
        index: usize,
        /// What is wrong.
        problem: PlantProblem,
    },
    /// A folder without motion files.
    #[error("no motion files (.bvh, .glb, .gltf, .ossa)")]
    NoMotionFiles,
}

/// What is wrong with one plant of a PLANTS.json.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantProblem {
    /// `"foot"` is not a string.
    #[error("\"foot\" is not a bone name")]
    FootNotAName,
    /// `"foot"` names no bone.
    #[error("no bone named '{name}'")]
    NoBone {
        /// The name given.
        name: String,
    },
    /// `"start"` or `"end"` is not a frame index.
    #[error("\"{0}\" is not a frame index")]
    NotAFrame(&'static str),
    /// `"position"` is not three numbers.
    #[error("\"position\" is not three numbers")]
    NotAPosition,
}

/// Which key of `ossa interp` is bad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Key {
    /// `--from`.
    From,
    /// The `--via` that is key N (from 1).
    Via(usize),
    /// `--to`.
    To,
}

impl std::fmt::Display for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Key::From => write!(f, "--from"),
            Key::Via(n) => write!(f, "--via (key {n})"),
            Key::To => write!(f, "--to"),
        }
    }
}

/// What is wrong with the keys or the method of `ossa interp`.
#[derive(Debug, thiserror::Error)]
pub enum InterpInputError {
    /// A key's values are no rotation.
    #[error("{key}: {source}")]
    Key {
        /// Which key.
        key: Key,
        /// Why.
        source: RotError,
    },
    /// The method cannot run on these keys.
    #[error("--method {method}: {source}{}", if *.needs_more_keys { " (give more keys with --via)" } else { "" })]
    Method {
        /// The method's name.
        method: &'static str,
        /// Why.
        source: crate::model::rotation::InterpError,
        /// Whether more keys would help.
        needs_more_keys: bool,
    },
}
