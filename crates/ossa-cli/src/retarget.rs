//! `ossa retarget SOURCE TARGET OUT [--map MAP.json] [--anim A] [--no-plants] [--json]`: puts the
//! motion of SOURCE (a BVH file, a glTF animation, a project clip) onto the skeleton of TARGET
//! (any file or `builtin:NAME`) and writes TARGET with the new clip to OUT (any writable format),
//! by `model::retarget` through `io::retarget`. SOURCE may be a folder: every motion file in it is
//! retargeted into the folder OUT (same file names), in parallel, with a progress bar on stderr
//! when it is a terminal.

use std::io::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::{Value, json};

use super::CliError;
use crate::error::InputError;
use crate::io::retarget::{load_map, retarget_document, save_any};
use crate::model::document::Document;
use crate::model::retarget::{BoneMap, RetargetSettings};
use crate::options::{JsonFlag, LoadFlags};

/// `ossa retarget SOURCE TARGET OUT [--map MAP.json] [--anim A] [--no-plants] [--json]`.
#[derive(clap::Args, Debug)]
pub struct RetargetArgs {
    /// The motion (BVH, glTF animation, project clip), or a folder of them
    #[arg(value_name = "SOURCE")]
    pub source: String,
    /// The character: any file ossa reads, or builtin:NAME (builtin:humanoid)
    #[arg(value_name = "TARGET")]
    pub target: String,
    /// The file to write (format by extension: .glb, .gltf, .bvh, .ossa), or the folder (created)
    /// for a folder SOURCE
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    /// How SOURCE and TARGET are read.
    #[command(flatten)]
    pub load: LoadFlags,
    /// The bone map, `{"pairs": {"SOURCE_BONE": "TARGET_BONE", ...}}` (default: guessed from
    /// names and chains; `--json` prints the guess)
    #[arg(long, value_name = "MAP.json")]
    pub map: Option<PathBuf>,
    /// The animation, by name or index (default: the file's clip, else its first animation)
    #[arg(long, value_name = "A")]
    pub anim: Option<String>,
    /// Do not hold the source's foot plants on the target
    #[arg(long)]
    pub no_plants: bool,
    /// `--json`: `{"pairs", "unmapped_source", "unmapped_target", "scale", "frames", "plants",
    /// "seconds"}` (a folder: `{"files": [...]}`).
    #[command(flatten)]
    pub json: JsonFlag,
}

/// Runs `ossa retarget`.
pub fn run(a: &RetargetArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let map = a.map.as_deref().map(load_map).transpose()?;
    let target = super::load_with(&a.target, &a.load.options())?;
    let job = Job {
        args: a,
        target: &target,
        map: map.as_ref(),
        settings: RetargetSettings {
            plants: !a.no_plants,
            ..Default::default()
        },
    };
    let report = if Path::new(&a.source).is_dir() {
        job.folder(Path::new(&a.source), &a.output)?
    } else {
        job.file(&a.source, &a.output)?
    };
    if a.json.json {
        writeln!(out, "{report}")?;
    } else {
        write_summary(&report, out)?;
    }
    Ok(())
}

/// One retarget run's inputs, for one source file or a folder of them.
struct Job<'a> {
    args: &'a RetargetArgs,
    target: &'a Document,
    map: Option<&'a BoneMap>,
    settings: RetargetSettings,
}

impl Job<'_> {
    /// Retargets `source` onto the target and writes the result to `output`; the report.
    fn file(&self, source: &str, output: &Path) -> Result<Value, CliError> {
        let a = self.args;
        let doc = super::load_with(source, &a.load.options())?;
        let clip = super::convert::chosen_clip(&doc, source, a.anim.as_deref())?
            .ok_or_else(|| CliError::input(source, InputError::NoMotion))?;
        let (result, report) =
            retarget_document(&doc, &clip, self.target.clone(), self.map, self.settings)
                .map_err(|e| CliError::input(format!("{source} → {}", a.target), e.into()))?;
        save_any(&result, output).map_err(CliError::Export)?;
        Ok(serde_json::to_value(&report)?)
    }

    /// Retargets every motion file in `input` into the folder `output` (created), in parallel.
    fn folder(&self, input: &Path, output: &Path) -> Result<Value, CliError> {
        let files = super::mocap::motion_files(input)?;
        std::fs::create_dir_all(output)
            .map_err(|e| CliError::input(output.display(), InputError::Uncreatable(e)))?;
        let bar = super::mocap::progress_bar(files.len());
        let results: Vec<Result<Value, CliError>> = files
            .par_iter()
            .map(|f| {
                let out = output.join(f.file_name().map(PathBuf::from).unwrap_or_default());
                let result = self.file(&f.display().to_string(), &out).map(|mut r| {
                    r["in"] = json!(f.display().to_string());
                    r["out"] = json!(out.display().to_string());
                    r
                });
                bar.inc(1);
                result
            })
            .collect();
        bar.finish();
        let (good, bad): (Vec<_>, Vec<_>) = results.into_iter().partition(Result::is_ok);
        if !bad.is_empty() {
            return Err(CliError::Batch(
                bad.into_iter().filter_map(Result::err).collect(),
            ));
        }
        Ok(json!({"files": good.into_iter().filter_map(Result::ok).collect::<Vec<_>>()}))
    }
}

/// The report in words: pairs, what stayed unmapped, scale, frames, plants, time.
fn write_summary(report: &Value, out: &mut dyn Write) -> std::io::Result<()> {
    let one = [report.clone()];
    let files = report["files"].as_array().map_or(&one[..], Vec::as_slice);
    for r in files {
        let count = |k: &str| r[k].as_array().map_or(0, Vec::len);
        if let Some(source) = r["in"].as_str() {
            write!(out, "{source}: ")?;
        }
        writeln!(
            out,
            "{} bones paired ({} source, {} target bones unmapped), scale {:.4}, {} frames, {} plants held, {:.3} s",
            r["pairs"].as_object().map_or(0, serde_json::Map::len),
            count("unmapped_source"),
            count("unmapped_target"),
            r["scale"].as_f64().unwrap_or(1.0),
            r["frames"],
            r["plants"],
            r["seconds"].as_f64().unwrap_or(0.0),
        )?;
    }
    Ok(())
}
