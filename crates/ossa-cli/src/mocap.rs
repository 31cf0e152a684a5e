//! `ossa plants FILE [--feet BONE,BONE] [--json]` and `ossa cleanup IN OUT [--feet BONE,BONE]
//! [--plants PLANTS.json] [--blend SECONDS] [--max-stretch F] [--json]`: foot plants and
//! footskate cleanup (`model::mocap`) of a BVH file, a glTF animation or a project clip, or of every
//! such file in a folder (in parallel, with a progress bar on stderr when it is a terminal).

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::{Value, json};

use super::CliError;
use crate::error::{InputError, PlantProblem};
use crate::model::document::Document;
use crate::model::mocap::{
    self, CleanupSettings, ClipMetrics, Foot, MotionFrames, Plant, PlantSettings, WorldPositions,
};
use crate::options::{Input, JsonFlag, LoadFlags, finite};

/// `ossa plants FILE [--feet BONE,BONE] [--anim A] [--json]`.
#[derive(clap::Args, Debug)]
pub struct PlantsArgs {
    /// The file with the motion (BVH, glTF animation, project clip).
    #[command(flatten)]
    pub input: Input,
    /// The contact joints, comma-separated bone names (default: the feet found by name)
    #[arg(long, value_name = "BONE,BONE")]
    pub feet: Option<String>,
    /// The animation, by name or index (default: the file's clip, else its first animation)
    #[arg(long, value_name = "A")]
    pub anim: Option<String>,
    /// `--json` (frames 0-based and inclusive, positions in the file's units).
    #[command(flatten)]
    pub json: JsonFlag,
}

/// `ossa cleanup IN OUT [--feet BONE,BONE] [--plants PLANTS.json] [--blend SECONDS]
/// [--max-stretch F] [--anim A] [--json]`.
#[derive(clap::Args, Debug)]
pub struct CleanupArgs {
    /// The motion file, or a folder of them (.bvh, .glb, .gltf, .ossa)
    #[arg(value_name = "IN")]
    pub input: String,
    /// The file to write (format by extension), or the folder (created) for a folder IN
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    /// How IN is read.
    #[command(flatten)]
    pub load: LoadFlags,
    /// The contact joints, comma-separated bone names (default: the feet found by name)
    #[arg(long, value_name = "BONE,BONE")]
    pub feet: Option<String>,
    /// The plants to keep, as `ossa plants --json` prints them (default: found as `ossa plants`)
    #[arg(long, value_name = "PLANTS.json")]
    pub plants: Option<PathBuf>,
    /// The blend in and out of each plant, in seconds (0 to 10)
    #[arg(long, value_name = "SECONDS", value_parser = finite)]
    pub blend: Option<f64>,
    /// The most a leg may stretch to reach a plant, as a fraction of its length (0 to 0.5)
    #[arg(long, value_name = "F", value_parser = finite)]
    pub max_stretch: Option<f64>,
    /// The animation, by name or index (default: the file's clip, else its first animation)
    #[arg(long, value_name = "A")]
    pub anim: Option<String>,
    /// `--json`: `{"before": METRICS, "after": METRICS, "plants": [...]}`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// Runs `ossa plants`.
pub fn run_plants(a: &PlantsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let file = a.input.file.as_str();
    let doc = super::load_with(file, &a.input.load.options())?;
    let motion = motion_of(&doc, file, a.anim.as_deref())?;
    let feet = feet_of(&doc, a.feet.as_deref(), file)?;
    let positions = WorldPositions::of(&doc.skeleton, &motion);
    let plants = mocap::PlantDetectionJob {
        skeleton: &doc.skeleton,
        positions: &positions,
        frame_time: motion.frame_time,
        feet: &feet,
        settings: PlantSettings::default(),
    }
    .run()
    .map_err(|e| CliError::input(file, InputError::Mocap(e)))?;
    let metrics = ClipMetrics::measure(
        &doc.skeleton,
        &positions,
        motion.frame_time,
        &plants,
        &feet,
        &positions,
        &[],
    );
    let report = json!({
        "feet": feet.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(),
        "frame_time": motion.frame_time,
        "frames": motion.frames(),
        "plants": plants_json(&doc, &plants),
        "metrics": metrics,
    });
    if a.json.json {
        writeln!(out, "{report}")?;
    } else {
        write_plants_table(&report, out)?;
    }
    Ok(())
}

/// Runs `ossa cleanup`.
pub fn run_cleanup(a: &CleanupArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut settings = CleanupSettings::default();
    if let Some(b) = a.blend {
        settings.blend = b;
    }
    if let Some(s) = a.max_stretch {
        settings.max_stretch = s;
    }
    settings.validate().map_err(CliError::Settings)?;
    let job = FileJob { args: a, settings };
    let report = if Path::new(&a.input).is_dir() {
        job.folder(Path::new(&a.input), &a.output)?
    } else {
        job.file(&a.input, &a.output)?
    };
    if a.json.json {
        writeln!(out, "{report}")?;
    } else {
        write_cleanup_table(&report, out)?;
    }
    Ok(())
}

/// The clip of `doc` (`--anim`, else its own, else its first imported animation) as frames.
fn motion_of(doc: &Document, file: &str, anim: Option<&str>) -> Result<MotionFrames, CliError> {
    let clip = super::convert::chosen_clip(doc, file, anim)?
        .ok_or_else(|| CliError::input(file, InputError::NoMotion))?;
    MotionFrames::from_clip(&clip, &doc.pose).map_err(|e| CliError::input(file, e.into()))
}

/// `--feet A,B` by name, else the feet found by name.
fn feet_of(doc: &Document, names: Option<&str>, file: &str) -> Result<Vec<Foot>, CliError> {
    let feet = match names {
        Some(list) => {
            let names: Vec<&str> = list.split(',').filter(|n| !n.trim().is_empty()).collect();
            mocap::feet_named(&doc.skeleton, &names)
                .map_err(|e| CliError::input(file, InputError::Feet(e)))?
        }
        None => mocap::find_feet(&doc.skeleton),
    };
    if feet.is_empty() {
        return Err(CliError::input(
            file,
            InputError::Mocap(mocap::MocapError::NoFeet),
        ));
    }
    Ok(feet)
}

/// Plants as the contract writes them: the foot by name.
fn plants_json(doc: &Document, plants: &[Plant]) -> Vec<Value> {
    plants
        .iter()
        .map(|p| {
            json!({"foot": doc.skeleton.bones()[p.foot].name, "start": p.start, "end": p.end,
                   "position": p.position.to_array(), "confidence": p.confidence})
        })
        .collect()
}

/// The plants of a PLANTS.json (the shape `ossa plants --json` prints), feet named by bone, and
/// the feet it lists (its `feet`, else its plants' joints).
fn read_plants(doc: &Document, path: &Path) -> Result<(Vec<Plant>, Vec<String>), CliError> {
    let bad = |e: InputError| CliError::input(path.display(), e);
    let text = std::fs::read_to_string(path).map_err(|e| bad(InputError::Unreadable(e)))?;
    let value: Value = serde_json::from_str(&text).map_err(|e| bad(InputError::NotJson(e)))?;
    let list = value["plants"]
        .as_array()
        .ok_or_else(|| bad(InputError::NoPlantsList))?;
    let mut names: Vec<String> = value["feet"]
        .as_array()
        .map(|f| {
            f.iter()
                .filter_map(|n| n.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let mut plants = Vec::with_capacity(list.len());
    for (index, p) in list.iter().enumerate() {
        let at = |problem: PlantProblem| bad(InputError::Plant { index, problem });
        let plant = plant_of(doc, p).map_err(at)?;
        let foot = &doc.skeleton.bones()[plant.foot].name;
        if !names.iter().any(|n| n == foot) {
            names.push(foot.clone());
        }
        plants.push(plant);
    }
    Ok((plants, names))
}

/// One plant of a PLANTS.json.
fn plant_of(doc: &Document, p: &Value) -> Result<Plant, PlantProblem> {
    let foot = p["foot"].as_str().ok_or(PlantProblem::FootNotAName)?;
    let bone = doc
        .skeleton
        .bone_index(foot)
        .ok_or_else(|| PlantProblem::NoBone {
            name: foot.to_string(),
        })?;
    let frame = |k: &'static str| {
        p[k].as_u64()
            .map(|v| v as usize)
            .ok_or(PlantProblem::NotAFrame(k))
    };
    let xyz: Vec<f32> = p["position"]
        .as_array()
        .map(|v| {
            v.iter()
                .filter_map(|x| x.as_f64())
                .map(|x| x as f32)
                .collect()
        })
        .unwrap_or_default();
    let [x, y, z] = xyz[..] else {
        return Err(PlantProblem::NotAPosition);
    };
    Ok(Plant {
        foot: bone,
        start: frame("start")?,
        end: frame("end")?,
        position: glam::Vec3::new(x, y, z),
        confidence: p["confidence"].as_f64().unwrap_or(1.0) as f32,
    })
}

/// One cleanup run's options, for one file or a folder of them.
struct FileJob<'a> {
    args: &'a CleanupArgs,
    settings: CleanupSettings,
}

impl FileJob<'_> {
    /// Cleans `input` into `output`; the report of the contract.
    fn file(&self, input: &str, output: &Path) -> Result<Value, CliError> {
        let a = self.args;
        let mut doc = super::load_with(input, &a.load.options())?;
        let motion = motion_of(&doc, input, a.anim.as_deref())?;
        let (plants, feet) = match &a.plants {
            Some(path) => {
                let (plants, names) = read_plants(&doc, path)?;
                let listed = a.feet.clone().unwrap_or(names.join(","));
                (Some(plants), feet_of(&doc, Some(&listed), input)?)
            }
            None => (None, feet_of(&doc, a.feet.as_deref(), input)?),
        };
        let report = mocap::clean(
            &doc.skeleton,
            &motion,
            &feet,
            plants,
            PlantSettings::default(),
            self.settings,
        )
        .map_err(|e| CliError::input(input, InputError::Mocap(e)))?;
        let like = super::convert::chosen_clip(&doc, input, a.anim.as_deref())?;
        let like = like.ok_or_else(|| CliError::input(input, InputError::NoMotion))?;
        let name = format!("{} (cleaned)", like.name);
        doc.clip = Some(report.output.motion.to_clip(&doc.skeleton, &like, &name));
        write_document(&doc, output)?;
        Ok(json!({"in": input, "out": output.display().to_string(),
                  "before": report.before, "after": report.after,
                  "plants": plants_json(&doc, &report.plants),
                  "stretch_max": report.output.stretch_max}))
    }

    /// Cleans every motion file in `input` into `output` (created), in parallel, with a
    /// progress bar on stderr when it is a terminal.
    fn folder(&self, input: &Path, output: &Path) -> Result<Value, CliError> {
        let files = motion_files(input)?;
        std::fs::create_dir_all(output)
            .map_err(|e| CliError::input(output.display(), InputError::Uncreatable(e)))?;
        let bar = progress_bar(files.len());
        let results: Vec<Result<Value, CliError>> = files
            .par_iter()
            .map(|f| {
                let name = f.file_name().map(PathBuf::from).unwrap_or_default();
                let result = self.file(&f.display().to_string(), &output.join(name));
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

/// A progress bar over `total` files, drawn on stderr only when stderr is a terminal.
pub(crate) fn progress_bar(total: usize) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template("[{bar:30}] {pos}/{len} files") {
        bar.set_style(style.progress_chars("#>-"));
    }
    bar
}

/// The files in `dir` that hold motion (`.bvh`, `.glb`, `.gltf`, `.ossa`), sorted.
pub(crate) fn motion_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::input(dir.display(), InputError::Unreadable(e)))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.is_file()
                && matches!(
                    crate::io::extension_of(p).as_str(),
                    "bvh" | "glb" | "gltf" | "ossa"
                )
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(CliError::input(dir.display(), InputError::NoMotionFiles));
    }
    Ok(files)
}

/// Writes `doc` (its clip the cleaned one) by `path`'s extension: BVH, glTF or a project file.
fn write_document(doc: &Document, path: &Path) -> Result<(), CliError> {
    let written = match crate::io::extension_of(path).as_str() {
        "ossa" | "json" => crate::io::project::save(doc, path),
        _ => crate::io::export(doc, path),
    };
    written.map_err(CliError::Export)
}

fn write_plants_table(report: &Value, out: &mut dyn Write) -> std::io::Result<()> {
    let empty = Vec::new();
    let plants = report["plants"].as_array().unwrap_or(&empty);
    writeln!(
        out,
        "{} plants, frame time {:.5} s; feet {}",
        plants.len(),
        report["frame_time"].as_f64().unwrap_or(0.0),
        report["feet"]
    )?;
    writeln!(
        out,
        "{:<20} {:>6} {:>6} {:>10}",
        "foot", "start", "end", "confidence"
    )?;
    for p in plants {
        writeln!(
            out,
            "{:<20} {:>6} {:>6} {:>10.2}",
            p["foot"].as_str().unwrap_or(""),
            p["start"],
            p["end"],
            p["confidence"].as_f64().unwrap_or(0.0)
        )?;
    }
    write_metrics(&report["metrics"], "", out)
}

fn write_metrics(m: &Value, label: &str, out: &mut dyn Write) -> std::io::Result<()> {
    let n = |k: &str| m[k].as_f64().unwrap_or(0.0);
    writeln!(
        out,
        "{label}drift max {:.4}, contact speed {:.4}/s, skating {:.1}%, bone length change {:.2}%, \
         root correction {:.4}, joint jump {:.4}",
        n("drift_max"),
        n("contact_speed_mean"),
        100.0 * n("skating_ratio"),
        100.0 * n("bone_length_change_max"),
        n("root_correction_max"),
        n("joint_jump_max")
    )
}

fn write_cleanup_table(report: &Value, out: &mut dyn Write) -> std::io::Result<()> {
    let one = [report.clone()];
    let files = report["files"].as_array().map_or(&one[..], Vec::as_slice);
    for f in files {
        writeln!(
            out,
            "{} → {}: {} plants",
            f["in"].as_str().unwrap_or(""),
            f["out"].as_str().unwrap_or(""),
            f["plants"].as_array().map_or(0, Vec::len)
        )?;
        write_metrics(&f["before"], "  before: ", out)?;
        write_metrics(&f["after"], "  after:  ", out)?;
    }
    Ok(())
}
