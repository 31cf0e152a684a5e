//! egui glue: shows the offscreen target as an image that fills the available space.

use eframe::egui;
use eframe::egui_wgpu;
use eframe::wgpu;
use glam::Vec2;

use crate::app::camera::{Camera, ViewportRect};

use super::mesh::MeshGpu;
use super::renderer::{RenderFrame, ViewportRenderer};
use super::scene::SceneDraw;

/// Renders the scene at the size of the available space and paints it there.
///
/// Returns the click-and-drag response of the whole rectangle for the app's input handling
/// (see [`super::controls::camera_controls`]). The camera projections use [`viewport_rect`]
/// of `response.rect`, in points.
pub fn show(
    ui: &mut egui::Ui,
    render_state: &egui_wgpu::RenderState,
    renderer: &mut ViewportRenderer,
    camera: &Camera,
    scene: &SceneDraw,
    meshes: &[&MeshGpu],
) -> egui::Response {
    let (rect, response) =
        ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
    let pixels_per_point = ui.pixels_per_point();
    let size_px =
        [rect.width(), rect.height()].map(|side| (side * pixels_per_point).round().max(0.0) as u32);
    if size_px.contains(&0) || !ui.is_rect_visible(rect) {
        return response;
    }
    let frame = RenderFrame {
        size_px,
        pixels_per_point,
        camera,
        scene,
        meshes,
    };
    renderer.render(&render_state.device, &render_state.queue, &frame);
    if let Some(texture_id) = renderer.egui_texture_id(render_state) {
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(texture_id, rect, uv, egui::Color32::WHITE);
    }
    response
}

/// The camera's viewport for an egui rectangle (points).
pub fn viewport_rect(rect: egui::Rect) -> ViewportRect {
    ViewportRect {
        min: Vec2::new(rect.min.x, rect.min.y),
        size: Vec2::new(rect.width(), rect.height()),
    }
}

impl ViewportRenderer {
    /// The egui texture id showing the current target, registered on first use and re-pointed
    /// at the new view after a resize. `None` before the first frame.
    pub fn egui_texture_id(
        &mut self,
        render_state: &egui_wgpu::RenderState,
    ) -> Option<egui::TextureId> {
        let generation = self.target_generation();
        let view = self.color_view()?;
        let mut egui_renderer = render_state.renderer.write();
        let id = match self.egui_texture {
            Some((id, bound)) if bound == generation => id,
            Some((id, _)) => {
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    &render_state.device,
                    view,
                    wgpu::FilterMode::Nearest,
                    id,
                );
                id
            }
            None => egui_renderer.register_native_texture(
                &render_state.device,
                view,
                wgpu::FilterMode::Nearest,
            ),
        };
        self.egui_texture = Some((id, generation));
        Some(id)
    }
}
