//! Issue 23 item 25: float noise in a bone's scale does not block BVH export; real scale is
//! still refused, with its size.

use glam::Vec3;
use ossa_io::bvh::{ExportError, to_bvh};
use ossa_model::document::Document;
use ossa_model::rigs;
use ossa_model::skeleton::Skeleton;

/// The humanoid with bone `name` scaled by `scale`.
fn scaled(name: &str, scale: Vec3) -> Document {
    let s = rigs::humanoid();
    let mut bones = s.bones().to_vec();
    let b = s.bone_index(name).unwrap();
    bones[b].scale = scale;
    Document::new("scaled", Skeleton::new(bones).unwrap())
}

#[test]
fn scale_within_a_relative_1e4_of_one_is_written_as_one() {
    // Warrior.glb's cloth_front.001 and BrainStem's noise, as the issue quotes them.
    for noise in [
        Vec3::new(1.0, 0.999_999_94, 0.999_998_33),
        Vec3::new(1.000_008_6, 1.000_000_1, 1.000_010_4),
        Vec3::splat(1.0 + 0.9e-4),
    ] {
        let doc = scaled("spine", noise);
        let text = to_bvh(&doc).unwrap_or_else(|e| panic!("{noise}: {e}"));
        assert!(text.contains("JOINT spine"), "{text}");
    }
}

#[test]
fn real_scale_is_refused_with_its_size() {
    let doc = scaled("spine", Vec3::new(1.0, 1.01, 1.0));
    let err = to_bvh(&doc).unwrap_err();
    assert!(
        matches!(err, ExportError::Scaled { ref bone, .. } if bone == "spine"),
        "{err}"
    );
    let text = err.to_string();
    assert!(
        text.contains("'spine'") && text.contains("1.000% off 1"),
        "{text}"
    );
    let just_over = scaled("spine", Vec3::new(1.0, 1.0, 1.0 - 2e-4));
    assert!(to_bvh(&just_over).is_err());
}
