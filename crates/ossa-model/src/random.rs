//! Reproducible random poses (a small xorshift generator, no extra crates): the editor's
//! "Randomize pose" and the tests and benchmarks that need poses within limits.

use std::f64::consts::PI;

use super::dofs;
use super::joint::{DofKind, Joint};
use super::skeleton::Skeleton;

/// A xorshift64 generator: deterministic for a seed, uniform enough for poses and targets.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator started from `seed` (zero is replaced by a fixed odd constant).
    pub fn new(seed: u64) -> Rng {
        Rng(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// A uniform number in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform number in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }
}

/// A random pose: limited coordinates uniform within their limits, unlimited angles in ±π,
/// translations within ±0.5 of rest, quaternions random then normalized; every joint is then
/// moved into its limits. With `root_at_rest`, free joints keep their rest coordinates.
pub fn random_pose(skeleton: &Skeleton, rng: &mut Rng, root_at_rest: bool) -> Vec<f64> {
    let bones = skeleton.bones();
    let mut q: Vec<f64> = skeleton
        .layout()
        .dofs()
        .iter()
        .map(|d| {
            if root_at_rest && matches!(bones[d.bone].joint, Joint::Free { .. }) {
                return d.rest;
            }
            match (d.min, d.max) {
                (Some(a), Some(b)) => rng.range(a, b),
                _ => match d.kind {
                    DofKind::Translation => d.rest + rng.range(-0.5, 0.5),
                    DofKind::QuaternionComponent => rng.range(-1.0, 1.0),
                    DofKind::Angle | DofKind::RotationVectorComponent => rng.range(-PI, PI),
                },
            }
        })
        .collect();
    dofs::enforce_limits(skeleton.layout(), bones, &mut q);
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigs;

    #[test]
    fn poses_are_reproducible_and_within_limits() {
        for name in rigs::BUILTIN_RIGS {
            let s = rigs::builtin(name).unwrap();
            let a = random_pose(&s, &mut Rng::new(9), false);
            let b = random_pose(&s, &mut Rng::new(9), false);
            assert_eq!(a, b);
            assert!(
                dofs::within_limits(s.layout(), s.bones(), &a, 1e-9),
                "{name}"
            );
            let c = random_pose(&s, &mut Rng::new(10), true);
            assert_ne!(a, c);
        }
    }

    #[test]
    fn numbers_are_uniform_in_range() {
        let mut r = Rng::new(1);
        let xs: Vec<f64> = (0..10_000).map(|_| r.range(-2.0, 3.0)).collect();
        assert!(xs.iter().all(|x| (-2.0..3.0).contains(x)));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((mean - 0.5).abs() < 0.05, "mean {mean}");
    }
}
