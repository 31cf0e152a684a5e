//! One generalized coordinate as a row: a slider whose rail shows the joint's limits (the part
//! outside the limits tinted), the rest value as a tick, and a numeric field. Values are shown in
//! display units (degrees for angles) and handed back in model units (radians).

use eframe::egui;

use std::cell::RefCell;
use std::ops::RangeInclusive;

use eframe::egui::{Color32, Key, Pos2, Rect, Response, Sense, Stroke, Ui, WidgetInfo, pos2, vec2};

use crate::model::dofs::DofInfo;
use crate::model::joint::DofKind;

/// How one coordinate is shown: units, the slider's span and the limit region, in display units.
#[derive(Clone, Debug, PartialEq)]
pub struct DofView {
    /// Display value = model value × `scale` (180/π for angles, 1 otherwise).
    pub scale: f64,
    /// Unit suffix of the numeric field (`°`, `m`, or empty).
    pub unit: &'static str,
    /// The slider's span.
    pub span: RangeInclusive<f64>,
    /// The allowed range, if the coordinate has limits.
    pub limit: Option<RangeInclusive<f64>>,
    /// The rest value.
    pub rest: f64,
    /// Change per pixel when dragging the numeric field.
    pub speed: f64,
    /// Decimals shown.
    pub decimals: usize,
}

/// The view of coordinate `info` at model value `value`; `rig_size` (length units) sets the span of
/// unlimited translations.
pub fn dof_view(info: &DofInfo, value: f64, rig_size: f64) -> DofView {
    let (scale, unit, default_span, speed, decimals) = match info.kind {
        DofKind::Angle | DofKind::RotationVectorComponent => {
            (180.0 / std::f64::consts::PI, "°", 180.0, 0.5, 1)
        }
        DofKind::QuaternionComponent => (1.0, "", 1.0, 0.005, 3),
        DofKind::Translation => (
            1.0,
            " m",
            2.0 * rig_size.max(0.01),
            0.002 * rig_size.max(0.01),
            3,
        ),
    };
    let rest = info.rest * scale;
    let limit = match (info.min, info.max) {
        (Some(lo), Some(hi)) => Some(lo * scale..=hi * scale),
        (Some(lo), None) => Some(lo * scale..=f64::INFINITY),
        (None, Some(hi)) => Some(f64::NEG_INFINITY..=hi * scale),
        (None, None) => None,
    };
    let centre = if info.kind == DofKind::Translation {
        rest
    } else {
        0.0
    };
    let (mut lo, mut hi) = (centre - default_span, centre + default_span);
    if let Some(l) = &limit {
        // Show the allowed range with a margin of forbidden range on each side.
        let (a, b) = (l.start().max(lo), l.end().min(hi));
        let pad = (0.2 * (b - a)).max(0.05 * (hi - lo));
        if l.start().is_finite() {
            lo = (l.start() - pad).max(lo.min(*l.start()));
        }
        if l.end().is_finite() {
            hi = (l.end() + pad).min(hi.max(*l.end()));
        }
    }
    let shown = value * scale;
    if shown.is_finite() {
        lo = lo.min(shown);
        hi = hi.max(shown);
    }
    DofView {
        scale,
        unit,
        span: lo..=hi,
        limit,
        rest,
        speed,
        decimals,
    }
}

/// What the user did to a coordinate row this frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RowOutput {
    /// A new value (model units) to apply.
    pub value: Option<f64>,
    /// A drag began (slider or field): open an undo gesture.
    pub began_drag: bool,
    /// The user asked to reset the coordinate to rest (double-click or button).
    pub reset: bool,
    /// Text typed into the field that is not a finite number (refused).
    pub refused: Option<String>,
    /// The row was clicked (selects its bone).
    pub clicked: bool,
    /// The pointer is over the row.
    pub hovered: bool,
}

fn parse_number(text: &str) -> Option<f64> {
    let cleaned: String = text
        .trim()
        .trim_end_matches(['°', 'm'])
        .chars()
        .filter(|c| !c.is_whitespace())
        .map(|c| if c == '−' { '-' } else { c })
        .collect();
    cleaned.parse::<f64>().ok()
}

/// Width of the short coordinate name at the start of a row.
const LABEL_WIDTH: f32 = 40.0;
/// Width of the numeric field.
const FIELD_WIDTH: f32 = 76.0;
/// Width of the reset button.
const BUTTON_WIDTH: f32 = 22.0;

/// Draws the row for coordinate `name` (its accessible label) with current model value `value`.
/// The short `label` is shown; the row takes exactly the available width, the slider what is
/// left after the label, the field and the button.
pub fn dof_row(
    ui: &mut Ui,
    name: &str,
    label: impl Into<egui::WidgetText>,
    value: f64,
    view: &DofView,
    enabled: bool,
) -> RowOutput {
    let mut out = RowOutput::default();
    let shown = value * view.scale;
    let height = ui.spacing().interact_size.y;
    let gap = ui.spacing().item_spacing.x;
    let (row, _) = ui.allocate_exact_size(vec2(ui.available_width(), height), Sense::hover());
    // While something is dragged only the dragged slider counts as hovered (below).
    out.hovered = ui.rect_contains_pointer(row) && ui.ctx().dragged_id().is_none();
    let slider_width =
        (row.width() - LABEL_WIDTH - FIELD_WIDTH - BUTTON_WIDTH - 3.0 * gap).max(24.0);
    let cell =
        |left: f32, width: f32| Rect::from_min_size(pos2(left, row.top()), vec2(width, height));
    let label_rect = cell(row.left(), LABEL_WIDTH);
    let slider_rect = cell(label_rect.right() + gap, slider_width);
    let field_rect = cell(slider_rect.right() + gap, FIELD_WIDTH);
    let button_rect = cell(field_rect.right() + gap, BUTTON_WIDTH);
    // Rows scrolled out of view keep only their slider (so that it stays reachable by its
    // accessible name) unless a widget is being typed into; the field and button cost the most.
    let full = ui.is_rect_visible(row) || ui.memory(|m| m.focused().is_some());
    let cell_id = |part: &str| ui.make_persistent_id(("ossa.dof_row", name, part));
    let (label_id, field_id, button_id) = (cell_id("label"), cell_id("field"), cell_id("reset"));
    ui.add_enabled_ui(enabled, |ui| {
        if full {
            put(ui, label_rect, label_id, egui::Label::new(label).truncate());
        }
        let slider = limit_slider(ui, name, shown, view, slider_rect);
        if slider.is_pointer_button_down_on()
            && (slider.drag_started() || ui.input(|i| i.pointer.any_pressed()))
        {
            out.began_drag = true;
        }
        if slider.double_clicked() {
            out.reset = true;
        } else if let Some(v) = slider_value(ui, &slider, view, shown) {
            out.value = Some(v / view.scale);
        }
        out.clicked |= slider.clicked();
        // Dragging counts as hovering (the viewport shows what the coordinate turns).
        out.hovered |= slider.dragged();
        if !full {
            return;
        }

        value_field(ui, field_rect, field_id, name, shown, view, &mut out);
        let reset = put(
            ui,
            button_rect,
            button_id,
            egui::Button::new(egui::RichText::new("↺").monospace()),
        )
        .on_hover_ui(|ui| {
            ui.label(format!(
                "Reset {name} to rest ({:.*}{})",
                view.decimals, view.rest, view.unit
            ));
        });
        ui.ctx()
            .accesskit_node_builder(reset.id, |node| node.set_label(format!("reset {name}")));
        out.reset |= reset.clicked();
    });
    out
}

/// The numeric field of coordinate `name` in `rect` (display value `shown`); records a new value,
/// a drag start or a refused text in `out`.
fn value_field(
    ui: &mut Ui,
    rect: Rect,
    id: egui::Id,
    name: &str,
    shown: f64,
    view: &DofView,
    out: &mut RowOutput,
) {
    let refused: RefCell<Option<String>> = RefCell::new(None);
    let mut field_value = shown;
    let field = put(
        ui,
        rect,
        id,
        egui::DragValue::new(&mut field_value)
            .speed(view.speed)
            .suffix(view.unit)
            .fixed_decimals(view.decimals)
            .update_while_editing(false)
            .custom_parser(|text| match parse_number(text) {
                Some(v) if v.is_finite() => Some(v),
                _ => {
                    *refused.borrow_mut() = Some(text.to_string());
                    None
                }
            }),
    );
    ui.ctx()
        .accesskit_node_builder(field.id, |node| node.set_label(format!("{name} value")));
    if field.drag_started() {
        out.began_drag = true;
    }
    if field.lost_focus() && !first_loss_of_focus(ui, field.id) {
        return;
    }
    if field.changed() && field_value != shown && field_value.is_finite() {
        out.value = Some(field_value / view.scale);
    }
    out.refused = refused.into_inner();
}

/// Whether the field `id`, which lost the keyboard focus this pass, should act on it: the first
/// pass it is reported in, unless Escape was pressed (which cancels the edit).
///
/// egui reports a lost focus in two passes running, and a `DragValue` parses its text in both:
/// acting on the second would post a refused value twice, and after Escape (pressed only in the
/// first) would commit the text that Escape cancelled. The pass of the first report is
/// remembered and the second report is ignored.
fn first_loss_of_focus(ui: &Ui, id: egui::Id) -> bool {
    let pass = ui.ctx().cumulative_pass_nr();
    let key = id.with("ossa.lost_focus_pass");
    let earlier = ui.data(|d| d.get_temp::<u64>(key));
    if earlier.is_some_and(|p| p + 1 == pass) {
        return false;
    }
    ui.data_mut(|d| d.insert_temp(key, pass));
    !ui.input(|i| i.key_pressed(Key::Escape))
}

/// Adds `widget` filling `rect` in a child ui that never grows its parent (a widget wider than
/// its cell is clipped instead of widening the panel row after row).
/// The cell's `id` is explicit so that widget ids do not depend on which rows were drawn.
fn put(ui: &mut Ui, rect: Rect, id: egui::Id, widget: impl egui::Widget) -> Response {
    let layout = egui::Layout::centered_and_justified(egui::Direction::LeftToRight);
    let mut cell = ui.new_child(
        egui::UiBuilder::new()
            .scope_id(id)
            .max_rect(rect)
            .layout(layout),
    );
    cell.shrink_clip_rect(rect);
    cell.add(widget)
}

/// The slider value (display units) under the pointer or after an arrow key, if it changed.
fn slider_value(ui: &Ui, response: &Response, view: &DofView, shown: f64) -> Option<f64> {
    let (lo, hi) = (*view.span.start(), *view.span.end());
    if response.is_pointer_button_down_on()
        && let Some(p) = response.interact_pointer_pos()
    {
        let rail = rail_rect(response.rect);
        let t = ((p.x - rail.left()) / rail.width().max(1.0)).clamp(0.0, 1.0) as f64;
        let v = lo + t * (hi - lo);
        return (v != shown).then_some(v);
    }
    if response.has_focus() {
        let step = if view.unit == "°" {
            1.0
        } else {
            view.speed * 10.0
        };
        let delta = ui.input(|i| {
            (i.num_presses(Key::ArrowRight) as f64 + i.num_presses(Key::ArrowUp) as f64
                - i.num_presses(Key::ArrowLeft) as f64
                - i.num_presses(Key::ArrowDown) as f64)
                * step
        });
        if delta != 0.0 {
            return Some((shown + delta).clamp(lo, hi));
        }
    }
    None
}

fn rail_rect(rect: Rect) -> Rect {
    rect.shrink2(vec2(6.0, 0.0))
}

/// Tint of the slider rail outside the joint's limits.
pub const OUT_OF_LIMITS: Color32 = Color32::from_rgb(150, 55, 50);

/// Paints a slider for `shown` over `view.span` in `rect` with the limits marked; the accessible
/// label is `name`.
fn limit_slider(ui: &mut Ui, name: &str, shown: f64, view: &DofView, rect: Rect) -> Response {
    let height = rect.height();
    let id = ui.make_persistent_id(("ossa.dof_slider", name));
    let response = ui.interact(rect, id, Sense::click_and_drag());
    response.widget_info(|| WidgetInfo::slider(ui.is_enabled(), shown, name));
    ui.ctx().accesskit_node_builder(response.id, |node| {
        node.set_min_numeric_value(*view.span.start());
        node.set_max_numeric_value(*view.span.end());
    });
    if !ui.is_rect_visible(rect) {
        return response;
    }
    let (lo, hi) = (*view.span.start(), *view.span.end());
    let rail = rail_rect(rect);
    let x_of = |v: f64| -> f32 {
        let t = if hi > lo {
            ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        rail.left() + t as f32 * rail.width()
    };
    let visuals = ui.style().interact(&response);
    let painter = ui.painter_at(rect);
    let thickness = 6.0;
    let band = Rect::from_center_size(
        pos2(rail.center().x, rect.center().y),
        vec2(rail.width(), thickness),
    );
    let rounding = thickness / 2.0;
    painter.rect_filled(band, rounding, ui.visuals().widgets.inactive.bg_fill);
    if let Some(limit) = &view.limit {
        let dim = if ui.is_enabled() {
            OUT_OF_LIMITS
        } else {
            OUT_OF_LIMITS.gamma_multiply(0.5)
        };
        paint_outside(
            &painter,
            band,
            [x_of(*limit.start()), x_of(*limit.end())],
            dim,
        );
    }
    // The displacement from rest, filled in the accent color.
    let (rest_x, value_x) = (x_of(view.rest), x_of(shown));
    let accent = ui.visuals().selection.bg_fill;
    painter.rect_filled(
        Rect::from_min_max(
            pos2(rest_x.min(value_x), band.min.y + 1.0),
            pos2(rest_x.max(value_x), band.max.y - 1.0),
        ),
        1.0,
        accent,
    );
    let tick = ui.visuals().widgets.noninteractive.fg_stroke.color;
    painter.line_segment(
        [
            pos2(rest_x, band.min.y - 3.0),
            pos2(rest_x, band.max.y + 3.0),
        ],
        Stroke::new(1.0, tick),
    );
    let centre = Pos2::new(value_x, rect.center().y);
    let radius = height * 0.32;
    painter.circle(centre, radius, visuals.bg_fill, visuals.fg_stroke);
    if response.has_focus() {
        painter.rect_stroke(
            rect.shrink(1.0),
            2.0,
            ui.visuals().selection.stroke,
            egui::StrokeKind::Inside,
        );
    }
    response
}

/// Tints the parts of the rail `band` left of `limits[0]` and right of `limits[1]` (screen x).
fn paint_outside(painter: &egui::Painter, band: Rect, limits: [f32; 2], color: Color32) {
    let rounding = band.height() / 2.0;
    let [a, b] = limits;
    if a > band.left() {
        painter.rect_filled(
            Rect::from_min_max(band.min, pos2(a, band.max.y)),
            rounding,
            color,
        );
    }
    if b < band.right() {
        painter.rect_filled(
            Rect::from_min_max(pos2(b, band.min.y), band.max),
            rounding,
            color,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn info(kind: DofKind, min: Option<f64>, max: Option<f64>, rest: f64) -> DofInfo {
        DofInfo {
            name: "b.x".into(),
            bone: 0,
            kind,
            min,
            max,
            rest,
        }
    }

    #[test]
    fn angle_view_is_in_degrees_and_spans_beyond_the_limits() {
        let v = dof_view(
            &info(DofKind::Angle, Some(0.0), Some(150f64.to_radians()), 0.0),
            0.3,
            1.0,
        );
        assert_eq!(v.unit, "°");
        let limit = v.limit.clone().unwrap_or(0.0..=0.0);
        assert!((limit.end() - 150.0).abs() < 1e-9);
        assert!(
            *v.span.start() < 0.0 && *v.span.end() > 150.0,
            "{:?}",
            v.span
        );
        assert!(*v.span.start() >= -180.0 && *v.span.end() <= 180.0);
    }

    #[test]
    fn span_includes_the_value_and_unlimited_translation_centres_on_rest() {
        let v = dof_view(&info(DofKind::Translation, None, None, 0.95), 9.0, 1.0);
        assert!(*v.span.end() >= 9.0);
        assert!((v.span.start() - (0.95 - 2.0)).abs() < 1e-12);
        let q = dof_view(
            &info(DofKind::QuaternionComponent, None, None, 1.0),
            1.0,
            1.0,
        );
        assert_eq!(q.span, -1.0..=1.0);
    }

    #[test]
    fn parse_accepts_units_and_refuses_nan() {
        assert_eq!(parse_number(" 12.5° "), Some(12.5));
        assert_eq!(parse_number("−3"), Some(-3.0));
        assert_eq!(parse_number("0.2 m"), Some(0.2));
        assert!(parse_number("NaN").is_some_and(f64::is_nan));
        assert!(parse_number("abc").is_none());
    }
}
