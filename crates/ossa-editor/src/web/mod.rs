//! The web version's entry point and its page: the editor runs on `<canvas id="ossa-canvas">`,
//! the URL chooses what opens ([`crate::app::launch`]), and `<div id="ossa-status">` always says
//! how it is (see [`Status::line`]); downloads and local storage for the platform module
//! `app::files::web`.

use eframe::egui;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::JsFuture;

use crate::app::OssaApp;
use crate::app::files::web::{reads_in_flight, spawn_read};
use crate::app::launch::{Launch, Status, file_name_of_url, lesson_field, same_server_url};
use crate::app::panels::notifications::Level;

/// The canvas the editor draws on.
const CANVAS_ID: &str = "ossa-canvas";
/// The element that shows the status line.
const STATUS_ID: &str = "ossa-status";

thread_local! {
    /// The running editor (kept for the page's lifetime).
    static RUNNER: std::cell::RefCell<Option<eframe::WebRunner>> = const { std::cell::RefCell::new(None) };
}

/// Starts the editor when the page loads the module.
#[wasm_bindgen(start)]
pub fn start() {
    let launch = launch_from_location();
    set_status(&format!(
        "loading; document: -; coordinates: -; edits: -; pose: -; first-frame-ms: -; lab: -; lesson: {}; error: -",
        launch.lesson_status()
    ));
    wasm_bindgen_futures::spawn_local(run(launch));
}

/// Creates the editor on the canvas; a failure goes to the status.
async fn run(launch: Launch) {
    let Some(canvas) = document()
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        set_status(&format!(
            "failed; error: the page has no <canvas id=\"{CANVAS_ID}\">"
        ));
        return;
    };
    let runner = eframe::WebRunner::new();
    let started = runner
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| Ok(Box::new(WebApp::new(cc, launch)))),
        )
        .await;
    match started {
        Ok(()) => RUNNER.with(|r| *r.borrow_mut() = Some(runner)),
        Err(e) => set_status(&format!(
            "failed; error: cannot start the editor: {}",
            js_text(&e)
        )),
    }
}

/// The launch the page's URL asks for.
fn launch_from_location() -> Launch {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let mut pairs = Vec::new();
    if let Ok(params) = web_sys::UrlSearchParams::new_with_str(&search)
        && let Ok(Some(entries)) = js_sys::try_iter(&params)
    {
        for entry in entries.flatten() {
            let entry = js_sys::Array::from(&entry);
            let text = |i| entry.get(i).as_string().unwrap_or_default();
            pairs.push((text(0), text(1)));
        }
    }
    Launch::from_pairs(pairs.iter().map(|(k, v)| (k.as_str(), v.as_str())))
}

/// The editor with the page around it: the status element kept current.
struct WebApp {
    app: OssaApp,
    launch: Launch,
    /// The status's lesson field ([`lesson_field`]), as last shown.
    lesson: String,
    /// The last error the editor reported (notifications expire; the status keeps it).
    last_error: Option<String>,
    /// What the status shows was built from; rebuilt on change.
    shown: Option<Shown>,
    errors_seen: usize,
    first_frame_ms: Option<f64>,
}

impl WebApp {
    fn new(cc: &eframe::CreationContext<'_>, launch: Launch) -> WebApp {
        let mut app = OssaApp::from_creation_context(cc, launch.config());
        let mut problems: Vec<String> = launch.problem().into_iter().collect();
        if let Some(url) = &launch.file {
            let origin = web_sys::window()
                .and_then(|w| w.location().origin().ok())
                .unwrap_or_default();
            match same_server_url(url, &origin) {
                Ok(url) => spawn_read(async move { Some(fetch(&url).await) }),
                Err(e) => problems.push(e),
            }
        }
        let last_error = (!problems.is_empty()).then(|| problems.join(" and "));
        if let Some(e) = &last_error {
            app.queue(crate::app::command::Command::Notify(
                Level::Error,
                e.clone(),
            ));
        }
        WebApp {
            lesson: String::new(),
            app,
            launch,
            last_error,
            shown: None,
            errors_seen: 0,
            first_frame_ms: None,
        }
    }

    /// The lesson id the shown lesson field names (`ID step N of M`), if any.
    fn shown_lesson_id(&self) -> Option<&str> {
        self.lesson.split_once(" step ").map(|(id, _)| id)
    }

    /// Rewrites the status element when what it shows changed.
    fn update_status(&mut self) {
        if self.first_frame_ms.is_none() {
            self.first_frame_ms = now_ms();
        }
        let notices = self.app.notifications().items();
        let error_count = notices.iter().filter(|n| n.level == Level::Error).count();
        if error_count != self.errors_seen {
            if let Some(last) = notices.iter().rev().find(|n| n.level == Level::Error) {
                self.last_error = Some(last.text.clone());
            }
            self.errors_seen = error_count;
        }
        let loading = self.launch.file.is_some() && reads_in_flight() > 0;
        let lab = self.app.lab();
        let lesson = lab.lesson.run.as_ref().map(|run| {
            let id = run.lesson.id.as_str();
            (id, run.step, run.lesson.steps.len())
        });
        let key = Shown {
            loading,
            revision: self.app.editor().revision(),
            errors: error_count,
            lab: lab.open,
            step: lesson.map(|(_, step, steps)| (step, steps)),
        };
        let same_lesson = lesson.map(|(id, ..)| id) == self.shown_lesson_id();
        if self.shown == Some(key) && same_lesson {
            return;
        }
        self.shown = Some(key);
        self.lesson = lesson_field(lesson);
        let doc = self.app.editor().document();
        let status = Status {
            state: if loading { "loading" } else { "ready" },
            document: &doc.name,
            pose: &doc.pose,
            edits: self.app.editor().revision(),
            first_frame_ms: self.first_frame_ms,
            lab: key.lab,
            lesson: &self.lesson,
            error: self.last_error.as_deref(),
        };
        set_status(&status.line());
    }
}

/// What the status line was last built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Shown {
    /// A `?file` is on its way.
    loading: bool,
    /// The editor's revision.
    revision: u64,
    /// How many error notifications there were.
    errors: usize,
    /// Whether the lab is open.
    lab: bool,
    /// The lesson's shown step and step count.
    step: Option<(usize, usize)>,
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        eframe::App::ui(&mut self.app, ui, frame);
        self.update_status();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::App::save(&mut self.app, storage);
    }
}

/// Fetches `url` (on this server) as a file: its name and bytes, or why not.
async fn fetch(url: &str) -> Result<(String, Vec<u8>), String> {
    let failed = |e: JsValue| format!("?file={url}: {}", js_text(&e));
    let window = web_sys::window().ok_or_else(|| "no window".to_string())?;
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(url))
        .await
        .and_then(JsCast::dyn_into)
        .map_err(failed)?;
    if !response.ok() {
        return Err(format!(
            "?file={url}: the server answered {}",
            response.status()
        ));
    }
    let buffer = JsFuture::from(response.array_buffer().map_err(failed)?)
        .await
        .map_err(failed)?;
    Ok((
        file_name_of_url(url),
        js_sys::Uint8Array::new(&buffer).to_vec(),
    ))
}

/// Offers `bytes` to the user as a download called `name`.
pub fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
    let failed = |e: JsValue| format!("cannot download {name}: {}", js_text(&e));
    let document = document().ok_or_else(|| "no document".to_string())?;
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("application/octet-stream");
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(failed)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(failed)?;
    let link: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(failed)?
        .dyn_into()
        .map_err(|_| "not a link".to_string())?;
    link.set_href(&url);
    link.set_download(name);
    link.click();
    web_sys::Url::revoke_object_url(&url).map_err(failed)
}

/// The page's local storage.
fn storage() -> Option<web_sys::Storage> {
    web_sys::window()?.local_storage().ok()?
}

/// The value stored under `key`, if any.
pub fn storage_get(key: &str) -> Option<String> {
    storage()?.get_item(key).ok()?
}

/// Stores `value` under `key` (fails when storage is off or full).
pub fn storage_set(key: &str, value: &str) -> Result<(), String> {
    let storage = storage().ok_or_else(|| "the browser's storage is not available".to_string())?;
    storage
        .set_item(key, value)
        .map_err(|e| format!("the browser's storage refused it: {}", js_text(&e)))
}

/// Removes `key` from storage.
pub fn storage_remove(key: &str) {
    if let Some(storage) = storage() {
        let _ = storage.remove_item(key);
    }
}

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Milliseconds since the page started.
fn now_ms() -> Option<f64> {
    Some(web_sys::window()?.performance()?.now())
}

/// Writes `text` into the status element.
fn set_status(text: &str) {
    if let Some(element) = document().and_then(|d| d.get_element_by_id(STATUS_ID)) {
        element.set_text_content(Some(text));
    }
}

/// A JavaScript error as text.
fn js_text(value: &JsValue) -> String {
    value
        .as_string()
        .or_else(|| {
            value
                .dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{value:?}"))
}
