//! The chart selector of a ball or free joint: quaternion, rotation vector, or any of the 24
//! Euler orders (12 sequences × intrinsic/extrinsic). Switching converts the coordinates so the
//! pose does not move (the model's `Skeleton::with_chart`, through `EditCommand::SetChart`).

use eframe::egui;

use egui::Ui;

use crate::model::edit::chart_name;
use crate::model::joint::Chart;
use crate::model::rotation::EulerOrder;

/// Every chart a ball joint can use, in menu order.
pub fn all_charts() -> impl Iterator<Item = Chart> {
    [Chart::Quaternion, Chart::RotationVector]
        .into_iter()
        .chain(
            EulerOrder::ALL
                .into_iter()
                .map(|order| Chart::Euler { order }),
        )
}

/// The chart's name with its convention spelled out (`"Euler XZY (intrinsic)"`).
pub fn chart_title(chart: Chart) -> String {
    match chart {
        Chart::Euler { order } => {
            format!(
                "{} ({})",
                chart_name(chart),
                if order.is_intrinsic() {
                    "intrinsic, rotating axes"
                } else {
                    "extrinsic, fixed axes"
                }
            )
        }
        _ => chart_name(chart),
    }
}

/// A combo box choosing the chart of `bone_name`'s joint; returns the chart picked this frame.
/// Its accessible label is `BONE.chart`.
pub fn chart_combo(ui: &mut Ui, bone_name: &str, current: Chart) -> Option<Chart> {
    let mut picked = None;
    let response = egui::ComboBox::from_id_salt(("ossa.chart", bone_name))
        .selected_text(chart_name(current))
        .width(118.0)
        .height(420.0)
        .show_ui(ui, |ui| {
            let mut last_group = 0;
            for chart in all_charts() {
                let group = match chart {
                    Chart::Euler { order } if order.is_intrinsic() => 1,
                    Chart::Euler { .. } => 2,
                    _ => 0,
                };
                if group != last_group {
                    ui.separator();
                    ui.label(if group == 1 {
                        "Euler, intrinsic (rotating axes)"
                    } else {
                        "Euler, extrinsic (fixed axes)"
                    });
                    last_group = group;
                }
                if ui
                    .selectable_label(chart == current, chart_name(chart))
                    .on_hover_text(chart_title(chart))
                    .clicked()
                {
                    picked = Some(chart);
                }
            }
        })
        .response
        .on_hover_text(format!(
            "{}: how this joint's rotation is written as coordinates",
            chart_title(current)
        ));
    ui.ctx().accesskit_node_builder(response.id, |node| {
        node.set_label(format!("{bone_name}.chart"))
    });
    picked.filter(|c| *c != current)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_26_distinct_charts() {
        let charts: Vec<Chart> = all_charts().collect();
        assert_eq!(charts.len(), 26);
        for (i, a) in charts.iter().enumerate() {
            assert!(charts[i + 1..].iter().all(|b| b != a));
        }
        assert_eq!(
            chart_title(Chart::Euler {
                order: EulerOrder::XYZ
            }),
            "Euler XYZ (intrinsic, rotating axes)"
        );
    }
}
