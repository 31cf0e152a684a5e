//! A rig of 10^4 joints with every coordinate keyed opens in the editor and draws a frame whose
//! mesh any GPU buffer holds: the curve editor plots at most `MAX_PLOTTED_LINES` lines and says
//! how many it left out (10^5 joints asked wgpu for a 1.1 GB index buffer and the editor died).
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;

use crate::app::AppConfig;
use eframe::egui::epaint::Primitive;
use egui_kittest::kittest::Queryable;

#[test]
fn a_rig_of_ten_thousand_keyed_joints_draws_a_frame_any_gpu_buffer_holds() {
    let n = 10_000;
    let path = ui_support::temp_dir("large-rig").join("fan.bvh");
    std::fs::write(&path, ossa_io::bvh::fan(n, None)).unwrap();
    let mut h = ui_support::harness(AppConfig {
        open: Some(path.display().to_string()),
        ..Default::default()
    });
    h.run_steps(3);
    let curves = &h.state().animation_panels().curves;
    let coordinates = 3 * n + 3;
    assert_eq!(curves.lines.len(), 256);
    assert_eq!(curves.coordinates_left_out, coordinates - 256);
    h.get_by_label_contains("Showing the first 256 curves");
    let out = h.output();
    let primitives = h.ctx.tessellate(out.shapes.clone(), out.pixels_per_point);
    let indices: usize = primitives
        .iter()
        .map(|p| match &p.primitive {
            Primitive::Mesh(m) => m.indices.len(),
            Primitive::Callback(_) => 0,
        })
        .sum();
    // wgpu's default limit is 256 MiB per buffer; the frame stays far below (it was 115 MB of
    // indices at this size, all of it curve lines).
    assert!(indices * 4 < 16 << 20, "{indices} indices");
}
