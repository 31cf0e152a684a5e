//! Undo snapshots: the parts of a document (and its file) one step touched, recorded before and
//! after the step.

use std::path::PathBuf;

use super::bytes::{document_bytes, plant_track_bytes, skeleton_bytes};
use super::command::Scope;
use crate::animation::{Clip, LibraryPose};
use crate::document::Document;
use crate::ik::IkLayer;
use crate::plant_track::PlantTrack;
use crate::skeleton::Skeleton;

/// The parts of an editor state one undo step needs to restore.
#[derive(Clone, Debug, Default)]
pub(super) struct Snapshot {
    pose: Option<Vec<f64>>,
    skeleton: Option<Skeleton>,
    pins: Option<(Vec<usize>, IkLayer)>,
    poses: Option<Vec<LibraryPose>>,
    /// The clip and the current time.
    animation: Option<(Option<Clip>, f64)>,
    document: Option<Box<(Document, Option<PathBuf>)>>,
    plants: Option<PlantTrack>,
}

impl Snapshot {
    /// Records the parts `scope` touches that are not recorded yet. A part is recorded the first
    /// time a command of a step touches it, so it holds its value from before the step.
    pub(super) fn capture(&mut self, doc: &Document, file: &Option<PathBuf>, scope: Scope) {
        if self.document.is_some() {
            return;
        }
        match scope {
            Scope::Pose => {
                if self.pose.is_none() {
                    self.pose = Some(doc.pose.clone());
                }
            }
            Scope::Pins => {
                if self.pins.is_none() {
                    self.pins = Some((doc.pins.clone(), doc.ik_layer.clone()));
                }
            }
            Scope::Library => {
                if self.poses.is_none() {
                    self.poses = Some(doc.poses.clone());
                }
            }
            Scope::Rig | Scope::Animation => {
                if scope == Scope::Rig && self.skeleton.is_none() {
                    self.skeleton = Some(doc.skeleton.clone());
                }
                if self.pose.is_none() {
                    self.pose = Some(doc.pose.clone());
                }
                if self.animation.is_none() && (scope == Scope::Animation || doc.clip.is_some()) {
                    self.animation = Some((doc.clip.clone(), doc.time));
                }
            }
            Scope::Plants => {
                if self.plants.is_none() {
                    self.plants = Some(doc.plant_track.clone());
                }
            }
            Scope::Transient => {}
            Scope::Document => {
                // The parts recorded earlier in this step hold older values than `doc`: fold them
                // in so that the whole-document snapshot is the state from before the step.
                let mut whole = Box::new((doc.clone(), file.clone()));
                self.restore_parts(&mut whole.0);
                *self = Snapshot {
                    document: Some(whole),
                    ..Snapshot::default()
                };
            }
        }
    }

    /// The same parts as `self`, with their current values in `doc` (the "after" of a step).
    pub(super) fn current_parts(&self, doc: &Document, file: &Option<PathBuf>) -> Snapshot {
        if self.document.is_some() {
            return Snapshot {
                document: Some(Box::new((doc.clone(), file.clone()))),
                ..Snapshot::default()
            };
        }
        Snapshot {
            pose: self.pose.as_ref().map(|_| doc.pose.clone()),
            skeleton: self.skeleton.as_ref().map(|_| doc.skeleton.clone()),
            pins: self
                .pins
                .as_ref()
                .map(|_| (doc.pins.clone(), doc.ik_layer.clone())),
            poses: self.poses.as_ref().map(|_| doc.poses.clone()),
            animation: self
                .animation
                .as_ref()
                .map(|_| (doc.clip.clone(), doc.time)),
            document: None,
            plants: self.plants.as_ref().map(|_| doc.plant_track.clone()),
        }
    }

    fn restore_parts(&self, doc: &mut Document) {
        if let Some(skeleton) = &self.skeleton {
            doc.skeleton = skeleton.clone();
        }
        if let Some(pose) = &self.pose {
            doc.pose.clone_from(pose);
        }
        if let Some((pins, layer)) = &self.pins {
            doc.pins.clone_from(pins);
            doc.ik_layer.clone_from(layer);
        }
        if let Some(poses) = &self.poses {
            doc.poses.clone_from(poses);
        }
        if let Some((clip, time)) = &self.animation {
            doc.clip.clone_from(clip);
            doc.time = *time;
        }
        if let Some(plants) = &self.plants {
            doc.plant_track.clone_from(plants);
        }
    }

    /// Writes the recorded parts back.
    pub(super) fn restore(&self, doc: &mut Document, file: &mut Option<PathBuf>) {
        match &self.document {
            Some(whole) => {
                *doc = whole.0.clone();
                *file = whole.1.clone();
            }
            None => self.restore_parts(doc),
        }
    }

    /// An estimate of the heap memory the snapshot holds.
    pub(super) fn bytes(&self) -> usize {
        let f64s = |v: &Option<Vec<f64>>| v.as_ref().map_or(0, |v| v.len() * 8);
        f64s(&self.pose)
            + self.skeleton.as_ref().map_or(0, skeleton_bytes)
            + self
                .pins
                .as_ref()
                .map_or(0, |p| p.0.len() * 8 + p.1.targets.len() * 48)
            + self.poses.as_ref().map_or(0, |p| library_bytes(p))
            + self
                .animation
                .as_ref()
                .and_then(|a| a.0.as_ref())
                .map_or(0, Clip::heap_bytes)
            + self.document.as_ref().map_or(0, |d| document_bytes(&d.0))
            + self.plants.as_ref().map_or(0, plant_track_bytes)
    }
}

/// An estimate of the heap memory of a pose library.
pub(super) fn library_bytes(poses: &[LibraryPose]) -> usize {
    poses
        .iter()
        .map(|p| {
            p.name.len()
                + p.bones
                    .iter()
                    .map(|b| b.bone.len() + b.values.len() * 8 + 48)
                    .sum::<usize>()
        })
        .sum()
}
