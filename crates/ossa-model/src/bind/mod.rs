//! Automatic skinning weights: binding a mesh to a skeleton.
//!
//! Two methods ([`BindMethod`]): **bone heat** (Baran and Popović 2007, Blender's "Automatic
//! Weights", [`heat`]) on the robust Laplacian of Sharp and Crane 2020 ([`laplacian`]), so that
//! meshes with several pieces, holes and non-manifold edges bind; and **envelopes** (distance to
//! bone capsules, [`envelope`]). Coincident vertices are welded first ([`weld`]), so a triangle
//! soup binds like the welded mesh; weights are computed per welded vertex and copied back.
//!
//! The API is job-shaped (as ozz-animation's jobs): a [`BindJob`] holds the bind-pose geometry,
//! the bone segments ([`BoneSegment`]) and the [`BindOptions`]; [`BindJob::validate`] checks it
//! and [`BindJob::run`] returns [`Influences`] (joint k = segment k; at most `max_influences`
//! per vertex, non-negative, summing to 1) and the vertices no bone reached. Those still get
//! weights — their nearest bone — never none. [`rebind`] does this for a whole
//! [`SkinnedMesh`](crate::mesh::SkinnedMesh) and returns it skinned to the new joints;
//! [`bind_document`] does it for every mesh of a document (`ossa bind`).

pub mod bones;
mod collect;
mod document;
pub mod envelope;
#[cfg(not(target_arch = "wasm32"))]
pub mod heat;
pub mod intrinsic;
pub mod laplacian;
mod rebind;
pub mod tufted;
pub mod weld;

pub use bones::BoneSegment;
pub use document::{BindReport, bind_document};
pub use rebind::{BindTarget, Rebound, deform_bones, rebind};

use glam::Vec3;

use crate::mesh::Influences;

/// The most influences per vertex a bind may ask for.
pub const MAX_INFLUENCES: usize = 16;

/// How weights are computed from the geometry.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum BindMethod {
    /// Bone-heat diffusion over the surface (native builds).
    #[default]
    Heat,
    /// Distance to bone capsules.
    Envelope,
}

impl BindMethod {
    /// Parses `heat` or `envelope` (any case).
    pub fn parse(text: &str) -> Option<BindMethod> {
        match text.to_ascii_lowercase().as_str() {
            "heat" => Some(BindMethod::Heat),
            "envelope" => Some(BindMethod::Envelope),
            _ => None,
        }
    }

    /// `heat` or `envelope`.
    pub fn name(self) -> &'static str {
        match self {
            BindMethod::Heat => "heat",
            BindMethod::Envelope => "envelope",
        }
    }
}

/// The choices of a bind.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BindOptions {
    /// The weighting method.
    pub method: BindMethod,
    /// At most this many bones per vertex (1 to [`MAX_INFLUENCES`]; glTF's JOINTS_0 holds 4).
    pub max_influences: usize,
    /// Bone heat's `c` in `H_ii = c / d(i)²` (positive, finite; default [`DEFAULT_HEAT_CONSTANT`]).
    pub heat_constant: f64,
}

/// The default heat constant `c` of `H_ii = c / d(i)²`. Baran and Popović use 1; 2 binds the
/// shared models closer to their artists' weights (mean / 95th-percentile vertex error over
/// their animations, relative to the model size: Fox 0.756% / 2.53% at c = 1, 0.656% / 2.44%
/// at c = 2; RiggedSimple 0.683% / 1.51% and 0.130% / 0.42%), a stiffer pull towards the
/// nearest bone that sharpens joints. [`BindOptions::heat_constant`] sets it.
pub const DEFAULT_HEAT_CONSTANT: f64 = 2.0;

impl Default for BindOptions {
    fn default() -> BindOptions {
        BindOptions {
            method: BindMethod::Heat,
            max_influences: 4,
            heat_constant: DEFAULT_HEAT_CONSTANT,
        }
    }
}

/// Why a bind cannot be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    /// No bones to bind to.
    #[error("there are no bones to bind to")]
    NoBones,
    /// More bones than a skin's u16 joint slots can name.
    #[error("{0} bones is more than the 65536 a skin may have")]
    TooManyBones(usize),
    /// `max_influences` outside 1..=MAX_INFLUENCES.
    #[error("--max-influences {0} is out of range (1 to {MAX_INFLUENCES})")]
    MaxInfluences(usize),
    /// The heat constant is not a positive finite number.
    #[error("the heat constant {0} is not a positive number")]
    HeatConstant(f64),
    /// A position or bone point is NaN or infinite.
    #[error("{0} is not finite")]
    NotFinite(String),
    /// The indices do not make whole triangles of existing vertices.
    #[error("the triangles are malformed: {0}")]
    Triangles(String),
    /// A bone index is not a bone of the skeleton.
    #[error("bone {bone} is not in the skeleton ({bones} bones)")]
    UnknownBone {
        /// The bad index.
        bone: usize,
        /// The skeleton's bone count.
        bones: usize,
    },
    /// The linear solver failed (it should not: the heat system is positive definite).
    #[error("the heat system could not be solved: {0}")]
    Solver(String),
    /// Heat weights need the sparse solver, which the web build leaves out.
    #[error("heat weights are not available in this build; use envelope")]
    HeatUnavailable,
    /// The rebound mesh failed validation.
    #[error("the bound mesh is invalid: {0}")]
    Mesh(#[from] crate::mesh::MeshError),
}

/// A bind of one mesh: bind-pose positions and triangles (in the space the segments are in),
/// the bones as segments (joint k of the result is `segments[k]`), and the options.
#[derive(Copy, Clone, Debug)]
pub struct BindJob<'a> {
    /// Vertex positions at the bind pose.
    pub positions: &'a [Vec3],
    /// Triangles, three vertex indices each.
    pub indices: &'a [u32],
    /// The bones at the bind pose.
    pub segments: &'a [BoneSegment],
    /// Method and influence limit.
    pub options: BindOptions,
}

/// What a bind computed.
#[derive(Clone, Debug, PartialEq)]
pub struct BindOutput {
    /// Per-vertex influences; joint k is `segments[k]` of the job.
    pub influences: Influences,
    /// Vertices no bone reached (outside every envelope, or on no triangle for heat), sorted;
    /// they are bound to their nearest bone.
    pub unbound: Vec<usize>,
}

impl BindJob<'_> {
    /// Checks the job: at least one and at most 65536 bones, 1 ≤ `max_influences` ≤
    /// [`MAX_INFLUENCES`], a positive heat constant, finite numbers, whole triangles of existing vertices.
    pub fn validate(&self) -> Result<&Self, BindError> {
        let bones = self.segments.len();
        if bones == 0 {
            return Err(BindError::NoBones);
        }
        if bones > usize::from(u16::MAX) + 1 {
            return Err(BindError::TooManyBones(bones));
        }
        let k = self.options.max_influences;
        if !(1..=MAX_INFLUENCES).contains(&k) {
            return Err(BindError::MaxInfluences(k));
        }
        let c = self.options.heat_constant;
        if !(c.is_finite() && c > 0.0) {
            return Err(BindError::HeatConstant(c));
        }
        if let Some(v) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(BindError::NotFinite(format!("the position of vertex {v}")));
        }
        if let Some(s) = self
            .segments
            .iter()
            .find(|s| !(s.head.is_finite() && s.tail.is_finite()))
        {
            return Err(BindError::NotFinite(format!("bone {}", s.bone)));
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(BindError::Triangles(format!(
                "{} indices",
                self.indices.len()
            )));
        }
        let n = self.positions.len();
        if let Some(i) = self.indices.iter().position(|&i| i as usize >= n) {
            return Err(BindError::Triangles(format!(
                "index {i} is {}, but there are {n} vertices",
                self.indices[i]
            )));
        }
        Ok(self)
    }

    /// Computes the weights (validating first).
    pub fn run(&self) -> Result<BindOutput, BindError> {
        self.validate()?;
        collect::run(self)
    }
}
