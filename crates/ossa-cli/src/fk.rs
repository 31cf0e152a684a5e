//! `ossa fk FILE [--pose POSE.json] [--json]`: every bone's world transform.

use std::io::Write;

use serde::Serialize;

use super::CliError;
use crate::model::fk;
use crate::options::{Input, JsonFlag, PoseArgs};

/// `ossa fk FILE [--anim A --time T | --frame K] [--pose POSE.json] [--json]`.
#[derive(clap::Args, Debug)]
pub struct FkArgs {
    /// The file.
    #[command(flatten)]
    pub input: Input,
    /// The pose.
    #[command(flatten)]
    pub pose: PoseArgs,
    /// `--json`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// Runs `ossa fk`.
pub fn run(a: &FkArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let file = &a.input.file;
    let mut doc = super::load_with(file, &a.input.load.options())?;
    let q = super::posed(&doc, file, &a.pose)?;
    super::apply_animated_scale(&mut doc, file, &a.pose)?;
    let world_from_bone = fk::world_transforms(&doc.skeleton, &q);
    if a.json.json {
        let nodes = super::inspect::source_nodes(&doc);
        let bones: Vec<_> = doc
            .skeleton
            .bones()
            .iter()
            .zip(&world_from_bone)
            .enumerate()
            .map(|(i, (b, m))| WorldRow {
                name: &b.name,
                world: glam::Mat4::from(*m).to_cols_array().map(f64::from),
                node: nodes.map(|n| n[i]),
            })
            .collect();
        serde_json::to_writer(&mut *out, &World { bones })?;
        writeln!(out)?;
    } else {
        writeln!(out, "{:<24} {:>10} {:>10} {:>10}", "bone", "x", "y", "z")?;
        for (b, m) in doc.skeleton.bones().iter().zip(&world_from_bone) {
            let t = m.translation;
            writeln!(
                out,
                "{:<24} {:>10.5} {:>10.5} {:>10.5}",
                b.name, t.x, t.y, t.z
            )?;
        }
    }
    Ok(())
}

/// `fk --json`: every bone's world matrix, serialized straight to text.
#[derive(Serialize)]
struct World<'a> {
    /// One row per bone.
    bones: Vec<WorldRow<'a>>,
}

/// One bone's world matrix (column-major) and glTF node.
#[derive(Serialize)]
struct WorldRow<'a> {
    /// The bone's name.
    name: &'a str,
    /// `world_from_bone`, column-major (the f32 values printed as f64, as before).
    world: [f64; 16],
    /// The glTF node, when read from glTF.
    #[serde(skip_serializing_if = "Option::is_none")]
    node: Option<usize>,
}
