//! Forward kinematics and Jacobians against known truths: closed-form chains, finite
//! differences on random poses of every built-in rig, scaled and mirrored parents.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, DVec3, Quat, Vec3};
use ossa_model::fk;
use ossa_model::jacobian::{orientation_jacobian, position_jacobian};
use ossa_model::joint::{Chart, Joint};
use ossa_model::random::Rng;
use ossa_model::rigs;
use ossa_model::rotation::EulerOrder;
use ossa_model::skeleton::{Bone, Skeleton};

fn random_pose(s: &Skeleton, rng: &mut Rng) -> Vec<f64> {
    ossa_model::random::random_pose(s, rng, false)
}

fn assert_close(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!(
        (a - b).length() <= tol,
        "{what}: {a} vs {b} (difference {})",
        (a - b).length()
    );
}

#[test]
fn planar_hinge_chain_matches_closed_form() {
    let lengths = [0.5f32, 0.3, 0.2];
    let z = Joint::Hinge {
        axis: [0.0, 0.0, 1.0],
        limit: None,
    };
    let bones = vec![
        Bone::new("a", None, Vec3::ZERO, z.clone()),
        Bone::new("b", Some(0), Vec3::X * lengths[0], z.clone()),
        Bone::new("c", Some(1), Vec3::X * lengths[1], z.clone()),
        Bone::new("end", Some(2), Vec3::X * lengths[2], Joint::Fixed),
    ];
    let s = Skeleton::new(bones).unwrap();
    let theta = [0.3f64, -1.1, 0.7];
    let world = fk::world_transforms(&s, &theta);
    let mut expected = Vec3::ZERO;
    let mut sum = 0.0;
    for (l, t) in lengths.iter().zip(theta) {
        sum += t;
        expected += *l * Vec3::new(sum.cos() as f32, sum.sin() as f32, 0.0);
    }
    assert_close(world[3].translation.into(), expected, 1e-6, "chain end");
}

#[test]
fn hinge_is_the_lecture_formula() {
    // M = T(c) R(θ, a): a point p on the child lands at c + R(θ, a) p in the parent.
    let axis = Vec3::new(1.0, 2.0, -0.5).normalize();
    let c = Vec3::new(0.2, -0.4, 1.0);
    let bones = vec![Bone::new(
        "h",
        None,
        c,
        Joint::Hinge {
            axis: axis.as_dvec3().to_array(),
            limit: None,
        },
    )];
    let s = Skeleton::new(bones).unwrap();
    let world = fk::world_transforms(&s, &[0.9]);
    let p = Vec3::new(0.3, 0.1, -0.2);
    let expected = c + Quat::from_axis_angle(axis, 0.9) * p;
    assert_close(world[0].transform_point3(p), expected, 1e-6, "hinge point");
}

#[test]
fn slider_moves_along_its_axis() {
    let bones = vec![Bone::new(
        "s",
        None,
        Vec3::new(1.0, 0.0, 0.0),
        Joint::Slider {
            axis: [0.0, 3.0, 4.0],
            limit: None,
        },
    )];
    let s = Skeleton::new(bones).unwrap();
    let world = fk::world_transforms(&s, &[2.0]);
    assert_close(
        world[0].translation.into(),
        Vec3::new(1.0, 1.2, 1.6),
        1e-6,
        "slider",
    );
}

#[test]
fn ball_joint_in_every_chart_gives_the_same_rotation() {
    let target = glam::DQuat::from_euler(glam::EulerRot::YXZ, 0.4, -0.7, 1.2);
    let tail = Vec3::new(0.0, 1.0, 0.0);
    let mut charts: Vec<Chart> = EulerOrder::ALL
        .iter()
        .map(|&order| Chart::Euler { order })
        .collect();
    charts.push(Chart::Quaternion);
    charts.push(Chart::RotationVector);
    for chart in charts {
        let joint = Joint::Ball {
            chart,
            limits: Default::default(),
        };
        let s = Skeleton::new(vec![
            Bone::new("b", None, Vec3::ZERO, joint),
            Bone::new("t", Some(0), tail, Joint::Fixed),
        ])
        .unwrap();
        let mut coords = [0.0; 4];
        chart.from_quat_nearest(
            target,
            &chart
                .identity_coords()
                .iter()
                .copied()
                .chain([0.0])
                .collect::<Vec<_>>(),
            &mut coords,
        );
        let world = fk::world_transforms(&s, &coords[..chart.len()]);
        assert_close(
            world[1].translation.into(),
            (target * tail.as_dvec3()).as_vec3(),
            1e-5,
            &format!("{chart:?}"),
        );
    }
}

#[test]
fn fk_under_scaled_and_mirrored_parents() {
    let s = rigs::humanoid();
    let mut rng = Rng::new(7);
    let q = random_pose(&s, &mut rng);
    let base = fk::world_transforms(&s, &q);
    let parents = [
        Affine3A::from_scale(Vec3::splat(2.5)),
        Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        Affine3A::from_scale_rotation_translation(
            Vec3::new(1.0, 0.5, 2.0),
            Quat::from_rotation_y(0.8),
            Vec3::new(3.0, 0.0, -1.0),
        ),
    ];
    for root in parents {
        let mut world = vec![Affine3A::IDENTITY; s.len()];
        fk::forward(&s, &q, root, &mut world);
        for (w, b) in world.iter().zip(&base) {
            assert_close(
                w.translation.into(),
                root.transform_point3(b.translation.into()),
                1e-5,
                "scaled/mirrored root",
            );
        }
    }
}

#[test]
fn subtree_update_matches_full_pass() {
    let s = rigs::humanoid();
    let mut rng = Rng::new(11);
    let mut q = random_pose(&s, &mut rng);
    let mut world = fk::world_transforms(&s, &q);
    let shoulder = s.bone_index("shoulder_l").unwrap();
    let dof = s.layout().bone_dofs(shoulder).start;
    q[dof] += 0.3;
    fk::forward_subtree(&s, &q, Affine3A::IDENTITY, &mut world, shoulder);
    let full = fk::world_transforms(&s, &q);
    for (a, b) in world.iter().zip(&full) {
        assert!(a.abs_diff_eq(*b, 1e-6));
    }
}

/// Central finite differences of the world position of `point` on `bone`.
fn finite_difference(s: &Skeleton, q: &[f64], bone: usize, point: Vec3, h: f64) -> Vec<DVec3> {
    (0..q.len())
        .map(|k| {
            let mut plus = q.to_vec();
            let mut minus = q.to_vec();
            plus[k] += h;
            minus[k] -= h;
            let a = fk::world_transforms(s, &plus)[bone]
                .transform_point3(point)
                .as_dvec3();
            let b = fk::world_transforms(s, &minus)[bone]
                .transform_point3(point)
                .as_dvec3();
            (a - b) / (2.0 * h)
        })
        .collect()
}

#[test]
fn position_jacobian_matches_finite_differences_on_every_rig() {
    let mut rng = Rng::new(42);
    for name in rigs::BUILTIN_RIGS {
        let s = rigs::builtin(name).unwrap();
        for trial in 0..5 {
            let q = random_pose(&s, &mut rng);
            let world = fk::world_transforms(&s, &q);
            for bone in 0..s.len() {
                let point = s.bones()[bone].tail;
                let mut analytic = vec![DVec3::ZERO; q.len()];
                position_jacobian(
                    &s,
                    &q,
                    Affine3A::IDENTITY,
                    &world,
                    bone,
                    point,
                    &mut analytic,
                );
                let numeric = finite_difference(&s, &q, bone, point, 1e-3);
                let diff: f64 = analytic
                    .iter()
                    .zip(&numeric)
                    .map(|(a, n)| (*a - *n).length_squared())
                    .sum::<f64>()
                    .sqrt();
                let norm: f64 = numeric
                    .iter()
                    .map(|n| n.length_squared())
                    .sum::<f64>()
                    .sqrt();
                assert!(
                    diff <= 1e-3 * norm.max(1e-2),
                    "{name} trial {trial} bone {}: relative error {}",
                    s.bones()[bone].name,
                    diff / norm.max(1e-2)
                );
            }
        }
    }
}

#[test]
fn position_jacobian_under_scaled_and_mirrored_roots() {
    let s = rigs::humanoid();
    let q = random_pose(&s, &mut Rng::new(21));
    let hand = s.bone_index("hand_l").unwrap();
    for root in [
        Affine3A::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        Affine3A::from_scale(Vec3::new(2.0, 0.5, 1.0)),
    ] {
        let mut world = vec![Affine3A::IDENTITY; s.len()];
        fk::forward(&s, &q, root, &mut world);
        let mut analytic = vec![DVec3::ZERO; q.len()];
        position_jacobian(&s, &q, root, &world, hand, Vec3::ZERO, &mut analytic);
        let h = 1e-3;
        for k in 0..q.len() {
            let at = |d: f64| {
                let mut p = q.clone();
                p[k] += d;
                let mut w = vec![Affine3A::IDENTITY; s.len()];
                fk::forward(&s, &p, root, &mut w);
                w[hand].translation.as_dvec3()
            };
            let numeric = (at(h) - at(-h)) / (2.0 * h);
            assert!(
                (numeric - analytic[k]).length() < 1e-3 * numeric.length().max(0.1),
                "dof {k}: {numeric} vs {}",
                analytic[k]
            );
        }
    }
}

#[test]
fn orientation_jacobian_matches_finite_differences() {
    let mut rng = Rng::new(5);
    for name in rigs::BUILTIN_RIGS {
        let s = rigs::builtin(name).unwrap();
        let q = random_pose(&s, &mut rng);
        let world = fk::world_transforms(&s, &q);
        let bone = s.len() - 1;
        let mut analytic = vec![DVec3::ZERO; q.len()];
        orientation_jacobian(&s, &q, Affine3A::IDENTITY, &world, bone, &mut analytic);
        let h = 1e-3;
        for k in 0..q.len() {
            let mut plus = q.clone();
            let mut minus = q.clone();
            plus[k] += h;
            minus[k] -= h;
            let rp =
                glam::DQuat::from_mat3(&fk::world_transforms(&s, &plus)[bone].matrix3.as_dmat3());
            let rm =
                glam::DQuat::from_mat3(&fk::world_transforms(&s, &minus)[bone].matrix3.as_dmat3());
            // ω ≈ log(R+ R-ᵀ) / 2h
            let delta = (rp * rm.inverse()).normalize();
            let delta = if delta.w < 0.0 { -delta } else { delta };
            let omega = ossa_model::rotation::quat_to_rotvec(delta) / (2.0 * h);
            assert!(
                (omega - analytic[k]).length() < 2e-3 * analytic[k].length().max(1.0),
                "{name} dof {}: {omega} vs {}",
                s.layout().dofs()[k].name,
                analytic[k]
            );
        }
    }
}

#[test]
fn chart_switch_keeps_world_transforms() {
    let s = rigs::humanoid();
    let mut rng = Rng::new(3);
    let q = random_pose(&s, &mut rng);
    let before = fk::world_transforms(&s, &q);
    let shoulder = s.bone_index("shoulder_l").unwrap();
    let mut charts: Vec<Chart> = EulerOrder::ALL
        .iter()
        .map(|&order| Chart::Euler { order })
        .collect();
    charts.extend([Chart::Quaternion, Chart::RotationVector]);
    for chart in charts {
        let (s2, q2) = s.with_chart(shoulder, chart, &q).expect("ball joint");
        let after = fk::world_transforms(&s2, &q2);
        for (a, b) in after.iter().zip(&before) {
            assert!(a.abs_diff_eq(*b, 1e-5), "{chart:?}");
        }
        assert_eq!(s2.layout().len(), q2.len());
    }
}

#[test]
fn model_has_no_ui_dependency() {
    let root = ossa_test_support::repo_path("crates/ossa-model/src");
    let mut stack = vec![root];
    let mut checked = 0;
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for ui in ["egui", "eframe", "rfd", "wgpu", "winit"] {
                    let used = code.contains(&format!("{ui}::"))
                        || code.trim_start().starts_with(&format!("use {ui}"));
                    assert!(
                        !used,
                        "{}:{}: the model must not use {ui}: {line}",
                        path.display(),
                        n + 1
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 5, "found the model sources");
}

#[test]
fn free_root_with_an_euler_chart_is_translation_then_rotation() {
    let tail = Vec3::new(0.0, 1.0, 0.5);
    let mut rng = Rng::new(7);
    for order in EulerOrder::ALL {
        let s = Skeleton::new(vec![
            Bone::new(
                "root",
                None,
                Vec3::ZERO,
                Joint::Free {
                    chart: Chart::Euler { order },
                },
            ),
            Bone::new("t", Some(0), tail, Joint::Fixed),
        ])
        .unwrap();
        let angles = [0; 3].map(|_| rng.range(-4.0, 4.0));
        let q = [0.3, -1.2, 2.0, angles[0], angles[1], angles[2]];
        let expected = DVec3::new(0.3, -1.2, 2.0)
            + ossa_model::rotation::euler_to_quat(order, angles) * tail.as_dvec3();
        let world = fk::world_transforms(&s, &q);
        assert_close(
            world[1].translation.into(),
            expected.as_vec3(),
            1e-5,
            &order.name(),
        );
    }
}

/// A skeleton with every FK kernel: fixed, hinge, quaternion ball, and general bones (an Euler
/// ball, a scaled and pre-rotated bone, a slider).
fn every_kernel() -> Skeleton {
    let ball = || Joint::Ball {
        chart: Chart::Quaternion,
        limits: ossa_model::joint::BallLimits::None,
    };
    let mut scaled = Bone::new("scaled", Some(3), Vec3::new(0.0, 0.4, 0.1), ball());
    scaled.scale = Vec3::new(1.5, 0.7, 1.0);
    scaled.pre_rotation = Quat::from_rotation_z(0.6);
    let bones = vec![
        Bone::new(
            "root",
            None,
            Vec3::ZERO,
            Joint::Free {
                chart: Chart::Quaternion,
            },
        ),
        Bone::new("ball", Some(0), Vec3::new(0.1, 0.5, 0.0), ball()),
        Bone::new(
            "hinge",
            Some(1),
            Vec3::new(0.0, 0.3, 0.2),
            Joint::Hinge {
                axis: [0.0, 0.6, 0.8],
                limit: None,
            },
        ),
        Bone::new("fixed", Some(2), Vec3::new(0.2, 0.0, 0.1), Joint::Fixed),
        scaled,
        Bone::new("after_scale", Some(4), Vec3::new(0.0, 0.3, 0.0), ball()),
        Bone::new(
            "euler",
            Some(5),
            Vec3::new(0.0, 0.2, 0.0),
            Joint::Ball {
                chart: Chart::Euler {
                    order: EulerOrder::ZXY,
                },
                limits: ossa_model::joint::BallLimits::None,
            },
        ),
        Bone::new("ball_2", Some(0), Vec3::new(-0.3, 0.0, 0.0), ball()),
    ];
    Skeleton::new(bones).unwrap()
}

#[test]
fn vectorized_fk_matches_the_portable_loop() {
    let mut rng = Rng::new(23);
    let mut skeletons: Vec<Skeleton> = rigs::BUILTIN_RIGS
        .iter()
        .map(|name| rigs::builtin(name).unwrap())
        .collect();
    skeletons.push(every_kernel());
    let fox = ossa_io::load_document(&ossa_test_support::shared_data("gltf/Fox.glb")).unwrap();
    skeletons.push(fox.skeleton);
    let roots = [
        Affine3A::IDENTITY,
        Affine3A::from_scale_rotation_translation(
            Vec3::new(-1.0, 2.0, 0.5),
            Quat::from_rotation_y(0.8),
            Vec3::new(3.0, 0.0, -1.0),
        ),
    ];
    let mut worst = 0.0f32;
    for s in &skeletons {
        for trial in 0..20 {
            let mut q = random_pose(s, &mut rng);
            // Quaternion coordinates off the unit sphere, zero, NaN and infinite: the chart's rule
            // (normalize, or the identity when degenerate) must hold in both loops.
            for (b, bone) in s.bones().iter().enumerate() {
                if let Joint::Ball {
                    chart: Chart::Quaternion,
                    ..
                } = bone.joint
                {
                    let d = s.layout().bone_dofs(b);
                    match (trial + b) % 4 {
                        0 => q[d].iter_mut().for_each(|v| *v *= 1.7),
                        1 if trial % 5 == 0 => q[d].iter_mut().for_each(|v| *v = 0.0),
                        2 if trial % 7 == 0 => q[d.start] = f64::NAN,
                        3 if trial % 3 == 0 => q[d.start + 1] = f64::INFINITY,
                        _ => {}
                    }
                }
            }
            for root in roots {
                let mut fast = vec![Affine3A::IDENTITY; s.len()];
                let mut reference = vec![Affine3A::IDENTITY; s.len()];
                fk::forward(s, &q, root, &mut fast);
                fk::forward_portable(s, &q, root, &mut reference);
                for (b, (f, r)) in fast.iter().zip(&reference).enumerate() {
                    let scale = 1.0 + r.translation.length();
                    let d = (f.translation - r.translation).length() / scale;
                    let m = (f.matrix3 - r.matrix3).abs().to_cols_array().into_iter();
                    let d = m.fold(d, f32::max);
                    worst = worst.max(d);
                    // Single precision both, rounded in another order: Fox's 26-bone chains in
                    // centimetres drift apart by a few 1e-6 relative.
                    assert!(
                        d < 1e-5,
                        "bone {} of {} bones, trial {trial}: {f:?} vs {r:?}",
                        s.bones()[b].name,
                        s.len()
                    );
                }
            }
        }
    }
    eprintln!("worst difference {worst:e}");
}
