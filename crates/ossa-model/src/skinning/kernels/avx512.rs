//! The vertex loops in AVX-512 (F + VL) intrinsics (x86_64), chosen at run time on CPUs that have it.
//!
//! The arithmetic is that of [`super::portable`]. A palette entry (an `Affine3A`: columns x, y,
//! z, t of four floats) is one 512-bit register, so four influences blend in four fused
//! multiply-adds, each reading its weight as an embedded broadcast. DQS runs two vertices per
//! 512-bit register. LBS moves 16 bytes per vertex but a chunk's last, which moves exactly its 12;
//! DQS moves each pair by masked loads and stores of exactly its bytes; so parallel chunks never
//! touch each other's memory.
//! Fewer instructions per vertex is what counts here: on a shared core the loops are bound by
//! how fast it issues them, and only at full speed by memory.

use std::arch::x86_64::*;

use glam::{Affine3A, Vec3};

use super::{OutputChunk, Vertices, avx2};
use crate::skinning::dqs::DqsJob;
use crate::skinning::lbs::LbsJob;

/// `_mm512_permute_ps` selector taking lanes (y, z, x, w) of each 128-bit lane.
const YZX: i32 = 0b11_00_10_01;

/// Proof that this CPU runs AVX-512 F + VL (and so AVX2 and FMA): only [`Avx512::detect`] makes one.
#[derive(Copy, Clone, Debug)]
pub(in crate::skinning) struct Avx512(avx2::Avx2Fma);

impl Avx512 {
    /// `Some` when the CPU has AVX-512 F and VL, AVX2 and FMA.
    pub(super) fn detect() -> Option<Avx512> {
        let avx2 = avx2::Avx2Fma::detect()?;
        (is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl"))
            .then_some(Avx512(avx2))
    }

    /// Linear blend skinning of the vertices of `out`; a non-empty `job.normal_palette`
    /// (per-entry cofactors, zero translation) blends normals separately.
    pub(in crate::skinning) fn lbs(self, job: &LbsJob, out: OutputChunk) {
        let k = job.vertices.per_vertex;
        // SAFETY: `self` exists only when the CPU runs AVX-512 F + VL, AVX2 and FMA.
        unsafe {
            if job.normal_palette.is_empty() {
                with_k!(k, lbs_kernel::<false>(job, out))
            } else {
                with_k!(k, lbs_kernel::<true>(job, out))
            }
        }
    }

    /// Dual-quaternion skinning of rigid palettes (`job.shear` empty) for the vertices of `out`,
    /// two vertices at a time. Without `job.aligned` (large palettes) the AVX2 loop runs.
    pub(in crate::skinning) fn dqs(self, job: &DqsJob, out: OutputChunk) {
        if job.aligned.is_empty() {
            return self.0.dqs(job, out);
        }
        // SAFETY: `self` exists only when the CPU runs AVX-512 F + VL, AVX2 and FMA.
        unsafe { with_k!(job.vertices.per_vertex, dqs_kernel(job, out)) }
    }
}

/// Lanes x, y, z of `v`, lane w zero (12 bytes read).
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn load3(v: &Vec3) -> __m128 {
    // SAFETY: the mask reads exactly the three floats of `v`.
    unsafe { _mm_maskz_loadu_ps(0b0111, (v as *const Vec3).cast::<f32>()) }
}

/// Writes lanes x, y, z of `v` into `out` (12 bytes written).
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn store3(out: &mut Vec3, v: __m128) {
    // SAFETY: the mask writes exactly the three floats of `out`.
    unsafe { _mm_mask_storeu_ps((out as *mut Vec3).cast::<f32>(), 0b0111, v) }
}

/// `Σ wₛ entries[jₛ]`: columns x, y, z, t in the four 128-bit lanes.
///
/// # Safety
/// Every joint in `js` must be below `entries.len()`; `js` and `ws` must hold `k` values.
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
unsafe fn blend<const K: usize>(k: usize, entries: &[Affine3A], js: &[u16], ws: &[f32]) -> __m512 {
    let k = if K == 0 { k } else { K };
    // SAFETY: the caller's contract; `Affine3A` is `repr(C)`, four 16-byte columns.
    unsafe {
        let entry = |s: usize| {
            let j = usize::from(*js.get_unchecked(s));
            _mm512_loadu_ps(entries.as_ptr().add(j).cast::<f32>())
        };
        let weight = |s: usize| _mm512_set1_ps(*ws.get_unchecked(s));
        let mut m = _mm512_mul_ps(entry(0), weight(0));
        for s in 1..k {
            m = _mm512_fmadd_ps(entry(s), weight(s), m);
        }
        m
    }
}

/// See [`Avx512::lbs`].
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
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
    // What makes the unchecked reads below sound.
    assert!(joints_below <= palette.len());
    assert!(!COFACTOR || joints_below <= normal_palette.len());
    assert!(joints.len() == len * k && weights.len() == len * k);
    // Vertex `i`. `wide`: read and write 16 bytes (lane w is the next vertex's x, which is read
    // as it is and written afterwards); else exactly 12, as the chunk's last vertex must.
    // (A closure, which LLVM inlines at both calls for the counts `with_k!` names: the split keeps
    // the `wide` test out of the loop; `#[inline(always)]` is not allowed on `#[target_feature]`
    // functions.)
    let vertex = |i: usize, wide: bool, out_p: &mut [Vec3], out_n: &mut [Vec3]| {
        // SAFETY: `i < len`; the slices hold `len · k` influences, each joint below
        // `joints_below` (checked by `SkinnedMesh::skinned`), so below the palette length.
        let (m, cm) = unsafe {
            let js = joints.get_unchecked(i * k..i * k + k);
            let ws = weights.get_unchecked(i * k..i * k + k);
            let m = blend::<K>(k, palette, js, ws);
            let cm = if COFACTOR {
                blend::<K>(k, normal_palette, js, ws)
            } else {
                m
            };
            (m, cm)
        };
        // SAFETY: `i < len` for all four slices, and `i + 1 < len` when `wide`.
        let (p, n) = unsafe {
            let (p, n) = (positions.as_ptr().add(i), normals.as_ptr().add(i));
            if wide {
                (_mm_loadu_ps(p.cast()), _mm_loadu_ps(n.cast()))
            } else {
                (load3(&*p), load3(&*n))
            }
        };
        let (p, n) = transform_point_and_normal(m, cm, p, n);
        // SAFETY: as for the loads.
        unsafe {
            let (op, on) = (out_p.as_mut_ptr().add(i), out_n.as_mut_ptr().add(i));
            if wide {
                _mm_storeu_ps(op.cast(), p);
                _mm_storeu_ps(on.cast(), n);
            } else {
                store3(&mut *op, p);
                store3(&mut *on, n);
            }
        }
    };
    let mut block_start = 0;
    while block_start < len {
        let block_end = (block_start + avx2::NORMALIZE_BLOCK).min(len);
        for i in block_start..block_end.min(len - 1) {
            vertex(i, true, out_p, out_n);
        }
        if block_end == len {
            vertex(len - 1, false, out_p, out_n);
        }
        // Normals are normalized a block at a time, eight at once, which keeps that long
        // dependency chain out of the vertex loop.
        avx2::normalize_block(&mut out_n[block_start..block_end]);
        block_start = block_end;
    }
}

/// `m · (p, 1)` and `cm · (n, 0)` for the blended matrices `m` and `cm` (columns in the four
/// 128-bit lanes) and a point `p` and normal `n` in lanes x, y, z (lane w is not read).
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn transform_point_and_normal(m: __m512, cm: __m512, p: __m128, n: __m128) -> (__m128, __m128) {
    // [p.x ×4 | p.y ×4 | p.z ×4 | 1 ×4] and [n.x ×4 | n.y ×4 | n.z ×4 | 0 ×4]: lanes 16 of the
    // index pick from the second source (ones, or zeros), so lane w of p and n is never read.
    let spread = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 16, 16, 16, 16);
    let p = _mm512_permutex2var_ps(_mm512_castps128_ps512(p), spread, _mm512_set1_ps(1.0));
    let n = _mm512_permutex2var_ps(_mm512_castps128_ps512(n), spread, _mm512_setzero_ps());
    // Column products; summing each product's four lanes gives x·p.x + y·p.y + z·p.z + t
    // (and the same for n): pair the lanes of both, add, then swap neighbours and add.
    let (pp, nn) = (_mm512_mul_ps(m, p), _mm512_mul_ps(cm, n));
    let low = _mm512_shuffle_f32x4::<0b01_00_01_00>(pp, nn);
    let high = _mm512_shuffle_f32x4::<0b11_10_11_10>(pp, nn);
    let pairs = _mm512_add_ps(low, high);
    let sums = _mm512_add_ps(pairs, _mm512_shuffle_f32x4::<0b10_11_00_01>(pairs, pairs));
    (
        _mm512_castps512_ps128(sums),
        _mm512_extractf32x4_ps::<2>(sums),
    )
}

/// `a × b` in lanes x, y, z of each 128-bit lane, given `a_yzx` (`a` shuffled by [`YZX`]).
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn cross(a: __m512, a_yzx: __m512, b: __m512) -> __m512 {
    let b_yzx = _mm512_permute_ps::<YZX>(b);
    _mm512_permute_ps::<YZX>(_mm512_fmsub_ps(a, b_yzx, _mm512_mul_ps(a_yzx, b)))
}

/// `v`, hidden from the optimizer: LLVM otherwise rewrites a one-instruction 512-bit permute of
/// known lanes into several 256-bit shuffles, which costs more than it saves.
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn opaque(mut v: __m512) -> __m512 {
    // SAFETY: an empty instruction string: `v` is unchanged and nothing else is touched.
    unsafe { std::arch::asm!("/* {0} */", inout(zmm_reg) v, options(pure, nomem, nostack)) };
    v
}

/// `1/x` in every lane: the 14-bit estimate refined by one Newton step (about 1 ulp).
#[inline]
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn reciprocal(x: __m512) -> __m512 {
    let y = _mm512_rcp14_ps(x);
    _mm512_mul_ps(y, _mm512_fnmadd_ps(x, y, _mm512_set1_ps(2.0)))
}

/// See [`Avx512::dqs`]: vertices go in pairs, `[a | b]`, the last alone when the count is odd.
#[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
fn dqs_kernel<const K: usize>(k: usize, job: &DqsJob, out: OutputChunk) {
    let k = if K == 0 { k } else { K };
    let (dual, aligned) = (job.dual, job.aligned);
    let entries = dual.len();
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
    // What makes the unchecked reads below sound.
    assert!(joints_below <= entries && aligned.len() == entries * entries);
    assert!(joints.len() == len * k && weights.len() == len * k && normals.len() == len);
    // [p_a 0 | n_a 0 | p_b 0 | n_b 0] from the six floats of each pair (lane 6 is zero).
    let gather = _mm512_setr_epi32(0, 1, 2, 6, 16, 17, 18, 6, 3, 4, 5, 6, 19, 20, 21, 6);
    // The moved positions (then normals) of the pair, packed as six floats.
    let pack_p = _mm512_setr_epi32(0, 1, 2, 8, 9, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
    let pack_n = _mm512_setr_epi32(4, 5, 6, 12, 13, 14, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
    let two = _mm512_set1_ps(2.0);
    let mut i = 0;
    while i < len {
        let pair = i + 1 < len;
        let (b, mask) = if pair { (i + 1, 0b11_1111) } else { (i, 0b111) };
        // SAFETY: `i, b < len`; each slice holds `len · k` influences whose joints are below
        // `joints_below` (checked by `SkinnedMesh::skinned`), so below a row's length.
        let blended = |v: usize| unsafe {
            let js = joints.get_unchecked(v * k..v * k + k);
            let ws = weights.get_unchecked(v * k..v * k + k);
            let row = aligned.get_unchecked(usize::from(js[0]) * entries..);
            avx2::blend_aligned::<K>(k, row, js, ws)
        };
        // [r_a | r_a | r_b | r_b] and [d_a | d_a | d_b | d_b] from [r_a | d_a] and [r_b | d_b].
        let (qa, qb) = (
            _mm512_castps256_ps512(blended(i)),
            _mm512_castps256_ps512(blended(b)),
        );
        let r = opaque(_mm512_shuffle_f32x4::<0b00_00_00_00>(qa, qb));
        let d = opaque(_mm512_shuffle_f32x4::<0b01_01_01_01>(qa, qb));
        let (rw, dw) = (_mm512_permute_ps::<0xFF>(r), _mm512_permute_ps::<0xFF>(d));
        let squares = _mm512_mul_ps(r, r);
        let sums = _mm512_add_ps(squares, _mm512_permute_ps::<0b10_11_00_01>(squares));
        let len2 = _mm512_add_ps(sums, _mm512_permute_ps::<0b01_00_11_10>(sums));
        let inv_len2 = reciprocal(len2);
        let r_yzx = _mm512_permute_ps::<YZX>(r);
        // |real|² t / 2 = d.xyz r.w − r.xyz d.w + r.xyz × d.xyz
        let half_t = _mm512_add_ps(
            _mm512_fmsub_ps(d, rw, _mm512_mul_ps(r, dw)),
            cross(r, r_yzx, d),
        );
        // SAFETY: the masks read exactly the pair's (or the last vertex's) floats.
        let v = unsafe {
            let p = _mm256_maskz_loadu_ps(mask, positions.as_ptr().add(i).cast::<f32>());
            let n = _mm256_maskz_loadu_ps(mask, normals.as_ptr().add(i).cast::<f32>());
            let (p, n) = (_mm512_castps256_ps512(p), _mm512_castps256_ps512(n));
            _mm512_permutex2var_ps(opaque(p), gather, opaque(n))
        };
        // |r|² (R(r) v − v) = w·t + r × t with t = 2 r × v, then the translation on the
        // position lanes, then the division by |r|².
        let t = cross(r, r_yzx, v);
        let t = _mm512_add_ps(t, t);
        let moved = _mm512_fmadd_ps(rw, t, cross(r, r_yzx, t));
        let moved = _mm512_mask3_fmadd_ps(half_t, two, moved, 0x0F0F);
        let out = _mm512_fmadd_ps(moved, inv_len2, v);
        // SAFETY: the masks write exactly the pair's (or the last vertex's) floats.
        unsafe {
            let p = _mm512_castps512_ps256(_mm512_permutexvar_ps(pack_p, out));
            let n = _mm512_castps512_ps256(_mm512_permutexvar_ps(pack_n, out));
            _mm256_mask_storeu_ps(out_p.as_mut_ptr().add(i).cast::<f32>(), mask, p);
            _mm256_mask_storeu_ps(out_n.as_mut_ptr().add(i).cast::<f32>(), mask, n);
        }
        i += 2;
    }
}
