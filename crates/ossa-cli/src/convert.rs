//! `ossa convert IN OUT [--anim A] [--scale S]`: converts between formats by extension — project
//! file (`.ossa`/`.json`, with the clip), glTF (`.glb`/`.gltf`, skeleton + meshes + every
//! animation: the clip and each imported animation as it came), BVH (skeleton + one clip sampled
//! per frame), `.obj` (the meshes posed at `--time`/`--frame` of one clip). IN is anything `ossa`
//! reads. `--anim` limits a glTF output to one animation and picks the clip of the others (the
//! file's own clip, else its first imported animation made an editable clip with the same
//! sampled values); one-clip outputs say on stderr which clip they got. `--scale S` multiplies
//! every length (0.01: centimeters to meters).

use std::io::Write;
use std::path::PathBuf;

use super::CliError;
use crate::error::InputError;
use crate::io::scale::scaled;
use crate::model::animation::imported::find_animation;
use crate::model::animation::{Clip, clip_from_imported};
use crate::model::document::Document;
use crate::options::{LoadFlags, NumberError, PoseArgs, finite};

/// `ossa convert IN OUT [--anim A] [--scale S] [--time T | --frame K] [--pose POSE.json]`.
#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    /// The file to read: a project file, .gltf/.glb, .bvh, .fbx, .obj, or builtin:NAME
    #[arg(value_name = "IN")]
    pub input: String,
    /// The file to write, its format by extension: .ossa/.json (project), .glb/.gltf, .bvh, .obj
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    /// How IN is read.
    #[command(flatten)]
    pub load: LoadFlags,
    /// `--anim` picks the one animation of a glTF OUT and the clip of BVH/OBJ output; the time,
    /// frame and pose file pose an .obj OUT.
    #[command(flatten)]
    pub pose: PoseArgs,
    /// Multiply every length by S (0.01: centimetres to metres)
    #[arg(long, value_name = "S", value_parser = positive)]
    pub scale: Option<f64>,
    /// Accepted for scripts that pass it; convert prints one line either way
    #[arg(long, hide = true)]
    pub json: bool,
}

/// `--scale S`: a positive finite number.
fn positive(text: &str) -> Result<f64, NumberError> {
    let v = finite(text)?;
    if v <= 0.0 {
        return Err(NumberError::OutOfRange {
            value: v,
            min: f64::MIN_POSITIVE,
            max: f64::MAX,
        });
    }
    Ok(v)
}

/// Runs `ossa convert`.
pub fn run(a: &ConvertArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let input = a.input.as_str();
    let in_file = |e: InputError| CliError::input(input, e);
    let mut doc = super::load_with(input, &a.load.options())?;
    if let Some(scale) = a.scale.filter(|&s| s != 1.0) {
        doc = scaled(&doc, scale).map_err(|e| in_file(InputError::Scale(e)))?;
    }
    let written = write_document(doc, input, &a.output, &a.pose)?;
    writeln!(out, "wrote {}: {written}", a.output.display())?;
    Ok(())
}

/// Writes `doc` (read from `input`) to `path` by its extension, as `ossa convert` does (`pose`'s
/// `--anim`, `--time`, `--frame` and `--pose` choose the clips and the pose of an .obj); returns
/// the summary after "wrote OUT: ". `ossa bind` writes its result through this too.
pub fn write_document(
    mut doc: Document,
    input: &str,
    path: &std::path::Path,
    pose: &PoseArgs,
) -> Result<String, CliError> {
    let in_file = |e: InputError| CliError::input(input, e);
    let output = path.display().to_string();
    let anim = pose.anim.as_deref();
    let written = match crate::io::extension_of(path).as_str() {
        "glb" | "gltf" => {
            let animations = gltf_animations(&doc, input, anim)?;
            crate::io::gltf::save_animations(&doc, &animations, path, 1.0)
                .map_err(CliError::Write)?;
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
            doc.clip = chosen_clip(&doc, input, anim)?;
            crate::io::project::save(&doc, path).map_err(CliError::Write)?;
            let keys = doc.clip.as_ref().map_or(0, Clip::key_count);
            format!("{} bones, {keys} keys", doc.skeleton.len())
        }
        "bvh" => {
            doc.clip = chosen_clip(&doc, input, anim)?;
            say_which_clip(&doc, &output);
            // A scaled bone is the input's fault (exit 2), not a failure to write.
            crate::io::bvh::check(&doc).map_err(|e| in_file(InputError::Bvh(e)))?;
            crate::io::export(&doc, path).map_err(CliError::Write)?;
            let (frames, _) = crate::io::bvh::frames(&doc).map_err(|e| in_file(e.into()))?;
            format!("{} bones, {frames} frames", doc.skeleton.len())
        }
        "obj" => {
            doc.clip = chosen_clip(&doc, input, anim)?;
            say_which_clip(&doc, &output);
            let q = super::posed(&doc, input, &pose_only(pose, doc.clip.as_ref()))?;
            let skinned =
                super::skin::skin_all(&doc, &q, crate::model::skinning::SkinningMethod::Lbs)
                    .map_err(in_file)?;
            let text = super::skin::obj_text(doc.meshes.iter().zip(&skinned));
            crate::io::project::write_atomic(path, text.as_bytes()).map_err(CliError::Write)?;
            format!("{} mesh primitives", doc.meshes.len())
        }
        extension => {
            let extension = extension.to_string();
            return Err(CliError::input(
                &output,
                InputError::UnsupportedOutput { extension },
            ));
        }
    };
    Ok(written)
}

/// The animations a glTF output gets: with `--anim`, the one it names (an imported animation
/// as it came, or the document's clip); otherwise all of them.
fn gltf_animations<'a>(
    doc: &'a Document,
    file: &str,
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
    chosen_clip(doc, file, Some(spec))?;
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

/// The pose selection for `.obj` output: `--time`/`--frame` on the chosen clip, and `--pose`.
fn pose_only(a: &PoseArgs, clip: Option<&Clip>) -> PoseArgs {
    PoseArgs {
        anim: clip.filter(|_| a.frame.is_none()).map(|c| c.name.clone()),
        ..a.clone()
    }
}

/// The clip to write: `--anim` names an imported animation (or the document's own clip by name
/// or `0`); by default the document's clip, else its first imported animation. `file` names
/// the document in errors.
pub(super) fn chosen_clip(
    doc: &Document,
    file: &str,
    anim: Option<&str>,
) -> Result<Option<Clip>, CliError> {
    let Some(spec) = anim else {
        return Ok(doc.clip.clone().or_else(|| {
            doc.animations
                .first()
                .map(|a| clip_from_imported(&doc.skeleton, a))
        }));
    };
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
    let error = InputError::NoAnimation {
        spec: spec.to_string(),
        available: super::pose::animation_names(doc),
    };
    Err(CliError::input(file, error))
}
