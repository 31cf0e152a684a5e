//! The curve editor's frame over the Fox's size of clip: 113 curves × 30 keys, every curve shown
//! (no selection), in a headless egui context 1600 × 340 px (a third of a 1000 px window): the
//! panel's layout, sampling and plot, then tessellation, while hovering, after one track's key
//! moved, and after every curve changed, in the thread's CPU time. Budget: ≤ 8 ms CPU per frame.
//! `tests/ui_perf.rs` checks the same budget in optimized test builds.
#![allow(clippy::unwrap_used)] // bench code: unwrap is an assertion

use ossa_test_support as cpu_time;
#[path = "support/curves_doc.rs"]
mod curves_doc;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use curves_doc::Edit;
use eframe::egui;
use ossa_editor::app::panels::curve_editor::{CurveEditorState, show as show_curves};

fn bench_curves(c: &mut Criterion) {
    let mut doc = curves_doc::curves_document();
    let ctx = egui::Context::default();
    let mut state = CurveEditorState::default();
    let mut frame = 0u64;
    let mut revision = 0u64;
    // One frame: `edit` changes the document (then its revision grows), the pointer moves over
    // the plot (so hover testing runs), the panel runs and its shapes are tessellated.
    let mut run = |state: &mut CurveEditorState, edit: Edit| {
        frame += 1;
        if curves_doc::apply_edit(&mut doc, edit, frame) {
            revision += 1;
        }
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1600.0, 340.0),
            )),
            time: Some(frame as f64 / 60.0),
            events: vec![egui::Event::PointerMoved(egui::pos2(
                700.0 + (frame % 40) as f32,
                200.0,
            ))],
            ..Default::default()
        };
        let out = ctx.run_ui(input, |ui| {
            let _ = show_curves(ui, state, &doc, None, revision);
        });
        ctx.tessellate(out.shapes, out.pixels_per_point)
    };
    for _ in 0..5 {
        run(&mut state, Edit::None);
    }
    assert_eq!(state.lines.len(), curves_doc::CURVES);
    // Each case with the lines it resamples a frame.
    let cases = [
        ("hovering", Edit::None, 0),
        ("editing one track", Edit::OneTrack, 3),
        (
            "every curve changed",
            Edit::EveryTrack,
            curves_doc::CURVES - 5,
        ),
    ];
    for (name, edit, resampled) in cases {
        let title = format!("curve editor frame, 113 curves x 30 keys, {name}");
        // Timed by the thread's own CPU time (egui runs on this thread).
        c.bench_function(&title, |b| {
            b.iter_custom(|iterations| {
                let start = cpu_time::thread_cpu_ns();
                for _ in 0..iterations {
                    black_box(run(&mut state, edit));
                }
                Duration::from_nanos(cpu_time::thread_cpu_ns().saturating_sub(start))
            })
        });
        assert_eq!(state.lines_resampled, resampled, "{name}");
    }
}

criterion_group!(benches, bench_curves);
criterion_main!(benches);
