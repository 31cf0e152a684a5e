//! The bones weights are computed for, as segments in the bind pose: from the bone's head (the
//! origin of `world_from_bone`) to its tail (`world_from_bone · tail`). A bone without length (a
//! zero tail: end bones, glTF leaves whose parent has no direction either) is a point at its head:
//! it still takes part, the nearest geometry goes to it, as it moves with its own transform.

use glam::{Affine3A, DVec3};

use crate::skeleton::Skeleton;

/// Distances within this fraction (relative) of the nearest are ties: the nearest bones share.
const TIE_TOLERANCE: f64 = 1e-4;

/// One bone as a segment in mesh (bind-pose world) space.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct BoneSegment {
    /// The bone's index in the skeleton.
    pub bone: usize,
    /// Start point (the joint).
    pub head: DVec3,
    /// End point (equal to `head` for a bone without length).
    pub tail: DVec3,
}

impl BoneSegment {
    /// The segments of `bones` of `skeleton` placed by `world_from_bone` (one per skeleton bone).
    ///
    /// # Panics
    /// If a bone index is out of range of `skeleton` or `world_from_bone`.
    pub fn of_bones(
        skeleton: &Skeleton,
        world_from_bone: &[Affine3A],
        bones: &[usize],
    ) -> Vec<BoneSegment> {
        bones
            .iter()
            .map(|&bone| {
                let m = world_from_bone[bone];
                BoneSegment {
                    bone,
                    head: glam::Vec3::from(m.translation).as_dvec3(),
                    tail: m.transform_point3(skeleton.bones()[bone].tail).as_dvec3(),
                }
            })
            .collect()
    }

    /// The distance from `p` to the segment (to the point, for a bone without length).
    pub fn distance(&self, p: DVec3) -> f64 {
        let d = self.tail - self.head;
        let len2 = d.length_squared();
        let s = if len2 > 0.0 {
            ((p - self.head).dot(d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        p.distance(self.head + s * d)
    }

    /// The segment's length.
    pub fn length(&self) -> f64 {
        self.head.distance(self.tail)
    }
}

/// The distance from `p` to each of `segments` (one per segment, in order).
pub fn distances(segments: &[BoneSegment], p: DVec3, out: &mut Vec<f64>) {
    out.clear();
    out.extend(segments.iter().map(|s| s.distance(p)));
}

/// The nearest distance in `distances` and the segments within the tie tolerance of it.
pub fn nearest(distances: &[f64]) -> (f64, impl Iterator<Item = usize> + '_) {
    let d_min = distances.iter().copied().fold(f64::INFINITY, f64::min);
    let limit = d_min * (1.0 + TIE_TOLERANCE);
    let ties = distances
        .iter()
        .enumerate()
        .filter(move |(_, d)| **d <= limit)
        .map(|(j, _)| j);
    (d_min, ties)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_segment_and_to_a_point() {
        let s = BoneSegment {
            bone: 0,
            head: DVec3::ZERO,
            tail: DVec3::Y * 2.0,
        };
        assert_eq!(s.distance(DVec3::new(3.0, 1.0, 0.0)), 3.0);
        assert_eq!(s.distance(DVec3::new(0.0, 5.0, 4.0)), 5.0);
        assert_eq!(s.distance(DVec3::new(0.0, -3.0, 0.0)), 3.0);
        let point = BoneSegment {
            tail: DVec3::ZERO,
            ..s
        };
        assert_eq!(point.distance(DVec3::new(3.0, 4.0, 0.0)), 5.0);
        let (d, ties) = nearest(&[2.0, 1.0, 1.0, 3.0]);
        assert_eq!(d, 1.0);
        assert_eq!(ties.collect::<Vec<_>>(), vec![1, 2]);
    }
}
