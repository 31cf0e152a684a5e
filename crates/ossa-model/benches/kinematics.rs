//! FK of a 128-bone skeleton (the loop `forward` picks, and the portable one) and the Jacobian
//! of a 2-effector humanoid.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Affine3A, DVec3, Vec3};
use ossa_model::fk;
use ossa_model::jacobian::position_jacobian;
use ossa_model::joint::{BallLimits, Chart, Joint, Limit};
use ossa_model::rigs;
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::{Bone, Skeleton};

/// A 128-bone tree: 8 chains of 16 under a free root; joints alternate ball (quaternion or
/// Euler chart) and hinge.
fn skeleton_128(euler: bool) -> Skeleton {
    let chart = if euler {
        Chart::Euler {
            order: EulerOrder::XYZ,
        }
    } else {
        Chart::Quaternion
    };
    let mut bones = vec![Bone::new("root", None, Vec3::ZERO, Joint::Free { chart })];
    for c in 0..8 {
        let mut parent = 0;
        for i in 0..15 {
            let joint = if i % 2 == 0 {
                Joint::Ball {
                    chart,
                    limits: BallLimits::None,
                }
            } else {
                Joint::Hinge {
                    axis: [1.0, 0.0, 0.0],
                    limit: Some(Limit::new(-2.0, 2.0)),
                }
            };
            let offset = if i == 0 {
                Vec3::new(c as f32 * 0.1, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.1, 0.0)
            };
            bones.push(Bone::new(&format!("c{c}b{i}"), Some(parent), offset, joint));
            parent = bones.len() - 1;
        }
    }
    while bones.len() < 128 {
        let n = bones.len();
        bones.push(Bone::new(
            &format!("extra{n}"),
            Some(0),
            Vec3::Y,
            Joint::Hinge {
                axis: [0.0, 0.0, 1.0],
                limit: None,
            },
        ));
    }
    Skeleton::new(bones).unwrap()
}

fn bench_fk(c: &mut Criterion) {
    for euler in [false, true] {
        let s = skeleton_128(euler);
        assert_eq!(s.len(), 128);
        let mut q = s.rest_pose();
        for (i, v) in q.iter_mut().enumerate() {
            *v += 0.01 * (i % 7) as f64;
        }
        let mut world = vec![Affine3A::IDENTITY; s.len()];
        let name = if euler {
            "fk_128_bones_euler_balls"
        } else {
            "fk_128_bones_quaternion_balls"
        };
        c.bench_function(name, |b| {
            b.iter(|| fk::forward(&s, black_box(&q), Affine3A::IDENTITY, &mut world))
        });
        // The portable loop, for comparison on CPUs where `forward` runs the AVX2 one.
        c.bench_function(&format!("{name}_portable"), |b| {
            b.iter(|| fk::forward_portable(&s, black_box(&q), Affine3A::IDENTITY, &mut world))
        });
    }
}

fn bench_jacobian(c: &mut Criterion) {
    let s = rigs::humanoid();
    let mut q = s.rest_pose();
    for (i, v) in q.iter_mut().enumerate() {
        *v += 0.02 * (i % 5) as f64;
    }
    let world = fk::world_transforms(&s, &q);
    let hands = [
        s.bone_index("hand_l").unwrap(),
        s.bone_index("hand_r").unwrap(),
    ];
    let mut columns = vec![DVec3::ZERO; q.len()];
    let mut both = vec![DVec3::ZERO; 2 * q.len()];
    c.bench_function("jacobian_humanoid_two_hands", |b| {
        b.iter(|| {
            for (k, &h) in hands.iter().enumerate() {
                position_jacobian(
                    &s,
                    black_box(&q),
                    Affine3A::IDENTITY,
                    &world,
                    h,
                    Vec3::ZERO,
                    &mut columns,
                );
                both[k * q.len()..(k + 1) * q.len()].copy_from_slice(&columns);
            }
            black_box(&both);
        })
    });
}

criterion_group!(benches, bench_fk, bench_jacobian);
criterion_main!(benches);
