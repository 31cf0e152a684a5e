//! The browser's side of [`super`]: no file system, so files arrive as bytes (the browser's file
//! picker through rfd's async dialog, files dropped onto the page, `?file=URL`), saving and
//! export download a file, and the autosave lives in the page's local storage.
//!
//! Reads finish later, in a JavaScript task: they land in the inbox, which
//! [`FileDialogs::poll`] empties into the frame's commands, one file per frame.

use eframe::egui;

use std::cell::{Cell, RefCell};
use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::autosave::source_path;
use super::{DialogOutcome, Recovery};
use crate::app::panels::path_prompt::PathPurpose;
use crate::io::{self, IoError};
use crate::model::clock::SystemTime;
use crate::model::document::Document;

/// The note above the path field, which names the file to download.
pub const PATH_PROMPT_NOTE: &str =
    "The browser downloads the file: type its name (.ossa to save; .glb, .gltf or .bvh to export).";

/// Files larger than this are refused (a browser tab's memory is the limit, not the format).
const MAX_FILE_BYTES: usize = 512 << 20;

thread_local! {
    /// Reads that finished and wait for the next frame.
    static INBOX: RefCell<VecDeque<DialogOutcome>> = const { RefCell::new(VecDeque::new()) };
    /// Reads still running (the page's status says "loading" while the first file is on its way).
    static IN_FLIGHT: Cell<usize> = const { Cell::new(0) };
    /// The context to wake when a read finishes (set by the first frame).
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// Reads still running.
pub fn reads_in_flight() -> usize {
    IN_FLIGHT.with(Cell::get)
}

/// Runs `read` in the browser's event loop; its answer (a file's name and bytes, or why not)
/// arrives in the inbox and wakes the editor.
pub fn spawn_read(read: impl Future<Output = Option<Result<(String, Vec<u8>), String>>> + 'static) {
    IN_FLIGHT.with(|n| n.set(n.get() + 1));
    wasm_bindgen_futures::spawn_local(async move {
        let outcome = match read.await {
            Some(Ok((name, bytes))) if bytes.len() > MAX_FILE_BYTES => {
                Some(DialogOutcome::Failed(format!(
                    "{name}: {} MB is more than the web version opens",
                    bytes.len() >> 20
                )))
            }
            Some(Ok((name, bytes))) => Some(DialogOutcome::Loaded(name, Arc::from(bytes))),
            Some(Err(message)) => Some(DialogOutcome::Failed(message)),
            None => None,
        };
        IN_FLIGHT.with(|n| n.set(n.get().saturating_sub(1)));
        if let Some(outcome) = outcome {
            INBOX.with(|inbox| inbox.borrow_mut().push_back(outcome));
        }
        CONTEXT.with(|c| c.borrow().as_ref().map(egui::Context::request_repaint));
    });
}

/// The browser's dialogs: Open is the file picker; Save as and Export ask for the name of the
/// file to download in the path field.
#[derive(Debug, Default)]
pub struct FileDialogs {}

/// The browser always has its file picker.
pub fn native_dialogs_available() -> bool {
    true
}

impl FileDialogs {
    /// The browser's dialogs (`native` is the desktop's question; the picker is always there).
    pub fn new(_native: bool) -> FileDialogs {
        FileDialogs {}
    }

    /// Open: the file picker, answered later through [`FileDialogs::poll`]. Save as, Export: the
    /// path field, for the name of the download.
    pub fn request(
        &mut self,
        purpose: PathPurpose,
        _directory: Option<PathBuf>,
        _file_name: &str,
        ctx: &egui::Context,
    ) -> Option<DialogOutcome> {
        remember(ctx);
        if purpose != PathPurpose::Open {
            return Some(DialogOutcome::Unavailable(purpose));
        }
        spawn_read(async {
            let picked = rfd::AsyncFileDialog::new()
                .add_filter("ossa, glTF, BVH", &["ossa", "json", "glb", "gltf", "bvh"])
                .pick_file()
                .await?;
            Some(Ok((picked.file_name(), picked.read().await)))
        });
        None
    }

    /// The next file that arrived (picked, dropped or fetched), or the next failed read.
    pub fn poll(&mut self) -> Option<DialogOutcome> {
        INBOX.with(|inbox| inbox.borrow_mut().pop_front())
    }
}

/// Keeps `ctx` to wake it when a read finishes.
fn remember(ctx: &egui::Context) {
    CONTEXT.with(|c| {
        if c.borrow().is_none() {
            *c.borrow_mut() = Some(ctx.clone());
        }
    });
}

/// Files dropped onto the page this frame: their reads start (they open when they arrive); no
/// paths, the browser gives none.
pub fn dropped_paths(ctx: &egui::Context) -> Vec<PathBuf> {
    remember(ctx);
    let dropped = ctx.input(|i| i.raw.dropped_files.clone());
    for file in dropped {
        spawn_read(async move {
            let name = file.path().display().to_string();
            Some(
                file.bytes_async()
                    .await
                    .map(|bytes| (name.clone(), bytes))
                    .map_err(|e| format!("{name}: {e}")),
            )
        });
    }
    Vec::new()
}

/// The autosave's key in local storage.
pub fn default_autosave_path() -> Option<PathBuf> {
    Some(PathBuf::from("ossa-autosave.ossa"))
}

/// Saves `doc` as a project: downloads it as `path`'s file name.
pub fn save_project(doc: &Document, path: &Path) -> Result<(), IoError> {
    crate::web::download(&file_name(path), io::project::to_string(doc).as_bytes())
        .map_err(|e| IoError::new(path.display().to_string(), e))
}

/// Exports `doc` as glTF or BVH by `path`'s extension: downloads it.
pub fn export(doc: &Document, path: &Path) -> Result<(), IoError> {
    let name = file_name(path);
    let bytes = io::export_bytes(doc, &name)?;
    crate::web::download(&name, &bytes).map_err(|e| IoError::new(name, e))
}

/// The last part of `path` (a download has a name, not a folder).
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "untitled.ossa".into())
}

/// The local-storage key of the autosave at `path`, or of what is kept beside it (`part`).
fn key(path: &Path, part: &str) -> String {
    format!("ossa/{}{part}", path.display())
}

/// Writes the autosave to local storage: the project, the path of its own file, the time.
pub(super) fn write_autosave(path: &Path, doc: &Document, source: &str) -> Result<(), IoError> {
    let err = |e: String| IoError::new(key(path, ""), e);
    let millis = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map(|d| d.as_millis())
        .unwrap_or(0);
    crate::web::storage_set(&key(&source_path(path), ""), source).map_err(err)?;
    crate::web::storage_set(&key(path, ".written"), &millis.to_string()).map_err(err)?;
    crate::web::storage_set(&key(path, ""), &io::project::to_string(doc)).map_err(err)
}

/// Removes the autosave from local storage.
pub(super) fn remove_autosave(path: &Path) {
    for k in [
        key(path, ""),
        key(path, ".written"),
        key(&source_path(path), ""),
    ] {
        crate::web::storage_remove(&k);
    }
}

/// The autosave in local storage, if there is one.
pub(super) fn find_autosave(path: &Path) -> Option<Result<Recovery, IoError>> {
    let text = crate::web::storage_get(&key(path, ""))?;
    let written = crate::web::storage_get(&key(path, ".written"))
        .and_then(|m| m.parse::<u64>().ok())
        .map(|m| SystemTime::UNIX_EPOCH + std::time::Duration::from_millis(m));
    let file = crate::web::storage_get(&key(&source_path(path), ""))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .map(PathBuf::from);
    Some(
        io::project::parse(&text, "the autosave").map(|document| Recovery {
            document,
            file,
            written,
        }),
    )
}
