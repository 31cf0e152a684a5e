//! The AVX2 + FMA and AVX-512 skinning loops give the portable loops' results: every influence
//! count, both methods, rigid, uniformly scaled and sheared palettes, serial and parallel.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{Affine3A, Quat, Vec3};
use ossa_model::fk;
use ossa_model::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use ossa_model::random::{Rng, random_pose};
use ossa_model::rigs;
use ossa_model::skeleton::Skeleton;
use ossa_model::skinning::{Kernels, PARALLEL_MIN_VERTICES, Skinner, SkinningMethod};

/// A random mesh around the skeleton with `k` influences per vertex (some normals zero), bound
/// by a skin of `joints` joints (joint `j` is bone `j mod bones`).
fn random_mesh(
    skeleton: &Skeleton,
    vertices: usize,
    k: usize,
    joints: usize,
    rng: &mut Rng,
) -> SkinnedMesh {
    let bones = skeleton.len();
    let mut f = |a: f64, b: f64| rng.range(a, b) as f32;
    let positions: Vec<Vec3> = (0..vertices)
        .map(|_| Vec3::new(f(-0.6, 0.6), f(0.0, 1.9), f(-0.4, 0.4)))
        .collect();
    let normals: Vec<Vec3> = (0..vertices)
        .map(|v| {
            if v % 97 == 0 {
                Vec3::ZERO
            } else {
                Vec3::new(f(-1.0, 1.0), f(-1.0, 1.0), f(-1.0, 1.0)).normalize_or(Vec3::Y)
            }
        })
        .collect();
    let lists: Vec<Vec<(u16, f32)>> = (0..vertices)
        .map(|_| {
            let first = (f(0.0, 1.0) * joints as f32) as usize % joints;
            (0..k)
                .map(|s| (((first + 5 * s) % joints) as u16, f(0.05, 1.0)))
                .collect()
        })
        .collect();
    let (influences, _) = Influences::from_lists(&lists, k);
    assert_eq!(influences.per_vertex(), k);
    let rest = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let skin = Skin {
        bones: (0..joints).map(|j| j % bones).collect(),
        bone_from_mesh: (0..joints).map(|j| rest[j % bones].inverse()).collect(),
    };
    let geometry = Geometry {
        positions,
        normals: Some(normals),
        indices: (0..(vertices / 3 * 3) as u32).collect(),
    };
    SkinnedMesh::skinned("random", 0, 0, geometry, skin, influences).expect("valid mesh")
}

fn skin(
    kernels: Kernels,
    mesh: &SkinnedMesh,
    world: &[Affine3A],
    method: SkinningMethod,
) -> Skinner {
    let mut s = Skinner::new();
    assert!(s.set_kernels(kernels), "{kernels:?} unavailable");
    assert_eq!(s.kernels(), kernels);
    s.update(mesh, world, method).expect("skins");
    s
}

fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

fn avx512_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        avx2_available()
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The vectorized kernels this CPU runs.
fn vectorized() -> Vec<Kernels> {
    let found: Vec<Kernels> = [Kernels::Avx2Fma, Kernels::Avx512]
        .into_iter()
        .filter(|k| k.available())
        .collect();
    if found.is_empty() {
        eprintln!("skipped: this CPU has no AVX2 + FMA");
    }
    found
}

#[test]
fn detection_picks_the_widest_kernels_the_cpu_has() {
    assert_eq!(Kernels::Avx2Fma.available(), avx2_available());
    assert_eq!(Kernels::Avx512.available(), avx512_available());
    let expected = if avx512_available() {
        Kernels::Avx512
    } else if avx2_available() {
        Kernels::Avx2Fma
    } else {
        Kernels::Portable
    };
    assert_eq!(Kernels::detect(), expected);
    assert_eq!(Skinner::new().kernels(), expected);
    assert!(Kernels::Portable.available());
    let mut s = Skinner::new();
    assert!(s.set_kernels(Kernels::Portable));
    for kernels in [Kernels::Avx2Fma, Kernels::Avx512] {
        let before = s.kernels();
        let taken = s.set_kernels(kernels);
        assert_eq!(taken, kernels.available());
        // A refused choice keeps the kernels in use.
        assert_eq!(s.kernels(), if taken { kernels } else { before });
    }
}

#[test]
fn vectorized_loops_match_the_portable_loops() {
    for kernels in vectorized() {
        match_portable(kernels);
    }
}

fn match_portable(kernels: Kernels) {
    let skeleton = rigs::humanoid();
    let mut rng = Rng::new(7);
    // Rigid, uniformly scaled (LBS conformal, DQS scale path) and sheared (cofactor path) roots.
    let roots = [
        Affine3A::from_rotation_translation(Quat::from_rotation_y(0.7), Vec3::new(0.3, 0.0, -1.0)),
        Affine3A::from_scale(Vec3::splat(1.7)),
        Affine3A::from_scale(Vec3::new(1.0, 2.0, 0.5)) * Affine3A::from_rotation_z(0.4),
    ];
    let mut worst = (0.0f32, 0.0f32);
    // One joint per bone, and more joints than the DQS loops keep aligned palettes for (64).
    let cases = [1, 2, 3, 4, 5, 6, 8]
        .map(|k| (k, skeleton.len()))
        .into_iter()
        .chain([(4, 100)]);
    for (k, joints) in cases {
        // 1,001 vertices: not a multiple of any unroll width.
        let mesh = random_mesh(&skeleton, 1001, k, joints, &mut rng);
        for root in roots {
            let q = random_pose(&skeleton, &mut rng, false);
            let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
            fk::forward(&skeleton, &q, root, &mut world);
            for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
                let a = skin(Kernels::Portable, &mesh, &world, method);
                let b = skin(kernels, &mesh, &world, method);
                for v in 0..mesh.vertex_count() {
                    let (pa, pb) = (a.positions[v], b.positions[v]);
                    let (na, nb) = (a.normals[v], b.normals[v]);
                    assert!(pb.is_finite() && nb.is_finite(), "k={k} {method:?} v={v}");
                    let dp = (pa - pb).length() / (1.0 + pa.length());
                    let dn = (na - nb).length();
                    worst = (worst.0.max(dp), worst.1.max(dn));
                    assert!(
                        dp < 2e-6 && dn < 2e-6,
                        "{kernels:?} k={k} joints={joints} {method:?} root {root:?} vertex {v}: {pa} {na} vs {pb} {nb}"
                    );
                }
            }
        }
    }
    eprintln!(
        "{kernels:?}: worst relative position difference {:e}, normal {:e}",
        worst.0, worst.1
    );
}

#[test]
fn vectorized_parallel_chunks_match_serial_bit_for_bit() {
    for kernels in vectorized() {
        parallel_matches_serial(kernels);
    }
}

fn parallel_matches_serial(kernels: Kernels) {
    let skeleton = rigs::humanoid();
    let mut rng = Rng::new(11);
    let mesh = random_mesh(
        &skeleton,
        PARALLEL_MIN_VERTICES * 2 + 123,
        4,
        skeleton.len(),
        &mut rng,
    );
    let q = random_pose(&skeleton, &mut rng, false);
    let world = fk::world_transforms(&skeleton, &q);
    for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            pool.install(|| skin(kernels, &mesh, &world, method))
        };
        let (one, two) = (run(1), run(2));
        assert!(
            one.positions == two.positions,
            "{kernels:?} {method:?} positions differ"
        );
        assert!(
            one.normals == two.normals,
            "{kernels:?} {method:?} normals differ"
        );
    }
}
