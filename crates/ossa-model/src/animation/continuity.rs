//! Repairing curves that jump: the unwrap / Euler filter for imported or hand-typed keys. Wrapping
//! angles are unwrapped (each key moved by whole turns to within 180° of the one before), Euler
//! triples keyed together are replaced key by key with the equivalent triple nearest to the
//! previous one (which also undoes branch flips), rotation vectors likewise, and quaternion tracks
//! are put in consistent hemispheres.

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use super::clip::{Clip, rotation_lead, wraps};
use crate::joint::Chart;
use crate::rotation::{quat_to_euler_nearest, rotvec_nearest};
use crate::skeleton::Skeleton;

/// Moves each value by whole turns to within π of the (already moved) value before it; returns
/// the amount added to each.
pub fn unwrap_angles(values: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(values.len());
    let mut previous: Option<f64> = None;
    for &v in values {
        let shift = match previous {
            Some(p) => TAU * ((p - v) / TAU).round(),
            None => 0.0,
        };
        out.push(shift);
        previous = Some(v + shift);
    }
    out
}

impl Clip {
    /// Runs the unwrap / Euler filter over the channels of `bones` (every bone when empty);
    /// returns how many keys changed. The rotations the keys describe do not change.
    pub fn euler_filter(&mut self, skeleton: &Skeleton, bones: &[usize]) -> usize {
        if !self.fits(skeleton) {
            return 0;
        }
        let all: Vec<usize> = (0..skeleton.len()).collect();
        let bones = if bones.is_empty() { &all[..] } else { bones };
        let mut changed = 0;
        for &bone in bones.iter().filter(|&&b| b < skeleton.len()) {
            let b = &skeleton.bones()[bone];
            let range = skeleton.layout().bone_dofs(bone);
            let lead = range.start + rotation_lead(&b.joint);
            let chart = b.joint.chart();
            if let Some(t) = self.track_of_bone(bone)
                && let Some(track) = self.track_mut(t)
            {
                changed += track.align_hemispheres();
            }
            if let Some(chart @ (Chart::Euler { .. } | Chart::RotationVector)) = chart {
                changed += self.filter_triple(chart, lead);
            }
            for d in range {
                let in_triple = chart
                    .is_some_and(|c| c != Chart::Quaternion && d >= lead && d < lead + c.len());
                if !in_triple && wraps(skeleton, d) {
                    changed += self.unwrap_curve(d);
                }
            }
        }
        changed
    }

    /// Unwraps one curve; returns how many keys moved.
    fn unwrap_curve(&mut self, dof: usize) -> usize {
        let Some(curve) = self.curve_mut(dof) else {
            return 0;
        };
        let values: Vec<f64> = curve.keys().iter().map(|k| k.value).collect();
        let mut moved = 0;
        for (i, shift) in unwrap_angles(&values).into_iter().enumerate() {
            if shift != 0.0 {
                curve.shift_value(i, shift);
                moved += 1;
            }
        }
        moved
    }

    /// Filters an Euler or rotation-vector triple: where the three curves share their key
    /// times, key by key with the nearest equivalent triple; otherwise each curve is unwrapped
    /// (Euler) on its own.
    fn filter_triple(&mut self, chart: Chart, lead: usize) -> usize {
        let curves = &self.curves()[lead..lead + 3];
        let shared = curves.iter().all(|c| c.times() == curves[0].times());
        if !shared {
            return match chart {
                Chart::Euler { .. } => (lead..lead + 3).map(|d| self.unwrap_curve(d)).sum(),
                _ => 0,
            };
        }
        let n = curves[0].len();
        let mut changed = 0;
        let mut previous: Option<[f64; 3]> = None;
        for i in 0..n {
            let current: [f64; 3] =
                std::array::from_fn(|k| self.curves()[lead + k].keys()[i].value);
            let better = match previous {
                None => current,
                Some(p) => {
                    let rotation = chart.to_quat(&current);
                    match chart {
                        Chart::Euler { order } => quat_to_euler_nearest(order, rotation, p).angles,
                        _ => rotvec_nearest(rotation, DVec3::from_array(p)).to_array(),
                    }
                }
            };
            let mut moved = false;
            for k in 0..3 {
                let delta = better[k] - current[k];
                if delta.abs() > 1e-12 * PI {
                    if let Some(c) = self.curve_mut(lead + k) {
                        c.shift_value(i, delta);
                    }
                    moved = true;
                }
            }
            changed += usize::from(moved);
            previous = Some(better);
        }
        changed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_removes_full_turns() {
        let values = [3.0, -3.0, 3.1, -3.1 - TAU];
        let shifts = unwrap_angles(&values);
        let unwrapped: Vec<f64> = values.iter().zip(&shifts).map(|(v, s)| v + s).collect();
        for w in unwrapped.windows(2) {
            assert!((w[1] - w[0]).abs() <= PI, "{unwrapped:?}");
        }
        assert_eq!(shifts[0], 0.0);
    }
}
