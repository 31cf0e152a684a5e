//! Built-in rigs, made by code. Their serialized form lives under `assets/` (a test keeps the two
//! equal) and `builtin:NAME` loads them.

use std::f64::consts::PI;

use glam::Vec3;

use super::joint::{BallLimits, Chart, Joint, Limit};
use super::rotation::EulerOrder;
use super::skeleton::{Bone, Skeleton};

/// One of the built-in rigs.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Rig {
    /// [`humanoid`]: a 22-bone character in T-pose.
    Humanoid,
    /// [`arm`]: an industrial arm (slider carriage, turret, hinges).
    Arm,
    /// [`gimbal`]: one Euler ball, for showing gimbal lock.
    Gimbal,
    /// [`tentacle`]: a 12-segment ball-joint chain.
    Tentacle,
    /// [`twist`]: three bones along X with a tube body (LBS vs DQS under twist).
    Twist,
}

impl Rig {
    /// Every built-in rig, in menu order.
    pub const ALL: [Rig; 5] = [
        Rig::Humanoid,
        Rig::Arm,
        Rig::Gimbal,
        Rig::Tentacle,
        Rig::Twist,
    ];

    /// The rig's name, as `builtin:NAME` and the menus spell it.
    pub const fn name(self) -> &'static str {
        match self {
            Rig::Humanoid => "humanoid",
            Rig::Arm => "arm",
            Rig::Gimbal => "gimbal",
            Rig::Tentacle => "tentacle",
            Rig::Twist => "twist",
        }
    }

    /// The rig called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Rig> {
        Rig::ALL.into_iter().find(|rig| rig.name() == name)
    }

    /// The rig's skeleton, made by its builder ([`humanoid`], [`arm`], …).
    pub fn skeleton(self) -> Skeleton {
        match self {
            Rig::Humanoid => humanoid(),
            Rig::Arm => arm(),
            Rig::Gimbal => gimbal(),
            Rig::Tentacle => tentacle(),
            Rig::Twist => twist(),
        }
    }
}

impl std::fmt::Display for Rig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a built-in rig's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("no such built-in rig (known: {})", BUILTIN_RIGS.join(", "))]
pub struct UnknownRig {
    /// The name asked for.
    pub name: String,
}

impl std::str::FromStr for Rig {
    type Err = UnknownRig;

    fn from_str(name: &str) -> Result<Rig, UnknownRig> {
        Rig::from_name(name).ok_or_else(|| UnknownRig {
            name: name.to_string(),
        })
    }
}

/// The names of the built-in rigs ([`Rig::ALL`]'s names).
pub const BUILTIN_RIGS: &[&str] = &{
    let mut names = [""; Rig::ALL.len()];
    let mut i = 0;
    while i < names.len() {
        names[i] = Rig::ALL[i].name();
        i += 1;
    }
    names
};

/// The built-in rig called `name`, if there is one.
pub fn builtin(name: &str) -> Option<Skeleton> {
    Rig::from_name(name).map(Rig::skeleton)
}

fn deg(d: f64) -> f64 {
    d * PI / 180.0
}

fn range_deg(min: f64, max: f64) -> Option<Limit> {
    Some(Limit::new(deg(min), deg(max)))
}

/// A ball joint on an Euler chart with per-angle ranges in degrees.
fn euler_ball(order: EulerOrder, ranges: [(f64, f64); 3]) -> Joint {
    Joint::Ball {
        chart: Chart::Euler { order },
        limits: BallLimits::Euler {
            ranges: ranges.map(|(a, b)| range_deg(a, b)),
        },
    }
}

/// Mirror image (across the body's YZ plane) of a left-side joint: rotations about Y and Z
/// change sign, rotations about X keep it; hinge axes are mirrored.
fn mirror(joint: &Joint) -> Joint {
    let flip = |r: Option<Limit>| r.map(|l| Limit::new(-l.max, -l.min));
    match joint {
        Joint::Ball {
            chart: Chart::Euler { order },
            limits: BallLimits::Euler { ranges },
        } => {
            let mut mirrored = *ranges;
            for (i, axis) in order.axes().iter().enumerate() {
                if *axis != 0 {
                    mirrored[i] = flip(ranges[i]);
                }
            }
            Joint::Ball {
                chart: Chart::Euler { order: *order },
                limits: BallLimits::Euler { ranges: mirrored },
            }
        }
        // A rotation about axis a mirrors to one about M·a by the opposite angle: about −(M·a)
        // by the same angle. M·a flips x, so the stored axis becomes (x, −y, −z).
        Joint::Hinge { axis, limit } => Joint::Hinge {
            axis: [axis[0], -axis[1], -axis[2]],
            limit: *limit,
        },
        other => other.clone(),
    }
}

fn mirror_x(v: Vec3) -> Vec3 {
    Vec3::new(-v.x, v.y, v.z)
}

struct RigBuilder {
    bones: Vec<Bone>,
}

impl RigBuilder {
    fn add(
        &mut self,
        name: &str,
        parent: Option<&str>,
        offset: Vec3,
        tail: Vec3,
        joint: Joint,
    ) -> usize {
        let parent = parent.map(|p| self.index(p));
        self.bones
            .push(Bone::new(name, parent, offset, joint).with_tail(tail));
        self.bones.len() - 1
    }

    fn index(&self, name: &str) -> usize {
        self.bones
            .iter()
            .position(|b| b.name == name)
            .unwrap_or_else(|| unreachable!("built-in parent '{name}' exists"))
    }

    fn build(self, effectors: &[&str]) -> Skeleton {
        let names: Vec<String> = effectors.iter().map(|s| s.to_string()).collect();
        Skeleton::with_effectors(self.bones, &names)
            .unwrap_or_else(|e| unreachable!("built-in rig is valid: {e}"))
    }

    /// Appends the mirror image of the left-side bones `names` (in order) as `_r` bones; called
    /// right after the left side so that the bones stay in depth-first order.
    fn mirror_side(&mut self, names: &[&str]) {
        for name in names {
            let left = self.bones[self.index(name)].clone();
            let parent_name = left.parent.map(|p| self.bones[p].name.replace("_l", "_r"));
            let right_name = name.replace("_l", "_r");
            self.add(
                &right_name,
                parent_name.as_deref(),
                mirror_x(left.offset),
                mirror_x(left.tail),
                mirror(&left.joint),
            );
        }
    }
}

/// A 22-bone humanoid in T-pose (meters, +Y up, facing +Z, its left at +X): free root, ball
/// spine, neck, head, clavicles, shoulders, wrists, hips and ankles with anatomical Euler ranges,
/// hinge elbows, knees and toes. End effectors: hands, feet, head.
pub fn humanoid() -> Skeleton {
    let mut r = RigBuilder { bones: Vec::new() };
    humanoid_trunk(&mut r);
    humanoid_left_arm(&mut r);
    r.mirror_side(&["clavicle_l", "shoulder_l", "elbow_l", "hand_l"]);
    humanoid_left_leg(&mut r);
    r.mirror_side(&["thigh_l", "knee_l", "foot_l", "toe_l"]);
    r.build(&["hand_l", "hand_r", "foot_l", "foot_r", "head"])
}

/// The humanoid's free root `hip` and the ball joints up its middle to the `head`.
fn humanoid_trunk(r: &mut RigBuilder) {
    r.add(
        "hip",
        None,
        Vec3::new(0.0, 0.95, 0.0),
        Vec3::new(0.0, 0.1, 0.0),
        Joint::Free {
            chart: Chart::Euler {
                order: EulerOrder::YXZ,
            },
        },
    );
    let trunk = [(-30.0, 45.0), (-30.0, 30.0), (-35.0, 35.0)];
    r.add(
        "spine",
        Some("hip"),
        Vec3::new(0.0, 0.1, 0.0),
        Vec3::new(0.0, 0.17, 0.0),
        euler_ball(EulerOrder::XZY, trunk),
    );
    r.add(
        "chest",
        Some("spine"),
        Vec3::new(0.0, 0.17, 0.0),
        Vec3::new(0.0, 0.2, 0.0),
        euler_ball(EulerOrder::XZY, trunk),
    );
    r.add(
        "neck",
        Some("chest"),
        Vec3::new(0.0, 0.2, 0.0),
        Vec3::new(0.0, 0.1, 0.0),
        euler_ball(
            EulerOrder::XZY,
            [(-40.0, 50.0), (-35.0, 35.0), (-50.0, 50.0)],
        ),
    );
    r.add(
        "head",
        Some("neck"),
        Vec3::new(0.0, 0.1, 0.0),
        Vec3::new(0.0, 0.22, 0.0),
        euler_ball(
            EulerOrder::XZY,
            [(-40.0, 40.0), (-30.0, 30.0), (-60.0, 60.0)],
        ),
    );
}

/// The humanoid's left arm, from the clavicle to the hand.
fn humanoid_left_arm(r: &mut RigBuilder) {
    // Left arm along +X. Raising the arm is +z, swinging it forward is −y, twist is x.
    r.add(
        "clavicle_l",
        Some("chest"),
        Vec3::new(0.03, 0.16, 0.0),
        Vec3::new(0.14, 0.0, 0.0),
        euler_ball(
            EulerOrder::XYZ,
            [(-10.0, 10.0), (-20.0, 15.0), (-10.0, 30.0)],
        ),
    );
    r.add(
        "shoulder_l",
        Some("clavicle_l"),
        Vec3::new(0.14, 0.0, 0.0),
        Vec3::new(0.28, 0.0, 0.0),
        euler_ball(
            EulerOrder::XYZ,
            [(-90.0, 90.0), (-135.0, 45.0), (-85.0, 135.0)],
        ),
    );
    // Elbow flexion brings the forearm forward (+Z): a rotation about −Y for the left arm.
    r.add(
        "elbow_l",
        Some("shoulder_l"),
        Vec3::new(0.28, 0.0, 0.0),
        Vec3::new(0.25, 0.0, 0.0),
        Joint::Hinge {
            axis: [0.0, -1.0, 0.0],
            limit: range_deg(0.0, 150.0),
        },
    );
    r.add(
        "hand_l",
        Some("elbow_l"),
        Vec3::new(0.25, 0.0, 0.0),
        Vec3::new(0.09, 0.0, 0.0),
        euler_ball(
            EulerOrder::XYZ,
            [(-80.0, 80.0), (-30.0, 30.0), (-70.0, 80.0)],
        ),
    );
}

/// The humanoid's left leg, from the thigh to the toe.
fn humanoid_left_leg(r: &mut RigBuilder) {
    // Left leg along −Y. Flexing the hip forward is −x, abduction is +z, twist is y.
    r.add(
        "thigh_l",
        Some("hip"),
        Vec3::new(0.1, -0.05, 0.0),
        Vec3::new(0.0, -0.45, 0.0),
        euler_ball(
            EulerOrder::XZY,
            [(-120.0, 30.0), (-30.0, 60.0), (-45.0, 45.0)],
        ),
    );
    // Knee flexion brings the shin backward (−Z): a rotation about +X.
    r.add(
        "knee_l",
        Some("thigh_l"),
        Vec3::new(0.0, -0.45, 0.0),
        Vec3::new(0.0, -0.43, 0.0),
        Joint::Hinge {
            axis: [1.0, 0.0, 0.0],
            limit: range_deg(0.0, 150.0),
        },
    );
    r.add(
        "foot_l",
        Some("knee_l"),
        Vec3::new(0.0, -0.43, 0.0),
        Vec3::new(0.0, -0.05, 0.14),
        euler_ball(
            EulerOrder::XZY,
            [(-45.0, 30.0), (-20.0, 20.0), (-25.0, 25.0)],
        ),
    );
    r.add(
        "toe_l",
        Some("foot_l"),
        Vec3::new(0.0, -0.05, 0.14),
        Vec3::new(0.0, 0.0, 0.06),
        Joint::Hinge {
            axis: [1.0, 0.0, 0.0],
            limit: range_deg(-60.0, 30.0),
        },
    );
}

/// An industrial arm: a fixed base, a slider carriage on a rail, a turret, and hinges for
/// shoulder, elbow, wrist and tool roll, all with ranges. End effector: `tool`.
pub fn arm() -> Skeleton {
    let mut r = RigBuilder { bones: Vec::new() };
    r.add(
        "base",
        None,
        Vec3::ZERO,
        Vec3::new(0.0, 0.1, 0.0),
        Joint::Fixed,
    );
    r.add(
        "carriage",
        Some("base"),
        Vec3::new(0.0, 0.1, 0.0),
        Vec3::new(0.0, 0.15, 0.0),
        Joint::Slider {
            axis: [1.0, 0.0, 0.0],
            limit: Some(Limit::new(-1.0, 1.0)),
        },
    );
    r.add(
        "turret",
        Some("carriage"),
        Vec3::new(0.0, 0.15, 0.0),
        Vec3::new(0.0, 0.3, 0.0),
        Joint::Hinge {
            axis: [0.0, 1.0, 0.0],
            limit: range_deg(-170.0, 170.0),
        },
    );
    r.add(
        "shoulder",
        Some("turret"),
        Vec3::new(0.0, 0.3, 0.0),
        Vec3::new(0.0, 0.6, 0.0),
        Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: range_deg(-100.0, 100.0),
        },
    );
    r.add(
        "elbow",
        Some("shoulder"),
        Vec3::new(0.0, 0.6, 0.0),
        Vec3::new(0.5, 0.0, 0.0),
        Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: range_deg(-145.0, 145.0),
        },
    );
    r.add(
        "wrist",
        Some("elbow"),
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(0.15, 0.0, 0.0),
        Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: range_deg(-120.0, 120.0),
        },
    );
    r.add(
        "tool",
        Some("wrist"),
        Vec3::new(0.15, 0.0, 0.0),
        Vec3::new(0.1, 0.0, 0.0),
        Joint::Hinge {
            axis: [1.0, 0.0, 0.0],
            limit: range_deg(-180.0, 180.0),
        },
    );
    r.build(&["tool"])
}

/// One ball joint on the Euler chart ZYX (intrinsic) carrying a long bone with a fin, for
/// showing gimbal lock: at `gimbal.y = ±90°` the `z` and `x` angles turn about the same axis.
pub fn gimbal() -> Skeleton {
    let mut r = RigBuilder { bones: Vec::new() };
    r.add(
        "gimbal",
        None,
        Vec3::ZERO,
        Vec3::new(1.0, 0.0, 0.0),
        Joint::Ball {
            chart: Chart::Euler {
                order: EulerOrder::ZYX,
            },
            limits: BallLimits::None,
        },
    );
    r.add(
        "fin",
        Some("gimbal"),
        Vec3::new(0.8, 0.0, 0.0),
        Vec3::new(0.0, 0.25, 0.0),
        Joint::Fixed,
    );
    r.build(&["gimbal"])
}

/// A 12-segment ball-joint chain (quaternion charts, 50° swing cones, ±30° twist) standing up
/// along +Y, with a fixed `tip` bone at its end as the end effector.
pub fn tentacle() -> Skeleton {
    let mut r = RigBuilder { bones: Vec::new() };
    let mut parent: Option<String> = None;
    let mut offset = Vec3::ZERO;
    for i in 0..12 {
        let length = 0.2 - 0.008 * i as f32;
        let name = format!("seg{i:02}");
        let joint = Joint::Ball {
            chart: Chart::Quaternion,
            limits: BallLimits::Cone {
                twist_axis: [0.0, 1.0, 0.0],
                max_swing: deg(50.0),
                twist: Limit::new(deg(-30.0), deg(30.0)),
            },
        };
        r.add(
            &name,
            parent.as_deref(),
            offset,
            Vec3::new(0.0, length, 0.0),
            joint,
        );
        offset = Vec3::new(0.0, length, 0.0);
        parent = Some(name);
    }
    r.add(
        "tip",
        parent.as_deref(),
        offset,
        Vec3::new(0.0, 0.05, 0.0),
        Joint::Fixed,
    );
    r.build(&["tip"])
}

/// Three unit-length bones along +X: a fixed `base`, then `twist` and `end`, hinges about their
/// own X axis (±180°). Its body is a tube around them: twisting shows the candy-wrapper collapse
/// of linear blend skinning, which dual-quaternion skinning avoids. End effector: `end`.
pub fn twist() -> Skeleton {
    let mut r = RigBuilder { bones: Vec::new() };
    let twist = || Joint::Hinge {
        axis: [1.0, 0.0, 0.0],
        limit: range_deg(-180.0, 180.0),
    };
    r.add("base", None, Vec3::ZERO, Vec3::X, Joint::Fixed);
    r.add("twist", Some("base"), Vec3::X, Vec3::X, twist());
    r.add("end", Some("twist"), Vec3::X, Vec3::X, twist());
    r.build(&["end"])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rig_names_round_trip() {
        assert_eq!(
            BUILTIN_RIGS,
            ["humanoid", "arm", "gimbal", "tentacle", "twist"]
        );
        for rig in Rig::ALL {
            assert_eq!(rig.name().parse::<Rig>(), Ok(rig));
            assert_eq!(rig.to_string(), rig.name());
        }
        let unknown = "nope".parse::<Rig>().expect_err("not a rig");
        assert_eq!(unknown.name, "nope");
        assert_eq!(
            unknown.to_string(),
            "no such built-in rig (known: humanoid, arm, gimbal, tentacle, twist)"
        );
    }
}
