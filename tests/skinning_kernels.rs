//! The AVX2 + FMA skinning loops give the portable loops' results: every influence count, both
//! methods, rigid, uniformly scaled and sheared palettes, serial and parallel.

use glam::{Affine3A, Quat, Vec3};
use ossa::model::fk;
use ossa::model::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use ossa::model::random::{Rng, random_pose};
use ossa::model::rigs;
use ossa::model::skeleton::Skeleton;
use ossa::model::skinning::{Kernels, PARALLEL_MIN_VERTICES, Skinner, SkinningMethod};

/// A random mesh around the skeleton with `k` influences per vertex (some normals zero).
fn random_mesh(skeleton: &Skeleton, vertices: usize, k: usize, rng: &mut Rng) -> SkinnedMesh {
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
            let first = (f(0.0, 1.0) * bones as f32) as usize % bones;
            (0..k)
                .map(|s| (((first + 5 * s) % bones) as u16, f(0.05, 1.0)))
                .collect()
        })
        .collect();
    let (influences, _) = Influences::from_lists(&lists, k);
    assert_eq!(influences.per_vertex(), k);
    let rest = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let skin = Skin {
        bones: (0..bones).collect(),
        bone_from_mesh: rest.iter().map(Affine3A::inverse).collect(),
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

#[test]
fn detection_picks_avx2_where_the_cpu_has_it() {
    assert_eq!(Kernels::Avx2Fma.available(), avx2_available());
    let expected = if avx2_available() {
        Kernels::Avx2Fma
    } else {
        Kernels::Portable
    };
    assert_eq!(Kernels::detect(), expected);
    assert_eq!(Skinner::new().kernels(), expected);
    assert!(Kernels::Portable.available());
    let mut s = Skinner::new();
    assert_eq!(s.set_kernels(Kernels::Avx2Fma), avx2_available());
}

#[test]
fn avx2_loops_match_the_portable_loops() {
    if !avx2_available() {
        eprintln!("skipped: this CPU has no AVX2 + FMA");
        return;
    }
    let skeleton = rigs::humanoid();
    let mut rng = Rng::new(7);
    // Rigid, uniformly scaled (LBS conformal, DQS scale path) and sheared (cofactor path) roots.
    let roots = [
        Affine3A::from_rotation_translation(Quat::from_rotation_y(0.7), Vec3::new(0.3, 0.0, -1.0)),
        Affine3A::from_scale(Vec3::splat(1.7)),
        Affine3A::from_scale(Vec3::new(1.0, 2.0, 0.5)) * Affine3A::from_rotation_z(0.4),
    ];
    let mut worst = (0.0f32, 0.0f32);
    for k in [1, 2, 3, 4, 5, 6, 8] {
        // 1,001 vertices: not a multiple of any unroll width.
        let mesh = random_mesh(&skeleton, 1001, k, &mut rng);
        for root in roots {
            let q = random_pose(&skeleton, &mut rng, false);
            let mut world = vec![Affine3A::IDENTITY; skeleton.len()];
            fk::forward(&skeleton, &q, root, &mut world);
            for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
                let a = skin(Kernels::Portable, &mesh, &world, method);
                let b = skin(Kernels::Avx2Fma, &mesh, &world, method);
                for v in 0..mesh.vertex_count() {
                    let (pa, pb) = (a.positions[v], b.positions[v]);
                    let (na, nb) = (a.normals[v], b.normals[v]);
                    assert!(pb.is_finite() && nb.is_finite(), "k={k} {method:?} v={v}");
                    let dp = (pa - pb).length() / (1.0 + pa.length());
                    let dn = (na - nb).length();
                    worst = (worst.0.max(dp), worst.1.max(dn));
                    assert!(
                        dp < 2e-6 && dn < 2e-6,
                        "k={k} {method:?} root {root:?} vertex {v}: {pa} {na} vs {pb} {nb}"
                    );
                }
            }
        }
    }
    eprintln!(
        "worst relative position difference {:e}, normal {:e}",
        worst.0, worst.1
    );
}

#[test]
fn avx2_parallel_chunks_match_serial_bit_for_bit() {
    if !avx2_available() {
        eprintln!("skipped: this CPU has no AVX2 + FMA");
        return;
    }
    let skeleton = rigs::humanoid();
    let mut rng = Rng::new(11);
    let mesh = random_mesh(&skeleton, PARALLEL_MIN_VERTICES * 2 + 123, 4, &mut rng);
    let q = random_pose(&skeleton, &mut rng, false);
    let world = fk::world_transforms(&skeleton, &q);
    for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            pool.install(|| skin(Kernels::Avx2Fma, &mesh, &world, method))
        };
        let (one, two) = (run(1), run(2));
        assert!(
            one.positions == two.positions,
            "{method:?} positions differ"
        );
        assert!(one.normals == two.normals, "{method:?} normals differ");
    }
}
