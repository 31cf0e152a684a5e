//! The 2D warm-up: a unit complex number `z = cos θ + i sin θ` rotates a vector by `v' = z v`.

use glam::DVec2;
use std::ops::Mul;

/// A complex number `re + i·im`; unit ones are 2D rotations.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Complex {
    /// The real part.
    pub re: f64,
    /// The imaginary part.
    pub im: f64,
}

impl Complex {
    /// The multiplicative identity 1.
    pub const ONE: Complex = Complex { re: 1.0, im: 0.0 };
    /// The imaginary unit i (a quarter turn).
    pub const I: Complex = Complex { re: 0.0, im: 1.0 };

    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }

    /// The unit complex number of a rotation by `angle` radians: `cos θ + i sin θ`.
    pub fn from_angle(angle: f64) -> Complex {
        let (im, re) = angle.sin_cos();
        Complex { re, im }
    }

    /// The vector (x, y) read as `x + i y`.
    pub fn from_vector(v: DVec2) -> Complex {
        Complex { re: v.x, im: v.y }
    }

    /// The vector (Re, Im).
    pub fn to_vector(self) -> DVec2 {
        DVec2::new(self.re, self.im)
    }

    /// The conjugate `re - i·im` (the inverse rotation for unit numbers).
    pub fn conjugate(self) -> Complex {
        Complex {
            re: self.re,
            im: -self.im,
        }
    }

    /// The modulus `sqrt(re² + im²)`.
    pub fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// The argument in (-π, π] (the rotation angle of a unit number).
    pub fn angle(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// Rotates (and scales, if not unit) `v`: `v' = z v` read back as a vector.
    pub fn rotate(self, v: DVec2) -> DVec2 {
        (self * Complex::from_vector(v)).to_vector()
    }
}

impl Mul for Complex {
    type Output = Complex;
    /// `(a + ib)(c + id) = (ac - bd) + i(ad + bc)`.
    fn mul(self, rhs: Complex) -> Complex {
        Complex {
            re: self.re * rhs.re - self.im * rhs.im,
            im: self.re * rhs.im + self.im * rhs.re,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn i_squared_is_minus_one_and_i_is_a_quarter_turn() {
        assert_eq!(Complex::I * Complex::I, Complex::new(-1.0, 0.0));
        assert_eq!(Complex::I.rotate(DVec2::X), DVec2::Y);
        let z = Complex::from_angle(FRAC_PI_2);
        assert!((z.rotate(DVec2::new(2.0, 1.0)) - DVec2::new(-1.0, 2.0)).length() < 1e-15);
    }

    proptest! {
        #[test]
        fn multiplication_adds_angles_and_commutes(a in -3.0f64..3.0, b in -3.0f64..3.0) {
            let (za, zb) = (Complex::from_angle(a), Complex::from_angle(b));
            let ab = za * zb;
            prop_assert!((ab.re - (a + b).cos()).abs() < 1e-15 && (ab.im - (a + b).sin()).abs() < 1e-15);
            prop_assert_eq!(za * zb, zb * za);
            prop_assert!(((za * za.conjugate()).re - 1.0).abs() < 1e-15);
        }

        #[test]
        fn rotation_matches_the_rotation_matrix(a in -3.0f64..3.0, x in -5.0f64..5.0, y in -5.0f64..5.0) {
            let v = DVec2::new(x, y);
            let expected = glam::DMat2::from_angle(a) * v;
            let rotated = Complex::from_angle(a).rotate(v);
            prop_assert!((rotated - expected).length() < 1e-14);
            prop_assert!((rotated.length() - v.length()).abs() < 1e-14);
        }
    }
}
