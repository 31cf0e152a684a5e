//! Keyframe animation: sampling, handles, continuity, editing through the undo history, imported
//! glTF animations as clips, mirroring, project round trips.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use std::f64::consts::PI;

use glam::{DQuat, DVec3, Vec3};
use ossa_model::animation::{
    AnimationEdit, Channel, Clip, HandleType, Interpolation, KeyMode, KeyRef, KeyState,
    OnionSpacing, RotationInterpolation, clip_from_imported, key_state, mirror_pose, onion_poses,
    unkeyed_changes,
};
use ossa_model::document::Document;
use ossa_model::edit::{EditCommand, Editor};
use ossa_model::fk::world_transforms;
use ossa_model::joint::Chart;
use ossa_model::random::Rng;
use ossa_model::rigs;

fn angle_between(a: DQuat, b: DQuat) -> f64 {
    let d = a.conjugate() * b;
    2.0 * d.xyz().length().atan2(d.w.abs())
}

/// A clip on the gimbal rig whose `gimbal.z` curve has `n` random keys with mixed settings.
fn random_curve_clip(rng: &mut Rng, n: usize) -> (ossa_model::skeleton::Skeleton, Clip, usize) {
    let skeleton = rigs::gimbal();
    let dof = skeleton
        .layout()
        .index("gimbal.z")
        .expect("the gimbal rig has gimbal.z");
    let mut clip = Clip::new("random", &skeleton);
    let mut t = 0.0;
    for _ in 0..n {
        t += rng.range(0.05, 0.6);
        let curve = clip.curve_mut(dof).unwrap_or_else(|| unreachable!());
        let i = curve.insert(t, rng.range(-3.0, 3.0));
        curve.set_interpolation(i, Interpolation::ALL[(rng.next_f64() * 3.0) as usize % 3]);
        curve.set_handle_type(i, HandleType::ALL[(rng.next_f64() * 5.0) as usize % 5]);
        if rng.next_f64() < 0.3 {
            curve.set_handle(
                i,
                ossa_model::animation::Side::Right,
                ossa_model::animation::Handle {
                    dt: rng.range(0.0, 0.8),
                    dv: rng.range(-2.0, 2.0),
                },
            );
        }
    }
    (skeleton, clip, dof)
}

#[test]
fn sampling_at_key_times_returns_key_values_exactly() {
    let mut rng = Rng::new(0x5eed);
    for _ in 0..20 {
        let (skeleton, clip, dof) = random_curve_clip(&mut rng, 40);
        let mut q = skeleton.rest_pose();
        let curve = clip.curve(dof).unwrap_or_else(|| unreachable!());
        for key in curve.keys() {
            clip.sample_into(key.time, &mut q);
            assert_eq!(q[dof], key.value, "key at {}", key.time);
        }
    }
    // Rotation keys too.
    let skeleton = rigs::tentacle();
    let mut clip = Clip::new("r", &skeleton);
    let track = clip.track_mut(3).unwrap_or_else(|| unreachable!());
    for (i, interpolation) in RotationInterpolation::ALL.iter().enumerate() {
        let k = track.insert(
            i as f64 * 0.4,
            DQuat::from_axis_angle(
                DVec3::new(1.0, i as f64, 0.3).normalize(),
                0.7 * i as f64 + 0.2,
            ),
        );
        track.set_interpolation(k, *interpolation);
    }
    for key in clip.tracks()[3].track.keys() {
        assert_eq!(clip.tracks()[3].track.sample(key.time), Some(key.quat()));
    }
}

#[test]
fn auto_clamped_bezier_never_overshoots_its_keys() {
    let mut rng = Rng::new(42);
    for _ in 0..50 {
        let skeleton = rigs::gimbal();
        let mut clip = Clip::new("c", &skeleton);
        let curve = clip.curve_mut(0).unwrap_or_else(|| unreachable!());
        let mut t = 0.0;
        for _ in 0..12 {
            t += rng.range(0.01, 1.0);
            let i = curve.insert(t, rng.range(-5.0, 5.0));
            curve.set_handle_type(i, HandleType::AutoClamped);
        }
        let keys = curve.keys().to_vec();
        for w in keys.windows(2) {
            let (lo, hi) = (w[0].value.min(w[1].value), w[0].value.max(w[1].value));
            for s in 0..=200 {
                let time = w[0].time + (w[1].time - w[0].time) * s as f64 / 200.0;
                let v = curve.sample(time).unwrap_or(f64::NAN);
                assert!(
                    v >= lo - 1e-12 && v <= hi + 1e-12,
                    "{v} outside [{lo}, {hi}] at {time}"
                );
            }
        }
    }
    // Plain auto handles do overshoot (so the test above can fail): a peak between two equal
    // neighbours on an uneven spacing.
    let skeleton = rigs::gimbal();
    let mut clip = Clip::new("c", &skeleton);
    let curve = clip.curve_mut(0).unwrap_or_else(|| unreachable!());
    for (t, v) in [(0.0, 0.0), (1.0, 1.0), (1.1, 1.0), (2.0, 0.0)] {
        let i = curve.insert(t, v);
        curve.set_handle_type(i, HandleType::Auto);
    }
    let overshoot = (0..=100)
        .map(|s| curve.sample(1.0 + 0.1 * s as f64 / 100.0).unwrap_or(0.0))
        .fold(f64::MIN, f64::max);
    assert!(
        overshoot > 1.0 + 1e-6,
        "auto handles overshoot: {overshoot}"
    );
}

#[test]
fn slerp_tracks_turn_at_constant_angular_speed() {
    let mut rng = Rng::new(7);
    let skeleton = rigs::tentacle();
    for _ in 0..20 {
        let mut clip = Clip::new("s", &skeleton);
        let track = clip.track_mut(0).unwrap_or_else(|| unreachable!());
        let axis = DVec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        )
        .normalize_or(DVec3::Z);
        let a = DQuat::from_axis_angle(axis, rng.range(0.0, 1.0));
        let b = DQuat::from_axis_angle(axis.any_orthonormal_vector(), rng.range(0.5, 2.5)) * a;
        let (t0, t1) = (rng.range(0.0, 1.0), rng.range(1.5, 3.0));
        track.insert(t0, a);
        track.insert(t1, b);
        track.set_interpolation(0, RotationInterpolation::Linear);
        let n = 50;
        let samples: Vec<DQuat> = (0..=n)
            .map(|i| {
                track
                    .sample(t0 + (t1 - t0) * i as f64 / n as f64)
                    .unwrap_or_default()
            })
            .collect();
        let total = angle_between(a, b);
        for w in samples.windows(2) {
            assert!((angle_between(w[0], w[1]) - total / n as f64).abs() < 1e-9);
        }
    }
}

/// Keys a rotation about an oblique axis sweeping through 540° in 10° steps, each given to the
/// clip as the chart's principal coordinates (which jump), and checks the keyed curves do not.
#[test]
fn keys_along_a_540_degree_sweep_make_a_curve_without_jumps() {
    let axis = DVec3::new(0.3, 1.0, 0.2).normalize();
    let step = 10f64.to_radians();
    let steps = 54;
    // Euler chart (gimbal: intrinsic ZYX, no limits) and quaternion chart (tentacle segment).
    for (skeleton, bone) in [(rigs::gimbal(), 0usize), (rigs::tentacle(), 0usize)] {
        let chart = skeleton.bones()[bone]
            .joint
            .chart()
            .unwrap_or(Chart::Quaternion);
        let range = skeleton.layout().bone_dofs(bone);
        let dofs: Vec<usize> = range.clone().collect();
        let mut clip = Clip::new("sweep", &skeleton);
        let mut pose = skeleton.rest_pose();
        let mut principal_jumps = 0;
        let mut last_principal: Option<Vec<f64>> = None;
        for i in 0..=steps {
            let rotation = DQuat::from_axis_angle(axis, step * i as f64);
            let mut coords = [0.0; 4];
            chart.from_quat_nearest(rotation, chart.identity_coords(), &mut coords);
            pose[range.clone()].copy_from_slice(&coords[..dofs.len()]);
            let principal = coords[..dofs.len()].to_vec();
            if let Some(p) = &last_principal {
                principal_jumps +=
                    usize::from(p.iter().zip(&principal).any(|(a, b)| (a - b).abs() > 0.5));
            }
            last_principal = Some(principal);
            clip.key_pose(&skeleton, &pose, i as f64 * 0.1, &dofs, KeyMode::Nearest);
        }
        assert!(
            principal_jumps > 0,
            "{chart:?}: the input itself must jump for the test to mean something"
        );
        // Dense sampling: consecutive samples are close as coordinates and turn as the sweep does.
        let mut q = skeleton.rest_pose();
        let mut previous: Option<(Vec<f64>, DQuat)> = None;
        for s in 0..=steps * 10 {
            let t = s as f64 * 0.01;
            clip.sample_into(t, &mut q);
            let coords = q[range.clone()].to_vec();
            let rotation = chart.to_quat(&coords);
            if let Some((pc, pr)) = &previous {
                let jump = pc
                    .iter()
                    .zip(&coords)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    jump < 0.2,
                    "{chart:?}: coordinates jump by {jump} at t = {t}"
                );
                assert!(
                    angle_between(*pr, rotation) < 2.0 * step / 10.0,
                    "{chart:?}: rotation jumps at t = {t}"
                );
            }
            previous = Some((coords, rotation));
        }
        // Every key still describes the swept rotation.
        for i in 0..=steps {
            clip.sample_into(i as f64 * 0.1, &mut q);
            let expected = DQuat::from_axis_angle(axis, step * i as f64);
            assert!(angle_between(chart.to_quat(&q[range.clone()]), expected) < 1e-9);
        }
    }
}

#[test]
fn the_euler_filter_repairs_imported_jumps_and_exact_keys_spin_on_purpose() {
    let skeleton = rigs::gimbal();
    let order = match skeleton.bones()[0].joint.chart() {
        Some(Chart::Euler { order }) => order,
        _ => unreachable!("the gimbal rig is on an Euler chart"),
    };
    let dofs: Vec<usize> = (0..3).collect();
    let mut clip = Clip::new("imported", &skeleton);
    let axis = DVec3::new(0.2, 0.4, 1.0).normalize();
    let mut pose = skeleton.rest_pose();
    for i in 0..=40 {
        let e = ossa_model::rotation::quat_to_euler(
            order,
            DQuat::from_axis_angle(axis, 0.15 * i as f64),
        );
        pose[..3].copy_from_slice(&e.angles);
        clip.key_pose(&skeleton, &pose, i as f64 / 10.0, &dofs, KeyMode::Exact);
    }
    let jumps = |clip: &Clip| {
        (0..3)
            .map(|d| {
                clip.curve(d).map_or(0, |c| {
                    c.keys()
                        .windows(2)
                        .filter(|w| (w[1].value - w[0].value).abs() > PI)
                        .count()
                })
            })
            .sum::<usize>()
    };
    assert!(jumps(&clip) > 0, "principal angles of a 6 rad turn wrap");
    let before: Vec<DQuat> = (0..=40)
        .map(|i| order_quat(&clip, &skeleton, i as f64 / 10.0))
        .collect();
    assert!(clip.euler_filter(&skeleton, &[]) > 0);
    assert_eq!(jumps(&clip), 0);
    for (i, q) in before.iter().enumerate() {
        assert!(angle_between(*q, order_quat(&clip, &skeleton, i as f64 / 10.0)) < 1e-9);
    }
    // A deliberate spin: exact keys 0 → 270° on one angle stay as typed.
    let mut spin = Clip::new("spin", &skeleton);
    pose[..3].copy_from_slice(&[0.0, 0.0, 0.0]);
    spin.key_pose(&skeleton, &pose, 0.0, &[0], KeyMode::Exact);
    pose[0] = 1.5 * PI;
    spin.key_pose(&skeleton, &pose, 1.0, &[0], KeyMode::Exact);
    assert_eq!(spin.curve(0).map(|c| c.keys()[1].value), Some(1.5 * PI));
    // Nearest mode would have keyed −90° instead.
    let mut near = Clip::new("near", &skeleton);
    pose[0] = 0.0;
    near.key_pose(&skeleton, &pose, 0.0, &[0], KeyMode::Nearest);
    pose[0] = 1.5 * PI;
    near.key_pose(&skeleton, &pose, 1.0, &[0], KeyMode::Nearest);
    assert!((near.curve(0).map_or(0.0, |c| c.keys()[1].value) + 0.5 * PI).abs() < 1e-12);
}

fn order_quat(clip: &Clip, skeleton: &ossa_model::skeleton::Skeleton, t: f64) -> DQuat {
    let q = clip.sample(&skeleton.rest_pose(), t);
    skeleton.bones()[0].joint.rotation(&q[..3])
}

#[test]
fn edits_go_through_the_undo_history_and_show_in_the_pose() {
    let mut e = Editor::new(Document::new("humanoid", rigs::humanoid()), None);
    let knee = e
        .document()
        .skeleton
        .layout()
        .index("knee_l.angle")
        .unwrap_or(0);
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 0.5,
        clamp: true,
    })
    .ok();
    assert_eq!(
        e.apply(EditCommand::Animation(AnimationEdit::InsertKeys {
            time: 0.0,
            dofs: vec![knee],
            mode: KeyMode::Nearest
        })),
        Ok(true)
    );
    e.apply(EditCommand::SetCoordinate {
        dof: knee,
        value: 1.5,
        clamp: true,
    })
    .ok();
    assert_eq!(
        key_state(
            e.document().clip.as_ref().unwrap_or_else(|| unreachable!()),
            knee,
            0.0,
            1.5
        ),
        KeyState::Changed
    );
    e.apply(EditCommand::Animation(AnimationEdit::InsertKeys {
        time: 1.0,
        dofs: vec![knee],
        mode: KeyMode::Nearest,
    }))
    .ok();
    let steps = e.undo_len();
    // Scrubbing is not an undo step, and shows the clip.
    e.apply(EditCommand::Animation(AnimationEdit::SetTime { time: 0.0 }))
        .ok();
    assert_eq!(e.undo_len(), steps);
    assert_eq!(e.document().pose[knee], 0.5);
    let clip = e.document().clip.clone().unwrap_or_else(|| unreachable!());
    assert_eq!(key_state(&clip, knee, 0.0, 0.5), KeyState::OnKey);
    assert_eq!(
        key_state(
            &clip,
            knee,
            0.5,
            clip.curve(knee).and_then(|c| c.sample(0.5)).unwrap_or(0.0)
        ),
        KeyState::Animated
    );
    assert_eq!(key_state(&clip, 0, 0.0, 0.0), KeyState::NotAnimated);
    // Moving the key at 0 s changes the pose shown at 0 s.
    let key = KeyRef {
        channel: Channel::Curve(knee),
        index: 0,
    };
    e.apply(EditCommand::Animation(AnimationEdit::MoveKeys {
        keys: vec![key],
        dt: 0.0,
        dv: 0.25,
    }))
    .ok();
    assert_eq!(e.document().pose[knee], 0.75);
    assert!(
        unkeyed_changes(
            e.document().clip.as_ref().unwrap_or_else(|| unreachable!()),
            &e.document().pose,
            0.0
        )
        .is_empty()
    );
    // Undo all the way back: no clip, rest pose.
    e.undo();
    assert_eq!(e.document().pose[knee], 0.5);
    while e.undo() {}
    assert_eq!(e.document().clip, None);
    assert_eq!(e.document().pose, e.document().skeleton.rest_pose());
}

#[test]
fn a_chart_switch_keeps_the_animated_rotations() {
    let mut e = Editor::new(Document::new("humanoid", rigs::humanoid()), None);
    let shoulder = e
        .document()
        .skeleton
        .bone_index("shoulder_l")
        .expect("the humanoid has shoulder_l");
    let dofs: Vec<usize> = e.document().skeleton.layout().bone_dofs(shoulder).collect();
    for (i, values) in [[0.2, -0.4, 0.9], [0.5, 0.3, -0.2], [-0.3, 0.1, 1.1]]
        .iter()
        .enumerate()
    {
        for (d, v) in dofs.iter().zip(values) {
            e.apply(EditCommand::SetCoordinate {
                dof: *d,
                value: *v,
                clamp: false,
            })
            .ok();
        }
        e.apply(EditCommand::Animation(AnimationEdit::InsertKeys {
            time: i as f64 * 0.5,
            dofs: dofs.clone(),
            mode: KeyMode::Nearest,
        }))
        .ok();
    }
    let before = e.document().clone();
    let clip = before.clip.clone().unwrap_or_else(|| unreachable!());
    for chart in [Chart::Quaternion, Chart::RotationVector] {
        e.apply(EditCommand::SetChart {
            bone: shoulder,
            chart,
        })
        .ok();
        let doc = e.document();
        let new_clip = doc.clip.as_ref().unwrap_or_else(|| unreachable!());
        assert!(new_clip.fits(&doc.skeleton));
        for t in [0.0, 0.5, 1.0] {
            let a = world_transforms(&before.skeleton, &clip.sample(&before.pose, t));
            let b = world_transforms(&doc.skeleton, &new_clip.sample(&doc.pose, t));
            for (x, y) in a.iter().zip(&b) {
                assert!(x.abs_diff_eq(*y, 1e-5), "{chart:?} at {t}");
            }
        }
    }
    e.undo();
    e.undo();
    assert_eq!(e.document(), &before);
}

#[test]
fn imported_gltf_animations_become_clips_with_the_same_samples() {
    for file in ["Fox.glb", "SimpleSkin.gltf", "RiggedSimple.glb"] {
        let path = ossa_test_support::shared_data(&format!("gltf/{file}"));
        let doc = ossa_io::load_document(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(!doc.animations.is_empty(), "{file}");
        for animation in &doc.animations {
            let clip = clip_from_imported(&doc.skeleton, animation);
            assert!(clip.has_keys());
            let rest = doc.skeleton.rest_pose();
            let mut q = rest.clone();
            for s in 0..=97 {
                let t = animation.duration() * s as f64 / 97.0;
                let expected = animation.sample(&doc.skeleton, t);
                q.copy_from_slice(&rest);
                clip.sample_into(t, &mut q);
                for (d, (a, b)) in q.iter().zip(&expected).enumerate() {
                    assert!(
                        (a - b).abs() < 1e-6,
                        "{file} {}: {} at {t}: {a} vs {b}",
                        animation.name,
                        doc.skeleton.layout().dofs()[d].name
                    );
                }
            }
        }
    }
}

#[test]
fn mirroring_reflects_the_world_pose() {
    let skeleton = rigs::humanoid();
    let mut rng = Rng::new(99);
    let mut pose = skeleton.rest_pose();
    for (d, info) in skeleton.layout().dofs().iter().enumerate() {
        pose[d] = match info.kind {
            ossa_model::joint::DofKind::Translation => pose[d] + rng.range(-0.2, 0.2),
            _ => rng.range(-0.8, 0.8),
        };
    }
    let mirrored = mirror_pose(&skeleton, &pose);
    let a = world_transforms(&skeleton, &pose);
    let b = world_transforms(&skeleton, &mirrored);
    let m = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
    for (i, bone) in skeleton.bones().iter().enumerate() {
        let partner = ossa_model::animation::mirror_name(&bone.name)
            .and_then(|n| skeleton.bone_index(&n))
            .unwrap_or(i);
        let tail = |w: &glam::Affine3A, b: usize| w.transform_point3(skeleton.bones()[b].tail);
        assert!(
            b[i].translation
                .abs_diff_eq(m(a[partner].translation.into()).into(), 1e-5),
            "{}",
            bone.name
        );
        assert!(
            tail(&b[i], i).abs_diff_eq(m(tail(&a[partner], partner)), 1e-5),
            "{} tail",
            bone.name
        );
    }
    // Mirroring twice gives the pose back.
    let twice = mirror_pose(&skeleton, &mirrored);
    for (x, y) in twice.iter().zip(&pose) {
        assert!((x - y).abs() < 1e-9);
    }
}

#[test]
fn clips_are_saved_and_loaded_with_the_project() {
    let mut doc = Document::new("tentacle", rigs::tentacle());
    let mut clip = Clip::new("wave", &doc.skeleton);
    for i in 0..4 {
        for b in 0..12 {
            let range = doc.skeleton.layout().bone_dofs(b);
            let dofs: Vec<usize> = range.clone().collect();
            let mut pose = doc.pose.clone();
            let q = DQuat::from_rotation_z(0.2 * (i as f64 + b as f64 * 0.3).sin());
            pose[range].copy_from_slice(&[q.w, q.x, q.y, q.z]);
            clip.key_pose(
                &doc.skeleton,
                &pose,
                i as f64 * 0.25,
                &dofs,
                KeyMode::Nearest,
            );
        }
    }
    clip.set_interpolation(
        &[KeyRef {
            channel: Channel::Rotation(2),
            index: 1,
        }],
        Interpolation::Constant,
    );
    doc.clip = Some(clip);
    let text = ossa_io::project::to_string(&doc);
    let back = ossa_io::project::parse(&text, "wave.ossa").unwrap_or_else(|e| panic!("{e}"));
    assert!(
        back.clip == doc.clip,
        "tentacle clip changed on the round trip"
    );
    // The humanoid with scalar curves of every kind of handle.
    let mut doc = Document::new("humanoid", rigs::humanoid());
    let mut rng = Rng::new(3);
    let mut clip = Clip::new("walk", &doc.skeleton);
    for i in 0..5 {
        let mut pose = doc.pose.clone();
        for v in pose.iter_mut().skip(3) {
            *v = rng.range(-0.5, 0.5);
        }
        let all: Vec<usize> = (0..pose.len()).collect();
        clip.key_pose(&doc.skeleton, &pose, i as f64 * 0.3, &all, KeyMode::Nearest);
    }
    clip.set_handle_type(
        &[KeyRef {
            channel: Channel::Curve(5),
            index: 2,
        }],
        HandleType::Free,
    );
    doc.clip = Some(clip);
    let back = ossa_io::project::parse(&ossa_io::project::to_string(&doc), "walk.ossa")
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        back.clip == doc.clip,
        "humanoid clip changed on the round trip"
    );
    // A clip naming a coordinate the rig lacks is refused with the name.
    let broken = ossa_io::project::to_string(&doc).replace("\"knee_l.angle\"", "\"knee_x.angle\"");
    let err = ossa_io::project::parse(&broken, "walk.ossa")
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("knee_x.angle"), "{err}");
}

#[test]
fn onion_poses_are_the_neighbouring_keys_and_frames() {
    let skeleton = rigs::twist();
    let mut clip = Clip::new("o", &skeleton);
    let mut pose = skeleton.rest_pose();
    for (i, t) in [0.0, 0.5, 1.0, 1.5].iter().enumerate() {
        pose[0] = i as f64 * 0.3;
        clip.key_pose(&skeleton, &pose, *t, &[0], KeyMode::Nearest);
    }
    let ghosts = onion_poses(&clip, &skeleton.rest_pose(), 0.75, 2, OnionSpacing::Keys);
    let times: Vec<(i32, f64)> = ghosts.iter().map(|g| (g.offset, g.time)).collect();
    assert_eq!(times, vec![(-2, 0.0), (-1, 0.5), (1, 1.0), (2, 1.5)]);
    assert_eq!(ghosts[1].pose[0], 0.3);
    let frames = onion_poses(&clip, &skeleton.rest_pose(), 0.5, 1, OnionSpacing::Frames);
    assert_eq!(frames.len(), 2);
    assert!(
        (frames[0].time - 14.0 / 30.0).abs() < 1e-12
            && (frames[1].time - 16.0 / 30.0).abs() < 1e-12
    );
}

#[test]
fn scaling_a_time_range_retimes_keys() {
    let skeleton = rigs::twist();
    let mut clip = Clip::new("s", &skeleton);
    let mut pose = skeleton.rest_pose();
    for (i, t) in [0.0, 1.0, 2.0, 3.0].iter().enumerate() {
        pose[0] = i as f64;
        clip.key_pose(&skeleton, &pose, *t, &[0], KeyMode::Exact);
    }
    clip.scale_time_range(1.0, 3.0, 1.0, 2.0);
    assert_eq!(
        clip.curve(0).map(|c| c.times().to_vec()),
        Some(vec![0.0, 1.0, 3.0, 5.0])
    );
    assert!(clip.duration >= 5.0);
    assert_eq!(clip.sample(&pose, 5.0)[0], 3.0);
}

#[test]
fn a_reopened_project_shows_the_clip_at_the_time_it_opens_at() {
    // Trap: saved at frame 54, reopened at frame 0, the pose was frame 54's until a step.
    let mut editor = Editor::new(Document::new("walk", rigs::humanoid()), None);
    let layout = editor.document().skeleton.layout();
    let knee = layout.index("knee_l.angle").unwrap();
    let elbow = layout.index("elbow_r.angle").unwrap();
    for (time, value) in [(0.0, 0.1), (54.0 / 30.0, 1.2)] {
        editor
            .apply(EditCommand::Animation(AnimationEdit::SetTime { time }))
            .unwrap();
        editor
            .apply(EditCommand::SetCoordinate {
                dof: knee,
                value,
                clamp: true,
            })
            .unwrap();
        editor
            .apply(EditCommand::Animation(AnimationEdit::InsertKeys {
                time,
                dofs: vec![knee],
                mode: KeyMode::Nearest,
            }))
            .unwrap();
    }
    // An unkeyed tweak of a coordinate the clip does not animate survives the trip.
    editor
        .apply(EditCommand::SetCoordinate {
            dof: elbow,
            value: 0.7,
            clamp: true,
        })
        .unwrap();
    let saved = editor.document();
    assert!((saved.pose[knee] - 1.2).abs() < 1e-9, "saved at frame 54");
    let back = ossa_io::project::parse(&ossa_io::project::to_string(saved), "walk.ossa")
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back.time, 0.0);
    assert!(
        (back.pose[knee] - 0.1).abs() < 1e-9,
        "the reopened pose must be q(0) = 0.1, not frame 54's {}",
        back.pose[knee]
    );
    assert!((back.pose[elbow] - 0.7).abs() < 1e-9, "unkeyed value kept");
}
