//! `ossa fk FILE [--pose POSE.json] [--json]`: every bone's world transform.

use std::io::{BufRead, Write};

use serde_json::json;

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
            .map(|(i, (b, m))| {
                let mut v = json!({"name": b.name, "world": glam::Mat4::from(*m).to_cols_array()});
                if let Some(n) = nodes.map(|n| n[i]) {
                    v["node"] = json!(n);
                }
                v
            })
            .collect();
        writeln!(out, "{}", json!({ "bones": bones }))?;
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
