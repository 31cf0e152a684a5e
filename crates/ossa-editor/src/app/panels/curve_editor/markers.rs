//! The key markers of every line as one anti-aliased mesh (an egui_plot item). The Fox's 113
//! curves × 30 keys are thousands of diamonds; as one `Points` shape each they cost more to
//! build and tessellate than the curves themselves.

use std::ops::RangeInclusive;

use eframe::egui::{self, Color32, Mesh, Pos2, Shape, Ui};
use egui_plot::{PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform};

/// Filled diamonds at each line's points, in the line's colour (hit testing is the editor's own).
pub struct KeyMarkers<'a> {
    /// The plot item's identity.
    base: PlotItemBase,
    /// Each line's marker positions.
    series: &'a [Vec<PlotPoint>],
    /// The colour of line `i`.
    color_of: fn(usize) -> Color32,
    /// Half the diagonal of a diamond, points.
    radius: f32,
}

impl<'a> KeyMarkers<'a> {
    /// Markers of `series`, line `i` in `color_of(i)`, `radius` points from centre to corner.
    pub fn new(series: &'a [Vec<PlotPoint>], color_of: fn(usize) -> Color32, radius: f32) -> Self {
        KeyMarkers {
            base: PlotItemBase::new("keys".to_owned()),
            series,
            color_of,
            radius,
        }
    }
}

/// The box around every point of every line.
pub fn series_bounds(series: &[Vec<PlotPoint>]) -> PlotBounds {
    let mut bounds = PlotBounds::NOTHING;
    for p in series.iter().flatten() {
        bounds.extend_with(p);
    }
    bounds
}

/// Appends a filled diamond at `center` with a one-pixel feathered rim (`feather` points wide).
fn push_diamond(mesh: &mut Mesh, center: Pos2, radius: f32, feather: f32, color: Color32) {
    // Corners right, down, left, up; the rim's corners lie √2 further out along the diagonal.
    const CORNERS: [egui::Vec2; 4] = [
        egui::vec2(1.0, 0.0),
        egui::vec2(0.0, 1.0),
        egui::vec2(-1.0, 0.0),
        egui::vec2(0.0, -1.0),
    ];
    let base = mesh.vertices.len() as u32;
    let half = feather * std::f32::consts::FRAC_1_SQRT_2;
    for c in CORNERS {
        mesh.colored_vertex(center + c * (radius - half).max(0.0), color);
    }
    for c in CORNERS {
        mesh.colored_vertex(center + c * (radius + half), Color32::TRANSPARENT);
    }
    mesh.add_triangle(base, base + 1, base + 2);
    mesh.add_triangle(base, base + 2, base + 3);
    for i in 0..4 {
        let j = (i + 1) % 4;
        mesh.add_triangle(base + i, base + j, base + 4 + i);
        mesh.add_triangle(base + 4 + i, base + j, base + 4 + j);
    }
}

impl PlotItem for KeyMarkers<'_> {
    fn shapes(&self, ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let count: usize = self.series.iter().map(Vec::len).sum();
        if count == 0 {
            return;
        }
        let feather = 1.0 / ui.pixels_per_point();
        let mut mesh = Mesh::default();
        mesh.reserve_vertices(count * 8);
        mesh.reserve_triangles(count * 10);
        for (line, points) in self.series.iter().enumerate() {
            let color = (self.color_of)(line);
            for p in points {
                let center = transform.position_from_point(p);
                push_diamond(&mut mesh, center, self.radius, feather, color);
            }
        }
        shapes.push(Shape::mesh(mesh));
    }

    fn initialize(&mut self, _x_range: RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        Color32::TRANSPARENT
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::None
    }

    fn bounds(&self) -> PlotBounds {
        series_bounds(self.series)
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diamond_is_eight_vertices_and_ten_triangles_opaque_inside_clear_outside() {
        let mut mesh = Mesh::default();
        push_diamond(&mut mesh, Pos2::new(10.0, 20.0), 3.0, 1.0, Color32::RED);
        assert_eq!(mesh.vertices.len(), 8);
        assert_eq!(mesh.indices.len(), 30);
        assert!(mesh.vertices[..4].iter().all(|v| v.color == Color32::RED));
        assert!(
            mesh.vertices[4..]
                .iter()
                .all(|v| v.color == Color32::TRANSPARENT)
        );
        // The right corner: inside the radius, the rim outside it.
        assert!(mesh.vertices[0].pos.x < 13.0 && mesh.vertices[4].pos.x > 13.0);
    }
}
