//! Skinning throughput: a 100,000-vertex mesh, four influences per vertex, positions and
//! normals, on the humanoid skeleton in a random pose; LBS and DQS, portable, AVX2 + FMA and
//! AVX-512 kernels (those the CPU runs), on one and two threads.
//! Run: `cargo bench --bench skinning -- --warm-up-time 1 --measurement-time 3`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::time::Duration;

use ossa_test_support::thread_cpu_ns;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{Affine3A, Vec3};
use ossa_model::fk;
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use ossa_model::random::Rng;
use ossa_model::rigs;
use ossa_model::skinning::{Kernels, Skinner, SkinningMethod};

const VERTICES: usize = 100_000;

/// A random mesh bound to `bones` bones with four distinct influences per vertex.
fn mesh(bones: usize, world_at_rest: &[Affine3A]) -> SkinnedMesh {
    let mut rng = Rng::new(0x2545_F491_4F6C_DD1D);
    let positions: Vec<Vec3> = (0..VERTICES)
        .map(|_| {
            Vec3::new(
                (rng.next_f64() as f32) - 0.5,
                (rng.next_f64() as f32) * 1.8,
                (rng.next_f64() as f32) - 0.5,
            )
        })
        .collect();
    let normals: Vec<Vec3> = (0..VERTICES)
        .map(|_| {
            Vec3::new(
                (rng.next_f64() as f32) - 0.5,
                (rng.next_f64() as f32) - 0.5,
                (rng.next_f64() as f32) - 0.5,
            )
            .normalize_or(Vec3::Y)
        })
        .collect();
    let lists: Vec<Vec<(u16, f32)>> = (0..VERTICES)
        .map(|_| {
            let first = ((rng.next_f64() as f32) * bones as f32) as usize % bones;
            (0..4)
                .map(|k| {
                    (
                        ((first + k * 3) % bones) as u16,
                        0.1 + (rng.next_f64() as f32),
                    )
                })
                .collect()
        })
        .collect();
    let (influences, _) = Influences::from_lists(&lists, 4);
    assert_eq!(influences.per_vertex(), 4);
    let skin = Skin {
        bones: (0..bones).collect(),
        bone_from_mesh: world_at_rest.iter().map(Affine3A::inverse).collect(),
    };
    let indices = (0..(VERTICES / 3 * 3) as u32).collect();
    SkinnedMesh::skinned(
        "bench",
        0,
        0,
        Geometry {
            positions,
            normals: Some(normals),
            indices,
        },
        skin,
        influences,
    )
    .expect("valid mesh")
}

fn skinning(c: &mut Criterion) {
    let skeleton = rigs::humanoid();
    let rest = fk::world_transforms(&skeleton, &skeleton.rest_pose());
    let mesh = mesh(skeleton.len(), &rest);
    let mut q = skeleton.rest_pose();
    let mut rng = Rng::new(42);
    for (v, d) in q.iter_mut().zip(skeleton.layout().dofs()) {
        if let (Some(a), Some(b)) = (d.min, d.max) {
            *v = a + (b - a) * rng.next_f64();
        }
    }
    let world = fk::world_transforms(&skeleton, &q);
    let kernels: Vec<Kernels> = Kernels::ALL.into_iter().filter(|k| k.available()).collect();
    let mut group = c.benchmark_group("skinning_100k_4_influences");
    group.throughput(Throughput::Elements(VERTICES as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        for &kernel in &kernels {
            for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
                let mut skinner = Skinner::new();
                skinner.set_kernels(kernel);
                let name = format!("{}_{}_{threads}_thread", method.name(), kernel.name());
                // Each iteration runs inside the pool (microseconds of hand-off per 100k vertices).
                group.bench_function(name, |b| {
                    b.iter(|| {
                        pool.install(|| {
                            skinner.update(
                                std::hint::black_box(&mesh),
                                std::hint::black_box(&world),
                                method,
                            )
                        })
                        .expect("skins")
                    })
                });
                std::hint::black_box(&skinner.positions);
            }
        }
    }
    group.finish();
    // The same on one thread, timed by the thread's own CPU time: on a shared machine wall time
    // also counts the time other processes hold the core.
    let mut group = c.benchmark_group("skinning_100k_4_influences_cpu_time");
    group.throughput(Throughput::Elements(VERTICES as u64));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    for &kernel in &kernels {
        for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
            let mut skinner = Skinner::new();
            skinner.set_kernels(kernel);
            let name = format!("{}_{}_1_thread", method.name(), kernel.name());
            group.bench_function(name, |b| {
                b.iter_custom(|iterations| {
                    pool.install(|| {
                        let start = thread_cpu_ns();
                        for _ in 0..iterations {
                            skinner
                                .update(
                                    std::hint::black_box(&mesh),
                                    std::hint::black_box(&world),
                                    method,
                                )
                                .expect("skins");
                        }
                        Duration::from_nanos(thread_cpu_ns().saturating_sub(start))
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, skinning);
criterion_main!(benches);
