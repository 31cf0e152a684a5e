//! Hit testing: the key marker or Bézier handle under the pointer, by screen distance.

use eframe::egui::Pos2;
use egui_plot::PlotPoint;

use super::DrawnKey;
use super::buffers::PlotBuffers;
use crate::model::animation::{KeyRef, Side};

/// How near (pixels) the pointer must be to a key marker to hit it.
pub const KEY_RADIUS: f32 = 8.0;
/// How near (pixels) the pointer must be to a handle to hit it.
pub const HANDLE_RADIUS: f32 = 7.0;

/// What the pointer is over.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Hit {
    /// A key marker (index into [`super::CurveEditorState::drawn_keys`]).
    Key(usize),
    /// A Bézier handle of a selected key.
    Handle {
        /// The line (index into [`super::CurveEditorState::lines`]).
        line: usize,
        /// The key the handle belongs to.
        key: KeyRef,
        /// Which of its handles.
        side: Side,
    },
}

/// The nearest key marker (at its `screen` position) or handle (placed by `to_screen`) within
/// reach of the pointer at `pointer` (screen); on a tie the first key wins.
pub fn hit_test(
    pointer: Pos2,
    keys: &[DrawnKey],
    buffers: &PlotBuffers,
    to_screen: impl Fn(PlotPoint) -> Pos2,
) -> Option<Hit> {
    let mut nearest: Option<(f32, Hit)> = None;
    let mut consider = |distance: f32, radius: f32, hit: Hit| {
        if distance < radius && nearest.is_none_or(|(best, _)| distance < best) {
            nearest = Some((distance, hit));
        }
    };
    for (i, k) in keys.iter().enumerate() {
        consider(k.screen.distance(pointer), KEY_RADIUS, Hit::Key(i));
    }
    for (line, (points, owners)) in buffers
        .handles
        .iter()
        .zip(&buffers.handle_owners)
        .enumerate()
    {
        for (point, &(key, side)) in points.iter().zip(owners) {
            let distance = to_screen(*point).distance(pointer);
            consider(distance, HANDLE_RADIUS, Hit::Handle { line, key, side });
        }
    }
    nearest.map(|(_, hit)| hit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::animation::Channel;

    fn key(index: usize, screen: Pos2) -> DrawnKey {
        DrawnKey {
            key: KeyRef {
                channel: Channel::Curve(0),
                index,
            },
            line: 0,
            at: [0.0, 0.0],
            screen,
        }
    }

    /// Plot coordinates are screen pixels.
    fn identity(p: PlotPoint) -> Pos2 {
        Pos2::new(p.x as f32, p.y as f32)
    }

    #[test]
    fn the_nearest_key_within_reach_is_hit() {
        let keys = [key(0, Pos2::new(0.0, 0.0)), key(1, Pos2::new(10.0, 0.0))];
        let none = PlotBuffers::default();
        assert_eq!(
            hit_test(Pos2::new(7.0, 0.0), &keys, &none, identity),
            Some(Hit::Key(1))
        );
        assert_eq!(
            hit_test(Pos2::new(2.0, 1.0), &keys, &none, identity),
            Some(Hit::Key(0))
        );
        assert_eq!(
            hit_test(Pos2::new(5.0, 0.0), &keys, &none, identity),
            Some(Hit::Key(0))
        );
        assert_eq!(hit_test(Pos2::new(30.0, 0.0), &keys, &none, identity), None);
        assert_eq!(hit_test(Pos2::new(0.0, 8.0), &keys, &none, identity), None);
    }

    #[test]
    fn a_handle_nearer_than_any_key_is_hit() {
        let keys = [key(0, Pos2::new(0.0, 0.0))];
        let mut buffers = PlotBuffers::default();
        buffers.handles = vec![Vec::new(), vec![PlotPoint::new(4.0, 0.0)]];
        let owner = (keys[0].key, Side::Right);
        buffers.handle_owners = vec![Vec::new(), vec![owner]];
        let handle = Hit::Handle {
            line: 1,
            key: owner.0,
            side: Side::Right,
        };
        assert_eq!(
            hit_test(Pos2::new(3.0, 0.0), &keys, &buffers, identity),
            Some(handle)
        );
        assert_eq!(
            hit_test(Pos2::new(1.0, 0.0), &keys, &buffers, identity),
            Some(Hit::Key(0))
        );
        assert_eq!(
            hit_test(Pos2::new(10.5, 0.0), &keys, &buffers, identity),
            Some(handle)
        );
        assert_eq!(
            hit_test(Pos2::new(11.0, 0.0), &keys, &buffers, identity),
            None
        );
    }
}
