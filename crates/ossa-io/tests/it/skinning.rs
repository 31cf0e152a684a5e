//! Skinning (LBS and DQS) against known truths: the rest pose gives back the bind positions, a
//! rigid (or uniformly scaled) motion of the whole skeleton moves every vertex rigidly, LBS and
//! DQS agree for single-influence vertices, hand-computed blends, the candy-wrapper collapse of
//! LBS on the twist rig measured as cross-section area and enclosed volume, the parallel path
//! equals the serial one, and no allocation per frame.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, Quat, Vec3};
use ossa_io::load_document;
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::joint::Joint;
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use ossa_model::random::Rng;
use ossa_model::skeleton::{Bone, Skeleton};
use ossa_model::skinning::{PARALLEL_MIN_VERTICES, Skinner, SkinningMethod};

fn builtin(name: &str) -> Document {
    load_document(&format!("builtin:{name}")).expect("built-in rig")
}

/// A random pose within limits.
fn random_pose(s: &Skeleton, rng: &mut Rng) -> Vec<f64> {
    ossa_model::random::random_pose(s, rng, false)
}

fn skin_with(
    mesh: &SkinnedMesh,
    skeleton: &Skeleton,
    q: &[f64],
    world_from_root: Affine3A,
    method: SkinningMethod,
) -> Skinner {
    let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
    fk::forward(skeleton, q, world_from_root, &mut world);
    let mut s = Skinner::new();
    s.update(mesh, &world, method).expect("skins");
    s
}

const METHODS: [SkinningMethod; 2] = [SkinningMethod::Lbs, SkinningMethod::Dqs];

#[test]
fn rest_pose_reproduces_bind_positions() {
    for name in ["humanoid", "twist"] {
        let doc = builtin(name);
        let mesh = &doc.meshes[0];
        for method in METHODS {
            let s = skin_with(mesh, &doc.skeleton, &doc.pose, Affine3A::IDENTITY, method);
            for (v, (a, b)) in s.positions.iter().zip(mesh.positions()).enumerate() {
                assert!(
                    (*a - *b).length() < 1e-5,
                    "{name} {method:?} vertex {v}: {a} vs {b}"
                );
            }
            for (a, b) in s.normals.iter().zip(mesh.normals()) {
                assert!((*a - *b).length() < 1e-4);
            }
        }
    }
}

#[test]
fn moving_the_whole_skeleton_moves_every_vertex_rigidly() {
    let doc = builtin("humanoid");
    let mesh = &doc.meshes[0];
    let mut rng = Rng::new(0x9E37_79B9_7F4A_7C15);
    for round in 0..5 {
        let q = random_pose(&doc.skeleton, &mut rng);
        let rotation = Quat::from_euler(
            glam::EulerRot::XYZ,
            rng.range(-3.0, 3.0) as f32,
            rng.range(-3.0, 3.0) as f32,
            rng.range(-3.0, 3.0) as f32,
        );
        let translation = Vec3::new(
            rng.range(-2.0, 2.0) as f32,
            rng.range(-2.0, 2.0) as f32,
            rng.range(-2.0, 2.0) as f32,
        );
        // A rigid motion, and (round 4) a uniform scale too: both methods commute with it.
        let scale = if round == 4 { 2.5 } else { 1.0 };
        let motion =
            Affine3A::from_scale_rotation_translation(Vec3::splat(scale), rotation, translation);
        for method in METHODS {
            let here = skin_with(mesh, &doc.skeleton, &q, Affine3A::IDENTITY, method);
            let moved = skin_with(mesh, &doc.skeleton, &q, motion, method);
            for v in 0..mesh.vertex_count() {
                let expected = motion.transform_point3(here.positions[v]);
                assert!(
                    (moved.positions[v] - expected).length() < 1e-4 * scale,
                    "{method:?} vertex {v}: {} vs {expected}",
                    moved.positions[v]
                );
                let n = rotation * here.normals[v];
                assert!(
                    (moved.normals[v] - n).length() < 1e-3,
                    "{method:?} normal {v}"
                );
            }
        }
    }
}

#[test]
fn lbs_and_dqs_agree_for_single_influence_vertices() {
    let doc = builtin("humanoid");
    let mesh = &doc.meshes[0];
    let mut rng = Rng::new(7);
    let q = random_pose(&doc.skeleton, &mut rng);
    let lbs = skin_with(
        mesh,
        &doc.skeleton,
        &q,
        Affine3A::IDENTITY,
        SkinningMethod::Lbs,
    );
    let dqs = skin_with(
        mesh,
        &doc.skeleton,
        &q,
        Affine3A::IDENTITY,
        SkinningMethod::Dqs,
    );
    let k = mesh.influences().per_vertex();
    let mut single = 0;
    for v in 0..mesh.vertex_count() {
        if mesh.influences().weights()[v * k] == 1.0 {
            single += 1;
            assert!(
                (lbs.positions[v] - dqs.positions[v]).length() < 1e-5,
                "vertex {v}"
            );
            assert!(
                (lbs.normals[v] - dqs.normals[v]).length() < 1e-4,
                "normal {v}"
            );
        }
    }
    assert!(single > 1000, "only {single} single-influence vertices");
}

/// Two unit bones along X, the second a hinge about Z at (1, 0, 0).
fn two_bones() -> Skeleton {
    let z = Joint::Hinge {
        axis: [0.0, 0.0, 1.0],
        limit: None,
    };
    Skeleton::new(vec![
        Bone::new("a", None, Vec3::ZERO, Joint::Fixed),
        Bone::new("b", Some(0), Vec3::X, z),
    ])
    .expect("valid")
}

fn bound(
    skeleton: &Skeleton,
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    lists: &[Vec<(u16, f32)>],
) -> SkinnedMesh {
    let world = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let skin = Skin {
        bones: (0..skeleton.len()).collect(),
        bone_from_mesh: world.iter().map(Affine3A::inverse).collect(),
    };
    let (influences, _) = Influences::from_lists(lists, 4);
    let indices = vec![0; 3];
    SkinnedMesh::skinned(
        "hand",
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
    .expect("valid")
}

#[test]
fn hand_computed_blends() {
    let s = two_bones();
    // Vertex 0 at (1, 1, 0), half on each bone; vertex 1 at (2, 0, 0) on bone b only.
    let mesh = bound(
        &s,
        vec![Vec3::new(1.0, 1.0, 0.0), Vec3::new(2.0, 0.0, 0.0)],
        vec![Vec3::Y, Vec3::X],
        &[vec![(0, 0.5), (1, 0.5)], vec![(1, 1.0)]],
    );
    let q = [std::f64::consts::FRAC_PI_2];
    let lbs = skin_with(&mesh, &s, &q, Affine3A::IDENTITY, SkinningMethod::Lbs);
    let dqs = skin_with(&mesh, &s, &q, Affine3A::IDENTITY, SkinningMethod::Dqs);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-6;
    // Bone b turns (1, 1) by 90° about (1, 0) to (0, 0); LBS averages (1, 1) and (0, 0).
    assert!(
        close(lbs.positions[0], Vec3::new(0.5, 0.5, 0.0)),
        "{}",
        lbs.positions[0]
    );
    // DQS turns it by 45° about (1, 0).
    assert!(
        close(dqs.positions[0], Vec3::new(1.0 - h, h, 0.0)),
        "{}",
        dqs.positions[0]
    );
    // The blended LBS matrix is a 45° turn scaled by cos 45°: its cofactor turns normals by 45°.
    for n in [lbs.normals[0], dqs.normals[0]] {
        assert!(close(n, Vec3::new(-h, h, 0.0)), "{n}");
    }
    for p in [lbs.positions[1], dqs.positions[1]] {
        assert!(close(p, Vec3::new(1.0, 1.0, 0.0)), "{p}");
    }
}

#[test]
fn scaled_bones_skin_exactly_for_single_influences_with_both_methods() {
    let mut s = two_bones();
    let mut bones = s.bones().to_vec();
    bones[1].scale = Vec3::new(2.0, 0.5, 1.0);
    s = Skeleton::new(bones).expect("valid");
    // Bound at rest (with the scale), then bone b turns: vertex 1 follows b alone.
    let mesh = bound(
        &s,
        vec![Vec3::new(0.5, 0.2, 0.0), Vec3::new(2.0, 0.5, 0.0)],
        vec![Vec3::Y, Vec3::Y],
        &[vec![(0, 0.5), (1, 0.5)], vec![(1, 1.0)]],
    );
    let q = [0.8];
    let world = fk::world_transforms(&s, &q);
    let palette = world[1] * mesh.skin().bone_from_mesh[1];
    let expected = palette.transform_point3(mesh.positions()[1]);
    // Normals map by the inverse transpose under non-uniform scale.
    let inverse_transpose = glam::Mat3::from(palette.matrix3).inverse().transpose();
    let expected_normal = (inverse_transpose * mesh.normals()[1]).normalize();
    for method in METHODS {
        let out = skin_with(&mesh, &s, &q, Affine3A::IDENTITY, method);
        let normal = out.normals[1];
        assert!(
            (normal - expected_normal).length() < 1e-5,
            "{method:?}: {normal} vs {expected_normal}"
        );
        assert!(
            (out.positions[1] - expected).length() < 1e-5,
            "{method:?}: {} vs {expected}",
            out.positions[1]
        );
        assert!(out.positions[0].is_finite() && out.normals[0].is_finite());
    }
}

/// Area of the ring of tube vertices at `x` (bind pose), projected on the plane ⟂ X, ordered by
/// their bind angle about X.
fn ring_area(mesh: &SkinnedMesh, posed: &[Vec3], x: f32) -> f32 {
    let mut ring: Vec<(f32, Vec3)> = mesh
        .positions()
        .iter()
        .zip(posed)
        .filter(|(p, _)| (p.x - x).abs() < 1e-4 && p.y.hypot(p.z) > 1e-3)
        .map(|(p, q)| (p.z.atan2(p.y), *q))
        .collect();
    ring.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = ring.len();
    assert!(n >= 8, "ring at x = {x} has {n} vertices");
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (ring[i].1, ring[(i + 1) % n].1);
            a.y * b.z - b.y * a.z
        })
        .sum::<f32>()
        .abs()
}

/// Enclosed volume of a closed triangle mesh (divergence theorem).
fn volume(indices: &[u32], p: &[Vec3]) -> f32 {
    indices
        .chunks_exact(3)
        .map(|t| p[t[0] as usize].dot(p[t[1] as usize].cross(p[t[2] as usize])))
        .sum::<f32>()
        / 6.0
}

#[test]
fn dqs_keeps_the_twisted_tube_where_lbs_collapses_it() {
    let doc = builtin("twist");
    let mesh = &doc.meshes[0];
    let twist = doc
        .skeleton
        .layout()
        .index("twist.angle")
        .expect("twist dof");
    let rest_area = ring_area(mesh, mesh.positions(), 1.0);
    let rest_volume = volume(mesh.indices(), mesh.positions());
    assert!(rest_volume > 0.0, "outward-facing triangles");
    let expected_area = std::f32::consts::PI * ossa_model::body::TWIST_RADIUS.powi(2);
    assert!(
        (rest_area / expected_area - 1.0).abs() < 0.03,
        "a 16-gon is close to the circle"
    );
    for degrees in [90.0f64, 180.0] {
        let mut q = doc.pose.clone();
        q[twist] = degrees.to_radians();
        let lbs = skin_with(
            mesh,
            &doc.skeleton,
            &q,
            Affine3A::IDENTITY,
            SkinningMethod::Lbs,
        );
        let dqs = skin_with(
            mesh,
            &doc.skeleton,
            &q,
            Affine3A::IDENTITY,
            SkinningMethod::Dqs,
        );
        let (lbs_area, dqs_area) = (
            ring_area(mesh, &lbs.positions, 1.0) / rest_area,
            ring_area(mesh, &dqs.positions, 1.0) / rest_area,
        );
        let (lbs_volume, dqs_volume) = (
            volume(mesh.indices(), &lbs.positions) / rest_volume,
            volume(mesh.indices(), &dqs.positions) / rest_volume,
        );
        eprintln!(
            "twist {degrees}°: joint cross-section LBS {lbs_area:.4}, DQS {dqs_area:.4}; volume LBS {lbs_volume:.4}, DQS {dqs_volume:.4} (× rest)"
        );
        // At the joint both bones weigh ½: LBS averages p and R(θ)p, scaling the ring by
        // cos(θ/2) (area cos²(θ/2)); DQS turns it by θ/2 and keeps it.
        let lbs_expected = (degrees.to_radians() / 2.0).cos().powi(2) as f32;
        assert!(
            (lbs_area - lbs_expected).abs() < 1e-3,
            "LBS area {lbs_area} vs {lbs_expected}"
        );
        assert!((dqs_area - 1.0).abs() < 1e-3, "DQS area {dqs_area}");
        assert!((dqs_volume - 1.0).abs() < 0.02, "DQS volume {dqs_volume}");
        assert!(
            lbs_volume < dqs_volume - 0.05,
            "LBS loses volume: {lbs_volume}"
        );
    }
}

#[test]
fn built_in_bodies_are_deterministic_with_normalized_local_weights() {
    let doc = builtin("humanoid");
    let mesh = &doc.meshes[0];
    assert!(
        (2000..10_000).contains(&mesh.vertex_count()),
        "{} vertices",
        mesh.vertex_count()
    );
    let again = ossa_model::body::humanoid_body(&doc.skeleton).expect("body");
    assert_eq!(&again, mesh);
    let k = mesh.influences().per_vertex();
    assert!(k <= 4);
    for v in 0..mesh.vertex_count() {
        let sum: f32 = mesh.influences().of_vertex(v).map(|(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-5, "vertex {v} weights sum {sum}");
    }
    // Left-leg bones move left-side vertices only; neighbours blend, distant bones do not.
    let thigh = doc.skeleton.bone_index("thigh_l").expect("bone");
    let hand = doc.skeleton.bone_index("hand_r").expect("bone");
    let mut weights = vec![0.0; mesh.vertex_count()];
    mesh.bone_weights(thigh, &mut weights);
    // (The pelvis's lowest vertices, near the mid-plane, hang between both thighs.)
    let wrong_side = weights
        .iter()
        .zip(mesh.positions())
        .filter(|(w, p)| **w > 0.0 && p.x < -0.05)
        .count();
    assert_eq!(wrong_side, 0, "thigh_l moves vertices on the right side");
    assert!(
        weights.iter().filter(|w| **w > 0.0 && **w < 1.0).count() > 50,
        "smooth falloff at the hip and knee"
    );
    assert!(
        (0..mesh.vertex_count())
            .all(|v| mesh.weight_of_bone(v, thigh) * mesh.weight_of_bone(v, hand) == 0.0)
    );
}

#[test]
fn parallel_and_serial_paths_agree_bit_for_bit() {
    let doc = builtin("humanoid");
    let body = &doc.meshes[0];
    // Five copies of the body: above the parallel threshold.
    let copies = PARALLEL_MIN_VERTICES / body.vertex_count() + 1;
    let n = body.vertex_count();
    let positions: Vec<Vec3> = (0..copies)
        .flat_map(|_| body.positions().iter().copied())
        .collect();
    let normals: Vec<Vec3> = (0..copies)
        .flat_map(|_| body.normals().iter().copied())
        .collect();
    let indices: Vec<u32> = (0..copies)
        .flat_map(|c| body.indices().iter().map(move |i| i + (c * n) as u32))
        .collect();
    let lists: Vec<Vec<(u16, f32)>> = (0..copies)
        .flat_map(|_| (0..n).map(|v| body.influences().of_vertex(v).collect::<Vec<_>>()))
        .collect();
    let (influences, _) = Influences::from_lists(&lists, 4);
    let big = SkinnedMesh::skinned(
        "big",
        0,
        0,
        Geometry {
            positions,
            normals: Some(normals),
            indices,
        },
        body.skin().clone(),
        influences,
    )
    .expect("valid");
    assert!(big.vertex_count() >= PARALLEL_MIN_VERTICES);
    let q = random_pose(&doc.skeleton, &mut Rng::new(99));
    let world = fk::world_transforms(&doc.skeleton, &q);
    for method in METHODS {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let mut s = Skinner::new();
            pool.install(|| s.update(&big, &world, method))
                .expect("skins");
            s
        };
        let (one, two) = (run(1), run(2));
        let first_difference = (0..big.vertex_count())
            .find(|&v| one.positions[v] != two.positions[v] || one.normals[v] != two.normals[v]);
        assert_eq!(
            first_difference, None,
            "{method:?}: serial and parallel differ"
        );
        let small = skin_with(body, &doc.skeleton, &q, Affine3A::IDENTITY, method);
        // (Re-packing renormalized weights and normals, so equal to rounding only.)
        let last = &two.positions[n * (copies - 1)..];
        assert!(
            last.iter()
                .zip(&small.positions)
                .all(|(a, b)| (*a - *b).length() < 1e-5),
            "{method:?}: the last copy differs from the body alone"
        );
    }
}

#[test]
fn no_allocation_per_frame() {
    let doc = builtin("humanoid");
    let mesh = &doc.meshes[0];
    let mut world = vec![Affine3A::IDENTITY; doc.skeleton.len()];
    let mut q = doc.pose.clone();
    let mut skinner = Skinner::new();
    for method in METHODS {
        skinner.update(mesh, &world, method).expect("skins");
    }
    assert!(ossa_test_support::alloc::is_counting());
    let (allocations, ()) = ossa_test_support::alloc::allocations(|| {
        for frame in 0..10 {
            q[3] = 0.01 * frame as f64;
            fk::forward(&doc.skeleton, &q, Affine3A::IDENTITY, &mut world);
            for method in METHODS {
                skinner.update(mesh, &world, method).expect("skins");
            }
        }
    });
    assert_eq!(allocations, 0, "FK + skinning allocated during frames");
}

#[test]
fn missing_bones_are_an_error_not_a_panic() {
    let doc = builtin("humanoid");
    let mut s = Skinner::new();
    let err = s
        .update(
            &doc.meshes[0],
            &[Affine3A::IDENTITY; 3],
            SkinningMethod::Lbs,
        )
        .expect_err("too few bones");
    assert!(err.to_string().contains("only 3 bone transforms"), "{err}");
}
