//! Native open/save dialogs (rfd, on a worker thread so the window keeps drawing), and when no
//! dialog can be shown, the answer that the path field must stand in.

use eframe::egui;

use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::time::{Duration, Instant};

use super::DialogOutcome;
use crate::app::panels::path_prompt::PathPurpose;

/// A dialog that answers "no file" faster than this most likely could not be shown at all
/// (no portal, no zenity): a person cannot cancel a dialog that fast.
const DIALOG_FAILED_WITHIN: Duration = Duration::from_millis(250);

/// What the dialog thread sends back: the picked path (if any) and how long the dialog was open.
type DialogAnswer = (Option<PathBuf>, Duration);

/// Native file dialogs run on a worker thread, one at a time.
#[derive(Debug)]
pub struct FileDialogs {
    native: bool,
    pending: Option<(PathPurpose, Receiver<DialogAnswer>)>,
}

/// Whether native dialogs can plausibly be shown: a display server is there, a desktop portal
/// (a D-Bus session) or zenity can draw the dialog, and `OSSA_NO_NATIVE_DIALOGS` is not set.
pub fn native_dialogs_available() -> bool {
    let env = |name: &str| std::env::var_os(name).is_some_and(|v| !v.is_empty());
    let has_display = env("WAYLAND_DISPLAY") || env("DISPLAY");
    let has_backend = env("DBUS_SESSION_BUS_ADDRESS") || on_path("zenity");
    has_display && has_backend && !env("OSSA_NO_NATIVE_DIALOGS")
}

/// Whether an executable called `program` is on `PATH`.
fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

impl FileDialogs {
    /// Dialogs; with `native` false every request falls back to the path field at once.
    pub fn new(native: bool) -> FileDialogs {
        FileDialogs {
            native,
            pending: None,
        }
    }

    /// Opens a dialog for `purpose` starting in `directory`; returns `Unavailable` at once when
    /// native dialogs are off. `ctx` is repainted when the dialog answers.
    pub fn request(
        &mut self,
        purpose: PathPurpose,
        directory: Option<PathBuf>,
        file_name: &str,
        ctx: &egui::Context,
    ) -> Option<DialogOutcome> {
        if !self.native {
            return Some(DialogOutcome::Unavailable(purpose));
        }
        if self.pending.is_some() {
            return None;
        }
        let (tx, rx) = channel();
        let ctx = ctx.clone();
        let file_name = file_name.to_string();
        let spawned = std::thread::Builder::new()
            .name("ossa-file-dialog".into())
            .spawn(move || {
                let started = Instant::now();
                let mut dialog = match purpose {
                    PathPurpose::Export => rfd::FileDialog::new()
                        .add_filter("glTF binary", &["glb"])
                        .add_filter("glTF", &["gltf"])
                        .add_filter("BVH motion", &["bvh"]),
                    _ => rfd::FileDialog::new().add_filter("ossa project", &["ossa", "json"]),
                };
                if let Some(dir) = directory {
                    dialog = dialog.set_directory(dir);
                }
                let picked = match purpose {
                    PathPurpose::Open => dialog.add_filter("all files", &["*"]).pick_file(),
                    PathPurpose::SaveAs | PathPurpose::Export => {
                        dialog.set_file_name(file_name).save_file()
                    }
                };
                let _ = tx.send((picked, started.elapsed()));
                ctx.request_repaint();
            });
        match spawned {
            Ok(_) => {
                self.pending = Some((purpose, rx));
                None
            }
            Err(_) => Some(DialogOutcome::Unavailable(purpose)),
        }
    }

    /// The dialog's answer, once it has one.
    pub fn poll(&mut self) -> Option<DialogOutcome> {
        let (purpose, rx) = self.pending.as_ref()?;
        let purpose = *purpose;
        let outcome = match rx.try_recv() {
            Ok((Some(path), _)) => DialogOutcome::Picked(purpose, path),
            Ok((None, elapsed)) if elapsed < DIALOG_FAILED_WITHIN => {
                self.native = false;
                DialogOutcome::Unavailable(purpose)
            }
            Ok((None, _)) => DialogOutcome::Cancelled,
            Err(TryRecvError::Empty) => return None,
            Err(TryRecvError::Disconnected) => DialogOutcome::Unavailable(purpose),
        };
        self.pending = None;
        Some(outcome)
    }
}
