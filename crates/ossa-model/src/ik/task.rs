//! The problem every solver works on: a list of weighted world-space target points (effectors,
//! two extra points per orientation target, pins), the chain of joints that moves each, the
//! active joints, the chain length and the tolerance. Validation happens here, before any change.

use glam::{Affine3A, DVec3, Vec3};

use super::chain::{chain_world_length, moves_point, push_chain};
use super::{Effector, IkError, IkReport, IkSettings, Pin};
use crate::skeleton::Skeleton;

/// What a target point stands for.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) enum Source {
    /// The point of effector `i`.
    Effector(usize),
    /// One of the two axis points of effector `i`'s orientation target.
    Orientation(usize),
    /// Pinned bone `i` (index into the pin list).
    Pin(usize),
    /// One of the two axis points holding pinned bone `i`'s orientation.
    PinOrientation(usize),
}

/// One weighted world-space target for a point of a bone.
#[derive(Copy, Clone, Debug)]
pub(crate) struct TaskPoint {
    /// The bone carrying the point.
    pub bone: usize,
    /// The point in the bone's frame.
    pub local: Vec3,
    /// Where it should go (world).
    pub target: DVec3,
    /// Least-squares weight.
    pub weight: f64,
    /// What it stands for.
    pub source: Source,
    /// Its joints, nearest first: `Task::chains[chain_start..chain_end]`.
    pub chain_start: usize,
    /// End of its joints in `Task::chains`.
    pub chain_end: usize,
}

/// The assembled problem; buffers are reused between solves.
#[derive(Debug, Default)]
pub(crate) struct Task {
    /// Every target point.
    pub points: Vec<TaskPoint>,
    /// Flat storage of each point's chain (nearest joint first).
    pub chains: Vec<usize>,
    /// Per bone: whether its joint takes part.
    pub active: Vec<bool>,
    /// The bones whose joints take part, ascending.
    pub active_bones: Vec<usize>,
    /// The longest effector chain, world units (never zero).
    pub length: f64,
    /// Distance tolerance, world units.
    pub tolerance: f64,
    /// Largest error removed per DLS step, world units.
    pub max_step: f64,
    /// Sum of the point weights.
    pub weight_sum: f64,
}

/// Refuses bad input before anything is touched.
pub(crate) fn validate(
    skeleton: &Skeleton,
    world_from_root: Affine3A,
    q: &[f64],
    effectors: &[Effector],
    pins: &[Pin],
    settings: &IkSettings,
) -> Result<(), IkError> {
    let expected = skeleton.layout().len();
    if q.len() != expected {
        return Err(IkError::PoseLength {
            expected,
            found: q.len(),
        });
    }
    if let Some(dof) = q.iter().position(|v| !v.is_finite()) {
        return Err(IkError::PoseNotFinite { dof });
    }
    let det = world_from_root.matrix3.determinant();
    if !world_from_root.is_finite() || det.abs() < 1e-12 {
        return Err(IkError::BadRoot);
    }
    let count = skeleton.len();
    for (index, e) in effectors.iter().enumerate() {
        validate_effector(index, e, count)?;
    }
    if let Some(bone) = pins.iter().map(|p| p.bone).find(|&b| b >= count) {
        return Err(IkError::NoSuchBone { bone, count });
    }
    validate_settings(settings)
}

/// Refuses an effector on a missing bone or with a non-finite field or weight.
fn validate_effector(index: usize, e: &Effector, count: usize) -> Result<(), IkError> {
    if e.bone >= count {
        return Err(IkError::NoSuchBone {
            bone: e.bone,
            count,
        });
    }
    if !e.target.is_finite() {
        return Err(IkError::NotFinite {
            index,
            what: "target",
        });
    }
    if !e.point.is_finite() {
        return Err(IkError::NotFinite {
            index,
            what: "point",
        });
    }
    if e.pole.is_some_and(|p| !p.is_finite()) {
        return Err(IkError::NotFinite {
            index,
            what: "pole",
        });
    }
    if e.orientation
        .is_some_and(|o| !o.is_finite() || o.length() < 1e-6)
    {
        return Err(IkError::BadOrientation { index });
    }
    if !(e.weight > 0.0 && e.weight.is_finite()) {
        return Err(IkError::BadWeight {
            index,
            weight: e.weight,
        });
    }
    Ok(())
}

/// Refuses settings out of their ranges.
fn validate_settings(settings: &IkSettings) -> Result<(), IkError> {
    let positive = |v: f64| v > 0.0 && v.is_finite();
    if settings
        .tolerance
        .is_some_and(|t| !(t >= 0.0 && t.is_finite()))
    {
        return Err(IkError::BadSettings(
            "tolerance must be finite and not negative",
        ));
    }
    if !(settings.damping >= 0.0 && settings.damping.is_finite()) {
        return Err(IkError::BadSettings(
            "damping must be finite and not negative",
        ));
    }
    if settings.max_step.is_some_and(|s| !positive(s)) {
        return Err(IkError::BadSettings("max_step must be positive"));
    }
    if !positive(settings.pin_weight) {
        return Err(IkError::BadSettings("pin_weight must be positive"));
    }
    if settings.soft_reach.is_some_and(|s| !(s > 0.0 && s <= 1.0)) {
        return Err(IkError::BadSettings("soft_reach must be in (0, 1]"));
    }
    Ok(())
}

/// A target point to add to a [`Task`]: a [`TaskPoint`] before its chain is known.
#[derive(Copy, Clone, Debug)]
struct PointTarget {
    /// The bone carrying the point.
    bone: usize,
    /// The point in the bone's frame.
    local: Vec3,
    /// Where it should go (world).
    target: DVec3,
    /// Least-squares weight.
    weight: f64,
    /// What it stands for.
    source: Source,
}

impl Task {
    /// Assembles the problem from validated input; `world_from_bone` is the FK of the start pose.
    pub fn build(
        &mut self,
        skeleton: &Skeleton,
        world_from_bone: &[Affine3A],
        effectors: &[Effector],
        pins: &[Pin],
        settings: &IkSettings,
    ) {
        self.points.clear();
        self.chains.clear();
        let mut length: f64 = 0.0;
        for (i, e) in effectors.iter().enumerate() {
            let point = PointTarget {
                bone: e.bone,
                local: e.point,
                target: e.target.as_dvec3(),
                weight: e.weight,
                source: Source::Effector(i),
            };
            self.push(skeleton, settings, point);
            let p = self.points[self.points.len() - 1];
            let world = world_from_bone[e.bone].transform_point3(e.point);
            length = length.max(chain_world_length(
                world_from_bone,
                &self.chains[p.chain_start..p.chain_end],
                world,
            ));
        }
        if length < 1e-9 {
            let root = Vec3::from(world_from_bone[0].translation);
            length = world_from_bone
                .iter()
                .map(|m| (Vec3::from(m.translation) - root).length() as f64)
                .fold(0.0, f64::max);
        }
        self.length = if length > 1e-9 { length } else { 1.0 };
        self.push_orientations(skeleton, world_from_bone, effectors, settings);
        for (i, pin) in pins.iter().enumerate() {
            let point = PointTarget {
                bone: pin.bone,
                local: Vec3::ZERO,
                target: world_from_bone[pin.bone].translation.as_dvec3(),
                weight: settings.pin_weight,
                source: Source::Pin(i),
            };
            self.push(skeleton, settings, point);
            if !pin.position_only {
                self.push_axes(skeleton, world_from_bone, point, None, settings);
            }
        }
        self.active.clear();
        self.active.resize(skeleton.len(), false);
        for &b in &self.chains {
            self.active[b] = true;
        }
        self.active_bones.clear();
        self.active_bones
            .extend((0..skeleton.len()).filter(|&b| self.active[b]));
        self.tolerance = settings.tolerance.unwrap_or(1e-4 * self.length);
        self.max_step = settings.max_step.unwrap_or(0.25 * self.length);
        self.weight_sum = self.points.iter().map(|p| p.weight).sum();
    }

    /// Adds two points per orientation target: the bone's x and y axes, one chain length out
    /// from the effector point, aimed at the target's axes (`self.length` must be set).
    fn push_orientations(
        &mut self,
        skeleton: &Skeleton,
        world_from_bone: &[Affine3A],
        effectors: &[Effector],
        settings: &IkSettings,
    ) {
        for (i, e) in effectors.iter().enumerate() {
            let Some(orientation) = e.orientation else {
                continue;
            };
            let point = PointTarget {
                bone: e.bone,
                local: e.point,
                target: e.target.as_dvec3(),
                weight: e.weight,
                source: Source::Orientation(i),
            };
            let wanted = orientation.normalize().as_dquat();
            self.push_axes(skeleton, world_from_bone, point, Some(wanted), settings);
        }
    }

    /// Adds the two axis points holding `point`'s bone at the world orientation `wanted` (`None`:
    /// where it is now): its x and y axes, one chain length out from `point.local`, aimed at
    /// `point.target` plus the wanted axes. Their chain is `point`'s plus the bone's own joint.
    fn push_axes(
        &mut self,
        skeleton: &Skeleton,
        world_from_bone: &[Affine3A],
        point: PointTarget,
        wanted: Option<glam::DQuat>,
        settings: &IkSettings,
    ) {
        let source = match point.source {
            Source::Pin(i) => Source::PinOrientation(i),
            other => other,
        };
        let linear = world_from_bone[point.bone].matrix3;
        for axis in [Vec3::X, Vec3::Y] {
            let stretch = linear.mul_vec3(axis).length().max(1e-12) as f64;
            let direction = match wanted {
                Some(o) => o * axis.as_dvec3(),
                None => linear.mul_vec3(axis).as_dvec3() / stretch,
            };
            let local = point.local + axis * (self.length / stretch) as f32;
            let mut own = *settings;
            if own.chain_length > 0
                && moves_point(skeleton, point.bone, point.bone, local, own.lock_root)
                && !moves_point(skeleton, point.bone, point.bone, point.local, own.lock_root)
            {
                own.chain_length += 1;
            }
            let axis_point = PointTarget {
                local,
                target: point.target + direction * self.length,
                source,
                ..point
            };
            self.push(skeleton, &own, axis_point);
        }
    }

    /// Adds `point` with its chain (per `settings.chain_length` and `settings.lock_root`).
    fn push(&mut self, skeleton: &Skeleton, settings: &IkSettings, point: PointTarget) {
        let PointTarget {
            bone,
            local,
            target,
            weight,
            source,
        } = point;
        let chain_start = self.chains.len();
        push_chain(
            skeleton,
            bone,
            local,
            settings.chain_length,
            settings.lock_root,
            &mut self.chains,
        );
        let chain_end = self.chains.len();
        self.points.push(TaskPoint {
            bone,
            local,
            target,
            weight,
            source,
            chain_start,
            chain_end,
        });
    }

    /// The chain of point `i`, nearest joint first.
    pub fn chain(&self, i: usize) -> &[usize] {
        let p = &self.points[i];
        &self.chains[p.chain_start..p.chain_end]
    }

    /// World position of point `i` under `world_from_bone`.
    pub fn point_world(&self, i: usize, world_from_bone: &[Affine3A]) -> DVec3 {
        let p = &self.points[i];
        world_from_bone[p.bone].transform_point3(p.local).as_dvec3()
    }

    /// The least-squares objective `Σ wᵢ |tᵢ − pᵢ|²`.
    pub fn objective(&self, world_from_bone: &[Affine3A]) -> f64 {
        (0..self.points.len())
            .map(|i| {
                self.points[i].weight
                    * (self.points[i].target - self.point_world(i, world_from_bone))
                        .length_squared()
            })
            .sum()
    }

    /// Weighted RMS distance for an objective value.
    pub fn rms(&self, objective: f64) -> f64 {
        if self.weight_sum > 0.0 {
            (objective / self.weight_sum).sqrt()
        } else {
            0.0
        }
    }

    /// Whether every point is within tolerance.
    pub fn reached(&self, world_from_bone: &[Affine3A]) -> bool {
        (0..self.points.len()).all(|i| {
            (self.points[i].target - self.point_world(i, world_from_bone)).length()
                <= self.tolerance
        })
    }

    /// Fills the per-effector and per-pin residuals, `reached`, tolerance and chain length.
    pub fn fill_report(
        &self,
        world_from_bone: &[Affine3A],
        effectors: &[Effector],
        report: &mut IkReport,
    ) {
        report.residuals.clear();
        report.orientation_residuals.clear();
        report.pin_residuals.clear();
        report.pin_orientation_residuals.clear();
        for e in effectors {
            let p = world_from_bone[e.bone].transform_point3(e.point).as_dvec3();
            report.residuals.push((p - e.target.as_dvec3()).length());
            let angle = e.orientation.map_or(0.0, |o| {
                axis_angle_error(world_from_bone[e.bone], o.normalize().as_dquat())
            });
            report.orientation_residuals.push(angle);
        }
        for (i, p) in self.points.iter().enumerate() {
            let off = (p.target - self.point_world(i, world_from_bone)).length();
            match p.source {
                Source::Pin(_) => {
                    report.pin_residuals.push(off);
                    report.pin_orientation_residuals.push(0.0);
                }
                Source::PinOrientation(_) => {
                    // The axis points lie one chain length out: distance / length ≈ the angle.
                    if let Some(last) = report.pin_orientation_residuals.last_mut() {
                        let angle = 2.0 * (0.5 * off / self.length).min(1.0).asin();
                        *last = last.max(angle);
                    }
                }
                _ => {}
            }
        }
        report.reached = self.reached(world_from_bone);
        report.tolerance = self.tolerance;
        report.chain_length = self.length;
    }
}

/// Largest angle between the bone's world x/y axes and those of `orientation`.
fn axis_angle_error(world_from_bone: Affine3A, orientation: glam::DQuat) -> f64 {
    [DVec3::X, DVec3::Y]
        .iter()
        .map(|&axis| {
            let bone_axis = world_from_bone
                .matrix3
                .mul_vec3(axis.as_vec3())
                .as_dvec3()
                .normalize_or_zero();
            let wanted = orientation * axis;
            bone_axis.dot(wanted).clamp(-1.0, 1.0).acos()
        })
        .fold(0.0, f64::max)
}
