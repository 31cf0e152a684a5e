//! The FK loop in AVX2 + FMA intrinsics (x86_64), chosen at run time on CPUs that have both.
//!
//! The products are those of the portable loop, but `parent_from_bone = [R(q) | c]` is never
//! built as a matrix: with `q = (u, w)` of squared length `n²`,
//! `R = I + (2/n²)(w [u]× + [u]×²)`, so `W·R = W + (2/n²)(w A + A [u]×)` with `A = W [u]×`,
//! whose columns are two fused multiply-adds each. A quaternion bone then costs about a third of
//! the instructions of building `R` and multiplying two matrices, and needs no square root.

use std::arch::x86_64::*;
use std::ops::Range;

use glam::{Affine3A, Vec3, Vec3A};

use super::runtime::Kernel;
use crate::skeleton::Skeleton;

/// Proof that this CPU runs AVX2 and FMA: only [`Avx2Fma::detect`] makes one.
#[derive(Copy, Clone, Debug)]
pub(super) struct Avx2Fma(());

impl Avx2Fma {
    /// `Some` when the CPU has AVX2 and FMA.
    pub(super) fn detect() -> Option<Avx2Fma> {
        (is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")).then_some(Avx2Fma(()))
    }

    /// [`super::forward_range`] for the bones `bones` (lengths already checked).
    pub(super) fn forward_range(
        self,
        skeleton: &Skeleton,
        q: &[f64],
        world_from_root: Affine3A,
        world_from_bone: &mut [Affine3A],
        bones: Range<usize>,
    ) {
        // SAFETY: `self` exists only when the CPU runs AVX2 and FMA (see `detect`).
        unsafe { forward_kernel(skeleton, q, world_from_root, world_from_bone, bones) }
    }
}

/// The four columns of an affine transform.
type Columns = [__m128; 4];

#[inline]
#[target_feature(enable = "avx2,fma")]
fn load(m: &Affine3A) -> Columns {
    let p = (m as *const Affine3A).cast::<f32>();
    // SAFETY: `Affine3A` is four 16-byte-aligned `Vec3A` columns (16 floats).
    unsafe {
        [
            _mm_load_ps(p),
            _mm_load_ps(p.add(4)),
            _mm_load_ps(p.add(8)),
            _mm_load_ps(p.add(12)),
        ]
    }
}

#[inline]
#[target_feature(enable = "avx2,fma")]
fn store(m: &mut Affine3A, [x, y, z, t]: Columns) {
    let p = (m as *mut Affine3A).cast::<f32>();
    // SAFETY: as in `load`.
    unsafe {
        _mm_store_ps(p, x);
        _mm_store_ps(p.add(4), y);
        _mm_store_ps(p.add(8), z);
        _mm_store_ps(p.add(12), t);
    }
}

/// `W.t + W·c`: where the joint center `c` lands.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn place(w: &Columns, c: &Vec3A) -> __m128 {
    let [wx, wy, wz, wt] = *w;
    let t = _mm_fmadd_ps(wz, _mm_set1_ps(c.z), wt);
    _mm_fmadd_ps(wx, _mm_set1_ps(c.x), _mm_fmadd_ps(wy, _mm_set1_ps(c.y), t))
}

/// `W · [R | c]` for `R` the rotation of the quaternion with vector part `(ux, uy, uz)` and
/// scalar part `qw` (each broadcast to all lanes) and `scale = 2/|q|²` (broadcast).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn rotate(w: &Columns, [ux, uy, uz, qw]: [__m128; 4], scale: __m128, c: &Vec3A) -> Columns {
    let [wx, wy, wz, _] = *w;
    // A = W [u]×: column j is W (u × e_j).
    let a0 = _mm_fmsub_ps(uz, wy, _mm_mul_ps(uy, wz));
    let a1 = _mm_fmsub_ps(ux, wz, _mm_mul_ps(uz, wx));
    let a2 = _mm_fmsub_ps(uy, wx, _mm_mul_ps(ux, wy));
    // B = A [u]×.
    let b0 = _mm_fmsub_ps(uz, a1, _mm_mul_ps(uy, a2));
    let b1 = _mm_fmsub_ps(ux, a2, _mm_mul_ps(uz, a0));
    let b2 = _mm_fmsub_ps(uy, a0, _mm_mul_ps(ux, a1));
    let column = |wj, aj, bj| _mm_fmadd_ps(scale, _mm_fmadd_ps(qw, aj, bj), wj);
    [
        column(wx, a0, b0),
        column(wy, a1, b1),
        column(wz, a2, b2),
        place(w, c),
    ]
}

/// See [`Avx2Fma::forward_range`].
#[target_feature(enable = "avx2,fma")]
fn forward_kernel(
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    world_from_bone: &mut [Affine3A],
    bones: Range<usize>,
) {
    let all = skeleton.bones();
    let runtime = skeleton.runtime();
    let root = load(&world_from_root);
    for i in bones {
        let rt = &runtime[i];
        let coords = &q[rt.dof_start as usize..rt.dof_end as usize];
        let w = match all[i].parent {
            Some(p) => load(&world_from_bone[p]),
            None => root,
        };
        let world = match rt.kernel {
            Kernel::Fixed => {
                let [wx, wy, wz, _] = w;
                [wx, wy, wz, place(&w, &rt.offset)]
            }
            Kernel::Hinge(axis) => {
                // (cos θ/2, a sin θ/2): already unit.
                let (s, c) = (0.5 * coords[0] as f32).sin_cos();
                let u = [axis.x * s, axis.y * s, axis.z * s, c].map(|v| _mm_set1_ps(v));
                rotate(&w, u, _mm_set1_ps(2.0), &rt.offset)
            }
            Kernel::BallQuaternion => {
                let wxyz: &[f64; 4] = coords.try_into().unwrap_or(&[1.0, 0.0, 0.0, 0.0]);
                // Two 128-bit conversions, not one 256-bit: a 256-bit instruction would leave the
                // upper register halves dirty (LLVM adds no `vzeroupper` for a memory operand),
                // and SSE code run afterwards, such as the portable `parent_from_bone`, slows
                // down several times.
                // SAFETY: four f64 in a row.
                let v = unsafe {
                    let p = wxyz.as_ptr();
                    _mm_movelh_ps(
                        _mm_cvtpd_ps(_mm_loadu_pd(p)),
                        _mm_cvtpd_ps(_mm_loadu_pd(p.add(2))),
                    )
                };
                let n2 = _mm_cvtss_f32(_mm_dp_ps::<0xF1>(v, v));
                // The identity where the chart's rule says so (see `joint::quat_f32`).
                if n2 > 1e-20 && n2.is_finite() {
                    let u = [
                        _mm_permute_ps::<0x55>(v),
                        _mm_permute_ps::<0xAA>(v),
                        _mm_permute_ps::<0xFF>(v),
                        _mm_permute_ps::<0x00>(v),
                    ];
                    rotate(&w, u, _mm_set1_ps(2.0 / n2), &rt.offset)
                } else {
                    let [wx, wy, wz, _] = w;
                    [wx, wy, wz, place(&w, &rt.offset)]
                }
            }
            Kernel::General => {
                let bone = &all[i];
                let (r, t) = bone.parent_rotation_translation(coords);
                let n2 = r.length_squared();
                if bone.scale == Vec3::ONE && n2 > 1e-20 && n2.is_finite() {
                    // `parent_from_bone` without building its matrix.
                    let u = [r.x, r.y, r.z, r.w].map(|v| _mm_set1_ps(v));
                    rotate(&w, u, _mm_set1_ps(2.0 / n2), &Vec3A::from(t))
                } else {
                    let world_from_parent = match bone.parent {
                        Some(p) => world_from_bone[p],
                        None => world_from_root,
                    };
                    let parent_from_bone =
                        Affine3A::from_scale_rotation_translation(bone.scale, r, t);
                    load(&(world_from_parent * parent_from_bone))
                }
            }
        };
        store(&mut world_from_bone[i], world);
    }
}
