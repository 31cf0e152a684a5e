//! Joints: how a child bone may move relative to its parent, and the coordinates that say how.
//!
//! A bone's `parent_from_bone` is `T(translation) · R_pre · R(joint) · S`, where the joint decides
//! the translation and `R(joint)`:
//! - fixed: `T(c)`, no coordinates;
//! - slider: `T(c + d·a)` (1 coordinate `d`, axis `a` in parent coordinates);
//! - hinge: `T(c) R(θ, a)` — the lecture's formula (1 coordinate `θ`, axis `a` in the joint frame);
//! - ball: `T(c) R(chart)` (3 or 4 coordinates in the chosen chart);
//! - free: `T(t) R(chart)` (3 translation coordinates that replace `c`, then the chart).

use glam::{DMat3, DQuat, DVec3, Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::rotation::{self, EulerOrder};

/// A closed interval of allowed values for one coordinate (radians or length units).
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limit {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
}

impl Limit {
    /// A limit from `min` to `max`.
    pub const fn new(min: f64, max: f64) -> Limit {
        Limit { min, max }
    }

    /// `value` moved into the interval.
    pub fn clamp(self, value: f64) -> f64 {
        value.clamp(self.min, self.max)
    }

    /// Whether `value` lies inside the interval (with a small tolerance `eps`).
    pub fn contains(self, value: f64, eps: f64) -> bool {
        value >= self.min - eps && value <= self.max + eps
    }
}

/// How a ball joint's orientation is written as coordinates.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Chart {
    /// Three Euler angles in the given order and convention.
    Euler {
        /// Axis order; upper case intrinsic, lower case extrinsic.
        order: EulerOrder,
    },
    /// A unit quaternion `[w, x, y, z]` (four coordinates, kept normalized).
    Quaternion,
    /// A rotation vector (axis × angle, three coordinates).
    RotationVector,
}

impl Chart {
    /// Number of coordinates the chart uses.
    pub fn len(self) -> usize {
        match self {
            Chart::Quaternion => 4,
            Chart::Euler { .. } | Chart::RotationVector => 3,
        }
    }

    /// Always false: every chart has coordinates (present for API symmetry with `len`).
    pub fn is_empty(self) -> bool {
        false
    }

    /// The rotation these chart coordinates describe.
    pub fn to_quat(self, coords: &[f64]) -> DQuat {
        match self {
            Chart::Euler { order } => {
                rotation::euler_to_quat(order, [coords[0], coords[1], coords[2]])
            }
            Chart::Quaternion => {
                let q = DQuat::from_xyzw(coords[1], coords[2], coords[3], coords[0]);
                let n = q.length();
                if n > 1e-12 && n.is_finite() {
                    q / n
                } else {
                    DQuat::IDENTITY
                }
            }
            Chart::RotationVector => {
                rotation::rotvec_to_quat(DVec3::new(coords[0], coords[1], coords[2]))
            }
        }
    }

    /// Writes the coordinates of `q` into `out`, choosing the equivalent coordinates nearest to
    /// `reference` (the current values) so that sliders and curves do not jump.
    pub fn from_quat_nearest(self, q: DQuat, reference: &[f64], out: &mut [f64]) {
        match self {
            Chart::Euler { order } => {
                let r = [reference[0], reference[1], reference[2]];
                let e = rotation::quat_to_euler_nearest(order, q, r);
                out[..3].copy_from_slice(&e.angles);
            }
            Chart::Quaternion => {
                let prev = DQuat::from_xyzw(reference[1], reference[2], reference[3], reference[0]);
                let q = if prev.dot(q) < 0.0 { -q } else { q };
                out[..4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
            }
            Chart::RotationVector => {
                let r = DVec3::new(reference[0], reference[1], reference[2]);
                let v = rotation::rotvec_nearest(q, r);
                out[..3].copy_from_slice(&[v.x, v.y, v.z]);
            }
        }
    }

    /// The coordinates of the identity rotation.
    pub fn identity_coords(self) -> &'static [f64] {
        match self {
            Chart::Quaternion => &[1.0, 0.0, 0.0, 0.0],
            _ => &[0.0, 0.0, 0.0],
        }
    }

    /// Suffixes of the coordinate names (`x`, `y`, `z` for Euler by axis letter; `qw`..`qz`;
    /// `rx`..`rz`). Proper Euler orders repeat an axis, so their outer angles get `1` and `2`.
    pub fn coordinate_names(self) -> [&'static str; 4] {
        /// Each axis letter alone, as the first and as the last angle of a proper order.
        const NAMES: [[&str; 3]; 3] = [["x", "x1", "x2"], ["y", "y1", "y2"], ["z", "z1", "z2"]];
        match self {
            Chart::Euler { order } => {
                let [a, b, c] = order.axes();
                if order.is_proper() {
                    [NAMES[a][1], NAMES[b][0], NAMES[c][2], ""]
                } else {
                    [NAMES[a][0], NAMES[b][0], NAMES[c][0], ""]
                }
            }
            Chart::Quaternion => ["qw", "qx", "qy", "qz"],
            Chart::RotationVector => ["rx", "ry", "rz", ""],
        }
    }

    /// Angular-velocity axes (in the joint frame, "left" convention: `dR = [ω]× R`) of each chart
    /// coordinate at `coords`; writes `self.len()` axes into `out`.
    pub fn velocity_axes(self, coords: &[f64], out: &mut [DVec3]) {
        match self {
            Chart::Euler { order } => {
                let unit = |i: usize| DVec3::AXES[order.axes()[i]];
                let turn = |i: usize| DQuat::from_axis_angle(unit(i), coords[i]);
                if order.is_intrinsic() {
                    // R = R_a(α) R_b(β) R_c(γ)
                    let r0 = turn(0);
                    out[0] = unit(0);
                    out[1] = r0 * unit(1);
                    out[2] = r0 * turn(1) * unit(2);
                } else {
                    // R = R_c(γ) R_b(β) R_a(α)
                    let r2 = turn(2);
                    out[2] = unit(2);
                    out[1] = r2 * unit(1);
                    out[0] = r2 * turn(1) * unit(0);
                }
            }
            Chart::Quaternion => {
                // q̂ = q/|q|; ∂q̂/∂q_k = (e_k − q̂ q̂_k)/|q|; ω_k = 2 vec(∂q̂/∂q_k ⊗ q̂*) = 2 vec(e_k ⊗ q̂*)/|q|.
                let q = DQuat::from_xyzw(coords[1], coords[2], coords[3], coords[0]);
                let n = q.length().max(1e-12);
                let (w, u) = (q.w / n, DVec3::new(q.x, q.y, q.z) / n);
                let s = 2.0 / n;
                out[0] = -u * s;
                for (k, e) in DVec3::AXES.iter().enumerate() {
                    out[k + 1] = (*e * w - e.cross(u)) * s;
                }
            }
            Chart::RotationVector => {
                let r = DVec3::new(coords[0], coords[1], coords[2]);
                let jl = left_jacobian_so3(r);
                out[0] = jl.x_axis;
                out[1] = jl.y_axis;
                out[2] = jl.z_axis;
            }
        }
    }
}

/// The unit quaternion of `[w, x, y, z]` chart coordinates in single precision (identity when
/// degenerate), the same rule as [`Chart::to_quat`].
#[inline]
pub(crate) fn quat_f32(coords: &[f64]) -> Quat {
    let q = Quat::from_xyzw(
        coords[1] as f32,
        coords[2] as f32,
        coords[3] as f32,
        coords[0] as f32,
    );
    let n2 = q.length_squared();
    if n2 > 1e-20 && n2.is_finite() {
        q * n2.sqrt().recip()
    } else {
        Quat::IDENTITY
    }
}

/// `R(θ, a)` for a unit axis `a` as a single-precision quaternion `(cos θ/2, a sin θ/2)`.
#[inline]
pub(crate) fn hinge_quat_f32(axis: Vec3, theta: f64) -> Quat {
    let (s, c) = (0.5 * theta as f32).sin_cos();
    Quat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

/// An Euler chart's rotation in single precision, as [`rotation::euler_to_quat`] composes it
/// (the first three of `coords`, radians, letter order).
#[inline]
pub(crate) fn euler_quat_f32(order: EulerOrder, coords: &[f64]) -> Quat {
    let factor = |slot: usize| {
        let mut axis = Vec3::ZERO;
        axis[order.axes()[slot]] = 1.0;
        hinge_quat_f32(axis, coords[slot])
    };
    if order.is_intrinsic() {
        factor(0) * factor(1) * factor(2)
    } else {
        factor(2) * factor(1) * factor(0)
    }
}

/// The left Jacobian of SO(3) at rotation vector `r`: `exp(r + δ) ≈ exp(J_l δ) exp(r)`.
fn left_jacobian_so3(r: DVec3) -> DMat3 {
    let theta2 = r.length_squared();
    let (a, b) = if theta2 < 1e-8 {
        (0.5 - theta2 / 24.0, 1.0 / 6.0 - theta2 / 120.0)
    } else {
        let theta = theta2.sqrt();
        (
            (1.0 - theta.cos()) / theta2,
            (theta - theta.sin()) / (theta2 * theta),
        )
    };
    let k = skew(r);
    DMat3::IDENTITY + k * a + k * k * b
}

fn skew(v: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, v.z, -v.y),
        DVec3::new(-v.z, 0.0, v.x),
        DVec3::new(v.y, -v.x, 0.0),
    )
}

/// Limits of a ball joint's orientation.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BallLimits {
    /// Any orientation.
    #[default]
    None,
    /// Per-angle ranges (Euler charts only; `None` entries are free).
    Euler {
        /// Range of each of the three angles, in chart order.
        ranges: [Option<Limit>; 3],
    },
    /// A swing cone around `twist_axis` plus a twist range about it (any chart).
    Cone {
        /// The bone's own axis in the joint frame (usually towards its tail).
        twist_axis: [f64; 3],
        /// Largest swing angle away from the axis, radians.
        max_swing: f64,
        /// Allowed twist about the axis, radians.
        twist: Limit,
    },
}

impl BallLimits {
    /// Whether any orientation is allowed.
    pub fn is_none(&self) -> bool {
        matches!(self, BallLimits::None)
    }
}

/// Kind, name suffix and limit of one coordinate (see [`Joint::describe_dofs`]).
pub type DofDescription = (DofKind, &'static str, Option<Limit>);

/// The coordinates of a rotation written in `chart`, with Euler `ranges` (unused slots `None`).
fn chart_dofs(chart: Chart, ranges: [Option<Limit>; 3]) -> [Option<DofDescription>; 4] {
    let kind = match chart {
        Chart::Euler { .. } => DofKind::Angle,
        Chart::Quaternion => DofKind::QuaternionComponent,
        Chart::RotationVector => DofKind::RotationVectorComponent,
    };
    let names = chart.coordinate_names();
    std::array::from_fn(|i| {
        (i < chart.len()).then(|| (kind, names[i], ranges.get(i).copied().flatten()))
    })
}

/// The kind of a joint, with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Joint {
    /// Rigidly attached: no coordinates.
    Fixed,
    /// Translation along `axis` (parent coordinates): `M = T(c + d·a)`.
    Slider {
        /// Unit direction of motion in parent coordinates.
        axis: [f64; 3],
        /// Allowed travel.
        limit: Option<Limit>,
    },
    /// Rotation about `axis` through the joint center: `M = T(c) R(θ, a)`.
    Hinge {
        /// Unit rotation axis in the joint frame.
        axis: [f64; 3],
        /// Allowed angle range, radians.
        limit: Option<Limit>,
    },
    /// Ball-and-socket: three rotational degrees of freedom written in `chart`.
    Ball {
        /// How the orientation is written as coordinates.
        chart: Chart,
        /// Orientation limits (left out of files when there are none).
        #[serde(default, skip_serializing_if = "BallLimits::is_none")]
        limits: BallLimits,
    },
    /// Free root: translation (three coordinates replacing `c`) then orientation in `chart`.
    Free {
        /// How the orientation is written as coordinates.
        chart: Chart,
    },
}

/// The kind of one generalized coordinate.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DofKind {
    /// A length along an axis.
    Translation,
    /// An angle (hinge or Euler angle), radians.
    Angle,
    /// One component of a unit quaternion.
    QuaternionComponent,
    /// One component of a rotation vector, radians.
    RotationVectorComponent,
}

impl DofKind {
    /// The unit shown for values of this kind (`m` stands for the file's length unit).
    pub fn unit(self) -> &'static str {
        match self {
            DofKind::Translation => "m",
            DofKind::Angle | DofKind::RotationVectorComponent => "rad",
            DofKind::QuaternionComponent => "",
        }
    }

    /// Whether values of this kind are angles (shown in degrees in the UI).
    pub fn is_angle(self) -> bool {
        matches!(self, DofKind::Angle | DofKind::RotationVectorComponent)
    }
}

/// How one coordinate moves the bone: its derivative is a rotation about an axis through the
/// joint center (joint frame) or a translation along an axis (parent frame).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum DofMotion {
    /// Angular velocity axis in the joint frame `world_from_parent · T(translation) · R_pre`.
    Rotation(DVec3),
    /// Linear velocity direction in the parent frame.
    Translation(DVec3),
}

/// The largest number of coordinates a joint has (free joint with a quaternion chart).
pub const MAX_JOINT_DOFS: usize = 7;

impl Joint {
    /// Name of the joint kind as the CLI prints it.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Joint::Fixed => "fixed",
            Joint::Slider { .. } => "slider",
            Joint::Hinge { .. } => "hinge",
            Joint::Ball { .. } => "ball",
            Joint::Free { .. } => "free",
        }
    }

    /// Number of generalized coordinates of this joint.
    pub fn dof_count(&self) -> usize {
        match self {
            Joint::Fixed => 0,
            Joint::Slider { .. } | Joint::Hinge { .. } => 1,
            Joint::Ball { chart, .. } => chart.len(),
            Joint::Free { chart } => 3 + chart.len(),
        }
    }

    /// The rotational chart, if the joint has one.
    pub fn chart(&self) -> Option<Chart> {
        match self {
            Joint::Ball { chart, .. } | Joint::Free { chart } => Some(*chart),
            _ => None,
        }
    }

    /// Kind, name suffix and limit of each coordinate, in order (no allocation: a large rig's
    /// layout asks this of every bone).
    pub fn describe_dofs(&self) -> impl Iterator<Item = DofDescription> {
        let one = |d: DofDescription| [Some(d), None, None];
        let (lead, rotation) = match self {
            Joint::Fixed => ([None; 3], [None; 4]),
            Joint::Slider { limit, .. } => {
                (one((DofKind::Translation, "slide", *limit)), [None; 4])
            }
            Joint::Hinge { limit, .. } => (one((DofKind::Angle, "angle", *limit)), [None; 4]),
            Joint::Ball { chart, limits } => {
                let ranges = match (limits, chart) {
                    (BallLimits::Euler { ranges }, Chart::Euler { .. }) => *ranges,
                    _ => [None; 3],
                };
                ([None; 3], chart_dofs(*chart, ranges))
            }
            Joint::Free { chart } => (
                ["tx", "ty", "tz"].map(|n| Some((DofKind::Translation, n, None))),
                chart_dofs(*chart, [None; 3]),
            ),
        };
        lead.into_iter().chain(rotation).flatten()
    }

    /// The translation part of `parent_from_bone` given the bone's rest offset `c`.
    pub fn translation(&self, offset: Vec3, coords: &[f64]) -> Vec3 {
        match self {
            Joint::Slider { axis, .. } => offset + (DVec3::from(*axis) * coords[0]).as_vec3(),
            Joint::Free { .. } => DVec3::new(coords[0], coords[1], coords[2]).as_vec3(),
            _ => offset,
        }
    }

    /// The rotation `R(joint)` (after the bone's pre-rotation), in double precision.
    pub fn rotation(&self, coords: &[f64]) -> DQuat {
        match self {
            Joint::Fixed | Joint::Slider { .. } => DQuat::IDENTITY,
            Joint::Hinge { axis, .. } => DQuat::from_axis_angle(DVec3::from(*axis), coords[0]),
            Joint::Ball { chart, .. } => chart.to_quat(coords),
            Joint::Free { chart } => chart.to_quat(&coords[3..]),
        }
    }

    /// The rotation `R(joint)` in single precision for FK (hinges avoid the f64 trip).
    pub fn rotation_f32(&self, coords: &[f64]) -> Quat {
        match self {
            Joint::Fixed | Joint::Slider { .. } => Quat::IDENTITY,
            Joint::Hinge { axis, .. } => hinge_quat_f32(
                Vec3::new(axis[0] as f32, axis[1] as f32, axis[2] as f32),
                coords[0],
            ),
            Joint::Ball {
                chart: Chart::Quaternion,
                ..
            } => quat_f32(coords),
            Joint::Free {
                chart: Chart::Quaternion,
            } => quat_f32(&coords[3..]),
            Joint::Ball {
                chart: Chart::Euler { order },
                ..
            } => euler_quat_f32(*order, coords),
            Joint::Free {
                chart: Chart::Euler { order },
            } => euler_quat_f32(*order, &coords[3..]),
            _ => self.rotation(coords).as_quat(),
        }
    }

    /// Writes how each coordinate moves the bone at `coords` into `out` (`dof_count()` entries).
    pub fn motions(&self, coords: &[f64], out: &mut [DofMotion; MAX_JOINT_DOFS]) {
        let mut axes = [DVec3::ZERO; 4];
        match self {
            Joint::Fixed => {}
            Joint::Slider { axis, .. } => out[0] = DofMotion::Translation(DVec3::from(*axis)),
            Joint::Hinge { axis, .. } => out[0] = DofMotion::Rotation(DVec3::from(*axis)),
            Joint::Ball { chart, .. } => {
                chart.velocity_axes(coords, &mut axes);
                for i in 0..chart.len() {
                    out[i] = DofMotion::Rotation(axes[i]);
                }
            }
            Joint::Free { chart } => {
                for (i, e) in DVec3::AXES.iter().enumerate() {
                    out[i] = DofMotion::Translation(*e);
                }
                chart.velocity_axes(&coords[3..], &mut axes);
                for i in 0..chart.len() {
                    out[3 + i] = DofMotion::Rotation(axes[i]);
                }
            }
        }
    }

    /// Moves `coords` into the joint's limits (ranges, swing cone, twist) and renormalizes
    /// quaternion coordinates. Returns true if anything changed beyond round-off.
    pub fn enforce_limits(&self, coords: &mut [f64]) -> bool {
        let before: [f64; MAX_JOINT_DOFS] =
            std::array::from_fn(|i| coords.get(i).copied().unwrap_or(0.0));
        match self {
            Joint::Fixed => {}
            Joint::Slider { limit, .. } | Joint::Hinge { limit, .. } => {
                if let Some(l) = limit {
                    coords[0] = l.clamp(coords[0]);
                }
            }
            Joint::Ball { chart, limits } => {
                normalize_chart(*chart, coords);
                match limits {
                    BallLimits::None => {}
                    BallLimits::Euler { ranges } => {
                        if matches!(chart, Chart::Euler { .. }) {
                            for (c, r) in coords.iter_mut().zip(ranges) {
                                if let Some(r) = r {
                                    *c = r.clamp(*c);
                                }
                            }
                        }
                    }
                    BallLimits::Cone {
                        twist_axis,
                        max_swing,
                        twist,
                    } => {
                        let q = chart.to_quat(coords);
                        if let Some(limited) =
                            limit_cone(q, DVec3::from(*twist_axis), *max_swing, *twist)
                        {
                            let reference: [f64; 4] =
                                std::array::from_fn(|i| coords.get(i).copied().unwrap_or(0.0));
                            chart.from_quat_nearest(limited, &reference, coords);
                        }
                    }
                }
            }
            Joint::Free { chart } => normalize_chart(*chart, &mut coords[3..]),
        }
        coords
            .iter()
            .zip(before)
            .any(|(a, b)| (a - b).abs() > 1e-12)
    }

    /// Whether `coords` satisfy the joint's limits within `eps`.
    pub fn within_limits(&self, coords: &[f64], eps: f64) -> bool {
        let mut copy = [0.0; MAX_JOINT_DOFS];
        let n = coords.len().min(MAX_JOINT_DOFS);
        copy[..n].copy_from_slice(&coords[..n]);
        self.enforce_limits(&mut copy[..n]);
        copy[..n]
            .iter()
            .zip(coords)
            .all(|(a, b)| (a - b).abs() <= eps)
    }
}

/// Renormalizes quaternion chart coordinates in place (other charts are unchanged); a quaternion
/// already unit to round-off is left bit-for-bit alone so that saved poses reload exactly.
fn normalize_chart(chart: Chart, coords: &mut [f64]) {
    let norm2: f64 = coords.iter().take(4).map(|c| c * c).sum();
    if chart == Chart::Quaternion && (norm2 - 1.0).abs() > 1e-12 {
        let q = chart.to_quat(coords);
        coords[..4].copy_from_slice(&[q.w, q.x, q.y, q.z]);
    }
}

/// Limits `q` (= swing · twist about `axis`) to a swing of at most `max_swing` and a twist in
/// `twist`; `None` when `q` is already within both.
pub fn limit_cone(q: DQuat, axis: DVec3, max_swing: f64, twist: Limit) -> Option<DQuat> {
    let axis = axis.normalize_or(DVec3::Y);
    let (swing, tw) = rotation::swing_twist(q, axis);
    let (swing_axis, swing_angle) = rotation::quat_to_axis_angle(swing);
    let tw = if tw.w < 0.0 { -tw } else { tw };
    let twist_angle = 2.0 * DVec3::new(tw.x, tw.y, tw.z).dot(axis).atan2(tw.w);
    if swing_angle <= max_swing && twist.contains(twist_angle, 0.0) {
        return None;
    }
    let swing = if swing_angle > max_swing {
        rotation::axis_angle_to_quat(swing_axis, max_swing)
    } else {
        swing
    };
    Some(swing * DQuat::from_axis_angle(axis, twist.clamp(twist_angle)))
}
