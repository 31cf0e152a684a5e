//! Scaling a whole document ([`scaled`]): every length times a factor, refused when the result
//! is not a usable size.

use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::mesh::{Geometry, SkinnedMesh};
use ossa_model::skeleton::{Bone, Skeleton};

/// Smallest largest-length a scaled skeleton may have (world units).
pub const MIN_SIZE: f64 = 1e-9;

/// Largest length a scaled skeleton may have (world units).
pub const MAX_SIZE: f64 = 1e9;

/// Why a document could not be scaled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScaleError {
    /// The factor, or the size it gives the skeleton, is not a usable size.
    #[error(
        "{factor:e} is not a usable scale: {why} (scaled lengths must stay between {MIN_SIZE:e} and {MAX_SIZE:e})"
    )]
    Factor {
        /// The factor given.
        factor: f64,
        /// What it would do.
        why: String,
    },
    /// The scaled skeleton is invalid.
    #[error("{0}")]
    Skeleton(#[from] ossa_model::skeleton::SkeletonError),
    /// A scaled mesh is invalid.
    #[error("mesh '{name}': {source}")]
    Mesh {
        /// The mesh's name.
        name: String,
        /// What is wrong with it.
        source: ossa_model::mesh::MeshError,
    },
}

/// `doc` with every length multiplied by `factor`: joint centers, tails, translation coordinates
/// (rest, pose, curves), slider limits, mesh positions and bind matrices.
/// Refused with [`ScaleError::Factor`] when `factor` is not a positive finite number whose
/// single-precision value is normal, or when the skeleton's largest length (offsets, tails)
/// would leave [[`MIN_SIZE`], [`MAX_SIZE`]] (`--scale 1e-320` collapsed a model to a point).
pub fn scaled(doc: &Document, factor: f64) -> Result<Document, ScaleError> {
    check_factor(doc, factor)?;
    let f = factor as f32;
    let layout = doc.skeleton.layout();
    let is_length = |d: usize| layout.dofs()[d].kind == ossa_model::joint::DofKind::Translation;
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

/// Refuses a factor that is not a usable size for `doc` (see [`scaled`]).
fn check_factor(doc: &Document, factor: f64) -> Result<(), ScaleError> {
    let refuse = |why: String| Err(ScaleError::Factor { factor, why });
    if !(factor > 0.0 && factor.is_finite()) {
        return refuse("not a positive finite number".into());
    }
    if !(factor as f32).is_normal() {
        return refuse(format!(
            "it is {} in single precision, the precision of lengths",
            factor as f32
        ));
    }
    let extent = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| f64::from(b.offset.length().max(b.tail.length())))
        .fold(0.0, f64::max);
    let size = extent * factor;
    if extent > 0.0 && !(MIN_SIZE..=MAX_SIZE).contains(&size) {
        return refuse(format!(
            "the skeleton's largest length {extent:e} would become {size:e}"
        ));
    }
    Ok(())
}
