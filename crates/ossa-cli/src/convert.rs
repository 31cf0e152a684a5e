//! `ossa convert IN OUT [--anim A] [--scale S]`: converts between formats by extension — project
//! file (`.ossa`/`.json`, with the clip), glTF (`.glb`/`.gltf`, skeleton + meshes + every
//! animation: the clip and each imported animation as it came), BVH (skeleton + one clip sampled
//! per frame), `.obj` (the meshes posed at `--time`/`--frame` of one clip). IN is anything `ossa`
//! reads. `--anim` limits a glTF output to one animation and picks the clip of the others (the
//! file's own clip, else its first imported animation made an editable clip with the same
//! sampled values); one-clip outputs say on stderr which clip they got. `--scale S` multiplies
//! every length (0.01: centimeters to meters).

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
    if scale != 1.0 {
        doc = scaled(&doc, scale).map_err(|m| CliError::Input(format!("{input}: --scale: {m}")))?;
    }
    let path = Path::new(output);
    let ext = crate::io::extension_of(path);
    let anim = a.value("--anim");
    let written = match ext.as_str() {
        "glb" | "gltf" => {
            let animations = gltf_animations(&doc, anim)?;
            crate::io::gltf::save_animations(&doc, &animations, path, 1.0)
                .map_err(|e| CliError::Other(e.to_string()))?;
            let names = animations.names();
            format!(
                "{} bones, {} mesh primitives, {} animations ({})",
                doc.skeleton.len(),
                doc.meshes.len(),
                names.len(),
                names.join(", ")
            )
        }
        "ossa" | "json" => {
            doc.clip = chosen_clip(&doc, anim)?;
            crate::io::project::save(&doc, path).map_err(|e| CliError::Other(e.to_string()))?;
            let keys = doc.clip.as_ref().map_or(0, Clip::key_count);
            format!("{} bones, {keys} keys", doc.skeleton.len())
        }
        "bvh" => {
            doc.clip = chosen_clip(&doc, anim)?;
            say_which_clip(&doc, output);
            // A scaled bone is the input's fault (exit 2), not a failure to write.
            crate::io::bvh::check(&doc).map_err(|e| CliError::Input(format!("{input}: {e}")))?;
            crate::io::export(&doc, path).map_err(|e| CliError::Other(e.to_string()))?;
            let (frames, _) = crate::io::bvh::frames(&doc)
                .map_err(|e| CliError::Input(format!("{input}: {e}")))?;
            format!("{} bones, {frames} frames", doc.skeleton.len())
        }
        "obj" => {
            doc.clip = chosen_clip(&doc, anim)?;
            say_which_clip(&doc, output);
            let pose_args = pose_only(&a, doc.clip.as_ref());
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

/// The animations a glTF output gets: with `--anim`, the one it names (an imported animation
/// as it came, or the document's clip); otherwise all of them.
fn gltf_animations<'a>(
    doc: &'a Document,
    anim: Option<&str>,
) -> Result<crate::io::gltf::Animations<'a>, CliError> {
    let Some(spec) = anim else {
        return Ok(crate::io::gltf::Animations::all_of(doc));
    };
    if let Some(i) = find_animation(&doc.animations, spec) {
        return Ok(crate::io::gltf::Animations {
            clip: None,
            imported: vec![&doc.animations[i]],
        });
    }
    chosen_clip(doc, Some(spec))?;
    Ok(crate::io::gltf::Animations {
        clip: doc.clip.as_ref(),
        imported: Vec::new(),
    })
}

/// Says on stderr which clip a one-clip output (BVH, OBJ) gets, and which it leaves out.
fn say_which_clip(doc: &Document, output: &str) {
    let mut all: Vec<&str> = doc.animations.iter().map(|x| x.name.as_str()).collect();
    if let Some(c) = doc
        .clip
        .as_ref()
        .filter(|c| !all.contains(&c.name.as_str()))
    {
        all.insert(0, c.name.as_str());
    }
    match &doc.clip {
        Some(c) if all.len() > 1 => eprintln!(
            "ossa: convert: {output} holds one clip: wrote '{}' (the input has {}; --anim picks another)",
            c.name,
            all.join(", ")
        ),
        Some(c) => eprintln!("ossa: convert: {output}: wrote clip '{}'", c.name),
        None => eprintln!("ossa: convert: {output}: the input has no animation; wrote the pose"),
    }
}

/// The arguments `posed` reads for `.obj` output: `--time`/`--frame` on the chosen clip.
fn pose_only(a: &Args, clip: Option<&Clip>) -> Args {
    let mut rest = Vec::new();
    if let Some(c) = clip.filter(|_| a.value("--frame").is_none()) {
        rest.push("--anim".to_string());
        rest.push(c.name.clone());
    }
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
    out.animations = doc.animations.iter().map(|a| a.scaled_lengths(f)).collect();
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
