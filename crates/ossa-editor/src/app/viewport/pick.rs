//! Picking bones under the cursor along their whole length: the screen-space distance from the
//! cursor to each bone's projected segment head → tail (a point-like bone is its head), within a
//! tolerance that grows with the bone's drawn width; among the hits the one nearest to the camera
//! wins (depth at the closest point, plus the pixel miss converted to meters as a tie-break).

use glam::{Affine3A, Vec2, Vec3};

use crate::app::camera::{Camera, ViewportRect};
use crate::app::render::bone_shape::WAIST_FRACTION;
use crate::model::skeleton::Bone;

/// Smallest pick tolerance around a bone's projected segment, points.
pub const PICK_RADIUS_PX: f32 = 7.0;

/// Below this length (meters, in the bone frame) a bone is drawn and picked as a point.
pub const POINT_BONE_LENGTH: f32 = 1e-6;

/// A bone under the cursor.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Pick {
    /// The bone.
    pub bone: usize,
    /// Where along head → tail the closest point lies (0 = head, 1 = tail).
    pub along: f32,
    /// The closest point in world meters.
    pub point: Vec3,
    /// Screen distance from the cursor to the projected segment, points.
    pub distance_px: f32,
    /// Distance of `point` from the eye along the view direction, meters.
    pub depth: f32,
}

/// The world head and tail of `bone` placed by `world_from_bone`.
pub fn bone_segment(world_from_bone: &Affine3A, bone: &Bone) -> (Vec3, Vec3) {
    let head = Vec3::from(world_from_bone.translation);
    (head, world_from_bone.transform_point3(bone.tail))
}

/// The bones whose head or tip lies on screen inside the box with corners `a` and `b`
/// (points), in skeleton order.
pub fn bones_in_box(
    camera: &Camera,
    viewport: ViewportRect,
    world_from_bone: &[Affine3A],
    bones: &[Bone],
    (a, b): (Vec2, Vec2),
) -> Vec<usize> {
    let (lo, hi) = (a.min(b), a.max(b));
    let inside = |p: Vec3| {
        camera
            .world_to_screen(p, viewport)
            .is_some_and(|s| s.cmpge(lo).all() && s.cmple(hi).all())
    };
    world_from_bone
        .iter()
        .zip(bones)
        .enumerate()
        .filter(|(_, (world, bone))| {
            let (head, tip) = bone_segment(world, bone);
            inside(head) || inside(tip)
        })
        .map(|(i, _)| i)
        .collect()
}

/// Whether `bone` has (almost) no length and is drawn as a sphere.
pub fn is_point_bone(bone: &Bone) -> bool {
    bone.tail.length() < POINT_BONE_LENGTH
}

/// The point of the segment `a`–`b` nearest to `p` as a fraction along it (0 for a point).
pub fn closest_fraction(a: Vec2, b: Vec2, p: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= f32::EPSILON {
        0.0
    } else {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    }
}

/// The bone under `cursor` (screen points), or `None` when no bone is within its tolerance.
/// `world_from_bone` and `bones` are parallel; bones behind a perspective camera are skipped.
pub fn pick_bone(
    camera: &Camera,
    viewport: ViewportRect,
    world_from_bone: &[Affine3A],
    bones: &[Bone],
    cursor: Vec2,
) -> Option<Pick> {
    let mut best: Option<(f32, Pick)> = None;
    for (index, (world, bone)) in world_from_bone.iter().zip(bones).enumerate() {
        let Some(pick) = pick_one(camera, viewport, world, bone, index, cursor) else {
            continue;
        };
        let meters_per_px = camera.world_per_pixel(pick.point, viewport.size.y);
        let cost = pick.depth + pick.distance_px * meters_per_px;
        if best.is_none_or(|(c, _)| cost < c) {
            best = Some((cost, pick));
        }
    }
    best.map(|(_, pick)| pick)
}

/// How far from `cursor` one bone is, if within its tolerance.
fn pick_one(
    camera: &Camera,
    viewport: ViewportRect,
    world: &Affine3A,
    bone: &Bone,
    index: usize,
    cursor: Vec2,
) -> Option<Pick> {
    let (head, tail) = bone_segment(world, bone);
    let head_px = camera.world_to_screen(head, viewport)?;
    let (tail_px, tolerance) = if is_point_bone(bone) {
        let radius = joint_radius_px(camera, viewport, head, None);
        (head_px, radius.max(PICK_RADIUS_PX))
    } else {
        let tail_px = camera.world_to_screen(tail, viewport)?;
        (
            tail_px,
            (WAIST_FRACTION * 1.2 * head_px.distance(tail_px)).max(PICK_RADIUS_PX),
        )
    };
    let along = closest_fraction(head_px, tail_px, cursor);
    let distance_px = cursor.distance(head_px.lerp(tail_px, along));
    if distance_px.is_nan() || distance_px > tolerance {
        return None;
    }
    let point = head.lerp(tail, along);
    let depth = (point - camera.eye()).dot(camera.forward());
    Some(Pick {
        bone: index,
        along,
        point,
        distance_px,
        depth,
    })
}

/// On-screen radius (points) of a joint sphere at `center`: a fraction of the bone length when
/// given, else a fixed size.
pub fn joint_radius_px(
    camera: &Camera,
    viewport: ViewportRect,
    center: Vec3,
    length: Option<f32>,
) -> f32 {
    let meters_per_px = camera
        .world_per_pixel(center, viewport.size.y)
        .max(f32::MIN_POSITIVE);
    match length {
        Some(l) => (joint_radius(l) / meters_per_px).max(3.0),
        None => 6.0,
    }
}

/// World radius of a joint sphere for a bone of `length` meters.
pub fn joint_radius(length: f32) -> f32 {
    (0.06 * length).clamp(0.004, 0.04)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::fk::world_transforms;
    use crate::model::rigs;

    fn front_camera() -> (Camera, ViewportRect) {
        let camera = Camera {
            target: Vec3::new(0.0, 0.9, 0.0),
            yaw: 0.0,
            pitch: 0.0,
            distance: 4.0,
            ..Camera::default()
        };
        (camera, ViewportRect::from_size(Vec2::new(800.0, 600.0)))
    }

    #[test]
    fn the_middle_of_a_long_bone_picks_it() {
        let skeleton = rigs::humanoid();
        let world = world_transforms(&skeleton, &skeleton.rest_pose());
        let (camera, vp) = front_camera();
        let thigh = skeleton.bone_index("thigh_l").expect("the rig has thigh_l");
        let (head, tail) = bone_segment(&world[thigh], &skeleton.bones()[thigh]);
        let middle = camera
            .world_to_screen(head.lerp(tail, 0.5), vp)
            .unwrap_or(Vec2::ZERO);
        let pick = pick_bone(
            &camera,
            vp,
            &world,
            skeleton.bones(),
            middle + Vec2::new(3.0, 0.0),
        );
        assert_eq!(pick.map(|p| p.bone), Some(thigh));
        let along = pick.map_or(0.0, |p| p.along);
        assert!((along - 0.5).abs() < 0.02, "{along}");
        // Far from every bone: nothing.
        assert_eq!(
            pick_bone(&camera, vp, &world, skeleton.bones(), Vec2::new(5.0, 5.0)),
            None
        );
    }

    #[test]
    fn the_bone_nearer_to_the_camera_wins() {
        // Two parallel bones, one 1 m behind the other, drawn over each other from the front.
        let bones = vec![
            Bone::new("back", None, Vec3::ZERO, crate::model::joint::Joint::Fixed)
                .with_tail(Vec3::Y),
            Bone::new("front", None, Vec3::ZERO, crate::model::joint::Joint::Fixed)
                .with_tail(Vec3::Y),
        ];
        let world = [
            Affine3A::from_translation(Vec3::new(0.0, 0.5, -1.0)),
            Affine3A::from_translation(Vec3::new(0.0, 0.5, 0.0)),
        ];
        let (camera, vp) = front_camera();
        let cursor = camera
            .world_to_screen(Vec3::new(0.0, 1.0, 0.0), vp)
            .unwrap_or(Vec2::ZERO);
        assert_eq!(
            pick_bone(&camera, vp, &world, &bones, cursor).map(|p| p.bone),
            Some(1)
        );
        let swapped = [world[1], world[0]];
        assert_eq!(
            pick_bone(&camera, vp, &swapped, &bones, cursor).map(|p| p.bone),
            Some(0)
        );
    }

    #[test]
    fn closest_fraction_is_the_foot_of_the_perpendicular() {
        let f = closest_fraction(Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(3.0, 4.0));
        assert!((f - 0.3).abs() < 1e-6);
        assert_eq!(
            closest_fraction(Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(-3.0, 4.0)),
            0.0
        );
        assert_eq!(closest_fraction(Vec2::ONE, Vec2::ONE, Vec2::ZERO), 0.0);
    }
}
