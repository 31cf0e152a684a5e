//! The curve editor's toolbar: interpolation, handle type, delete and flip for the selected
//! keys; frame all, normalize, snap and how quaternion tracks are shown.

use eframe::egui::{self, Ui};

use super::layout::QuaternionView;
use super::{CurveEditorState, selected_refs};
use crate::model::animation::{AnimationEdit, Channel, Clip, HandleType, Interpolation, KeyRef};
use crate::model::edit::EditCommand;
use crate::model::rotation::EulerOrder;

/// Interpolation, handle types, delete, flip, framing and view switches.
pub fn toolbar(ui: &mut Ui, state: &mut CurveEditorState, clip: &Clip, out: &mut Vec<EditCommand>) {
    let refs = selected_refs(state, clip);
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("{} selected", refs.len()));
        ui.add_enabled_ui(!refs.is_empty(), |ui| {
            key_tools(ui, state, &refs, out);
        });
        ui.separator();
        view_tools(ui, state);
    });
}

/// What the selected keys `refs` can be set to: interpolation, handle type, delete, flip.
fn key_tools(
    ui: &mut Ui,
    state: &mut CurveEditorState,
    refs: &[KeyRef],
    out: &mut Vec<EditCommand>,
) {
    for i in Interpolation::ALL {
        if ui
            .button(i.name())
            .on_hover_text("Interpolation after the selected keys")
            .clicked()
        {
            out.push(EditCommand::Animation(AnimationEdit::SetInterpolation {
                keys: refs.to_vec(),
                interpolation: i,
            }));
        }
    }
    let combo = egui::ComboBox::from_id_salt("ossa.curves.handles")
        .selected_text("Handles")
        .show_ui(ui, |ui| {
            for h in HandleType::ALL {
                if ui.selectable_label(false, h.name()).clicked() {
                    out.push(EditCommand::Animation(AnimationEdit::SetHandleType {
                        keys: refs.to_vec(),
                        handle_type: h,
                    }));
                }
            }
        });
    ui.ctx()
        .accesskit_node_builder(combo.response.id, |node| node.set_label("handle type"));
    if ui.button("Delete keys").clicked() {
        out.push(EditCommand::Animation(AnimationEdit::DeleteKeys {
            keys: refs.to_vec(),
        }));
        state.selected.clear();
    }
    let rotation: Vec<KeyRef> = refs
        .iter()
        .copied()
        .filter(|k| matches!(k.channel, Channel::Rotation(_)))
        .collect();
    if !rotation.is_empty()
        && ui
            .button("Flip")
            .on_hover_text(
                "Negate the rotation key: the path to its neighbours turns the other way",
            )
            .clicked()
    {
        for key in rotation {
            out.push(EditCommand::Animation(AnimationEdit::FlipRotationKey {
                key,
            }));
        }
    }
}

/// Frame all, normalize, snap and the quaternion view.
fn view_tools(ui: &mut Ui, state: &mut CurveEditorState) {
    if ui
        .button("Frame all")
        .on_hover_text("Fit every curve (Home over the plot)")
        .clicked()
    {
        state.frame_all = true;
    }
    if ui.toggle_value(&mut state.normalize, "Normalize").changed() {
        state.frame_all = true;
    }
    ui.checkbox(&mut state.snap_to_frames, "Snap");
    let r = ui
        .toggle_value(&mut state.show_legend, "Legend")
        .on_hover_text("Show the curves' names beside the plot");
    ui.ctx()
        .accesskit_node_builder(r.id, |node| node.set_label("legend"));
    let text = match state.quaternion_view {
        QuaternionView::Euler(o) => format!("Quaternions as Euler {o}"),
        QuaternionView::Components => "Quaternions as w x y z".into(),
    };
    let combo = egui::ComboBox::from_id_salt("ossa.curves.quat_view")
        .selected_text(text)
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut state.quaternion_view,
                QuaternionView::Components,
                "components w x y z",
            );
            for o in EulerOrder::ALL.iter().filter(|o| o.is_intrinsic()) {
                ui.selectable_value(
                    &mut state.quaternion_view,
                    QuaternionView::Euler(*o),
                    format!("Euler {o}"),
                );
            }
        });
    ui.ctx()
        .accesskit_node_builder(combo.response.id, |node| node.set_label("quaternion view"));
}
