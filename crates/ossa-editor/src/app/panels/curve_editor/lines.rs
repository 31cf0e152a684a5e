//! The curves of every line as anti-aliased meshes (an egui_plot item), one per line, each
//! tessellated by egui's own tessellator only when its samples or the view change and reused as
//! it is on every other frame (hovering, playing, a key of another curve dragged): 113 curves of
//! ~200 samples each cost more to tessellate every frame than the rest of the editor.

use std::cell::RefCell;
use std::ops::RangeInclusive;
use std::sync::Arc;

use eframe::egui::{Color32, Mesh, Pos2, Rect, Shape, Stroke, Ui};
use eframe::epaint::{PathShape, TessellationOptions, Tessellator};
use egui_plot::{PlotBounds, PlotGeometry, PlotItem, PlotItemBase, PlotPoint, PlotTransform};

/// The view the cached meshes were made in: the plot's bounds and frame, and the pixels per
/// point.
type ViewKey = ([f64; 4], Rect, f32);

/// The last tessellated curves (kept in the plot buffers between frames).
#[derive(Clone, Debug, Default)]
pub struct LineMeshCache {
    /// The view every mesh was made in.
    view: Option<ViewKey>,
    /// Each line's stroke, with the generation of the samples it was made from.
    lines: Vec<(Option<u64>, Arc<Mesh>)>,
    /// Every line's stroke in one mesh (one shape to paint, appended to the frame's output in
    /// one copy).
    all: Arc<Mesh>,
    /// Scratch: one line's screen points.
    points: Vec<Pos2>,
}

/// Every line's samples as a stroke in its colour.
pub struct CurveLines<'a> {
    /// The plot item's identity.
    base: PlotItemBase,
    /// Each line's samples.
    series: &'a [Vec<PlotPoint>],
    /// The generation of each line's samples (it grows when they are refilled).
    generations: &'a [u64],
    /// The colour of line `i`.
    color_of: fn(usize) -> Color32,
    /// Stroke width, points.
    width: f32,
    /// The mesh of an earlier frame.
    cache: &'a RefCell<LineMeshCache>,
}

impl<'a> CurveLines<'a> {
    /// Strokes of `width` along `series` (line `i` in `color_of(i)`, filled at `generations[i]`).
    pub fn new(
        series: &'a [Vec<PlotPoint>],
        generations: &'a [u64],
        color_of: fn(usize) -> Color32,
        width: f32,
        cache: &'a RefCell<LineMeshCache>,
    ) -> Self {
        CurveLines {
            base: PlotItemBase::new("curves".to_owned()),
            series,
            generations,
            color_of,
            width,
            cache,
        }
    }

    /// Tessellates the lines whose samples changed since their mesh was made (every line when
    /// `view` is not the cached meshes' view), then joins them into one mesh if any changed.
    fn refresh(
        &self,
        ui: &Ui,
        transform: &PlotTransform,
        view: ViewKey,
        cache: &mut LineMeshCache,
    ) {
        if cache.view != Some(view) {
            cache
                .lines
                .iter_mut()
                .for_each(|(made_from, _)| *made_from = None);
            cache.view = Some(view);
        }
        let mut changed = cache.lines.len() != self.series.len();
        cache.lines.resize_with(self.series.len(), Default::default);
        let mut tessellator = None;
        for (line, samples) in self.series.iter().enumerate() {
            let generation = self.generations.get(line).copied();
            let (made_from, mesh) = &mut cache.lines[line];
            if *made_from == generation {
                continue;
            }
            *made_from = generation;
            changed = true;
            let tessellator = tessellator.get_or_insert_with(|| {
                Tessellator::new(
                    ui.pixels_per_point(),
                    TessellationOptions::default(),
                    [1, 1],
                    Vec::new(),
                )
            });
            let mut points = std::mem::take(&mut cache.points);
            points.clear();
            points.extend(samples.iter().map(|p| transform.position_from_point(p)));
            let path = PathShape::line(points, Stroke::new(self.width, (self.color_of)(line)));
            let mesh = Arc::make_mut(mesh);
            mesh.clear();
            tessellator.tessellate_path(&path, mesh);
            cache.points = path.points;
        }
        if changed {
            let all = Arc::make_mut(&mut cache.all);
            all.clear();
            cache
                .lines
                .iter()
                .for_each(|(_, mesh)| all.append_ref(mesh));
        }
    }
}

impl PlotItem for CurveLines<'_> {
    fn shapes(&self, ui: &Ui, transform: &PlotTransform, shapes: &mut Vec<Shape>) {
        let (min, max) = (transform.bounds().min(), transform.bounds().max());
        let view = (
            [min[0], min[1], max[0], max[1]],
            *transform.frame(),
            ui.pixels_per_point(),
        );
        let mut cache = self.cache.borrow_mut();
        self.refresh(ui, transform, view, &mut cache);
        for (_, mesh) in &cache.lines {
            if !mesh.is_empty() {
                shapes.push(Shape::Mesh(Arc::clone(mesh)));
            }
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
