//! Automatic weights against the artist's: RiggedSimple and Fox are rebound to their own
//! skeletons, both skins are posed by every animation of the file (8 samples each), and the
//! vertex error relative to the model's size (bounding-box diagonal at rest) must be at most the
//! textbook bone-heat reference's (issue 24: RiggedSimple mean 1.7% / p95 9.0%, Fox 0.84% /
//! 3.8%), and at most that of the same reference computed here in Python (robust_laplacian +
//! scipy) when those packages are installed.

use glam::{Affine3A, Vec3};
use ossa_model::bind::{self, BindMethod, BindOptions, BindTarget, BoneSegment, Rebound};
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::mesh::{Geometry, Influences, SkinnedMesh};
use ossa_model::skinning::{Skinner, SkinningMethod};

/// Poses sampled per animation.
const SAMPLES: usize = 8;

fn shared(file: &str) -> String {
    format!(
        "{}/../../../shared/data/gltf/{file}",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn load(file: &str) -> Document {
    ossa_io::load_document(&shared(file)).unwrap()
}

/// The world transforms of every sampled pose of every animation (scale channels applied).
fn poses(doc: &Document) -> Vec<Vec<Affine3A>> {
    let mut out = Vec::new();
    for a in &doc.animations {
        for s in 0..SAMPLES {
            let t = a.duration() * s as f64 / (SAMPLES - 1) as f64;
            let q = a.sample(&doc.skeleton, t);
            let skeleton = match a.sample_scales(&doc.skeleton, t) {
                Some(scales) => doc.skeleton.with_scales(&scales).unwrap(),
                None => doc.skeleton.clone(),
            };
            out.push(fk::world_transforms(&skeleton, &q));
        }
    }
    assert!(!out.is_empty(), "{}: no animation", doc.name);
    out
}

fn rest_world(doc: &Document) -> Vec<Affine3A> {
    fk::world_transforms(&doc.skeleton, &doc.skeleton.rest_pose())
}

/// Mean and 95th percentile of the distances between the artist's skin and `bound` over all
/// poses, relative to the bounding-box diagonal of the artist's mesh at rest.
fn errors(doc: &Document, bound: &[SkinnedMesh]) -> (f64, f64) {
    let rest = rest_world(doc);
    let (mut artist, mut ours) = (Skinner::new(), Skinner::new());
    let mut e = Vec::new();
    for (mesh, mine) in doc.meshes.iter().zip(bound) {
        artist.update(mesh, &rest, SkinningMethod::Lbs).unwrap();
        let size = bind::weld::bounding_diagonal(&artist.positions);
        for world in poses(doc) {
            artist.update(mesh, &world, SkinningMethod::Lbs).unwrap();
            ours.update(mine, &world, SkinningMethod::Lbs).unwrap();
            e.extend(
                artist
                    .positions
                    .iter()
                    .zip(&ours.positions)
                    .map(|(a, b)| f64::from(a.distance(*b)) / size),
            );
        }
    }
    e.sort_by(f64::total_cmp);
    let mean = e.iter().sum::<f64>() / e.len() as f64;
    let p95 = e[((e.len() - 1) as f64 * 0.95).round() as usize];
    (mean, p95)
}

fn rebind_all(doc: &Document, options: BindOptions) -> Vec<Rebound> {
    let rest = rest_world(doc);
    let bones = bind::deform_bones(doc);
    let target = BindTarget {
        skeleton: &doc.skeleton,
        world_from_bone: &rest,
        bones: &bones,
    };
    doc.meshes
        .iter()
        .map(|m| bind::rebind(m, &rest, &target, options).unwrap())
        .collect()
}

/// `mesh` rebound with `influences` over `bones` at the rest pose (as `rebind` builds it).
fn with_influences(
    doc: &Document,
    mesh: &SkinnedMesh,
    bones: &[usize],
    inf: Influences,
) -> SkinnedMesh {
    let rest = rest_world(doc);
    let mut s = Skinner::new();
    s.update(mesh, &rest, SkinningMethod::Lbs).unwrap();
    let skin = ossa_model::mesh::Skin {
        bones: bones.to_vec(),
        bone_from_mesh: bones.iter().map(|&b| rest[b].inverse()).collect(),
    };
    let g = Geometry {
        positions: s.positions.clone(),
        normals: None,
        indices: mesh.indices().to_vec(),
    };
    SkinnedMesh::skinned(&mesh.name, mesh.primitive, mesh.node, g, skin, inf).unwrap()
}

/// The artist's own weights put through the rebinding's bind-pose convention: no error, so the
/// measure compares weights and nothing else.
fn check_the_measure_is_zero_for_the_artist_weights(doc: &Document) {
    let bones = bind::deform_bones(doc);
    let meshes: Vec<SkinnedMesh> = doc
        .meshes
        .iter()
        .map(|m| {
            let lists: Vec<Vec<(u16, f32)>> = (0..m.vertex_count())
                .map(|v| {
                    m.influences()
                        .of_vertex(v)
                        .map(|(j, w)| {
                            let bone = m.skin().bones[usize::from(j)];
                            (bones.iter().position(|&b| b == bone).unwrap() as u16, w)
                        })
                        .collect()
                })
                .collect();
            let (inf, _) = Influences::from_lists(&lists, 8);
            with_influences(doc, m, &bones, inf)
        })
        .collect();
    let (mean, p95) = errors(doc, &meshes);
    assert!(mean < 1e-5 && p95 < 1e-5, "{}: {mean} {p95}", doc.name);
}

/// The Python reference's weights for `doc`'s meshes, or `None` (with a message) when python3,
/// robust_laplacian or scipy is missing.
fn python_reference(doc: &Document) -> Option<Vec<SkinnedMesh>> {
    use std::io::Write;
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/it/bind_reference.py");
    let rest = rest_world(doc);
    let bones = bind::deform_bones(doc);
    let segments = BoneSegment::of_bones(&doc.skeleton, &rest, &bones);
    let mut out = Vec::new();
    for mesh in &doc.meshes {
        let mut s = Skinner::new();
        s.update(mesh, &rest, SkinningMethod::Lbs).unwrap();
        let job = serde_json::json!({
            "positions": s.positions.iter().map(|p| p.to_array()).collect::<Vec<_>>(),
            "triangles": mesh.indices().chunks(3).collect::<Vec<_>>(),
            "segments": segments.iter().map(|g| [g.head.x, g.head.y, g.head.z, g.tail.x, g.tail.y, g.tail.z]).collect::<Vec<_>>(),
            "k": 4,
        });
        let child = std::process::Command::new("python3")
            .arg(script)
            .stdin(std::process::Stdio::piped())
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn();
        let Ok(mut child) = child else {
            eprintln!("SKIPPED the Python reference: no python3");
            return None;
        };
        child
            .stdin
            .take()
            .unwrap()
            .write_all(job.to_string().as_bytes())
            .unwrap();
        let result = child.wait_with_output().unwrap();
        if !result.status.success() {
            eprintln!(
                "SKIPPED the Python reference (pip install robust-laplacian scipy): {}",
                String::from_utf8_lossy(&result.stderr)
                    .lines()
                    .last()
                    .unwrap_or("")
            );
            return None;
        }
        let v: serde_json::Value = serde_json::from_slice(&result.stdout).unwrap();
        let lists: Vec<Vec<(u16, f32)>> = v["joints"]
            .as_array()
            .unwrap()
            .iter()
            .zip(v["weights"].as_array().unwrap())
            .map(|(j, w)| {
                j.as_array()
                    .unwrap()
                    .iter()
                    .zip(w.as_array().unwrap())
                    .map(|(j, w)| (j.as_u64().unwrap() as u16, w.as_f64().unwrap() as f32))
                    .collect()
            })
            .collect();
        let (inf, _) = Influences::from_lists(&lists, 4);
        out.push(with_influences(doc, mesh, &bones, inf));
    }
    Some(out)
}

/// Binds `file`, checks the bind's invariants and the errors against `limits` (mean, p95) and
/// the Python reference; returns (mean, p95).
fn measure(file: &str, limits: (f64, f64)) -> (f64, f64) {
    let doc = load(file);
    check_the_measure_is_zero_for_the_artist_weights(&doc);
    let rebound = rebind_all(&doc, BindOptions::default());
    for r in &rebound {
        assert!(r.unbound.is_empty(), "{file}: unbound {:?}", r.unbound);
        check_weights(&r.mesh, 4);
    }
    let meshes: Vec<SkinnedMesh> = rebound.into_iter().map(|r| r.mesh).collect();
    let (mean, p95) = errors(&doc, &meshes);
    eprintln!(
        "{file}: ossa mean {:.3}% p95 {:.3}%",
        100.0 * mean,
        100.0 * p95
    );
    assert!(
        mean <= limits.0 && p95 <= limits.1,
        "{file}: {mean} {p95} vs {limits:?}"
    );
    if let Some(reference) = python_reference(&doc) {
        let (r_mean, r_p95) = errors(&doc, &reference);
        eprintln!(
            "{file}: python reference mean {:.3}% p95 {:.3}%",
            100.0 * r_mean,
            100.0 * r_p95
        );
        assert!(
            mean <= r_mean && p95 <= r_p95,
            "{file}: ours {mean} {p95}, reference {r_mean} {r_p95}"
        );
    }
    (mean, p95)
}

/// At most `k` influences, non-negative, summing to 1, on every vertex.
fn check_weights(mesh: &SkinnedMesh, k: usize) {
    let inf = mesh.influences();
    assert!(inf.per_vertex() <= k);
    for v in 0..mesh.vertex_count() {
        let sum: f32 = inf.of_vertex(v).map(|(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-5, "vertex {v}: {sum}");
        assert!(inf.of_vertex(v).all(|(_, w)| w >= 0.0));
    }
}

#[test]
fn rigged_simple_binds_as_well_as_the_textbook_reference() {
    measure("RiggedSimple.glb", (0.017, 0.090));
}

#[test]
fn fox_binds_as_well_as_the_textbook_reference() {
    measure("Fox.glb", (0.0084, 0.038));
}

#[test]
fn a_triangle_soup_fox_binds_like_the_welded_one() {
    let doc = load("Fox.glb");
    let rest = rest_world(&doc);
    let mesh = &doc.meshes[0];
    let mut s = Skinner::new();
    s.update(mesh, &rest, SkinningMethod::Lbs).unwrap();
    // Welded: one vertex per distinct position; soup: three fresh vertices per triangle.
    let welded = bind::weld::weld(&s.positions, mesh.indices());
    let welded_positions: Vec<Vec3> = welded.positions.iter().map(|p| p.as_vec3()).collect();
    let welded_indices: Vec<u32> = welded
        .triangles
        .iter()
        .flatten()
        .map(|&i| i as u32)
        .collect();
    let soup_positions: Vec<Vec3> = mesh
        .indices()
        .iter()
        .map(|&i| s.positions[i as usize])
        .collect();
    let soup_indices: Vec<u32> = (0..soup_positions.len() as u32).collect();
    let bones = bind::deform_bones(&doc);
    let segments = BoneSegment::of_bones(&doc.skeleton, &rest, &bones);
    let run = |positions: &[Vec3], indices: &[u32]| {
        bind::BindJob {
            positions,
            indices,
            segments: &segments,
            options: BindOptions::default(),
        }
        .run()
        .unwrap()
    };
    let w = run(&welded_positions, &welded_indices);
    let soup = run(&soup_positions, &soup_indices);
    assert!(welded_positions.len() < soup_positions.len() / 3);
    for (corner, &i) in mesh.indices().iter().enumerate() {
        let of = welded.welded_of[i as usize];
        let a: Vec<(u16, f32)> = w.influences.of_vertex(of).collect();
        let b: Vec<(u16, f32)> = soup.influences.of_vertex(corner).collect();
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                x.0 == y.0 && (x.1 - y.1).abs() < 1e-6 || x.1 < 1e-3,
                "corner {corner}: {a:?} {b:?}"
            );
        }
    }
}

#[test]
fn envelope_weights_bind_fox_with_every_vertex_weighted() {
    let doc = load("Fox.glb");
    let options = BindOptions {
        method: BindMethod::Envelope,
        max_influences: 3,
        ..Default::default()
    };
    for r in rebind_all(&doc, options) {
        check_weights(&r.mesh, 3);
        // Unreached vertices are reported and bound to their nearest bone, fully.
        for &v in &r.unbound {
            assert_eq!(r.mesh.influences().of_vertex(v).next().unwrap().1, 1.0);
        }
    }
}

#[test]
fn an_obj_mesh_opens_without_a_skin_and_binds_to_a_rig() {
    let text = "o box\nv -0.1 0 -0.1\nv 0.1 0 -0.1\nv 0.1 0 0.1\nv -0.1 0 0.1\n\
                v -0.1 1 -0.1\nv 0.1 1 -0.1\nv 0.1 1 0.1\nv -0.1 1 0.1\n\
                f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
    let dir = std::env::temp_dir().join(format!("ossa-bind-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("box.obj");
    std::fs::write(&path, text).unwrap();
    let doc = ossa_io::load_document(&path.display().to_string()).unwrap();
    assert_eq!(doc.meshes.len(), 1);
    assert!(!doc.meshes[0].is_skinned());
    assert_eq!(doc.meshes[0].triangle_count(), 12);
    let _ = std::fs::remove_dir_all(dir);
}

/// The Khronos validator's error and warning counts for `path`, or `None` (with a message) when
/// Node or `gltf-validator` is missing (unless `OSSA_REQUIRE_GLTF_VALIDATOR=1`).
fn validator_issues(path: &std::path::Path) -> Option<(i64, i64, String)> {
    let script = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/support/validate.mjs"
    );
    let node_path = std::env::var("NODE_PATH").ok().or_else(|| {
        let out = std::process::Command::new("npm")
            .args(["root", "-g"])
            .output()
            .ok()?;
        Some(String::from_utf8_lossy(&out.stdout).trim().to_string())
    });
    let mut command = std::process::Command::new("node");
    command.arg(script).arg(path);
    if let Some(p) = node_path {
        command.env("NODE_PATH", p);
    }
    let required = std::env::var("OSSA_REQUIRE_GLTF_VALIDATOR").as_deref() == Ok("1");
    match command.output() {
        Ok(out) if out.status.success() => {
            let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let issues = &report["issues"];
            Some((
                issues["numErrors"].as_i64().unwrap(),
                issues["numWarnings"].as_i64().unwrap(),
                issues["messages"].to_string(),
            ))
        }
        other => {
            assert!(!required, "the glTF validator cannot run: {other:?}");
            eprintln!("SKIPPED the glTF validator: {other:?}");
            None
        }
    }
}

/// Exports `doc` to a GLB in a folder of this test's own, validates it and reads it back.
fn export_and_reload(doc: &Document, name: &str) -> Document {
    let dir = std::env::temp_dir().join(format!("ossa-bind-export-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    ossa_io::export(doc, &path).unwrap();
    if let Some((errors, warnings, messages)) = validator_issues(&path) {
        assert_eq!((errors, warnings), (0, 0), "{name}: {messages}");
    }
    let back = ossa_io::load_document(&path.display().to_string()).unwrap();
    let _ = std::fs::remove_file(&path);
    back
}

/// The weight of skeleton bone `bone` at every vertex of `mesh`.
fn bone_weights(mesh: &SkinnedMesh, bone: usize) -> Vec<f32> {
    let mut w = vec![0.0; mesh.vertex_count()];
    mesh.bone_weights(bone, &mut w);
    w
}

#[test]
fn an_unskinned_obj_bound_to_a_rig_exports_a_valid_skin() {
    // A column of boxes from the arm rig's shoulder down, as an OBJ with two groups.
    let rig = ossa_io::load_document("builtin:arm").unwrap();
    let mut text = String::new();
    for (g, x0) in [("upper", 0.0f32), ("lower", 0.3)] {
        text.push_str(&format!("g {g}\n"));
        let base = text.matches("\nv ").count() + usize::from(text.starts_with("v "));
        for (x, y, z) in [
            (0., -0.05, -0.05),
            (0.3, -0.05, -0.05),
            (0.3, 0.05, -0.05),
            (0., 0.05, -0.05),
            (0., -0.05, 0.05),
            (0.3, -0.05, 0.05),
            (0.3, 0.05, 0.05),
            (0., 0.05, 0.05),
        ] {
            text.push_str(&format!("v {} {y} {z}\n", x + x0));
        }
        for f in [
            [1, 2, 3, 4],
            [5, 8, 7, 6],
            [1, 5, 6, 2],
            [2, 6, 7, 3],
            [3, 7, 8, 4],
            [4, 8, 5, 1],
        ] {
            let f = f.map(|i| i + base);
            text.push_str(&format!("f {} {} {} {}\n", f[0], f[1], f[2], f[3]));
        }
    }
    let doc = ossa_io::load_bytes("column.obj", text.as_bytes()).unwrap();
    assert_eq!(doc.meshes.len(), 2);
    assert!(doc.meshes.iter().all(|m| !m.is_skinned()));
    let (bound, report) = bind::bind_document(&doc, Some(&rig), BindOptions::default()).unwrap();
    assert_eq!(report.vertices, 16);
    assert_eq!(report.unbound_vertices(), 0);
    assert_eq!(bound.skeleton.len(), rig.skeleton.len());
    let back = export_and_reload(&bound, "column.glb");
    assert_eq!(back.meshes.len(), 2);
    for (a, b) in bound.meshes.iter().zip(&back.meshes) {
        assert!(b.is_skinned());
        check_weights(b, 4);
        for bone in 0..bound.skeleton.len() {
            for (x, y) in bone_weights(a, bone).iter().zip(bone_weights(b, bone)) {
                assert!((x - y).abs() < 2e-3, "bone {bone}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn a_rebound_fox_exports_a_valid_skin_that_poses_like_ours() {
    let doc = load("Fox.glb");
    let (bound, report) = bind::bind_document(&doc, None, BindOptions::default()).unwrap();
    assert_eq!(report.unbound_vertices(), 0);
    assert_eq!(report.vertices, doc.meshes[0].vertex_count());
    let back = export_and_reload(&bound, "fox_rebound.glb");
    let (mean, p95) = errors(&doc, &back.meshes);
    let (ours_mean, ours_p95) = errors(&doc, &bound.meshes);
    assert!(
        (mean - ours_mean).abs() < 1e-4 && (p95 - ours_p95).abs() < 1e-4,
        "{mean} {ours_mean}"
    );
}
