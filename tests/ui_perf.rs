//! Frame time of the editor on the humanoid, headless: 300 frames of the real app (UI, FK,
//! drawing into egui shapes and their tessellation) while a coordinate changes every frame.
//! Prints the median and the 90th percentile; in optimized builds the median must be ≤ 4 ms.
//!
//! Run: `cargo test --release --test ui_perf -- --nocapture`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

mod ui_support;

use std::time::Instant;

use ossa::app::Command;
use ossa::model::edit::EditCommand;

#[test]
fn a_frame_of_the_editor_on_the_humanoid_takes_at_most_4_ms() {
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
    if optimized {
        assert!(median <= 4.0, "median frame {median:.3} ms > 4 ms");
    }
}
