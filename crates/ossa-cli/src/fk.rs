//! `ossa fk FILE [--pose POSE.json] [--json]`: every bone's world transform.

use std::io::{BufRead, Write};

use serde::Serialize;

use super::CliError;
use super::args::Args;
use crate::model::fk;

/// Runs `ossa fk`.
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let a = Args::parse(args, &super::POSE_FLAGS, &["--json"])?;
    let [file] = a.positional.as_slice() else {
        return Err(CliError::Usage(
            "usage: ossa fk FILE [--anim A --time T | --frame K] [--pose POSE.json] [--json]"
                .into(),
        ));
    };
    let mut doc = super::load_with(file, &a.load_options()?)?;
    let q = super::posed(&doc, &a)?;
    super::apply_animated_scale(&mut doc, &a)?;
    let world_from_bone = fk::world_transforms(&doc.skeleton, &q);
    if a.has("--json") {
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
        serde_json::to_writer(&mut *out, &World { bones })
            .map_err(|e| CliError::Other(format!("cannot write the transforms: {e}")))?;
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
