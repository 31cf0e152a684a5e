//! Rotation conversion throughput: Euler → quaternion, quaternion → Euler and slerp over a batch
//! of 4096 random inputs (throughput is reported per element).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::DQuat;
use ossa_model::rotation::{EulerOrder, euler_to_quat, quat_to_euler, slerp};
use std::hint::black_box;

const BATCH: usize = 4096;

/// SplitMix64: a small deterministic generator so the inputs are the same on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn angle(&mut self) -> f64 {
        (self.next_unit() * 2.0 - 1.0) * std::f64::consts::PI
    }
}

fn random_triples(rng: &mut SplitMix) -> Vec<[f64; 3]> {
    (0..BATCH)
        .map(|_| [rng.angle(), rng.angle(), rng.angle()])
        .collect()
}

fn bench_rotation(c: &mut Criterion) {
    let mut rng = SplitMix(0x05_5A);
    let triples = random_triples(&mut rng);
    let order_zyx = EulerOrder::ZYX;
    let order_zxz = EulerOrder::zxz;
    let quats: Vec<DQuat> = triples.iter().map(|&a| euler_to_quat(order_zyx, a)).collect();
    let others: Vec<DQuat> = random_triples(&mut rng)
        .iter()
        .map(|&a| euler_to_quat(order_zyx, a))
        .collect();
    let ts: Vec<f64> = (0..BATCH).map(|_| rng.next_unit()).collect();
    let mut quat_out = vec![DQuat::IDENTITY; BATCH];
    let mut angle_out = vec![[0.0f64; 3]; BATCH];

    let mut group = c.benchmark_group("rotation");
    group.throughput(Throughput::Elements(BATCH as u64));
    for (name, order) in [("euler_to_quat_ZYX", order_zyx), ("euler_to_quat_zxz", order_zxz)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for (out, angles) in quat_out.iter_mut().zip(&triples) {
                    *out = euler_to_quat(black_box(order), *angles);
                }
                black_box(&quat_out);
            })
        });
    }
    // Reference floor: the three libm sin_cos calls every Euler → quaternion conversion needs.
    group.bench_function("reference_three_sin_cos", |b| {
        b.iter(|| {
            for (out, angles) in quat_out.iter_mut().zip(&triples) {
                let [(s0, c0), (s1, c1), (s2, c2)] =
                    black_box(*angles).map(|a| (0.5 * a).sin_cos());
                *out = DQuat::from_xyzw(s0 + c1, s1 + c2, s2 + c0, c0);
            }
            black_box(&quat_out);
        })
    });
    for (name, order) in [("quat_to_euler_ZYX", order_zyx), ("quat_to_euler_zxz", order_zxz)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                for (out, q) in angle_out.iter_mut().zip(&quats) {
                    *out = quat_to_euler(black_box(order), *q).angles;
                }
                black_box(&angle_out);
            })
        });
    }
    group.bench_function("slerp_shortest", |b| {
        b.iter(|| {
            for (((out, q0), q1), t) in quat_out.iter_mut().zip(&quats).zip(&others).zip(&ts) {
                *out = slerp(*q0, *q1, *t, true);
            }
            black_box(&quat_out);
        })
    });
    group.finish();
}

criterion_group!(benches, bench_rotation);
criterion_main!(benches);
