//! Procedural skinned bodies for the built-in rigs, made from the skeleton's rest pose:
//! - the humanoid gets one closed capsule around every bone (radius per bone), about 5,000
//!   vertices;
//! - the `twist` rig gets one closed tube along its three bones, for showing the candy-wrapper
//!   collapse of LBS under twist and how DQS avoids it.
//!
//! Weights are computed automatically ([`auto_weights`]): every vertex belongs to the bone whose
//! surface made it and blends with that bone's parent and children with a smooth falloff in the
//! distance to their bone segments; at most four influences, normalized.
//!
//! Generated geometry is bounded whatever the skeleton (a project may give a bone a tail of
//! 1e9, or 100,000 bones): a capsule has at most [`MAX_CAPSULE_STEPS`] rings along its bone
//! (its resolution follows its vertex count, not its length), and a body at most
//! [`MAX_BODY_VERTICES`] vertices; bones past the limit get no capsule and
//! [`for_rig_noting`] says so. The cost is linear in the bones (each vertex blends with its
//! bone, its parent and at most [`MAX_CHILD_CANDIDATES`] children).
//!
//! The bodies are regenerated when a built-in rig is loaded rather than stored in `assets/`:
//! they are a pure function of the rig (deterministic, a few milliseconds), so storing them
//! would only add megabytes of numbers to the project files that could go stale.

use glam::{Affine3A, Vec3};

use super::fk;
use super::mesh::{Geometry, Influences, Skin, SkinnedMesh};
use super::rigs::Rig;
use super::skeleton::Skeleton;

/// Vertices around every capsule or tube.
const SEGMENTS: usize = 16;

/// Most vertices of one generated body (the humanoid's has about 5,000).
pub const MAX_BODY_VERTICES: usize = 250_000;

/// Most rings along one capsule's bone (a ring every 3 cm up to this many).
pub const MAX_CAPSULE_STEPS: usize = 64;

/// Most rings along the twist tube.
const MAX_TUBE_STEPS: usize = 4096;

/// Most children of a bone whose segments a vertex of the bone blends with (the nearest ones).
pub const MAX_CHILD_CANDIDATES: usize = 8;

/// The bodies of the built-in rig `rig` (empty for rigs without one).
pub fn for_rig(rig: Rig, skeleton: &Skeleton) -> Vec<SkinnedMesh> {
    for_rig_noting(rig, skeleton, &mut Vec::new())
}

/// [`for_rig`], appending to `warnings` what was left out to stay within the limits (a body
/// stopped at [`MAX_BODY_VERTICES`]).
pub fn for_rig_noting(
    rig: Rig,
    skeleton: &Skeleton,
    warnings: &mut Vec<String>,
) -> Vec<SkinnedMesh> {
    let body = match rig {
        Rig::Humanoid => humanoid_body_noting(skeleton, warnings),
        Rig::Twist if skeleton.len() > MAX_TUBE_BONES => {
            warnings.push(format!(
                "body mesh: the twist tube is made for at most {MAX_TUBE_BONES} bones, this skeleton has {}; no tube",
                skeleton.len()
            ));
            None
        }
        Rig::Twist => twist_body(skeleton),
        Rig::Arm | Rig::Gimbal | Rig::Tentacle => None,
    };
    body.into_iter().collect()
}

/// Most bones of a skeleton the twist tube is made for (each tube vertex looks for its nearest
/// bone).
pub const MAX_TUBE_BONES: usize = 256;

/// Capsule radius of each humanoid bone, meters.
fn humanoid_radius(bone: &str) -> f32 {
    let base = bone.trim_end_matches("_l").trim_end_matches("_r");
    match base {
        "hip" => 0.13,
        "spine" => 0.12,
        "chest" => 0.14,
        "neck" => 0.05,
        "head" => 0.1,
        "clavicle" => 0.05,
        "shoulder" => 0.05,
        "elbow" => 0.04,
        "hand" => 0.035,
        "thigh" => 0.075,
        "knee" => 0.055,
        "foot" => 0.045,
        "toe" => 0.03,
        _ => 0.04,
    }
}

/// A bone segment in world rest coordinates.
#[derive(Clone, Copy, Debug)]
struct Segment {
    head: Vec3,
    tail: Vec3,
}

impl Segment {
    fn distance(&self, p: Vec3) -> f32 {
        let d = self.tail - self.head;
        let t = if d.length_squared() > 0.0 {
            ((p - self.head).dot(d) / d.length_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (self.head + d * t)).length()
    }
}

fn segments(skeleton: &Skeleton, world_from_bone: &[Affine3A]) -> Vec<Segment> {
    skeleton
        .bones()
        .iter()
        .zip(world_from_bone)
        .map(|(b, m)| Segment {
            head: m.translation.into(),
            tail: m.transform_point3(b.tail),
        })
        .collect()
}

/// Smooth weights for vertices `positions` owned by bones `owners`: candidates are the owner,
/// its parent and its children; candidate `c` gets `1 − smoothstep((d_c − d_min) / width)`
/// where `d` is the distance to the bone segment and `width` the smaller blend width of the
/// owner and `c` (a thin limb does not reach far into the trunk). At most
/// four influences, normalized. Joint slot = bone index.
pub fn auto_weights(
    skeleton: &Skeleton,
    positions: &[Vec3],
    owners: &[usize],
    blend_width: impl Fn(usize) -> f32,
) -> Influences {
    Influences::from_lists(&weight_lists(skeleton, positions, owners, blend_width), 4).0
}

/// The per-vertex (joint, weight) lists of [`auto_weights`], not yet normalized.
fn weight_lists(
    skeleton: &Skeleton,
    positions: &[Vec3],
    owners: &[usize],
    blend_width: impl Fn(usize) -> f32,
) -> Vec<Vec<(u16, f32)>> {
    let world_from_bone = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let segs = segments(skeleton, &world_from_bone);
    let candidates_of = candidates(skeleton, &segs);
    positions
        .iter()
        .zip(owners)
        .map(|(&p, &owner)| {
            let candidates = &candidates_of[owner];
            let d: Vec<f32> = candidates.iter().map(|&c| segs[c].distance(p)).collect();
            let d_min = d.iter().copied().fold(f32::INFINITY, f32::min);
            candidates
                .iter()
                .zip(&d)
                .map(|(&c, &dc)| {
                    let width = blend_width(owner).min(blend_width(c)).max(1e-6);
                    let s = ((dc - d_min) / width).clamp(0.0, 1.0);
                    (c as u16, 1.0 - s * s * (3.0 - 2.0 * s))
                })
                .collect()
        })
        .collect()
}

/// Per bone, the bones its vertices blend with: itself, its parent and its
/// [`MAX_CHILD_CANDIDATES`] children nearest its tail; only bones a joint slot (u16) can name.
fn candidates(skeleton: &Skeleton, segs: &[Segment]) -> Vec<Vec<usize>> {
    let bones = skeleton.bones();
    let slot = |b: &usize| u16::try_from(*b).is_ok();
    let mut children = vec![Vec::new(); bones.len()];
    for (i, b) in bones.iter().enumerate() {
        if let Some(p) = b.parent {
            children[p].push(i);
        }
    }
    children
        .into_iter()
        .enumerate()
        .map(|(owner, mut kids)| {
            let tail = segs[owner].tail;
            if kids.len() > MAX_CHILD_CANDIDATES {
                let near = |c: &usize| segs[*c].head.distance_squared(tail);
                kids.select_nth_unstable_by(MAX_CHILD_CANDIDATES, |a, b| {
                    near(a).total_cmp(&near(b))
                });
                kids.truncate(MAX_CHILD_CANDIDATES);
            }
            std::iter::once(owner)
                .chain(bones[owner].parent)
                .chain(kids)
                .filter(slot)
                .collect()
        })
        .collect()
}

/// Appends a closed surface of revolution about the segment `head → tail`: `profile` lists
/// (position along the axis from `head`, radius) from pole to pole (radius 0 at both ends).
fn revolve(
    head: Vec3,
    tail: Vec3,
    profile: &[(f32, f32)],
    positions: &mut Vec<Vec3>,
    indices: &mut Vec<u32>,
) {
    let axis = (tail - head).try_normalize().unwrap_or(Vec3::Y);
    let side = axis.any_orthonormal_vector();
    let up = axis.cross(side);
    let first = positions.len() as u32;
    // Pole, rings, pole.
    let last = profile.len() - 1;
    positions.push(head + axis * profile[0].0);
    for &(along, radius) in &profile[1..last] {
        for s in 0..SEGMENTS {
            let a = std::f32::consts::TAU * s as f32 / SEGMENTS as f32;
            positions.push(head + axis * along + (side * a.cos() + up * a.sin()) * radius);
        }
    }
    positions.push(head + axis * profile[last].0);
    let rings = (last - 1) as u32;
    let seg = SEGMENTS as u32;
    let ring = |r: u32, s: u32| first + 1 + r * seg + s % seg;
    let end_pole = first + 1 + rings * seg;
    for s in 0..seg {
        indices.extend([first, ring(0, s + 1), ring(0, s)]);
        for r in 0..rings.saturating_sub(1) {
            let (a, b, c, d) = (
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s),
                ring(r + 1, s + 1),
            );
            indices.extend([a, b, d, a, d, c]);
        }
        indices.extend([end_pole, ring(rings - 1, s), ring(rings - 1, s + 1)]);
    }
}

/// Profile of a capsule of `radius` around a segment of `length`.
fn capsule_profile(length: f32, radius: f32) -> Vec<(f32, f32)> {
    const CAP_RINGS: usize = 4;
    let mut p = Vec::new();
    for i in 0..=CAP_RINGS {
        let a = std::f32::consts::FRAC_PI_2 * i as f32 / CAP_RINGS as f32;
        p.push((-radius * a.cos(), radius * a.sin()));
    }
    // Bounded by the vertex count, not the length (a tail of 1e9 is still 64 rings).
    let steps = ((length / 0.03).ceil().min(MAX_CAPSULE_STEPS as f32) as usize).max(1);
    for i in 1..steps {
        p.push((length * i as f32 / steps as f32, radius));
    }
    for i in (0..=CAP_RINGS).rev() {
        let a = std::f32::consts::FRAC_PI_2 * i as f32 / CAP_RINGS as f32;
        p.push((length + radius * a.cos(), radius * a.sin()));
    }
    p
}

/// A skinned mesh over all bones of `skeleton`, with vertices given in world rest space.
fn bind(
    name: &str,
    skeleton: &Skeleton,
    positions: Vec<Vec3>,
    indices: Vec<u32>,
    influences: Influences,
) -> Option<SkinnedMesh> {
    let world_from_bone = fk::world_transforms(skeleton, &skeleton.rest_pose());
    // Joint slot = bone index, so the skin lists the bones a u16 slot can name.
    let joints = skeleton.len().min(usize::from(u16::MAX) + 1);
    let skin = Skin {
        bones: (0..joints).collect(),
        bone_from_mesh: world_from_bone[..joints]
            .iter()
            .map(Affine3A::inverse)
            .collect(),
    };
    SkinnedMesh::skinned(
        name,
        0,
        0,
        Geometry {
            positions,
            normals: None,
            indices,
        },
        skin,
        influences,
    )
    .ok()
}

/// Vertices [`revolve`] makes of a profile of `points` entries.
fn revolved_vertices(points: usize) -> usize {
    2 + SEGMENTS * points.saturating_sub(2)
}

/// The humanoid's body: a capsule around every bone with a tail (see the module notes).
pub fn humanoid_body(skeleton: &Skeleton) -> Option<SkinnedMesh> {
    humanoid_body_noting(skeleton, &mut Vec::new())
}

/// [`humanoid_body`], appending a warning to `warnings` when bones were left without a capsule
/// to stay within [`MAX_BODY_VERTICES`] (or because a joint slot cannot name them).
pub fn humanoid_body_noting(
    skeleton: &Skeleton,
    warnings: &mut Vec<String>,
) -> Option<SkinnedMesh> {
    let world_from_bone = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let segs = segments(skeleton, &world_from_bone);
    let radius: Vec<f32> = skeleton
        .bones()
        .iter()
        .map(|b| humanoid_radius(&b.name))
        .collect();
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    let mut owners = Vec::new();
    let mut left_out = 0usize;
    // The face's vertices are kept free within the budget.
    let budget = MAX_BODY_VERTICES - 3 * revolved_vertices(MAX_CAPSULE_STEPS + 9);
    for (b, seg) in segs.iter().enumerate() {
        let length = (seg.tail - seg.head).length();
        if !(length >= 1e-6 && length.is_finite()) {
            continue;
        }
        let profile = capsule_profile(length, radius[b]);
        if positions.len() + revolved_vertices(profile.len()) > budget || u16::try_from(b).is_err()
        {
            left_out += 1;
            continue;
        }
        let before = positions.len();
        revolve(seg.head, seg.tail, &profile, &mut positions, &mut indices);
        owners.resize(owners.len() + positions.len() - before, b);
    }
    if left_out > 0 {
        warnings.push(format!(
            "body mesh: {left_out} of {} bones have no capsule, to keep the generated body within {MAX_BODY_VERTICES} vertices",
            skeleton.len()
        ));
    }
    let mut lists = weight_lists(skeleton, &positions, &owners, |b| radius[b]);
    if let Some(head) = skeleton.bone_index("head") {
        // The face is rigid on the head.
        face(segs[head], radius[head], &mut positions, &mut indices);
        lists.resize(positions.len(), vec![(head as u16, 1.0)]);
    }
    let (influences, _) = Influences::from_lists(&lists, 4);
    bind("body", skeleton, positions, indices, influences)
}

/// A nose and two eyes on the front (+Z) of the head capsule around `head` of `radius`, so that
/// a turn of the head shows.
fn face(head: Segment, radius: f32, positions: &mut Vec<Vec3>, indices: &mut Vec<u32>) {
    let up = (head.tail - head.head).try_normalize().unwrap_or(Vec3::Y);
    let center = head.head.lerp(head.tail, 0.6);
    let front = Vec3::Z;
    let nose_from = center + front * (radius * 0.6);
    let nose_to = center + front * (radius + 0.035) - up * 0.012;
    let nose = capsule_profile((nose_to - nose_from).length(), 0.022);
    revolve(nose_from, nose_to, &nose, positions, indices);
    let eye_radius = 0.017;
    for side in [-1.0, 1.0] {
        let offset = Vec3::X * (side * radius * 0.4) + up * (radius * 0.35);
        let depth = (radius * radius - offset.length_squared()).max(0.0).sqrt();
        let eye = center + offset + front * (depth - eye_radius * 0.3);
        let ball = capsule_profile(0.002, eye_radius);
        revolve(eye, eye + front * 0.002, &ball, positions, indices);
    }
}

/// Radius of the twist rig's tube.
pub const TWIST_RADIUS: f32 = 0.25;

/// Rings of the twist tube per unit length.
const TWIST_RINGS_PER_UNIT: f32 = 20.0;

/// The twist rig's body: one closed tube of radius [`TWIST_RADIUS`] from the first bone's head to
/// the last bone's tail, flat caps; each vertex owned by the nearest bone segment.
pub fn twist_body(skeleton: &Skeleton) -> Option<SkinnedMesh> {
    let world_from_bone = fk::world_transforms(skeleton, &skeleton.rest_pose());
    let segs = segments(skeleton, &world_from_bone);
    let (start, end) = (segs.first()?.head, segs.last()?.tail);
    let length = (end - start).length();
    let steps = (length * TWIST_RINGS_PER_UNIT)
        .round()
        .clamp(1.0, MAX_TUBE_STEPS as f32) as usize;
    let mut profile = vec![(0.0, 0.0)];
    profile.extend((0..=steps).map(|i| (length * i as f32 / steps as f32, TWIST_RADIUS)));
    profile.push((length, 0.0));
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    revolve(start, end, &profile, &mut positions, &mut indices);
    let owners: Vec<usize> = positions
        .iter()
        .map(|&p| {
            // Nearest bone by distance to the axis segment; ties go to the earlier bone.
            (0..segs.len())
                .min_by(|&a, &b| segs[a].distance(p).total_cmp(&segs[b].distance(p)))
                .unwrap_or(0)
        })
        .collect();
    let influences = auto_weights(skeleton, &positions, &owners, |_| TWIST_RADIUS);
    bind("tube", skeleton, positions, indices, influences)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigs;

    #[test]
    fn the_humanoid_has_a_nose_that_turns_with_the_head() {
        let skeleton = rigs::humanoid();
        let body = humanoid_body(&skeleton).unwrap_or_else(|| panic!("a body"));
        let head = skeleton.bone_index("head").unwrap_or(0);
        let world = fk::world_transforms(&skeleton, &skeleton.rest_pose());
        let head_pos = Vec3::from(world[head].translation);
        // The frontmost vertex of the head region sticks out in front of the head capsule.
        let near_head = |p: &Vec3| (p.y - head_pos.y).abs() < 0.2 && p.x.abs() < 0.1;
        let nose = body
            .positions()
            .iter()
            .enumerate()
            .filter(|(_, p)| near_head(p))
            .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
            .map(|(v, p)| (v, *p))
            .unwrap_or_else(|| panic!("head vertices"));
        assert!(nose.1.z > humanoid_radius("head") + 0.03, "{:?}", nose.1);
        let on_head: f32 = body
            .influences()
            .of_vertex(nose.0)
            .filter(|(j, _)| usize::from(*j) == head)
            .map(|(_, w)| w)
            .sum();
        assert!(on_head > 0.99, "the nose moves with the head: {on_head}");
    }
}
