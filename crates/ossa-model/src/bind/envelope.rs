//! Envelope weights: each bone is a capsule around its segment, of radius
//! `ENVELOPE_RADIUS` × its length (a bone without length: that fraction of the mean bone length).
//! A vertex inside a capsule takes that bone fully; the weight falls off smoothly to zero at twice
//! the radius; the weights of the bones that reach a vertex are normalized. A vertex no capsule
//! reaches is unbound (the caller gives it its nearest bone).

use glam::DVec3;

use super::bones::{self, BoneSegment};

/// Capsule radius as a fraction of the bone's length.
pub const ENVELOPE_RADIUS: f64 = 0.5;

/// The envelope weights of each vertex of `positions` as `(segment, weight)` lists (empty for a
/// vertex no envelope reaches); `size` is the mesh's size, the radius of last resort when no bone
/// has a length.
pub fn envelope_weights(
    positions: &[DVec3],
    segments: &[BoneSegment],
    size: f64,
) -> Vec<Vec<(usize, f64)>> {
    let radii = capsule_radii(segments, size);
    let mut d = Vec::with_capacity(segments.len());
    positions
        .iter()
        .map(|&p| {
            bones::distances(segments, p, &mut d);
            d.iter()
                .zip(&radii)
                .enumerate()
                .filter_map(|(j, (&d, &r))| {
                    let w = falloff(d / r);
                    (w > 0.0).then_some((j, w))
                })
                .collect()
        })
        .collect()
}

/// The capsule radius of each segment.
fn capsule_radii(segments: &[BoneSegment], size: f64) -> Vec<f64> {
    let long: Vec<f64> = segments
        .iter()
        .map(BoneSegment::length)
        .filter(|l| *l > 0.0)
        .collect();
    let fallback = if long.is_empty() {
        0.1 * size
    } else {
        long.iter().sum::<f64>() / long.len() as f64
    };
    segments
        .iter()
        .map(|s| {
            let l = s.length();
            ENVELOPE_RADIUS * if l > 0.0 { l } else { fallback }
        })
        .map(|r| r.max(f64::MIN_POSITIVE))
        .collect()
}

/// 1 inside the capsule (`x = d / r ≤ 1`), a smoothstep down to 0 at `x = 2`, 0 beyond.
fn falloff(x: f64) -> f64 {
    let t = (2.0 - x).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_full_outside_nothing_between_smooth() {
        let s = [
            BoneSegment {
                bone: 0,
                head: DVec3::ZERO,
                tail: DVec3::Y * 2.0,
            },
            BoneSegment {
                bone: 1,
                head: DVec3::Y * 2.0,
                tail: DVec3::Y * 4.0,
            },
        ];
        let p = [
            DVec3::new(0.5, -0.5, 0.0),
            DVec3::new(5.0, 1.0, 0.0),
            DVec3::new(1.5, 0.0, 0.0),
        ];
        let w = envelope_weights(&p, &s, 4.0);
        assert_eq!(w[0], vec![(0, 1.0)]);
        assert!(w[1].is_empty());
        assert_eq!(w[2], vec![(0, 0.5)]);
    }
}
