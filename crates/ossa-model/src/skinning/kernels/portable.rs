//! The vertex loops in plain glam: SSE2 on x86_64, scalar elsewhere. They run on every CPU and
//! are the reference the [`super::avx2`] and [`super::avx512`] loops are tested against.

use glam::{Vec3, Vec3A, Vec4};

use super::OutputChunk;
use crate::skinning::dqs::DqsJob;
use crate::skinning::lbs::LbsJob;

/// Linear blend skinning of the vertices of `out`; a non-empty `job.normal_palette` (per-entry
/// cofactors) blends normals separately.
pub(in crate::skinning) fn lbs(job: &LbsJob, out: OutputChunk) {
    let k = job.vertices.per_vertex;
    if job.normal_palette.is_empty() {
        with_k!(k, lbs_kernel::<false>(job, out))
    } else {
        with_k!(k, lbs_kernel::<true>(job, out))
    }
}

/// Dual-quaternion skinning of the vertices of `out`; non-empty `job.shear` and
/// `job.shear_cofactor` blend the per-joint scale/shear first (`job.aligned` is not read).
pub(in crate::skinning) fn dqs(job: &DqsJob, out: OutputChunk) {
    let k = job.vertices.per_vertex;
    if job.shear.is_empty() {
        with_k!(k, dqs_kernel::<false>(job, out))
    } else {
        with_k!(k, dqs_kernel::<true>(job, out))
    }
}

/// `1/√x` for `x > 0` to about 1e-7 relative: the SSE estimate refined by one Newton step
/// (several times cheaper than a square root and a division).
#[inline(always)]
fn inverse_sqrt(x: f32) -> f32 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_cvtss_f32, _mm_rsqrt_ss, _mm_set_ss};
        // SAFETY: SSE is part of the x86_64 baseline, so these intrinsics are always available.
        let y = unsafe { _mm_cvtss_f32(_mm_rsqrt_ss(_mm_set_ss(x))) };
        y * (1.5 - 0.5 * x * y * y)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        1.0 / x.sqrt()
    }
}

/// `v / |v|`, and zero for a zero vector.
#[inline(always)]
fn normalize_fast(v: Vec3A) -> Vec3A {
    v * inverse_sqrt(v.length_squared().max(1e-30))
}

/// Linear blend skinning of the vertices of `out`; with `COFACTOR`, normals blend
/// `job.normal_palette` (per-entry cofactors) instead of using the blended matrix.
#[inline(always)]
fn lbs_kernel<const COFACTOR: bool, const K: usize>(k: usize, job: &LbsJob, out: OutputChunk) {
    let k = if K == 0 { k } else { K };
    let (palette, normal_palette) = (job.palette, job.normal_palette);
    let (v, out_p, out_n) = out.with_input(&job.vertices, k);
    let (joints, weights) = (v.joints.chunks_exact(k), v.weights.chunks_exact(k));
    let vertices = v.positions.iter().zip(v.normals);
    for ((((p, n), (js, ws)), op), on) in vertices
        .zip(joints.zip(weights))
        .zip(out_p.iter_mut())
        .zip(out_n.iter_mut())
    {
        // The first influence initializes the sums (adding to zero would cost an add each).
        let (m, w) = (&palette[usize::from(js[0])], ws[0]);
        let (mut x, mut y, mut z) = (
            m.matrix3.x_axis * w,
            m.matrix3.y_axis * w,
            m.matrix3.z_axis * w,
        );
        let mut t = m.translation * w;
        let (mut nx, mut ny, mut nz) = (Vec3A::ZERO, Vec3A::ZERO, Vec3A::ZERO);
        if COFACTOR {
            let c = &normal_palette[usize::from(js[0])].matrix3;
            (nx, ny, nz) = (c.x_axis * w, c.y_axis * w, c.z_axis * w);
        }
        for s in 1..k {
            let j = usize::from(js[s]);
            let m = &palette[j];
            let w = ws[s];
            x += m.matrix3.x_axis * w;
            y += m.matrix3.y_axis * w;
            z += m.matrix3.z_axis * w;
            t += m.translation * w;
            if COFACTOR {
                let c = &normal_palette[j].matrix3;
                nx += c.x_axis * w;
                ny += c.y_axis * w;
                nz += c.z_axis * w;
            }
        }
        *op = Vec3::from(x * p.x + y * p.y + z * p.z + t);
        let normal = if COFACTOR {
            nx * n.x + ny * n.y + nz * n.z
        } else {
            x * n.x + y * n.y + z * n.z
        };
        *on = Vec3::from(normalize_fast(normal));
    }
}

/// `|q|² · R(q) v` for a quaternion `q` (x, y, z, w) of any length: with the blended, not yet
/// normalized real part this avoids a square root (divide by `|q|²` afterwards).
#[inline(always)]
fn rotate_scaled(q: Vec4, v: Vec3A) -> Vec3A {
    let u = Vec3A::from(q.truncate());
    let w = q.w;
    v * (w * w - u.dot(u)) + u * (2.0 * u.dot(v)) + u.cross(v) * (2.0 * w)
}

/// Dual-quaternion skinning of the vertices of `out`; with `SHEAR`, the per-joint scale/shear
/// matrices are blended first.
#[inline(always)]
fn dqs_kernel<const SHEAR: bool, const K: usize>(k: usize, job: &DqsJob, out: OutputChunk) {
    let k = if K == 0 { k } else { K };
    let (dual, shear, shear_cofactor) = (job.dual, job.shear, job.shear_cofactor);
    let (v, out_p, out_n) = out.with_input(&job.vertices, k);
    let (joints, weights) = (v.joints.chunks_exact(k), v.weights.chunks_exact(k));
    let vertices = v.positions.iter().zip(v.normals);
    for ((((p, n), (js, ws)), op), on) in vertices
        .zip(joints.zip(weights))
        .zip(out_p.iter_mut())
        .zip(out_n.iter_mut())
    {
        let first = &dual[usize::from(js[0])];
        let pivot = first.real;
        let (mut real, mut du) = (first.real * ws[0], first.dual * ws[0]);
        let mut p = Vec3A::from(*p);
        let mut n = Vec3A::from(*n);
        if SHEAR {
            let (mut sp, mut sn) = (Vec3A::ZERO, Vec3A::ZERO);
            for s in 0..k {
                let j = usize::from(js[s]);
                sp += shear[j].mul_vec3a(p) * ws[s];
                sn += shear_cofactor[j].mul_vec3a(n) * ws[s];
            }
            p = sp;
            n = sn;
        }
        for s in 1..k {
            let d = &dual[usize::from(js[s])];
            // Into the pivot's hemisphere, without a branch.
            let w = ws[s].copysign(d.real.dot(pivot));
            real += d.real * w;
            du += d.dual * w;
        }
        // Weights are positive and sum to 1 and every real part sits in one hemisphere, so
        // |real| ≥ the largest weight ≥ 1/k: the division is safe.
        let inv_len2 = 1.0 / real.length_squared();
        let rv = Vec3A::from(real.truncate());
        let dv = Vec3A::from(du.truncate());
        let translation = (dv * real.w - rv * du.w + rv.cross(dv)) * (2.0 * inv_len2);
        *op = Vec3::from(rotate_scaled(real, p) * inv_len2 + translation);
        let normal = rotate_scaled(real, n) * inv_len2;
        // A rotation keeps unit normals unit; after a shear they need normalizing.
        *on = Vec3::from(if SHEAR {
            normalize_fast(normal)
        } else {
            normal
        });
    }
}
