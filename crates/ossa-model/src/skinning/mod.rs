//! Skinning: bind-pose mesh → posed world-space positions and normals.
//!
//! Per frame, a palette `world_from_mesh[j] = world_from_bone[bone(j)] · bone_from_mesh[j]` is
//! computed once per skin joint; then every vertex blends its joints' palette entries:
//! - **LBS** (linear blend skinning) averages the matrices: `v' = (Σ wᵢ Mᵢ) v`; normals use the
//!   cofactor of the blended linear part (exact for any invertible blend, including scale).
//! - **DQS** (dual-quaternion skinning, Kavan et al. 2007) averages unit dual quaternions, each
//!   flipped into the hemisphere of the vertex's first (heaviest) influence, and normalizes, so a
//!   blend of rotations stays a rotation (no candy-wrapper collapse). A palette entry that is not
//!   rigid is split as `M = T·R·U` (Gram–Schmidt: `R` a rotation, `U` upper-triangular scale and
//!   shear in mesh space); `U` is blended linearly first (`v_s = Σ wᵢ Uᵢ v`), then the rigid parts
//!   as dual quaternions. When every entry is rigid (the usual case) that step is skipped.
//!
//! [`Skinner`] owns the output buffers and the palette; after the first frame it allocates
//! nothing. Above [`PARALLEL_MIN_VERTICES`] the vertices are split into chunks run by rayon.
//! The vertex loops exist three times: portable glam code, AVX2 + FMA intrinsics and AVX-512
//! intrinsics, the widest the CPU runs picked at run time ([`Kernels`]); tests hold them to the
//! same results. For DQS the vectorized loops read, per frame, the palette moved into each
//! entry's hemisphere (for palettes up to 64 entries), so blending needs no dot products.

use glam::{Affine3A, Mat3A, Quat, Vec3, Vec3A, Vec4};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::mesh::SkinnedMesh;

/// Meshes with at least this many vertices are skinned in parallel chunks.
pub const PARALLEL_MIN_VERTICES: usize = 16_384;

/// Vertices per parallel work item.
const CHUNK_VERTICES: usize = 4096;

/// Palettes up to this many entries get, for every entry, a copy of the palette moved into its
/// hemisphere (DQS, vectorized loops; 64 entries make 128 KiB).
const ALIGNED_TABLE_MAX: usize = 64;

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

/// A rigid transform as a unit dual quaternion (`real` = rotation, `dual` = ½ t ⊗ real), both
/// stored as `Vec4` (x, y, z, w) so that blending is plain SIMD arithmetic.
#[derive(Copy, Clone, Debug, PartialEq)]
#[repr(C)]
struct DualQuat {
    real: Vec4,
    dual: Vec4,
}

impl DualQuat {
    fn from_rotation_translation(rotation: Quat, translation: Vec3A) -> DualQuat {
        let t = Quat::from_xyzw(translation.x, translation.y, translation.z, 0.0);
        DualQuat {
            real: Vec4::from(rotation),
            dual: Vec4::from(t * rotation) * 0.5,
        }
    }
}

/// `M = T·R·U`: the rotation `R` (a proper rotation, Gram–Schmidt on the first two columns) and
/// `U = Rᵀ L` (upper triangular) of an affine transform's linear part `L`. A singular `L` gives
/// `R = I`, `U = L`, which is still exact.
fn split_rigid(linear: Mat3A) -> (Quat, Mat3A) {
    let c0 = linear.x_axis;
    let c1 = linear.y_axis;
    let q0 = c0.normalize_or_zero();
    let q1 = (c1 - q0 * c1.dot(q0)).normalize_or_zero();
    if q0 == Vec3A::ZERO || q1 == Vec3A::ZERO || linear.determinant().abs() < 1e-12 {
        return (Quat::IDENTITY, linear);
    }
    let r = Mat3A::from_cols(q0, q1, q0.cross(q1));
    (Quat::from_mat3a(&r).normalize(), r.transpose() * linear)
}

/// The cofactor matrix `det(L)·L⁻ᵀ` of `L`: it maps normals the way `L` maps surfaces.
#[inline(always)]
fn cofactor(x: Vec3A, y: Vec3A, z: Vec3A) -> Mat3A {
    Mat3A::from_cols(y.cross(z), z.cross(x), x.cross(y))
}

/// Calls `kernel::<FLAG, K>(k, args)` (or `kernel::<K>(k, args)`) with the influence count as
/// the const `K` for the common counts, so that the inner loop is unrolled; other counts pass
/// `K = 0` (count read at run time).
macro_rules! with_k {
    ($k:expr, $kernel:ident $(::<$flag:tt>)? ($($arg:expr),*)) => {
        match $k {
            1 => $kernel::<$($flag,)? 1>(1, $($arg),*),
            2 => $kernel::<$($flag,)? 2>(2, $($arg),*),
            3 => $kernel::<$($flag,)? 3>(3, $($arg),*),
            4 => $kernel::<$($flag,)? 4>(4, $($arg),*),
            8 => $kernel::<$($flag,)? 8>(8, $($arg),*),
            k => $kernel::<$($flag,)? 0>(k, $($arg),*),
        }
    };
}

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;
mod portable;

/// Which implementation of the vertex loops runs.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Kernels {
    /// Plain glam (SSE2 on x86_64): runs on every CPU.
    Portable,
    /// AVX2 + FMA intrinsics, on x86_64 CPUs that have both.
    Avx2Fma,
    /// AVX-512 (F + VL) intrinsics, on x86_64 CPUs that have them (and AVX2 + FMA).
    Avx512,
}

impl Kernels {
    /// The fastest kernels this CPU runs.
    pub fn detect() -> Kernels {
        *Kernels::ALL
            .iter()
            .rev()
            .find(|k| k.available())
            .unwrap_or(&Kernels::Portable)
    }

    /// Every implementation, slowest first.
    pub const ALL: [Kernels; 3] = [Kernels::Portable, Kernels::Avx2Fma, Kernels::Avx512];

    /// Whether this CPU runs these kernels.
    pub fn available(self) -> bool {
        self.resolve().is_some()
    }

    /// `portable` or `avx2+fma`.
    pub fn name(self) -> &'static str {
        match self {
            Kernels::Portable => "portable",
            Kernels::Avx2Fma => "avx2+fma",
            Kernels::Avx512 => "avx-512",
        }
    }

    fn resolve(self) -> Option<Cpu> {
        match self {
            Kernels::Portable => Some(Cpu::Portable),
            #[cfg(target_arch = "x86_64")]
            Kernels::Avx2Fma => avx2::Avx2Fma::detect().map(Cpu::Avx2Fma),
            #[cfg(target_arch = "x86_64")]
            Kernels::Avx512 => avx512::Avx512::detect().map(Cpu::Avx512),
            #[cfg(not(target_arch = "x86_64"))]
            Kernels::Avx2Fma | Kernels::Avx512 => None,
        }
    }
}

impl Default for Kernels {
    fn default() -> Kernels {
        Kernels::detect()
    }
}

/// [`Kernels`] checked against this CPU: what the vertex loops dispatch on.
#[derive(Copy, Clone, Debug)]
enum Cpu {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2Fma(avx2::Avx2Fma),
    #[cfg(target_arch = "x86_64")]
    Avx512(avx512::Avx512),
}

impl Cpu {
    /// Whether the DQS loop reads the aligned palettes (the vectorized ones do).
    fn reads_aligned_table(self) -> bool {
        !matches!(self, Cpu::Portable)
    }

    /// LBS of one chunk; see [`portable::lbs`].
    fn lbs(
        self,
        input: &Input,
        palette: &[Affine3A],
        normal_palette: &[Affine3A],
        start: usize,
        out_p: &mut [Vec3],
        out_n: &mut [Vec3],
    ) {
        match self {
            Cpu::Portable => portable::lbs(input, palette, normal_palette, start, out_p, out_n),
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx2Fma(cpu) => cpu.lbs(input, palette, normal_palette, start, out_p, out_n),
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx512(cpu) => cpu.lbs(input, palette, normal_palette, start, out_p, out_n),
        }
    }

    /// DQS of one chunk; see [`portable::dqs`]. The AVX2 loop covers rigid palettes.
    #[allow(clippy::too_many_arguments)]
    fn dqs(
        self,
        input: &Input,
        dual: &[DualQuat],
        aligned: &[DualQuat],
        shear: &[Mat3A],
        shear_cofactor: &[Mat3A],
        start: usize,
        out_p: &mut [Vec3],
        out_n: &mut [Vec3],
    ) {
        match self {
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx2Fma(cpu) if shear.is_empty() => {
                cpu.dqs(input, dual, aligned, start, out_p, out_n)
            }
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx512(cpu) if shear.is_empty() => {
                cpu.dqs(input, dual, aligned, start, out_p, out_n)
            }
            _ => portable::dqs(input, dual, shear, shear_cofactor, start, out_p, out_n),
        }
    }
}

/// Reusable skinning state: output buffers (`positions`, `normals`, world space, in the mesh's
/// vertex order) and per-joint scratch. One per displayed mesh; reuse it every frame.
#[derive(Clone, Debug, Default)]
pub struct Skinner {
    /// Skinned vertex positions, world space.
    pub positions: Vec<Vec3>,
    /// Skinned unit normals, world space.
    pub normals: Vec<Vec3>,
    kernels: Kernels,
    palette: Vec<Affine3A>,
    normal_palette: Vec<Affine3A>,
    dual: Vec<DualQuat>,
    aligned: Vec<DualQuat>,
    shear: Vec<Mat3A>,
    shear_cofactor: Vec<Mat3A>,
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
        let input = Input {
            positions: mesh.positions(),
            normals: mesh.normals(),
            joints: mesh.influences().joints(),
            weights: mesh.influences().weights(),
            k: mesh.influences().per_vertex(),
            joints_below: skin.bones.len(),
        };
        let cpu = self.kernels.resolve().unwrap_or(Cpu::Portable);
        match method {
            SkinningMethod::Lbs => {
                // Normals follow the blended linear part when every entry is a rotation times a
                // uniform scale (the usual case); otherwise each entry's cofactor is blended.
                self.normal_palette.clear();
                if !self.palette.iter().all(|m| is_conformal(m.matrix3)) {
                    self.normal_palette.extend(self.palette.iter().map(|m| {
                        let l = m.matrix3;
                        Affine3A::from_mat3(cofactor(l.x_axis, l.y_axis, l.z_axis).into())
                    }));
                }
                let (palette, normal_palette) = (&self.palette[..], &self.normal_palette[..]);
                run_chunks(&mut self.positions, &mut self.normals, |start, p, n| {
                    cpu.lbs(&input, palette, normal_palette, start, p, n)
                });
            }
            SkinningMethod::Dqs => {
                self.dual.clear();
                self.shear.clear();
                self.shear_cofactor.clear();
                let mut rigid = true;
                for m in &self.palette {
                    let (rotation, shear) = split_rigid(m.matrix3);
                    rigid &= shear.abs_diff_eq(Mat3A::IDENTITY, RIGID_TOLERANCE);
                    self.dual
                        .push(DualQuat::from_rotation_translation(rotation, m.translation));
                    self.shear.push(shear);
                    self.shear_cofactor
                        .push(cofactor(shear.x_axis, shear.y_axis, shear.z_axis));
                }
                if rigid {
                    // Empty shear lists select the rigid loops.
                    self.shear.clear();
                    self.shear_cofactor.clear();
                }
                // Row `a`: the palette moved into entry `a`'s hemisphere, so that the vertex
                // loop blends without a dot product per influence (a few hundred dot products
                // and at most 128 KiB for a typical skin).
                self.aligned.clear();
                if rigid && cpu.reads_aligned_table() && self.dual.len() <= ALIGNED_TABLE_MAX {
                    let dual = &self.dual;
                    self.aligned.extend(dual.iter().flat_map(|a| {
                        dual.iter().map(move |b| {
                            if a.real.dot(b.real) < 0.0 {
                                DualQuat {
                                    real: -b.real,
                                    dual: -b.dual,
                                }
                            } else {
                                *b
                            }
                        })
                    }));
                }
                let (dual, aligned) = (&self.dual[..], &self.aligned[..]);
                let (shear, cof) = (&self.shear[..], &self.shear_cofactor[..]);
                run_chunks(&mut self.positions, &mut self.normals, |start, p, n| {
                    cpu.dqs(&input, dual, aligned, shear, cof, start, p, n)
                });
            }
        }
        Ok(())
    }
}

/// The mesh arrays a kernel reads.
#[derive(Clone, Copy)]
struct Input<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    joints: &'a [u16],
    weights: &'a [f32],
    k: usize,
    /// Every joint index is below this (the skin's joint count, validated by `SkinnedMesh`).
    joints_below: usize,
}

impl<'a> Input<'a> {
    /// The arrays of the vertices `start..start + len` (`k`: the influence count, as a kernel
    /// knows it).
    #[inline(always)]
    fn chunk(&self, k: usize, start: usize, len: usize) -> Input<'a> {
        let end = start + len;
        Input {
            positions: &self.positions[start..end],
            normals: &self.normals[start..end],
            joints: &self.joints[start * k..end * k],
            weights: &self.weights[start * k..end * k],
            k,
            joints_below: self.joints_below,
        }
    }
}

/// Runs `kernel(first_vertex, positions_chunk, normals_chunk)` over the whole output, in parallel
/// chunks for large meshes.
fn run_chunks(
    positions: &mut [Vec3],
    normals: &mut [Vec3],
    kernel: impl Fn(usize, &mut [Vec3], &mut [Vec3]) + Sync,
) {
    if positions.len() >= PARALLEL_MIN_VERTICES && rayon::current_num_threads() > 1 {
        positions
            .par_chunks_mut(CHUNK_VERTICES)
            .zip(normals.par_chunks_mut(CHUNK_VERTICES))
            .enumerate()
            .for_each(|(c, (p, n))| kernel(c * CHUNK_VERTICES, p, n));
    } else {
        kernel(0, positions, normals);
    }
}

/// Whether `l` is a rotation times a uniform scale (columns orthogonal and of equal length), so
/// that it maps normals like surfaces up to length.
fn is_conformal(l: Mat3A) -> bool {
    let (x, y, z) = (l.x_axis, l.y_axis, l.z_axis);
    let s = x.length_squared();
    let tol = RIGID_TOLERANCE * s;
    (y.length_squared() - s).abs() <= tol
        && (z.length_squared() - s).abs() <= tol
        && x.dot(y).abs() <= tol
        && y.dot(z).abs() <= tol
        && z.dot(x).abs() <= tol
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_rigid_reproduces_the_matrix() {
        let r = Quat::from_euler(glam::EulerRot::ZYX, 0.3, -1.1, 2.0);
        for l in [
            Mat3A::from_quat(r),
            Mat3A::from_quat(r) * Mat3A::from_diagonal(Vec3::new(2.0, 0.5, 3.0)),
            Mat3A::from_quat(r) * Mat3A::from_diagonal(Vec3::new(-1.0, 1.0, 1.0)),
            Mat3A::from_cols(Vec3A::X, Vec3A::new(0.4, 1.0, 0.0), Vec3A::Z),
            Mat3A::ZERO,
        ] {
            let (q, u) = split_rigid(l);
            assert!((Mat3A::from_quat(q) * u).abs_diff_eq(l, 1e-5), "{l:?}");
            assert!(Mat3A::from_quat(q).determinant() > 0.0);
        }
        let (q, u) = split_rigid(Mat3A::from_quat(r));
        assert!(q.abs_diff_eq(r, 1e-6) || q.abs_diff_eq(-r, 1e-6));
        assert!(u.abs_diff_eq(Mat3A::IDENTITY, 1e-6));
    }

    #[test]
    fn dual_quaternion_moves_points_like_the_matrix() {
        let r = Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 1.3);
        let t = Vec3A::new(0.5, -2.0, 4.0);
        let dq = DualQuat::from_rotation_translation(r, t);
        let rv = Vec3A::from(dq.real.truncate());
        let dv = Vec3A::from(dq.dual.truncate());
        let back = (dv * dq.real.w - rv * dq.dual.w + rv.cross(dv)) * 2.0;
        assert!((back - t).length() < 1e-5, "{back:?}");
    }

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
