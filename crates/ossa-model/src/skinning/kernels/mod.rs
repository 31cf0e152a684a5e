//! The vertex loops of both methods, once per instruction set: portable glam code
//! ([`portable`]), AVX2 + FMA ([`avx2`]) and AVX-512 ([`avx512`]) intrinsics, the widest the CPU
//! runs picked at run time ([`Kernels`]). A loop reads its method's job ([`super::lbs::LbsJob`],
//! [`super::dqs::DqsJob`]) and writes one [`OutputChunk`]; tests hold the three to the same
//! results.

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
pub(super) mod avx2;
#[cfg(target_arch = "x86_64")]
pub(super) mod avx512;
pub(super) mod portable;

use glam::Vec3;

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

    /// `portable`, `avx2+fma` or `avx-512`.
    pub fn name(self) -> &'static str {
        match self {
            Kernels::Portable => "portable",
            Kernels::Avx2Fma => "avx2+fma",
            Kernels::Avx512 => "avx-512",
        }
    }

    /// These kernels checked against this CPU; `None` when it cannot run them.
    pub(super) fn resolve(self) -> Option<Cpu> {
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
pub(super) enum Cpu {
    /// The portable loops.
    Portable,
    /// The AVX2 + FMA loops, with the proof that this CPU runs them.
    #[cfg(target_arch = "x86_64")]
    Avx2Fma(avx2::Avx2Fma),
    /// The AVX-512 loops, with the proof that this CPU runs them.
    #[cfg(target_arch = "x86_64")]
    Avx512(avx512::Avx512),
}

impl Cpu {
    /// Whether the DQS loop reads the aligned palettes (the vectorized ones do).
    pub(super) fn reads_aligned_table(self) -> bool {
        !matches!(self, Cpu::Portable)
    }
}

/// The mesh arrays a loop reads: bind-pose positions and normals (mesh space) and each vertex's
/// joint influences.
#[derive(Clone, Copy)]
pub(super) struct Vertices<'a> {
    /// Bind-pose positions, mesh space.
    pub positions: &'a [Vec3],
    /// Bind-pose unit normals, mesh space.
    pub normals: &'a [Vec3],
    /// `per_vertex` skin-joint indices per vertex (into the palette).
    pub joints: &'a [u16],
    /// `per_vertex` weights per vertex (positive, summing to 1), beside `joints`.
    pub weights: &'a [f32],
    /// Influences per vertex (`k`).
    pub per_vertex: usize,
    /// Every joint index is below this (the skin's joint count, validated by `SkinnedMesh`).
    pub joints_below: usize,
}

impl<'a> Vertices<'a> {
    /// The arrays of the vertices `start..start + len` (`k`: the influence count, as a kernel
    /// knows it).
    #[inline(always)]
    pub(super) fn chunk(&self, k: usize, start: usize, len: usize) -> Vertices<'a> {
        let end = start + len;
        Vertices {
            positions: &self.positions[start..end],
            normals: &self.normals[start..end],
            joints: &self.joints[start * k..end * k],
            weights: &self.weights[start * k..end * k],
            per_vertex: k,
            joints_below: self.joints_below,
        }
    }
}

/// The part of the output one loop call writes: the vertices `first..first + positions.len()`.
pub(super) struct OutputChunk<'a> {
    /// Index in the mesh of the chunk's first vertex.
    pub first: usize,
    /// Skinned positions, world space.
    pub positions: &'a mut [Vec3],
    /// Skinned unit normals, world space (as long as `positions`).
    pub normals: &'a mut [Vec3],
}

impl<'o> OutputChunk<'o> {
    /// The input arrays of this chunk's vertices (`k` influences each, as a kernel knows it) and
    /// the output positions and normals, both as long as the chunk.
    #[inline(always)]
    pub(super) fn with_input<'a>(
        self,
        vertices: &Vertices<'a>,
        k: usize,
    ) -> (Vertices<'a>, &'o mut [Vec3], &'o mut [Vec3]) {
        let len = self.positions.len();
        let input = vertices.chunk(k, self.first, len);
        (input, self.positions, &mut self.normals[..len])
    }
}
