//! `ossa inspect FILE [--json]`: bones, generalized coordinates, meshes and animations.

use std::io::{BufRead, Write};

use serde_json::{Value, json};

use super::CliError;
use super::args::Args;
use crate::model::document::Document;

/// Runs `ossa inspect`.
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let a = Args::parse(args, &[], &["--json"])?;
    let [file] = a.positional.as_slice() else {
        return Err(CliError::Usage("usage: ossa inspect FILE [--json]".into()));
    };
    let doc = super::load_with(file, &a.load_options()?)?;
    let report = report(&doc);
    if a.has("--json") {
        writeln!(out, "{report}")?;
    } else {
        write_table(&report, out)?;
    }
    Ok(())
}

/// The inspect report of `doc` as the JSON document the contract describes.
pub fn report(doc: &Document) -> Value {
    let s = &doc.skeleton;
    let nodes = source_nodes(doc);
    let bones: Vec<Value> = s
        .bones()
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let mut v = json!({"name": b.name, "parent": b.parent, "joint": b.joint.kind_name()});
            if let Some(n) = nodes.map(|n| n[i]) {
                v["node"] = json!(n);
            }
            v
        })
        .collect();
    let dofs: Vec<Value> = s
        .layout()
        .dofs()
        .iter()
        .map(|d| {
            json!({"name": d.name, "bone": d.bone, "kind": d.kind, "unit": d.kind.unit(),
                   "min": d.min, "max": d.max, "rest": d.rest})
        })
        .collect();
    let effectors: Vec<&str> = s
        .effectors()
        .iter()
        .map(|&e| s.bones()[e].name.as_str())
        .collect();
    let meshes: Vec<Value> = doc
        .meshes
        .iter()
        .map(|m| {
            json!({"name": m.name, "primitive": m.primitive, "vertices": m.vertex_count(), "triangles": m.triangle_count(),
                   "skinned": m.is_skinned(), "joints": m.skin().bones.len(), "influences": m.influences().per_vertex(),
                   "node": s.bones().get(m.node).map(|b| b.name.as_str()), "method": m.method.name()})
        })
        .collect();
    let animations: Vec<Value> = doc
        .animations
        .iter()
        .map(|a| json!({"name": a.name, "duration": a.duration(), "channels": a.channels.len()}))
        .collect();
    json!({"name": doc.name, "bones": bones, "dofs": dofs, "effectors": effectors, "meshes": meshes, "animations": animations,
           "warnings": doc.warnings, "bvh_positions": doc.bvh_positions.map(|p| p.name())})
}

/// The glTF node index of each bone, when the document was read from glTF and still has one
/// bone per node read (the `node` key of `inspect` and `fk` JSON).
pub fn source_nodes(doc: &Document) -> Option<&[usize]> {
    (doc.source_nodes.len() == doc.skeleton.len() && !doc.source_nodes.is_empty())
        .then_some(doc.source_nodes.as_slice())
}

fn write_table(report: &Value, out: &mut dyn Write) -> std::io::Result<()> {
    let empty = Vec::new();
    let list = |k: &str| report[k].as_array().unwrap_or(&empty).clone();
    let bones = list("bones");
    let dofs = list("dofs");
    writeln!(
        out,
        "{}: {} bones, {} coordinates",
        report["name"].as_str().unwrap_or(""),
        bones.len(),
        dofs.len()
    )?;
    if let Some(p) = report["bvh_positions"].as_str() {
        writeln!(out, "BVH position channels: {p} (to the joints' OFFSETs)")?;
    }
    writeln!(out, "{:>4}  {:<20} {:<20} joint", "#", "bone", "parent")?;
    for (i, b) in bones.iter().enumerate() {
        let parent = b["parent"]
            .as_u64()
            .and_then(|p| bones.get(p as usize))
            .and_then(|p| p["name"].as_str())
            .unwrap_or("-");
        writeln!(
            out,
            "{i:>4}  {:<20} {:<20} {}",
            b["name"].as_str().unwrap_or(""),
            parent,
            b["joint"].as_str().unwrap_or("")
        )?;
    }
    writeln!(
        out,
        "{:>4}  {:<24} {:<22} {:>10} {:>10}",
        "#", "coordinate", "kind", "min", "max"
    )?;
    for (i, d) in dofs.iter().enumerate() {
        let unit = d["unit"].as_str().unwrap_or("");
        let shown = |v: &Value| match (v.as_f64(), unit) {
            (Some(x), "rad") => format!("{:.1}°", x.to_degrees()),
            (Some(x), _) => format!("{x:.3}"),
            (None, _) => "-".into(),
        };
        writeln!(
            out,
            "{i:>4}  {:<24} {:<22} {:>10} {:>10}",
            d["name"].as_str().unwrap_or(""),
            d["kind"].as_str().unwrap_or(""),
            shown(&d["min"]),
            shown(&d["max"])
        )?;
    }
    for m in list("meshes") {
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
    for a in list("animations") {
        writeln!(
            out,
            "animation {}: {:.4} s",
            a["name"],
            a["duration"].as_f64().unwrap_or(0.0)
        )?;
    }
    Ok(())
}
