//! Motion-capture budgets on the CMU walk (`../shared/data/bvh/cmu_131_01.bvh`, 994 frames, 31
//! joints): plant detection + cleanup (from the clip to the cleaned clip, metrics included, one
//! core) ≤ 20 ms, and BVH parsing ≥ 50 MB/s.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use ossa_io::bvh;
use ossa_model::mocap::{self, CleanupSettings, MotionFrames, PlantSettings, find_feet};

fn walk() -> String {
    let path = ossa_test_support::shared_data("bvh/cmu_131_01.bvh");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn bench_mocap(c: &mut Criterion) {
    let text = walk();
    let doc = bvh::parse(&text, "cmu_131_01.bvh", "walk").unwrap();
    let clip = doc.clip.as_ref().unwrap();
    let feet = find_feet(&doc.skeleton);
    c.bench_function("detect + clean cmu_131_01 (clip to cleaned clip)", |b| {
        b.iter(|| {
            let motion = MotionFrames::from_clip(clip, &doc.pose).unwrap();
            let report = mocap::clean(
                &doc.skeleton,
                &motion,
                &feet,
                None,
                PlantSettings::default(),
                CleanupSettings::default(),
            )
            .unwrap();
            black_box(report.output.motion.to_clip(&doc.skeleton, clip, "cleaned"))
        })
    });
    let mut group = c.benchmark_group("bvh");
    group.throughput(Throughput::Bytes(text.len() as u64));
    group.bench_function("parse cmu_131_01", |b| {
        b.iter(|| black_box(bvh::parse(black_box(&text), "walk.bvh", "walk").unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench_mocap);
criterion_main!(benches);
