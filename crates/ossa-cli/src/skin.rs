//! `ossa skin FILE [--anim A --time T | --frame K] [--pose POSE.json] [--method lbs|dqs]
//! [--json | --obj OUT.obj]`: every mesh primitive skinned into world space.

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use super::CliError;
use crate::error::InputError;
use crate::model::document::Document;
use crate::model::fk;
use crate::model::mesh::SkinnedMesh;
use crate::model::skinning::{Skinner, SkinningMethod};
use crate::options::{Input, JsonFlag, PoseArgs};

/// The skinning method of `--method`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Linear blend skinning: the weighted sum of the bones' transforms.
    Lbs,
    /// Dual-quaternion skinning: no candy-wrapper collapse on twists.
    Dqs,
}

impl From<Method> for SkinningMethod {
    fn from(m: Method) -> SkinningMethod {
        match m {
            Method::Lbs => SkinningMethod::Lbs,
            Method::Dqs => SkinningMethod::Dqs,
        }
    }
}

/// `ossa skin FILE [--anim A --time T | --frame K] [--pose POSE.json] [--method lbs|dqs]
/// [--json | --obj OUT.obj]`.
#[derive(clap::Args, Debug)]
pub struct SkinArgs {
    /// The file.
    #[command(flatten)]
    pub input: Input,
    /// The pose.
    #[command(flatten)]
    pub pose: PoseArgs,
    /// The skinning method
    #[arg(long, value_enum, ignore_case = true, default_value = "lbs")]
    pub method: Method,
    /// `--json` (positions in world space, in the file's units).
    #[command(flatten)]
    pub json: JsonFlag,
    /// Write the skinned meshes as Wavefront OBJ to this file instead (not with --json)
    #[arg(long, value_name = "OUT.obj", conflicts_with = "json")]
    pub obj: Option<PathBuf>,
}

/// Runs `ossa skin`.
pub fn run(a: &SkinArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let method = SkinningMethod::from(a.method);
    let file = &a.input.file;
    let mut doc = super::load_with(file, &a.input.load.options())?;
    let q = super::posed(&doc, file, &a.pose)?;
    super::apply_animated_scale(&mut doc, file, &a.pose)?;
    let skinned = skin_all(&doc, &q, method).map_err(|e| CliError::input(file, e))?;
    if let Some(path) = &a.obj {
        let text = obj_text(doc.meshes.iter().zip(&skinned));
        crate::io::project::write_atomic(path, text.as_bytes()).map_err(CliError::Write)?;
        let vertices: usize = doc.meshes.iter().map(SkinnedMesh::vertex_count).sum();
        writeln!(
            out,
            "wrote {}: {} mesh primitives, {vertices} vertices ({})",
            path.display(),
            doc.meshes.len(),
            method.name()
        )?;
    } else if a.json.json {
        write_json(&doc, &skinned, method, out)?;
    } else {
        write_table(&doc, &skinned, method, out)?;
    }
    Ok(())
}

/// Skins every mesh of `doc` at pose `q` with `method`.
pub fn skin_all(
    doc: &Document,
    q: &[f64],
    method: SkinningMethod,
) -> Result<Vec<Skinner>, InputError> {
    let world_from_bone = fk::world_transforms(&doc.skeleton, q);
    doc.meshes
        .iter()
        .map(|mesh| {
            let mut skinner = Skinner::new();
            skinner.update(mesh, &world_from_bone, method)?;
            Ok(skinner)
        })
        .collect()
}

/// A number for JSON/OBJ output: the shortest text that reads back as the same f32.
fn number(out: &mut String, x: f32) {
    if x.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        out.push_str("null");
    }
}

fn write_json(
    doc: &Document,
    skinned: &[Skinner],
    method: SkinningMethod,
    out: &mut dyn Write,
) -> std::io::Result<()> {
    let mut text = String::from("{\"method\":");
    text.push_str(&serde_json::Value::from(method.name()).to_string());
    text.push_str(",\"meshes\":[");
    for (m, (mesh, skinner)) in doc.meshes.iter().zip(skinned).enumerate() {
        if m > 0 {
            text.push(',');
        }
        let node = doc
            .skeleton
            .bones()
            .get(mesh.node)
            .map_or("", |b| b.name.as_str());
        text.push('{');
        let _ = write!(
            text,
            "\"name\":{},\"primitive\":{},\"node\":{},\"skinned\":{},\"positions\":[",
            serde_json::Value::from(mesh.name.as_str()),
            mesh.primitive,
            serde_json::Value::from(node),
            mesh.is_skinned()
        );
        for (i, p) in skinner.positions.iter().enumerate() {
            text.push_str(if i == 0 { "[" } else { ",[" });
            number(&mut text, p.x);
            text.push(',');
            number(&mut text, p.y);
            text.push(',');
            number(&mut text, p.z);
            text.push(']');
        }
        text.push_str("]}");
    }
    text.push_str("]}\n");
    out.write_all(text.as_bytes())
}

fn write_table(
    doc: &Document,
    skinned: &[Skinner],
    method: SkinningMethod,
    out: &mut dyn Write,
) -> std::io::Result<()> {
    writeln!(
        out,
        "{}: {} mesh primitives ({})",
        doc.name,
        doc.meshes.len(),
        method.name()
    )?;
    writeln!(
        out,
        "{:<20} {:>4} {:>8} {:>8}  {:<32} {:<32}",
        "mesh", "prim", "vertices", "skinned", "min", "max"
    )?;
    for (mesh, skinner) in doc.meshes.iter().zip(skinned) {
        let min = skinner
            .positions
            .iter()
            .fold(glam::Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
        let max = skinner
            .positions
            .iter()
            .fold(glam::Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
        let show = |v: glam::Vec3| format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z);
        writeln!(
            out,
            "{:<20} {:>4} {:>8} {:>8}  {:<32} {:<32}",
            mesh.name,
            mesh.primitive,
            mesh.vertex_count(),
            mesh.is_skinned(),
            show(min),
            show(max)
        )?;
    }
    Ok(())
}

/// Wavefront OBJ text of skinned meshes: one object per primitive (`o NAME_PRIMITIVE`),
/// positions, normals and triangles (1-based, shared position/normal indices).
pub fn obj_text<'a>(meshes: impl Iterator<Item = (&'a SkinnedMesh, &'a Skinner)>) -> String {
    let mut text = String::from("# written by ossa\n");
    let mut base = 1usize;
    for (mesh, skinner) in meshes {
        let _ = writeln!(
            text,
            "o {}_{}",
            mesh.name.replace(char::is_whitespace, "_"),
            mesh.primitive
        );
        for (prefix, values) in [("v", &skinner.positions), ("vn", &skinner.normals)] {
            for p in values {
                text.push_str(prefix);
                for c in [p.x, p.y, p.z] {
                    text.push(' ');
                    number(&mut text, c);
                }
                text.push('\n');
            }
        }
        for t in mesh.indices().chunks_exact(3) {
            let [a, b, c] = [
                t[0] as usize + base,
                t[1] as usize + base,
                t[2] as usize + base,
            ];
            let _ = writeln!(text, "f {a}//{a} {b}//{b} {c}//{c}");
        }
        base += mesh.vertex_count();
    }
    text
}
