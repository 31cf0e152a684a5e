//! Issue 23 items 22 and 23: the generated body is bounded by its vertex count, not by bone
//! lengths or counts, and says when it stopped.

use std::time::Instant;

use glam::Vec3;
use ossa_model::body::{MAX_BODY_VERTICES, for_rig_noting, humanoid_body_noting};
use ossa_model::joint::Joint;
use ossa_model::rigs::{self, Rig};
use ossa_model::skeleton::{Bone, MAX_BONES, Skeleton};

/// The humanoid's vertex count, for reference.
fn humanoid_vertices() -> usize {
    let s = rigs::humanoid();
    humanoid_body_noting(&s, &mut Vec::new())
        .unwrap()
        .vertex_count()
}

/// The humanoid with `extra` more bones: a chain under the hip (`chain`) or all children of it.
fn with_extra_bones(extra: usize, chain: bool) -> Skeleton {
    let s = rigs::humanoid();
    let mut bones = s.bones().to_vec();
    let hip = s.bone_index("hip").unwrap();
    for i in 0..extra {
        let parent = if chain && i > 0 { bones.len() - 1 } else { hip };
        let mut b = Bone::new(
            &format!("extra_{i}"),
            Some(parent),
            Vec3::new(0.0, 0.1, 0.0),
            Joint::Hinge {
                axis: [1.0, 0.0, 0.0],
                limit: None,
            },
        );
        b.tail = Vec3::new(0.0, 0.1, 0.0);
        bones.push(b);
    }
    Skeleton::new(bones).unwrap()
}

#[test]
fn a_tail_of_1e9_makes_an_ordinary_capsule() {
    let s = rigs::humanoid();
    let mut bones = s.bones().to_vec();
    let shoulder = s.bone_index("shoulder_l").unwrap();
    let before = humanoid_vertices();
    bones[shoulder].tail = Vec3::new(1e9, 0.0, 0.0);
    let long = Skeleton::new(bones).unwrap();
    let started = Instant::now();
    let mut warnings = Vec::new();
    let body = humanoid_body_noting(&long, &mut warnings).unwrap();
    let seconds = started.elapsed().as_secs_f64();
    // Before: ceil(1e9 / 0.03) rings, a 4 GiB allocation and SIGABRT.
    assert!(
        body.vertex_count() <= before + 64 * 16,
        "{} vertices",
        body.vertex_count()
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(seconds < 5.0, "{seconds} s");
}

#[test]
fn a_100000_bone_body_stays_within_its_vertex_limit_and_says_so() {
    let base = rigs::humanoid().len();
    for chain in [true, false] {
        let s = with_extra_bones(MAX_BONES - base, chain);
        assert_eq!(s.len(), MAX_BONES);
        let started = Instant::now();
        let mut warnings = Vec::new();
        let meshes = for_rig_noting(Rig::Humanoid, &s, &mut warnings);
        let seconds = started.elapsed().as_secs_f64();
        let vertices: usize = meshes.iter().map(|m| m.vertex_count()).sum();
        assert!(vertices <= MAX_BODY_VERTICES, "{vertices} vertices");
        assert!(
            vertices > MAX_BODY_VERTICES / 2,
            "the budget is used: {vertices}"
        );
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].contains("have no capsule") && warnings[0].contains("250000 vertices"),
            "{}",
            warnings[0]
        );
        // Before: 79 s and 3.3 GB for `inspect` (1.8 M vertices per 10,000 bones).
        let budget = if cfg!(debug_assertions) { 60.0 } else { 3.0 };
        assert!(seconds < budget, "chain {chain}: {seconds} s");
        eprintln!("100,000 bones (chain {chain}): {vertices} vertices in {seconds:.2} s");
    }
}
