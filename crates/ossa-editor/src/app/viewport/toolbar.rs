//! The viewport's header row: the View menu (bones in front, names, grid, mesh display, skinning method,
//! LBS/DQS comparison, weight colors, onion skin) and the mesh counts.

use eframe::egui::{self, RichText, Ui};

use super::ViewOptions;
use super::mesh_view::{MeshMode, WeightView, mesh_counts};
use crate::model::animation::OnionSpacing;
use crate::model::document::Document;
use crate::model::skinning::SkinningMethod;

/// Draws the header row above the viewport.
pub fn toolbar(ui: &mut Ui, options: &mut ViewOptions, doc: &Document) {
    let frame = egui::Frame::new()
        .fill(ui.visuals().panel_fill)
        .inner_margin(egui::Margin::symmetric(0, 3));
    frame.show(ui, |ui| {
        ui.set_width(ui.available_width());
        toolbar_row(ui, options, doc);
    });
}

/// The row's widgets.
fn toolbar_row(ui: &mut Ui, options: &mut ViewOptions, doc: &Document) {
    ui.horizontal(|ui| {
        ui.add_space(6.0);
        ui.menu_button("View", |ui| view_menu(ui, options, !doc.meshes.is_empty()));
        ui.toggle_value(&mut options.in_front, "In front")
            .on_hover_text("Draw the bones in front of the meshes (off: the body hides them)");
        ui.toggle_value(&mut options.trail, "Trail").on_hover_text(
            "Motion trail: the path of the selected bone over the clip, a tick per frame \
             (larger at keys)",
        );
        if !doc.meshes.is_empty() {
            ui.separator();
            ui.selectable_value(&mut options.skinning, SkinningMethod::Lbs, "LBS")
                .on_hover_text("Linear blend skinning");
            ui.selectable_value(&mut options.skinning, SkinningMethod::Dqs, "DQS")
                .on_hover_text("Dual-quaternion skinning");
            ui.toggle_value(&mut options.compare, "LBS | DQS")
                .on_hover_text("Side by side: LBS here, DQS to its right as seen in the view");
            let (vertices, triangles) = mesh_counts(&doc.meshes);
            ui.separator();
            ui.label(RichText::new(format!("{vertices} vertices · {triangles} triangles")).weak());
        }
    });
}

/// The View menu's contents.
fn view_menu(ui: &mut Ui, options: &mut ViewOptions, has_meshes: bool) {
    ui.checkbox(&mut options.in_front, "Bones in front of meshes");
    ui.checkbox(&mut options.trail, "Motion trail of the selected bone");
    ui.checkbox(&mut options.names_on_hover, "Bone names on hover");
    ui.checkbox(&mut options.grid, "Ground grid");
    ui.checkbox(&mut options.camera.orthographic, "Orthographic");
    ui.add_enabled_ui(has_meshes, |ui| {
        ui.separator();
        ui.label(RichText::new("Mesh").strong());
        for (mode, label) in [
            (MeshMode::Solid, "Solid"),
            (MeshMode::Wireframe, "Wireframe"),
            (MeshMode::SolidAndWireframe, "Solid + wireframe"),
            (MeshMode::Hidden, "Hidden"),
        ] {
            ui.radio_value(&mut options.mesh_mode, mode, label);
        }
        ui.label(RichText::new("Skinning").strong());
        ui.radio_value(
            &mut options.skinning,
            SkinningMethod::Lbs,
            "Linear blend (LBS)",
        );
        ui.radio_value(
            &mut options.skinning,
            SkinningMethod::Dqs,
            "Dual quaternion (DQS)",
        );
        ui.checkbox(&mut options.compare, "Compare LBS | DQS side by side");
        ui.label(RichText::new("Colors").strong());
        for (view, label) in [
            (WeightView::Off, "Surface"),
            (WeightView::SelectedBone, "Weights of the selected bone"),
            (WeightView::Influences, "Influences per vertex"),
        ] {
            ui.radio_value(&mut options.weights, view, label);
        }
    });
    ui.separator();
    ui.checkbox(&mut options.onion, "Onion skin");
    ui.add_enabled_ui(options.onion, |ui| {
        ui.add(egui::Slider::new(&mut options.onion_count, 1..=5).text("ghosts per side"));
        ui.radio_value(&mut options.onion_spacing, OnionSpacing::Keys, "At keys")
            .on_hover_text("Ghosts at the neighbouring key times");
        ui.radio_value(
            &mut options.onion_spacing,
            OnionSpacing::Frames,
            "Every frame",
        )
        .on_hover_text("Ghosts at ± 1…N frames");
    });
}
