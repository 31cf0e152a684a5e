//! Dual-quaternion skinning (Kavan et al. 2007): each vertex averages its joints' unit dual
//! quaternions, each flipped into the hemisphere of the vertex's first (heaviest) influence, and
//! normalizes, so a blend of rotations stays a rotation (no candy-wrapper collapse). A palette
//! entry that is not rigid is split as `M = T·R·U` (Gram–Schmidt: `R` a rotation, `U`
//! upper-triangular scale and shear in mesh space); `U` is blended linearly first
//! (`v_s = Σ wᵢ Uᵢ v`), then the rigid parts as dual quaternions. When every entry is rigid (the
//! usual case) that step is skipped. The vectorized loops read, per frame, the palette moved
//! into each entry's hemisphere (for palettes up to [`ALIGNED_TABLE_MAX`] entries), so blending
//! needs no dot products.

use glam::{Affine3A, Mat3A, Quat, Vec3A, Vec4};

use super::kernels::{Cpu, OutputChunk, Vertices, portable};
use super::{RIGID_TOLERANCE, cofactor};

/// Palettes up to this many entries get, for every entry, a copy of the palette moved into its
/// hemisphere (vectorized loops; 64 entries make 128 KiB).
const ALIGNED_TABLE_MAX: usize = 64;

/// A rigid transform as a unit dual quaternion (`real` = rotation, `dual` = ½ t ⊗ real), both
/// stored as `Vec4` (x, y, z, w) so that blending is plain SIMD arithmetic.
#[derive(Copy, Clone, Debug, PartialEq)]
#[repr(C)]
pub(super) struct DualQuat {
    /// The rotation, as a unit quaternion.
    pub real: Vec4,
    /// Half the translation times the rotation, `½ t ⊗ real`.
    pub dual: Vec4,
}

impl DualQuat {
    /// The dual quaternion of `T(translation) · R(rotation)`.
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

/// The DQS palettes derived from `world_from_mesh`, reused between frames.
#[derive(Clone, Debug, Default)]
pub(super) struct DqsPalettes {
    /// Per palette entry, its rigid part `T·R` as a dual quaternion.
    dual: Vec<DualQuat>,
    /// Row `a` of `dual.len()` entries for every entry `a`: `dual` moved into `a`'s hemisphere;
    /// empty unless the palette is rigid, small and the loops read it.
    aligned: Vec<DualQuat>,
    /// Per palette entry, its scale/shear part `U` (mesh space); empty when every entry is rigid.
    shear: Vec<Mat3A>,
    /// Per palette entry, the cofactor of `shear` (maps normals); empty with `shear`.
    shear_cofactor: Vec<Mat3A>,
}

impl DqsPalettes {
    /// The DQS job of `vertices` for `palette` (`world_from_mesh` per skin joint), with the
    /// palettes it needs: the aligned table only when `cpu`'s loops read it.
    pub(super) fn job<'a>(
        &'a mut self,
        cpu: Cpu,
        vertices: Vertices<'a>,
        palette: &[Affine3A],
    ) -> DqsJob<'a> {
        let rigid = self.split(palette);
        self.align(rigid && cpu.reads_aligned_table());
        DqsJob {
            vertices,
            dual: &self.dual,
            aligned: &self.aligned,
            shear: &self.shear,
            shear_cofactor: &self.shear_cofactor,
        }
    }

    /// Splits every palette entry into its dual quaternion and scale/shear; returns whether
    /// every entry is rigid (the shear lists are then left empty, which selects the rigid loops).
    fn split(&mut self, palette: &[Affine3A]) -> bool {
        self.dual.clear();
        self.shear.clear();
        self.shear_cofactor.clear();
        let mut rigid = true;
        for m in palette {
            let (rotation, shear) = split_rigid(m.matrix3);
            rigid &= shear.abs_diff_eq(Mat3A::IDENTITY, RIGID_TOLERANCE);
            self.dual
                .push(DualQuat::from_rotation_translation(rotation, m.translation));
            self.shear.push(shear);
            self.shear_cofactor
                .push(cofactor(shear.x_axis, shear.y_axis, shear.z_axis));
        }
        if rigid {
            self.shear.clear();
            self.shear_cofactor.clear();
        }
        rigid
    }

    /// Fills the aligned table when `wanted` and the palette is small enough. Row `a`: the
    /// palette moved into entry `a`'s hemisphere, so that the vertex loop blends without a dot
    /// product per influence (a few hundred dot products and at most 128 KiB for a typical skin).
    fn align(&mut self, wanted: bool) {
        self.aligned.clear();
        if wanted && self.dual.len() <= ALIGNED_TABLE_MAX {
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
    }
}

/// What the DQS loops read for one frame.
pub(super) struct DqsJob<'a> {
    /// The mesh's bind-pose vertices and influences.
    pub vertices: Vertices<'a>,
    /// Per skin joint, the rigid part of `world_from_mesh` as a dual quaternion.
    pub dual: &'a [DualQuat],
    /// Empty, or row `a` of `dual.len()` entries for every entry `a`: `dual` moved into `a`'s
    /// hemisphere (saves the per-vertex dot products; only the x86-64 loops read it).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    pub aligned: &'a [DualQuat],
    /// Per skin joint, the scale/shear part of `world_from_mesh` (mesh space); empty when every
    /// entry is rigid.
    pub shear: &'a [Mat3A],
    /// Per skin joint, the cofactor of `shear`; empty with `shear`.
    pub shear_cofactor: &'a [Mat3A],
}

impl DqsJob<'_> {
    /// Skins the vertices of `out` with `cpu`'s loop; the vectorized loops cover rigid palettes,
    /// the portable one the rest.
    pub(super) fn run(&self, cpu: Cpu, out: OutputChunk) {
        match cpu {
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx2Fma(cpu) if self.shear.is_empty() => cpu.dqs(self, out),
            #[cfg(target_arch = "x86_64")]
            Cpu::Avx512(cpu) if self.shear.is_empty() => cpu.dqs(self, out),
            _ => portable::dqs(self, out),
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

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
}
