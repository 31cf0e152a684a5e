//! The vertex loops in AVX2 + FMA intrinsics (x86_64), chosen at run time on CPUs that have both.
//!
//! The arithmetic is that of [`super::portable`], laid out for 256-bit registers: a palette entry
//! (an `Affine3A`, four 16-byte columns) is two registers `[x | y]` and `[z | t]`, so blending four
//! influences is eight fused multiply-adds, and a dual quaternion `[real | dual]` is one register.
//! Vertices move 16 bytes at a time, except each chunk's last, which moves exactly its 12 bytes,
//! so chunks run in parallel never touch each other's memory. The scale/shear variant of DQS
//! (rare) stays on the portable loop. The AVX-512 loops reuse the normal normalization and the
//! aligned dual-quaternion blend from here.

use std::arch::x86_64::*;

use glam::{Affine3A, Vec3};

use super::{OutputChunk, Vertices};
use crate::skinning::dqs::{DqsJob, DualQuat};
use crate::skinning::lbs::LbsJob;

/// Proof that this CPU runs AVX2 and FMA: only [`Avx2Fma::detect`] makes one.
#[derive(Copy, Clone, Debug)]
pub(in crate::skinning) struct Avx2Fma(());

impl Avx2Fma {
    /// `Some` when the CPU has AVX2 and FMA.
    pub(super) fn detect() -> Option<Avx2Fma> {
        (is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")).then_some(Avx2Fma(()))
    }

    /// Linear blend skinning of the vertices of `out`; a non-empty `job.normal_palette`
    /// (per-entry cofactors, zero translation) blends normals separately.
    pub(in crate::skinning) fn lbs(self, job: &LbsJob, out: OutputChunk) {
        let k = job.vertices.per_vertex;
        // SAFETY: `self` exists only when the CPU runs AVX2 and FMA (see `detect`).
        unsafe {
            if job.normal_palette.is_empty() {
                with_k!(k, lbs_kernel::<false>(job, out))
            } else {
                with_k!(k, lbs_kernel::<true>(job, out))
            }
        }
    }

    /// Dual-quaternion skinning of rigid palettes (`job.shear` empty) for the vertices of `out`.
    /// A non-empty `job.aligned` saves the per-vertex dot products.
    pub(in crate::skinning) fn dqs(self, job: &DqsJob, out: OutputChunk) {
        let k = job.vertices.per_vertex;
        // SAFETY: `self` exists only when the CPU runs AVX2 and FMA (see `detect`).
        unsafe {
            if job.aligned.is_empty() {
                with_k!(k, dqs_kernel::<false>(job, out))
            } else {
                with_k!(k, dqs_kernel::<true>(job, out))
            }
        }
    }
}

/// `[x, y, z, 0]` from a `Vec3` (12 bytes, no over-read).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn load3(v: &Vec3) -> __m128 {
    let p = (v as *const Vec3).cast::<f32>();
    // SAFETY: `p` points at three f32s; `_mm_loadu_si64` reads the first two unaligned.
    unsafe {
        let xy = _mm_castsi128_ps(_mm_loadu_si64(p.cast::<u8>()));
        _mm_movelh_ps(xy, _mm_load_ss(p.add(2)))
    }
}

/// Writes lanes x, y, z of `v` into `out` (12 bytes, no over-write).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn store3(out: &mut Vec3, v: __m128) {
    let p = (out as *mut Vec3).cast::<f32>();
    // SAFETY: `p` points at three f32s; `_mm_storeu_si64` writes the first two unaligned.
    unsafe {
        _mm_storeu_si64(p.cast::<u8>(), _mm_castps_si128(v));
        _mm_store_ss(p.add(2), _mm_movehl_ps(v, v));
    }
}

/// Lane x, y, z of vertex `i`, read as 16 bytes (lane w is the next vertex's x); `i + 1` must be
/// a vertex too.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn load4(vertices: &[Vec3], i: usize) -> __m128 {
    assert!(i + 1 < vertices.len());
    // SAFETY: bytes 12i..12i + 16 lie inside the slice, whose pointer covers all of it.
    unsafe { _mm_loadu_ps(vertices.as_ptr().add(i).cast::<f32>()) }
}

/// Writes lanes x, y, z of `v` to vertex `i` as 16 bytes (lane w lands on the next vertex's x,
/// written afterwards); `i + 1` must be a vertex too.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn store4(vertices: &mut [Vec3], i: usize, v: __m128) {
    assert!(i + 1 < vertices.len());
    // SAFETY: bytes 12i..12i + 16 lie inside the slice, whose pointer covers all of it.
    unsafe { _mm_storeu_ps(vertices.as_mut_ptr().add(i).cast::<f32>(), v) }
}

/// The palette entry as `[x | y]` and `[z | t]`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn load_affine(m: &Affine3A) -> (__m256, __m256) {
    let p = (m as *const Affine3A).cast::<f32>();
    // SAFETY: `Affine3A` is `repr(C)`: four 16-byte columns, 16 floats in all.
    unsafe { (_mm256_loadu_ps(p), _mm256_loadu_ps(p.add(8))) }
}

/// The sum of the two 128-bit halves of `v`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn add_halves(v: __m256) -> __m128 {
    _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v))
}

/// `v / |v|` over lanes x, y, z (rsqrt refined by one Newton step, as the portable loop).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn normalize3(v: __m128) -> __m128 {
    let len2 = _mm_max_ps(_mm_dp_ps::<0x7F>(v, v), _mm_set1_ps(1e-30));
    let y = _mm_rsqrt_ps(len2);
    let half_len2 = _mm_mul_ps(len2, _mm_set1_ps(0.5));
    let newton = _mm_fnmadd_ps(half_len2, _mm_mul_ps(y, y), _mm_set1_ps(1.5));
    _mm_mul_ps(v, _mm_mul_ps(y, newton))
}

/// `1/√x` in every lane (zero lengths give 0 after the multiply: `x` is clamped to 1e-30), as
/// [`normalize3`].
#[inline]
#[target_feature(enable = "avx2,fma")]
fn inverse_sqrt8(x: __m256) -> __m256 {
    let x = _mm256_max_ps(x, _mm256_set1_ps(1e-30));
    let y = _mm256_rsqrt_ps(x);
    let half_x = _mm256_mul_ps(x, _mm256_set1_ps(0.5));
    let newton = _mm256_fnmadd_ps(half_x, _mm256_mul_ps(y, y), _mm256_set1_ps(1.5));
    _mm256_mul_ps(y, newton)
}

/// `a × b` in lanes x, y, z.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn cross(a: __m128, b: __m128) -> __m128 {
    const YZX: i32 = 0b11_00_10_01;
    let a_yzx = _mm_shuffle_ps::<YZX>(a, a);
    let b_yzx = _mm_shuffle_ps::<YZX>(b, b);
    let c = _mm_fmsub_ps(a, b_yzx, _mm_mul_ps(a_yzx, b));
    _mm_shuffle_ps::<YZX>(c, c)
}

/// See [`Avx2Fma::lbs`].
#[target_feature(enable = "avx2,fma")]
fn lbs_kernel<const COFACTOR: bool, const K: usize>(k: usize, job: &LbsJob, out: OutputChunk) {
    let k = if K == 0 { k } else { K };
    let (palette, normal_palette) = (job.palette, job.normal_palette);
    let (vertices, out_p, out_n) = out.with_input(&job.vertices, k);
    let len = out_p.len();
    let Vertices {
        positions,
        normals,
        joints,
        weights,
        joints_below,
        ..
    } = vertices;
    // What makes the unchecked reads of `blend` sound.
    assert!(joints_below <= palette.len());
    assert!(!COFACTOR || joints_below <= normal_palette.len());
    assert!(joints.len() == len * k && weights.len() == len * k);
    // Lane selector: [v.x ×4 | v.y ×4].
    let sel_xy = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
    let (ones, zero) = (_mm256_set1_ps(1.0), _mm256_setzero_ps());
    // Vertex `i`; `wide`: all but the chunk's last vertex move 16 bytes (see `load4`).
    // (A closure, which LLVM inlines at both calls for the counts `with_k!` names: the split keeps
    // the `wide` test out of the loop; `#[inline(always)]` is not allowed on `#[target_feature]`
    // functions.)
    let vertex = |i: usize, wide: bool, out_p: &mut [Vec3], out_n: &mut [Vec3]| {
        // SAFETY: `i < len`; the slices hold `len · k` influences, each joint below
        // `joints_below` (checked by `SkinnedMesh::skinned`), so below the palette length.
        let ((xy, zt), (cxy, cz)) = unsafe {
            let js = joints.get_unchecked(i * k..i * k + k);
            let ws = weights.get_unchecked(i * k..i * k + k);
            let m = blend::<K>(k, palette, js, ws);
            let c = if COFACTOR {
                blend::<K>(k, normal_palette, js, ws)
            } else {
                m
            };
            (m, c)
        };
        let (p, n) = if wide {
            (load4(positions, i), load4(normals, i))
        } else {
            (load3(&positions[i]), load3(&normals[i]))
        };
        // x·p.x + y·p.y + z·p.z + t: the halves of [x|y]·[px|py] + [z|t]·[pz|1] (z comes by a
        // broadcast load, which keeps the shuffle port free).
        let pxy = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(p), sel_xy);
        let pz1 = _mm256_blend_ps::<0xF0>(_mm256_broadcast_ss(&positions[i].z), ones);
        let position = add_halves(_mm256_fmadd_ps(xy, pxy, _mm256_mul_ps(zt, pz1)));
        // [z|·]·[nz|0] drops the translation half.
        let nxy = _mm256_permutevar8x32_ps(_mm256_castps128_ps256(n), sel_xy);
        let nz0 = _mm256_blend_ps::<0xF0>(_mm256_broadcast_ss(&normals[i].z), zero);
        let normal = add_halves(_mm256_fmadd_ps(cxy, nxy, _mm256_mul_ps(cz, nz0)));
        if wide {
            store4(out_p, i, position);
            store4(out_n, i, normal);
        } else {
            store3(&mut out_p[i], position);
            store3(&mut out_n[i], normal);
        }
    };
    let mut block_start = 0;
    while block_start < len {
        let block_end = (block_start + NORMALIZE_BLOCK).min(len);
        for i in block_start..block_end.min(len - 1) {
            vertex(i, true, out_p, out_n);
        }
        if block_end == len {
            vertex(len - 1, false, out_p, out_n);
        }
        // Normals are normalized a block at a time, eight at once (see `normalize_block`),
        // which keeps that long dependency chain out of the vertex loop.
        normalize_block(&mut out_n[block_start..block_end]);
        block_start = block_end;
    }
}

/// Vertices per block of [`normalize_block`] (a multiple of 8).
pub(in crate::skinning) const NORMALIZE_BLOCK: usize = 256;

/// Normalizes `normals` in place: eight at a time as three registers r0 r1 r2 (24 floats), the
/// rest one by one. Float `f` of a group (lane `f % 8` of register `f / 8`) is component `f % 3`
/// of vertex `f / 3`. Blends collect the squares of every x (then y, then z) into one register,
/// with vertices in the lane order (0 3 6 1 4 7 2 5); the y and z registers come out rotated by
/// one and two lanes, and permutes take each vertex's factor back to its three floats.
#[target_feature(enable = "avx2,fma")]
pub(in crate::skinning) fn normalize_block(normals: &mut [Vec3]) {
    let mut groups = normals.chunks_exact_mut(8);
    let rotate_1 = _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 0);
    let rotate_2 = _mm256_setr_epi32(2, 3, 4, 5, 6, 7, 0, 1);
    // For each float of r0 r1 r2: the lane (in the order above) of its vertex.
    let spread = [
        _mm256_setr_epi32(0, 0, 0, 3, 3, 3, 6, 6),
        _mm256_setr_epi32(6, 1, 1, 1, 4, 4, 4, 7),
        _mm256_setr_epi32(7, 7, 2, 2, 2, 5, 5, 5),
    ];
    for group in &mut groups {
        let p = group.as_mut_ptr().cast::<f32>();
        // SAFETY: a group is eight `Vec3`s: 24 contiguous floats, covered by its pointer.
        let r = unsafe {
            [
                _mm256_loadu_ps(p),
                _mm256_loadu_ps(p.add(8)),
                _mm256_loadu_ps(p.add(16)),
            ]
        };
        let sq = r.map(|v| _mm256_mul_ps(v, v));
        // x: r0 lanes 0 3 6, r1 lanes 1 4 7, r2 lanes 2 5; y and z one and two floats on.
        let x2 =
            _mm256_blend_ps::<0b0010_0100>(_mm256_blend_ps::<0b1001_0010>(sq[0], sq[1]), sq[2]);
        let y2 =
            _mm256_blend_ps::<0b0100_1001>(_mm256_blend_ps::<0b0010_0100>(sq[0], sq[1]), sq[2]);
        let z2 =
            _mm256_blend_ps::<0b1001_0010>(_mm256_blend_ps::<0b0100_1001>(sq[0], sq[1]), sq[2]);
        let len2 = _mm256_add_ps(
            _mm256_add_ps(x2, _mm256_permutevar8x32_ps(y2, rotate_1)),
            _mm256_permutevar8x32_ps(z2, rotate_2),
        );
        let inv = inverse_sqrt8(len2);
        for (m, &lanes) in spread.iter().enumerate() {
            let scaled = _mm256_mul_ps(r[m], _mm256_permutevar8x32_ps(inv, lanes));
            // SAFETY: as for the loads.
            unsafe { _mm256_storeu_ps(p.add(8 * m), scaled) };
        }
    }
    for n in groups.into_remainder() {
        let v = normalize3(load3(n));
        store3(n, v);
    }
}

/// `Σ wₛ entries[jₛ]` as `[x | y]` and `[z | t]`.
///
/// # Safety
/// Every joint in `js` must be below `entries.len()`; `js` and `ws` must hold `k` values.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn blend<const K: usize>(
    k: usize,
    entries: &[Affine3A],
    js: &[u16],
    ws: &[f32],
) -> (__m256, __m256) {
    let k = if K == 0 { k } else { K };
    // SAFETY: the caller's contract.
    unsafe {
        let entry =
            |s: usize| load_affine(entries.get_unchecked(usize::from(*js.get_unchecked(s))));
        let weight = |s: usize| _mm256_broadcast_ss(ws.get_unchecked(s));
        let (w, (a, b)) = (weight(0), entry(0));
        let (mut a, mut b) = (_mm256_mul_ps(a, w), _mm256_mul_ps(b, w));
        for s in 1..k {
            let (w, (ma, mb)) = (weight(s), entry(s));
            (a, b) = (_mm256_fmadd_ps(ma, w, a), _mm256_fmadd_ps(mb, w, b));
        }
        (a, b)
    }
}

/// `Σ wₛ row[jₛ]` as `[real | dual]`, where `row` is the palette already moved into the
/// hemisphere of the vertex's first joint (row `js[0]` of the aligned table).
///
/// # Safety
/// Every joint in `js` must be below `row.len()`; `js` and `ws` must hold `k` values.
#[inline]
#[target_feature(enable = "avx2,fma")]
pub(in crate::skinning) unsafe fn blend_aligned<const K: usize>(
    k: usize,
    row: &[DualQuat],
    js: &[u16],
    ws: &[f32],
) -> __m256 {
    let k = if K == 0 { k } else { K };
    // SAFETY: the caller's contract.
    unsafe {
        let entry = |s: usize| load_dual(row.get_unchecked(usize::from(*js.get_unchecked(s))));
        let weight = |s: usize| _mm256_set1_ps(*ws.get_unchecked(s));
        let mut sum = _mm256_mul_ps(entry(0), weight(0));
        for s in 1..k {
            sum = _mm256_fmadd_ps(entry(s), weight(s), sum);
        }
        sum
    }
}

/// `Σ wₛ dual[jₛ]` as `[real | dual]`, each entry moved into the hemisphere of the first by
/// the sign of a dot product.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn blend_signed<const K: usize>(k: usize, dual: &[DualQuat], js: &[u16], ws: &[f32]) -> __m256 {
    let k = if K == 0 { k } else { K };
    let sign_bit = _mm_set1_ps(-0.0);
    let first = load_dual(&dual[usize::from(js[0])]);
    let pivot = _mm256_castps256_ps128(first);
    let mut sum = _mm256_mul_ps(first, _mm256_set1_ps(ws[0]));
    for s in 1..k {
        let d = load_dual(&dual[usize::from(js[s])]);
        // Into the pivot's hemisphere, without a branch: w · sign(real · pivot).
        let dot = _mm_dp_ps::<0xF1>(_mm256_castps256_ps128(d), pivot);
        let w = _mm256_broadcastss_ps(_mm_xor_ps(_mm_set_ss(ws[s]), _mm_and_ps(dot, sign_bit)));
        sum = _mm256_fmadd_ps(d, w, sum);
    }
    sum
}

/// See [`Avx2Fma::dqs`].
#[target_feature(enable = "avx2,fma")]
fn dqs_kernel<const TABLE: bool, const K: usize>(k: usize, job: &DqsJob, out: OutputChunk) {
    let k = if K == 0 { k } else { K };
    let (dual, aligned) = (job.dual, job.aligned);
    let (vertices, out_p, out_n) = out.with_input(&job.vertices, k);
    let len = out_p.len();
    let Vertices {
        positions,
        normals,
        joints,
        weights,
        joints_below,
        ..
    } = vertices;
    let entries = dual.len();
    // What makes the unchecked reads below sound.
    assert!(!TABLE || (joints_below <= entries && aligned.len() == entries * entries));
    assert!(joints.len() == len * k && weights.len() == len * k);
    for i in 0..len {
        // SAFETY: `i < len` and the slices hold `len · k` influences.
        let (js, ws) = unsafe {
            (
                joints.get_unchecked(i * k..i * k + k),
                weights.get_unchecked(i * k..i * k + k),
            )
        };
        let sum = if TABLE {
            // SAFETY: every joint is below `joints_below` (checked by `SkinnedMesh::skinned`),
            // so row `js[0]` lies in the table and every joint below its length.
            unsafe {
                let row = aligned.get_unchecked(usize::from(js[0]) * entries..);
                blend_aligned::<K>(k, row, js, ws)
            }
        } else {
            blend_signed::<K>(k, dual, js, ws)
        };
        // Rotate and translate by the blended, not yet normalized dual quaternion and
        // divide by |real|² at the end, so the division runs beside the rotation.
        let (r, d) = (_mm256_castps256_ps128(sum), _mm256_extractf128_ps::<1>(sum));
        let inv_len2 = _mm_div_ps(_mm_set1_ps(1.0), _mm_dp_ps::<0xFF>(r, r));
        let rw = _mm_shuffle_ps::<0xFF>(r, r);
        let dw = _mm_shuffle_ps::<0xFF>(d, d);
        // |real|² t / 2 = d.xyz r.w − r.xyz d.w + r.xyz × d.xyz
        let half_t = _mm_add_ps(_mm_fmsub_ps(d, rw, _mm_mul_ps(r, dw)), cross(r, d));
        // The position and the normal rotate together as [p | n].
        // All but the last vertex move 16 bytes at a time (see `load4`).
        let wide = i + 1 < len;
        let (p3, n3) = if wide {
            (load4(positions, i), load4(normals, i))
        } else {
            (load3(&positions[i]), load3(&normals[i]))
        };
        let pn = _mm256_insertf128_ps::<1>(_mm256_castps128_ps256(p3), n3);
        let moved = rotate_scaled(_mm256_broadcast_ps(&r), _mm256_broadcast_ps(&rw), pn);
        let moved_p = _mm_add_ps(_mm256_castps256_ps128(moved), _mm_add_ps(half_t, half_t));
        let position = _mm_fmadd_ps(moved_p, inv_len2, p3);
        let normal = _mm_fmadd_ps(_mm256_extractf128_ps::<1>(moved), inv_len2, n3);
        if wide {
            store4(out_p, i, position);
            store4(out_n, i, normal);
        } else {
            store3(&mut out_p[i], position);
            store3(&mut out_n[i], normal);
        }
    }
}

/// The dual quaternion as `[real | dual]`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn load_dual(d: &DualQuat) -> __m256 {
    // SAFETY: `DualQuat` is `repr(C)`: two 16-byte `Vec4`s, 8 floats in all.
    unsafe { _mm256_loadu_ps((d as *const DualQuat).cast::<f32>()) }
}

/// `|q|² (R(q) v − v)` for a quaternion `q` of any length, on both halves of `v` at once (x, y,
/// z of `q` in lanes 0–2 of each half of `r`, w in every lane of `rw`): `w·t + r × t` with
/// `t = 2 r × v`.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn rotate_scaled(r: __m256, rw: __m256, v: __m256) -> __m256 {
    let t = cross256(r, v);
    let t = _mm256_add_ps(t, t);
    _mm256_fmadd_ps(rw, t, cross256(r, t))
}

/// `a × b` in lanes x, y, z of each 128-bit half.
#[inline]
#[target_feature(enable = "avx2,fma")]
fn cross256(a: __m256, b: __m256) -> __m256 {
    const YZX: i32 = 0b11_00_10_01;
    let a_yzx = _mm256_shuffle_ps::<YZX>(a, a);
    let b_yzx = _mm256_shuffle_ps::<YZX>(b, b);
    let c = _mm256_fmsub_ps(a, b_yzx, _mm256_mul_ps(a_yzx, b));
    _mm256_shuffle_ps::<YZX>(c, c)
}
