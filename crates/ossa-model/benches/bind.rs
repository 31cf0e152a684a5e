//! Binding speed (issue 24: a 35,000-vertex, 60-bone mesh in under 2 s on one core): a closed,
//! wavy tube of 1,094 rings × 32 vertices (35,008 vertices, 70,016 triangles) with 60 bones along
//! its axis, bone heat (weld, robust Laplacian, one factorization, one solve per bone, 4
//! influences kept) and envelopes. faer runs single-threaded (no rayon feature), so this is one core.
//! Run: `cargo bench -p ossa-model --bench bind`.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{DVec3, Vec3};
use ossa_model::bind::{BindJob, BindMethod, BindOptions, BoneSegment};

const RINGS: usize = 1094;
const AROUND: usize = 32;
const BONES: usize = 60;

/// The tube (radius varying along the axis, rings joined into triangles) and its bones.
fn tube() -> (Vec<Vec3>, Vec<u32>, Vec<BoneSegment>) {
    let length = 6.0f32;
    let mut p = Vec::with_capacity(RINGS * AROUND);
    for r in 0..RINGS {
        let y = length * r as f32 / (RINGS - 1) as f32;
        let radius = 0.2 + 0.05 * (3.0 * y).sin();
        for a in 0..AROUND {
            let t = std::f32::consts::TAU * a as f32 / AROUND as f32;
            p.push(Vec3::new(radius * t.cos(), y, radius * t.sin()));
        }
    }
    let id = |r: usize, a: usize| (r * AROUND + a % AROUND) as u32;
    let mut idx = Vec::with_capacity(6 * RINGS * AROUND);
    for r in 0..RINGS - 1 {
        for a in 0..AROUND {
            idx.extend([id(r, a), id(r + 1, a), id(r + 1, a + 1)]);
            idx.extend([id(r, a), id(r + 1, a + 1), id(r, a + 1)]);
        }
    }
    let step = f64::from(length) / BONES as f64;
    let segments = (0..BONES)
        .map(|j| BoneSegment {
            bone: j,
            head: DVec3::Y * (step * j as f64),
            tail: DVec3::Y * (step * (j + 1) as f64),
        })
        .collect();
    (p, idx, segments)
}

fn bench(c: &mut Criterion) {
    let (p, idx, segments) = tube();
    assert_eq!((p.len(), segments.len()), (35_008, 60));
    let mut group = c.benchmark_group("bind_35k_vertices_60_bones");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    for method in [BindMethod::Heat, BindMethod::Envelope] {
        group.bench_function(method.name(), |b| {
            b.iter(|| {
                let job = BindJob {
                    positions: &p,
                    indices: &idx,
                    segments: &segments,
                    options: BindOptions {
                        method,
                        max_influences: 4,
                        ..Default::default()
                    },
                };
                let out = job.run().unwrap();
                assert!(out.unbound.is_empty() || method == BindMethod::Envelope);
                out
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
