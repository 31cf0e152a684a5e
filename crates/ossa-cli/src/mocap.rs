//! `ossa plants FILE [--feet BONE,BONE] [--json]` and `ossa cleanup IN OUT [--feet BONE,BONE]
//! [--plants PLANTS.json] [--blend SECONDS] [--max-stretch F] [--json]`: foot plants and
//! footskate cleanup (`model::mocap`) of a BVH file, a glTF animation or a project clip, or of every
//! such file in a folder (in parallel, with a progress bar on stderr when it is a terminal).

use std::io::{BufRead, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde_json::{Value, json};

use super::CliError;
use super::args::Args;
use crate::model::document::Document;
use crate::model::mocap::{
    self, CleanupSettings, ClipMetrics, Foot, MotionFrames, Plant, PlantSettings, WorldPositions,
};

const PLANTS_USAGE: &str = "usage: ossa plants FILE [--feet BONE,BONE] [--anim A] [--json]";
const CLEANUP_USAGE: &str = "usage: ossa cleanup IN OUT [--feet BONE,BONE] [--plants PLANTS.json] \
                             [--blend SECONDS] [--max-stretch F] [--anim A] [--json]";

/// Runs `ossa plants`.
pub fn run_plants(
    args: &[String],
    _input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let a = Args::parse(args, &["--feet", "--anim"], &["--json"])?;
    let [file] = a.positional.as_slice() else {
        return Err(CliError::Usage(PLANTS_USAGE.into()));
    };
    let doc = super::load_with(file, &a.load_options()?)?;
    let motion = motion_of(&doc, file, a.value("--anim"))?;
    let feet = feet_of(&doc, a.value("--feet"), file)?;
    let positions = WorldPositions::of(&doc.skeleton, &motion);
    let plants = mocap::PlantDetectionJob {
        skeleton: &doc.skeleton,
        positions: &positions,
        frame_time: motion.frame_time,
        feet: &feet,
        settings: PlantSettings::default(),
    }
    .run()
    .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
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
    if a.has("--json") {
        writeln!(out, "{report}")?;
    } else {
        write_plants_table(&report, out)?;
    }
    Ok(())
}

/// Runs `ossa cleanup`.
pub fn run_cleanup(
    args: &[String],
    _input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let a = Args::parse(
        args,
        &["--feet", "--plants", "--blend", "--max-stretch", "--anim"],
        &["--json"],
    )?;
    let [input, output] = a.positional.as_slice() else {
        return Err(CliError::Usage(CLEANUP_USAGE.into()));
    };
    let mut settings = CleanupSettings::default();
    if let Some(b) = a.number("--blend")? {
        settings.blend = b;
    }
    if let Some(s) = a.number("--max-stretch")? {
        settings.max_stretch = s;
    }
    settings
        .validate()
        .map_err(|e| CliError::Usage(e.to_string()))?;
    let job = FileJob { args: &a, settings };
    let report = if Path::new(input).is_dir() {
        job.folder(Path::new(input), Path::new(output))?
    } else {
        job.file(input, Path::new(output))?
    };
    if a.has("--json") {
        writeln!(out, "{report}")?;
    } else {
        write_cleanup_table(&report, out)?;
    }
    Ok(())
}

/// The clip of `doc` (`--anim`, else its own, else its first imported animation) as frames.
fn motion_of(doc: &Document, file: &str, anim: Option<&str>) -> Result<MotionFrames, CliError> {
    let clip = super::convert::chosen_clip(doc, anim)?
        .ok_or_else(|| CliError::Input(format!("{file}: has no motion (no clip, no animation)")))?;
    MotionFrames::from_clip(&clip, &doc.pose).map_err(|e| CliError::Input(format!("{file}: {e}")))
}

/// `--feet A,B` by name, else the feet found by name.
fn feet_of(doc: &Document, names: Option<&str>, file: &str) -> Result<Vec<Foot>, CliError> {
    let feet = match names {
        Some(list) => {
            let names: Vec<&str> = list.split(',').filter(|n| !n.trim().is_empty()).collect();
            mocap::feet_named(&doc.skeleton, &names)
                .map_err(|e| CliError::Input(format!("--feet: {e}")))?
        }
        None => mocap::find_feet(&doc.skeleton),
    };
    if feet.is_empty() {
        return Err(CliError::Input(format!(
            "{file}: {}",
            mocap::MocapError::NoFeet
        )));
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
fn read_plants(doc: &Document, path: &str) -> Result<(Vec<Plant>, Vec<String>), CliError> {
    let bad = |m: String| CliError::Input(format!("{path}: {m}"));
    let text = std::fs::read_to_string(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    let value: Value = serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let list = value["plants"]
        .as_array()
        .ok_or_else(|| bad("no \"plants\" list".into()))?;
    let mut names: Vec<String> = value["feet"]
        .as_array()
        .map(|f| {
            f.iter()
                .filter_map(|n| n.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let mut plants = Vec::with_capacity(list.len());
    for (i, p) in list.iter().enumerate() {
        let at = |m: &str| bad(format!("plant {i}: {m}"));
        let foot = p["foot"]
            .as_str()
            .ok_or_else(|| at("\"foot\" is not a bone name"))?;
        let bone = doc
            .skeleton
            .bone_index(foot)
            .ok_or_else(|| at(&format!("no bone named '{foot}'")))?;
        let frame = |k: &str| {
            p[k].as_u64()
                .map(|v| v as usize)
                .ok_or_else(|| at(&format!("\"{k}\" is not a frame index")))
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
            return Err(at("\"position\" is not three numbers"));
        };
        plants.push(Plant {
            foot: bone,
            start: frame("start")?,
            end: frame("end")?,
            position: glam::Vec3::new(x, y, z),
            confidence: p["confidence"].as_f64().unwrap_or(1.0) as f32,
        });
        if !names.iter().any(|n| n == foot) {
            names.push(foot.to_string());
        }
    }
    Ok((plants, names))
}

/// One cleanup run's options, for one file or a folder of them.
struct FileJob<'a> {
    args: &'a Args,
    settings: CleanupSettings,
}

impl FileJob<'_> {
    /// Cleans `input` into `output`; the report of the contract.
    fn file(&self, input: &str, output: &Path) -> Result<Value, CliError> {
        let a = self.args;
        let mut doc = super::load_with(input, &a.load_options()?)?;
        let motion = motion_of(&doc, input, a.value("--anim"))?;
        let (plants, feet) = match a.value("--plants") {
            Some(path) => {
                let (plants, names) = read_plants(&doc, path)?;
                let listed = a
                    .value("--feet")
                    .map(String::from)
                    .unwrap_or(names.join(","));
                (Some(plants), feet_of(&doc, Some(&listed), input)?)
            }
            None => (None, feet_of(&doc, a.value("--feet"), input)?),
        };
        let report = mocap::clean(
            &doc.skeleton,
            &motion,
            &feet,
            plants,
            PlantSettings::default(),
            self.settings,
        )
        .map_err(|e| CliError::Input(format!("{input}: {e}")))?;
        let like = super::convert::chosen_clip(&doc, a.value("--anim"))?;
        let like = like.ok_or_else(|| CliError::Input(format!("{input}: has no motion")))?;
        let name = format!("{} (cleaned)", like.name);
        doc.clip = Some(report.output.motion.to_clip(&doc.skeleton, &like, &name));
        write_document(&doc, output)?;
        Ok(json!({"in": input, "out": output.display().to_string(),
                  "before": report.before, "after": report.after,
                  "plants": plants_json(&doc, &report.plants),
                  "stretch_max": report.output.stretch_max}))
    }

    /// Cleans every motion file in `input` into `output` (created), in parallel.
    fn folder(&self, input: &Path, output: &Path) -> Result<Value, CliError> {
        let files = motion_files(input)?;
        std::fs::create_dir_all(output)
            .map_err(|e| CliError::Input(format!("{}: cannot create: {e}", output.display())))?;
        let done = AtomicUsize::new(0);
        let bar = std::io::stderr().is_terminal();
        let results: Vec<Result<Value, CliError>> = files
            .par_iter()
            .map(|f| {
                let name = f.file_name().map(PathBuf::from).unwrap_or_default();
                let result = self.file(&f.display().to_string(), &output.join(name));
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if bar {
                    progress(n, files.len());
                }
                result
            })
            .collect();
        if bar {
            eprintln!();
        }
        let (good, bad): (Vec<_>, Vec<_>) = results.into_iter().partition(Result::is_ok);
        if !bad.is_empty() {
            let messages: Vec<String> = bad
                .into_iter()
                .filter_map(Result::err)
                .map(|e| e.to_string())
                .collect();
            return Err(CliError::Input(messages.join("; ")));
        }
        Ok(json!({"files": good.into_iter().filter_map(Result::ok).collect::<Vec<_>>()}))
    }
}

/// The files in `dir` that hold motion (`.bvh`, `.glb`, `.gltf`, `.ossa`), sorted.
fn motion_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| CliError::Input(format!("{}: cannot read: {e}", dir.display())))?;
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
        return Err(CliError::Input(format!(
            "{}: no motion files (.bvh, .glb, .gltf, .ossa)",
            dir.display()
        )));
    }
    Ok(files)
}

/// A one-line progress bar on stderr.
fn progress(done: usize, total: usize) {
    const WIDTH: usize = 30;
    let filled = done * WIDTH / total.max(1);
    eprint!(
        "\r[{}{}] {done}/{total}",
        "#".repeat(filled),
        " ".repeat(WIDTH - filled)
    );
}

/// Writes `doc` (its clip the cleaned one) by `path`'s extension: BVH, glTF or a project file.
fn write_document(doc: &Document, path: &Path) -> Result<(), CliError> {
    let written = match crate::io::extension_of(path).as_str() {
        "ossa" | "json" => crate::io::project::save(doc, path),
        _ => crate::io::export(doc, path),
    };
    written.map_err(|e| CliError::Input(e.to_string()))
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
