//! Issue 15, animated scale in the editor: an imported glTF animation that drives scale plays
//! with the scale applied (the viewport's bones and the skinned mesh use the same per-bone scale
//! as `ossa fk --anim`), and the coordinates panel shows each animated bone's scale read-only.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use super::ui_support;
use ossa_test_support::gltf as gltf_common;

use crate::app::command::Command;
use crate::app::{AppConfig, OssaApp};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::{Affine3A, Vec3};
use ossa_model::animation::AnimationEdit;
use ossa_model::document::Document;
use ossa_model::edit::EditCommand;
use ossa_model::fk;
use ossa_model::skinning::{Skinner, SkinningMethod};

/// The time the tests look at: halfway between the keys at 0 s and 1 s.
const TIME: f64 = 0.5;

fn doc_of<'h>(h: &'h Harness<'static, OssaApp>) -> &'h Document {
    h.state().editor().document()
}

/// SimpleSkin with the "Breathe" animation (scales both joints), written into a temporary
/// folder; returns its path.
fn breathe_file(name: &str) -> String {
    let dir = ui_support::temp_dir(name);
    let path = dir.join("breathe.gltf");
    std::fs::write(
        &path,
        serde_json::to_vec(&gltf_common::scaled_simple_skin()).unwrap(),
    )
    .unwrap();
    path.display().to_string()
}

/// [`breathe_file`] with the fixed "nib" node under the tip, which Breathe scales too.
fn breathe_with_nib_file(name: &str) -> String {
    let dir = ui_support::temp_dir(name);
    let path = dir.join("breathe_nib.gltf");
    let json = gltf_common::scaled_simple_skin_with_fixed_nib();
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    path.display().to_string()
}

/// Chooses Breathe in the clip picker and shows it at [`TIME`]; returns Breathe's index.
fn show_breathe_at_time(h: &mut Harness<'static, OssaApp>) -> usize {
    ui_support::settle(h);
    let breathe = doc_of(h)
        .animations
        .iter()
        .position(|a| a.name == "Breathe")
        .expect("Breathe imported");
    h.get_by_label("clip").click();
    ui_support::settle(h);
    h.get_by_label("Breathe (imported)").click();
    ui_support::settle(h);
    assert_eq!(doc_of(h).shown_animation, Some(breathe));
    h.state_mut().queue(Command::Edit(EditCommand::Animation(
        AnimationEdit::SetTime { time: TIME },
    )));
    ui_support::settle(h);
    assert!((doc_of(h).time - TIME).abs() < 1e-12);
    breathe
}

/// The editor (no GPU) on `file`, showing Breathe at [`TIME`]; and Breathe's index.
fn showing_breathe(file: String) -> (Harness<'static, OssaApp>, usize) {
    let mut h = ui_support::harness(AppConfig {
        open: Some(file),
        ..Default::default()
    });
    let breathe = show_breathe_at_time(&mut h);
    (h, breathe)
}

/// What `ossa fk FILE --anim Breathe --time T` computes: the skeleton with the sampled scales
/// (`apply_animated_scale`), FK of the sampled pose.
fn cli_world(doc: &Document, animation: usize) -> Vec<Affine3A> {
    let a = &doc.animations[animation];
    let scales = a.sample_scales(&doc.skeleton, TIME).unwrap();
    let skeleton = doc.skeleton.with_scales(&scales).unwrap();
    fk::world_transforms(&skeleton, &a.sample(&doc.skeleton, TIME))
}

fn worst_difference(a: &[Affine3A], b: &[Affine3A]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let (x, y) = (glam::Mat4::from(*x), glam::Mat4::from(*y));
            (x - y)
                .abs()
                .to_cols_array()
                .into_iter()
                .fold(0.0, f32::max)
        })
        .fold(0.0, f32::max)
}

#[test]
fn a_shown_animation_that_drives_scale_scales_the_bones_and_the_skinned_mesh_like_ossa_fk() {
    let Some(mut h) = ui_support::gpu_harness(&breathe_file("animated-scale-world")) else {
        println!("no wgpu adapter: skipped");
        return;
    };
    let breathe = show_breathe_at_time(&mut h);
    let doc = doc_of(&h);
    let expected = cli_world(doc, breathe);
    let shown = h.state().world_from_bone();
    assert_eq!(shown.len(), expected.len());
    let worst = worst_difference(shown, &expected);
    assert!(worst < 1e-6, "editor world ≠ ossa fk's by {worst}");
    // The scale really is in there: without it the matrices differ.
    let unscaled = fk::world_transforms(&doc.skeleton, &doc.pose);
    assert!(worst_difference(&unscaled, &expected) > 0.05);
    // An independent truth: the first animated joint's world determinant is the product of the
    // scales along its chain (rotations have det 1): halfway from (1,1,1) to (1.2,0.8,1.1).
    let channel_bones: Vec<usize> = doc.animations[breathe]
        .channels
        .iter()
        .map(|c| c.bone)
        .collect();
    let root = channel_bones[0];
    let rest_det: f32 = doc
        .skeleton
        .ancestors(root)
        .skip(1)
        .map(|b| {
            doc.skeleton.bones()[b]
                .scale
                .to_array()
                .iter()
                .product::<f32>()
        })
        .product();
    let det = shown[root].matrix3.determinant();
    assert!(
        (det - rest_det * 1.1 * 0.9 * 1.05).abs() < 1e-5,
        "det {det}"
    );
    // The skinned mesh the viewport draws is skinned with these transforms: its bounds are those
    // of the mesh skinned (LBS, full matrix) with ossa fk's transforms.
    let mut skinner = Skinner::new();
    let mut low = Vec3::splat(f32::INFINITY);
    let mut high = Vec3::splat(f32::NEG_INFINITY);
    for mesh in &doc.meshes {
        skinner
            .update(mesh, &expected, SkinningMethod::Lbs)
            .unwrap();
        for p in &skinner.positions {
            low = low.min(*p);
            high = high.max(*p);
        }
    }
    h.run_steps(2);
    let (shown_low, shown_high) = h.state().viewport().mesh_bounds().expect("mesh drawn");
    let off = (shown_low - low)
        .abs()
        .max((shown_high - high).abs())
        .max_element();
    assert!(off < 1e-5, "skinned bounds off by {off}");
}

#[test]
fn the_coordinates_panel_and_the_curve_editor_show_each_animated_bones_scale_read_only() {
    let (mut h, breathe) = showing_breathe(breathe_file("animated-scale-panel"));
    let names: Vec<String> = doc_of(&h).animations[breathe]
        .channels
        .iter()
        .map(|c| doc_of(&h).skeleton.bones()[c.bone].name.clone())
        .collect();
    // The keys: root (1,1,1) → (1.2,0.8,1.1), tip (1,1,1) → (2,0.5,1.5) between 0 s and 1 s.
    let expected = ["scale 1.10, 0.90, 1.05", "scale 1.50, 0.75, 1.25"];
    for (name, text) in names.iter().zip(expected) {
        // Groups out of view are not drawn: select the bone, which scrolls to its group.
        ui_support::reveal(&mut h, name);
        let label = format!("{name} scale");
        let row = h.get_by_label(&label);
        assert_eq!(row.value().as_deref(), Some(text), "{name}");
    }
    // The curve editor shows the selected bone's scale channels, read-only.
    ui_support::settle(&mut h);
    let tip = names.last().unwrap();
    let lines = &h.state().animation_panels().curves.scale_curves.lines;
    let legend: Vec<&str> = lines.iter().map(|l| l.0.as_str()).collect();
    assert_eq!(
        legend,
        [
            format!("{tip}.sx"),
            format!("{tip}.sy"),
            format!("{tip}.sz")
        ]
    );
    let at = |line: usize| {
        let points = &lines[line].1;
        let i = points
            .iter()
            .position(|p| (p.x - TIME).abs() < 1e-9)
            .unwrap();
        points[i].y
    };
    assert!((at(0) - 1.5).abs() < 1e-6 && (at(1) - 0.75).abs() < 1e-6);
    assert!((at(2) - 1.25).abs() < 1e-6);
    h.get_by_label_contains("Animated scale (read-only)");
}

#[test]
fn a_scaled_bone_without_coordinates_has_its_read_only_scale_row() {
    let (mut h, _) = showing_breathe(breathe_with_nib_file("animated-scale-fixed"));
    let doc = doc_of(&h);
    let nib = doc.skeleton.bone_index("nib").expect("nib imported");
    assert_eq!(doc.skeleton.bones()[nib].joint.kind_name(), "fixed");
    assert!(doc.skeleton.layout().bone_dofs(nib).is_empty());
    ui_support::reveal(&mut h, "nib");
    let row = h.get_by_label("nib scale");
    assert_eq!(row.value().as_deref(), Some("scale 1.50, 0.75, 1.25"));
}

#[test]
fn the_view_gives_ik_drags_the_scaled_skeleton_the_bones_are_drawn_with() {
    let (h, _) = showing_breathe(breathe_file("animated-scale-drag"));
    let app = h.state();
    let doc = doc_of(&h);
    let tip = doc.animations[0]
        .channels
        .iter()
        .map(|c| c.bone)
        .max()
        .unwrap();
    let shown = app.shown_skeleton();
    assert_eq!(shown.bones()[tip].scale, Vec3::new(1.5, 0.75, 1.25));
    assert_ne!(doc.skeleton.bones()[tip].scale, shown.bones()[tip].scale);
    // What is drawn is FK on that skeleton (IK drags solve on it: see `ik_drag`'s tests).
    let drawn = fk::world_transforms(shown, &doc.pose);
    assert!(worst_difference(&drawn, app.world_from_bone()) < 1e-6);
}
