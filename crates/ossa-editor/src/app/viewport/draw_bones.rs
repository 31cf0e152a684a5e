//! Fills the scene with the skeleton: solid octahedral bones with outlines (point bones as
//! spheres), joint spheres, pin markers, the IK chain, and for the selected bone its hinge axis and
//! range arc or its slider rail.

use glam::{Affine3A, Mat4, Vec3};

use super::frames::{any_perpendicular, world_from_joint, world_from_parent};
use super::pick::{is_point_bone, joint_radius};
use crate::app::render::vertex::Rgba;
use crate::app::render::{ArcShape, LineList, SceneDraw, SolidList, palette};
use crate::model::document::Document;
use crate::model::joint::{BallLimits, Joint, Limit};
use crate::model::skeleton::Bone;

/// A hovered bone body.
pub const BONE_HOVERED: Rgba = [0.78, 0.78, 0.8, 1.0];
/// A bone of the chain being solved.
pub const BONE_CHAIN: Rgba = [0.95, 0.62, 0.25, 1.0];
/// A pin marker.
pub const PIN: Rgba = [1.0, 0.45, 0.15, 1.0];
/// Hinge axis and slider rail of the selected bone.
pub const JOINT_AXIS: Rgba = [1.0, 0.85, 0.3, 1.0];
/// A hinge's allowed range.
pub const JOINT_RANGE: Rgba = [1.0, 0.8, 0.2, 0.9];

/// What the bones are drawn with this frame.
#[derive(Copy, Clone, Debug)]
pub struct BoneStyle<'a> {
    /// The selected (active) bone.
    pub selection: Option<usize>,
    /// Every selected bone.
    pub selected: &'a [usize],
    /// The bone under the cursor.
    pub hover: Option<usize>,
    /// Bones of the IK chain being solved (highlighted).
    pub chain: &'a [usize],
    /// Draw the bones on top of meshes (x-ray).
    pub xray: bool,
}

/// Appends the skeleton of `doc` at `world_from_bone` to `scene`.
pub fn draw_skeleton(
    scene: &mut SceneDraw,
    doc: &Document,
    world_from_bone: &[Affine3A],
    style: &BoneStyle,
) {
    let bones = doc.skeleton.bones();
    if world_from_bone.len() != bones.len() {
        return;
    }
    let (lines, solids) = if style.xray {
        (&mut scene.overlay_lines, &mut scene.overlay_solids)
    } else {
        (&mut scene.lines, &mut scene.solids)
    };
    for (b, (bone, world)) in bones.iter().zip(world_from_bone).enumerate() {
        let color = if style.selection == Some(b) {
            palette::BONE_ACTIVE
        } else if style.selected.contains(&b) {
            palette::BONE_SELECTED
        } else if style.chain.contains(&b) {
            BONE_CHAIN
        } else if style.hover == Some(b) {
            BONE_HOVERED
        } else {
            palette::BONE
        };
        let head = Vec3::from(world.translation);
        let length = world.transform_vector3(bone.tail).length();
        if is_point_bone(bone) {
            solids.sphere(head, joint_radius(0.3) * 1.3, color);
        } else {
            let matrix = Mat4::from(*world);
            solids.octahedral_bone(&matrix, Vec3::ZERO, bone.tail, color);
            let outline = if style.selection == Some(b) || style.selected.contains(&b) {
                palette::BONE_SELECTED
            } else {
                palette::BONE_OUTLINE
            };
            lines.octahedral_bone_outline(&matrix, Vec3::ZERO, bone.tail, outline, 1.2);
            solids.sphere(head, joint_radius(length), palette::JOINT);
        }
        if doc.pins.contains(&b) {
            draw_pin(lines, solids, head, length.max(0.1));
        }
    }
    if let Some(b) = style.selection.filter(|&b| b < bones.len()) {
        draw_joint_guides(&mut scene.overlay_lines, doc, world_from_bone, b);
    }
}

/// A pin: an orange ball with a ring around the bone's head.
fn draw_pin(lines: &mut LineList, solids: &mut SolidList, head: Vec3, length: f32) {
    let radius = joint_radius(length) * 1.6;
    solids.sphere(head, radius, PIN);
    lines.circle(head, Vec3::Y, radius * 2.2, PIN, 2.0);
}

/// The hinge axis and range arc, the slider rail, or the swing cone of a cone-limited ball, of
/// bone `b`.
fn draw_joint_guides(lines: &mut LineList, doc: &Document, world_from_bone: &[Affine3A], b: usize) {
    let skeleton = &doc.skeleton;
    let bone = &skeleton.bones()[b];
    let world = world_from_bone[b];
    let head = Vec3::from(world.translation);
    let size = world.transform_vector3(bone.tail).length().max(0.08);
    match &bone.joint {
        Joint::Hinge { axis, limit } => {
            let joint = world_from_joint(skeleton, world_from_bone, &doc.pose, b);
            draw_hinge_guide(lines, &joint, bone, head, size, (axis, limit.as_ref()));
        }
        Joint::Slider { axis, limit } => {
            let parent = world_from_parent(skeleton, world_from_bone, b);
            let axis_parent = Vec3::from(axis.map(|a| a as f32));
            let center = parent.transform_point3(bone.offset);
            let (from, to) = limit.map_or((-1.0, 1.0), |l| (l.min as f32, l.max as f32));
            let a = center + parent.transform_vector3(axis_parent * from);
            let c = center + parent.transform_vector3(axis_parent * to);
            lines.wide_line(a, c, JOINT_AXIS, 2.5);
            let tick =
                any_perpendicular(parent.transform_vector3(axis_parent).normalize_or(Vec3::X))
                    * size
                    * 0.08;
            for end in [a, c] {
                lines.wide_line(end - tick, end + tick, JOINT_AXIS, 2.0);
            }
        }
        Joint::Ball {
            limits:
                BallLimits::Cone {
                    twist_axis,
                    max_swing,
                    ..
                },
            ..
        } if *max_swing < std::f64::consts::PI => {
            let joint = world_from_joint(skeleton, world_from_bone, &doc.pose, b);
            let axis = joint.transform_vector3(Vec3::from(twist_axis.map(|a| a as f32)));
            draw_swing_cone(
                lines,
                head,
                axis.normalize_or(Vec3::Y),
                *max_swing as f32,
                size,
            );
        }
        _ => {}
    }
}

/// A hinge's axis through `head` and its range arc (a full circle when unlimited); `joint` is the
/// world transform of the hinge's joint frame.
fn draw_hinge_guide(
    lines: &mut LineList,
    joint: &Affine3A,
    bone: &Bone,
    head: Vec3,
    size: f32,
    (axis, limit): (&[f64; 3], Option<&Limit>),
) {
    let axis_world = joint
        .transform_vector3(Vec3::from(axis.map(|a| a as f32)))
        .normalize_or(Vec3::Y);
    lines.wide_line(
        head - axis_world * size * 0.5,
        head + axis_world * size * 0.5,
        JOINT_AXIS,
        2.0,
    );
    // Angle 0 is where the tail points at θ = 0 (its direction in the joint frame).
    let tail_at_zero = joint.transform_vector3(bone.scale * bone.tail);
    let zero = tail_at_zero - axis_world * tail_at_zero.dot(axis_world);
    let zero = if zero.length() > 1e-6 {
        zero.normalize()
    } else {
        any_perpendicular(axis_world)
    };
    let radius = size * 0.45;
    let Some(l) = limit else {
        lines.circle(head, axis_world, radius, JOINT_RANGE, 1.5);
        return;
    };
    let arc = ArcShape {
        center: head,
        normal: axis_world,
        zero_direction: zero,
        radius,
        from: l.min as f32,
        to: l.max as f32,
    };
    lines.arc(&arc, JOINT_RANGE, 2.0);
    for end in [l.min as f32, l.max as f32] {
        if let Some(p) = arc.point_at(end) {
            lines.line(head, p, JOINT_RANGE);
        }
    }
}

/// Generator lines of a swing cone around `axis` (unit, world) with apex at `head`: the bone
/// may point anywhere inside it. Its rim is `size` (the bone length) from the apex.
fn draw_swing_cone(lines: &mut LineList, head: Vec3, axis: Vec3, max_swing: f32, size: f32) {
    const GENERATORS: usize = 12;
    let slant = size;
    let (s, c) = max_swing.sin_cos();
    let center = head + axis * (slant * c);
    let u = any_perpendicular(axis);
    let v = axis.cross(u);
    lines.circle(center, axis, slant * s, JOINT_RANGE, 1.5);
    for i in 0..GENERATORS {
        let a = i as f32 * std::f32::consts::TAU / GENERATORS as f32;
        let rim = center + (u * a.cos() + v * a.sin()) * (slant * s);
        lines.line(head, rim, JOINT_RANGE);
    }
}

/// Appends a light ghost of the skeleton (onion skin) at `world_from_bone`: outlines only.
pub fn draw_ghost(lines: &mut LineList, doc: &Document, world_from_bone: &[Affine3A], color: Rgba) {
    for (bone, world) in doc.skeleton.bones().iter().zip(world_from_bone) {
        if is_point_bone(bone) {
            continue;
        }
        lines.octahedral_bone_outline(&Mat4::from(*world), Vec3::ZERO, bone.tail, color, 1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fk;
    use crate::model::rigs;

    #[test]
    fn a_cone_limited_ball_shows_its_swing_cone_around_the_twist_axis() {
        let skeleton = rigs::tentacle();
        let b = skeleton.bone_index("seg03").expect("the rig has seg03");
        let mut doc = Document::new("t", skeleton);
        // Bend the chain so that the cone axis is not simply +Y in the world.
        let q = crate::model::random::random_pose(
            &doc.skeleton,
            &mut crate::model::random::Rng::new(4),
            true,
        );
        doc.pose = q;
        let world = fk::world_transforms(&doc.skeleton, &doc.pose);
        let mut lines = LineList::default();
        draw_joint_guides(&mut lines, &doc, &world, b);
        assert!(!lines.is_empty());
        let head = Vec3::from(world[b].translation);
        let joint = world_from_joint(&doc.skeleton, &world, &doc.pose, b);
        let axis = joint.transform_vector3(Vec3::Y).normalize();
        // Every generator runs from the apex at 50° from the axis.
        let generators: Vec<_> = lines
            .vertices
            .chunks_exact(2)
            .filter(|s| (Vec3::from(s[0].pos) - head).length() < 1e-6)
            .collect();
        assert_eq!(generators.len(), 12);
        for s in generators {
            let d = (Vec3::from(s[1].pos) - head).normalize();
            assert!((d.angle_between(axis).to_degrees() - 50.0).abs() < 0.01);
        }
    }
}
