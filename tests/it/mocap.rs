//! Motion capture: BVH position channels read by the frame-0 rule on variants of the CMU walk
//! that real files take (every joint with 6 channels, the hips' height in OFFSET and channels or
//! in OFFSET only, a static root above a travelling hips joint, centimetres, other rotation
//! orders, 30 fps), and footskate cleanup on clips with skate added (the travelling joint's
//! horizontal translation scaled by 0.9, plus jitter) so that the truth is known.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use glam::{DQuat, Vec3};
use ossa_io::bvh;
use ossa_model::document::{Document, PositionChannels};
use ossa_model::mocap::{
    self, CleanupSettings, MotionFrames, PlantSettings, WorldPositions, find_feet, skeleton_height,
    travel_joint,
};
use ossa_model::random::Rng;
use ossa_model::rotation::{EulerOrder, euler_to_quat, quat_to_euler_nearest};

fn shared(name: &str) -> String {
    ossa_test_support::shared_data(&format!("bvh/{name}"))
}

fn read(name: &str) -> String {
    std::fs::read_to_string(shared(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// A BVH file as text pieces, to build variants from (independent of ossa's reader).
#[derive(Clone)]
struct Bvh {
    joints: Vec<Joint>,
    frame_time: f64,
    /// Per frame, per joint, its channel values.
    frames: Vec<Vec<Vec<f64>>>,
}

#[derive(Clone)]
struct Joint {
    name: String,
    parent: Option<usize>,
    offset: [f64; 3],
    channels: Vec<String>,
    end_site: Option<[f64; 3]>,
}

impl Bvh {
    fn parse(text: &str) -> Bvh {
        let words: Vec<&str> = text.split_whitespace().collect();
        let mut joints: Vec<Joint> = Vec::new();
        let mut stack: Vec<Option<usize>> = Vec::new();
        let mut i = 1;
        let num = |w: &str| w.parse::<f64>().unwrap();
        loop {
            match words[i] {
                "ROOT" | "JOINT" => {
                    joints.push(Joint {
                        name: words[i + 1].into(),
                        parent: stack.last().copied().flatten(),
                        offset: [0.0; 3],
                        channels: Vec::new(),
                        end_site: None,
                    });
                    stack.push(Some(joints.len() - 1));
                    i += 3;
                }
                "End" => {
                    let j = stack.last().copied().flatten().unwrap();
                    joints[j].end_site =
                        Some([num(words[i + 4]), num(words[i + 5]), num(words[i + 6])]);
                    i += 8;
                }
                "OFFSET" => {
                    let j = stack.last().copied().flatten().unwrap();
                    joints[j].offset = [num(words[i + 1]), num(words[i + 2]), num(words[i + 3])];
                    i += 4;
                }
                "CHANNELS" => {
                    let j = stack.last().copied().flatten().unwrap();
                    let n: usize = words[i + 1].parse().unwrap();
                    joints[j].channels = words[i + 2..i + 2 + n]
                        .iter()
                        .map(|s| s.to_string())
                        .collect();
                    i += 2 + n;
                }
                "}" => {
                    stack.pop();
                    i += 1;
                }
                "MOTION" => break,
                w => panic!("unexpected {w}"),
            }
        }
        let count: usize = words[i + 2].parse().unwrap();
        let frame_time = num(words[i + 5]);
        let mut values = words[i + 6..].iter().map(|w| num(w));
        let frames = (0..count)
            .map(|_| {
                joints
                    .iter()
                    .map(|j| {
                        (0..j.channels.len())
                            .map(|_| values.next().unwrap())
                            .collect()
                    })
                    .collect()
            })
            .collect();
        Bvh {
            joints,
            frame_time,
            frames,
        }
    }

    fn write(&self) -> String {
        let mut out = String::from("HIERARCHY\n");
        self.write_joint(&mut out, 0, 0);
        out += &format!(
            "MOTION\nFrames: {}\nFrame Time: {}\n",
            self.frames.len(),
            self.frame_time
        );
        for frame in &self.frames {
            let line: Vec<String> = frame.iter().flatten().map(|v| format!("{v:.6}")).collect();
            out += &line.join(" ");
            out += "\n";
        }
        out
    }

    fn write_joint(&self, out: &mut String, j: usize, depth: usize) {
        let pad = "  ".repeat(depth);
        let joint = &self.joints[j];
        let kind = if joint.parent.is_none() {
            "ROOT"
        } else {
            "JOINT"
        };
        let [x, y, z] = joint.offset;
        *out += &format!(
            "{pad}{kind} {}\n{pad}{{\n{pad}  OFFSET {x} {y} {z}\n",
            joint.name
        );
        *out += &format!(
            "{pad}  CHANNELS {} {}\n",
            joint.channels.len(),
            joint.channels.join(" ")
        );
        if let Some([x, y, z]) = joint.end_site {
            *out +=
                &format!("{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {x} {y} {z}\n{pad}  }}\n");
        }
        for c in (0..self.joints.len()).filter(|&c| self.joints[c].parent == Some(j)) {
            self.write_joint(out, c, depth + 1);
        }
        *out += &format!("{pad}}}\n");
    }

    fn position_of(channels: &[String]) -> Vec<(usize, usize)> {
        channels
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.strip_suffix("position").map(|a| (i, axis(a))))
            .collect()
    }
}

fn axis(letter: &str) -> usize {
    match letter {
        "X" | "x" => 0,
        "Y" | "y" => 1,
        _ => 2,
    }
}

/// Every joint with 6 channels repeating its OFFSET (Bandai Namco's files).
fn every_joint_six(b: &Bvh) -> Bvh {
    let mut v = b.clone();
    for (j, joint) in v.joints.iter_mut().enumerate() {
        if j == 0 {
            continue;
        }
        let mut channels: Vec<String> = ["Xposition", "Yposition", "Zposition"]
            .map(String::from)
            .to_vec();
        channels.extend(joint.channels.iter().cloned());
        joint.channels = channels;
        for frame in &mut v.frames {
            let mut values = joint.offset.to_vec();
            values.extend(frame[j].iter().copied());
            frame[j] = values;
        }
    }
    v
}

/// The hips' frame-0 height in its OFFSET; `keep` leaves the channels absolute (PyMO's exports),
/// else they hold the rest (anim_utils' files, ~0 at frame 0).
fn height_in_offset(b: &Bvh, keep: bool) -> Bvh {
    let mut v = b.clone();
    let (y, _) = Bvh::position_of(&v.joints[0].channels)
        .into_iter()
        .find(|&(_, a)| a == 1)
        .map(|(i, a)| (v.frames[0][0][i], a))
        .unwrap();
    v.joints[0].offset[1] += y;
    if !keep {
        let (i, _) = Bvh::position_of(&v.joints[0].channels)[1];
        for frame in &mut v.frames {
            frame[0][i] -= y;
        }
    }
    v
}

/// A static root (6 channels, all zero) with the original root below it.
fn static_root(b: &Bvh) -> Bvh {
    let mut v = b.clone();
    for j in &mut v.joints {
        j.parent = Some(j.parent.map_or(0, |p| p + 1));
    }
    v.joints.insert(
        0,
        Joint {
            name: "Reference".into(),
            parent: None,
            offset: [0.0; 3],
            channels: [
                "Xposition",
                "Yposition",
                "Zposition",
                "Zrotation",
                "Yrotation",
                "Xrotation",
            ]
            .map(String::from)
            .to_vec(),
            end_site: None,
        },
    );
    for frame in &mut v.frames {
        frame.insert(0, vec![0.0; 6]);
    }
    v
}

/// Every length times `k` (CMU units to centimetres: k ≈ 5.64).
fn scaled(b: &Bvh, k: f64) -> Bvh {
    let mut v = b.clone();
    for (j, joint) in v.joints.iter_mut().enumerate() {
        joint.offset = joint.offset.map(|x| x * k);
        joint.end_site = joint.end_site.map(|e| e.map(|x| x * k));
        for (i, _) in Bvh::position_of(&joint.channels) {
            for frame in &mut v.frames {
                frame[j][i] *= k;
            }
        }
    }
    v
}

/// Each joint's rotation channels rewritten in another intrinsic order (cycling through all six).
fn other_orders(b: &Bvh) -> Bvh {
    let mut v = b.clone();
    let orders = [
        EulerOrder::XYZ,
        EulerOrder::YXZ,
        EulerOrder::XZY,
        EulerOrder::YZX,
        EulerOrder::ZXY,
        EulerOrder::ZYX,
    ];
    for (j, joint) in v.joints.iter_mut().enumerate() {
        let rotations: Vec<(usize, usize)> = joint
            .channels
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.strip_suffix("rotation").map(|a| (i, axis(a))))
            .collect();
        let from =
            EulerOrder::from_axes([rotations[0].1, rotations[1].1, rotations[2].1], true).unwrap();
        let to = orders[j % orders.len()];
        for (k, &(i, _)) in rotations.iter().enumerate() {
            joint.channels[i] = format!("{}rotation", ["X", "Y", "Z"][to.axes()[k]]);
        }
        let mut previous = [0.0; 3];
        for frame in &mut v.frames {
            let angles = rotations
                .iter()
                .map(|&(i, _)| frame[j][i].to_radians())
                .collect::<Vec<_>>();
            let q: DQuat = euler_to_quat(from, [angles[0], angles[1], angles[2]]);
            let out = quat_to_euler_nearest(to, q, previous).angles;
            previous = out;
            for (k, &(i, _)) in rotations.iter().enumerate() {
                frame[j][i] = out[k].to_degrees();
            }
        }
    }
    v
}

/// Every fourth frame: 120 fps becomes 30 fps.
fn thirty_fps(b: &Bvh) -> Bvh {
    let mut v = b.clone();
    v.frames = v.frames.iter().step_by(4).cloned().collect();
    v.frame_time *= 4.0;
    v
}

fn load_text(text: &str, positions: Option<PositionChannels>) -> Document {
    bvh::parse_with(text, "variant.bvh", "variant", positions).unwrap_or_else(|e| panic!("{e}"))
}

fn positions_of(doc: &Document) -> (MotionFrames, WorldPositions) {
    let clip = doc.clip.as_ref().unwrap();
    let motion = MotionFrames::from_clip(clip, &doc.pose).unwrap();
    let world = WorldPositions::of(&doc.skeleton, &motion);
    (motion, world)
}

/// The largest distance between `a`'s bones (by name) and the same bones of `b`, over every
/// `step`-th frame of `b` (`a`'s frame `f · step`), `b`'s positions divided by `scale`.
fn worst_difference(a: &Document, b: &Document, step: usize, scale: f32) -> f32 {
    let ((_, wa), (_, wb)) = (positions_of(a), positions_of(b));
    let mut worst = 0.0f32;
    for (i, bone) in a.skeleton.bones().iter().enumerate() {
        let j = b.skeleton.bone_index(&bone.name).unwrap();
        for f in 0..wb.frames() {
            worst = worst.max((wa.at(f * step, i) - wb.at(f, j) / scale).length());
        }
    }
    worst
}

struct Variant {
    name: &'static str,
    text: String,
    expected: PositionChannels,
    step: usize,
    scale: f32,
}

fn variants() -> Vec<Variant> {
    let original = Bvh::parse(&read("cmu_131_01.bvh"));
    let v = |name, b: Bvh, expected, step, scale| Variant {
        name,
        text: b.write(),
        expected,
        step,
        scale,
    };
    vec![
        v("original", original.clone(), PositionChannels::Add, 1, 1.0),
        v(
            "every joint with 6 channels",
            every_joint_six(&original),
            PositionChannels::Replace,
            1,
            1.0,
        ),
        v(
            "height in offset and channels",
            height_in_offset(&original, true),
            PositionChannels::Replace,
            1,
            1.0,
        ),
        v(
            "height in offset, ~0 in channels",
            height_in_offset(&original, false),
            PositionChannels::Add,
            1,
            1.0,
        ),
        v(
            "static root above the hips",
            static_root(&original),
            PositionChannels::Add,
            1,
            1.0,
        ),
        v(
            "centimetres",
            scaled(&original, 5.64),
            PositionChannels::Add,
            1,
            5.64,
        ),
        v(
            "other rotation orders",
            other_orders(&original),
            PositionChannels::Add,
            1,
            1.0,
        ),
        v(
            "30 fps",
            thirty_fps(&original),
            PositionChannels::Add,
            4,
            1.0,
        ),
    ]
}

#[test]
fn every_variant_reads_like_the_original_and_exports_as_it_came() {
    let original = ossa_io::load_document(&shared("cmu_131_01.bvh")).unwrap();
    assert_eq!(original.bvh_positions, Some(PositionChannels::Add));
    let height = skeleton_height(&original.skeleton) as f32;
    for v in variants() {
        let doc = load_text(&v.text, None);
        assert_eq!(doc.bvh_positions, Some(v.expected), "{}", v.name);
        let worst = worst_difference(&original, &doc, v.step, v.scale);
        eprintln!(
            "{}: worst joint distance {worst:e} (height {height})",
            v.name
        );
        assert!(worst < 1e-4 * height, "{}: {worst}", v.name);
        // The export writes position channels the way the file had them, and reads back the same.
        let text = bvh::to_bvh(&doc).unwrap();
        let back = load_text(&text, None);
        assert_eq!(back.bvh_positions, Some(v.expected), "{} exported", v.name);
        let again = worst_difference(&doc, &back, 1, 1.0);
        assert!(
            again < 1e-4 * height * v.scale,
            "{} round trip: {again}",
            v.name
        );
    }
}

#[test]
fn the_override_reads_the_other_way_and_doubles_bandai_bones() {
    let original = Bvh::parse(&read("cmu_131_01.bvh"));
    let six = every_joint_six(&original).write();
    let right = load_text(&six, None);
    let wrong = load_text(&six, Some(PositionChannels::Add));
    assert_eq!(wrong.bvh_positions, Some(PositionChannels::Add));
    let ((_, a), (_, b)) = (positions_of(&right), positions_of(&wrong));
    let knee = right.skeleton.bone_index("LeftKnee").unwrap();
    let ankle = right.skeleton.bone_index("LeftAnkle").unwrap();
    let shin = |w: &WorldPositions| (w.at(0, ankle) - w.at(0, knee)).length();
    let rest = Vec3::from_array(original.joints[4].offset.map(|x| x as f32)).length();
    assert!(
        (shin(&a) - rest).abs() < 1e-4 * rest,
        "{} vs {rest}",
        shin(&a)
    );
    assert!(
        (shin(&b) - 2.0 * rest).abs() < 1e-3 * rest,
        "added: twice the length"
    );

    // inspect says which reading was used, in text and JSON.
    let dir = std::env::temp_dir().join(format!("ossa-mocap-inspect-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("six.bvh");
    std::fs::write(&file, &six).unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["inspect".to_string(), file.display().to_string()];
        args.extend(extra.iter().map(|s| s.to_string()));
        let mut out = Vec::new();
        ossa_cli::run(&args, &mut std::io::empty(), &mut out).unwrap();
        String::from_utf8(out).unwrap()
    };
    let json: serde_json::Value = serde_json::from_str(&run(&["--json"])).unwrap();
    assert_eq!(json["bvh_positions"], "replace");
    let json: serde_json::Value =
        serde_json::from_str(&run(&["--json", "--bvh-positions", "add"])).unwrap();
    assert_eq!(json["bvh_positions"], "add");
    assert!(run(&[]).contains("BVH position channels: replace"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The motion of `doc` with skate added: the travelling joint's horizontal translation × 0.9 and
/// uniform jitter of ±`jitter` × height on its translation.
fn with_skate(doc: &Document, jitter: f64, seed: u64) -> MotionFrames {
    let (mut motion, _) = positions_of(doc);
    let feet = find_feet(&doc.skeleton);
    let travel = travel_joint(&doc.skeleton, &motion, feet[0].bone).unwrap();
    let start = doc.skeleton.layout().bone_dofs(travel).start;
    let height = skeleton_height(&doc.skeleton);
    let mut rng = Rng::new(seed);
    for f in 0..motion.frames() {
        let q = motion.pose_mut(f);
        q[start] *= 0.9;
        q[start + 2] *= 0.9;
        for c in &mut q[start..start + 3] {
            *c += (rng.next_f64() * 2.0 - 1.0) * jitter * height;
        }
    }
    motion
}

/// Detects, cleans and checks the budgets on `doc` with skate added (all but the
/// per-frame jump, which it returns before and after); returns the number of plants too.
fn check_cleanup(name: &str, doc: &Document) -> (usize, f64, f64) {
    let s = &doc.skeleton;
    let height = skeleton_height(s);
    let skated = with_skate(doc, 0.0005, 7);
    let feet = find_feet(s);
    let report = mocap::clean(
        s,
        &skated,
        &feet,
        None,
        PlantSettings::default(),
        CleanupSettings::default(),
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let (before, after) = (&report.before, &report.after);
    eprintln!(
        "{name}: {} plants; drift {:.5} → {:.5} H, contact speed {:.4} → {:.4} H/s, skating {:.3} → {:.3}, \
         bones {:.2e} → {:.2e}, jump {:.4} → {:.4} H, root {:.4} H",
        report.plants.len(),
        before.drift_max / height,
        after.drift_max / height,
        before.contact_speed_mean / height,
        after.contact_speed_mean / height,
        before.skating_ratio,
        after.skating_ratio,
        before.bone_length_change_max,
        after.bone_length_change_max,
        before.joint_jump_max / height,
        after.joint_jump_max / height,
        after.root_correction_max / height,
    );
    assert!(
        before.drift_max > 0.005 * height,
        "{name}: the skate shows before"
    );
    for (i, (d, p)) in after.drift.iter().zip(&report.plants).enumerate() {
        assert!(*d <= 0.001 * height, "{name}: plant {i} ({p:?}) drifts {d}");
    }
    assert!(after.bone_length_change_max <= 0.02, "{name}: bones");
    assert!(
        after.skating_ratio < before.skating_ratio,
        "{name}: skating"
    );
    // Swing: frames of a leg farther than the blend window from all its feet's plants. The
    // leg's own motion (the joint relative to the travelling joint) must stay as captured; in
    // the world it moves with the root correction.
    let (wa, wb) = (
        WorldPositions::of(s, &skated),
        WorldPositions::of(s, &report.output.motion),
    );
    let travel = travel_joint(s, &skated, feet[0].bone).unwrap();
    let blend = (CleanupSettings::default().blend / skated.frame_time).ceil() as usize;
    let (mut count, mut relative, mut world) = (0, 0.0f64, 0.0f64);
    for foot in &feet {
        for f in 0..skated.frames() {
            let leg: Vec<usize> = feet
                .iter()
                .filter(|g| g.side == foot.side)
                .map(|g| g.bone)
                .collect();
            if report
                .plants
                .iter()
                .filter(|p| leg.contains(&p.foot))
                .all(|p| p.distance(f) > blend)
            {
                let (a, b) = (wa.at(f, foot.bone), wb.at(f, foot.bone));
                let (ra, rb) = (a - wa.at(f, travel), b - wb.at(f, travel));
                relative = relative.max(f64::from((ra - rb).length()) / height);
                world += f64::from((a - b).length()) / height;
                count += 1;
            }
        }
    }
    let world = world / count.max(1) as f64;
    eprintln!(
        "{name}: swing frames {count}: foot relative to the travelling joint moved at most \
         {relative:.2e} H; in the world {world:.4} H on average (the root correction)"
    );
    assert!(count > skated.frames() / 4, "{name}: swing frames");
    assert!(relative < 1e-4, "{name}: swing changed by {relative} H");
    (
        report.plants.len(),
        before.joint_jump_max,
        after.joint_jump_max,
    )
}

/// Also the budget "no per-frame jump larger than in the input": the walk's right knee used to
/// flip through a straight-leg stance (frames 552–558, 0.078 H against 0.058 H) when the knee's
/// plane was taken from the captured knee against the hip-to-goal line; it is now the knee's own
/// bend axis.
#[test]
fn cleanup_removes_added_skate_on_every_variant() {
    for v in variants() {
        let doc = load_text(&v.text, None);
        let (plants, before, after) = check_cleanup(v.name, &doc);
        assert!(plants >= 8, "{}: {plants} plants", v.name);
        assert!(
            after <= before,
            "{}: largest jump {before} → {after}",
            v.name
        );
    }
}

/// The hop's toe plant 748..797 used to drift 0.002 H at its end: with the heel lifting, the
/// ankle's goal turned the foot towards the fading heel's goal, which followed the root's shift,
/// so the shift made to reach the ankle moved the ankle out of reach again.
#[test]
fn cleanup_removes_added_skate_on_the_hop() {
    let doc = ossa_io::load_document(&shared("cmu_131_03.bvh")).unwrap();
    let (plants, before, after) = check_cleanup("hop", &doc);
    assert!(plants >= 4);
    assert!(after <= before, "hop: largest jump {before} → {after}");
}

#[test]
fn the_walk_has_its_plants_and_feet() {
    let doc = ossa_io::load_document(&shared("cmu_131_01.bvh")).unwrap();
    let feet = find_feet(&doc.skeleton);
    let names: Vec<&str> = feet.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["LeftAnkle", "LeftToe", "RightAnkle", "RightToe"]);
    let (motion, _) = positions_of(&doc);
    let plants =
        mocap::detect_plants(&doc.skeleton, &motion, &feet, PlantSettings::default()).unwrap();
    for f in &feet {
        let mine: Vec<_> = plants.iter().filter(|p| p.foot == f.bone).collect();
        eprintln!(
            "{}: {:?}",
            f.name,
            mine.iter()
                .map(|p| (p.start, p.end, p.confidence))
                .collect::<Vec<_>>()
        );
    }
    let toes = plants
        .iter()
        .filter(|p| {
            feet.iter()
                .any(|f| f.bone == p.foot && f.name.ends_with("Toe"))
        })
        .count();
    assert!(
        (8..=14).contains(&toes),
        "about 10 toe plants, found {toes}"
    );
    // Plants of one joint never overlap and lie in frame order.
    for w in plants.windows(2) {
        if w[0].foot == w[1].foot {
            assert!(w[0].end < w[1].start);
        }
    }
}

fn ossa(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_cli_finds_plants_and_cleans_files_and_folders() {
    let walk = shared("cmu_131_01.bvh");
    let out = ossa(&["plants", &walk, "--json"]);
    assert!(out.status.success(), "{out:?}");
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["feet"][1], "LeftToe");
    assert!((json["frame_time"].as_f64().unwrap() - 0.0083333).abs() < 1e-9);
    let plants = json["plants"].as_array().unwrap();
    assert!(plants.len() >= 16);
    assert!(plants[0]["position"].as_array().unwrap().len() == 3);
    assert!(json["metrics"]["skating_ratio"].is_number());

    let dir = std::env::temp_dir().join(format!("ossa-mocap-cli-{}", std::process::id()));
    let (input, output) = (dir.join("in"), dir.join("out"));
    std::fs::create_dir_all(&input).unwrap();
    let plants_file = dir.join("plants.json");
    std::fs::write(&plants_file, &out.stdout).unwrap();
    let cleaned = dir.join("walk.bvh");
    let run = ossa(&[
        "cleanup",
        &walk,
        cleaned.to_str().unwrap(),
        "--plants",
        plants_file.to_str().unwrap(),
        "--blend",
        "0.1",
        "--json",
    ]);
    assert!(run.status.success(), "{run:?}");
    let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(
        report["after"]["drift_max"].as_f64().unwrap()
            < report["before"]["drift_max"].as_f64().unwrap()
    );
    assert_eq!(report["plants"].as_array().unwrap().len(), plants.len());
    // BVH → BVH keeps the hierarchy, the channel layout and the frame count.
    let (a, b) = (
        read("cmu_131_01.bvh"),
        std::fs::read_to_string(&cleaned).unwrap(),
    );
    let layout = |t: &str| -> Vec<String> {
        t.lines()
            .map(str::trim)
            .filter(|l| {
                l.starts_with("CHANNELS") || l.starts_with("JOINT") || l.starts_with("ROOT")
            })
            .map(|l| l.split_whitespace().collect::<Vec<_>>().join(" "))
            .collect()
    };
    assert_eq!(layout(&a), layout(&b));
    assert!(b.contains("Frames: 994"));

    // A folder, in parallel; a bad file fails the run with its name.
    for name in ["a.bvh", "b.bvh"] {
        std::fs::write(input.join(name), &a).unwrap();
    }
    let run = ossa(&[
        "cleanup",
        input.to_str().unwrap(),
        output.to_str().unwrap(),
        "--json",
    ]);
    assert!(run.status.success(), "{run:?}");
    let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(report["files"].as_array().unwrap().len(), 2);
    assert!(output.join("b.bvh").exists());
    std::fs::write(input.join("c.bvh"), "HIERARCHY\nROOT x\n{\n").unwrap();
    let run = ossa(&[
        "cleanup",
        input.to_str().unwrap(),
        output.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(run.stdout.is_empty(), "no partial JSON");
    assert!(String::from_utf8_lossy(&run.stderr).contains("c.bvh"));
    let err =
        super::cli_support::run(&["cleanup", input.to_str().unwrap(), output.to_str().unwrap()]);
    let broken = input.join("c.bvh").display().to_string();
    assert!(
        matches!(&err, Err(ossa_cli::CliError::Batch(errors))
            if matches!(&errors[..], [ossa_cli::CliError::Read(e)] if e.file == broken)),
        "{err:?}"
    );
    let run = ossa(&[
        "cleanup",
        &walk,
        cleaned.to_str().unwrap(),
        "--max-stretch",
        "-1",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let err = super::cli_support::run(&[
        "cleanup",
        &walk,
        cleaned.to_str().unwrap(),
        "--max-stretch",
        "-1",
    ]);
    assert!(
        matches!(
            err,
            Err(ossa_cli::CliError::Settings(mocap::MocapError::Setting {
                name: "max_stretch",
                ..
            }))
        ),
        "{err:?}"
    );
    let run = ossa(&["plants", &walk, "--feet", "Nose"]);
    assert_eq!(run.status.code(), Some(2));
    let err = super::cli_support::run(&["plants", &walk, "--feet", "Nose"]);
    assert!(
        matches!(&err, Err(ossa_cli::CliError::Input { file, error: ossa_cli::InputError::Feet(_) }) if *file == walk),
        "{err:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `ossa cleanup` into a glTF and into a project file: read back, the file holds the cleaned
/// clip (all 994 frames) and every plant of the report stands still within the budget.
#[test]
fn cleanup_writes_gltf_and_project_files_that_read_back_clean() {
    let walk = shared("cmu_131_01.bvh");
    let original = ossa_io::load_document(&walk).unwrap();
    let (_, before) = positions_of(&original);
    let dir = std::env::temp_dir().join(format!("ossa-mocap-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for ext in ["glb", "gltf", "ossa"] {
        let path = dir.join(format!("walk.{ext}"));
        let run = ossa(&["cleanup", &walk, path.to_str().unwrap(), "--json"]);
        assert!(run.status.success(), "{ext}: {run:?}");
        let report: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
        let doc =
            ossa_io::load_document(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{ext}: {e}"));
        let clip = doc.clip.as_ref().unwrap();
        assert_eq!(
            (clip.duration * clip.frame_rate).round() as usize + 1,
            994,
            "{ext}: frames"
        );
        let (_, after) = positions_of(&doc);
        let height = skeleton_height(&doc.skeleton);
        let plants = report["plants"].as_array().unwrap();
        assert!(plants.len() >= 16, "{ext}: {} plants", plants.len());
        let (mut worst_before, mut worst_after) = (0.0f64, 0.0f64);
        for p in plants {
            let name = p["foot"].as_str().unwrap();
            let plant = |doc: &Document| mocap::Plant {
                foot: doc.skeleton.bone_index(name).unwrap(),
                start: p["start"].as_u64().unwrap() as usize,
                end: p["end"].as_u64().unwrap() as usize,
                position: Vec3::ZERO,
                confidence: 1.0,
            };
            worst_before = worst_before.max(mocap::metrics::drift(&before, &plant(&original)));
            worst_after = worst_after.max(mocap::metrics::drift(&after, &plant(&doc)));
        }
        eprintln!(
            "{ext}: drift {:.5} H → {:.6} H read back",
            worst_before / height,
            worst_after / height
        );
        assert!(worst_before > 0.005 * height, "{ext}: the walk skates");
        assert!(worst_after <= 0.001 * height, "{ext}: drift {worst_after}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// CPU time of this thread (seconds): the machine is shared, so wall time says little.
fn thread_cpu_time() -> f64 {
    ossa_test_support::thread_cpu_ns() as f64 * 1e-9
}

#[test]
#[ignore = "a budget: run in release (cargo test --release --test mocap -- --ignored budgets)"]
fn budgets_detection_cleanup_and_parsing_in_cpu_time() {
    let text = read("cmu_131_01.bvh");
    let runs = 20;
    let start = thread_cpu_time();
    for _ in 0..runs {
        std::hint::black_box(bvh::parse(&text, "walk.bvh", "walk").unwrap());
    }
    let parse = (thread_cpu_time() - start) / f64::from(runs);
    let doc = bvh::parse(&text, "walk.bvh", "walk").unwrap();
    let clip = doc.clip.as_ref().unwrap();
    let feet = find_feet(&doc.skeleton);
    let start = thread_cpu_time();
    for _ in 0..runs {
        let motion = MotionFrames::from_clip(clip, &doc.pose).unwrap();
        let report = mocap::clean(
            &doc.skeleton,
            &motion,
            &feet,
            None,
            PlantSettings::default(),
            CleanupSettings::default(),
        )
        .unwrap();
        std::hint::black_box(report.output.motion.to_clip(&doc.skeleton, clip, "cleaned"));
    }
    let full = (thread_cpu_time() - start) / f64::from(runs);
    // Detection + cleanup alone: FK of the frames, plants, the cleaned frames.
    let motion = MotionFrames::from_clip(clip, &doc.pose).unwrap();
    let start = thread_cpu_time();
    for _ in 0..runs {
        let positions = WorldPositions::of(&doc.skeleton, &motion);
        let plants = mocap::PlantDetectionJob {
            skeleton: &doc.skeleton,
            positions: &positions,
            frame_time: motion.frame_time,
            feet: &feet,
            settings: PlantSettings::default(),
        }
        .run()
        .unwrap();
        let out = mocap::CleanupJob {
            skeleton: &doc.skeleton,
            motion: &motion,
            positions: &positions,
            feet: &feet,
            plants: &plants,
            settings: CleanupSettings::default(),
        }
        .run()
        .unwrap();
        std::hint::black_box(out);
    }
    let clean = (thread_cpu_time() - start) / f64::from(runs);
    let rate = text.len() as f64 / parse / 1e6;
    eprintln!(
        "parse {:.2} ms ({rate:.1} MB/s); detect + clean {:.2} ms; with sampling, metrics before \
         and after and the new clip {:.2} ms (CPU time)",
        parse * 1e3,
        clean * 1e3,
        full * 1e3
    );
    if !cfg!(debug_assertions) {
        assert!(clean <= 0.020, "detect + clean {clean} s");
        assert!(rate >= 50.0, "parsing {rate} MB/s");
    }
}
