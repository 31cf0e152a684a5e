//! Frame time of the editor on the humanoid, headless: 300 frames of the real app (UI, FK,
//! drawing into egui shapes and their tessellation) while a coordinate changes every frame.
//! Prints the median and the 90th percentile. The curve editor over 113 curves × 30 keys (the
//! Fox's size). What holds in every build (bounded history, what is resampled) is asserted
//! always; the budgets (≤ 4 ms per editor frame, ≤ 8 ms per curve-editor frame, tessellation
//! included) are release-only tests, and `cargo bench -p ossa-editor --bench curves` measures
//! the curve editor's.
//!
//! Run: `cargo test --release -p ossa-editor ui_perf -- --nocapture`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

#[path = "../../benches/support/curves_doc.rs"]
mod curves_doc;
use super::ui_support;

use std::time::Instant;

use crate::app::command::Command;
use crate::app::panels::curve_editor::{CurveEditorState, show as show_curves};
use eframe::egui;
use egui_kittest::Harness;
use ossa_model::edit::EditCommand;

/// Median editor frame, ms, over 300 frames of the humanoid while two coordinates change every
/// frame (after 30 warm-up frames); asserts the undo history stays bounded meanwhile.
fn editor_frame_median_ms() -> f64 {
    let mut h = ui_support::humanoid();
    let knee = ui_support::dof(h.state(), "knee_l.angle");
    let shoulder = ui_support::dof(h.state(), "shoulder_r.z");
    let frames = 300;
    let mut times_ms = Vec::with_capacity(frames);
    for i in 0..frames + 30 {
        let t = i as f64 / 60.0;
        h.state_mut()
            .queue(Command::Edit(EditCommand::SetCoordinate {
                dof: knee,
                value: 0.8 + 0.6 * t.sin(),
                clamp: true,
            }));
        h.state_mut()
            .queue(Command::Edit(EditCommand::SetCoordinate {
                dof: shoulder,
                value: 0.5 * (2.0 * t).cos(),
                clamp: true,
            }));
        let started = Instant::now();
        h.step();
        let shapes = h.output().shapes.clone();
        let primitives = h.ctx.tessellate(shapes, 1.0);
        let elapsed = started.elapsed().as_secs_f64() * 1e3;
        assert!(!primitives.is_empty());
        if i >= 30 {
            times_ms.push(elapsed); // the first frames warm up fonts and caches
        }
    }
    times_ms.sort_by(f64::total_cmp);
    let median = times_ms[frames / 2];
    let p90 = times_ms[frames * 9 / 10];
    let optimized = !cfg!(debug_assertions);
    println!(
        "editor frame (humanoid, {frames} frames, {}): median {median:.3} ms, p90 {p90:.3} ms",
        if optimized { "optimized" } else { "debug" }
    );
    assert_eq!(
        h.state().editor().undo_len(),
        256,
        "history stays bounded while editing every frame"
    );
    median
}

#[test]
fn editing_every_frame_keeps_the_history_bounded() {
    editor_frame_median_ms();
}

#[cfg(not(debug_assertions))]
#[test]
fn a_frame_of_the_editor_on_the_humanoid_takes_at_most_4_ms() {
    let median = editor_frame_median_ms();
    assert!(median <= 4.0, "median frame {median:.3} ms > 4 ms");
}

/// Median and maximum of frame times, milliseconds.
fn median_max(times: &[std::time::Duration]) -> (f64, f64) {
    let mut ms: Vec<f64> = times.iter().map(|d| d.as_secs_f64() * 1e3).collect();
    ms.sort_by(f64::total_cmp);
    (ms[ms.len() / 2], ms[ms.len() - 1])
}

/// Frame times (median, max) and the panel's own median, ms, of the curve editor over the
/// 113-curve document for 120 frames with the pointer moving over the plot; before frame `i` the
/// document gets `edit` (and then a new revision).
fn curve_editor_frames(edit: curves_doc::Edit) -> CurveFrames {
    type PanelState = (
        CurveEditorState,
        Vec<std::time::Duration>,
        u64,
        u64,
        Vec<usize>,
    );
    let mut doc = curves_doc::curves_document();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1600.0, 340.0))
        .build_ui_state(
            move |ui, (editor, panel, frame, revision, resampled): &mut PanelState| {
                if curves_doc::apply_edit(&mut doc, edit, *frame) {
                    *revision += 1;
                }
                let started = Instant::now();
                let _ = show_curves(ui, editor, &doc, None, *revision);
                panel.push(started.elapsed());
                resampled.push(editor.lines_resampled);
                *frame += 1;
                ui.ctx().request_repaint();
            },
            (CurveEditorState::default(), Vec::new(), 0, 0, Vec::new()),
        );
    h.run_steps(10);
    h.state_mut().1.clear();
    h.state_mut().4.clear();
    assert_eq!(h.state().0.lines.len(), curves_doc::CURVES);
    let frames = 120;
    let mut times = Vec::with_capacity(frames);
    for i in 0..frames {
        // The pointer moves over the plot (hover tests every key).
        h.hover_at(egui::pos2(700.0 + (i % 40) as f32, 200.0));
        let started = Instant::now();
        h.step();
        let shapes = h.output().shapes.clone();
        let primitives = h.ctx.tessellate(shapes, 1.0);
        times.push(started.elapsed());
        assert!(!primitives.is_empty());
    }
    let (median, max) = median_max(&times);
    let (panel, _) = median_max(&h.state().1);
    CurveFrames {
        median,
        max,
        panel,
        most_resampled: h.state().4.iter().copied().max().unwrap_or(0),
        state: h.state().0.clone(),
    }
}

/// What [`curve_editor_frames`] measured.
struct CurveFrames {
    /// Median frame time, ms.
    median: f64,
    /// Longest frame, ms.
    max: f64,
    /// The panel's own median, ms.
    panel: f64,
    /// The most lines resampled in one frame.
    most_resampled: usize,
    /// The editor's state after the last frame.
    state: CurveEditorState,
}

/// The curve editor over 113 curves × 30 keys, hovering, editing one track and with every curve
/// changed: prints the frame times, asserts what is resampled, returns the hover and editing
/// medians (ms).
fn curve_editor_medians() -> (f64, f64) {
    let optimized = !cfg!(debug_assertions);
    // Hovering and playing: the document does not change, the samples are reused.
    let hover = curve_editor_frames(curves_doc::Edit::None);
    // Editing (a key dragged and released): one track's three lines change every frame.
    let edit = curve_editor_frames(curves_doc::Edit::OneTrack);
    // The worst case, reported only: every curve changes every frame.
    let all = curve_editor_frames(curves_doc::Edit::EveryTrack);
    let (median, edit_median) = (hover.median, edit.median);
    println!(
        "curve editor, {} curves x {} keys ({}): hover frame median {median:.2} ms, max {:.2} ms (panel alone {:.2} ms); editing one track: frame median {edit_median:.2} ms, max {:.2} ms (panel alone {:.2} ms); every curve changed: frame median {:.2} ms (panel alone {:.2} ms); {} samples, {} key markers",
        curves_doc::CURVES,
        curves_doc::KEYS,
        if optimized { "optimized" } else { "debug" },
        hover.max,
        hover.panel,
        edit.max,
        edit.panel,
        all.median,
        all.panel,
        hover.state.samples_drawn,
        hover.state.drawn_keys.len()
    );
    assert_eq!(hover.most_resampled, 0, "hovering resamples nothing");
    assert_eq!(
        edit.most_resampled, 3,
        "an edited track resamples its three lines"
    );
    assert_eq!(
        all.most_resampled,
        curves_doc::CURVES - 5,
        "every rotation line"
    );
    (median, edit_median)
}

#[test]
fn the_curve_editor_resamples_only_the_curves_that_changed() {
    curve_editor_medians();
}

#[cfg(not(debug_assertions))]
#[test]
fn the_curve_editor_over_113_curves_of_30_keys_takes_at_most_8_ms_a_frame() {
    let (median, edit_median) = curve_editor_medians();
    assert!(median <= 8.0, "median frame {median:.2} ms > 8 ms");
    assert!(
        edit_median <= 8.0,
        "median editing frame {edit_median:.2} ms > 8 ms"
    );
}
