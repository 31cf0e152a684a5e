//! Linear blend skinning: `v' = (Σ wᵢ Mᵢ) v`. Normals use the cofactor of the blended linear
//! part (exact for any invertible blend, including scale): the blended matrix itself when every
//! palette entry is a rotation times a uniform scale (the usual case), else a blend of each
//! entry's cofactor.

use glam::{Affine3A, Mat3A};

use super::kernels::{Cpu, OutputChunk, Vertices, portable};
use super::{RIGID_TOLERANCE, cofactor};

/// The LBS palette of normal matrices, reused between frames.
#[derive(Clone, Debug, Default)]
pub(super) struct LbsPalettes {
    /// Per palette entry, the cofactor of its linear part (zero translation); empty when every
    /// entry is conformal and normals follow the blended matrix.
    normal_palette: Vec<Affine3A>,
}

impl LbsPalettes {
    /// The LBS job of `vertices` for `palette` (`world_from_mesh` per skin joint), with the
    /// normal palette it needs.
    pub(super) fn job<'a>(
        &'a mut self,
        vertices: Vertices<'a>,
        palette: &'a [Affine3A],
    ) -> LbsJob<'a> {
        self.normal_palette.clear();
        if !palette.iter().all(|m| is_conformal(m.matrix3)) {
            self.normal_palette.extend(palette.iter().map(|m| {
                let l = m.matrix3;
                Affine3A::from_mat3(cofactor(l.x_axis, l.y_axis, l.z_axis).into())
            }));
        }
        LbsJob {
            vertices,
            palette,
            normal_palette: &self.normal_palette,
        }
    }
}

/// What the LBS loops read for one frame.
pub(super) struct LbsJob<'a> {
    /// The mesh's bind-pose vertices and influences.
    pub vertices: Vertices<'a>,
    /// `world_from_mesh` per skin joint.
    pub palette: &'a [Affine3A],
    /// Per skin joint, the cofactor of `palette`'s linear part (zero translation); empty when
    /// normals follow the blended matrix.
    pub normal_palette: &'a [Affine3A],
}

impl LbsJob<'_> {
    /// Skins the vertices of `out` with `cpu`'s loop.
    pub(super) fn run(&self, cpu: Cpu, out: OutputChunk) {
        match cpu {
            Cpu::Portable => portable::lbs(self, out),
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx2Fma(cpu) => cpu.lbs(self, out),
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx512(cpu) => cpu.lbs(self, out),
        }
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
