//! 10^5 joints loaded, posed (FK) and saved in every format (issue 15: each under a second in
//! a release build): BVH, GLB and the project file, on a fan of 10^5 ball joints with a
//! one-frame BVH clip (every coordinate keyed), and a glTF scene of 10^5 root nodes.
//! `cargo bench -p ossa-io --bench scaling`.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use glam::Affine3A;
use ossa_io::{bvh, gltf, project};
use ossa_model::document::Document;
use ossa_model::fk;

/// Joints in every case.
const JOINTS: usize = 100_000;

/// A glTF scene listing `n` named root nodes.
fn roots_gltf(n: usize) -> String {
    let nodes: Vec<String> = (0..n).map(|i| format!("{{\"name\":\"n{i}\"}}")).collect();
    let list: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    format!(
        "{{\"asset\":{{\"version\":\"2.0\"}},\"scenes\":[{{\"nodes\":[{}]}}],\"nodes\":[{}]}}",
        list.join(","),
        nodes.join(",")
    )
}

/// World transforms of `doc` at its pose.
fn world(doc: &Document, out: &mut [Affine3A]) {
    fk::forward(&doc.skeleton, &doc.pose, Affine3A::IDENTITY, out);
}

fn scaling(c: &mut Criterion) {
    let text = bvh::fan(JOINTS, None);
    let doc = bvh::parse(&text, "fan.bvh", "fan").unwrap();
    let glb = gltf::export_animations(
        &doc,
        &gltf::Animations::all_of(&doc),
        gltf::ExportOptions::default(),
    )
    .unwrap();
    let project_text = project::to_string(&doc);
    let roots = roots_gltf(JOINTS);
    let mut g = c.benchmark_group("10^5 joints");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(4));
    g.bench_function("bvh load", |b| {
        b.iter(|| bvh::parse(black_box(&text), "fan.bvh", "fan").unwrap())
    });
    g.bench_function("bvh save", |b| {
        b.iter(|| bvh::to_bvh(black_box(&doc)).unwrap())
    });
    g.bench_function("glb load", |b| {
        b.iter(|| gltf::import(black_box(&glb), None, "fan.glb", "fan").unwrap())
    });
    g.bench_function("glb save", |b| {
        b.iter(|| {
            let all = gltf::Animations::all_of(&doc);
            gltf::export_animations(black_box(&doc), &all, gltf::ExportOptions::default()).unwrap()
        })
    });
    g.bench_function("project load", |b| {
        b.iter(|| project::parse(black_box(&project_text), "fan.ossa").unwrap())
    });
    g.bench_function("project save", |b| {
        b.iter(|| project::to_string(black_box(&doc)))
    });
    g.bench_function("gltf 10^5 roots load", |b| {
        b.iter(|| gltf::import(black_box(roots.as_bytes()), None, "roots.gltf", "roots").unwrap())
    });
    let mut out = vec![Affine3A::IDENTITY; doc.skeleton.len()];
    g.bench_function("fk", |b| b.iter(|| world(black_box(&doc), &mut out)));
    g.finish();
    eprintln!(
        "sizes: bvh {} B, glb {} B, project {} B, roots {} B",
        text.len(),
        glb.len(),
        project_text.len(),
        roots.len()
    );
}

criterion_group!(benches, scaling);
criterion_main!(benches);
