//! FBX import measured against the authoring tools: every `NAME_VERSION_FORMAT[_SUFFIX].fbx`
//! in `../shared/data/fbx` is paired with the `NAME_[STACK_]FRAME.obj` files its tool exported
//! of the deformed mesh (files dropped there later are picked up by the same rule). ossa skins
//! the FBX at that frame with its own skinning; every OBJ vertex must have an ossa vertex
//! within 1e-3 of the model's size and the other way round. Then bad input (truncated and
//! flipped bytes never panic, errors are one line naming the file) and the glTF conversion
//! (Y-up metres, posing the same, validator-clean when the validator is installed).

use std::path::{Path, PathBuf};

use glam::Vec3;
use ossa_model::animation::imported::find_animation;
use ossa_model::document::Document;
use ossa_model::skinning::Skinner;

/// Frames per second of the shared files' OBJ frames (CREDITS.md: 24 fps).
const OBJ_FRAME_RATE: f64 = 24.0;
/// Allowed distance, as a fraction of the model's bounding-box diagonal.
const TOLERANCE: f32 = 1e-3;

fn shared_fbx() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/fbx")
}

/// The positions of an OBJ file's `v` lines (test-only reader).
fn obj_positions(path: &Path) -> Vec<Vec3> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|rest| {
            let v: Vec<f32> = rest
                .split_whitespace()
                .take(3)
                .map(|x| x.parse().unwrap())
                .collect();
            assert_eq!(v.len(), 3, "{}: a v line without x y z", path.display());
            Vec3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// One OBJ export of an FBX: which stack (by name, if the file name says) at which frame.
#[derive(Debug)]
struct Frame {
    obj: PathBuf,
    stack: Option<String>,
    frame: u32,
}

/// The FBX files of the shared folder with their OBJ frames. The FBX stem's part before
/// `_<4-digit version>_` is the model name; an OBJ `MODEL_[STACK_]FRAME.obj` belongs to it.
fn pairs() -> Vec<(PathBuf, Vec<Frame>)> {
    let files: Vec<PathBuf> = std::fs::read_dir(shared_fbx())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let stem = |p: &Path| p.file_stem().unwrap().to_str().unwrap().to_string();
    let mut out = Vec::new();
    for fbx in files.iter().filter(|p| ossa_io::extension_of(p) == "fbx") {
        let s = stem(fbx);
        let parts: Vec<&str> = s.split('_').collect();
        let Some(v) = parts
            .iter()
            .position(|p| p.len() == 4 && p.bytes().all(|b| b.is_ascii_digit()))
        else {
            continue;
        };
        let model = parts[..v].join("_") + "_";
        let mut frames = Vec::new();
        for obj in files.iter().filter(|p| ossa_io::extension_of(p) == "obj") {
            let Some(rest) = stem(obj).strip_prefix(&model).map(str::to_string) else {
                continue;
            };
            let (stack, frame) = match rest.rsplit_once('_') {
                Some((stack, frame)) => (Some(stack.to_string()), frame.to_string()),
                None => (None, rest),
            };
            if let Ok(frame) = frame.parse() {
                frames.push(Frame {
                    obj: obj.clone(),
                    stack,
                    frame,
                });
            }
        }
        frames.sort_by_key(|f| f.obj.clone());
        out.push((fbx.clone(), frames));
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The animation a frame names: by stack name (any case; Blender names stacks
/// `ARMATURE|ACTION`, so the action alone matches too), else the only one.
fn animation_of(doc: &Document, frame: &Frame) -> usize {
    let by_name = frame.stack.as_ref().and_then(|s| {
        doc.animations
            .iter()
            .position(|a| {
                let action = a.name.rsplit('|').next().unwrap_or(&a.name);
                a.name.eq_ignore_ascii_case(s) || action.eq_ignore_ascii_case(s)
            })
            .or_else(|| find_animation(&doc.animations, s))
    });
    by_name.unwrap_or_else(|| {
        assert_eq!(
            doc.animations.len(),
            1,
            "{:?}: no stack named {:?} among {:?}",
            frame.obj,
            frame.stack,
            doc.animations.iter().map(|a| &a.name).collect::<Vec<_>>()
        );
        0
    })
}

/// Every skinned vertex of `doc` posed by animation `anim` at `time`, world space.
fn skinned_at(doc: &Document, anim: usize, time: f64) -> Vec<Vec3> {
    let animation = &doc.animations[anim];
    let q = animation.sample(&doc.skeleton, time);
    let skeleton = match animation.sample_scales(&doc.skeleton, time) {
        Some(scales) => doc.skeleton.with_scales(&scales).unwrap(),
        None => doc.skeleton.clone(),
    };
    let world = ossa_model::fk::world_transforms(&skeleton, &q);
    let mut out = Vec::new();
    let mut skinner = Skinner::new();
    for mesh in &doc.meshes {
        skinner.update_mesh(mesh, &world).unwrap();
        out.extend_from_slice(&skinner.positions);
    }
    out
}

fn diagonal(points: &[Vec3]) -> f32 {
    let lo = points
        .iter()
        .fold(Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
    let hi = points
        .iter()
        .fold(Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
    (hi - lo).length()
}

/// The largest distance from a point of `from` to its nearest point of `to`, and which point.
fn farthest_nearest(from: &[Vec3], to: &[Vec3]) -> (f32, usize) {
    from.iter()
        .enumerate()
        .map(|(i, p)| {
            let d = to
                .iter()
                .map(|q| p.distance_squared(*q))
                .fold(f32::INFINITY, f32::min);
            (d.sqrt(), i)
        })
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a })
}

#[test]
fn every_shared_fbx_skins_like_its_authoring_tool_at_every_exported_frame() {
    let pairs = pairs();
    assert!(pairs.len() >= 2, "{pairs:?}");
    let mut checked = 0;
    for (fbx, frames) in &pairs {
        assert!(!frames.is_empty(), "{}: no OBJ frames", fbx.display());
        let doc = ossa_io::load_document(fbx.to_str().unwrap()).unwrap();
        assert!(!doc.meshes.is_empty(), "{}", fbx.display());
        assert!(
            doc.meshes.iter().all(|m| m.is_skinned()),
            "{}",
            fbx.display()
        );
        for frame in frames {
            let anim = animation_of(&doc, frame);
            let time = f64::from(frame.frame) / OBJ_FRAME_RATE;
            let ours = skinned_at(&doc, anim, time);
            let theirs = obj_positions(&frame.obj);
            let size = diagonal(&theirs);
            let (d_theirs, i) = farthest_nearest(&theirs, &ours);
            let (d_ours, j) = farthest_nearest(&ours, &theirs);
            println!(
                "{} '{}' frame {}: {} OBJ / {} ossa vertices, size {size:.4}, worst {:.2e} / {:.2e} of size",
                frame.obj.file_name().unwrap().to_string_lossy(),
                doc.animations[anim].name,
                frame.frame,
                theirs.len(),
                ours.len(),
                d_theirs / size,
                d_ours / size,
            );
            assert!(
                d_theirs <= TOLERANCE * size,
                "{:?}: OBJ vertex {i} ({}) is {d_theirs} from ossa's (size {size})",
                frame.obj,
                theirs[i]
            );
            assert!(
                d_ours <= TOLERANCE * size,
                "{:?}: ossa vertex {j} ({}) is {d_ours} from the OBJ's (size {size})",
                frame.obj,
                ours[j]
            );
            if frame.frame > 0 {
                // The comparison can fail: the stack's first frame is far from this one.
                let first = skinned_at(&doc, anim, 0.0);
                assert!(
                    farthest_nearest(&theirs, &first).0 > TOLERANCE * size,
                    "{:?}",
                    frame.obj
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 5, "{checked} frames");
}

fn load(name: &str) -> Document {
    ossa_io::load_document(shared_fbx().join(name).to_str().unwrap()).unwrap()
}

#[test]
fn the_shared_files_facts_come_through() {
    use ossa_model::joint::{Chart, Joint};
    use ossa_model::rotation::EulerOrder;
    use ossa_model::space::{AxisDirection, FileSpace};
    let xyz = Chart::Euler {
        order: EulerOrder::xyz,
    };
    let maya = load("maya_game_sausage_7500_binary_wiggle.fbx");
    let y_up = |unit_meters| FileSpace {
        right: AxisDirection::PositiveX,
        up: AxisDirection::PositiveY,
        front: AxisDirection::PositiveZ,
        unit_meters,
    };
    assert_eq!(maya.space, Some(y_up(0.01)), "Maya works in centimetres");
    assert_eq!(maya.animations.len(), 1);
    assert_eq!(maya.animations[0].name, "wiggle");
    let bones = maya.skeleton.bones();
    let joint1 = &bones[maya.skeleton.bone_index("joint1").unwrap()];
    assert_eq!(joint1.joint, Joint::Free { chart: xyz }, "the root is free");
    // Maya's joint orient (FBX PreRotation) of joint1 is 90° about z; its own angles stay zero.
    let orient = glam::Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    assert!(
        joint1.pre_rotation.dot(orient).abs() > 1.0 - 1e-6,
        "{}",
        joint1.pre_rotation
    );
    for name in ["joint2", "joint3", "joint4"] {
        let b = &bones[maya.skeleton.bone_index(name).unwrap()];
        assert!(
            matches!(b.joint, Joint::Ball { chart, .. } if chart == xyz),
            "{name}: rotation-only animation makes a ball in the node's Euler order: {:?}",
            b.joint
        );
        assert!(
            b.rest.iter().all(|a| a.abs() < 1e-9),
            "{name}: {:?}",
            b.rest
        );
    }
    assert!(maya.meshes.iter().all(|m| m.is_skinned()));

    let blender = load("blender_279_sausage_7400_binary.fbx");
    assert_eq!(blender.space, Some(y_up(1.0)));
    let names: Vec<&str> = blender.animations.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["Skeleton|Base", "Skeleton|Spin", "Skeleton|Wiggle"]);
    let mesh = &blender.meshes[0];
    assert_eq!(mesh.skin().bones.len(), 3, "three clusters");
    assert!(mesh.influences().per_vertex() >= 2);
    assert!(blender.warnings.is_empty(), "{:?}", blender.warnings);
}

/// Loads `bytes` as `name` and checks the outcome: a document, or a one-line error naming the
/// file (a panic fails the test).
fn load_or_one_line_error(bytes: &[u8], name: &str) -> bool {
    match ossa_io::load_bytes(name, bytes) {
        Ok(_) => true,
        Err(e) => {
            let text = e.to_string();
            assert!(text.starts_with(name), "{text}");
            assert!(!text.contains('\n'), "{text}");
            false
        }
    }
}

#[test]
fn truncated_and_flipped_fbx_files_are_errors_or_documents_never_panics() {
    for (fbx, _) in pairs() {
        let bytes = std::fs::read(&fbx).unwrap();
        let name = fbx.file_name().unwrap().to_str().unwrap();
        let mut refused = 0;
        for k in 0..64 {
            let len = bytes.len() * k / 64;
            refused += usize::from(!load_or_one_line_error(&bytes[..len], name));
        }
        assert!(
            refused >= 60,
            "{name}: only {refused} of 64 truncations refused"
        );
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200 {
            let mut flipped = bytes.clone();
            for _ in 0..4 {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                let at = (state % bytes.len() as u64) as usize;
                flipped[at] ^= 1 << (state >> 60 & 7);
            }
            load_or_one_line_error(&flipped, name);
        }
    }
    let missing = ossa_io::load_document("no/such/file.fbx").unwrap_err();
    assert!(
        missing
            .to_string()
            .starts_with("no/such/file.fbx: cannot read"),
        "{missing}"
    );
    let text = ossa_io::load_bytes("empty.fbx", b"")
        .unwrap_err()
        .to_string();
    assert_eq!(text, "empty.fbx: cannot read FBX: empty file");
    let text = ossa_io::load_bytes("x.fbx", b"Kaydara FBX Binary  \0\x1a\0")
        .unwrap_err()
        .to_string();
    assert!(
        text.starts_with("x.fbx: cannot read FBX: truncated file"),
        "{text}"
    );
}

/// The Khronos validator's error and warning counts for `bytes`, when Node and
/// `gltf-validator` are installed (`None` otherwise, unless `OSSA_REQUIRE_GLTF_VALIDATOR=1`).
fn validator_counts(bytes: &[u8], name: &str) -> Option<(i64, i64, String)> {
    const SCRIPT: &str = r#"
        import { readFileSync } from 'node:fs';
        import { createRequire } from 'node:module';
        const require = createRequire(process.cwd() + '/');
        let v;
        try { v = require('gltf-validator'); } catch (e) { console.log('unavailable'); process.exit(3); }
        const report = await v.validateBytes(new Uint8Array(readFileSync(process.argv[1])));
        console.log(JSON.stringify([report.issues.numErrors, report.issues.numWarnings,
            report.issues.messages.filter((m) => m.severity <= 1)]));
    "#;
    let dir = std::env::temp_dir().join(format!("ossa-io-fbx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let root = std::process::Command::new("npm")
        .args(["root", "-g"])
        .output()
        .ok();
    let mut command = std::process::Command::new("node");
    command
        .args(["--input-type=module", "-e", SCRIPT])
        .arg(&path);
    if let Some(out) = root {
        command.env("NODE_PATH", String::from_utf8_lossy(&out.stdout).trim());
    }
    let required = std::env::var("OSSA_REQUIRE_GLTF_VALIDATOR").as_deref() == Ok("1");
    match command.output() {
        Ok(out) if out.status.success() => {
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            Some((
                v[0].as_i64().unwrap(),
                v[1].as_i64().unwrap(),
                v[2].to_string(),
            ))
        }
        other => {
            assert!(!required, "the glTF validator cannot run: {other:?}");
            println!("skipping the glTF validator: {other:?}");
            None
        }
    }
}

/// `doc` exported to GLB and read back, and the change of coordinates `C` the export applied.
fn through_gltf(doc: &Document, name: &str) -> (Document, glam::Affine3A) {
    let space = doc.space.unwrap();
    let c = glam::Affine3A::from_scale_rotation_translation(
        Vec3::splat(space.unit_meters as f32),
        space.rotation_to_gltf().unwrap().as_quat(),
        Vec3::ZERO,
    );
    let bytes = ossa_io::export_bytes(doc, name).unwrap();
    if let Some((errors, warnings, messages)) = validator_counts(&bytes, name) {
        assert_eq!((errors, warnings), (0, 0), "{name}: {messages}");
    }
    let back = ossa_io::load_bytes(name, &bytes).unwrap();
    assert_eq!(back.space, None, "glTF is in glTF's space");
    (back, c)
}

#[test]
fn fbx_converts_to_gltf_in_y_up_metres_and_poses_the_same() {
    use ossa_model::space::{AxisDirection, FileSpace};
    let maya = load("maya_game_sausage_7500_binary_wiggle.fbx");
    let mut z_up = load("blender_279_sausage_7400_binary.fbx");
    // The Blender file is Y-up in metres; read as Z-up centimetres it exercises the rotation.
    z_up.space = Some(FileSpace {
        right: AxisDirection::PositiveX,
        up: AxisDirection::PositiveZ,
        front: AxisDirection::NegativeY,
        unit_meters: 0.01,
    });
    for (doc, name) in [(&maya, "maya.glb"), (&z_up, "z_up.gltf")] {
        let (back, c) = through_gltf(doc, name);
        assert_eq!(back.animations.len(), doc.animations.len());
        for (a, animation) in doc.animations.iter().enumerate() {
            let b = find_animation(&back.animations, &animation.name).unwrap();
            for k in 0..=8 {
                let time = animation.duration() * f64::from(k) / 8.0;
                let expected: Vec<Vec3> = skinned_at(doc, a, time)
                    .iter()
                    .map(|&p| c.transform_point3(p))
                    .collect();
                let got = skinned_at(&back, b, time);
                let size = diagonal(&expected);
                assert_eq!(got.len(), expected.len());
                let worst = got
                    .iter()
                    .zip(&expected)
                    .map(|(g, e)| g.distance(*e))
                    .fold(0.0, f32::max);
                assert!(
                    worst <= 1e-4 * size,
                    "{name} '{}' at {time}: {worst} (size {size})",
                    animation.name
                );
            }
        }
    }
    // Y-up metres: the Maya character (centimetres) is a hundredth of its FBX size in glTF.
    let (back, _) = through_gltf(&maya, "maya_size.glb");
    let fbx_size = diagonal(&skinned_at(&maya, 0, 0.5));
    let gltf_size = diagonal(&skinned_at(&back, 0, 0.5));
    assert!(
        (gltf_size / fbx_size - 0.01).abs() < 1e-5,
        "{gltf_size} / {fbx_size}"
    );
}

/// The synthetic character as a file (ufbx reads it from disk like any other).
fn synthetic_file(joints: usize, columns: usize, rows: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-io-fbx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("synthetic_{joints}_{columns}x{rows}.fbx"));
    std::fs::write(&path, ossa_io::fbx::character(joints, columns, rows)).unwrap();
    path
}

#[test]
fn the_synthetic_character_binds_at_rest_and_turns_as_its_curves_say() {
    let doc = ossa_io::load_document(synthetic_file(65, 40, 10).to_str().unwrap()).unwrap();
    assert_eq!(doc.skeleton.len(), 66, "the mesh node and 65 joints");
    assert_eq!(doc.meshes.len(), 1);
    let mesh = &doc.meshes[0];
    assert_eq!(mesh.vertex_count(), 400);
    assert_eq!(mesh.influences().per_vertex(), 4);
    assert_eq!(doc.animations.len(), 1);
    assert_eq!(doc.animations[0].name, "Take 001");
    // At time 0 every joint is at rest, where the clusters were bound: skinning is the identity.
    let rest = skinned_at(&doc, 0, 0.0);
    let worst = rest
        .iter()
        .zip(mesh.positions())
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f32::max);
    assert!(worst < 1e-5, "{worst}");
    // Linear curves from 0° to 10° over a second: at 0.5 s joint k has turned (k + 1) · 5° in
    // the world, about Z.
    let q = doc.animations[0].sample(&doc.skeleton, 0.5);
    let world = ossa_model::fk::world_transforms(&doc.skeleton, &q);
    for k in [0usize, 1, 30, 64] {
        let b = doc.skeleton.bone_index(&format!("joint{k}")).unwrap();
        let (_, r, _) = world[b].to_scale_rotation_translation();
        let expected = glam::Quat::from_rotation_z(((k + 1) as f32 * 5.0).to_radians());
        assert!(
            r.dot(expected).abs() > 1.0 - 1e-6,
            "joint{k}: {r} vs {expected}"
        );
    }
}

/// Issue 27's budget: a 50,000-vertex, 65-joint character opens in under a second.
#[cfg(not(debug_assertions))]
#[test]
fn a_50000_vertex_65_joint_fbx_loads_in_under_a_second() {
    let path = synthetic_file(65, 250, 200);
    let bytes = std::fs::metadata(&path).unwrap().len();
    let mut times = Vec::new();
    let mut vertices = 0;
    for _ in 0..3 {
        let start = std::time::Instant::now();
        let doc = ossa_io::load_document(path.to_str().unwrap()).unwrap();
        times.push(start.elapsed().as_secs_f64());
        vertices = doc.meshes.iter().map(|m| m.vertex_count()).sum::<usize>();
        assert_eq!(doc.skeleton.len(), 66);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "synthetic FBX: {vertices} vertices, 65 joints, {:.1} MB ASCII: load {:.1} ms (best {:.1} ms)",
        bytes as f64 / 1e6,
        times[1] * 1e3,
        times[0] * 1e3
    );
    assert_eq!(vertices, 50_000);
    assert!(times[1] < 1.0, "{times:?}");
}

#[test]
fn a_project_made_from_an_fbx_reopens_its_meshes_animations_and_space() {
    let doc = load("maya_game_sausage_7500_binary_wiggle.fbx");
    let source = doc.mesh_source.clone().unwrap();
    assert!(Path::new(&source).is_absolute(), "{source}");
    let text = ossa_io::project::to_string(&doc);
    let back = ossa_io::project::parse(&text, "sausage.ossa").unwrap();
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_eq!(back.meshes, doc.meshes);
    assert_eq!(back.animations, doc.animations);
    assert_eq!(back.space, doc.space);
    assert_eq!(back.skeleton, doc.skeleton);
}

/// A two-node ASCII FBX using FBX's transform rules that glTF lacks: node `a` (a limb) with a
/// YXZ rotation order, pre- and post-rotation, equal rotation and scaling pivots, a rotation
/// offset and scale; its child `b` (a mesh) with a ZXY order, a pre-rotation, a pivot and a
/// geometric translation; a triangle on `b`.
const TRANSFORM_RULES: &str = r#"; FBX 7.4.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7400
}
Objects:  {
	NodeAttribute: 10, "NodeAttribute::", "LimbNode" {
		TypeFlags: "Skeleton"
	}
	Model: 11, "Model::a", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "RotationOrder", "enum", "", "",3
			P: "RotationActive", "bool", "", "",1
			P: "PreRotation", "Vector3D", "Vector", "",10,20,30
			P: "PostRotation", "Vector3D", "Vector", "",5,-15,25
			P: "RotationPivot", "Vector3D", "Vector", "",1,2,3
			P: "ScalingPivot", "Vector3D", "Vector", "",1,2,3
			P: "RotationOffset", "Vector3D", "Vector", "",0.5,0,0
			P: "Lcl Translation", "Lcl Translation", "", "A",4,5,6
			P: "Lcl Rotation", "Lcl Rotation", "", "A",30,40,50
			P: "Lcl Scaling", "Lcl Scaling", "", "A",2,2,2
		}
	}
	Model: 12, "Model::b", "Mesh" {
		Version: 232
		Properties70:  {
			P: "RotationOrder", "enum", "", "",4
			P: "RotationActive", "bool", "", "",1
			P: "PreRotation", "Vector3D", "Vector", "",-20,0,45
			P: "RotationPivot", "Vector3D", "Vector", "",0.5,0,0
			P: "ScalingPivot", "Vector3D", "Vector", "",0.5,0,0
			P: "Lcl Translation", "Lcl Translation", "", "A",1,0,0
			P: "Lcl Rotation", "Lcl Rotation", "", "A",-60,15,80
			P: "GeometricTranslation", "Vector3D", "Vector", "",0,1,0
		}
	}
	Geometry: 13, "Geometry::tri", "Mesh" {
		Vertices: *9 {
			a: 0,0,0,1,0,0,0,1,0
		}
		PolygonVertexIndex: *3 {
			a: 0,1,-3
		}
		GeometryVersion: 124
	}
}
Connections:  {
	C: "OO",11,0
	C: "OO",10,11
	C: "OO",12,11
	C: "OO",13,12
}
"#;

#[test]
fn fbx_pivots_pre_and_post_rotation_orders_and_geometric_transforms_place_the_mesh() {
    use glam::{DAffine3, DQuat, DVec3, EulerRot};
    let doc = ossa_io::load_bytes("rules.fbx", TRANSFORM_RULES.as_bytes()).unwrap();
    let euler_xyz = |x: f64, y: f64, z: f64| {
        DQuat::from_euler(
            EulerRot::ZYX,
            z.to_radians(),
            y.to_radians(),
            x.to_radians(),
        )
    };
    let t = |x, y, z| DAffine3::from_translation(DVec3::new(x, y, z));
    let r = DAffine3::from_quat;
    // FBX's node transform, written out: T · Roff · Rp · Rpre · R · Rpost⁻¹ · Rp⁻¹ · Soff · Sp · S · Sp⁻¹.
    let rotation_yxz = |x: f64, y: f64, z: f64| {
        // Order YXZ applies Y first: R = Rz · Rx · Ry.
        DQuat::from_rotation_z(z.to_radians())
            * DQuat::from_rotation_x(x.to_radians())
            * DQuat::from_rotation_y(y.to_radians())
    };
    let rotation_zxy = |x: f64, y: f64, z: f64| {
        DQuat::from_rotation_y(y.to_radians())
            * DQuat::from_rotation_x(x.to_radians())
            * DQuat::from_rotation_z(z.to_radians())
    };
    let a = t(4.0, 5.0, 6.0)
        * t(0.5, 0.0, 0.0)
        * t(1.0, 2.0, 3.0)
        * r(euler_xyz(10.0, 20.0, 30.0)
            * rotation_yxz(30.0, 40.0, 50.0)
            * euler_xyz(5.0, -15.0, 25.0).inverse())
        * t(-1.0, -2.0, -3.0)
        * t(1.0, 2.0, 3.0)
        * DAffine3::from_scale(DVec3::splat(2.0))
        * t(-1.0, -2.0, -3.0);
    let b = t(1.0, 0.0, 0.0)
        * t(0.5, 0.0, 0.0)
        * r(euler_xyz(-20.0, 0.0, 45.0) * rotation_zxy(-60.0, 15.0, 80.0))
        * t(-0.5, 0.0, 0.0);
    let geometric = t(0.0, 1.0, 0.0);
    let world = a * b * geometric;
    let expected: Vec<DVec3> = [DVec3::ZERO, DVec3::X, DVec3::Y]
        .iter()
        .map(|&v| world.transform_point3(v))
        .collect();
    let q = doc.skeleton.rest_pose();
    let bones = ossa_model::fk::world_transforms(&doc.skeleton, &q);
    let mesh = &doc.meshes[0];
    let mut skinner = Skinner::new();
    skinner.update_mesh(mesh, &bones).unwrap();
    for e in &expected {
        let nearest = skinner
            .positions
            .iter()
            .map(|p| p.as_dvec3().distance(*e))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-5,
            "{e}: nearest ossa vertex {nearest} away ({:?})",
            skinner.positions
        );
    }
    // The joints keep the file's own Euler angles in the node's order (a: YXZ, b: fixed mesh).
    let a_bone = &doc.skeleton.bones()[doc.skeleton.bone_index("a").unwrap()];
    let coords: Vec<f64> = a_bone.rest[3..].iter().map(|v| v.to_degrees()).collect();
    for (got, want) in coords.iter().zip([40.0, 30.0, 50.0]) {
        assert!((got - want).abs() < 1e-9, "a: {coords:?}");
    }
}

#[test]
fn a_keyed_clip_converts_to_gltf_space_with_its_root_translation_turned() {
    use ossa_model::space::{AxisDirection, FileSpace};
    let mut doc = load("blender_279_sausage_7400_binary.fbx");
    doc.space = Some(FileSpace {
        right: AxisDirection::PositiveX,
        up: AxisDirection::PositiveZ,
        front: AxisDirection::NegativeY,
        unit_meters: 0.01,
    });
    let spin = find_animation(&doc.animations, "Skeleton|Spin").unwrap();
    let mut clip =
        ossa_model::animation::imported::clip_from_imported(&doc.skeleton, &doc.animations[spin]);
    let root = doc.skeleton.bone_index("Skeleton").unwrap();
    let tx = doc.skeleton.layout().bone_dofs(root).start;
    for (k, (t, v)) in [
        (0usize, (0.0, 1.0)),
        (0, (0.5, 3.0)),
        (1, (0.2, -2.0)),
        (2, (0.4, 0.7)),
    ] {
        clip.curve_mut(tx + k).unwrap().insert(t, v);
    }
    doc.clip = Some(clip);
    let space = doc.space.unwrap();
    let converted = ossa_model::space::to_gltf_space(&doc).unwrap().unwrap();
    let c = glam::Affine3A::from_scale_rotation_translation(
        Vec3::splat(0.01),
        space.rotation_to_gltf().unwrap().as_quat(),
        Vec3::ZERO,
    );
    for k in 0..=10 {
        let time = 0.08 * f64::from(k);
        let before = doc.clip.as_ref().unwrap().sample(&doc.pose, time);
        let after = converted
            .clip
            .as_ref()
            .unwrap()
            .sample(&converted.pose, time);
        let w0 = ossa_model::fk::world_transforms(&doc.skeleton, &before);
        let w1 = ossa_model::fk::world_transforms(&converted.skeleton, &after);
        for (b, (a, z)) in w0.iter().zip(&w1).enumerate() {
            let expected = c.transform_point3(Vec3::from(a.translation));
            let got = Vec3::from(z.translation);
            assert!(
                got.distance(expected) < 1e-6,
                "bone {b} at {time}: {got} vs {expected}"
            );
        }
    }
}
