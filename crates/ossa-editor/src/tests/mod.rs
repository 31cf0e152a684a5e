//! The editor's tests, inside the crate so they can reach its internals: `egui_kittest` harnesses
//! that drive the real app by its accessible labels, the viewport renderer on a software GPU, and
//! the panels' states. A module per topic; `ui_support` is what they share.

mod animation_ui;
mod render_offscreen;
mod ui_animated_scale;
mod ui_charts;
mod ui_coordinates;
mod ui_files;
mod ui_keys;
mod ui_lab;
mod ui_large_rig;
mod ui_mocap;
mod ui_panels;
mod ui_perf;
mod ui_posing;
mod ui_posing_gaps;
mod ui_posing_tools;
mod ui_preferences;
mod ui_shortcuts;
mod ui_snapshot;
mod ui_support;
mod ui_traps;
mod ui_view_aids;
mod ui_viewport;
