//! Copy and paste of keys ([`KeyClipboard`]): the copied keys whole (value, interpolation,
//! handle type and handles; a rotation key's quaternion, interpolation and tangents) with their
//! times relative to the earliest one, pasted at a new time keeping their relative timing
//! ([`super::AnimationEdit::PasteKeys`], one undo step). A pasted key replaces a key of its
//! channel at the same time.

use super::clip::{Channel, Clip, KeyRef};
use super::key::Key;
use super::rotation_track::RotationKey;

/// One copied key.
#[derive(Clone, Debug, PartialEq)]
enum CopiedKey {
    /// A scalar curve's key; its time is relative to the clipboard's earliest key.
    Curve {
        /// The coordinate.
        dof: usize,
        /// The key.
        key: Key,
    },
    /// A rotation track's key; its time is relative to the clipboard's earliest key.
    Rotation {
        /// The track index.
        track: usize,
        /// The track's first coordinate (to check the track is the same one when pasting).
        first_dof: usize,
        /// The key.
        key: RotationKey,
    },
}

/// Keys copied from a clip, their times relative to the earliest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KeyClipboard {
    keys: Vec<CopiedKey>,
}

impl KeyClipboard {
    /// Copies the keys `refs` of `clip` (keys that do not exist are left out; each once).
    pub fn copy(clip: &Clip, refs: &[KeyRef]) -> KeyClipboard {
        let mut refs = refs.to_vec();
        refs.sort();
        refs.dedup();
        let mut keys: Vec<CopiedKey> = refs
            .iter()
            .filter_map(|r| match r.channel {
                Channel::Curve(dof) => Some(CopiedKey::Curve {
                    dof,
                    key: *clip.curve(dof)?.keys().get(r.index)?,
                }),
                Channel::Rotation(track) => {
                    let t = clip.tracks().get(track)?;
                    Some(CopiedKey::Rotation {
                        track,
                        first_dof: t.first_dof,
                        key: *t.track.keys().get(r.index)?,
                    })
                }
            })
            .collect();
        let earliest = keys
            .iter()
            .map(CopiedKey::time)
            .fold(f64::INFINITY, f64::min);
        for k in &mut keys {
            k.set_time(k.time() - earliest);
        }
        KeyClipboard { keys }
    }

    /// How many keys are copied.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether nothing is copied.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// The copied keys' times relative to the earliest (0), seconds.
    pub fn relative_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.keys.iter().map(CopiedKey::time)
    }

    /// A channel of the copied keys that `clip` does not have (the keys came from another
    /// rig), named for the message; `None` when they all fit.
    pub fn missing_channel(&self, clip: &Clip) -> Option<String> {
        self.keys.iter().find_map(|k| match *k {
            CopiedKey::Curve { dof, .. } => clip
                .curve(dof)
                .is_none()
                .then(|| format!("coordinate {dof}")),
            CopiedKey::Rotation {
                track, first_dof, ..
            } => (clip.tracks().get(track).map(|t| t.first_dof) != Some(first_dof))
                .then(|| format!("rotation track {track}")),
        })
    }

    /// The channels and times of the keys [`KeyClipboard::paste_into`] makes at `time`.
    pub fn pasted_at(&self, time: f64) -> impl Iterator<Item = (Channel, f64)> + '_ {
        self.keys.iter().map(move |k| match *k {
            CopiedKey::Curve { dof, key } => (Channel::Curve(dof), time + key.time),
            CopiedKey::Rotation { track, key, .. } => (Channel::Rotation(track), time + key.time),
        })
    }

    /// The coordinates the copied keys drive.
    pub fn dofs(&self) -> Vec<usize> {
        let mut dofs = Vec::new();
        for k in &self.keys {
            match *k {
                CopiedKey::Curve { dof, .. } => dofs.push(dof),
                CopiedKey::Rotation { first_dof, .. } => dofs.extend(first_dof..first_dof + 4),
            }
        }
        dofs.sort_unstable();
        dofs.dedup();
        dofs
    }

    /// Pastes the keys into `clip` with the earliest at `time` (the others keep their offsets),
    /// replacing keys of the same channels at the same times; the clip grows to hold them.
    /// Channels `clip` lacks are skipped (check [`KeyClipboard::missing_channel`] first).
    pub fn paste_into(&self, clip: &mut Clip, time: f64) {
        for k in &self.keys {
            match k {
                CopiedKey::Curve { dof, key } => {
                    if let Some(curve) = clip.curve_mut(*dof) {
                        let mut keys = curve.keys().to_vec();
                        keys.push(Key {
                            time: time + key.time,
                            ..*key
                        });
                        curve.set_keys(keys);
                    }
                }
                CopiedKey::Rotation { track, key, .. } => {
                    if let Some(t) = clip.track_mut(*track) {
                        let mut keys = t.keys().to_vec();
                        keys.push(RotationKey {
                            time: time + key.time,
                            ..*key
                        });
                        t.set_keys(keys);
                    }
                }
            }
        }
        clip.extend_to_keys();
    }
}

impl CopiedKey {
    fn time(&self) -> f64 {
        match self {
            CopiedKey::Curve { key, .. } => key.time,
            CopiedKey::Rotation { key, .. } => key.time,
        }
    }

    fn set_time(&mut self, time: f64) {
        match self {
            CopiedKey::Curve { key, .. } => key.time = time,
            CopiedKey::Rotation { key, .. } => key.time = time,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::animation::{AnimationEdit, HandleType, Interpolation, KeyMode};
    use crate::document::Document;
    use crate::edit::{EditCommand, Editor};
    use crate::joint::Chart;
    use crate::rigs;

    fn key(e: &mut Editor, dofs: &[usize], time: f64, values: &[f64]) {
        for (&d, &v) in dofs.iter().zip(values) {
            e.apply(EditCommand::SetCoordinate {
                dof: d,
                value: v,
                clamp: false,
            })
            .ok();
        }
        let edit = AnimationEdit::InsertKeys {
            time,
            dofs: dofs.to_vec(),
            mode: KeyMode::Exact,
        };
        assert!(e.apply(EditCommand::Animation(edit)).is_ok());
    }

    fn refs_at(clip: &Clip, dofs: &[usize], times: &[f64]) -> Vec<KeyRef> {
        let mut refs = Vec::new();
        for &d in dofs {
            for &t in times {
                refs.extend(clip.key_ref_at(clip.channel_of_dof(d), t));
            }
        }
        refs
    }

    #[test]
    fn pasted_keys_keep_values_interpolation_handles_and_relative_timing_in_one_step() {
        let mut e = Editor::new(Document::new("h", rigs::humanoid()), None);
        let layout = e.document().skeleton.layout();
        let dofs = [
            layout.index("knee_l.angle").unwrap_or(0),
            layout.index("hip.ty").unwrap_or(0),
        ];
        key(&mut e, &dofs, 0.0, &[0.1, 0.9]);
        key(&mut e, &dofs, 0.5, &[0.8, 0.7]);
        key(&mut e, &dofs, 1.0, &[0.2, 0.95]);
        let clip = e.document().clip.clone().unwrap_or_else(|| panic!("keyed"));
        // Constant after the knee's key at 0.5, free handles on the hip's.
        let knee_mid = refs_at(&clip, &dofs[..1], &[0.5]);
        let hip_mid = refs_at(&clip, &dofs[1..], &[0.5]);
        for edit in [
            AnimationEdit::SetInterpolation {
                keys: knee_mid,
                interpolation: Interpolation::Constant,
            },
            AnimationEdit::SetHandleType {
                keys: hip_mid,
                handle_type: HandleType::Free,
            },
        ] {
            assert!(e.apply(EditCommand::Animation(edit)).is_ok());
        }
        let clip = e.document().clip.clone().unwrap_or_else(|| panic!("keyed"));
        let copied = KeyClipboard::copy(&clip, &refs_at(&clip, &dofs, &[0.5, 1.0]));
        assert_eq!(copied.len(), 4);
        let mut times: Vec<f64> = copied.relative_times().collect();
        times.sort_by(f64::total_cmp);
        assert_eq!(times, [0.0, 0.0, 0.5, 0.5]);
        let steps = e.undo_len();
        let paste = AnimationEdit::PasteKeys {
            keys: copied,
            time: 2.0,
        };
        assert_eq!(e.apply(EditCommand::Animation(paste)), Ok(true));
        assert_eq!(e.undo_len(), steps + 1, "one undo step");
        let pasted = e.document().clip.as_ref().unwrap_or_else(|| panic!("clip"));
        assert!(pasted.duration >= 2.5, "the clip grew: {}", pasted.duration);
        for &d in &dofs {
            let (before, after) = (
                clip.curve(d).map(|c| c.keys().to_vec()).unwrap_or_default(),
                pasted
                    .curve(d)
                    .map(|c| c.keys().to_vec())
                    .unwrap_or_default(),
            );
            assert_eq!(after.len(), 5, "3 keys and 2 pasted");
            for (src, dst) in before[1..].iter().zip(&after[3..]) {
                assert!((dst.time - (src.time + 1.5)).abs() < 1e-12);
                assert_eq!(
                    (dst.value, dst.interpolation, dst.handle_type),
                    (src.value, src.interpolation, src.handle_type)
                );
                if src.handle_type == HandleType::Free {
                    assert_eq!((dst.left, dst.right), (src.left, src.right));
                }
            }
            assert_eq!(after[3].interpolation, before[1].interpolation);
        }
        // Pasting over existing keys replaces them (no duplicates).
        let again = KeyClipboard::copy(&clip, &refs_at(&clip, &dofs, &[0.0]));
        let paste = AnimationEdit::PasteKeys {
            keys: again,
            time: 1.0,
        };
        assert!(e.apply(EditCommand::Animation(paste)).is_ok());
        let pasted = e.document().clip.as_ref().unwrap_or_else(|| panic!("clip"));
        let knee = pasted
            .curve(dofs[0])
            .map(|c| c.keys().to_vec())
            .unwrap_or_default();
        assert_eq!(knee.len(), 5);
        assert_eq!(knee[2].value, 0.1, "the key at 1 s took the pasted value");
        assert!(e.undo() && e.undo());
        assert_eq!(e.document().clip.as_ref(), Some(&clip));
    }

    #[test]
    fn rotation_keys_paste_whole_and_other_rigs_are_refused() {
        let humanoid = rigs::humanoid();
        let neck = humanoid.bone_index("neck").unwrap_or(0);
        let rest = humanoid.rest_pose();
        let (skeleton, _) = humanoid
            .with_chart(neck, Chart::Quaternion, &rest)
            .unwrap_or_else(|| panic!("the neck is a ball joint"));
        let mut e = Editor::new(Document::new("h", skeleton), None);
        let w = e.document().skeleton.layout().bone_dofs(neck).start;
        let dofs: Vec<usize> = (w..w + 4).collect();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        key(&mut e, &dofs, 0.0, &[1.0, 0.0, 0.0, 0.0]);
        key(&mut e, &dofs, 0.4, &[s, s, 0.0, 0.0]);
        let clip = e.document().clip.clone().unwrap_or_else(|| panic!("keyed"));
        let refs = refs_at(&clip, &dofs[..1], &[0.4]);
        assert!(matches!(refs[0].channel, Channel::Rotation(_)));
        let copied = KeyClipboard::copy(&clip, &refs);
        assert_eq!(copied.dofs(), dofs);
        let paste = AnimationEdit::PasteKeys {
            keys: copied.clone(),
            time: 1.0,
        };
        assert!(e.apply(EditCommand::Animation(paste)).is_ok());
        let track = &e
            .document()
            .clip
            .as_ref()
            .unwrap_or_else(|| panic!("clip"))
            .tracks()[0];
        assert_eq!(track.track.times(), [0.0, 0.4, 1.0]);
        assert_eq!(
            track.track.keys()[2].rotation,
            track.track.keys()[1].rotation
        );
        // The plain humanoid has no rotation track: refused, nothing changes.
        let mut other = Editor::new(Document::new("h", rigs::humanoid()), None);
        key(&mut other, &[0], 0.0, &[0.5]);
        let before = other.document().clone();
        let paste = AnimationEdit::PasteKeys {
            keys: copied,
            time: 0.0,
        };
        let refused = other.apply(EditCommand::Animation(paste));
        assert!(
            matches!(&refused, Err(err) if err.to_string().contains("rotation track")),
            "{refused:?}"
        );
        assert_eq!(other.document(), &before);
    }
}
