//! The IK layer's and the pose library's commands (called from `command_handling.rs`): holding
//! a limb, Bake IK, and saving, applying and deleting library poses. Each document change is one
//! `EditCommand`, so one undo step.

use super::app::OssaApp;
use super::command::Command;
use super::panels::notifications::Level;
use crate::model::animation::{AnimationEdit, PoseLibraryEdit, bake_ik};
use crate::model::edit::{EditCommand, LayerEdit};
use crate::model::ik::limb_of;

impl OssaApp {
    /// The selected bone and the bones below it (empty without a selection).
    fn selected_subtree(&self) -> Vec<usize> {
        let skeleton = &self.workspace.editor().document().skeleton;
        self.session
            .selection
            .filter(|&b| b < skeleton.len())
            .map(|b| skeleton.subtree(b).collect())
            .unwrap_or_default()
    }

    /// The IK layer's and the pose library's commands; hands any other back.
    pub(super) fn handle_posing(&mut self, command: Command) -> Result<(), Command> {
        match command {
            Command::HoldSelectedLimb => self.hold_selected_limb(),
            Command::BakeIk { first, last } => self.bake(first, last),
            Command::TogglePoseLibrary => self.panels.pose_library.open ^= true,
            Command::SavePose {
                name,
                selected_only,
            } => {
                let bones = if selected_only {
                    self.selected_subtree()
                } else {
                    Vec::new()
                };
                let status = format!("Saved pose '{name}'");
                self.apply(EditCommand::PoseLibrary(PoseLibraryEdit::Save {
                    name,
                    bones,
                }));
                self.session.status = Some(status);
            }
            Command::ApplyPose {
                name,
                factor,
                mirrored,
                selected_only,
            } => {
                let bones = if selected_only {
                    self.selected_subtree()
                } else {
                    Vec::new()
                };
                self.apply(EditCommand::PoseLibrary(PoseLibraryEdit::Apply {
                    name,
                    bones,
                    factor,
                    mirrored,
                }));
            }
            Command::DeletePose(name) => {
                self.apply(EditCommand::PoseLibrary(PoseLibraryEdit::Delete { name }));
            }
            other => return Err(other),
        }
        Ok(())
    }

    /// Holds the selected bone's limb end where it is, with the limb's placed pole.
    fn hold_selected_limb(&mut self) {
        let Some(bone) = self.session.selection else {
            return;
        };
        let doc = self.workspace.editor().document();
        let pole = limb_of(&doc.skeleton, bone).and_then(|l| doc.ik_layer.pole(l.end));
        self.apply(EditCommand::IkLayer(LayerEdit::HoldLimb { bone, pole }));
    }

    /// Bakes the IK layer into keys over `first..=last` (one undo step) and says what it wrote.
    fn bake(&mut self, first: Option<i64>, last: Option<i64>) {
        let editor = self.workspace.editor();
        match bake_ik(editor.document(), editor.pose_under_layer(), first, last) {
            Ok((clip, report)) => {
                self.apply(EditCommand::Animation(AnimationEdit::SetClip {
                    clip: Some(Box::new(clip)),
                    label: "Bake IK".into(),
                }));
                self.session.status = Some(report.status());
            }
            Err(e) => self.notify(Level::Warning, e.to_string()),
        }
    }
}
