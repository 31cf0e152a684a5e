//! A snapshot of the default editor window (the humanoid), rendered headless with wgpu
//! (lavapipe in CI). Skips without a wgpu adapter unless `OSSA_REQUIRE_GPU=1`. Update the image
//! with `UPDATE_SNAPSHOTS=1 cargo test --test ui_snapshot`.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use super::ui_support;

use crate::app::render::testing::test_gpu;
use crate::app::{AppConfig, OssaApp};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::WgpuTestRenderer;

#[test]
fn default_window() {
    let Some(render_state) = test_gpu() else {
        return;
    };
    let mut h: Harness<'static, OssaApp> = Harness::builder()
        .with_size(ui_support::SIZE)
        .renderer(WgpuTestRenderer::from_render_state(render_state))
        .build_eframe(|cc| OssaApp::from_creation_context(cc, AppConfig::default()));
    h.run();
    // The measured frame time differs from run to run.
    if let Some(rect) = h.query_by_label_contains("ms/frame").map(|n| n.rect()) {
        h.mask(rect.expand(2.0));
    }
    // Lavapipe's rasterization of the 3D view differs by a few isolated pixels between CPUs
    // (seen: 2 of 1.6 M over the threshold on one host); a layout change flips thousands.
    let options = egui_kittest::SnapshotOptions::new().max_failed_pixels(64);
    h.snapshot_options("default_window", &options);
}
