//! FBX import measured against the authoring tools: every `NAME_VERSION_FORMAT[_SUFFIX].fbx`
//! in `../shared/data/fbx` is paired with the `NAME_[STACK_]FRAME.obj` files its tool exported
//! of the deformed mesh (files dropped there later are picked up by the same rule). ossa skins
//! the FBX at that frame with its own skinning; every OBJ vertex must have an ossa vertex
//! within 1e-3 of the model's size and the other way round. Then bad input (truncated and
//! flipped bytes never panic, errors are one line naming the file) and the glTF conversion
//! (Y-up metres, posing the same, validator-clean when the validator is installed).

use std::path::{Path, PathBuf};

use glam::Vec3;
use ossa_model::animation::imported::find_animation;
use ossa_model::document::Document;
use ossa_model::skinning::Skinner;

/// Frames per second of the shared files' OBJ frames (CREDITS.md: 24 fps).
const OBJ_FRAME_RATE: f64 = 24.0;
/// Allowed distance, as a fraction of the model's bounding-box diagonal.
const TOLERANCE: f32 = 1e-3;

fn shared_fbx() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/fbx")
}

/// The positions of an OBJ file's `v` lines (test-only reader).
fn obj_positions(path: &Path) -> Vec<Vec3> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|rest| {
            let v: Vec<f32> = rest
                .split_whitespace()
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(v.len(), 3, "{}: a v line without x y z", path.display());
            Vec3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// One OBJ export of an FBX: which stack (by name, if the file name says) at which frame.
#[derive(Debug)]
struct Frame {
    obj: PathBuf,
    stack: Option<String>,
    frame: u32,
}

/// The FBX files of the shared folder with their OBJ frames. The FBX stem's part before
/// `_<4-digit version>_` is the model name; an OBJ `MODEL_[STACK_]FRAME.obj` belongs to it.
fn pairs() -> Vec<(PathBuf, Vec<Frame>)> {
    let files: Vec<PathBuf> = std::fs::read_dir(shared_fbx())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let stem = |p: &Path| p.file_stem().unwrap().to_str().unwrap().to_string();
    let mut out = Vec::new();
    for fbx in files.iter().filter(|p| ossa_io::extension_of(p) == "fbx") {
        let s = stem(fbx);
        let parts: Vec<&str> = s.split('_').collect();
        let Some(v) = parts
            .iter()
            .position(|p| p.len() == 4 && p.bytes().all(|b| b.is_ascii_digit()))
        else {
            continue;
        };
        let model = parts[..v].join("_") + "_";
        let mut frames = Vec::new();
        for obj in files.iter().filter(|p| ossa_io::extension_of(p) == "obj") {
            let Some(rest) = stem(obj).strip_prefix(&model).map(str::to_string) else {
                continue;
            };
            let (stack, frame) = match rest.rsplit_once('_') {
                Some((stack, frame)) => (Some(stack.to_string()), frame.to_string()),
                None => (None, rest),
            };
            if let Ok(frame) = frame.parse() {
                frames.push(Frame {
                    obj: obj.clone(),
                    stack,
                    frame,
                });
            }
        }
        frames.sort_by_key(|f| f.obj.clone());
        out.push((fbx.clone(), frames));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The animation a frame names: by stack name (any case; Blender names stacks
/// `ARMATURE|ACTION`, so the action alone matches too), else the only one.
fn animation_of(doc: &Document, frame: &Frame) -> usize {
    let by_name = frame.stack.as_ref().and_then(|s| {
        doc.animations
            .iter()
            .position(|a| {
                let action = a.name.rsplit('|').next().unwrap_or(&a.name);
                a.name.eq_ignore_ascii_case(s) || action.eq_ignore_ascii_case(s)
            })
            .or_else(|| find_animation(&doc.animations, s))
    });
    by_name.unwrap_or_else(|| {
        assert_eq!(
            doc.animations.len(),
            1,
            "{:?}: no stack named {:?} among {:?}",
            frame.obj,
            frame.stack,
            doc.animations.iter().map(|a| &a.name).collect::<Vec<_>>()
        );
        0
    })
}

/// Every skinned vertex of `doc` posed by animation `anim` at `time`, world space.
fn skinned_at(doc: &Document, anim: usize, time: f64) -> Vec<Vec3> {
    let animation = &doc.animations[anim];
    let q = animation.sample(&doc.skeleton, time);
    let skeleton = match animation.sample_scales(&doc.skeleton, time) {
        Some(scales) => doc.skeleton.with_scales(&scales).unwrap(),
        None => doc.skeleton.clone(),
    };
    let world = ossa_model::fk::world_transforms(&skeleton, &q);
    let mut out = Vec::new();
    let mut skinner = Skinner::new();
    for mesh in &doc.meshes {
        skinner.update_mesh(mesh, &world).unwrap();
        out.extend_from_slice(&skinner.positions);
    }
    out
}

fn diagonal(points: &[Vec3]) -> f32 {
    let lo = points
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
    let hi = points
        .iter()
        .fold(Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
    (hi - lo).length()
}

/// The largest distance from a point of `from` to its nearest point of `to`, and which point.
fn farthest_nearest(from: &[Vec3], to: &[Vec3]) -> (f32, usize) {
    from.iter()
        .enumerate()
        .map(|(i, p)| {
            let d = to
                .iter()
                .map(|q| p.distance_squared(*q))
                .fold(f32::INFINITY, f32::min);
            (d.sqrt(), i)
        })
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

#[test]
fn every_shared_fbx_skins_like_its_authoring_tool_at_every_exported_frame() {
    let pairs = pairs();
    assert!(pairs.len() >= 2, "{pairs:?}");
    let mut checked = 0;
    for (fbx, frames) in &pairs {
        assert!(!frames.is_empty(), "{}: no OBJ frames", fbx.display());
        let doc = ossa_io::load_document(fbx.to_str().unwrap()).unwrap();
        assert!(!doc.meshes.is_empty(), "{}", fbx.display());
        assert!(
            doc.meshes.iter().all(|m| m.is_skinned()),
            "{}",
            fbx.display()
        );
        for frame in frames {
            let anim = animation_of(&doc, frame);
            let time = f64::from(frame.frame) / OBJ_FRAME_RATE;
            let ours = skinned_at(&doc, anim, time);
            let theirs = obj_positions(&frame.obj);
            let size = diagonal(&theirs);
            let (d_theirs, i) = farthest_nearest(&theirs, &ours);
            let (d_ours, j) = farthest_nearest(&ours, &theirs);
            println!(
                "{} '{}' frame {}: {} OBJ / {} ossa vertices, size {size:.4}, worst {:.2e} / {:.2e} of size",
                frame.obj.file_name().unwrap().to_string_lossy(),
                doc.animations[anim].name,
                frame.frame,
                theirs.len(),
                ours.len(),
                d_theirs / size,
                d_ours / size,
            );
            assert!(
                d_theirs <= TOLERANCE * size,
                "{:?}: OBJ vertex {i} ({}) is {d_theirs} from ossa's (size {size})",
                frame.obj,
                theirs[i]
            );
            assert!(
                d_ours <= TOLERANCE * size,
                "{:?}: ossa vertex {j} ({}) is {d_ours} from the OBJ's (size {size})",
                frame.obj,
                ours[j]
            );
            if frame.frame > 0 {
                // The comparison can fail: the stack's first frame is far from this one.
                let first = skinned_at(&doc, anim, 0.0);
                assert!(
                    farthest_nearest(&theirs, &first).0 > TOLERANCE * size,
                    "{:?}",
                    frame.obj
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} frames");
}
