//! `ossa convert IN OUT [--anim A] [--scale S]`: converts between formats by extension — project
//! file (`.ossa`/`.json`, with the clip), glTF (`.glb`/`.gltf`, skeleton + meshes + the clip as an
//! animation), BVH (skeleton + the clip sampled per frame), `.obj` (the meshes posed at
//! `--time`/`--frame`). IN is anything `ossa` reads. The
//! clip is the file's own (project, BVH) or, for glTF input, the imported animation `--anim` names
//! (the first one by default), made an editable clip with the same sampled values. `--scale S`
//! multiplies every length (0.01: centimeters to meters).

use std::io::{BufRead, Write};
use std::path::Path;

use super::CliError;
use super::args::{Args, parse_number};
use crate::model::animation::imported::find_animation;
use crate::model::animation::{Clip, clip_from_imported};
use crate::model::document::Document;
use crate::model::joint::Joint;
use crate::model::mesh::{Geometry, SkinnedMesh};
use crate::model::skeleton::{Bone, Skeleton};

const USAGE: &str = "usage: ossa convert IN OUT [--anim A] [--scale S] [--time T | --frame K]";

/// Runs `ossa convert`.
pub fn run(args: &[String], _input: &mut dyn BufRead, out: &mut dyn Write) -> Result<(), CliError> {
    let a = Args::parse(
        args,
        &["--anim", "--scale", "--time", "--frame", "--pose"],
        &["--json"],
    )?;
    let [input, output] = a.positional.as_slice() else {
        return Err(CliError::Usage(USAGE.into()));
    };
    let scale = match a.value("--scale") {
        Some(s) => {
            let v = parse_number("--scale", s)?;
            if !(v > 0.0 && v.is_finite()) {
                return Err(CliError::Usage(format!(
                    "--scale: {s} is not a positive number"
                )));
            }
            v
        }
        None => 1.0,
    };
    let mut doc = super::load_with(input, &a.load_options()?)?;
    let clip = chosen_clip(&doc, a.value("--anim"))?;
    doc.clip = clip;
    if scale != 1.0 {
        doc = scaled(&doc, scale).map_err(|m| CliError::Input(format!("{input}: --scale: {m}")))?;
    }
    let path = Path::new(output);
    let ext = crate::io::extension_of(path);
    let written = match ext.as_str() {
        "glb" | "gltf" => {
            crate::io::export(&doc, path).map_err(|e| CliError::Other(e.to_string()))?;
            let keys = doc.clip.as_ref().map_or(0, Clip::key_count);
            format!(
                "{} bones, {} mesh primitives, {keys} keys",
                doc.skeleton.len(),
                doc.meshes.len()
            )
        }
        "ossa" | "json" => {
            crate::io::project::save(&doc, path).map_err(|e| CliError::Other(e.to_string()))?;
            let keys = doc.clip.as_ref().map_or(0, Clip::key_count);
            format!("{} bones, {keys} keys", doc.skeleton.len())
        }
        "bvh" => {
            crate::io::export(&doc, path).map_err(|e| CliError::Other(e.to_string()))?;
            let (frames, _) = crate::io::bvh::frames(&doc);
            format!("{} bones, {frames} frames", doc.skeleton.len())
        }
        "obj" => {
            let pose_args = pose_only(&a);
            let q = super::posed(&doc, &pose_args)?;
            let skinned =
                super::skin::skin_all(&doc, &q, crate::model::skinning::SkinningMethod::Lbs)?;
            let text = super::skin::obj_text(doc.meshes.iter().zip(&skinned));
            crate::io::project::write_atomic(path, text.as_bytes())
                .map_err(|e| CliError::Other(e.to_string()))?;
            format!("{} mesh primitives", doc.meshes.len())
        }
        _ => {
            return Err(CliError::Usage(format!(
                "{output}: unsupported output type '.{ext}' (supported: .ossa, .json, .glb, .gltf, .bvh, .obj)"
            )));
        }
    };
    writeln!(out, "wrote {output}: {written}")?;
    Ok(())
}

/// The arguments `posed` reads for `.obj` output: `--time`/`--frame` on the chosen clip.
fn pose_only(a: &Args) -> Args {
    let mut rest = Vec::new();
    for flag in ["--time", "--frame", "--pose"] {
        if let Some(v) = a.value(flag) {
            rest.push(flag.to_string());
            rest.push(v.to_string());
        }
    }
    Args::parse(&rest, &super::POSE_FLAGS, &[]).unwrap_or_else(|_| Args::default())
}

/// The clip to write: `--anim` names an imported animation (or the document's own clip by name
/// or `0`); by default the document's clip, else its first imported animation.
pub(super) fn chosen_clip(doc: &Document, anim: Option<&str>) -> Result<Option<Clip>, CliError> {
    match anim {
        Some(spec) => {
            if let Some(i) = find_animation(&doc.animations, spec) {
                return Ok(Some(clip_from_imported(&doc.skeleton, &doc.animations[i])));
            }
            if let Some(c) = doc
                .clip
                .as_ref()
                .filter(|c| c.name == spec || spec.trim() == "0")
            {
                return Ok(Some(c.clone()));
            }
            let mut names: Vec<&str> = doc.animations.iter().map(|x| x.name.as_str()).collect();
            names.extend(doc.clip.as_ref().map(|c| c.name.as_str()));
            Err(CliError::Input(match names.is_empty() {
                true => "--anim: this file has no animations".to_string(),
                false => format!(
                    "--anim: no animation '{spec}' (the file has: {})",
                    names.join(", ")
                ),
            }))
        }
        None => Ok(doc.clip.clone().or_else(|| {
            doc.animations
                .first()
                .map(|a| clip_from_imported(&doc.skeleton, a))
        })),
    }
}

/// Why a document could not be scaled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScaleError {
    /// The scaled skeleton is invalid.
    #[error("{0}")]
    Skeleton(#[from] crate::model::skeleton::SkeletonError),
    /// A scaled mesh is invalid.
    #[error("mesh '{name}': {source}")]
    Mesh {
        /// The mesh's name.
        name: String,
        /// What is wrong with it.
        source: crate::model::mesh::MeshError,
    },
}

/// `doc` with every length multiplied by `factor`: joint centers, tails, translation coordinates
/// (rest, pose, curves), slider limits, mesh positions and bind matrices.
pub fn scaled(doc: &Document, factor: f64) -> Result<Document, ScaleError> {
    let f = factor as f32;
    let layout = doc.skeleton.layout();
    let is_length = |d: usize| layout.dofs()[d].kind == crate::model::joint::DofKind::Translation;
    let bones: Vec<Bone> = doc
        .skeleton
        .bones()
        .iter()
        .enumerate()
        .map(|(b, bone)| {
            let mut bone = bone.clone();
            bone.offset *= f;
            bone.tail *= f;
            let start = layout.bone_dofs(b).start;
            for (i, r) in bone.rest.iter_mut().enumerate() {
                if is_length(start + i) {
                    *r *= factor;
                }
            }
            if let Joint::Slider { limit: Some(l), .. } = &mut bone.joint {
                l.min *= factor;
                l.max *= factor;
            }
            bone
        })
        .collect();
    let effectors: Vec<String> = doc
        .skeleton
        .effectors()
        .iter()
        .map(|&e| doc.skeleton.bones()[e].name.clone())
        .collect();
    let skeleton = Skeleton::with_effectors(bones, &effectors)?;
    let mut out = Document::new(&doc.name, skeleton);
    out.pose = doc
        .pose
        .iter()
        .enumerate()
        .map(|(d, &v)| if is_length(d) { v * factor } else { v })
        .collect();
    out.pins.clone_from(&doc.pins);
    out.warnings.clone_from(&doc.warnings);
    out.time = doc.time;
    out.clip = doc.clip.clone().map(|mut c| {
        c.scale_lengths(&doc.skeleton, factor);
        c
    });
    for mesh in &doc.meshes {
        let geometry = Geometry {
            positions: mesh.positions().iter().map(|p| *p * f).collect(),
            normals: (!mesh.computed_normals()).then(|| mesh.normals().to_vec()),
            indices: mesh.indices().to_vec(),
        };
        let mut m = if mesh.is_skinned() {
            let mut skin = mesh.skin().clone();
            for ibm in &mut skin.bone_from_mesh {
                ibm.translation *= f;
            }
            SkinnedMesh::skinned(
                &mesh.name,
                mesh.primitive,
                mesh.node,
                geometry,
                skin,
                mesh.influences().clone(),
            )
        } else {
            SkinnedMesh::rigid(&mesh.name, mesh.primitive, mesh.node, geometry)
        }
        .map_err(|source| ScaleError::Mesh {
            name: mesh.name.clone(),
            source,
        })?;
        m.method = mesh.method;
        out.meshes.push(m);
    }
    Ok(out)
}
