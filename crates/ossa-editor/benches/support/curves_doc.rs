//! The curve editor's benchmark document, shared by `benches/curves.rs` and `tests/ui_perf.rs`:
//! 113 curves of 30 keys each, like the Fox's clip — a free root (3 translation curves and a
//! rotation track shown as 3 Euler lines), 35 ball joints on the quaternion chart (105 Euler
//! lines) and 2 hinges (2 angle curves).

use glam::{DQuat, Vec3};
use ossa_model::animation::{Clip, KeyMode, RotationTrack};
use ossa_model::document::Document;
use ossa_model::joint::{Chart, Joint};
use ossa_model::skeleton::{Bone, Skeleton};

/// Curves in the document's clip (as the curve editor plots them).
pub const CURVES: usize = 113;
/// Keys per curve.
pub const KEYS: usize = 30;

/// The document (nothing selected: the curve editor shows every curve).
pub fn curves_document() -> Document {
    let mut bones = vec![Bone::new(
        "root",
        None,
        Vec3::Y,
        Joint::Free {
            chart: Chart::Quaternion,
        },
    )];
    for i in 0..37usize {
        let joint = if i < 35 {
            Joint::Ball {
                chart: Chart::Quaternion,
                limits: Default::default(),
            }
        } else {
            Joint::Hinge {
                axis: [1.0, 0.0, 0.0],
                limit: None,
            }
        };
        bones.push(Bone::new(&format!("b{i}"), Some(i), Vec3::Y, joint));
    }
    let skeleton = Skeleton::new(bones).unwrap_or_else(|e| panic!("{e}"));
    let mut doc = Document::new("curves", skeleton);
    let mut clip = Clip::new("curves", &doc.skeleton);
    let layout = doc.skeleton.layout();
    let all: Vec<usize> = (0..layout.len()).collect();
    for k in 0..KEYS {
        let t = k as f64 / 30.0;
        let mut pose = doc.pose.clone();
        for b in 0..doc.skeleton.len() {
            let dofs = layout.bone_dofs(b);
            let phase = 0.3 * b as f64 + 0.7 * t * std::f64::consts::TAU;
            match dofs.len() {
                1 => pose[dofs.start] = 0.5 * phase.sin(),
                4 => {
                    let q = DQuat::from_euler(
                        glam::EulerRot::XYZ,
                        0.4 * phase.sin(),
                        0.3 * phase.cos(),
                        0.2 * (2.0 * phase).sin(),
                    );
                    pose[dofs.clone()].copy_from_slice(&[q.w, q.x, q.y, q.z]);
                }
                7 => {
                    pose[dofs.start] = 0.1 * phase.sin();
                    pose[dofs.start + 1] = 1.0 + 0.05 * phase.cos();
                    pose[dofs.start + 2] = 0.2 * t;
                }
                _ => {}
            }
        }
        clip.key_pose(&doc.skeleton, &pose, t, &all, KeyMode::Nearest);
    }
    clip.extend_to_keys();
    doc.clip = Some(clip);
    doc
}

/// What changes between two frames of the editing benchmarks.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Edit {
    /// Nothing (hovering, playing).
    None,
    /// One key of one rotation track turns (a key dragged and released): three lines change.
    OneTrack,
    /// One key of every rotation track turns (the worst case: every curve changes).
    EveryTrack,
}

/// Applies `edit` for frame `frame`; returns whether the document changed.
pub fn apply_edit(doc: &mut Document, edit: Edit, frame: u64) -> bool {
    let Some(clip) = doc.clip.as_mut() else {
        return false;
    };
    let tracks = clip.tracks().len();
    let changed: Vec<usize> = match edit {
        Edit::None => return false,
        Edit::OneTrack => vec![frame as usize % tracks],
        Edit::EveryTrack => (0..tracks).collect(),
    };
    let key = frame as usize % KEYS;
    let turn = DQuat::from_rotation_x(if frame.is_multiple_of(2) { 0.01 } else { -0.01 });
    for t in changed {
        let track = clip.track_mut(t).unwrap_or_else(|| panic!("track {t}"));
        let mut keys = track.keys().to_vec();
        let [w, x, y, z] = keys[key].rotation;
        let q = turn * DQuat::from_xyzw(x, y, z, w);
        keys[key].rotation = [q.w, q.x, q.y, q.z];
        *track = RotationTrack::from_keys(keys).unwrap_or_else(|e| panic!("{e}"));
    }
    true
}
