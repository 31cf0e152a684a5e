//! Keying a pose: writing the current values of chosen coordinates into the clip at a time, with
//! continuity by construction. Euler triples are keyed as the equivalent angles nearest to the
//! clip's current values there (no 360° jumps, no branch flips), wrapping angles likewise,
//! rotation vectors as the nearest equivalent vector, quaternions in the hemisphere of the track.
//! [`KeyMode::Exact`] keys the values as they are — how a spin past 180° is keyed on purpose.

use glam::DVec3;

use super::clip::{Clip, rotation_lead, wraps};
use super::rotation_track::quat_from_wxyz;
use crate::joint::Chart;
use crate::rotation::{nearest_equivalent_angle, quat_to_euler_nearest, rotvec_nearest};
use crate::skeleton::Skeleton;

/// How pose values become key values.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum KeyMode {
    /// The equivalent values nearest to the clip's values at that time (continuous curves).
    #[default]
    Nearest,
    /// The values exactly as they are in the pose (quaternions with their sign).
    Exact,
}

/// Groups `dofs` by bone: for each bone, its coordinates among `dofs` (sorted, unique).
fn by_bone(skeleton: &Skeleton, dofs: &[usize]) -> Vec<(usize, Vec<usize>)> {
    let layout = skeleton.layout();
    let mut sorted: Vec<usize> = dofs.iter().copied().filter(|&d| d < layout.len()).collect();
    sorted.sort_unstable();
    sorted.dedup();
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for d in sorted {
        let bone = layout.dofs()[d].bone;
        match groups.last_mut() {
            Some((b, list)) if *b == bone => list.push(d),
            _ => groups.push((bone, vec![d])),
        }
    }
    groups
}

/// Every coordinate of the bones `bones` (for keying whole bones).
pub fn bone_dofs(skeleton: &Skeleton, bones: &[usize]) -> Vec<usize> {
    bones
        .iter()
        .filter(|&&b| b < skeleton.len())
        .flat_map(|&b| skeleton.layout().bone_dofs(b))
        .collect()
}

impl Clip {
    /// Keys the values of `dofs` in `pose` at `time` (see the module docs for `mode`). A quaternion
    /// component keys its whole quaternion. Returns the number of keys written; the clip's range
    /// grows to cover `time`.
    pub fn key_pose(
        &mut self,
        skeleton: &Skeleton,
        pose: &[f64],
        time: f64,
        dofs: &[usize],
        mode: KeyMode,
    ) -> usize {
        if !time.is_finite() || pose.len() != skeleton.layout().len() || !self.fits(skeleton) {
            return 0;
        }
        let mut written = 0;
        for (bone, list) in by_bone(skeleton, dofs) {
            let b = &skeleton.bones()[bone];
            let range = skeleton.layout().bone_dofs(bone);
            let lead = range.start + rotation_lead(&b.joint);
            let chart = b.joint.chart();
            let mut rotation_done = false;
            for &d in &list {
                let in_chart = chart.is_some_and(|c| d >= lead && d < lead + c.len());
                if !in_chart {
                    written += self.key_scalar(skeleton, d, pose[d], time, mode);
                    continue;
                }
                if rotation_done {
                    continue;
                }
                let Some(chart) = chart else { continue };
                let coords = &pose[lead..lead + chart.len()];
                match (chart, self.track_of_dof(lead)) {
                    (Chart::Quaternion, Some(t)) => {
                        rotation_done = true;
                        let q = quat_from_wxyz([coords[0], coords[1], coords[2], coords[3]]);
                        if let Some(track) = self.track_mut(t) {
                            match mode {
                                KeyMode::Nearest => track.insert(time, q),
                                KeyMode::Exact => track.insert_exact(time, q),
                            };
                            written += 1;
                        }
                    }
                    _ => {
                        // An Euler or rotation-vector triple: key the requested angles, as the
                        // equivalent triple nearest to the clip's current values.
                        let wanted: Vec<usize> = list
                            .iter()
                            .copied()
                            .filter(|&x| x >= lead && x < lead + 3)
                            .collect();
                        rotation_done = true;
                        let values = match mode {
                            KeyMode::Exact => [coords[0], coords[1], coords[2]],
                            KeyMode::Nearest => self.nearest_triple(chart, lead, coords, time),
                        };
                        for x in wanted {
                            if let Some(c) = self.curve_mut(x) {
                                c.insert(time, values[x - lead]);
                                written += 1;
                            }
                        }
                    }
                }
            }
        }
        if written > 0 {
            self.duration = self.duration.max(time);
        }
        written
    }

    /// The clip's value of each coordinate of a triple at `time`, falling back to `fallback`
    /// where a curve has no keys.
    fn current_triple(&self, lead: usize, fallback: &[f64], time: f64) -> [f64; 3] {
        std::array::from_fn(|k| self.curves()[lead + k].sample(time).unwrap_or(fallback[k]))
    }

    /// The Euler or rotation-vector coordinates of the rotation `coords` nearest to the clip's.
    fn nearest_triple(&self, chart: Chart, lead: usize, coords: &[f64], time: f64) -> [f64; 3] {
        let reference = self.current_triple(lead, coords, time);
        let rotation = chart.to_quat(coords);
        match chart {
            Chart::Euler { order } => quat_to_euler_nearest(order, rotation, reference).angles,
            Chart::RotationVector => {
                rotvec_nearest(rotation, DVec3::from_array(reference)).to_array()
            }
            Chart::Quaternion => [coords[0], coords[1], coords[2]],
        }
    }

    fn key_scalar(
        &mut self,
        skeleton: &Skeleton,
        dof: usize,
        value: f64,
        time: f64,
        mode: KeyMode,
    ) -> usize {
        let wrap = mode == KeyMode::Nearest && wraps(skeleton, dof);
        let Some(curve) = self.curve_mut(dof) else {
            return 0;
        };
        let v = match curve.sample(time) {
            Some(reference) if wrap => nearest_equivalent_angle(value, reference),
            _ => value,
        };
        curve.insert(time, v);
        1
    }

    /// Deletes the keys at `time` of the channels of `dofs` (a quaternion component deletes its
    /// quaternion's key). Returns how many keys were deleted.
    pub fn delete_keys_at(&mut self, time: f64, dofs: &[usize]) -> usize {
        let mut channels: Vec<super::clip::Channel> =
            dofs.iter().map(|&d| self.channel_of_dof(d)).collect();
        channels.sort();
        channels.dedup();
        let mut deleted = 0;
        for c in channels {
            match c {
                super::clip::Channel::Curve(d) => {
                    if let Some(curve) = self.curve_mut(d)
                        && let Some(i) = curve.key_at(time)
                    {
                        curve.remove(i);
                        deleted += 1;
                    }
                }
                super::clip::Channel::Rotation(t) => {
                    if let Some(track) = self.track_mut(t)
                        && let Some(i) = track.key_at(time)
                    {
                        track.remove(i);
                        deleted += 1;
                    }
                }
            }
        }
        deleted
    }
}
