//! Issue 23 item 2: a pin holds its bone's whole transform by default; a position-only pin
//! holds the origin alone (the behaviour before the fix).

use glam::{Affine3A, Vec3};
use ossa_model::document::Document;
use ossa_model::edit::{EditCommand, Editor, LayerEdit};
use ossa_model::fk;
use ossa_model::ik::{
    Effector, HoldKind, HoldTarget, IkLayerJob, IkSettings, IkSolver, LayerScratch, Pin,
};
use ossa_model::rigs;

/// Angle (degrees) between two world rotations' frames.
fn turned(a: Affine3A, b: Affine3A) -> f64 {
    let (_, ra, _) = a.to_scale_rotation_translation();
    let (_, rb, _) = b.to_scale_rotation_translation();
    f64::from(ra.angle_between(rb).to_degrees())
}

/// `ossa ik builtin:humanoid --target hip=0,0.7,0 --pin foot_l --pin foot_r --free-root`,
/// with the CLI's settings (4 restarts, root free): the start, the solved world transforms and
/// the knee angles before and after.
fn crouch(pins: &[Pin]) -> (Vec<Affine3A>, Vec<Affine3A>, [f64; 2]) {
    let s = rigs::humanoid();
    let hip = s.bone_index("hip").unwrap();
    let mut q = s.rest_pose();
    let before = fk::world_transforms(&s, &q);
    let settings = IkSettings {
        restarts: 4,
        lock_root: false,
        ..IkSettings::default()
    };
    let mut solver = IkSolver::new(&s);
    let effectors = [Effector::new(hip, Vec3::new(0.0, 0.7, 0.0))];
    let report = solver
        .solve_pins(&s, Affine3A::IDENTITY, &mut q, &effectors, pins, &settings)
        .unwrap()
        .clone();
    assert!(
        report.residuals[0] < 1e-3,
        "hip off by {:?}",
        report.residuals
    );
    let after = fk::world_transforms(&s, &q);
    let layout = s.layout();
    let bend = |name: &str| {
        let b = s.bone_index(name).unwrap();
        layout.bone_dofs(b).map(|d| q[d].abs()).fold(0.0, f64::max)
    };
    (before, after, [bend("knee_l"), bend("knee_r")])
}

#[test]
fn pinned_feet_keep_their_orientation_in_the_crouch() {
    let s = rigs::humanoid();
    let feet = [
        s.bone_index("foot_l").unwrap(),
        s.bone_index("foot_r").unwrap(),
    ];
    let (before, after, knees) = crouch(&feet.map(Pin::new));
    for (&f, knee) in feet.iter().zip(knees) {
        let moved = Vec3::from(before[f].translation).distance(Vec3::from(after[f].translation));
        assert!(moved < 1e-3, "foot {f} moved {moved} m");
        let angle = turned(before[f], after[f]);
        assert!(angle < 0.5, "foot {f} turned {angle}°");
        assert!(knee > 0.3, "knee bent only {knee} rad");
    }
}

#[test]
fn bone_indices_are_whole_transform_pins() {
    let s = rigs::humanoid();
    let feet = [
        s.bone_index("foot_l").unwrap(),
        s.bone_index("foot_r").unwrap(),
    ];
    let hip = s.bone_index("hip").unwrap();
    let mut q = s.rest_pose();
    let before = fk::world_transforms(&s, &q);
    let settings = IkSettings {
        restarts: 4,
        lock_root: false,
        ..IkSettings::default()
    };
    let report = IkSolver::new(&s)
        .solve(
            &s,
            Affine3A::IDENTITY,
            &mut q,
            &[Effector::new(hip, Vec3::new(0.0, 0.7, 0.0))],
            &feet,
            &settings,
        )
        .unwrap()
        .clone();
    let after = fk::world_transforms(&s, &q);
    for (i, &f) in feet.iter().enumerate() {
        assert!(turned(before[f], after[f]) < 0.5);
        assert!(report.pin_orientation_residuals[i] < 0.5_f64.to_radians());
    }
}

#[test]
fn position_only_pins_let_the_feet_turn_as_before() {
    let s = rigs::humanoid();
    let feet = [
        s.bone_index("foot_l").unwrap(),
        s.bone_index("foot_r").unwrap(),
    ];
    let (before, after, _) = crouch(&feet.map(Pin::position));
    for &f in &feet {
        let moved = Vec3::from(before[f].translation).distance(Vec3::from(after[f].translation));
        assert!(moved < 1e-3, "foot {f} moved {moved} m");
        let angle = turned(before[f], after[f]);
        // Before the fix every pin was position-only and the feet turned with the shins (the
        // issue read 54.5° off the CLI; the rotation between the frames here is 40°).
        assert!(angle > 30.0, "foot {f} turned only {angle}°");
    }
}

/// The humanoid in an editor with both feet pinned (`position_only` for the position-only pins).
fn pinned_feet(position_only: bool) -> Editor {
    let doc = Document::new("humanoid", rigs::humanoid());
    let mut e = Editor::new(doc, None);
    for foot in ["foot_l", "foot_r"] {
        let bone = e.document().skeleton.bone_index(foot).unwrap();
        assert_eq!(e.apply(EditCommand::TogglePin { bone }), Ok(true));
        let index = e.document().ik_layer.find(bone, HoldKind::Pin).unwrap();
        let edit = LayerEdit::SetPositionOnly {
            index,
            position_only,
        };
        assert_eq!(e.apply(EditCommand::IkLayer(edit)), Ok(position_only));
    }
    e.set_hold_pins(true);
    e
}

/// The hip pulled down 0.15 by its `ty` slider (deeper, the ankle would need more than its 30°
/// of flexion to keep the foot flat under an upright hip): how far each foot turned (degrees).
fn crouch_by_slider(position_only: bool) -> [f64; 2] {
    let mut e = pinned_feet(position_only);
    let s = e.document().skeleton.clone();
    let feet = [
        s.bone_index("foot_l").unwrap(),
        s.bone_index("foot_r").unwrap(),
    ];
    let before = fk::world_transforms(&s, &e.document().pose);
    let ty = s.layout().index("hip.ty").unwrap();
    let value = e.document().pose[ty] - 0.15;
    assert_eq!(
        e.apply(EditCommand::SetCoordinate {
            dof: ty,
            value,
            clamp: true
        }),
        Ok(true)
    );
    let after = fk::world_transforms(&s, &e.document().pose);
    let knee = s.layout().index("knee_l.angle").unwrap();
    assert!(
        e.document().pose[knee] > 0.3,
        "the knees bend: {}",
        e.document().pose[knee]
    );
    let report = e.pin_hold_report().cloned().unwrap_or_default();
    assert!(
        report.stuck.is_empty() && report.residual < 1e-3,
        "{report:?}"
    );
    feet.map(|f| {
        let moved = Vec3::from(before[f].translation).distance(Vec3::from(after[f].translation));
        assert!(moved < 1e-3, "foot {f} moved {moved} m");
        turned(before[f], after[f])
    })
}

#[test]
fn the_pin_hold_of_a_slider_edit_keeps_the_feet_flat() {
    for angle in crouch_by_slider(false) {
        assert!(angle < 0.5, "a whole-transform pin turned {angle}°");
    }
    for angle in crouch_by_slider(true) {
        assert!(angle > 10.0, "a position-only pin turned only {angle}°");
    }
}

#[test]
fn the_ik_layer_holds_a_pinned_foot_flat_under_an_animated_hip() {
    let s = rigs::humanoid();
    let foot = s.bone_index("foot_l").unwrap();
    let rest = s.rest_pose();
    let world = fk::world_transforms(&s, &rest);
    let mut animated = rest.clone();
    animated[s.layout().index("hip.ty").unwrap()] -= 0.2;
    for position_only in [false, true] {
        let targets = [HoldTarget::pin(foot, world[foot], position_only)];
        let mut out = vec![0.0; rest.len()];
        let mut scratch = LayerScratch::default();
        let report = IkLayerJob {
            skeleton: &s,
            animated: &animated,
            targets: &targets,
            out: &mut out,
            scratch: &mut scratch,
        }
        .run()
        .unwrap();
        assert!(report.residual < 1e-3, "{report:?}");
        let angle = turned(world[foot], fk::world_transforms(&s, &out)[foot]);
        if position_only {
            assert!(angle > 10.0, "position-only turned {angle}°");
        } else {
            assert!(angle < 0.5, "whole-transform turned {angle}°");
        }
    }
}
