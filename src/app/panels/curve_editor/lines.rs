//! The curves of every line as one anti-aliased mesh (an egui_plot item), tessellated by egui's
//! own tessellator only when the samples or the view change and reused as it is on every other
//! frame (hovering, playing): 113 curves of ~200 samples each cost more to tessellate every
//! frame than the rest of the editor.

use std::cell::RefCell;
use std::ops::RangeInclusive;
use std::sync::Arc;

use eframe::egui::{Color32, Mesh, Pos2, Rect, Shape, Stroke, Ui};
use eframe::epaint::{PathShape, TessellationOptions, Tessellator};
use egui_plot::{PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform};

/// What the cached mesh was made from: the samples' generation, the plot's bounds and frame,
/// and the pixels per point.
type MeshKey = (u64, [f64; 4], Rect, f32);

/// The last tessellated curves (kept in the plot buffers between frames).
#[derive(Clone, Debug, Default)]
pub struct LineMeshCache {
    /// What `mesh` was made from.
    key: Option<MeshKey>,
    /// Every line's stroke.
    mesh: Arc<Mesh>,
    /// Scratch: one line's screen points.
    points: Vec<Pos2>,
}

/// Every line's samples as a stroke in its colour.
pub struct CurveLines<'a> {
    /// The plot item's identity.
    base: PlotItemBase,
    /// Each line's samples.
    series: &'a [Vec<PlotPoint>],
    /// Grows whenever `series` is refilled.
    generation: u64,
    /// The colour of line `i`.
    color_of: fn(usize) -> Color32,
    /// Stroke width, points.
    width: f32,
    /// The mesh of an earlier frame.
    cache: &'a RefCell<LineMeshCache>,
}

impl<'a> CurveLines<'a> {
    /// Strokes of `width` along `series` (line `i` in `color_of(i)`), filled at `generation`.
    pub fn new(
        series: &'a [Vec<PlotPoint>],
        generation: u64,
        color_of: fn(usize) -> Color32,
        width: f32,
        cache: &'a RefCell<LineMeshCache>,
    ) -> Self {
        CurveLines {
            base: PlotItemBase::new("curves".to_owned()),
            series,
            generation,
            color_of,
            width,
            cache,
        }
    }

    /// Tessellates every line into `cache.mesh`.
    fn rebuild(&self, ui: &Ui, transform: &PlotTransform, cache: &mut LineMeshCache) {
        let mut tessellator = Tessellator::new(
            ui.pixels_per_point(),
            TessellationOptions::default(),
            [1, 1],
            Vec::new(),
        );
        let mesh = Arc::make_mut(&mut cache.mesh);
        mesh.clear();
        for (line, samples) in self.series.iter().enumerate() {
            let mut points = std::mem::take(&mut cache.points);
            points.clear();
            points.extend(samples.iter().map(|p| transform.position_from_point(p)));
            let path = PathShape::line(points, Stroke::new(self.width, (self.color_of)(line)));
            tessellator.tessellate_path(&path, mesh);
            cache.points = path.points;
        }
    }
}

impl PlotItem for CurveLines<'_> {
    fn shapes(&self, ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let (min, max) = (transform.bounds().min(), transform.bounds().max());
        let key = (
            self.generation,
            [min[0], min[1], max[0], max[1]],
            *transform.frame(),
            ui.pixels_per_point(),
        );
        let mut cache = self.cache.borrow_mut();
        if cache.key != Some(key) {
            self.rebuild(ui, transform, &mut cache);
            cache.key = Some(key);
        }
        if !cache.mesh.is_empty() {
            shapes.push(Shape::Mesh(Arc::clone(&cache.mesh)));
        }
    }

    fn initialize(&mut self, _x_range: RangeInclusive<f64>) {}

    fn color(&self) -> Color32 {
        (self.color_of)(0)
    }

    fn geometry(&self) -> PlotGeometry<'_> {
        PlotGeometry::None
    }

    fn bounds(&self) -> PlotBounds {
        super::markers::series_bounds(self.series)
    }

    fn base(&self) -> &PlotItemBase {
        &self.base
    }

    fn base_mut(&mut self) -> &mut PlotItemBase {
        &mut self.base
    }
}
