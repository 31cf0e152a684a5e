//! Cubic Bézier segments of a curve in the (time, value) plane: evaluation at a time (solving the
//! time polynomial for the curve parameter) and the handle correction that keeps time monotonic.

/// A cubic Bézier from `(t0, v0)` to `(t3, v3)` with inner control points `(t1, v1)`, `(t2, v2)`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Segment {
    /// Times of the four control points.
    pub t: [f64; 4],
    /// Values of the four control points.
    pub v: [f64; 4],
}

/// Bernstein form of a cubic at parameter `u`; exact at `u = 0` (returns `p[0]`) and `u = 1`.
#[inline]
fn cubic(p: [f64; 4], u: f64) -> f64 {
    let s = 1.0 - u;
    s * s * s * p[0] + 3.0 * s * s * u * p[1] + 3.0 * s * u * u * p[2] + u * u * u * p[3]
}

/// Derivative of [`cubic`] with respect to `u`.
#[inline]
fn cubic_derivative(p: [f64; 4], u: f64) -> f64 {
    let s = 1.0 - u;
    3.0 * (s * s * (p[1] - p[0]) + 2.0 * s * u * (p[2] - p[1]) + u * u * (p[3] - p[2]))
}

impl Segment {
    /// The segment between keys `(t0, v0)` and `(t3, v3)` with handle offsets `right` (of the first
    /// key) and `left` (of the second), each `(dt, dv)`. Handles are corrected so that time is
    /// monotonic along the segment: each handle's time offset is kept inside the segment, and when
    /// the two together reach past each other both are shortened by the same factor (their
    /// directions are kept).
    #[inline]
    pub fn new(t0: f64, v0: f64, right: (f64, f64), left: (f64, f64), t3: f64, v3: f64) -> Segment {
        let span = t3 - t0;
        let (mut h1, mut d1) = (right.0.max(0.0), right.1);
        let (mut h2, mut d2) = ((-left.0).max(0.0), left.1);
        if right.0 < 0.0 {
            d1 = 0.0;
        }
        if left.0 > 0.0 {
            d2 = 0.0;
        }
        let total = h1 + h2;
        if total > span && total > 0.0 {
            let k = span / total;
            h1 *= k;
            d1 *= k;
            h2 *= k;
            d2 *= k;
        }
        Segment {
            t: [t0, t0 + h1, t3 - h2, t3],
            v: [v0, v0 + d1, v3 + d2, v3],
        }
    }

    /// Whether the inner control points sit at a third and two thirds of the segment's time, so
    /// that time is linear in the curve parameter (the glTF CUBICSPLINE case).
    #[inline]
    pub fn has_uniform_time(&self) -> bool {
        let span = self.t[3] - self.t[0];
        let eps = 1e-12 * span.abs().max(1e-300);
        (self.t[1] - (self.t[0] + span / 3.0)).abs() <= eps
            && (self.t[2] - (self.t[3] - span / 3.0)).abs() <= eps
    }

    /// The curve parameter `u` in [0, 1] at which the segment reaches `time` (Newton steps on the
    /// monotonic time polynomial, kept inside a shrinking bracket).
    #[inline]
    pub fn parameter_at(&self, time: f64) -> f64 {
        let span = self.t[3] - self.t[0];
        if span <= 0.0 {
            return 0.0;
        }
        let mut u = ((time - self.t[0]) / span).clamp(0.0, 1.0);
        if self.has_uniform_time() {
            return u;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..40 {
            let x = cubic(self.t, u) - time;
            if x.abs() <= 1e-13 * span {
                break;
            }
            if x > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let d = cubic_derivative(self.t, u);
            let next = if d > 1e-12 * span {
                u - x / d
            } else {
                f64::NAN
            };
            u = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-15 {
                break;
            }
        }
        u
    }

    /// The value at `time` (inside the segment).
    #[inline]
    pub fn value_at(&self, time: f64) -> f64 {
        if time <= self.t[0] {
            return self.v[0];
        }
        if time >= self.t[3] {
            return self.v[3];
        }
        cubic(self.v, self.parameter_at(time))
    }

    /// The point at curve parameter `u` (time, value), for drawing.
    pub fn point(&self, u: f64) -> (f64, f64) {
        (cubic(self.t, u), cubic(self.v, u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirds_handles_are_the_hermite_cubic() {
        // x(t) = t³ on [0, 1]: slopes 0 and 3 → handles (1/3, 0) and (-1/3, -1).
        let s = Segment::new(0.0, 0.0, (1.0 / 3.0, 0.0), (-1.0 / 3.0, -1.0), 1.0, 1.0);
        assert!(s.has_uniform_time());
        for t in [0.0, 0.1, 0.5, 0.77, 1.0] {
            assert!((s.value_at(t) - t * t * t).abs() < 1e-14, "t = {t}");
        }
    }

    #[test]
    fn skewed_handles_solve_time_exactly() {
        let s = Segment::new(1.0, 2.0, (0.9, 3.0), (-0.05, 0.4), 2.0, -1.0);
        for i in 0..=100 {
            let u = i as f64 / 100.0;
            let (t, v) = s.point(u);
            assert!((s.value_at(t) - v).abs() < 1e-9, "u = {u}");
        }
    }

    #[test]
    fn overlong_handles_are_shortened_to_stay_monotonic() {
        let s = Segment::new(0.0, 0.0, (2.0, 2.0), (-2.0, 2.0), 1.0, 0.0);
        assert!(s.t[1] <= s.t[2] + 1e-15);
        let mut last = f64::NEG_INFINITY;
        for i in 0..=1000 {
            let (t, _) = s.point(i as f64 / 1000.0);
            assert!(t >= last - 1e-12);
            last = t;
        }
    }
}
