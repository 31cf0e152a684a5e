//! One bone's group in the coordinates panel: a collapsible header (click to select), the chart
//! selector and gimbal-lock note for ball and free joints, and a row per coordinate.

use eframe::egui;

use eframe::egui::{Align, Color32, RichText, Ui};

use super::ViewContext;
use super::chart_select::chart_combo;
use super::dof_slider::{RowOutput, dof_row, dof_view};
use super::gimbal::{gimbal_note, gimbal_state};
use super::notifications::Level;
use crate::app::command::Command;
use crate::model::animation::shown_scale;
use crate::model::edit::EditCommand;
use crate::model::joint::{BallLimits, Chart, DofKind, Joint};

/// Which coordinates of the bone to show.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Rows<'f> {
    /// Every coordinate.
    All,
    /// Only those whose name contains this text (ASCII case ignored).
    Matching(&'f str),
}

/// Draws `bone`'s group; `scroll_here` scrolls the panel so the group is at the top and opens it.
pub fn bone_group(
    ui: &mut Ui,
    view: &ViewContext,
    bone: usize,
    rows: Rows,
    scroll_here: bool,
    out: &mut Vec<Command>,
) {
    let doc = view.document;
    let b = &doc.skeleton.bones()[bone];
    let selected = view.selection == Some(bone);
    let fill = if selected {
        ui.visuals().selection.bg_fill.gamma_multiply(0.22)
    } else {
        Color32::TRANSPARENT
    };
    egui::Frame::new()
        .fill(fill)
        .corner_radius(3.0)
        .inner_margin(egui::Margin::symmetric(2, 1))
        .show(ui, |ui| {
            let id = ui.make_persistent_id(("ossa.bone_group", &b.name));
            let mut state = egui::collapsing_header::CollapsingState::load_with_default_open(
                ui.ctx(),
                id,
                true,
            );
            if scroll_here {
                state.set_open(true);
            }
            let header = state.show_header(ui, |ui| {
                let title = RichText::new(&b.name).strong();
                let label = ui.selectable_label(selected, title);
                ui.ctx().accesskit_node_builder(label.id, |node| {
                    node.set_label(format!("{} coordinates", b.name))
                });
                if label.clicked() {
                    out.push(Command::SelectInPlace(Some(bone)));
                }
                ui.label(RichText::new(b.joint.kind_name()).weak())
                    .on_hover_text(joint_summary(&b.joint));
                if let Some(chart) = b.joint.chart()
                    && let Some(new_chart) = chart_combo(ui, &b.name, chart)
                {
                    out.push(Command::Edit(EditCommand::SetChart {
                        bone,
                        chart: new_chart,
                    }));
                }
                if doc.pins.contains(&bone) {
                    ui.label(
                        RichText::new("◆ pinned")
                            .monospace()
                            .small()
                            .color(Color32::from_rgb(240, 160, 60)),
                    );
                }
                ui.with_layout(egui::Layout::right_to_left(Align::Center), |ui| {
                    let reset = ui
                        .small_button(RichText::new("↺").monospace())
                        .on_hover_text(format!("Reset {} to rest", b.name));
                    ui.ctx().accesskit_node_builder(reset.id, |node| {
                        node.set_label(format!("reset {}", b.name))
                    });
                    if reset.clicked() {
                        out.push(Command::Edit(EditCommand::ResetBone { bone }));
                    }
                });
                label
            });
            let (_, header, _) = header.body(|ui| group_body(ui, view, bone, rows, out));
            if scroll_here {
                header.response.scroll_to_me(Some(Align::TOP));
            }
        });
}

fn group_body(ui: &mut Ui, view: &ViewContext, bone: usize, rows: Rows, out: &mut Vec<Command>) {
    group_notes(ui, view, bone);
    animated_scale_row(ui, view, bone);
    let doc = view.document;
    let layout = doc.skeleton.layout();
    for dof in layout.bone_dofs(bone) {
        let info = &layout.dofs()[dof];
        if let Rows::Matching(text) = rows
            && !super::contains_ignore_case(&info.name, text)
        {
            continue;
        }
        let suffix = info
            .name
            .rsplit_once('.')
            .map_or(info.name.as_str(), |(_, s)| s);
        let value = doc.pose[dof];
        let dof_view = dof_view(info, value, view.rig_size);
        let row = dof_row(
            ui,
            &info.name,
            super::timeline::key_state_label(doc, dof, suffix),
            value,
            &dof_view,
            true,
        );
        row_commands(view, bone, dof, row, out);
    }
}

/// The scale the shown imported animation drives on `bone` now, read-only (scale is not a
/// generalized coordinate: no slider, no key).
fn animated_scale_row(ui: &mut Ui, view: &ViewContext, bone: usize) {
    let Some(s) = shown_scale(view.document, bone) else {
        return;
    };
    let text = format!("scale {:.2}, {:.2}, {:.2}", s.x, s.y, s.z);
    let row = ui
        .label(RichText::new(&text).monospace())
        .on_hover_text("Animated scale (read-only): the imported animation drives it");
    let name = &view.document.skeleton.bones()[bone].name;
    // A read-only row named after the bone (a plain label's name would be its text).
    ui.ctx().accesskit_node_builder(row.id, |node| {
        node.set_role(egui::accesskit::Role::Row);
        node.set_label(format!("{name} scale"));
        node.set_value(text);
        node.set_read_only();
    });
}

/// The gimbal-lock note of an Euler chart and the cone limits of a ball joint.
fn group_notes(ui: &mut Ui, view: &ViewContext, bone: usize) {
    let doc = view.document;
    let b = &doc.skeleton.bones()[bone];
    let range = doc.skeleton.layout().bone_dofs(bone);
    if let Some(chart @ Chart::Euler { order }) = b.joint.chart() {
        let lead = if matches!(b.joint, Joint::Free { .. }) {
            3
        } else {
            0
        };
        let angles = &doc.pose[range.start + lead..range.start + lead + 3];
        let state = gimbal_state(order, [angles[0], angles[1], angles[2]]);
        gimbal_note(ui, order, &chart.coordinate_names(), state);
    }
    if let Joint::Ball {
        limits: BallLimits::Cone {
            max_swing, twist, ..
        },
        ..
    } = &b.joint
    {
        ui.label(
            RichText::new(format!(
                "Limits: swing cone ≤ {:.0}°, twist {:.0}° to {:.0}°",
                max_swing.to_degrees(),
                twist.min.to_degrees(),
                twist.max.to_degrees()
            ))
            .weak(),
        );
    }
}

/// What the user did to coordinate `dof`'s row, as commands.
fn row_commands(
    view: &ViewContext,
    bone: usize,
    dof: usize,
    row: RowOutput,
    out: &mut Vec<Command>,
) {
    let info = &view.document.skeleton.layout().dofs()[dof];
    if row.hovered {
        out.push(Command::HoverCoordinate(dof));
    }
    if (row.clicked || row.began_drag) && view.selection != Some(bone) {
        out.push(Command::SelectInPlace(Some(bone)));
    }
    if row.began_drag {
        out.push(Command::BeginGesture(format!("Drag {}", info.name)));
    }
    if row.reset {
        let command = if info.kind == DofKind::QuaternionComponent {
            EditCommand::ResetBone { bone }
        } else {
            EditCommand::SetCoordinate {
                dof,
                value: info.rest,
                clamp: false,
            }
        };
        out.push(Command::Edit(command));
    } else if let Some(value) = row.value {
        out.push(Command::Edit(EditCommand::SetCoordinate {
            dof,
            value,
            clamp: view.enforce_limits(),
        }));
    }
    if let Some(text) = row.refused {
        out.push(Command::Notify(
            Level::Warning,
            format!(
                "{}: \"{}\" is not a finite number; the value was not changed",
                info.name,
                text.trim()
            ),
        ));
    }
}

/// A short description of a joint: `hinge`, `ball · Euler XZY`, `free · Quaternion`.
pub fn joint_summary(joint: &Joint) -> String {
    match joint.chart() {
        Some(chart) => format!(
            "{} · {}",
            joint.kind_name(),
            crate::model::edit::chart_name(chart)
        ),
        None => joint.kind_name().to_string(),
    }
}
