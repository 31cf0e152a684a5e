//! The IK panel's layer rows: the targets that hold while the clip plays (pins and held limbs),
//! each with its weight slider (0 = pure animation, 1 = fully held) and a release button; "Hold
//! limb" for the selected limb; and Bake IK over a range of frames.

use eframe::egui::{self, RichText, Ui};

use super::ViewContext;
use crate::app::command::Command;
use crate::model::animation::last_frame;
use crate::model::edit::{EditCommand, LayerEdit};
use crate::model::ik::{HoldKind, limb_of};

/// Draws the rows (nothing when there is no target and no limb is selected).
pub fn layer_rows(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    let doc = view.document;
    let skeleton = &doc.skeleton;
    let limb = view
        .selection
        .filter(|&b| b < skeleton.len())
        .and_then(|b| limb_of(skeleton, b));
    if let Some(limb) = limb {
        let end = &skeleton.bones()[limb.end].name;
        if ui
            .button(Command::HoldSelectedLimb.label())
            .on_hover_text(format!(
                "Hold {end} where it is while the clip plays (two-bone IK with the pole)"
            ))
            .clicked()
        {
            out.push(Command::HoldSelectedLimb);
        }
    }
    let targets = &doc.ik_layer.targets;
    if targets.is_empty() {
        return;
    }
    ui.label(RichText::new("Held while the clip plays").strong());
    for (index, t) in targets.iter().enumerate() {
        let name = skeleton
            .bones()
            .get(t.bone)
            .map_or("?", |b| b.name.as_str());
        let kind = match t.kind {
            HoldKind::Pin => "pin",
            HoldKind::Limb => "limb",
        };
        ui.horizontal(|ui| {
            ui.label(format!("{name} ({kind})"));
            if ui.small_button(format!("Release {name}")).clicked() {
                out.push(Command::Edit(EditCommand::IkLayer(LayerEdit::Release {
                    index,
                })));
            }
        });
        weight_slider(ui, index, t.weight, name, out);
    }
    if ui.button("Clear IK targets").clicked() {
        out.push(Command::Edit(EditCommand::IkLayer(LayerEdit::Clear)));
    }
    bake_row(ui, view, out);
}

/// The weight slider of target `index` (one undo step per drag), as wide as the panel allows.
fn weight_slider(ui: &mut Ui, index: usize, weight: f64, name: &str, out: &mut Vec<Command>) {
    let mut weight = weight;
    ui.spacing_mut().slider_width = (ui.available_width() - 60.0).max(60.0);
    let slider = ui
        .horizontal(|ui| {
            let slider = ui.add(egui::Slider::new(&mut weight, 0.0..=1.0).show_value(false));
            ui.label(format!("{weight:.2}"));
            slider
        })
        .inner
        .on_hover_text("0 = the animation as it is, 1 = the target fully held");
    ui.ctx().accesskit_node_builder(slider.id, |node| {
        node.set_label(format!("{name} weight"));
    });
    if slider.drag_started() {
        out.push(Command::BeginGesture(format!("IK weight of {name}")));
    }
    if slider.changed() {
        out.push(Command::Edit(EditCommand::IkLayer(LayerEdit::SetWeight {
            index,
            weight,
        })));
    }
    if slider.drag_stopped() {
        out.push(Command::EndGesture);
    }
}

/// Bake IK with its range of frames (the whole clip by default; kept in the panel's memory).
fn bake_row(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    let Some(clip) = &view.document.clip else {
        return;
    };
    let end = last_frame(clip);
    let id = ui.make_persistent_id("ossa.bake_range");
    let (mut first, mut last) = ui
        .data(|d| d.get_temp::<(i64, i64)>(id))
        .unwrap_or((0, end));
    ui.horizontal(|ui| {
        let clicked = ui
            .button(
                Command::BakeIk {
                    first: None,
                    last: None,
                }
                .label(),
            )
            .on_hover_text(
                Command::BakeIk {
                    first: None,
                    last: None,
                }
                .tooltip(),
            )
            .clicked();
        let from = ui.label("frames");
        ui.add(egui::DragValue::new(&mut first).range(0..=end))
            .labelled_by(from.id);
        let to = ui.label("to");
        ui.add(egui::DragValue::new(&mut last).range(0..=end))
            .labelled_by(to.id);
        if ui.small_button("whole clip").clicked() {
            (first, last) = (0, end);
        }
        if clicked {
            out.push(Command::BakeIk {
                first: Some(first.min(last)),
                last: Some(last.max(first)),
            });
        }
    });
    ui.data_mut(|d| d.insert_temp(id, (first.min(end), last.min(end))));
}
