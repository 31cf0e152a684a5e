//! `ossa inspect FILE [--json]`: bones, generalized coordinates, meshes and animations.

use std::io::Write;

use serde::Serialize;
use serde_json::{Value, json};

use super::CliError;
use crate::model::document::Document;
use crate::options::{Input, JsonFlag};

/// `ossa inspect FILE [--json]`.
#[derive(clap::Args, Debug)]
pub struct InspectArgs {
    /// The file.
    #[command(flatten)]
    pub input: Input,
    /// `--json`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// Runs `ossa inspect`.
pub fn run(a: &InspectArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let doc = super::load_with(&a.input.file, &a.input.load.options())?;
    let report = report(&doc);
    if a.json.json {
        serde_json::to_writer(&mut *out, &report)?;
        writeln!(out)?;
    } else {
        write_table(&report, out)?;
    }
    Ok(())
}

/// One bone of the report.
#[derive(Serialize)]
pub struct BoneRow<'a> {
    /// The bone's name.
    pub name: &'a str,
    /// Its parent's index.
    pub parent: Option<usize>,
    /// Its joint kind.
    pub joint: &'static str,
    /// Its glTF node, when read from glTF.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
}

/// One generalized coordinate of the report.
#[derive(Serialize)]
pub struct DofRow<'a> {
    /// `bone.suffix`.
    pub name: &'a str,
    /// The bone it belongs to.
    pub bone: usize,
    /// What it means.
    pub kind: crate::model::joint::DofKind,
    /// `rad` or `m`.
    pub unit: &'static str,
    /// Lower limit.
    pub min: Option<f64>,
    /// Upper limit.
    pub max: Option<f64>,
    /// Value at rest.
    pub rest: f64,
}

/// The inspect report: serialized straight to JSON (10^5 bones made a `Value` tree of
/// gigabytes).
#[derive(Serialize)]
pub struct Report<'a> {
    /// The document's name.
    pub name: &'a str,
    /// Every bone.
    pub bones: Vec<BoneRow<'a>>,
    /// Every coordinate.
    pub dofs: Vec<DofRow<'a>>,
    /// The end effectors' names.
    pub effectors: Vec<&'a str>,
    /// One object per mesh.
    pub meshes: Vec<Value>,
    /// One object per animation.
    pub animations: Vec<Value>,
    /// Load warnings.
    pub warnings: &'a [String],
    /// How BVH position channels were read.
    pub bvh_positions: Option<&'static str>,
}

/// The inspect report of `doc` as the JSON document the contract describes.
pub fn report(doc: &Document) -> Report<'_> {
    let s = &doc.skeleton;
    let nodes = source_nodes(doc);
    let bones = s
        .bones()
        .iter()
        .enumerate()
        .map(|(i, b)| BoneRow {
            name: &b.name,
            parent: b.parent,
            joint: b.joint.kind_name(),
            node: nodes.map(|n| n[i]),
        })
        .collect();
    let dofs = s
        .layout()
        .dofs()
        .iter()
        .map(|d| DofRow {
            name: &d.name,
            bone: d.bone,
            kind: d.kind,
            unit: d.kind.unit(),
            min: d.min,
            max: d.max,
            rest: d.rest,
        })
        .collect();
    let effectors = s
        .effectors()
        .iter()
        .map(|&e| s.bones()[e].name.as_str())
        .collect();
    let meshes = doc
        .meshes
        .iter()
        .map(|m| {
            json!({"name": m.name, "primitive": m.primitive, "vertices": m.vertex_count(), "triangles": m.triangle_count(),
                   "skinned": m.is_skinned(), "joints": m.skin().bones.len(), "influences": m.influences().per_vertex(),
                   "node": s.bones().get(m.node).map(|b| b.name.as_str()), "method": m.method.name()})
        })
        .collect();
    let animations = doc
        .animations
        .iter()
        .map(|a| json!({"name": a.name, "duration": a.duration(), "channels": a.channels.len()}))
        .collect();
    Report {
        name: &doc.name,
        bones,
        dofs,
        effectors,
        meshes,
        animations,
        warnings: &doc.warnings,
        bvh_positions: doc.bvh_positions.map(|p| p.name()),
    }
}

/// The glTF node index of each bone, when the document was read from glTF and still has one
/// bone per node read (the `node` key of `inspect` and `fk` JSON).
pub fn source_nodes(doc: &Document) -> Option<&[usize]> {
    (doc.source_nodes.len() == doc.skeleton.len() && !doc.source_nodes.is_empty())
        .then_some(doc.source_nodes.as_slice())
}

fn write_table(report: &Report, out: &mut dyn Write) -> std::io::Result<()> {
    let (bones, dofs) = (&report.bones, &report.dofs);
    writeln!(
        out,
        "{}: {} bones, {} coordinates",
        report.name,
        bones.len(),
        dofs.len()
    )?;
    if let Some(p) = report.bvh_positions {
        writeln!(out, "BVH position channels: {p} (to the joints' OFFSETs)")?;
    }
    writeln!(out, "{:>4}  {:<20} {:<20} joint", "#", "bone", "parent")?;
    for (i, b) in bones.iter().enumerate() {
        let parent = b.parent.and_then(|p| bones.get(p)).map_or("-", |p| p.name);
        writeln!(out, "{i:>4}  {:<20} {:<20} {}", b.name, parent, b.joint)?;
    }
    writeln!(
        out,
        "{:>4}  {:<24} {:<22} {:>10} {:>10}",
        "#", "coordinate", "kind", "min", "max"
    )?;
    for (i, d) in dofs.iter().enumerate() {
        let shown = |v: Option<f64>| match (v, d.unit) {
            (Some(x), "rad") => format!("{:.1}°", x.to_degrees()),
            (Some(x), _) => format!("{x:.3}"),
            (None, _) => "-".into(),
        };
        let kind = serde_json::to_value(d.kind).unwrap_or_default();
        writeln!(
            out,
            "{i:>4}  {:<24} {:<22} {:>10} {:>10}",
            d.name,
            kind.as_str().unwrap_or(""),
            shown(d.min),
            shown(d.max)
        )?;
    }
    for m in &report.meshes {
        writeln!(
            out,
            "mesh {} primitive {}: {} vertices, {} triangles{}",
            m["name"],
            m["primitive"],
            m["vertices"],
            m["triangles"],
            if m["skinned"] == true {
                ", skinned"
            } else {
                ""
            }
        )?;
    }
    for a in &report.animations {
        writeln!(
            out,
            "animation {}: {:.4} s",
            a["name"],
            a["duration"].as_f64().unwrap_or(0.0)
        )?;
    }
    Ok(())
}
