//! The ossa project file (`.ossa`): human-readable, versioned JSON. Unknown fields are ignored so
//! that files from newer versions still open; load → save → load is exact. Meshes are stored as
//! a reference to their source (a built-in body or a glTF file) and loaded from it again.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{IoError, Source};
use ossa_model::document::Document;
use ossa_model::mesh::SkinnedMesh;
use ossa_model::skeleton::{Bone, MAX_BONES, Skeleton};
use ossa_model::skinning::SkinningMethod;

/// The format version this build writes.
pub const VERSION: u32 = 1;

/// The file's top level.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct ProjectFile {
    /// Always `"ossa"`.
    pub format: String,
    /// Format version (files with a higher version are still read, best effort).
    pub version: u32,
    /// Display name.
    #[serde(default)]
    pub name: String,
    /// The rig.
    pub skeleton: SkeletonFile,
    /// The current pose, `{"dofs": {...}}` (absent: rest pose).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<serde_json::Value>,
    /// Names of pinned bones.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pins: Vec<String>,
    /// The animation clip (keyframes), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clip: Option<ossa_model::animation::ClipFile>,
    /// Where the meshes (and imported animations) come from, if the document has any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub meshes: Option<MeshesFile>,
    /// The IK layer's targets: pins' places and weights, limb targets and their poles.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ik_targets: Vec<super::project_posing::HoldTargetFile>,
    /// The limbs' placed poles (dragged handles), per limb end bone.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub limb_poles: Vec<super::project_posing::LimbPoleFile>,
    /// The pose library.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub poses: Vec<super::project_posing::PoseFile>,
    /// The foot plants and the last mocap cleanup (absent in older files: no plants).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plants: Option<super::plants_file::PlantsFile>,
}

/// A reference to the document's meshes: the project stores where they come from, not them.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct MeshesFile {
    /// `builtin:NAME`, or a glTF file's path (relative to the project file's folder, or absolute).
    pub source: String,
    /// The skinning method each mesh is shown with, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub methods: Vec<SkinningMethod>,
}

/// The skeleton as stored: bones in depth-first order and the names of the end effectors.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct SkeletonFile {
    /// The bones, parents before children (at most [`MAX_BONES`], refused while reading).
    #[serde(deserialize_with = "bounded_bones")]
    pub bones: Vec<Bone>,
    /// Bones meant to be dragged.
    #[serde(default)]
    pub effectors: Vec<String>,
}

/// The bone list, refused as soon as it holds more than [`MAX_BONES`] bones (before the rest of
/// a huge file is turned into bones).
fn bounded_bones<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Bone>, D::Error> {
    struct Bones;
    impl<'de> serde::de::Visitor<'de> for Bones {
        type Value = Vec<Bone>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            write!(f, "a list of at most {MAX_BONES} bones")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> Result<Vec<Bone>, A::Error> {
            let mut bones = Vec::new();
            while let Some(bone) = seq.next_element()? {
                if bones.len() == MAX_BONES {
                    return Err(serde::de::Error::custom(format!(
                        "more than {MAX_BONES} bones (the limit)"
                    )));
                }
                bones.push(bone);
            }
            Ok(bones)
        }
    }
    d.deserialize_seq(Bones)
}

/// The project file of `doc`.
pub fn to_file(doc: &Document) -> ProjectFile {
    let s = &doc.skeleton;
    let rest = s.rest_pose();
    ProjectFile {
        format: "ossa".into(),
        version: VERSION,
        name: doc.name.clone(),
        skeleton: SkeletonFile {
            bones: s.bones().to_vec(),
            effectors: s
                .effectors()
                .iter()
                .map(|&e| s.bones()[e].name.clone())
                .collect(),
        },
        pose: (doc.pose != rest).then(|| super::pose::to_json(s.layout(), &doc.pose)),
        pins: doc
            .pins
            .iter()
            .map(|&p| s.bones()[p].name.clone())
            .collect(),
        clip: doc
            .clip
            .as_ref()
            .map(|c| ossa_model::animation::ClipFile::from_clip(c, s)),
        meshes: doc.mesh_source.as_ref().map(|source| MeshesFile {
            source: source.clone(),
            methods: doc.meshes.iter().map(|m| m.method).collect(),
        }),
        ik_targets: super::project_posing::targets_to_file(doc),
        limb_poles: super::project_posing::limb_poles_to_file(doc),
        poses: super::project_posing::poses_to_file(doc),
        plants: super::plants_file::to_file(doc),
    }
}

/// `doc` as project-file text (pretty JSON).
pub fn to_string(doc: &Document) -> String {
    to_text(&to_file(doc))
}

/// `file` as pretty JSON.
fn to_text(file: &ProjectFile) -> String {
    serde_json::to_string_pretty(file)
        .unwrap_or_else(|e| unreachable!("a project always serializes: {e}"))
}

/// Reads a project from `text`; `source` names the file in error messages. A relative mesh
/// source is found from the working directory.
pub fn parse(text: &str, source: &str) -> Result<Document, IoError> {
    parse_in(text, source, None)
}

/// [`parse`] for a project file in the folder `dir`, against which a relative mesh source is
/// resolved. Meshes that cannot be loaded leave a warning in the document, not an error: the
/// project opens without them and keeps the reference.
fn parse_in(text: &str, source: &str, dir: Option<&Path>) -> Result<Document, IoError> {
    let err = |m: String| IoError::new(source, m);
    let file: ProjectFile = serde_json::from_str(text)
        .map_err(|e| err(format!("line {}, column {}: {e}", e.line(), e.column())))?;
    if file.format != "ossa" {
        return Err(err(format!(
            "\"format\" is \"{}\", expected \"ossa\"",
            file.format
        )));
    }
    let skeleton = Skeleton::with_effectors(file.skeleton.bones, &file.skeleton.effectors)
        .map_err(|e| err(format!("skeleton: {e}")))?;
    let mut doc = Document::new(&file.name, skeleton);
    if let Some(pose) = &file.pose {
        super::pose::apply_json(&doc.skeleton, pose, &mut doc.pose)
            .map_err(|m| err(format!("pose: {m}")))?;
    }
    for name in &file.pins {
        let bone = doc
            .skeleton
            .bone_index(name)
            .ok_or_else(|| err(format!("pins: no bone '{name}'")))?;
        doc.pins.push(bone);
    }
    if let Some(clip) = file.clip {
        doc.clip = Some(
            clip.into_clip(&doc.skeleton)
                .map_err(|m| err(format!("clip: {m}")))?,
        );
    }
    if let Some(plants) = &file.plants {
        doc.plant_track =
            super::plants_file::to_track(plants, &doc).map_err(|m| err(format!("plants: {m}")))?;
    }
    if let Some(meshes) = &file.meshes {
        attach_meshes(&mut doc, meshes, dir);
    }
    // The saved pose is the one shown at the time of saving; the document opens at time 0, so
    // the animated coordinates show q(0) (unkeyed values of the others stay as saved).
    ossa_model::animation::show_time(&mut doc);
    super::project_posing::read_posing(&mut doc, &file.ik_targets, &file.poses).map_err(err)?;
    super::project_posing::read_limb_poles(&mut doc, &file.limb_poles).map_err(err)?;
    Ok(doc)
}

/// Why a project's meshes could not be loaded from their source.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum MeshesError {
    /// The source names no built-in rig, or its file cannot be read.
    #[error("{0}")]
    Unreadable(String),
    /// The source is a file of a format without meshes.
    #[error("'.{0}' files hold no meshes (expected .gltf, .glb or .fbx)")]
    NotGltf(String),
    /// The file's skeleton has another number of bones.
    #[error("its skeleton has {there} bones, the project's {here}")]
    BoneCount {
        /// Bones in the file.
        there: usize,
        /// Bones in the project.
        here: usize,
    },
    /// The file's skeleton has another bone at some place.
    #[error("its skeleton has bone '{there}' where the project has '{here}'")]
    BoneName {
        /// The file's bone.
        there: String,
        /// The project's bone at the same index.
        here: String,
    },
}

/// The meshes, the imported animations and the axes and unit of a document's source.
type MeshesAndAnimations = (
    Vec<SkinnedMesh>,
    Vec<ossa_model::animation::imported::ImportedAnimation>,
    Option<ossa_model::space::FileSpace>,
);

/// Loads the meshes (and imported animations) `meshes` names into `doc`, or explains in a
/// warning why not.
fn attach_meshes(doc: &mut Document, meshes: &MeshesFile, dir: Option<&Path>) {
    let source = resolve_source(&meshes.source, dir);
    let spec = source
        .as_ref()
        .map_or_else(|_| meshes.source.clone(), Source::to_string);
    let loaded = match source {
        Ok(Source::Builtin(rig)) => Ok((
            ossa_model::body::for_rig_noting(rig, &doc.skeleton, &mut doc.warnings),
            Vec::new(),
            None,
        )),
        Ok(Source::File(path)) => load_meshes_from(&path, &doc.skeleton, &mut doc.warnings),
        Err(e) => Err(MeshesError::Unreadable(e.message)),
    };
    match loaded {
        Ok((mut found, animations, space)) => {
            for (mesh, &method) in found.iter_mut().zip(&meshes.methods) {
                mesh.method = method;
            }
            doc.meshes = found;
            doc.animations = animations;
            doc.space = space;
        }
        Err(why) => doc.warnings.push(format!(
            "meshes not loaded from '{spec}': {why}; the project opened without them"
        )),
    }
    doc.mesh_source = Some(spec);
}

/// The meshes and animations of the glTF or FBX file at `path`, if its skeleton is `skeleton` (the same
/// bones, by name, in the same order: mesh joints refer to bones by index).
fn load_meshes_from(
    path: &Path,
    skeleton: &Skeleton,
    warnings: &mut Vec<String>,
) -> Result<MeshesAndAnimations, MeshesError> {
    let ext = super::extension_of(path);
    let source = match ext.as_str() {
        "gltf" | "glb" => super::gltf::load(path),
        #[cfg(not(target_arch = "wasm32"))]
        "fbx" => super::fbx::load(path),
        _ => return Err(MeshesError::NotGltf(ext)),
    };
    let source = source.map_err(|e| MeshesError::Unreadable(e.message))?;
    let (there, here) = (source.skeleton.bones(), skeleton.bones());
    if there.len() != here.len() {
        return Err(MeshesError::BoneCount {
            there: there.len(),
            here: here.len(),
        });
    }
    if let Some((a, b)) = there.iter().zip(here).find(|(a, b)| a.name != b.name) {
        return Err(MeshesError::BoneName {
            there: a.name.clone(),
            here: b.name.clone(),
        });
    }
    warnings.extend(source.warnings);
    Ok((source.meshes, source.animations, source.space))
}

/// The mesh source `source` as stored, to load: built-in rigs as they are, relative paths from
/// `dir` (absolute).
fn resolve_source(source: &str, dir: Option<&Path>) -> Result<Source, IoError> {
    Ok(match Source::parse(source)? {
        Source::File(path) if !path.is_absolute() => {
            let joined = dir.map_or_else(|| path.clone(), |d| d.join(&path));
            Source::File(std::path::absolute(&joined).unwrap_or(joined))
        }
        resolved => resolved,
    })
}

/// `source` as the project file in the folder `dir` stores it: relative when it is a file
/// inside `dir`, so that the folder can move as a whole.
fn relative_source(source: &str, dir: &Path) -> String {
    // (`Path::new("x.ossa").parent()` is the empty path: the working directory.)
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let (Ok(dir), Ok(Source::File(path))) = (std::path::absolute(dir), Source::parse(source))
    else {
        return source.to_string();
    };
    match path.strip_prefix(&dir) {
        Ok(inside) => PathBuf::from(inside).display().to_string(),
        Err(_) => source.to_string(),
    }
}

/// Loads a project file from disk.
pub fn load(path: &Path) -> Result<Document, IoError> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(&source, format!("cannot read: {e}")))?;
    let mut doc = parse_in(&text, &source, path.parent())?;
    if doc.name.is_empty() {
        doc.name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("untitled")
            .to_string();
    }
    Ok(doc)
}

/// Writes `contents` to `path` atomically: a temporary file beside it, then a rename, so that a
/// crash never leaves a half-written file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), IoError> {
    let source = path.display().to_string();
    let file_name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = path.with_file_name(format!(".{file_name}.tmp{}", std::process::id()));
    let result = std::fs::write(&tmp, contents).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(IoError::new(source, format!("cannot write: {e}")));
    }
    Ok(())
}

/// Saves `doc` to `path` atomically. A clip longer than the loaders accept
/// ([`MAX_FRAMES`](ossa_model::animation::MAX_FRAMES)) is refused and nothing is written: ossa
/// never writes a project it would refuse to open.
pub fn save(doc: &Document, path: &Path) -> Result<(), IoError> {
    if let Some(Err(e)) = doc
        .clip
        .as_ref()
        .map(ossa_model::animation::Clip::frame_count)
    {
        return Err(IoError::new(
            path.display().to_string(),
            format!("clip: {e}"),
        ));
    }
    let mut file = to_file(doc);
    if let (Some(meshes), Some(dir)) = (&mut file.meshes, path.parent()) {
        meshes.source = relative_source(&meshes.source, dir);
    }
    write_atomic(path, to_text(&file).as_bytes())
}
