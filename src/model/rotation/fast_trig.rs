//! `sin_cos` for the hot Euler → quaternion path: Cody–Waite reduction to [-π/4, π/4] and the
//! fdlibm minimax kernels (about 1 ulp), several times faster than two libm calls. Arguments
//! beyond ±1e5 rad or non-finite fall back to the standard library.

/// Beyond this |x| (radians) the three-part reduction is not used.
const REDUCTION_LIMIT: f64 = 1e5;

// π/2 split in three (fdlibm's pio2_1, pio2_2, pio2_3): the first two have trailing zero bits, so
// k · part is exact for |k| < 2^20.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

// fdlibm __kernel_sin coefficients.
const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

// fdlibm __kernel_cos coefficients.
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

fn kernel_sin(x: f64) -> f64 {
    let z = x * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x + x * z * (S1 + z * r)
}

fn kernel_cos(x: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

/// `(sin x, cos x)` to about 1 ulp for |x| ≤ 1e5; the standard library's beyond.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > REDUCTION_LIMIT {
        return x.sin_cos();
    }
    let k = (x * TWO_OVER_PI).round();
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    // k is an integer below 2^17 in magnitude here.
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn assert_close(x: f64) {
        let (s, c) = sin_cos(x);
        let (s_std, c_std) = x.sin_cos();
        // Both are within about an ulp of the truth (all values are at most 1 in size).
        assert!((s - s_std).abs() < 3e-16, "sin {x}: {s} vs {s_std}");
        assert!((c - c_std).abs() < 3e-16, "cos {x}: {c} vs {c_std}");
    }

    #[test]
    fn special_points() {
        for x in [
            0.0,
            -0.0,
            1e-300,
            1e-8,
            0.5,
            std::f64::consts::FRAC_PI_4,
            std::f64::consts::FRAC_PI_2,
            3.0,
            std::f64::consts::PI,
            -7.5,
            99_999.0,
        ] {
            assert_close(x);
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(1e6);
        assert_eq!((s, c), 1e6f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan());
    }

    proptest! {
        #[test]
        fn agrees_with_the_standard_library(x in -20.0f64..20.0) {
            assert_close(x);
        }

        #[test]
        fn agrees_far_out(x in -1e5f64..1e5) {
            assert_close(x);
        }

        #[test]
        fn sin_is_relatively_accurate_near_zero(e in -300i32..0, m in 1.0f64..2.0) {
            let x = m * 2f64.powi(e);
            let (s, _) = sin_cos(x);
            prop_assert!((s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.sin().abs());
        }
    }
}
