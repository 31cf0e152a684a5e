//! IK timings: the humanoid with both hands dragged (warm-started from the previous frame, 1 cm
//! per frame) and solved from the rest pose, and the 12-segment tentacle with DLS, CCD and
//! FABRIK (iterations and time to tolerance, printed as a table before the timings).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Affine3A, Vec3};
use ossa_model::fk;
use ossa_model::ik::{Effector, IkSettings, IkSolver, Solver};
use ossa_model::random::Rng;
use ossa_model::rigs;
use ossa_model::skeleton::Skeleton;

/// A random pose within limits with the root at rest (so a locked root can reach it).
fn random_pose(s: &Skeleton, rng: &mut Rng) -> Vec<f64> {
    ossa_model::random::random_pose(s, rng, true)
}

fn origin(s: &Skeleton, q: &[f64], bone: usize) -> Vec3 {
    fk::world_transforms(s, q)[bone].translation.into()
}

/// Both hands drag along circles (radius 8 cm, 1 cm per frame) in front of the chest.
fn drag_targets(s: &Skeleton, hands: [usize; 2], frames: usize) -> Vec<[Vec3; 2]> {
    let rest = s.rest_pose();
    let mut q = rest.clone();
    for (name, v) in [
        ("elbow_l.angle", 1.2),
        ("elbow_r.angle", 1.2),
        ("shoulder_l.y", -0.5),
        ("shoulder_r.y", 0.5),
    ] {
        q[s.layout().index(name).unwrap()] = v;
    }
    let centers = hands.map(|h| origin(s, &q, h));
    let radius = 0.08f32;
    let step = 0.01 / radius;
    (0..frames)
        .map(|k| {
            let a = k as f32 * step;
            [
                centers[0] + radius * Vec3::new(a.cos(), a.sin(), 0.0),
                centers[1] + radius * Vec3::new(-a.cos(), a.sin(), 0.0),
            ]
        })
        .collect()
}

fn bench_humanoid(c: &mut Criterion) {
    let s = rigs::humanoid();
    let hands = [
        s.bone_index("hand_l").unwrap(),
        s.bone_index("hand_r").unwrap(),
    ];
    let settings = IkSettings::default();
    let mut ik = IkSolver::new(&s);

    // Warm-started drag: every solve starts from the previous frame's result.
    let path = drag_targets(&s, hands, 628);
    let mut q = s.rest_pose();
    let effectors = |t: &[Vec3; 2]| [Effector::new(hands[0], t[0]), Effector::new(hands[1], t[1])];
    ik.solve(
        &s,
        Affine3A::IDENTITY,
        &mut q,
        &effectors(&path[0]),
        &[],
        &settings,
    )
    .unwrap();
    let (mut reached, mut iterations) = (0, 0);
    for t in &path {
        let r = ik
            .solve(
                &s,
                Affine3A::IDENTITY,
                &mut q,
                &effectors(t),
                &[],
                &settings,
            )
            .unwrap();
        reached += r.reached as usize;
        iterations += r.iterations;
    }
    println!(
        "humanoid drag, both hands, 1 cm/frame: reached {reached}/{} frames, {:.2} iterations per solve",
        path.len(),
        iterations as f64 / path.len() as f64
    );
    let mut frame = 0;
    c.bench_function("ik_humanoid_two_hands_drag_warm", |b| {
        b.iter(|| {
            frame = (frame + 1) % path.len();
            let r = ik
                .solve(
                    &s,
                    Affine3A::IDENTITY,
                    &mut q,
                    &effectors(&path[frame]),
                    &[],
                    &settings,
                )
                .unwrap();
            black_box(r.reached)
        })
    });

    // From the rest pose to targets made by FK of random poses.
    let mut rng = Rng::new(2024);
    let targets: Vec<[Vec3; 2]> = (0..64)
        .map(|_| {
            let truth = random_pose(&s, &mut rng);
            [origin(&s, &truth, hands[0]), origin(&s, &truth, hands[1])]
        })
        .collect();
    let rest = s.rest_pose();
    let (mut reached, mut iterations, started) = (0, 0, Instant::now());
    for t in &targets {
        let mut q = rest.clone();
        let r = ik
            .solve(
                &s,
                Affine3A::IDENTITY,
                &mut q,
                &effectors(t),
                &[],
                &settings,
            )
            .unwrap();
        reached += r.reached as usize;
        iterations += r.iterations;
    }
    println!(
        "humanoid from rest, both hands: reached {reached}/{}, {:.1} iterations, {:.0} µs per solve (mean)",
        targets.len(),
        iterations as f64 / targets.len() as f64,
        started.elapsed().as_secs_f64() * 1e6 / targets.len() as f64
    );
    let mut k = 0;
    let mut q = rest.clone();
    c.bench_function("ik_humanoid_two_hands_from_rest", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            q.copy_from_slice(&rest);
            let r = ik
                .solve(
                    &s,
                    Affine3A::IDENTITY,
                    &mut q,
                    &effectors(&targets[k]),
                    &[],
                    &settings,
                )
                .unwrap();
            black_box(r.reached)
        })
    });
}

fn bench_tentacle(c: &mut Criterion) {
    let s = rigs::tentacle();
    let tip = s.bone_index("tip").unwrap();
    let mut rng = Rng::new(7);
    let targets: Vec<Vec3> = (0..100)
        .map(|_| origin(&s, &random_pose(&s, &mut rng), tip))
        .collect();
    let rest = s.rest_pose();
    let mut ik = IkSolver::new(&s);
    println!("tentacle (12 ball joints, cones), one reachable target from rest, 100 targets:");
    println!(
        "{:>8} {:>9} {:>16} {:>16} {:>12}",
        "solver", "reached", "mean iterations", "median iters", "mean time"
    );
    for solver in [Solver::Dls, Solver::Ccd, Solver::Fabrik] {
        let settings = IkSettings {
            solver,
            max_iterations: 2000,
            ..IkSettings::default()
        };
        let mut counts = Vec::new();
        let (mut reached, started) = (0, Instant::now());
        for &t in &targets {
            let mut q = rest.clone();
            let r = ik
                .solve(
                    &s,
                    Affine3A::IDENTITY,
                    &mut q,
                    &[Effector::new(tip, t)],
                    &[],
                    &settings,
                )
                .unwrap();
            reached += r.reached as usize;
            counts.push(r.iterations);
        }
        let mean_time = started.elapsed().as_secs_f64() * 1e6 / targets.len() as f64;
        counts.sort_unstable();
        let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
        println!(
            "{:>8} {:>6}/{} {:>16.1} {:>16} {:>9.0} µs",
            solver.name(),
            reached,
            targets.len(),
            mean,
            counts[counts.len() / 2],
            mean_time
        );
    }
    let mut group = c.benchmark_group("ik_tentacle_from_rest");
    for solver in [Solver::Dls, Solver::Ccd, Solver::Fabrik] {
        let settings = IkSettings {
            solver,
            max_iterations: 2000,
            ..IkSettings::default()
        };
        let mut k = 0;
        let mut q = rest.clone();
        group.bench_function(solver.name(), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                q.copy_from_slice(&rest);
                let r = ik
                    .solve(
                        &s,
                        Affine3A::IDENTITY,
                        &mut q,
                        &[Effector::new(tip, targets[k])],
                        &[],
                        &settings,
                    )
                    .unwrap();
                black_box(r.reached)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_humanoid, bench_tentacle);
criterion_main!(benches);
