//! The teaching quaternion `q = w + xi + yj + zk = (w, u)`, written exactly as in the lecture.
//! The rest of the crate uses glam's `DQuat`; the two convert losslessly.

use glam::{DQuat, DVec3};
use std::ops::{Add, Mul, Neg, Sub};

use super::axis_angle::axis_angle_to_quat;

/// A quaternion `w + x i + y j + z k` with f64 components (not necessarily unit).
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Quaternion {
    /// The scalar part a.
    pub w: f64,
    /// The i component.
    pub x: f64,
    /// The j component.
    pub y: f64,
    /// The k component.
    pub z: f64,
}

impl Quaternion {
    /// The real unit 1.
    pub const ONE: Quaternion = Quaternion::new(1.0, 0.0, 0.0, 0.0);
    /// The imaginary unit i.
    pub const I: Quaternion = Quaternion::new(0.0, 1.0, 0.0, 0.0);
    /// The imaginary unit j.
    pub const J: Quaternion = Quaternion::new(0.0, 0.0, 1.0, 0.0);
    /// The imaginary unit k.
    pub const K: Quaternion = Quaternion::new(0.0, 0.0, 0.0, 1.0);

    /// `w + x i + y j + z k`.
    pub const fn new(w: f64, x: f64, y: f64, z: f64) -> Quaternion {
        Quaternion { w, x, y, z }
    }

    /// `(a, u)`: scalar part `a`, vector part `u`.
    pub fn from_scalar_vector(a: f64, u: DVec3) -> Quaternion {
        Quaternion::new(a, u.x, u.y, u.z)
    }

    /// The pure quaternion `0 + v` of a vector.
    pub fn pure(v: DVec3) -> Quaternion {
        Quaternion::from_scalar_vector(0.0, v)
    }

    /// The rotation by `angle` radians about `axis` (normalized here): `(cos θ/2, u sin θ/2)`;
    /// a zero axis gives 1.
    pub fn from_axis_angle(axis: DVec3, angle: f64) -> Quaternion {
        Quaternion::from(axis_angle_to_quat(axis, angle))
    }

    /// The scalar part.
    pub fn scalar(self) -> f64 {
        self.w
    }

    /// The vector part (x, y, z).
    pub fn vector(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }

    /// The conjugate `q* = (a, -u)`.
    pub fn conjugate(self) -> Quaternion {
        Quaternion::new(self.w, -self.x, -self.y, -self.z)
    }

    /// The four-vector dot product `q0 · q1` (cos Ω in slerp for unit quaternions).
    pub fn dot(self, rhs: Quaternion) -> f64 {
        self.w * rhs.w + self.x * rhs.x + self.y * rhs.y + self.z * rhs.z
    }

    /// `|q|² = q* q = a² + b² + c² + d²`.
    pub fn norm_squared(self) -> f64 {
        self.dot(self)
    }

    /// `|q| = sqrt(q* q)`.
    pub fn norm(self) -> f64 {
        self.norm_squared().sqrt()
    }

    /// `q⁻¹ = q* / |q|²`, or `None` for a zero (or non-finite) quaternion.
    pub fn inverse(self) -> Option<Quaternion> {
        let n2 = self.norm_squared();
        (n2 > 0.0 && n2.is_finite()).then(|| self.conjugate() * (1.0 / n2))
    }

    /// `q / |q|`, or `None` for a zero (or non-finite) quaternion.
    pub fn normalize(self) -> Option<Quaternion> {
        let n = self.norm();
        (n > 0.0 && n.is_finite()).then(|| self * (1.0 / n))
    }

    /// Rotates `v` by `q v q*` (for a unit `q`; a non-unit one also scales by |q|²).
    pub fn rotate(self, v: DVec3) -> DVec3 {
        (self * Quaternion::pure(v) * self.conjugate()).vector()
    }
}

impl Mul for Quaternion {
    type Output = Quaternion;
    /// The Hamilton product `(a, u)(b, v) = (ab - u·v, a v + b u + u × v)`.
    fn mul(self, rhs: Quaternion) -> Quaternion {
        let (a, u) = (self.w, self.vector());
        let (b, v) = (rhs.w, rhs.vector());
        Quaternion::from_scalar_vector(a * b - u.dot(v), a * v + b * u + u.cross(v))
    }
}

impl Mul<f64> for Quaternion {
    type Output = Quaternion;
    /// Scales all four components.
    fn mul(self, s: f64) -> Quaternion {
        Quaternion::new(self.w * s, self.x * s, self.y * s, self.z * s)
    }
}

impl Add for Quaternion {
    type Output = Quaternion;
    /// Component-wise sum.
    fn add(self, rhs: Quaternion) -> Quaternion {
        Quaternion::new(
            self.w + rhs.w,
            self.x + rhs.x,
            self.y + rhs.y,
            self.z + rhs.z,
        )
    }
}

impl Sub for Quaternion {
    type Output = Quaternion;
    /// Component-wise difference.
    fn sub(self, rhs: Quaternion) -> Quaternion {
        Quaternion::new(
            self.w - rhs.w,
            self.x - rhs.x,
            self.y - rhs.y,
            self.z - rhs.z,
        )
    }
}

impl Neg for Quaternion {
    type Output = Quaternion;
    /// `-q` (the same rotation as `q`).
    fn neg(self) -> Quaternion {
        self * -1.0
    }
}

impl From<DQuat> for Quaternion {
    fn from(q: DQuat) -> Quaternion {
        Quaternion::new(q.w, q.x, q.y, q.z)
    }
}

impl From<Quaternion> for DQuat {
    fn from(q: Quaternion) -> DQuat {
        DQuat::from_xyzw(q.x, q.y, q.z, q.w)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{unit_quat, vec3_in};
    use super::*;
    use proptest::prelude::*;

    const ONE: Quaternion = Quaternion::ONE;
    const I: Quaternion = Quaternion::I;
    const J: Quaternion = Quaternion::J;
    const K: Quaternion = Quaternion::K;

    #[test]
    fn the_full_multiplication_table() {
        let units = [ONE, I, J, K];
        // Row × column, as printed in the lecture.
        let table = [
            [ONE, I, J, K],
            [I, -ONE, K, -J],
            [J, -K, -ONE, I],
            [K, J, -I, -ONE],
        ];
        for (r, row) in table.iter().enumerate() {
            for (c, expected) in row.iter().enumerate() {
                assert_eq!(units[r] * units[c], *expected, "row {r} col {c}");
            }
        }
    }

    #[test]
    fn hamilton_identities_and_non_commutativity() {
        assert_eq!(I * I, -ONE);
        assert_eq!(J * J, -ONE);
        assert_eq!(K * K, -ONE);
        assert_eq!(I * J * K, -ONE);
        assert_eq!(I * J, -(J * I));
        assert_ne!(I * J, J * I);
    }

    #[test]
    fn conjugate_norm_and_inverse() {
        let q = Quaternion::new(1.0, 2.0, 3.0, 4.0);
        assert_eq!(q.conjugate(), Quaternion::new(1.0, -2.0, -3.0, -4.0));
        assert_eq!((q.conjugate() * q).w, 30.0);
        assert_eq!(q.norm(), 30f64.sqrt());
        let inv = q.inverse().unwrap();
        let e = q * inv - ONE;
        assert!(e.norm() < 1e-15);
        assert_eq!(Quaternion::default().inverse(), None);
        assert_eq!(Quaternion::default().normalize(), None);
        assert!((q.normalize().unwrap().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn quarter_turn_about_z_takes_x_to_y() {
        let q = Quaternion::from_axis_angle(DVec3::Z * 5.0, std::f64::consts::FRAC_PI_2);
        assert!((q.rotate(DVec3::X) - DVec3::Y).length() < 1e-15);
        assert_eq!(Quaternion::from_axis_angle(DVec3::ZERO, 1.0), ONE);
    }

    proptest! {
        #[test]
        fn hamilton_product_agrees_with_glam(a in unit_quat(), b in unit_quat()) {
            let ours = DQuat::from(Quaternion::from(a) * Quaternion::from(b));
            prop_assert!((ours - a * b).length() < 1e-15);
        }

        #[test]
        fn q_and_minus_q_rotate_alike(q in unit_quat(), v in vec3_in(10.0)) {
            let q = Quaternion::from(q);
            let r1 = q.rotate(v);
            let r2 = (-q).rotate(v);
            prop_assert!((r1 - r2).length() < 1e-13);
            prop_assert!((r1 - DQuat::from(q) * v).length() < 1e-13);
            prop_assert!((r1.length() - v.length()).abs() < 1e-13);
            // The rotated pure quaternion stays pure.
            prop_assert!((q * Quaternion::pure(v) * q.conjugate()).w.abs() < 1e-13);
        }

        #[test]
        fn product_is_generally_not_commutative(a in unit_quat(), b in unit_quat()) {
            let (qa, qb) = (Quaternion::from(a), Quaternion::from(b));
            let gap = (qa * qb - qb * qa).norm();
            // ab - ba = 2 u × v: zero exactly when the vector parts are parallel.
            prop_assert!((gap - 2.0 * qa.vector().cross(qb.vector()).length()).abs() < 1e-14);
        }
    }
}
