//! Drawing with egui_plot: each line's samples, key markers (diamonds) and handles (circles),
//! the selected keys on top, the current-time cursor, the value axis (1-2-5 ticks with units)
//! and the legend beside the plot. Hit testing happens inside `plot.show`
//! (as in the egui_plot interaction example), where the plot's screen transform is known.

use eframe::egui::{self, Color32, Ui};
use egui_plot::{
    GridInput, GridMark, MarkerShape, Plot, PlotBounds, PlotPoint, PlotPoints, PlotUi, Points,
    VLine,
};

use super::DrawnKey;
use super::buffers::PlotBuffers;
use super::hit::{Hit, hit_test};
use super::layout::{Plotted, ValueAxis, tick_steps};
use super::lines::CurveLines;
use super::markers::KeyMarkers;

/// One frame of the plot (a job: fill the fields, then [`PlotFrame::show`]).
#[derive(Debug)]
pub struct PlotFrame<'a> {
    /// The lines with their legend names.
    pub lines: &'a [(Plotted, String)],
    /// Their filled buffers.
    pub buffers: &'a PlotBuffers,
    /// The keys with markers; their `screen` positions are set here.
    pub drawn: &'a mut [DrawnKey],
    /// The current time.
    pub time: f64,
    /// Bounds `[min, max]` (each `[time, value]`) to frame the view to this frame.
    pub frame_to: Option<[[f64; 2]; 2]>,
    /// Whether dragging the background pans the plot.
    pub panning: bool,
    /// The plot's height, pixels.
    pub height: f32,
    /// The value axis (label, units).
    pub axis: ValueAxis,
}

/// What the plot reports back.
#[derive(Clone, Debug)]
pub struct PlotOutcome {
    /// The plot's response.
    pub response: egui::Response,
    /// What the pointer is over.
    pub hit: Option<Hit>,
    /// The pointer in plot coordinates.
    pub pointer: Option<PlotPoint>,
    /// The bounds shown.
    pub bounds: PlotBounds,
}

impl PlotFrame<'_> {
    /// Draws the plot and hit-tests the pointer.
    pub fn show(self, ui: &mut Ui) -> PlotOutcome {
        let PlotFrame {
            lines,
            buffers,
            drawn,
            time,
            frame_to,
            panning,
            height,
            axis,
        } = self;
        let suffix = axis.suffix;
        // The legend is drawn beside the plot (see `legend`), never over the curves.
        let plot = Plot::new("ossa.curve_editor")
            .height(height)
            .y_axis_label(axis.label)
            .y_axis_min_width(48.0)
            .y_grid_spacer(value_grid)
            .y_axis_formatter(move |mark, _| tick_label(mark.value, mark.step_size, suffix))
            .allow_drag(panning)
            .allow_boxed_zoom(false)
            .allow_double_click_reset(false)
            .x_axis_label("time (s)");
        let response = plot.show(ui, |plot_ui| {
            if let Some([min, max]) = frame_to {
                plot_ui.set_plot_bounds(PlotBounds::from_min_max(min, max));
            }
            draw_lines(plot_ui, lines, buffers);
            draw_selected(plot_ui, &buffers.selected);
            plot_ui.vline(
                VLine::new("time", time)
                    .color(Color32::from_rgb(80, 160, 255))
                    .width(1.5),
            );
            let pointer = plot_ui.pointer_coordinate();
            for k in drawn.iter_mut() {
                k.screen = plot_ui.screen_from_plot(PlotPoint::new(k.at[0], k.at[1]));
            }
            let hit = pointer.and_then(|p| {
                let screen = |p: PlotPoint| plot_ui.screen_from_plot(p);
                hit_test(screen(p), drawn, buffers, screen)
            });
            (hit, pointer, plot_ui.plot_bounds())
        });
        let (hit, pointer, bounds) = response.inner;
        PlotOutcome {
            response: response.response,
            hit,
            pointer,
            bounds,
        }
    }
}

/// Every line's samples as one mesh, each line's handles, then every unselected key marker as
/// one mesh.
fn draw_lines<'a>(plot_ui: &mut PlotUi<'a>, lines: &[(Plotted, String)], buffers: &'a PlotBuffers) {
    plot_ui.add(CurveLines::new(
        &buffers.samples,
        &buffers.line_generations,
        line_color,
        1.5,
        &buffers.line_mesh,
    ));
    for (l, (_, name)) in lines.iter().enumerate() {
        if !buffers.handles[l].is_empty() {
            plot_ui.points(
                Points::new(name.clone(), PlotPoints::Borrowed(&buffers.handles[l]))
                    .color(Color32::LIGHT_GRAY)
                    .radius(2.5)
                    .shape(MarkerShape::Circle),
            );
        }
    }
    plot_ui.add(KeyMarkers::new(&buffers.keys, line_color, 3.0));
}

/// The selected keys' markers, white and larger, over the lines.
fn draw_selected<'a>(plot_ui: &mut PlotUi<'a>, selected: &'a [PlotPoint]) {
    if !selected.is_empty() {
        plot_ui.points(
            Points::new("selected", PlotPoints::Borrowed(selected))
                .color(Color32::WHITE)
                .radius(4.5)
                .shape(MarkerShape::Diamond)
                .filled(true),
        );
    }
}

/// Labelled value ticks at least this far apart, pixels (egui_plot labels ticks over 20 px).
const TICK_SPACING_PX: f64 = 32.0;

/// The value grid: labelled 1-2-5 steps about [`TICK_SPACING_PX`] apart, minor lines between.
fn value_grid(input: GridInput) -> Vec<GridMark> {
    // `base_step_size` is the value span of the plot's minimum grid spacing (8 px).
    let (major, minor) = tick_steps(input.base_step_size * TICK_SPACING_PX / 8.0);
    let (lo, hi) = input.bounds;
    let first = (lo / minor).floor() as i64;
    let last = (hi / minor).ceil() as i64;
    let per_major = (major / minor).round() as i64;
    (first..=last)
        .take(10_000)
        .map(|i| GridMark {
            value: i as f64 * minor,
            step_size: if i % per_major == 0 { major } else { minor },
        })
        .collect()
}

/// A value-axis tick: `value` with as many decimals as the tick spacing `step` needs, then the
/// unit `suffix`.
fn tick_label(value: f64, step: f64, suffix: &str) -> String {
    let decimals = (-step.abs().max(1e-12).log10()).ceil().clamp(0.0, 6.0) as usize;
    let value = if value.abs() < 0.5 * 10f64.powi(-(decimals as i32)) {
        0.0
    } else {
        value
    };
    format!("{value:.decimals$}{suffix}")
}

/// The legend beside the plot: a colour swatch and the name of each line, in a scroll area
/// that lays out only the visible rows (the Fox shows 113 lines).
pub fn legend(ui: &mut Ui, lines: &[(Plotted, String)]) {
    let row = ui.text_style_height(&egui::TextStyle::Small).max(14.0);
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show_rows(ui, row, lines.len(), |ui, range| {
            for l in range {
                ui.horizontal(|ui| {
                    let (rect, _) =
                        ui.allocate_exact_size(egui::vec2(14.0, row * 0.5), egui::Sense::hover());
                    ui.painter().rect_filled(rect, 1.0, line_color(l));
                    ui.label(egui::RichText::new(&lines[l].1).small());
                });
            }
        });
}

/// The colour of line `i`.
fn line_color(i: usize) -> Color32 {
    const COLORS: [Color32; 8] = [
        Color32::from_rgb(230, 90, 90),
        Color32::from_rgb(110, 200, 90),
        Color32::from_rgb(90, 140, 240),
        Color32::from_rgb(230, 190, 70),
        Color32::from_rgb(190, 110, 230),
        Color32::from_rgb(80, 200, 200),
        Color32::from_rgb(240, 140, 60),
        Color32::from_rgb(170, 170, 170),
    ];
    COLORS[i % COLORS.len()]
}

#[cfg(test)]
mod tests {
    use super::tick_label;

    #[test]
    fn ticks_carry_units_and_the_decimals_their_spacing_needs() {
        assert_eq!(tick_label(30.0, 10.0, "°"), "30°");
        assert_eq!(tick_label(0.25, 0.05, " m"), "0.25 m");
        assert_eq!(tick_label(-1e-17, 0.1, ""), "0.0");
    }
}
