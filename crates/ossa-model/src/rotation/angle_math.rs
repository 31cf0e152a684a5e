//! Scalar helpers shared by the rotation code: angle wrapping and a stable `sin(xΩ)/sin(Ω)`.

use std::f64::consts::{PI, TAU};

/// Wraps an angle (radians) into `[-π, π]`.
pub fn wrap_to_pi(angle: f64) -> f64 {
    if (-PI..=PI).contains(&angle) {
        return angle;
    }
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    // `rem_euclid` can round up to exactly TAU; keep the result inside the closed interval.
    wrapped.clamp(-PI, PI)
}

/// The angle `angle + 2πk` (integer k) closest to `reference`, in radians.
pub fn nearest_equivalent_angle(angle: f64, reference: f64) -> f64 {
    reference + wrap_to_pi(angle - reference)
}

/// `sin(x)/x`, exact at 0 and accurate for small `x` (Taylor series below 1e-4).
pub fn sinc(x: f64) -> f64 {
    let x2 = x * x;
    if x2 < 1e-8 {
        // Next term x^6/5040 < 2e-28 here.
        1.0 - x2 / 6.0 + x2 * x2 / 120.0
    } else {
        x.sin() / x
    }
}

/// `sin(t·omega) / sin(omega)` for `omega` in `[0, π)`, stable as `omega → 0` (limit `t`).
pub fn sin_ratio(t: f64, omega: f64) -> f64 {
    t * sinc(t * omega) / sinc(omega)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_lands_in_range_and_keeps_the_angle() {
        for &a in &[
            0.0,
            1.0,
            -1.0,
            PI,
            -PI,
            3.5,
            -3.5,
            10.0,
            -10.0,
            7.0 * PI,
            1e6,
        ] {
            let w = wrap_to_pi(a);
            assert!((-PI..=PI).contains(&w), "{a} -> {w}");
            let turns = (a - w) / TAU;
            assert!((turns - turns.round()).abs() < 1e-9, "{a} -> {w}");
        }
        assert_eq!(wrap_to_pi(3.0 * PI / 2.0), -PI / 2.0);
    }

    #[test]
    fn nearest_equivalent_angle_is_within_pi_of_reference() {
        assert!((nearest_equivalent_angle(-3.0, 3.0) - (TAU - 3.0)).abs() < 1e-15);
        assert!((nearest_equivalent_angle(0.1, 100.0 * TAU) - (100.0 * TAU + 0.1)).abs() < 1e-9);
    }

    #[test]
    fn sin_ratio_matches_direct_formula_and_limit() {
        for &(t, omega) in &[(0.3f64, 1.0f64), (0.7, 2.5), (0.5, 1e-3)] {
            let direct = (t * omega).sin() / omega.sin();
            assert!((sin_ratio(t, omega) - direct).abs() < 1e-14);
        }
        assert!((sin_ratio(0.25, 0.0) - 0.25).abs() < 1e-16);
        assert!((sin_ratio(0.25, 1e-9) - 0.25).abs() < 1e-16);
        // Around the Taylor switch the two branches agree.
        let below = sinc(0.99e-4);
        let above = sinc(1.01e-4);
        assert!((below - above).abs() < 1e-9);
    }
}
