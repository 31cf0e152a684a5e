//! Copy and paste of keys (part of [`OssaApp::handle`]): Ctrl+C copies the keys selected in the
//! editor that shows (dope sheet or curve editor) into the app's key clipboard; Ctrl+V pastes
//! them at the current frame as one undo step ([`AnimationEdit::PasteKeys`]).

use eframe::egui;

use super::app::OssaApp;
use super::command::Command;
use super::keys::COPIED_KEYS_TEXT;
use crate::model::animation::{AnimationEdit, Channel, KeyClipboard};
use crate::model::edit::EditCommand;

impl OssaApp {
    /// The key clipboard's commands; hands any other back.
    pub(super) fn handle_clipboard(
        &mut self,
        ctx: &egui::Context,
        command: Command,
    ) -> Result<(), Command> {
        match command {
            Command::CopyKeys => self.copy_keys(ctx),
            Command::PasteKeys => self.paste_keys(),
            other => return Err(other),
        }
        Ok(())
    }

    /// Copies the selected keys (with their values, interpolation and handles).
    fn copy_keys(&mut self, ctx: &egui::Context) {
        let doc = self.workspace.document();
        let Some(clip) = &doc.clip else {
            self.session.status = Some("No keys to copy: the document has no clip".into());
            return;
        };
        let refs = self.panels.animation.selected_keys(doc, clip);
        let copied = KeyClipboard::copy(clip, &refs);
        if copied.is_empty() {
            self.session.status = Some(
                "No keys selected: click a key in the dope sheet or curve editor (Shift-click \
                 adds, drag a box), then Ctrl+C"
                    .into(),
            );
            return;
        }
        let n = copied.len();
        self.panels.animation.key_clipboard = copied;
        ctx.copy_text(COPIED_KEYS_TEXT.into());
        self.session.status = Some(format!(
            "Copied {n} key{} (Ctrl+V pastes them at the current frame)",
            if n == 1 { "" } else { "s" }
        ));
    }

    /// Pastes the copied keys at the current frame.
    fn paste_keys(&mut self) {
        let keys = self.panels.animation.key_clipboard.clone();
        if keys.is_empty() {
            self.session.status =
                Some("Nothing to paste: select keys and press Ctrl+C first".into());
            return;
        }
        let doc = self.workspace.document();
        let time = doc.time;
        let frame = doc.clip.as_ref().map_or(0, |c| c.frame_at(time));
        let n = keys.len();
        let pasted: Vec<(Channel, f64)> = keys.pasted_at(time).collect();
        if self.try_apply(EditCommand::Animation(AnimationEdit::PasteKeys {
            keys,
            time,
        })) {
            // As in Blender, the pasted keys are the selection, ready to be moved.
            let doc = self.workspace.document();
            self.panels.animation.select_keys(doc, &pasted);
            let s = if n == 1 { "" } else { "s" };
            self.session.status = Some(format!("Pasted {n} key{s} at frame {frame}"));
        }
    }
}
