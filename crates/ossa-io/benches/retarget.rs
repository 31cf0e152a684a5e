//! Retargeting speed (issue 25: 1,000 frames of a 31-joint capture onto the humanoid in under
//! 50 ms, plants included): the CMU walk, stretched to 1,000 frames, onto `builtin:humanoid`,
//! map guessed, plants detected on the source and held on the target.
//! `cargo bench -p ossa-io --bench retarget`.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use ossa_model::mocap::MotionFrames;
use ossa_model::retarget::{RetargetJob, RetargetSettings, guess_map};

/// Frames retargeted.
const FRAMES: usize = 1000;

fn retarget(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/bvh/cmu_131_01.bvh"
    );
    let doc = ossa_io::load_document(path).unwrap();
    assert_eq!(doc.skeleton.len(), 31);
    let clip = doc.clip.as_ref().unwrap();
    let mut motion = MotionFrames::from_clip(clip, &doc.skeleton.rest_pose()).unwrap();
    // Played forward then back (no jump) until it has FRAMES frames.
    let n = motion.frames();
    let poses: Vec<f64> = (0..FRAMES)
        .flat_map(|f| {
            let k = f % (2 * n - 2);
            let k = if k < n { k } else { 2 * n - 2 - k };
            motion.pose(k).to_vec()
        })
        .collect();
    motion.poses = poses;
    assert_eq!(motion.frames(), FRAMES);
    let humanoid = ossa_model::rigs::humanoid();
    let mut group = c.benchmark_group("retarget");
    group.measurement_time(Duration::from_secs(8));
    group.sample_size(30);
    for (name, plants) in [
        ("cmu_1000_frames_onto_humanoid_with_plants", true),
        ("cmu_1000_frames_onto_humanoid_no_plants", false),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let map = guess_map(&doc.skeleton, &humanoid).unwrap();
                let out = RetargetJob {
                    source: &doc.skeleton,
                    motion: &motion,
                    target: &humanoid,
                    map: &map,
                    settings: RetargetSettings {
                        plants,
                        ..Default::default()
                    },
                }
                .run()
                .unwrap();
                black_box(out.motion.frames())
            });
        });
    }
    group.finish();
}

criterion_group!(benches, retarget);
criterion_main!(benches);
