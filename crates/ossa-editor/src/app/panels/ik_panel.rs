//! The IK panel: solver, tolerance, iterations, damping, chain length and root lock for viewport
//! drags, a pin button for the selected bone, and the live read-out of the solve.

use eframe::egui::{self, RichText, Ui};
use glam::Affine3A;

use super::{Panel, ViewContext};
use crate::app::command::Command;
use crate::app::viewport::ik_drag::{ChainLength, IkOptions, IkReadout};
use crate::model::edit::{EditCommand, LayerEdit};
use crate::model::fk;
use crate::model::ik::limb::{default_pole, swivel_to_pole};
use crate::model::ik::{Solver, limb_of};

/// The IK panel over the viewport's IK state (made by
/// [`ViewportState::ik_panel`](crate::app::viewport::ViewportState::ik_panel)).
pub struct IkPanel<'a> {
    /// The IK settings of viewport drags (persisted with the viewport's options).
    pub options: &'a mut IkOptions,
    /// What the last solve did.
    pub readout: Option<&'a IkReadout>,
    /// The bone being dragged by IK, if any.
    pub dragging: Option<usize>,
    /// The joints the dragged bone's whole chain has.
    pub chain_total: usize,
}

impl Panel for IkPanel<'_> {
    fn ui(&mut self, ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
        ik_panel(ui, self, view, out);
    }
}

/// Draws the panel; a click on the pin button pushes [`Command::TogglePin`].
fn ik_panel(ui: &mut Ui, panel: &mut IkPanel, view: &ViewContext, out: &mut Vec<Command>) {
    let options = &mut *panel.options;
    egui::CollapsingHeader::new(RichText::new("IK").strong())
        .id_salt("ossa.ik_panel")
        .default_open(true)
        .show(ui, |ui| {
            settings_grid(ui, options);
            ui.horizontal(|ui| {
                let selected = view.selection.filter(|&b| b < view.document.skeleton.len());
                let pinned = selected.is_some_and(|b| view.document.pins.contains(&b));
                let text = if pinned {
                    "Unpin selected"
                } else {
                    "Pin selected"
                };
                if ui
                    .add_enabled(selected.is_some(), egui::Button::new(text))
                    .on_hover_text("IK holds pinned bones in place (P)")
                    .clicked()
                    && selected.is_some()
                {
                    out.push(Command::TogglePin);
                }
                ui.label(RichText::new(format!("{} pinned", view.document.pins.len())).weak());
            });
            pole_row(ui, view, out);
            super::ik_layer_rows::layer_rows(ui, view, out);
            if ui.button("Reset IK settings").clicked() {
                *options = IkOptions::default();
            }
            readout_rows(ui, panel.readout, panel.dragging, panel.chain_total, view);
        });
}

/// Solver, tolerance, iterations, damping, chain length and root lock.
fn settings_grid(ui: &mut Ui, options: &mut IkOptions) {
    egui::Grid::new("ossa.ik_grid")
        .num_columns(2)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            ui.label("Solver");
            let mut solver = options.solver();
            let combo = egui::ComboBox::from_id_salt("ossa.ik_solver")
                .selected_text(solver_label(solver))
                .show_ui(ui, |ui| {
                    for s in Solver::ALL {
                        ui.selectable_value(&mut solver, s, solver_label(s));
                    }
                })
                .response;
            ui.ctx()
                .accesskit_node_builder(combo.id, |node| node.set_label("IK solver"));
            if solver != options.solver() {
                options.solver = solver.name().to_string();
            }
            ui.end_row();

            let tolerance_label = ui.label("Tolerance");
            ui.horizontal(|ui| {
                let mut auto = options.tolerance.is_none();
                if ui
                    .checkbox(&mut auto, "auto")
                    .on_hover_text("1e-4 × the chain length")
                    .changed()
                {
                    options.tolerance = if auto { None } else { Some(1e-4) };
                }
                if let Some(t) = &mut options.tolerance {
                    let mut mm = *t * 1e3;
                    let r = ui
                        .add(
                            egui::DragValue::new(&mut mm)
                                .range(0.001..=100.0)
                                .speed(0.01)
                                .suffix(" mm"),
                        )
                        .labelled_by(tolerance_label.id);
                    if r.changed() {
                        *t = mm * 1e-3;
                    }
                }
            });
            ui.end_row();

            let label = ui.label("Max iterations");
            ui.add(egui::DragValue::new(&mut options.max_iterations).range(1..=1000))
                .labelled_by(label.id);
            ui.end_row();

            let label = ui.label("Damping");
            ui.add(
                egui::DragValue::new(&mut options.damping)
                    .range(0.0..=1.0)
                    .speed(0.001)
                    .max_decimals(4),
            )
            .labelled_by(label.id)
            .on_hover_text("Smallest DLS damping, as a fraction of the chain length");
            ui.end_row();

            let label = ui.label("Chain length");
            chain_row(ui, &mut options.chain, label.id);
            ui.end_row();

            ui.label("");
            ui.checkbox(&mut options.lock_root, "Lock root")
                .on_hover_text("Keep the root's position and orientation out of the solve");
            ui.end_row();
        });
}

/// The chain length: the limb (default), a joint count, or the whole chain up to the root.
fn chain_row(ui: &mut Ui, chain: &mut ChainLength, label: egui::Id) {
    ui.horizontal(|ui| {
        ui.selectable_value(chain, ChainLength::Limb, "Limb")
            .on_hover_text("Up to the first bone whose parent branches (clavicle, thigh, neck)");
        if ui
            .selectable_label(*chain == ChainLength::Whole, "Whole chain")
            .on_hover_text("Every joint up to the root")
            .clicked()
        {
            *chain = ChainLength::Whole;
        }
        let mut n = match *chain {
            ChainLength::Joints(n) => n,
            _ => 0,
        };
        let r = ui
            .add(egui::DragValue::new(&mut n).range(0..=64))
            .labelled_by(label)
            .on_hover_text(
                "A fixed count of joints, 0 = the limb (the mouse wheel changes the chain while dragging)",
            );
        if r.changed() {
            *chain = if n == 0 {
                ChainLength::Limb
            } else {
                ChainLength::Joints(n)
            };
        }
    });
}

/// The selected limb's pole: placed or not, a button that removes it, and the FK/IK snaps:
/// "Pole to FK" puts the pole where the elbow points now (the pose does not change, and the next
/// IK drag starts without a jump); "FK to pole" swings the limb so that the elbow faces the pole,
/// the hand staying (an undoable edit).
fn pole_row(ui: &mut Ui, view: &ViewContext, out: &mut Vec<Command>) {
    let skeleton = &view.document.skeleton;
    let Some(limb) = view
        .selection
        .filter(|&b| b < skeleton.len() && view.world_from_bone.len() == skeleton.len())
        .and_then(|b| limb_of(skeleton, b))
    else {
        return;
    };
    let name = &skeleton.bones()[limb.middle].name;
    let placed = view.document.ik_layer.pole(limb.end);
    let set = |pole| {
        Command::Edit(EditCommand::IkLayer(LayerEdit::SetPole {
            bone: limb.end,
            pole,
        }))
    };
    ui.horizontal(|ui| {
        if placed.is_some() {
            ui.label(format!("Pole: {name} turns towards it"));
            if ui
                .button("Clear pole")
                .on_hover_text("IK keeps the current bend plane")
                .clicked()
            {
                out.push(set(None));
            }
        } else {
            ui.label(RichText::new(format!("Drag the diamond to set {name}'s pole")).weak());
        }
    });
    ui.horizontal(|ui| {
        if ui
            .button("Pole to FK")
            .on_hover_text(format!(
                "Put the pole where {name} points now (the pose does not change)"
            ))
            .clicked()
            && let Some(at) = default_pole(skeleton, view.world_from_bone, limb)
        {
            out.push(set(Some(at)));
        }
        let swing = ui
            .add_enabled(placed.is_some(), egui::Button::new("FK to pole"))
            .on_hover_text(format!(
                "Swing the limb so that {name} faces the pole; the hand stays"
            ));
        if swing.clicked()
            && let Some(at) = placed
        {
            let mut pose = view.document.pose.clone();
            let mut world = fk::world_transforms(skeleton, &pose);
            let moved = swivel_to_pole(
                skeleton,
                Affine3A::IDENTITY,
                &mut pose,
                &mut world,
                limb,
                at,
                true,
            );
            if moved && pose != view.document.pose {
                out.push(Command::Edit(EditCommand::SetPose {
                    pose,
                    label: format!("FK to pole ({name})"),
                }));
            }
        }
    });
}

/// The read-out of the last solve.
fn readout_rows(
    ui: &mut Ui,
    readout: Option<&IkReadout>,
    dragging: Option<usize>,
    chain_total: usize,
    view: &ViewContext,
) {
    let Some(r) = readout else {
        ui.add(
            egui::Label::new(RichText::new("Drag a bone in the viewport to solve IK").weak())
                .wrap(),
        );
        return;
    };
    let name = view
        .document
        .skeleton
        .bones()
        .get(r.bone)
        .map_or("?", |b| b.name.as_str());
    let heading = if dragging.is_some() {
        "Dragging"
    } else {
        "Last drag"
    };
    egui::Grid::new("ossa.ik_readout")
        .num_columns(2)
        .spacing([8.0, 2.0])
        .show(ui, |ui| {
            ui.label(heading);
            ui.add(egui::Label::new(name).truncate());
            ui.end_row();
            ui.label("Chain");
            ui.label(format!(
                "{} of {chain_total} joints",
                r.chain_joints.min(chain_total)
            ));
            ui.end_row();
            ui.label("Iterations");
            ui.label(format!(
                "{}{}",
                r.iterations,
                if r.reached { "" } else { " (not reached)" }
            ));
            ui.end_row();
            ui.label("Residual");
            ui.label(format!("{:.3} mm", r.residual * 1e3));
            ui.end_row();
            ui.label("Pins moved");
            ui.label(format!("{:.3} mm", r.pin_residual * 1e3));
            ui.end_row();
            ui.label("Solve time");
            ui.label(format!("{:.2} ms", r.elapsed.as_secs_f64() * 1e3));
            ui.end_row();
        });
}

/// The solver's name in the UI.
fn solver_label(solver: Solver) -> &'static str {
    match solver {
        Solver::Dls => "Damped least squares",
        Solver::Ccd => "CCD",
        Solver::Fabrik => "FABRIK",
        Solver::TwoBone => "Two-bone",
    }
}
