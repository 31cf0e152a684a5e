//! Skinning: bind-pose mesh → posed world-space positions and normals.
//!
//! Per frame, a palette `world_from_mesh[j] = world_from_bone[bone(j)] · bone_from_mesh[j]` is
//! computed once per skin joint; then every vertex blends its joints' palette entries:
//! - **LBS** (linear blend skinning) averages the matrices: `v' = (Σ wᵢ Mᵢ) v`; normals use the
//!   cofactor of the blended linear part (exact for any invertible blend, including scale).
//! - **DQS** (dual-quaternion skinning, Kavan et al. 2007) averages unit dual quaternions, each
//!   flipped into the hemisphere of the vertex's first (heaviest) influence, and normalizes, so a
//!   blend of rotations stays a rotation (no candy-wrapper collapse); scale and shear, split off
//!   each palette entry, are blended linearly first.
//!
//! [`Skinner`] owns the output buffers and the palettes; after the first frame it allocates
//! nothing. Above [`PARALLEL_MIN_VERTICES`] the vertices are split into chunks run by rayon
//! (feature `parallel`, on by default; off, as in the web build, every mesh is skinned serially).
//! Inside, each method has its module (`lbs`, `dqs`: what it derives from the palette, its job
//! and its dispatch), over vertex loops that exist three times (`kernels`): portable glam code,
//! AVX2 + FMA intrinsics and AVX-512 intrinsics, the widest the CPU runs picked at run time
//! ([`Kernels`]); tests hold them to the same results.

use glam::{Affine3A, Mat3A, Vec3, Vec3A};
#[cfg(feature = "parallel")]
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::mesh::SkinnedMesh;

mod dqs;
mod kernels;
mod lbs;

pub use kernels::Kernels;
use kernels::{Cpu, OutputChunk, Vertices};

/// Meshes with at least this many vertices are skinned in parallel chunks.
pub const PARALLEL_MIN_VERTICES: usize = 16_384;

/// Vertices per parallel work item.
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const CHUNK_VERTICES: usize = 4096;

/// Palette entries whose scale/shear part differs from identity by less than this are rigid.
const RIGID_TOLERANCE: f32 = 1e-4;

/// How skinned vertices blend their joints.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SkinningMethod {
    /// Linear blend skinning.
    #[default]
    Lbs,
    /// Dual-quaternion skinning.
    Dqs,
}

impl SkinningMethod {
    /// Parses `lbs` or `dqs` (any case).
    pub fn parse(text: &str) -> Option<SkinningMethod> {
        match text.to_ascii_lowercase().as_str() {
            "lbs" => Some(SkinningMethod::Lbs),
            "dqs" => Some(SkinningMethod::Dqs),
            _ => None,
        }
    }

    /// `lbs` or `dqs`.
    pub fn name(self) -> &'static str {
        match self {
            SkinningMethod::Lbs => "lbs",
            SkinningMethod::Dqs => "dqs",
        }
    }
}

/// Why a mesh cannot be skinned with the given bone transforms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkinningError {
    /// `world_from_bone` is shorter than the mesh's bone indices require.
    #[error("mesh '{mesh}' uses bone {bone}, but only {bones} bone transforms were given")]
    MissingBone {
        /// The mesh.
        mesh: String,
        /// The largest bone index the mesh uses.
        bone: usize,
        /// Transforms given.
        bones: usize,
    },
}

/// The cofactor matrix `det(L)·L⁻ᵀ` of `L`: it maps normals the way `L` maps surfaces.
#[inline(always)]
fn cofactor(x: Vec3A, y: Vec3A, z: Vec3A) -> Mat3A {
    Mat3A::from_cols(y.cross(z), z.cross(x), x.cross(y))
}

/// Reusable skinning state: output buffers (`positions`, `normals`, world space, in the mesh's
/// vertex order) and per-joint scratch. One per displayed mesh; reuse it every frame.
#[derive(Clone, Debug, Default)]
pub struct Skinner {
    /// Skinned vertex positions, world space.
    pub positions: Vec<Vec3>,
    /// Skinned unit normals, world space.
    pub normals: Vec<Vec3>,
    /// The vertex loops in use.
    kernels: Kernels,
    /// `world_from_mesh` per skin joint, this frame.
    palette: Vec<Affine3A>,
    /// What LBS derives from the palette.
    lbs: lbs::LbsPalettes,
    /// What DQS derives from the palette.
    dqs: dqs::DqsPalettes,
}

impl Skinner {
    /// An empty skinner with the fastest kernels this CPU runs (buffers grow on the first update).
    pub fn new() -> Skinner {
        Skinner::default()
    }

    /// Switches to `kernels`; returns `false` (and keeps the current ones) when this CPU cannot run them.
    pub fn set_kernels(&mut self, kernels: Kernels) -> bool {
        let ok = kernels.available();
        if ok {
            self.kernels = kernels;
        }
        ok
    }

    /// The kernels in use.
    pub fn kernels(&self) -> Kernels {
        self.kernels
    }

    /// Skins `mesh` with its own method (see [`Skinner::update`]).
    pub fn update_mesh(
        &mut self,
        mesh: &SkinnedMesh,
        world_from_bone: &[Affine3A],
    ) -> Result<(), SkinningError> {
        self.update(mesh, world_from_bone, mesh.method)
    }

    /// Skins `mesh` for the bone transforms `world_from_bone` (from FK) with `method`, writing
    /// `self.positions` and `self.normals`. Allocates only when the mesh grew since last time.
    pub fn update(
        &mut self,
        mesh: &SkinnedMesh,
        world_from_bone: &[Affine3A],
        method: SkinningMethod,
    ) -> Result<(), SkinningError> {
        let bone = mesh.max_bone();
        if bone >= world_from_bone.len() {
            return Err(SkinningError::MissingBone {
                mesh: mesh.name.clone(),
                bone,
                bones: world_from_bone.len(),
            });
        }
        let skin = mesh.skin();
        self.palette.clear();
        self.palette.extend(
            skin.bones
                .iter()
                .zip(&skin.bone_from_mesh)
                .map(|(&b, m)| world_from_bone[b] * *m),
        );
        let n = mesh.vertex_count();
        self.positions.resize(n, Vec3::ZERO);
        self.normals.resize(n, Vec3::ZERO);
        let vertices = Vertices {
            positions: mesh.positions(),
            normals: mesh.normals(),
            joints: mesh.influences().joints(),
            weights: mesh.influences().weights(),
            per_vertex: mesh.influences().per_vertex(),
            joints_below: skin.bones.len(),
        };
        let cpu = self.kernels.resolve().unwrap_or(Cpu::Portable);
        let (positions, normals) = (&mut self.positions, &mut self.normals);
        match method {
            SkinningMethod::Lbs => {
                let job = self.lbs.job(vertices, &self.palette);
                run_chunks(positions, normals, |chunk| job.run(cpu, chunk));
            }
            SkinningMethod::Dqs => {
                let job = self.dqs.job(cpu, vertices, &self.palette);
                run_chunks(positions, normals, |chunk| job.run(cpu, chunk));
            }
        }
        Ok(())
    }
}

/// Runs `kernel` over the whole output, one [`OutputChunk`] at a time: in parallel chunks for
/// large meshes, else in one.
fn run_chunks(positions: &mut [Vec3], normals: &mut [Vec3], kernel: impl Fn(OutputChunk) + Sync) {
    #[cfg(feature = "parallel")]
    if positions.len() >= PARALLEL_MIN_VERTICES && rayon::current_num_threads() > 1 {
        positions
            .par_chunks_mut(CHUNK_VERTICES)
            .zip(normals.par_chunks_mut(CHUNK_VERTICES))
            .enumerate()
            .for_each(|(c, (positions, normals))| {
                kernel(OutputChunk {
                    first: c * CHUNK_VERTICES,
                    positions,
                    normals,
                })
            });
        return;
    }
    kernel(OutputChunk {
        first: 0,
        positions,
        normals,
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_parse() {
        assert_eq!(SkinningMethod::parse("DQS"), Some(SkinningMethod::Dqs));
        assert_eq!(
            SkinningMethod::parse("lbs").map(SkinningMethod::name),
            Some("lbs")
        );
        assert_eq!(SkinningMethod::parse("linear"), None);
    }
}
