//! A project file keeps a reference to where its meshes come from (a built-in body or a glTF
//! file), and loading it brings the meshes, their skinning methods and the imported animations
//! back; a reference that no longer resolves opens the project with a warning, not an error.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::path::{Path, PathBuf};

use ossa_io::{self as io, project};
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::skinning::{Skinner, SkinningMethod};

/// A fresh, empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-meshes-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

fn shared_fox() -> PathBuf {
    std::path::PathBuf::from(ossa_test_support::shared_data("gltf/Fox.glb"))
}

fn load(spec: &Path) -> Document {
    io::load_document(&spec.display().to_string())
        .unwrap_or_else(|e| panic!("{}: {e}", spec.display()))
}

/// The skinned positions of every mesh of `doc` in its current pose.
fn skinned(doc: &Document) -> Vec<Vec<glam::Vec3>> {
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    doc.meshes
        .iter()
        .map(|m| {
            let mut s = Skinner::new();
            s.update_mesh(m, &world).expect("skins");
            s.positions
        })
        .collect()
}

/// The `meshes` object of the project file at `path`.
fn meshes_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let json: serde_json::Value = serde_json::from_str(&text).expect("project JSON");
    json["meshes"].clone()
}

#[test]
fn a_saved_humanoid_keeps_its_body_and_skinning_method() {
    let dir = temp_dir("humanoid");
    let mut doc = io::load_document("builtin:humanoid").expect("built in");
    assert!(!doc.meshes.is_empty(), "the humanoid has a body");
    doc.meshes[0].method = SkinningMethod::Dqs;
    let knee = doc.skeleton.layout().index("knee_l.angle").expect("knee");
    doc.pose[knee] = 1.1;
    let path = dir.join("posed.ossa");
    project::save(&doc, &path).expect("saves");
    assert_eq!(meshes_json(&path)["source"], "builtin:humanoid");
    assert_eq!(meshes_json(&path)["methods"][0], "dqs");

    let back = load(&path);
    assert_eq!(back.meshes, doc.meshes, "the same body, method included");
    assert_eq!(skinned(&back), skinned(&doc));
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    // Saved again, the file is the same.
    let again = dir.join("again.ossa");
    project::save(&back, &again).expect("saves");
    assert_eq!(std::fs::read(&again).ok(), std::fs::read(&path).ok());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_project_saved_beside_its_gltf_reopens_with_mesh_and_animations_after_the_folder_moves() {
    let dir = temp_dir("fox");
    let glb = dir.join("Fox.glb");
    std::fs::copy(shared_fox(), &glb).expect("copies Fox.glb");
    let mut doc = load(&glb);
    assert_eq!(doc.animations.len(), 3, "Survey, Walk, Run");
    doc.meshes[0].method = SkinningMethod::Dqs;
    // A translation coordinate (quaternion coordinates are renormalized when a pose is read).
    let moved_dof = doc
        .skeleton
        .layout()
        .dofs()
        .iter()
        .position(|d| d.name.ends_with(".tx"))
        .expect("a translating root");
    doc.pose[moved_dof] += 3.0;
    let path = dir.join("fox.ossa");
    project::save(&doc, &path).expect("saves");
    assert_eq!(
        meshes_json(&path)["source"],
        "Fox.glb",
        "relative to the project's folder"
    );

    let moved = dir.with_file_name(format!("{}-moved", dir.display()));
    let _ = std::fs::remove_dir_all(&moved);
    std::fs::rename(&dir, &moved).expect("moves the folder");
    let back = load(&moved.join("fox.ossa"));
    assert_eq!(back.meshes, doc.meshes);
    assert_eq!(back.meshes[0].method, SkinningMethod::Dqs);
    let names = |d: &Document| {
        d.animations
            .iter()
            .map(|a| a.name.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(names(&back), names(&doc));
    let worst = back
        .pose
        .iter()
        .zip(&doc.pose)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "the same pose, to {worst:e}");
    let (a, b) = (skinned(&back), skinned(&doc));
    let worst = a[0]
        .iter()
        .zip(&b[0])
        .map(|(p, q)| (*p - *q).length())
        .fold(0.0, f32::max);
    assert!(
        worst < 1e-3,
        "the same posed fox (centimetres), to {worst:e}"
    );
    assert_eq!(
        back.mesh_source.as_deref(),
        Some(moved.join("Fox.glb").display().to_string().as_str())
    );
    let _ = std::fs::remove_dir_all(moved);
}

#[test]
fn a_gltf_outside_the_projects_folder_is_referenced_by_absolute_path() {
    let dir = temp_dir("outside");
    let doc = load(&shared_fox());
    let path = dir.join("fox.ossa");
    project::save(&doc, &path).expect("saves");
    let source = meshes_json(&path)["source"]
        .as_str()
        .unwrap_or_default()
        .to_string();
    assert!(Path::new(&source).is_absolute(), "{source}");
    let back = load(&path);
    assert_eq!(back.meshes, doc.meshes);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_missing_or_mismatched_mesh_source_opens_with_a_warning_and_keeps_the_reference() {
    let dir = temp_dir("missing");
    let glb = dir.join("Fox.glb");
    std::fs::copy(shared_fox(), &glb).expect("copies Fox.glb");
    let doc = load(&glb);
    let path = dir.join("fox.ossa");
    project::save(&doc, &path).expect("saves");
    std::fs::remove_file(&glb).expect("removes the glTF");

    let back = load(&path);
    assert_eq!(back.skeleton, doc.skeleton, "the project itself opens");
    assert!(back.meshes.is_empty());
    let warning = back.warnings.join("\n");
    assert!(
        warning.contains("Fox.glb") && warning.contains("cannot read"),
        "says what and why: {warning}"
    );
    // Saving keeps the reference, so restoring the file brings the mesh back.
    let resaved = dir.join("resaved.ossa");
    project::save(&back, &resaved).expect("saves");
    assert_eq!(meshes_json(&resaved)["source"], "Fox.glb");
    std::fs::copy(shared_fox(), &glb).expect("restores Fox.glb");
    assert_eq!(load(&resaved).meshes, doc.meshes);

    // A glTF whose skeleton is not the project's is refused by name.
    let mut humanoid = io::load_document("builtin:humanoid").expect("built in");
    humanoid.mesh_source = Some(glb.display().to_string());
    let wrong = dir.join("wrong.ossa");
    project::save(&humanoid, &wrong).expect("saves");
    let back = load(&wrong);
    assert!(back.meshes.is_empty());
    let warning = back.warnings.join("\n");
    assert!(warning.contains("bones"), "{warning}");
    // Neither may a project name a file that holds no meshes.
    let text = std::fs::read_to_string(&wrong)
        .unwrap_or_default()
        .replace("Fox.glb", "walk.bvh");
    std::fs::write(&wrong, text).expect("writes");
    let warning = load(&wrong).warnings.join("\n");
    assert!(warning.contains("'.bvh' files hold no meshes"), "{warning}");
    let _ = std::fs::remove_dir_all(dir);
}
