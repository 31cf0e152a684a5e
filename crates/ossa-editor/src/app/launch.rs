//! What the web version opens, from its page's URL (`?rig=NAME`, `?lesson=NAME`, `?file=URL`),
//! and the line the page's status element shows. Pure, so that native tests check it; the
//! browser side is `crate::web`.
//!
//! `?rig=NAME` is the desktop's `ossa builtin:NAME`: the same [`AppConfig::open`]. `?lesson=NAME`
//! opens the rotation lab at that lesson's first step (the desktop's `ossa lab --lesson NAME`).

use super::app::AppConfig;

/// What the page's URL asks the editor to open.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Launch {
    /// `?rig=NAME`: a built-in rig.
    pub rig: Option<String>,
    /// `?lesson=NAME`: a lesson of the rotation lab.
    pub lesson: Option<String>,
    /// `?file=URL`: a file on the same server, fetched once the editor runs.
    pub file: Option<String>,
    /// Parameters the editor does not know (reported in the status).
    pub unknown: Vec<String>,
}

/// The URL parameters [`Launch::from_pairs`] reads.
pub const PARAMETERS: [&str; 3] = ["rig", "lesson", "file"];

impl Launch {
    /// The launch from the URL's decoded `(name, value)` pairs; the last of a repeated name wins,
    /// unknown names are kept for the status.
    pub fn from_pairs<'a>(pairs: impl IntoIterator<Item = (&'a str, &'a str)>) -> Launch {
        let mut launch = Launch::default();
        for (name, value) in pairs {
            let value = Some(value.trim().to_string()).filter(|v| !v.is_empty());
            match name {
                "rig" => launch.rig = value,
                "lesson" => launch.lesson = value,
                "file" => launch.file = value,
                other => launch.unknown.push(other.to_string()),
            }
        }
        launch
    }

    /// What the editor opens at start: the rig as `builtin:NAME` (an unknown rig is the editor's
    /// usual error, and the humanoid); the `file` comes later, fetched.
    pub fn open(&self) -> Option<String> {
        self.rig.as_ref().map(|rig| format!("builtin:{rig}"))
    }

    /// The editor's start-up options for this launch (autosave and dialogs as the platform has
    /// them).
    pub fn config(&self) -> AppConfig {
        AppConfig {
            lab: self.lesson.is_some(),
            lesson: self.lesson.clone(),
            ..AppConfig::for_desktop(self.open())
        }
    }

    /// The status's `lesson` field before the editor runs: `-`, or the lesson asked for.
    pub fn lesson_status(&self) -> String {
        self.lesson.clone().unwrap_or_else(|| "-".into())
    }

    /// Why the URL is partly ignored, if it is.
    pub fn problem(&self) -> Option<String> {
        (!self.unknown.is_empty()).then(|| {
            format!(
                "unknown URL parameter '{}' (known: {})",
                self.unknown.join("', '"),
                PARAMETERS.join(", ")
            )
        })
    }
}

/// The URL to fetch for `?file=URL`: a path on the page's own server (relative, or absolute
/// with the page's `origin`); anything else is refused with the reason.
pub fn same_server_url(url: &str, origin: &str) -> Result<String, String> {
    let has_scheme = url
        .split_once(':')
        .is_some_and(|(scheme, _)| !scheme.is_empty() && !scheme.contains('/'));
    if url.starts_with("//") || (has_scheme && !url.starts_with(&format!("{origin}/"))) {
        return Err(format!(
            "?file={url}: only files on this server ({origin}) can be opened"
        ));
    }
    Ok(url.to_string())
}

/// The file name at the end of `url` (without query or fragment), for the format and the
/// document's name.
pub fn file_name_of_url(url: &str) -> String {
    let path = url.split(['?', '#']).next().unwrap_or(url);
    let name = path.rsplit('/').next().unwrap_or(path);
    if name.is_empty() {
        "untitled".into()
    } else {
        name.into()
    }
}

/// The status's `lesson` field while the editor runs: `ID step N of M` for the running lesson
/// (`step` counts from 0, shown from 1), or `-`.
pub fn lesson_field(step: Option<(&str, usize, usize)>) -> String {
    step.map_or_else(
        || "-".into(),
        |(id, step, steps)| format!("{id} step {} of {steps}", step + 1),
    )
}

/// What the page's status element says, one field after another.
#[derive(Clone, Debug, PartialEq)]
pub struct Status<'a> {
    /// `loading` (a `?file` is on its way), `ready`, or `failed` (the editor could not start).
    pub state: &'a str,
    /// The document's name.
    pub document: &'a str,
    /// Its generalized coordinates.
    pub pose: &'a [f64],
    /// The editor's revision: how many edits were applied (undo counts too).
    pub edits: u64,
    /// Milliseconds from the page's start to the editor's first frame.
    pub first_frame_ms: Option<f64>,
    /// Whether the rotation lab is open.
    pub lab: bool,
    /// [`lesson_field`] (or [`Launch::lesson_status`] before the editor runs).
    pub lesson: &'a str,
    /// The last error the editor reported, if any.
    pub error: Option<&'a str>,
}

impl Status<'_> {
    /// The status line: `STATE; document: NAME; coordinates: N; edits: N; pose: SUM;
    /// first-frame-ms: N; lab: open|closed; lesson: L; error: E`, where `pose` is `Σ|qᵢ|` to 4 decimals (it moves
    /// when any coordinate moves), `-` stands for none, and the error, last, runs to the end of
    /// the line (it may hold `;`).
    pub fn line(&self) -> String {
        let pose: f64 = self.pose.iter().map(|q| q.abs()).sum();
        let first = self
            .first_frame_ms
            .map_or_else(|| "-".to_string(), |ms| format!("{ms:.0}"));
        let error = self
            .error
            .map_or_else(|| "-".into(), |e| e.replace('\n', " "));
        format!(
            "{}; document: {}; coordinates: {}; edits: {}; pose: {pose:.4}; first-frame-ms: {first}; lab: {}; lesson: {}; error: {error}",
            self.state,
            self.document,
            self.pose.len(),
            self.edits,
            if self.lab { "open" } else { "closed" },
            self.lesson,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rig_and_lesson_map_onto_the_desktop_options() {
        let launch = Launch::from_pairs([("rig", "gimbal"), ("lesson", "gimbal-lock")]);
        assert_eq!(launch.open().as_deref(), Some("builtin:gimbal"));
        assert_eq!(launch.config().open.as_deref(), Some("builtin:gimbal"));
        assert_eq!(launch.lesson_status(), "gimbal-lock");
        let config = launch.config();
        assert!(config.lab && config.lesson.as_deref() == Some("gimbal-lock"));
        assert_eq!(launch.problem(), None);
        let plain = Launch::from_pairs([]);
        assert_eq!((plain.open(), plain.lesson_status()), (None, "-".into()));
    }

    #[test]
    fn the_lesson_field_counts_steps_from_one() {
        assert_eq!(
            lesson_field(Some(("gimbal-lock", 0, 5))),
            "gimbal-lock step 1 of 5"
        );
        assert_eq!(
            lesson_field(Some(("gimbal-lock", 1, 5))),
            "gimbal-lock step 2 of 5"
        );
        assert_eq!(lesson_field(None), "-");
    }

    #[test]
    fn empty_repeated_and_unknown_parameters() {
        let launch = Launch::from_pairs([("rig", "arm"), ("rig", "  "), ("zoom", "2"), ("x", "")]);
        assert_eq!(launch.rig, None, "the last one wins, and empty is none");
        assert_eq!(
            launch.problem().as_deref(),
            Some("unknown URL parameter 'zoom', 'x' (known: rig, lesson, file)")
        );
    }

    #[test]
    fn only_files_on_the_same_server_are_fetched() {
        let origin = "http://127.0.0.1:8000";
        for ok in ["rig.ossa", "/data/walk.bvh", "http://127.0.0.1:8000/a.glb"] {
            assert_eq!(same_server_url(ok, origin).as_deref(), Ok(ok));
        }
        for bad in [
            "https://example.com/a.glb",
            "//example.com/a.glb",
            "http://127.0.0.1:8001/a",
            "javascript:alert(1)",
        ] {
            let e = same_server_url(bad, origin).unwrap_err();
            assert!(e.contains("only files on this server"), "{bad}: {e}");
        }
        assert_eq!(file_name_of_url("/d/walk.bvh?v=2#x"), "walk.bvh");
        assert_eq!(file_name_of_url("/d/"), "untitled");
    }

    #[test]
    fn the_status_line_has_every_field_and_the_error_last() {
        let pose = [0.5, -0.25, 0.0];
        let status = Status {
            state: "ready",
            document: "humanoid",
            pose: &pose,
            edits: 3,
            first_frame_ms: Some(812.4),
            lab: false,
            lesson: "-",
            error: Some("x.glb: broken; see line\n2"),
        };
        assert_eq!(
            status.line(),
            "ready; document: humanoid; coordinates: 3; edits: 3; pose: 0.7500; first-frame-ms: 812; lab: closed; lesson: -; error: x.glb: broken; see line 2"
        );
    }
}
