//! Interpolation jobs for the rotation lab and `ossa interp`: key orientations, a method (Euler
//! lerp, element-wise matrix lerp, nlerp, slerp in either of the lecture's formulas, squad) and
//! samples that carry what the lecture asks to look at: the matrix the method produces, its
//! determinant and orthogonality error, the angle turned from the start and the angular speed.

use std::fmt;
use std::str::FromStr;

use glam::{DMat3, DQuat};

use super::euler::{euler_to_quat, quat_to_euler};
use super::euler_nearest::quat_to_euler_nearest;
use super::euler_order::EulerOrder;
use super::interp::{nlerp, rotation_angle, slerp, slerp_power};
use super::matrix::{determinant, numerical_rank, orthogonality_error, orthonormalize_polar};
use super::naive_lerp::{euler_lerp, matrix_lerp};
use super::squad::{squad, squad_control};

/// How far from 1 the length of a key may be for [`InterpolationJob::validate`].
pub const UNIT_TOLERANCE: f64 = 1e-9;

/// Below this ratio σ_min/σ_max a matrix lerp counts as rank-deficient: it has no polar factor
/// (a half-turn pair halfway is rank 1 up to rounding, ~1e-16, which would pick the factor).
const POLAR_RANK_TOLERANCE: f64 = 1e-10;

/// The step (in t) of the central difference [`InterpolationJob::sample`] uses for its speed.
const SPEED_STEP: f64 = 1e-6;

/// An interpolation method between key orientations.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum InterpMethod {
    /// Per-angle lerp of the keys' Euler angles in this order (each key's angles nearest the
    /// previous key's).
    Euler(EulerOrder),
    /// Element-wise lerp of the keys' 3×3 matrices (not a rotation in between).
    Matrix,
    /// Normalized lerp of the quaternions: slerp's path, not at constant speed.
    Nlerp,
    /// Slerp by the sine formula `sin((1−t)Ω)/sin Ω · q0 + sin(tΩ)/sin Ω · q1`.
    Slerp,
    /// Slerp by the power formula `(q1 q0⁻¹)^t q0`.
    SlerpPower,
    /// Shoemake's squad through all keys (C¹ at the inner keys); needs 3 or more keys.
    Squad,
}

impl InterpMethod {
    /// The command-line names [`FromStr`] accepts (`euler` also as `euler-ORDER`).
    pub const NAMES: [&'static str; 6] =
        ["euler", "matrix", "nlerp", "slerp", "slerp-power", "squad"];

    /// The bare name: `euler`, `matrix`, `nlerp`, `slerp`, `slerp-power` or `squad`.
    pub fn name(self) -> &'static str {
        match self {
            InterpMethod::Euler(_) => "euler",
            InterpMethod::Matrix => "matrix",
            InterpMethod::Nlerp => "nlerp",
            InterpMethod::Slerp => "slerp",
            InterpMethod::SlerpPower => "slerp-power",
            InterpMethod::Squad => "squad",
        }
    }

    /// The fewest keys the method needs: 3 for squad (with 2 it is just slerp), else 2.
    pub fn min_keys(self) -> usize {
        match self {
            InterpMethod::Squad => 3,
            _ => 2,
        }
    }

    /// Whether [`InterpolationJob::shortest_arc`] matters (the quaternion methods; Euler and
    /// matrix lerp do not see the sign of a quaternion).
    pub fn uses_hemisphere(self) -> bool {
        !matches!(self, InterpMethod::Euler(_) | InterpMethod::Matrix)
    }
}

/// Prints the name, with the order for Euler (`euler-ZYX`), so that it parses back.
impl fmt::Display for InterpMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            InterpMethod::Euler(order) => write!(f, "euler-{order}"),
            other => f.write_str(other.name()),
        }
    }
}

/// The error for a string that is not an interpolation method.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown interpolation method '{0}' (expected euler, euler-ORDER, matrix, nlerp, slerp, slerp-power or squad)"
)]
pub struct ParseInterpMethodError(pub String);

/// Parses the names in [`InterpMethod::NAMES`]; plain `euler` is `Euler(XYZ)`.
impl FromStr for InterpMethod {
    type Err = ParseInterpMethodError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let method = match s {
            "euler" => Some(InterpMethod::Euler(EulerOrder::XYZ)),
            "matrix" => Some(InterpMethod::Matrix),
            "nlerp" => Some(InterpMethod::Nlerp),
            "slerp" => Some(InterpMethod::Slerp),
            "slerp-power" => Some(InterpMethod::SlerpPower),
            "squad" => Some(InterpMethod::Squad),
            _ => s
                .strip_prefix("euler-")
                .and_then(EulerOrder::parse)
                .map(InterpMethod::Euler),
        };
        method.ok_or_else(|| ParseInterpMethodError(s.to_string()))
    }
}

/// Why an interpolation job cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InterpError {
    /// Fewer keys than the method needs.
    #[error("{method} needs at least {needed} keys, got {got}")]
    TooFewKeys {
        /// The method's name.
        method: &'static str,
        /// The fewest keys it takes.
        needed: usize,
        /// How many the job has.
        got: usize,
    },
    /// A key has a NaN or infinite component.
    #[error("key {index} is not finite")]
    NotFinite {
        /// The key's index (0 = the first).
        index: usize,
    },
    /// A key is not a unit quaternion.
    #[error("key {index} is not a unit quaternion (length {length})")]
    NotUnit {
        /// The key's index (0 = the first).
        index: usize,
        /// Its length.
        length: f64,
    },
}

/// One sample of an interpolation.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct InterpSample {
    /// The parameter in [0, 1] across all keys.
    pub t: f64,
    /// The orientation (for `Matrix`: the rotation of the polar factor of `matrix`).
    pub quat: DQuat,
    /// What the method produces (for `Matrix` the raw lerp, in general not a rotation).
    pub matrix: DMat3,
    /// `det matrix`.
    pub det: f64,
    /// `‖matrixᵀ matrix − I‖_F`.
    pub orthogonality_error: f64,
    /// The rotation angle (radians, in [0, π]) from the sample at t = 0 to `quat`.
    pub angle_from_start: f64,
    /// Radians per unit t, by finite differences of the method's own samples.
    pub angular_speed: f64,
}

/// Key orientations, a method and the hemisphere rule: everything an interpolation needs.
#[derive(Clone, Debug, PartialEq)]
pub struct InterpolationJob {
    /// The key orientations (unit quaternions), first to last.
    pub keys: Vec<DQuat>,
    /// How to interpolate between them.
    pub method: InterpMethod,
    /// Flip each key into its predecessor's hemisphere (q vs −q) so the quaternion methods take
    /// the short way; off, they may go the long way round (2π − Ω instead of Ω).
    pub shortest_arc: bool,
}

impl InterpolationJob {
    /// A job over `keys` with `method`, taking the shortest arc.
    pub fn new(keys: Vec<DQuat>, method: InterpMethod) -> InterpolationJob {
        InterpolationJob {
            keys,
            method,
            shortest_arc: true,
        }
    }

    /// Checks the key count (at least [`InterpMethod::min_keys`]) and that every key is a finite
    /// unit quaternion (within [`UNIT_TOLERANCE`]).
    pub fn validate(&self) -> Result<(), InterpError> {
        let needed = self.method.min_keys();
        if self.keys.len() < needed {
            return Err(InterpError::TooFewKeys {
                method: self.method.name(),
                needed,
                got: self.keys.len(),
            });
        }
        for (index, key) in self.keys.iter().enumerate() {
            if !key.is_finite() {
                return Err(InterpError::NotFinite { index });
            }
            let length = key.length();
            if (length - 1.0).abs() > UNIT_TOLERANCE {
                return Err(InterpError::NotUnit { index, length });
            }
        }
        Ok(())
    }

    /// The segment (keys `i`, `i + 1`) and the local parameter in [0, 1] of `t` in [0, 1];
    /// segments are uniform in t. `t` is clamped; NaN counts as 0.
    pub fn segment(&self, t: f64) -> (usize, f64) {
        let segments = self.keys.len().saturating_sub(1).max(1);
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let s = t * segments as f64;
        let index = (s.floor() as usize).min(segments - 1);
        (index, s - index as f64)
    }

    /// The sample at `t` in [0, 1] (clamped); its `angular_speed` is a central difference with a
    /// step of 1e-6. Never panics, also for jobs that do not validate (no keys: the identity).
    /// A `Matrix` lerp without a polar factor gets its segment's first key here (in
    /// [`run`](Self::run), the previous sample's orientation).
    pub fn sample(&self, t: f64) -> InterpSample {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let (quat, matrix) = self.evaluate(t, None);
        let (lo, hi) = ((t - SPEED_STEP).max(0.0), (t + SPEED_STEP).min(1.0));
        let speed =
            rotation_angle(self.evaluate(lo, None).0, self.evaluate(hi, None).0) / (hi - lo);
        let start = self.evaluate(0.0, None).0;
        make_sample(t, quat, matrix, rotation_angle(start, quat), speed)
    }

    /// Clears `out` and fills it with `steps + 1` samples at t = k / steps (one at t = 0 when
    /// `steps` is 0); `angular_speed` by central differences of these samples, one-sided at the
    /// ends. Allocates `steps + 1` samples: callers bound `steps`.
    pub fn run(&self, steps: usize, out: &mut Vec<InterpSample>) {
        out.clear();
        out.reserve(steps + 1);
        let t_of = |k: usize| {
            if steps == 0 {
                0.0
            } else {
                k as f64 / steps as f64
            }
        };
        let mut previous = None;
        for k in 0..=steps {
            let t = t_of(k);
            let (quat, matrix) = self.evaluate(t, previous);
            previous = Some(quat);
            let from_start = out.first().map_or(0.0, |s| rotation_angle(s.quat, quat));
            out.push(make_sample(t, quat, matrix, from_start, 0.0));
        }
        for k in 0..out.len() {
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(steps));
            if hi > lo {
                let turned = rotation_angle(out[lo].quat, out[hi].quat);
                out[k].angular_speed = turned / (out[hi].t - out[lo].t);
            }
        }
    }

    /// The orientation and the produced matrix at `t` in [0, 1]. `previous` is the orientation
    /// of the sample before (for `Matrix` where the lerp has no polar factor).
    fn evaluate(&self, t: f64, previous: Option<DQuat>) -> (DQuat, DMat3) {
        let (k0, k1) = match self.keys.as_slice() {
            [] => return (DQuat::IDENTITY, DMat3::IDENTITY),
            [only] => return (*only, DMat3::from_quat(*only)),
            [first, second, ..] => (*first, *second),
        };
        let (index, u) = self.segment(t);
        let (k0, k1) = self
            .keys
            .get(index..index + 2)
            .map_or((k0, k1), |pair| (pair[0], pair[1]));
        let short = self.shortest_arc;
        let quat = match self.method {
            InterpMethod::Euler(order) => {
                let (a0, a1) = self.euler_keys(order, index);
                euler_to_quat(order, euler_lerp(a0, a1, u))
            }
            InterpMethod::Matrix => {
                let m = matrix_lerp(DMat3::from_quat(k0), DMat3::from_quat(k1), u);
                // Near rank 3 the polar factor is decided by rounding noise: none then.
                let polar = (numerical_rank(m, POLAR_RANK_TOLERANCE) == 3)
                    .then(|| orthonormalize_polar(m))
                    .flatten()
                    .map(|r| DQuat::from_mat3(&r));
                let quat = polar.unwrap_or(previous.unwrap_or(k0));
                let quat = if quat.dot(k0) < 0.0 { -quat } else { quat };
                return (quat, m);
            }
            InterpMethod::Nlerp => nlerp(k0, k1, u, short),
            InterpMethod::Slerp => slerp(k0, k1, u, short),
            InterpMethod::SlerpPower => slerp_power(k0, k1, u, short),
            InterpMethod::Squad => self.squad_segment(index, u),
        };
        (quat, DMat3::from_quat(quat))
    }

    /// The Euler angles of keys `index` and `index + 1`: the first key's principal angles, each
    /// later key's angles nearest the key before.
    fn euler_keys(&self, order: EulerOrder, index: usize) -> ([f64; 3], [f64; 3]) {
        let mut current = self
            .keys
            .first()
            .map_or([0.0; 3], |&k| quat_to_euler(order, k).angles);
        let mut before = current;
        for &key in self.keys.iter().take(index + 2).skip(1) {
            before = current;
            current = quat_to_euler_nearest(order, key, current).angles;
        }
        (before, current)
    }

    /// Squad on segment `index` at local `u`, the keys flipped into their predecessors'
    /// hemispheres first when `shortest_arc`.
    fn squad_segment(&self, index: usize, u: f64) -> DQuat {
        let last = self.keys.len().saturating_sub(1);
        // window[n] is key index − 1 + n (clamped to the ends), aligned along the way.
        let mut window = [DQuat::IDENTITY; 4];
        let mut aligned = DQuat::IDENTITY;
        for (n, &key) in self.keys.iter().enumerate().take(index + 3) {
            aligned = if n > 0 && self.shortest_arc && aligned.dot(key) < 0.0 {
                -key
            } else {
                key
            };
            for (slot, w) in window.iter_mut().enumerate() {
                if (index + slot).clamp(1, last + 1) - 1 == n {
                    *w = aligned;
                }
            }
        }
        let [prev, q0, q1, next] = window;
        let a0 = squad_control(prev, q0, q1);
        let a1 = squad_control(q0, q1, next);
        squad(q0, a0, a1, q1, u)
    }
}

fn make_sample(
    t: f64,
    quat: DQuat,
    matrix: DMat3,
    angle_from_start: f64,
    angular_speed: f64,
) -> InterpSample {
    InterpSample {
        t,
        quat,
        matrix,
        det: determinant(matrix),
        orthogonality_error: orthogonality_error(matrix),
        angle_from_start,
        angular_speed,
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{assert_same_rotation, rotation_distance};
    use super::*;
    use glam::DVec3;
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    fn pair() -> (DQuat, DQuat) {
        (
            DQuat::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.4),
            DQuat::from_axis_angle(DVec3::new(-3.0, 0.5, 1.0).normalize(), 2.2),
        )
    }

    fn run(job: &InterpolationJob, steps: usize) -> Vec<InterpSample> {
        let mut out = Vec::new();
        job.run(steps, &mut out);
        out
    }

    #[test]
    fn method_names_round_trip() {
        for name in InterpMethod::NAMES {
            let method: InterpMethod = name.parse().unwrap();
            assert_eq!(method.name(), name);
            assert_eq!(method.to_string().parse::<InterpMethod>(), Ok(method));
        }
        let zyx: InterpMethod = "euler-ZYX".parse().unwrap();
        assert_eq!(zyx, InterpMethod::Euler(EulerOrder::ZYX));
        assert_eq!(zyx.to_string(), "euler-ZYX");
        assert!("lerp".parse::<InterpMethod>().is_err());
        assert!("euler-ZZX".parse::<InterpMethod>().is_err());
    }

    #[test]
    fn slerp_speed_is_constant_and_equals_the_angle_between_the_keys() {
        let (q0, q1) = pair();
        let omega = rotation_distance(q0, q1);
        for method in [InterpMethod::Slerp, InterpMethod::SlerpPower] {
            let samples = run(&InterpolationJob::new(vec![q0, q1], method), 64);
            assert_eq!(samples.len(), 65);
            for s in &samples {
                assert!((s.angular_speed - omega).abs() < 1e-9, "{method}: {s:?}");
                assert!(
                    (s.angle_from_start - s.t * omega).abs() < 1e-9,
                    "{method}: {s:?}"
                );
                assert!(s.orthogonality_error < 1e-14 && (s.det - 1.0).abs() < 1e-14);
            }
        }
        // The single-sample path agrees with the run.
        let job = InterpolationJob::new(vec![q0, q1], InterpMethod::Slerp);
        assert!((job.sample(0.3).angular_speed - omega).abs() < 1e-7);
    }

    #[test]
    fn both_slerp_formulas_agree() {
        let (q0, q1) = pair();
        for shortest_arc in [true, false] {
            for keys in [vec![q0, q1], vec![q0, -q1], vec![q1, q0, -q0]] {
                let job = |method| InterpolationJob {
                    keys: keys.clone(),
                    method,
                    shortest_arc,
                };
                let a = run(&job(InterpMethod::Slerp), 50);
                let b = run(&job(InterpMethod::SlerpPower), 50);
                for (x, y) in a.iter().zip(&b) {
                    assert!((x.quat - y.quat).length() < 1e-12, "{x:?} vs {y:?}");
                }
            }
        }
    }

    #[test]
    fn nlerp_midpoint_is_slerp_midpoint_but_its_speed_bulges() {
        let (q0, q1) = pair();
        let nl = run(
            &InterpolationJob::new(vec![q0, q1], InterpMethod::Nlerp),
            10,
        );
        let sl = run(
            &InterpolationJob::new(vec![q0, q1], InterpMethod::Slerp),
            10,
        );
        assert_same_rotation(nl[5].quat, sl[5].quat, 1e-15);
        // nlerp runs faster in the middle than at the ends.
        assert!(nl[5].angular_speed > nl[0].angular_speed * 1.1, "{nl:?}");
    }

    #[test]
    fn euler_lerp_through_a_locked_key_strays_from_slerp() {
        // XYZ (0, 90°, 0) = Ry(90°) (a locked key) to (90°, 0, 0) = Rx(90°). Euler lerp's midpoint
        // is Rx(45°) Ry(45°) = (c², cs, cs, s²) with c, s = cos, sin 22.5°; slerp's is
        // (2, 1, 1, 0)/√6. Their dot is (1 + √2)/√6, so they differ by a rotation of angle θ with
        // cos θ = 2·dot² − 1 = 2√2/3, i.e. θ = asin(1/3) = 19.47°.
        let order = EulerOrder::XYZ;
        let q0 = euler_to_quat(order, [0.0, FRAC_PI_2, 0.0]);
        let q1 = euler_to_quat(order, [FRAC_PI_2, 0.0, 0.0]);
        let euler = InterpolationJob::new(vec![q0, q1], InterpMethod::Euler(order));
        let slerp = InterpolationJob::new(vec![q0, q1], InterpMethod::Slerp);
        let gap = rotation_distance(euler.sample(0.5).quat, slerp.sample(0.5).quat);
        assert!((gap - (1.0f64 / 3.0).asin()).abs() < 1e-12, "{gap}");
        assert!((gap.to_degrees() - 19.47).abs() < 0.005);
        // Both still hit the keys. The Euler path q(t) = Rx(90°t) Ry(90°(1 − t)) turns at
        // ω = (π/2)(e_x − Rx e_y), |ω| = π/√2 = 2.2214 rad per unit t (constant): 127.3° of
        // turning where the geodesic needs 120°.
        assert_same_rotation(euler.sample(0.0).quat, q0, 1e-12);
        assert_same_rotation(euler.sample(1.0).quat, q1, 1e-12);
        for s in run(&euler, 200) {
            assert!((s.angular_speed - PI / 2f64.sqrt()).abs() < 1e-4, "{s:?}");
        }
        assert!((rotation_distance(q0, q1) - TAU / 3.0).abs() < 1e-12);
    }

    #[test]
    fn euler_keys_take_the_nearest_angles() {
        // 170° → -170° about z: the nearest angles go on through 180°, not back through 0.
        let order = EulerOrder::XYZ;
        let q0 = euler_to_quat(order, [0.0, 0.0, 170f64.to_radians()]);
        let q1 = euler_to_quat(order, [0.0, 0.0, -170f64.to_radians()]);
        let job = InterpolationJob::new(vec![q0, q1], InterpMethod::Euler(order));
        assert_same_rotation(job.sample(0.5).quat, DQuat::from_rotation_z(PI), 1e-12);
    }

    #[test]
    fn matrix_lerp_of_a_half_turn_collapses() {
        for axis in [DVec3::Z, DVec3::new(1.0, -2.0, 0.5).normalize()] {
            // About z from the identity the matrices are exact: I and diag(−1, −1, 1).
            let (q0, q1) = if axis == DVec3::Z {
                (DQuat::IDENTITY, DQuat::from_xyzw(0.0, 0.0, 1.0, 0.0))
            } else {
                let q0 = DQuat::from_rotation_x(0.3);
                (q0, DQuat::from_axis_angle(axis, PI) * q0)
            };
            let job = InterpolationJob::new(vec![q0, q1], InterpMethod::Matrix);
            let samples = run(&job, 4);
            let mid = samples[2];
            assert!(mid.det.abs() < 1e-12, "{mid:?}");
            // ½(R1 + R2) = R1 (I + R_u(π))/2 = R1 u uᵀ: rank 1.
            assert_eq!(numerical_rank(mid.matrix, 1e-9), 1, "{mid:?}");
            assert!(mid.orthogonality_error > 1.0);
            // Elsewhere det = (1 − 2t)² > 0 and the polar factor is one of the keys.
            assert!((samples[1].det - 0.25).abs() < 1e-12, "{:?}", samples[1]);
            assert_same_rotation(samples[1].quat, q0, 1e-9);
            assert_same_rotation(samples[3].quat, q1, 1e-9);
            // No polar factor (exactly singular about z; rank 1 up to rounding otherwise, where
            // the noise would decide the factor): the previous sample's orientation.
            assert_eq!(mid.quat, samples[1].quat, "{axis}");
            if axis == DVec3::Z {
                assert_eq!(mid.det, 0.0);
            }
        }
    }

    #[test]
    fn the_long_way_turns_two_pi_minus_omega() {
        let (q0, q1) = pair();
        let omega = rotation_distance(q0, q1);
        for method in [InterpMethod::Slerp, InterpMethod::SlerpPower] {
            for far in [q1, -q1] {
                // The long way: q1 put in the far hemisphere, no fix.
                let q1_far = if q0.dot(far) < 0.0 { far } else { -far };
                let long = InterpolationJob {
                    keys: vec![q0, q1_far],
                    method,
                    shortest_arc: false,
                };
                for s in run(&long, 40) {
                    assert!((s.angular_speed - (TAU - omega)).abs() < 1e-9, "{s:?}");
                }
                let short = InterpolationJob::new(vec![q0, q1_far], method);
                assert!((run(&short, 40)[7].angular_speed - omega).abs() < 1e-9);
            }
        }
        // nlerp the long way also turns 2π − Ω in all (its speed is uneven).
        let long = InterpolationJob {
            keys: vec![q0, -q1],
            method: InterpMethod::Nlerp,
            shortest_arc: false,
        };
        let samples = run(&long, 2000);
        let turned: f64 = samples
            .windows(2)
            .map(|w| rotation_distance(w[0].quat, w[1].quat))
            .sum();
        assert!((turned - (TAU - omega)).abs() < 1e-9, "{turned}");
    }

    #[test]
    fn squad_passes_through_every_key() {
        let keys = vec![
            DQuat::IDENTITY,
            -DQuat::from_rotation_x(1.0),
            DQuat::from_axis_angle(DVec3::new(0.0, 1.0, 1.0).normalize(), 1.5),
            DQuat::from_rotation_z(-0.5),
        ];
        let job = InterpolationJob::new(keys.clone(), InterpMethod::Squad);
        job.validate().unwrap();
        let samples = run(&job, 30);
        for (n, key) in keys.iter().enumerate() {
            assert_same_rotation(samples[10 * n].quat, *key, 1e-12);
        }
        // Short way everywhere: no step turns more than a few times the mean step.
        let steps: Vec<f64> = samples
            .windows(2)
            .map(|w| rotation_distance(w[0].quat, w[1].quat))
            .collect();
        assert!(steps.iter().all(|&s| s < 0.3), "{steps:?}");
        // Without the fix the first segment goes the long way: 2π − 1 rad in 10 steps.
        let long = InterpolationJob {
            shortest_arc: false,
            ..job
        };
        let first = rotation_distance(long.sample(0.0).quat, long.sample(1.0 / 30.0).quat);
        assert!(first > 0.4, "{first}");
    }

    #[test]
    fn validation_names_the_problem() {
        let q = DQuat::IDENTITY;
        let too_few = InterpolationJob::new(vec![q, q], InterpMethod::Squad).validate();
        assert_eq!(
            too_few,
            Err(InterpError::TooFewKeys {
                method: "squad",
                needed: 3,
                got: 2
            })
        );
        assert!(
            InterpolationJob::new(vec![q, q], InterpMethod::Slerp)
                .validate()
                .is_ok()
        );
        let nan = DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0);
        assert_eq!(
            InterpolationJob::new(vec![q, nan], InterpMethod::Nlerp).validate(),
            Err(InterpError::NotFinite { index: 1 })
        );
        let long = InterpolationJob::new(vec![q * 2.0, q], InterpMethod::Nlerp).validate();
        assert!(matches!(long, Err(InterpError::NotUnit { index: 0, .. })));
        assert!(
            too_few
                .unwrap_err()
                .to_string()
                .contains("squad needs at least 3 keys")
        );
    }

    #[test]
    fn invalid_jobs_and_odd_parameters_do_not_panic() {
        let empty = InterpolationJob::new(Vec::new(), InterpMethod::Squad);
        assert_eq!(empty.sample(0.5).quat, DQuat::IDENTITY);
        let one = InterpolationJob::new(
            vec![DQuat::from_rotation_y(1.0)],
            InterpMethod::Euler(EulerOrder::zxz),
        );
        assert_eq!(run(&one, 3).len(), 4);
        let (q0, q1) = pair();
        let job = InterpolationJob::new(vec![q0, q1], InterpMethod::Matrix);
        for t in [f64::NAN, -1.0, 2.0, f64::INFINITY] {
            assert!(job.sample(t).quat.is_finite());
        }
        let single = run(&job, 0);
        assert_eq!(single.len(), 1);
        assert_eq!(single[0].angular_speed, 0.0);
    }
}
