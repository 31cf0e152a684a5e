//! The curve editor's frame over the Fox's size of clip: 113 curves × 30 keys, every curve shown
//! (no selection), in a headless egui context 1600 × 340 px (a third of a 1000 px window): the
//! panel's layout, sampling and plot, then tessellation. Budget: ≤ 8 ms CPU per frame.
//! `tests/ui_perf.rs` checks the same budget in optimized test builds.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

#[path = "support/curves_doc.rs"]
mod curves_doc;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eframe::egui;
use ossa::app::panels::curve_editor::{CurveEditorState, show as show_curves};

fn bench_curves(c: &mut Criterion) {
    let doc = curves_doc::curves_document();
    let ctx = egui::Context::default();
    let mut state = CurveEditorState::default();
    let mut frame = 0u64;
    let mut input = move || {
        frame += 1;
        egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1600.0, 340.0),
            )),
            time: Some(frame as f64 / 60.0),
            // The pointer moves over the plot, so hover testing runs every frame.
            events: vec![egui::Event::PointerMoved(egui::pos2(
                700.0 + (frame % 40) as f32,
                200.0,
            ))],
            ..Default::default()
        }
    };
    // `revision` is the document's: the same revision reuses the samples (hovering, playing),
    // a new one resamples every curve (a key dragged).
    let run = |state: &mut CurveEditorState, input: egui::RawInput, revision: u64| {
        let out = ctx.run_ui(input, |ui| {
            let _ = show_curves(ui, state, &doc, None, revision);
        });
        ctx.tessellate(out.shapes, out.pixels_per_point)
    };
    for _ in 0..5 {
        run(&mut state, input(), 0);
    }
    assert_eq!(state.lines.len(), curves_doc::CURVES);
    c.bench_function("curve editor frame, 113 curves x 30 keys, hovering", |b| {
        b.iter(|| black_box(run(&mut state, input(), 0)))
    });
    let mut revision = 0;
    c.bench_function("curve editor frame, 113 curves x 30 keys, editing", |b| {
        b.iter(|| {
            revision += 1;
            black_box(run(&mut state, input(), revision))
        })
    });
}

criterion_group!(benches, bench_curves);
criterion_main!(benches);
