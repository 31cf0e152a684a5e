//! The plot's gestures: press on a key to select it and drag the selection (time snapped to
//! frames, values for scalar curves), drag a Bézier handle, Ctrl+drag a box to select (Shift
//! adds), click to select (Shift toggles); releases become [`EditCommand`]s. Also takes the
//! "Frame all" shortcut.

use eframe::egui;
use egui_plot::PlotPoint;

use super::hit::Hit;
use super::layout::{Plotted, unit_factor};
use super::sampling::selection_contains;
use super::{CurveEditorState, DrawnKey, selected_refs};
use crate::app::shortcuts::{Command, shortcut_for};
use crate::model::animation::{AnimationEdit, Channel, Clip, Handle, KeyRef, Side};
use crate::model::document::Document;
use crate::model::edit::EditCommand;

/// A gesture in progress.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Drag {
    /// Moving the selected keys.
    Keys {
        /// Where the pointer was pressed (plot coordinates).
        start: PlotPoint,
        /// Where it is now.
        current: PlotPoint,
        /// Whether values move too (the pressed key is on a scalar curve).
        vertical: bool,
    },
    /// Moving a Bézier handle.
    Handle {
        /// The line (index into [`CurveEditorState::lines`]).
        line: usize,
        /// The key the handle belongs to.
        key: KeyRef,
        /// Which of its handles.
        side: Side,
        /// Where the pointer is (plot coordinates).
        current: PlotPoint,
    },
    /// A selection box.
    Box {
        /// The corner where the pointer was pressed.
        start: PlotPoint,
        /// The opposite corner.
        current: PlotPoint,
    },
}

impl Drag {
    /// The (time, display value) offset a key drag moves the selection by: time snapped to
    /// frames when `snap_to_frames`, values only when vertical and not `normalized`; zero for
    /// other gestures.
    pub fn key_offset(&self, frame_rate: f64, snap_to_frames: bool, normalized: bool) -> [f64; 2] {
        let Drag::Keys {
            start,
            current,
            vertical,
        } = *self
        else {
            return [0.0, 0.0];
        };
        let dt = snap(current.x - start.x, frame_rate, snap_to_frames);
        let dv = if vertical && !normalized {
            current.y - start.y
        } else {
            0.0
        };
        [dt, dv]
    }

    /// Follows the pointer to `p`.
    fn move_to(&mut self, p: PlotPoint) {
        match self {
            Drag::Keys { current, .. }
            | Drag::Handle { current, .. }
            | Drag::Box { current, .. } => *current = p,
        }
    }
}

/// `dt` rounded to whole frames when `on`.
fn snap(dt: f64, frame_rate: f64, on: bool) -> f64 {
    if on {
        (dt * frame_rate).round() / frame_rate
    } else {
        dt
    }
}

/// The time of a drawn key in its channel (where it was drawn if the key is gone).
fn key_time(clip: &Clip, k: &DrawnKey) -> f64 {
    clip.channel_times(k.key.channel)
        .get(k.key.index)
        .copied()
        .unwrap_or(k.at[0])
}

/// One frame's pointer input on the plot (a job: fill the fields, then [`PlotInput::run`]).
#[derive(Copy, Clone, Debug)]
pub struct PlotInput<'a> {
    /// The document.
    pub doc: &'a Document,
    /// Its clip.
    pub clip: &'a Clip,
    /// The plot's response.
    pub response: &'a egui::Response,
    /// What the pointer is over.
    pub hit: Option<Hit>,
    /// The pointer in plot coordinates.
    pub pointer: Option<PlotPoint>,
    /// Whether Shift is held.
    pub shift: bool,
    /// Whether Ctrl (⌘) is held.
    pub command: bool,
}

impl PlotInput<'_> {
    /// Presses, drags and releases: updates the selection and the gesture, pushes the edits.
    pub fn run(&self, state: &mut CurveEditorState, out: &mut Vec<EditCommand>) {
        if self.response.drag_started()
            && let Some(p) = self.pointer
        {
            state.drag = self.start_drag(state, p);
        }
        if let (Some(p), Some(drag)) = (self.pointer, state.drag.as_mut()) {
            drag.move_to(p);
        }
        if self.response.drag_stopped()
            && let Some(drag) = state.drag.take()
        {
            self.finish_drag(state, drag, out);
        }
        if self.response.clicked() {
            self.click(state);
        }
    }

    /// The gesture a press at `p` starts (selecting the pressed key).
    fn start_drag(&self, state: &mut CurveEditorState, p: PlotPoint) -> Option<Drag> {
        match self.hit {
            Some(Hit::Key(i)) => state.drawn_keys.get(i).copied().map(|k| {
                let time = key_time(self.clip, &k);
                if !selection_contains(&state.selected, k.key.channel, time) {
                    if !self.shift {
                        state.selected.clear();
                    }
                    state.selected.push((k.key.channel, time));
                }
                Drag::Keys {
                    start: p,
                    current: p,
                    vertical: matches!(state.lines.get(k.line), Some((Plotted::Scalar(_), _))),
                }
            }),
            Some(Hit::Handle { line, key, side }) => Some(Drag::Handle {
                line,
                key,
                side,
                current: p,
            }),
            None if self.command => Some(Drag::Box {
                start: p,
                current: p,
            }),
            None => None,
        }
    }

    /// A click: selects the key under the pointer (Shift toggles it), or clears the selection.
    fn click(&self, state: &mut CurveEditorState) {
        let clicked = match self.hit {
            Some(Hit::Key(i)) => state.drawn_keys.get(i).copied(),
            _ => None,
        };
        match clicked {
            Some(k) => {
                let time = key_time(self.clip, &k);
                if self.shift {
                    if let Some(pos) = state
                        .selected
                        .iter()
                        .position(|(c, t)| *c == k.key.channel && (t - time).abs() < 1e-9)
                    {
                        state.selected.remove(pos);
                    } else {
                        state.selected.push((k.key.channel, time));
                    }
                } else {
                    state.selected = vec![(k.key.channel, time)];
                }
            }
            None if !self.shift => state.selected.clear(),
            None => {}
        }
    }

    /// The edits (or selection) a released gesture makes.
    fn finish_drag(&self, state: &mut CurveEditorState, drag: Drag, out: &mut Vec<EditCommand>) {
        match drag {
            Drag::Keys { .. } => {
                let offset =
                    drag.key_offset(self.clip.frame_rate, state.snap_to_frames, state.normalize);
                self.finish_key_drag(state, offset, out);
            }
            Drag::Handle {
                line,
                key,
                side,
                current,
            } => {
                let Some(&(Plotted::Scalar(d), _)) = state.lines.get(line) else {
                    return;
                };
                if let Some(handle) = self.handle_at(d, key, current) {
                    out.push(EditCommand::Animation(AnimationEdit::SetHandle {
                        key,
                        side,
                        handle,
                    }));
                }
            }
            Drag::Box { start, current } => self.finish_box(state, start, current),
        }
    }

    /// Moves the selected keys by `[dt, dv]` (display units): one command per unit (angle
    /// curves move by radians, others by their own unit).
    fn finish_key_drag(
        &self,
        state: &mut CurveEditorState,
        [dt, dv_display]: [f64; 2],
        out: &mut Vec<EditCommand>,
    ) {
        if dt == 0.0 && dv_display == 0.0 {
            return;
        }
        let refs = selected_refs(state, self.clip);
        let layout = self.doc.skeleton.layout();
        let (angles, others): (Vec<KeyRef>, Vec<KeyRef>) =
            refs.iter().partition(|k| match k.channel {
                Channel::Curve(d) => layout.dofs()[d].kind.is_angle(),
                Channel::Rotation(_) => false,
            });
        if !angles.is_empty() {
            out.push(EditCommand::Animation(AnimationEdit::MoveKeys {
                keys: angles,
                dt,
                dv: dv_display.to_radians(),
            }));
        }
        if !others.is_empty() {
            out.push(EditCommand::Animation(AnimationEdit::MoveKeys {
                keys: others,
                dt,
                dv: dv_display,
            }));
        }
        for (_, t) in &mut state.selected {
            *t += dt;
        }
    }

    /// The handle of key `key` of coordinate `dof`'s curve reaching to `to` (display units).
    fn handle_at(&self, dof: usize, key: KeyRef, to: PlotPoint) -> Option<Handle> {
        let k = self.clip.curve(dof).and_then(|c| c.keys().get(key.index))?;
        let factor = unit_factor(self.doc, Plotted::Scalar(dof));
        Some(Handle {
            dt: to.x - k.time,
            dv: (to.y / factor) - k.value,
        })
    }

    /// Selects the drawn keys inside the box (added to the selection with Shift).
    fn finish_box(&self, state: &mut CurveEditorState, start: PlotPoint, current: PlotPoint) {
        if !self.shift {
            state.selected.clear();
        }
        let (tx0, tx1) = (start.x.min(current.x), start.x.max(current.x));
        let (vy0, vy1) = (start.y.min(current.y), start.y.max(current.y));
        for k in &state.drawn_keys {
            if (tx0..=tx1).contains(&k.at[0]) && (vy0..=vy1).contains(&k.at[1]) {
                let time = key_time(self.clip, k);
                if !selection_contains(&state.selected, k.key.channel, time) {
                    state.selected.push((k.key.channel, time));
                }
            }
        }
    }
}

/// Takes the "Frame all" shortcut (from the single table) out of this frame's input.
pub fn take_frame_all(ctx: &egui::Context) -> bool {
    let Some(shortcut) = shortcut_for(Command::FrameAll) else {
        return false;
    };
    let mut hit = false;
    ctx.input_mut(|input| {
        input.events.retain(|e| {
            let egui::Event::Key {
                key,
                pressed: true,
                modifiers,
                ..
            } = e
            else {
                return true;
            };
            let m = shortcut.matches(*modifiers, *key);
            hit |= m;
            !m
        });
    });
    hit
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys_drag(dx: f64, dy: f64, vertical: bool) -> Drag {
        Drag::Keys {
            start: PlotPoint::new(1.0, 2.0),
            current: PlotPoint::new(1.0 + dx, 2.0 + dy),
            vertical,
        }
    }

    #[test]
    fn a_key_drag_snaps_time_to_frames_and_moves_values_only_when_vertical() {
        let drag = keys_drag(0.04, 3.0, true);
        assert_eq!(drag.key_offset(30.0, true, false), [1.0 / 30.0, 3.0]);
        assert_eq!(drag.key_offset(30.0, false, false)[0], (1.0 + 0.04) - 1.0);
        assert_eq!(drag.key_offset(30.0, true, true)[1], 0.0, "normalized");
        assert_eq!(
            keys_drag(0.04, 3.0, false).key_offset(30.0, true, false)[1],
            0.0
        );
        let selection = Drag::Box {
            start: PlotPoint::new(0.0, 0.0),
            current: PlotPoint::new(1.0, 1.0),
        };
        assert_eq!(selection.key_offset(30.0, true, false), [0.0, 0.0]);
    }
}
