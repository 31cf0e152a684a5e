//! Sampling q(t): a 60-coordinate clip with 1,000 Bézier keys per curve at random times (target
//! ≤ 5 µs per full q(t)), the same with linear keys, and a 12-track squad/slerp quaternion clip.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DQuat, DVec3, Vec3};
use ossa_model::animation::{
    Clip, Curve, Interpolation, Key, RotationInterpolation, RotationKey, RotationTrack,
};
use ossa_model::joint::{Chart, Joint};
use ossa_model::random::Rng;
use ossa_model::rigs;
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::{Bone, Skeleton};

/// 20 ball joints on an Euler chart: 60 coordinates.
fn skeleton_60() -> Skeleton {
    let chart = Chart::Euler {
        order: EulerOrder::XYZ,
    };
    let mut bones = Vec::new();
    for i in 0..20usize {
        let parent = i.checked_sub(1);
        bones.push(Bone::new(
            &format!("b{i}"),
            parent,
            Vec3::Y,
            Joint::Ball {
                chart,
                limits: Default::default(),
            },
        ));
    }
    Skeleton::new(bones).unwrap()
}

fn clip_60(interpolation: Interpolation, rng: &mut Rng) -> (Skeleton, Clip) {
    let skeleton = skeleton_60();
    let mut clip = Clip::new("bench", &skeleton);
    for d in 0..skeleton.layout().len() {
        let mut t = 0.0;
        let keys: Vec<Key> = (0..1000)
            .map(|_| {
                t += 0.01 + 0.05 * rng.next_f64();
                Key::new(t, rng.next_f64() * 6.0 - 3.0).with_interpolation(interpolation)
            })
            .collect();
        *clip.curve_mut(d).unwrap() = Curve::from_keys(keys).unwrap();
    }
    clip.duration = clip.last_key_time();
    (skeleton, clip)
}

fn bench_sampling(c: &mut Criterion) {
    let mut rng = Rng::new(0x1234_5678);
    for (name, interpolation) in [
        ("bezier", Interpolation::Bezier),
        ("linear", Interpolation::Linear),
    ] {
        let (skeleton, clip) = clip_60(interpolation, &mut rng);
        let times: Vec<f64> = (0..4096).map(|_| rng.next_f64() * clip.duration).collect();
        let mut q = skeleton.rest_pose();
        let mut i = 0;
        c.bench_function(
            &format!("sample q(t): 60 curves x 1000 {name} keys, random t"),
            |b| {
                b.iter(|| {
                    i = (i + 1) & 4095;
                    clip.sample_into(black_box(times[i]), &mut q);
                    black_box(&q);
                })
            },
        );
    }
    // Quaternion tracks: the tentacle with 1000 keys per joint.
    let skeleton = rigs::tentacle();
    let mut clip = Clip::new("tracks", &skeleton);
    for (n, interpolation) in [
        (0usize, RotationInterpolation::Squad),
        (1, RotationInterpolation::Linear),
    ] {
        for t in 0..clip.tracks().len() {
            let mut time = 0.0;
            let keys: Vec<RotationKey> = (0..1000)
                .map(|_| {
                    time += 0.02 + 0.02 * rng.next_f64();
                    let axis = DVec3::new(
                        rng.next_f64() - 0.5,
                        rng.next_f64() - 0.5,
                        rng.next_f64() - 0.5,
                    )
                    .normalize_or(DVec3::Z);
                    let mut k =
                        RotationKey::new(time, DQuat::from_axis_angle(axis, rng.next_f64()));
                    k.interpolation = interpolation;
                    k
                })
                .collect();
            *clip.track_mut(t).unwrap() = RotationTrack::from_keys(keys).unwrap();
        }
        clip.duration = clip.last_key_time();
        let times: Vec<f64> = (0..4096).map(|_| rng.next_f64() * clip.duration).collect();
        let mut q = skeleton.rest_pose();
        let mut i = 0;
        let name = if n == 0 { "squad" } else { "slerp" };
        c.bench_function(
            &format!("sample q(t): 12 quaternion tracks x 1000 {name} keys, random t"),
            |b| {
                b.iter(|| {
                    i = (i + 1) & 4095;
                    clip.sample_into(black_box(times[i]), &mut q);
                    black_box(&q);
                })
            },
        );
    }
}

criterion_group!(benches, bench_sampling);
criterion_main!(benches);
