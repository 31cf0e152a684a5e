//! Lossless conversion (issue 15): every animation goes through `ossa convert` and File → Export;
//! ossa's joint description, pins, effectors and clip survive ossa → glTF → ossa; skin joints keep
//! their node names; animated scale drives FK, skinning and export.
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion

use ossa_test_support::gltf as gltf_common;

use std::process::Command;

use gltf_common::validator::{assert_valid, out_dir};
use serde_json::Value;

fn shared(path: &str) -> String {
    ossa_test_support::shared_data(path)
}

/// Runs the `ossa` binary; returns (exit code, stdout, stderr).
fn ossa(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ossa"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `ossa inspect FILE --json`.
fn inspect(file: &str) -> Value {
    let (code, stdout, stderr) = ossa(&["inspect", file, "--json"]);
    assert_eq!(code, 0, "{file}: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn convert_keeps_every_animation_and_anim_limits_to_one() {
    let dir = out_dir();
    let fox = shared("gltf/Fox.glb");
    let input = inspect(&fox);
    assert_eq!(input["animations"].as_array().map(Vec::len), Some(3));
    for ext in ["glb", "gltf"] {
        let out = dir.join(format!("fox_all.{ext}")).display().to_string();
        let (code, stdout, stderr) = ossa(&["convert", &fox, &out]);
        assert_eq!(code, 0, "{stderr}");
        assert!(
            stdout.contains("3 animations (Survey, Walk, Run)"),
            "{stdout}"
        );
        assert_valid(
            &std::fs::read(&out).unwrap(),
            &format!("fox_all_check.{ext}"),
        );
        // Names, durations and channel counts equal the input's.
        assert_eq!(inspect(&out)["animations"], input["animations"], "{ext}");
    }
    let out = dir.join("fox_walk.glb").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &out, "--anim", "Walk"]);
    assert_eq!(code, 0, "{stderr}");
    let walk = &input["animations"][1];
    assert_eq!(
        inspect(&out)["animations"],
        Value::Array(vec![walk.clone()])
    );
    // The same motion: fk of the output at a time inside Walk equals the input's.
    let fk = |file: &str| {
        let (code, stdout, stderr) =
            ossa(&["fk", file, "--anim", "Walk", "--time", "0.3", "--json"]);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<Value>(&stdout).unwrap()
    };
    let (a, b) = (fk(&fox), fk(&out));
    for bone in a["bones"].as_array().unwrap() {
        let other = b["bones"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == bone["name"])
            .unwrap_or_else(|| panic!("{} lost", bone["name"]));
        for (x, y) in bone["world"]
            .as_array()
            .unwrap()
            .iter()
            .zip(other["world"].as_array().unwrap())
        {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() < 1e-4 * (1.0 + x.abs()),
                "{}: {x} vs {y}",
                bone["name"]
            );
        }
    }
}

#[test]
fn one_clip_targets_say_which_clip_they_wrote() {
    let dir = out_dir();
    let fox = shared("gltf/Fox.glb");
    let bvh = dir.join("fox.bvh").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &bvh]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stderr.contains("wrote 'Survey'") && stderr.contains("Survey, Walk, Run"),
        "{stderr}"
    );
    let (code, _, stderr) = ossa(&["convert", &fox, &bvh, "--anim", "Run"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("wrote 'Run'"), "{stderr}");
    let obj = dir.join("fox.obj").display().to_string();
    let (code, _, stderr) = ossa(&["convert", &fox, &obj, "--anim", "Walk", "--time", "0.2"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("wrote 'Walk'"), "{stderr}");
}

#[test]
fn editor_export_writes_every_animation() {
    let fox = shared("gltf/Fox.glb");
    let doc = ossa_io::load_document(&fox).unwrap();
    let out = out_dir().join("fox_export.glb");
    // File → Export goes through `io::export`.
    ossa_io::export(&doc, &out).unwrap();
    let back = ossa_io::load_document(&out.display().to_string()).unwrap();
    let summary = |d: &ossa_model::document::Document| -> Vec<(String, f64, usize)> {
        d.animations
            .iter()
            .map(|a| (a.name.clone(), a.duration(), a.channels.len()))
            .collect()
    };
    assert_eq!(summary(&back), summary(&doc));
}

#[test]
fn builtin_rigs_round_trip_through_gltf_exactly() {
    let dir = out_dir();
    for rig in ossa_model::rigs::Rig::ALL {
        let spec = format!("builtin:{}", rig.name());
        let original = inspect(&spec);
        for ext in ["glb", "gltf"] {
            let out = dir
                .join(format!("rig_{}.{ext}", rig.name()))
                .display()
                .to_string();
            let (code, _, stderr) = ossa(&["convert", &spec, &out]);
            assert_eq!(code, 0, "{stderr}");
            assert_valid(
                &std::fs::read(&out).unwrap(),
                &format!("rig_{}_check.{ext}", rig.name()),
            );
            let mut back = inspect(&out);
            // The glTF node index is the one thing only the glTF file has.
            for bone in back["bones"].as_array_mut().unwrap() {
                assert!(bone["node"].is_u64(), "{bone}");
                bone.as_object_mut().unwrap().remove("node");
            }
            assert_eq!(back, original, "{spec} → .{ext} → ossa");
        }
    }
    let humanoid = inspect(&format!("{}/rig_humanoid.glb", dir.display()));
    assert_eq!(humanoid["dofs"].as_array().map(Vec::len), Some(54));
}

/// The project-file form of `doc` without the mesh reference (which names the file read).
fn project_of(doc: &ossa_model::document::Document) -> ossa_io::project::ProjectFile {
    let mut file = ossa_io::project::to_file(doc);
    file.meshes = None;
    file
}

/// The arm with pins, other effectors, a pose and a keyed clip with Bézier, step and linear keys.
fn decorated_arm() -> ossa_model::document::Document {
    use ossa_model::animation::{Clip, Interpolation, Key};
    let mut doc = ossa_io::load_document("builtin:arm").unwrap();
    let names: Vec<String> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.clone())
        .collect();
    doc.skeleton = ossa_model::skeleton::Skeleton::with_effectors(
        doc.skeleton.bones().to_vec(),
        &[names[2].clone(), names[3].clone()],
    )
    .unwrap();
    doc.pins = vec![1, names.len() - 1];
    let mut clip = Clip::new("swing", &doc.skeleton);
    clip.frame_rate = 24.0;
    clip.duration = 2.0;
    for d in 0..doc.pose.len() {
        let Some(curve) = clip.curve_mut(d) else {
            continue;
        };
        let mut keys = vec![
            Key::new(0.0, 0.1 * d as f64),
            Key::new(0.75, -0.2),
            Key::new(2.0, 0.3),
        ];
        keys[0].interpolation = Interpolation::Constant;
        keys[1].interpolation = if d % 2 == 0 {
            Interpolation::Linear
        } else {
            Interpolation::Bezier
        };
        curve.set_keys(keys);
    }
    doc.pose = doc.pose.iter().map(|v| v + 0.05).collect();
    doc.clip = Some(clip);
    ossa_model::animation::show_time(&mut doc);
    doc
}

#[test]
fn pins_effectors_pose_and_clip_survive_gltf() {
    let doc = decorated_arm();
    assert!(doc.clip.as_ref().is_some_and(|c| c.has_keys()));
    for ext in ["glb", "gltf"] {
        let out = out_dir().join(format!("arm_decorated.{ext}"));
        ossa_io::export(&doc, &out).unwrap();
        assert_valid(
            &std::fs::read(&out).unwrap(),
            &format!("arm_decorated_check.{ext}"),
        );
        let back = ossa_io::load_document(&out.display().to_string()).unwrap();
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
        assert_eq!(project_of(&back), project_of(&doc), ".{ext}");
        // Other tools see the clip as a plain glTF animation.
        assert_eq!(back.animations.len(), 1);
        // Exporting again writes the clip once, not the clip and its animation.
        let names = ossa_io::gltf::Animations::all_of(&back).names();
        assert_eq!(names, vec!["swing"]);
    }
}

/// A rig whose descriptions need more than the node says: a free root whose offset is not its
/// rest translation, a slider (its node translation is offset + travel), a pre-rotated hinge
/// and a scaled ball joint.
fn described_rig() -> ossa_model::document::Document {
    use glam::{Quat, Vec3};
    use ossa_model::joint::{Chart, Joint};
    use ossa_model::skeleton::{Bone, Skeleton};
    let mut root = Bone::new(
        "root",
        None,
        Vec3::new(0.5, 0.0, 0.0),
        Joint::Free {
            chart: Chart::Quaternion,
        },
    );
    root.rest[..3].copy_from_slice(&[0.0, 1.0, 2.0]);
    let mut slider = Bone::new(
        "rail",
        Some(0),
        Vec3::new(0.0, 0.3, 0.0),
        Joint::Slider {
            axis: [1.0, 0.0, 0.0],
            limit: None,
        },
    );
    slider.rest = vec![0.25];
    let mut hinge = Bone::new(
        "elbow",
        Some(1),
        Vec3::new(0.0, 0.4, 0.0),
        Joint::Hinge {
            axis: [0.0, 0.0, 1.0],
            limit: None,
        },
    );
    hinge.pre_rotation = Quat::from_rotation_y(0.7);
    hinge.rest = vec![0.3];
    let mut ball = Bone::new(
        "wrist",
        Some(2),
        Vec3::Y,
        Joint::Ball {
            chart: Chart::Euler {
                order: ossa_model::rotation::EulerOrder::XYZ,
            },
            limits: Default::default(),
        },
    )
    .with_tail(Vec3::new(0.0, 0.2, 0.0));
    ball.scale = Vec3::new(1.5, 0.5, 2.0);
    let skeleton = Skeleton::new(vec![root, slider, hinge, ball]).unwrap();
    ossa_model::document::Document::new("described", skeleton)
}

#[test]
fn bone_descriptions_leave_out_what_the_node_says_and_older_whole_bone_ones_still_read() {
    let doc = described_rig();
    let mut json = gltf_json_of(&doc);
    let descriptions: Vec<Value> = (0..4)
        .map(|n| json["nodes"][n]["extras"]["ossa"]["bone"].clone())
        .collect();
    for (n, d) in descriptions.iter().enumerate() {
        // Name, parent and scale are the node's; a default pre-rotation or limit is left out.
        for key in ["name", "parent", "scale"] {
            assert!(d.get(key).is_none(), "node {n}: {key} in {d}");
        }
        assert_eq!(d.get("pre_rotation").is_some(), n == 2, "node {n}: {d}");
        // The offset is there only where the node's translation is not it.
        assert_eq!(d.get("offset").is_some(), n < 2, "node {n}: {d}");
    }
    let back = import_json(&json);
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_eq!(back.skeleton.bones(), doc.skeleton.bones());
    // An older file: each node carried the whole bone, defaults and all.
    for (n, bone) in doc.skeleton.bones().iter().enumerate() {
        let mut whole = serde_json::to_value(bone).unwrap();
        let q = bone.pre_rotation;
        whole["pre_rotation"] = serde_json::json!([q.w, q.x, q.y, q.z]);
        whole["scale"] = serde_json::json!(bone.scale.to_array());
        json["nodes"][n]["extras"]["ossa"]["bone"] = whole;
    }
    let old = import_json(&json);
    assert!(old.warnings.is_empty(), "{:?}", old.warnings);
    assert_eq!(old.skeleton.bones(), doc.skeleton.bones());
}

/// `doc` exported as `.gltf` JSON (embedded buffer), for reading and tampering.
fn gltf_json_of(doc: &ossa_model::document::Document) -> Value {
    let bytes = ossa_io::gltf::export(
        doc,
        None,
        ossa_io::gltf::ExportOptions {
            scale: 1.0,
            binary: false,
        },
    )
    .unwrap();
    serde_json::from_slice(&bytes).unwrap()
}

/// The humanoid exported as `.gltf` JSON.
fn humanoid_gltf() -> Value {
    gltf_json_of(&ossa_io::load_document("builtin:humanoid").unwrap())
}

/// Imports tampered JSON; returns the document (never a panic, never an error here).
fn import_json(json: &Value) -> ossa_model::document::Document {
    let bytes = serde_json::to_vec(json).unwrap();
    ossa_io::gltf::import(&bytes, None, "tampered.gltf", "tampered")
        .unwrap_or_else(|e| panic!("{e}"))
}

/// An edit of a glTF document's JSON.
type Tamper = Box<dyn Fn(&mut Value)>;

#[test]
fn malformed_or_inconsistent_ossa_extras_warn_and_read_as_plain_gltf() {
    let clean = import_json(&humanoid_gltf());
    assert!(clean.warnings.is_empty(), "{:?}", clean.warnings);
    let joint = |doc: &ossa_model::document::Document, node: usize| {
        doc.skeleton.bones()[node].joint.kind_name()
    };
    // Humanoid node 6 is a hinge (a knee or an elbow): find one.
    let hinge = (0..clean.skeleton.len())
        .find(|&b| joint(&clean, b) == "hinge")
        .unwrap();
    let cases: Vec<(&str, Tamper, String)> = vec![
        (
            "not an object",
            Box::new(move |j: &mut Value| j["nodes"][hinge]["extras"]["ossa"] = Value::from(5)),
            format!("node {hinge}"),
        ),
        (
            "rest disagrees with the node's rotation",
            Box::new(move |j: &mut Value| {
                j["nodes"][hinge]["extras"]["ossa"]["bone"]["rest"] = serde_json::json!([1.0])
            }),
            format!("node {hinge}"),
        ),
        (
            "wrong number of rest values",
            Box::new(move |j: &mut Value| {
                j["nodes"][hinge]["extras"]["ossa"]["bone"]["rest"] = serde_json::json!([0.0, 0.0])
            }),
            format!("node {hinge}"),
        ),
        (
            "unknown joint type",
            Box::new(move |j: &mut Value| {
                j["nodes"][hinge]["extras"]["ossa"]["bone"]["joint"] =
                    serde_json::json!({"type": "warp"})
            }),
            format!("node {hinge}"),
        ),
    ];
    for (what, tamper, place) in cases {
        let mut json = humanoid_gltf();
        tamper(&mut json);
        let doc = import_json(&json);
        assert!(
            doc.warnings
                .iter()
                .any(|w| w.contains(&place) && w.contains("plain glTF")),
            "{what}: {:?}",
            doc.warnings
        );
        assert_ne!(joint(&doc, hinge), "hinge", "{what}");
        // Every other bone keeps its description.
        let others = (0..clean.skeleton.len()).filter(|&b| b != hinge);
        for b in others {
            assert_eq!(joint(&doc, b), joint(&clean, b), "{what}: bone {b}");
        }
    }
    // A described skeleton that is invalid as a whole (a zero hinge axis): all plain, a warning.
    let mut json = humanoid_gltf();
    json["nodes"][hinge]["extras"]["ossa"]["bone"]["joint"]["axis"] =
        serde_json::json!([0.0, 0.0, 0.0]);
    let doc = import_json(&json);
    assert!(
        doc.warnings.iter().any(|w| w.contains("plain glTF")),
        "{:?}",
        doc.warnings
    );
    // Every joint a quaternion ball: a free root (7) and 20 balls (4 each).
    assert_eq!(doc.skeleton.layout().len(), 7 + 20 * 4);
    // A mesh node whose owner does not fit becomes a bone again; scene pins naming no bone.
    let mut json = humanoid_gltf();
    let mesh_node = json["nodes"].as_array().unwrap().len() - 1;
    json["nodes"][mesh_node]["extras"]["ossa"]["mesh_of"] = Value::from(9999);
    json["scenes"][0]["extras"]["ossa"]["pins"] = serde_json::json!(["nobody"]);
    let doc = import_json(&json);
    assert_eq!(doc.skeleton.len(), clean.skeleton.len() + 1);
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains(&format!("node {mesh_node}"))),
        "{:?}",
        doc.warnings
    );
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("scene") && w.contains("pins")),
        "{:?}",
        doc.warnings
    );
    // A hinge description on a node whose translation a plain animation drives.
    for animated in [false, true] {
        let mut b = gltf_common::Builder::new();
        let hinge = serde_json::json!({"ossa": {"bone": {"offset": [0.0, 1.0, 0.0], "joint": {"type": "hinge", "axis": [1.0, 0.0, 0.0], "limit": null}, "rest": [0.0]}}});
        let child = b.node(
            serde_json::json!({"name": "knee", "translation": [0.0, 1.0, 0.0], "extras": hinge}),
        );
        let top = b.node(serde_json::json!({"name": "hip", "children": [child]}));
        b.root(top);
        if animated {
            let times = b.floats(&[0.0, 1.0], "SCALAR");
            let values = b.floats(&[0.0, 1.0, 0.0, 0.0, 1.5, 0.0], "VEC3");
            b.animation(
                serde_json::json!({"samplers": [{"input": times, "output": values}],
                "channels": [{"sampler": 0, "target": {"node": child, "path": "translation"}}]}),
            );
        }
        let doc = ossa_io::gltf::import(&b.gltf(), None, "knee.gltf", "knee").unwrap();
        let knee = doc.skeleton.bone_index("knee").unwrap();
        let kind = doc.skeleton.bones()[knee].joint.kind_name();
        if animated {
            assert_eq!(kind, "free", "{:?}", doc.warnings);
            assert!(
                doc.warnings
                    .iter()
                    .any(|w| w.contains("node 0 ('knee')") && w.contains("translation")),
                "{:?}",
                doc.warnings
            );
        } else {
            assert_eq!(kind, "hinge", "{:?}", doc.warnings);
        }
    }
    // Garbage extras of every kind: never a panic.
    for garbage in [
        serde_json::json!(null),
        serde_json::json!([1, 2]),
        serde_json::json!({"ossa": {"bone": "x", "mesh_of": -1}}),
    ] {
        let mut json = humanoid_gltf();
        for node in json["nodes"].as_array_mut().unwrap() {
            node["extras"] = garbage.clone();
        }
        json["scenes"][0]["extras"] = garbage.clone();
        let doc = import_json(&json);
        assert!(doc.skeleton.len() >= clean.skeleton.len());
    }
}

#[test]
fn skin_joints_keep_their_names_when_other_nodes_share_them() {
    // SimpleSkin with Warrior's clash: the skinned mesh's node is called like a joint ("collar",
    // and it comes first depth-first), another node like the second joint ("hood").
    let text = std::fs::read_to_string(shared("gltf/SimpleSkin.gltf")).unwrap();
    let mut json: Value = serde_json::from_str(&text).unwrap();
    json["nodes"][0]["name"] = Value::from("collar");
    json["nodes"][1]["name"] = Value::from("collar");
    json["nodes"][2]["name"] = Value::from("hood");
    json["nodes"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"name": "hood"}));
    json["nodes"][0]["children"] = serde_json::json!([1, 3]);
    let path = out_dir().join("clash.gltf");
    std::fs::write(&path, json.to_string()).unwrap();
    let file = path.display().to_string();
    let report = inspect(&file);
    let named: Vec<(String, u64)> = report["bones"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            (
                b["name"].as_str().unwrap().to_string(),
                b["node"].as_u64().unwrap(),
            )
        })
        .collect();
    let node_of = |name: &str| named.iter().find(|(n, _)| n == name).map(|(_, i)| *i);
    assert_eq!(node_of("collar"), Some(1), "{named:?}");
    assert_eq!(node_of("hood"), Some(2), "{named:?}");
    assert_eq!(node_of("collar_0"), Some(0), "{named:?}");
    assert_eq!(node_of("hood_3"), Some(3), "{named:?}");
    // fk lists the skin joints under their node names, with their node index and the node's
    // global transform (an independent computation from the JSON).
    let (code, stdout, stderr) = ossa(&["fk", &file, "--anim", "0", "--time", "0.7", "--json"]);
    assert_eq!(code, 0, "{stderr}");
    let fk: Value = serde_json::from_str(&stdout).unwrap();
    let doc = ossa_io::load_document(&file).unwrap();
    let q = doc.animations[0].sample(&doc.skeleton, 0.7);
    let world = ossa_model::fk::world_transforms(&doc.skeleton, &q);
    for (name, node) in [("collar", 1), ("hood", 2)] {
        let bone = fk["bones"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["name"] == name)
            .unwrap_or_else(|| panic!("{name} missing from fk"));
        assert_eq!(bone["node"], Value::from(node));
        let b = doc.skeleton.bone_index(name).unwrap();
        let expected = glam::Mat4::from(world[b]).to_cols_array();
        for (x, y) in bone["world"].as_array().unwrap().iter().zip(expected) {
            assert!((x.as_f64().unwrap() - f64::from(y)).abs() < 1e-6);
        }
    }
    // At rest, the joints' world transforms are the glTF node globals.
    let globals = gltf_common::global_matrices(&json);
    let rest = ossa_model::fk::world_transforms(&doc.skeleton, &doc.skeleton.rest_pose());
    for (name, node) in [("collar", 1), ("hood", 2), ("collar_0", 0)] {
        let m = glam::Mat4::from(rest[doc.skeleton.bone_index(name).unwrap()]).to_cols_array();
        let g = globals[node].as_ref().unwrap();
        for k in 0..16 {
            assert!((f64::from(m[k]) - g[k]).abs() < 1e-6, "{name}");
        }
    }
}

/// Accessor `a` of `json` (embedded data URIs) as f64 rows of `width` numbers.
fn rows(json: &Value, a: usize, width: usize) -> Vec<Vec<f64>> {
    let acc = &json["accessors"][a];
    let view = &json["bufferViews"][acc["bufferView"].as_u64().unwrap() as usize];
    let buffer = &json["buffers"][view["buffer"].as_u64().unwrap() as usize];
    let bytes =
        gltf_common::base64_decode(buffer["uri"].as_str().unwrap().split_once(',').unwrap().1);
    let size = if acc["componentType"] == 5126 { 4 } else { 2 };
    let stride = view["byteStride"]
        .as_u64()
        .map_or(width * size, |s| s as usize);
    let start = (view["byteOffset"].as_u64().unwrap_or(0) + acc["byteOffset"].as_u64().unwrap_or(0))
        as usize;
    (0..acc["count"].as_u64().unwrap() as usize)
        .map(|i| {
            (0..width)
                .map(|k| {
                    let at = start + i * stride + k * size;
                    if size == 4 {
                        f64::from(f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()))
                    } else {
                        f64::from(u16::from_le_bytes(bytes[at..at + 2].try_into().unwrap()))
                    }
                })
                .collect()
        })
        .collect()
}

/// The skinned vertices of SimpleSkin-like `json` with node scales `scales` (node, xyz), by the
/// glTF spec: global = Π T·R·S, joint matrix = global(joint) · inverseBind, v' = Σ wᵢ Jᵢ v.
fn reference_vertices(json: &Value, scales: &[(usize, [f64; 3])]) -> Vec<[f64; 3]> {
    let mut posed = json.clone();
    for (node, s) in scales {
        posed["nodes"][*node]["scale"] = serde_json::json!(s);
    }
    let globals = gltf_common::global_matrices(&posed);
    let prim = &json["meshes"][0]["primitives"][0]["attributes"];
    let at = |k: &str| prim[k].as_u64().unwrap() as usize;
    let positions = rows(json, at("POSITION"), 3);
    let joints = rows(json, at("JOINTS_0"), 4);
    let weights = rows(json, at("WEIGHTS_0"), 4);
    let skin = &json["skins"][0];
    let ibms = rows(
        json,
        skin["inverseBindMatrices"].as_u64().unwrap() as usize,
        16,
    );
    let joint_nodes: Vec<usize> = skin["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_u64().unwrap() as usize)
        .collect();
    let mul = |a: &[f64], b: &[f64]| -> Vec<f64> {
        (0..16)
            .map(|k| (0..4).map(|i| a[i * 4 + k % 4] * b[(k / 4) * 4 + i]).sum())
            .collect()
    };
    let palette: Vec<Vec<f64>> = joint_nodes
        .iter()
        .zip(&ibms)
        .map(|(&n, ibm)| mul(globals[n].as_ref().unwrap(), ibm))
        .collect();
    positions
        .iter()
        .enumerate()
        .map(|(v, p)| {
            let mut out = [0.0; 3];
            for slot in 0..4 {
                let (j, w) = (joints[v][slot] as usize, weights[v][slot]);
                let m = &palette[j];
                for r in 0..3 {
                    out[r] += w * (m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
                }
            }
            out
        })
        .collect()
}

/// `ossa skin FILE --anim A --time T --json` positions of the first primitive.
fn skinned(file: &str, anim: &str, time: f64, method: &str) -> Vec<[f64; 3]> {
    let t = time.to_string();
    let (code, stdout, stderr) = ossa(&[
        "skin", file, "--anim", anim, "--time", &t, "--method", method, "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: Value = serde_json::from_str(&stdout).unwrap();
    v["meshes"][0]["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| std::array::from_fn(|k| p[k].as_f64().unwrap()))
        .collect()
}

#[test]
fn animated_scale_drives_skinning_like_the_gltf_spec_and_survives_export() {
    let json = gltf_common::scaled_simple_skin();
    let path = out_dir().join("scaled_simple_skin.gltf");
    std::fs::write(&path, json.to_string()).unwrap();
    let file = path.display().to_string();
    let lerp = |keys: &[[f64; 3]; 3], t: f64| -> [f64; 3] {
        let (k, u) = if t >= 1.0 { (1, t - 1.0) } else { (0, t) };
        std::array::from_fn(|i| keys[k][i] + (keys[k + 1][i] - keys[k][i]) * u)
    };
    let root = [[1.0, 1.0, 1.0], [1.2, 0.8, 1.1], [1.0, 1.0, 1.0]];
    let tip = [[1.0, 1.0, 1.0], [2.0, 0.5, 1.5], [0.7, 1.3, 1.0]];
    let exported = out_dir()
        .join("scaled_simple_skin_out.glb")
        .display()
        .to_string();
    let (code, _, stderr) = ossa(&["convert", &file, &exported]);
    assert_eq!(code, 0, "{stderr}");
    assert_valid(
        &std::fs::read(&exported).unwrap(),
        "scaled_simple_skin_out_check.glb",
    );
    assert_eq!(
        inspect(&exported)["animations"],
        inspect(&file)["animations"]
    );
    let mut largest = 0.0f64;
    for t in [0.0, 0.25, 0.6, 1.0, 1.4, 2.0] {
        let expected = reference_vertices(&json, &[(1, lerp(&root, t)), (2, lerp(&tip, t))]);
        for source in [&file, &exported] {
            let got = skinned(source, "Breathe", t, "lbs");
            assert_eq!(got.len(), expected.len());
            for (g, e) in got.iter().zip(&expected) {
                for k in 0..3 {
                    largest = largest.max((g[k] - e[k]).abs());
                    assert!(
                        (g[k] - e[k]).abs() < 1e-5,
                        "{source} t = {t}: {g:?} vs {e:?}"
                    );
                }
            }
        }
        // The scale really moves vertices (not a test that cannot fail).
        if t == 1.0 {
            let rest = reference_vertices(&json, &[]);
            let moved = rest
                .iter()
                .zip(&expected)
                .any(|(a, b)| (a[1] - b[1]).abs() > 0.1);
            assert!(moved);
        }
    }
    println!("animated scale: largest vertex error {largest:e}");
    // DQS splits the scale off and blends it linearly: a vertex bound to one joint only is that
    // joint's full matrix times the vertex, as in LBS.
    let lbs = skinned(&file, "Breathe", 1.4, "lbs");
    let dqs = skinned(&file, "Breathe", 1.4, "dqs");
    let weights = rows(&json, 3, 4);
    for (v, w) in weights.iter().enumerate() {
        if w.iter().filter(|&&x| x > 0.0).count() == 1 {
            for k in 0..3 {
                assert!((lbs[v][k] - dqs[v][k]).abs() < 1e-5, "vertex {v}");
            }
        }
    }
}

#[test]
fn convert_with_scale_keeps_every_animation_scaled() {
    let fox = shared("gltf/Fox.glb");
    let out = out_dir().join("fox_cm.glb").display().to_string();
    let (code, stdout, stderr) = ossa(&["convert", &fox, &out, "--scale", "0.01"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("3 animations"), "{stdout}");
    assert_valid(&std::fs::read(&out).unwrap(), "fox_cm_check.glb");
    let fk = |file: &str| {
        let (code, stdout, stderr) =
            ossa(&["fk", file, "--anim", "Run", "--time", "0.4", "--json"]);
        assert_eq!(code, 0, "{stderr}");
        serde_json::from_str::<Value>(&stdout).unwrap()
    };
    let (a, b) = (fk(&fox), fk(&out));
    for bone in a["bones"].as_array().unwrap() {
        let other = b["bones"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == bone["name"])
            .unwrap();
        for k in 12..15 {
            let (x, y) = (
                bone["world"][k].as_f64().unwrap(),
                other["world"][k].as_f64().unwrap(),
            );
            assert!(
                (x * 0.01 - y).abs() < 1e-5 * (1.0 + x.abs()),
                "{}: {x} vs {y}",
                bone["name"]
            );
        }
    }
}
