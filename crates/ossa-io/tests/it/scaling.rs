//! Loaders, writers and FK are near-linear in the number of joints (issue 15, hostile input 5):
//! BVH with 10^5 leaves and 10^4 joints of one name, glTF export of 10^5 bones, a scene with
//! 10^5 root nodes, and 10^5 joints loaded, posed and saved in every format. In release builds
//! each must take under a second; debug builds (CI) run a quarter of the size and assert that 8
//! times the joints take far less than 64 times as long (a quadratic loop shows as ~64).
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use std::time::{Duration, Instant};

use glam::Vec3;
use ossa_io as io;
use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::skeleton::{Bone, Skeleton};
use serde_json::json;

/// The fastest of `runs` runs of `f`.
fn fastest(runs: usize, mut f: impl FnMut()) -> Duration {
    (0..runs)
        .map(|_| {
            let started = Instant::now();
            f();
            started.elapsed()
        })
        .min()
        .unwrap()
}

/// Checks that `run(make(n))` is near-linear in `n` (see the module docs); `n` is the release
/// size.
fn near_linear<T>(what: &str, n: usize, make: impl Fn(usize) -> T, run: impl Fn(&T)) {
    if cfg!(debug_assertions) {
        let (big, small) = (n / 4, n / 32);
        let (a, b) = (make(big), make(small));
        let t_big = fastest(3, || run(&a));
        let t_small = fastest(5, || run(&b)).max(Duration::from_millis(2));
        let ratio = t_big.as_secs_f64() / t_small.as_secs_f64();
        eprintln!("{what}: {big}: {t_big:?}, {small}: {t_small:?}, ratio {ratio:.1}");
        // Linear is 8, quadratic 64; the margin absorbs a busy machine (CI shares its cores).
        assert!(ratio < 32.0, "{what}: 8x the size took {ratio:.1}x as long");
    } else {
        let input = make(n);
        let t = fastest(1, || run(&input));
        eprintln!("{what}: {n}: {t:?}");
        assert!(t < Duration::from_secs(1), "{what}: {n} took {t:?}");
    }
}

/// A skeleton of one root and `n - 1` hinged children in a fan (10^5 bones, depth 2).
fn fan(n: usize) -> Document {
    let hinge = Joint::Hinge {
        axis: [0.0, 0.0, 1.0],
        limit: None,
    };
    let mut bones = vec![Bone::new("root", None, Vec3::ZERO, Joint::Fixed)];
    bones.extend(
        (1..n).map(|i| {
            Bone::new(&format!("b{i}"), Some(0), Vec3::Y, hinge.clone()).with_tail(Vec3::Y)
        }),
    );
    Document::new("fan", Skeleton::new(bones).unwrap())
}

/// A fan of `n - 1` quaternion ball joints (as glTF rigs import) with a clip keying every
/// rotation track once.
fn quaternion_fan_with_clip(n: usize) -> Document {
    use ossa_model::animation::Clip;
    use ossa_model::joint::Chart;
    let ball = Joint::Ball {
        chart: Chart::Quaternion,
        limits: Default::default(),
    };
    let mut bones = vec![Bone::new("root", None, Vec3::ZERO, Joint::Fixed)];
    bones.extend((1..n).map(|i| Bone::new(&format!("q{i}"), Some(0), Vec3::Y, ball.clone())));
    let mut doc = Document::new("qfan", Skeleton::new(bones).unwrap());
    let mut clip = Clip::new("turn", &doc.skeleton);
    for t in 0..clip.tracks().len() {
        let turn = glam::DQuat::from_rotation_z(1e-5 * t as f64);
        clip.track_mut(t).unwrap().insert(0.0, turn);
    }
    doc.clip = Some(clip);
    doc
}

#[test]
fn bvh_import_of_many_leaves_and_of_one_name_is_near_linear() {
    near_linear(
        "BVH import, leaves",
        100_000,
        |n| io::bvh::fan(n, None),
        |t| {
            assert!(io::bvh::parse(t, "flat.bvh", "flat").is_ok());
        },
    );
    near_linear(
        "BVH import, one name",
        100_000,
        |n| io::bvh::fan(n, Some("same")),
        |t| {
            let doc = io::bvh::parse(t, "same.bvh", "same").unwrap();
            assert_eq!(doc.skeleton.bones()[2].name, "same_2");
        },
    );
}

#[test]
fn writers_of_many_bones_are_near_linear() {
    near_linear("glTF export", 100_000, fan, |doc| {
        let bytes = io::gltf::export(doc, None, Default::default()).unwrap();
        // Plain glTF plus ossa's joint description in each node's extras: a bounded size per
        // bone (no indentation or anything else that grows with the count).
        let per_bone = bytes.len() / doc.skeleton.len();
        assert!(per_bone < 1000, "{per_bone} bytes per bone");
    });
    near_linear("BVH export", 100_000, fan, |doc| {
        assert!(io::bvh::to_bvh(doc).is_ok());
    });
    near_linear("project save", 100_000, fan, |doc| {
        assert!(!io::project::to_string(doc).is_empty());
    });
}

#[test]
fn loaders_of_many_bones_are_near_linear() {
    let gltf = |n: usize| io::gltf::export(&fan(n), None, Default::default()).unwrap();
    near_linear("glTF import", 100_000, gltf, |bytes| {
        assert!(io::gltf::import(bytes, None, "fan.glb", "fan").is_ok());
    });
    let project = |n: usize| io::project::to_string(&fan(n));
    near_linear("project load", 100_000, project, |text| {
        assert!(io::project::parse(text, "fan.ossa").is_ok());
    });
    // Rotation tracks were found by a scan over the tracks, once per track.
    let tracks = |n: usize| io::project::to_string(&quaternion_fan_with_clip(n));
    near_linear("project load, rotation tracks", 100_000, tracks, |text| {
        let doc = io::project::parse(text, "qfan.ossa").unwrap();
        let clip = doc.clip.unwrap();
        assert!(clip.tracks().iter().all(|t| t.track.len() == 1));
    });
    // A scene listing 10^5 root nodes (its duplicate check was a scan per root).
    let roots = |n: usize| {
        let nodes: Vec<_> = (0..n).map(|i| json!({"name": format!("n{i}")})).collect();
        json!({"asset": {"version": "2.0"}, "scenes": [{"nodes": (0..n).collect::<Vec<_>>()}], "nodes": nodes})
            .to_string()
    };
    near_linear("glTF scene roots", 100_000, roots, |text| {
        assert!(io::gltf::import(text.as_bytes(), None, "roots.gltf", "roots").is_ok());
    });
}

#[test]
fn fk_of_many_bones_is_near_linear() {
    near_linear("FK", 100_000, fan, |doc| {
        let mut world = vec![glam::Affine3A::IDENTITY; doc.skeleton.len()];
        ossa_model::fk::forward(
            &doc.skeleton,
            &doc.pose,
            glam::Affine3A::IDENTITY,
            &mut world,
        );
        assert!(world.iter().all(|m| m.is_finite()));
    });
}
