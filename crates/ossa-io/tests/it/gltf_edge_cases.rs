//! glTF edge cases on files the tests build themselves: missing inverse bind matrices, a
//! transformed skinned-mesh node, more than four influences, normalized integer weights, sparse
//! accessors, non-indexed and strip/fan primitives, quantized positions, unsupported extensions
//! and modes (warnings), and broken files (truncated buffers, indices out of range, NaN in a
//! matrix: refused with a message that names the place, never a panic).
#![allow(clippy::unwrap_used, clippy::too_many_lines)] // test code: unwrap is an assertion, a long test reads as one story

use ossa_test_support::gltf as gltf_common;

use glam::{Affine3A, Quat, Vec3};
use gltf_common::*;
use ossa_model::document::Document;
use ossa_model::fk;
use ossa_model::skinning::{Skinner, SkinningMethod};
use serde_json::json;

fn import(bytes: &[u8]) -> Result<Document, String> {
    ossa_io::gltf::import(bytes, None, "test.gltf", "test").map_err(|e| e.to_string())
}

fn skin(doc: &Document, mesh: usize, method: SkinningMethod) -> Vec<Vec3> {
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    let mut s = Skinner::new();
    s.update(&doc.meshes[mesh], &world, method).expect("skins");
    s.positions
}

const TRIANGLE: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

/// A mesh node (node 0, skin 0) and joints `j0` (node 1, a root at `j0`) and `j1` (node 2,
/// child of j0 at (0, 1, 0)); one triangle fully weighted to j0 unless `attributes` say otherwise.
fn skinned_file(b: &mut Builder, j0: [f32; 3], mesh_node: serde_json::Value) {
    let position = b.floats(&TRIANGLE, "VEC3");
    let joints = b.u8s(&[0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0], "VEC4", false);
    let weights = b.floats(
        &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
        "VEC4",
    );
    b.mesh(json!({"name": "tri", "primitives": [{"attributes": {"POSITION": position, "JOINTS_0": joints, "WEIGHTS_0": weights}}]}));
    let mut node = mesh_node;
    node["mesh"] = json!(0);
    node["skin"] = json!(0);
    let n = b.node(node);
    b.root(n);
    let j = b.node(json!({"name": "j0", "translation": j0, "children": [2]}));
    b.root(j);
    b.node(json!({"name": "j1", "translation": [0.0, 1.0, 0.0]}));
    b.skin(json!({"joints": [1, 2]}));
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn absent_inverse_bind_matrices_are_identity() {
    let mut b = Builder::new();
    skinned_file(&mut b, [2.0, 0.0, 0.0], json!({}));
    let doc = import(&b.gltf()).expect("imports");
    // World(j0) · I · v: shifted by j0's translation.
    let p = skin(&doc, 0, SkinningMethod::Lbs);
    // Vertices 0 and 1 follow j0, vertex 2 follows j1 at (2, 1, 0).
    assert!(
        close(p[0], Vec3::new(2.0, 0.0, 0.0)) && close(p[1], Vec3::new(3.0, 0.0, 0.0)),
        "{p:?}"
    );
    assert!(close(p[2], Vec3::new(2.0, 2.0, 0.0)), "{p:?}");
    assert!(
        doc.meshes[0]
            .skin()
            .bone_from_mesh
            .iter()
            .all(|m| *m == Affine3A::IDENTITY)
    );
}

#[test]
fn skinned_mesh_node_transform_is_ignored_but_rigid_meshes_follow_their_node() {
    let mut plain = Builder::new();
    skinned_file(&mut plain, [0.5, 0.0, 0.0], json!({}));
    let mut moved = Builder::new();
    skinned_file(
        &mut moved,
        [0.5, 0.0, 0.0],
        json!({"translation": [5.0, 6.0, 7.0], "rotation": [0.0, 0.6, 0.0, 0.8], "scale": [3.0, 3.0, 3.0]}),
    );
    let a = import(&plain.gltf()).expect("imports");
    let b = import(&moved.gltf()).expect("imports");
    for method in [SkinningMethod::Lbs, SkinningMethod::Dqs] {
        assert_eq!(skin(&a, 0, method), skin(&b, 0, method));
    }
    // Without a skin, the same mesh on a transformed node is placed by the node.
    let mut rigid = Builder::new();
    let position = rigid.floats(&TRIANGLE, "VEC3");
    rigid.mesh(json!({"primitives": [{"attributes": {"POSITION": position}}]}));
    let parent = rigid.node(json!({"translation": [1.0, 2.0, 3.0], "children": [1]}));
    rigid.root(parent);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    rigid.node(json!({"mesh": 0, "rotation": [0.0, 0.0, h, h]}));
    let doc = import(&rigid.gltf()).expect("imports");
    assert!(!doc.meshes[0].is_skinned());
    let p = skin(&doc, 0, SkinningMethod::Lbs);
    // (1, 0, 0) turned 90° about Z is (0, 1, 0), then moved by (1, 2, 3).
    assert!(close(p[1], Vec3::new(1.0, 3.0, 3.0)), "{p:?}");
    assert_eq!(doc.meshes[0].name, "mesh0");
}

#[test]
fn more_than_four_influences() {
    let mut b = Builder::new();
    let position = b.floats(&[0.0, 0.0, 0.0], "VEC3");
    let j0 = b.u16s(&[0, 1, 2, 3], "VEC4", false);
    let w0 = b.floats(&[0.3, 0.2, 0.15, 0.1], "VEC4");
    let j1 = b.u16s(&[4, 5, 0, 0], "VEC4", false);
    let w1 = b.floats(&[0.15, 0.1, 0.0, 0.0], "VEC4");
    b.mesh(json!({"primitives": [{"attributes": {"POSITION": position, "JOINTS_0": j0, "WEIGHTS_0": w0, "JOINTS_1": j1, "WEIGHTS_1": w1}, "mode": 0}]}));
    let root = b.node(json!({"children": [1, 2, 3, 4, 5, 6]}));
    b.root(root);
    for i in 0..6 {
        b.node(json!({"name": format!("j{i}"), "translation": [i as f32, 0.0, 0.0]}));
    }
    let m = b.node(json!({"mesh": 0, "skin": 0}));
    b.root(m);
    b.skin(json!({"joints": [1, 2, 3, 4, 5, 6]}));
    // Points are not supported: the primitive is skipped with a warning...
    let doc = import(&b.gltf()).expect("imports");
    assert!(doc.meshes.is_empty());
    assert!(
        doc.warnings.iter().any(|w| w.contains("Points")),
        "{:?}",
        doc.warnings
    );
    // ...as triangles (one degenerate triangle of the single vertex) it loads.
    b.json["meshes"][0]["primitives"][0]["mode"] = json!(4);
    b.json["meshes"][0]["primitives"][0]["indices"] = json!(b.u8s(&[0, 0, 0], "SCALAR", false));
    let doc = import(&b.gltf()).expect("imports");
    let mesh = &doc.meshes[0];
    assert_eq!(mesh.influences().per_vertex(), 6);
    let p = skin(&doc, 0, SkinningMethod::Lbs);
    let expected = 0.3 * 0.0 + 0.2 * 1.0 + 0.15 * 2.0 + 0.1 * 3.0 + 0.15 * 4.0 + 0.1 * 5.0;
    assert!((p[0].x - expected).abs() < 1e-6, "{}", p[0]);
    // Pure translations blend the same way in DQS.
    assert!((skin(&doc, 0, SkinningMethod::Dqs)[0].x - expected).abs() < 1e-5);
}

#[test]
fn normalized_integer_weights_are_decoded_and_renormalized() {
    for (weights_u8, expected_x) in [
        (vec![255u8, 0, 0, 0], 0.0f32),
        (vec![128, 127, 0, 0], 127.0 / 255.0),
        // Sums to 150/255: renormalized to 2/3, 1/3.
        (vec![100, 50, 0, 0], 1.0 / 3.0),
    ] {
        let mut b = Builder::new();
        skinned_file(&mut b, [0.0, 0.0, 0.0], json!({}));
        // j1 moved to x = 1 so that the weight of joint 1 shows in x.
        b.json["nodes"][2]["translation"] = json!([1.0, 0.0, 0.0]);
        let w: Vec<u8> = weights_u8.iter().copied().cycle().take(12).collect();
        let u8_weights = b.u8s(&w, "VEC4", true);
        let w16: Vec<u16> = w.iter().map(|&v| u16::from(v) * 257).collect();
        let u16_weights = b.u16s(&w16, "VEC4", true);
        for accessor in [u8_weights, u16_weights] {
            b.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = json!(accessor);
            let doc = import(&b.gltf()).expect("imports");
            let p = skin(&doc, 0, SkinningMethod::Lbs);
            assert!(
                (p[0].x - expected_x).abs() < 1e-6,
                "{weights_u8:?}: {}",
                p[0]
            );
        }
        // Integer weights that are not normalized break the spec.
        let raw = b.u8s(&w, "VEC4", false);
        b.json["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = json!(raw);
        let err = import(&b.gltf()).expect_err("refused");
        assert!(
            err.contains(&format!("accessor {raw}")) && err.contains("normalized"),
            "{err}"
        );
    }
}

#[test]
fn broken_files_are_refused_with_the_place_named() {
    let base = || {
        let mut b = Builder::new();
        skinned_file(&mut b, [0.0, 0.0, 0.0], json!({}));
        b
    };
    // Truncated buffer: the declared length is longer than the data.
    let b = base();
    let mut json = json_of(&b.gltf());
    json["buffers"][0]["byteLength"] = json!(b.bin.len() + 16);
    let err = import(json.to_string().as_bytes()).expect_err("refused");
    assert!(
        err.starts_with("test.gltf: buffer 0") && err.contains("truncated"),
        "{err}"
    );
    // Truncated GLB: the BIN chunk ends early.
    let glb = b.glb();
    assert!(
        import(&glb[..glb.len() - 8])
            .expect_err("refused")
            .contains("truncated")
    );
    // An accessor reading past its buffer view.
    let mut b = base();
    b.json["accessors"][0]["count"] = json!(4);
    let err = import(&b.gltf()).expect_err("refused");
    assert!(
        err.contains("accessor 0: count 4") && err.contains("bufferView 0"),
        "{err}"
    );
    // A vertex index out of range.
    let mut b = base();
    b.json["meshes"][0]["primitives"][0]["indices"] = json!(b.u16s(&[0, 1, 9], "SCALAR", false));
    let err = import(&b.gltf()).expect_err("refused");
    assert!(err.contains("accessor 3: index 2 is 9"), "{err}");
    // References out of range (the gltf crate's own validate() would panic on the first).
    for (pointer, value, expected) in [
        (
            "/meshes/0/primitives/0/attributes/POSITION",
            json!(99),
            "accessor 99 does not exist",
        ),
        (
            "/nodes/1/children",
            json!([7]),
            "node 1: child 7 does not exist",
        ),
        (
            "/skins/0/joints",
            json!([1, 42]),
            "skin 0: joint node 42 does not exist",
        ),
        ("/nodes/0/mesh", json!(5), "node 0: mesh 5 does not exist"),
        (
            "/meshes/0/primitives/0/attributes/JOINTS_0",
            json!(2),
            "JOINTS_0 must have componentType UNSIGNED_BYTE or UNSIGNED_SHORT",
        ),
    ] {
        let mut b = base();
        *b.json.pointer_mut(pointer).expect("pointer") = value;
        let err = import(&b.gltf()).expect_err("refused");
        assert!(err.contains(expected), "{pointer}: {err}");
    }
    // A joint index beyond the skin.
    let mut b = base();
    b.json["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] =
        json!(b.u8s(&[5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], "VEC4", false));
    let err = import(&b.gltf()).expect_err("refused");
    assert!(
        err.contains("vertex 0 is 5, but skin 0 has 2 joints"),
        "{err}"
    );
    // NaN in an inverse bind matrix.
    let mut b = base();
    let mut ibm = [
        1.0f32, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    ]
    .repeat(2);
    ibm[17] = f32::NAN;
    let a = b.floats(&ibm, "MAT4");
    b.json["skins"][0]["inverseBindMatrices"] = json!(a);
    let err = import(&b.gltf()).expect_err("refused");
    assert!(
        err.contains(&format!(
            "skin 0: inverse bind matrix 1 (accessor {a}) is not finite"
        )),
        "{err}"
    );
    // JSON cannot hold NaN; a node matrix that overflows f32 is refused where it stands.
    let mut b = base();
    b.json["nodes"][2] = json!({"matrix": [1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]});
    let err = import(&b.gltf()).expect_err("refused");
    assert!(
        err.contains("JSON line 1, column") && err.contains("out of range"),
        "{err}"
    );
    // A node with two parents, a cycle.
    let mut b = base();
    b.json["nodes"][0]["children"] = json!([2]);
    assert!(
        import(&b.gltf())
            .expect_err("refused")
            .contains("node 2: has two parents")
    );
    let mut b = base();
    b.json["nodes"][2]["children"] = json!([1]);
    assert!(
        import(&b.gltf())
            .expect_err("refused")
            .contains("node 1 is listed as a root but is a child of node 2")
    );
    // Not JSON at all.
    assert!(
        import(b"{\"asset\": ")
            .expect_err("refused")
            .contains("JSON line 1")
    );
}

#[test]
fn sparse_accessors_and_accessors_without_buffer_view() {
    let mut b = Builder::new();
    // Positions: no buffer view (zeros) with two sparse substitutions.
    let indices = b.view(
        &[1u16, 2]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    let values = b.view(
        &[1.0f32, 0.0, 0.0, 0.0, 2.0, 0.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    b.json["accessors"] = json!([{"componentType": FLOAT, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 2, 0],
        "sparse": {"count": 2, "indices": {"bufferView": indices, "componentType": UNSIGNED_SHORT}, "values": {"bufferView": values}}}]);
    // A second primitive: a buffer view overridden at vertex 0.
    let base_positions = b.floats(&TRIANGLE, "VEC3");
    let over_index = b.view(&[0u8, 0, 0, 0]);
    let over_value = b.view(
        &[5.0f32, 5.0, 5.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    b.json["accessors"][base_positions]["sparse"] = json!({"count": 1, "indices": {"bufferView": over_index, "componentType": UNSIGNED_BYTE}, "values": {"bufferView": over_value}});
    b.mesh(json!({"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": base_positions}}]}));
    let n = b.node(json!({"mesh": 0}));
    b.root(n);
    let doc = import(&b.gltf()).expect("imports");
    assert_eq!(
        doc.meshes[0].positions(),
        &[Vec3::ZERO, Vec3::X, Vec3::new(0.0, 2.0, 0.0)]
    );
    assert_eq!(doc.meshes[1].positions()[0], Vec3::splat(5.0));
    assert_eq!(doc.meshes[1].positions()[1], Vec3::X);
    // A sparse index beyond the accessor is refused.
    let bad = b.view(
        &[7u16, 0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    b.json["accessors"][0]["sparse"]["indices"]["bufferView"] = json!(bad);
    assert!(
        import(&b.gltf())
            .expect_err("refused")
            .contains("accessor 0: sparse: index 0 is 7")
    );
}

#[test]
fn non_indexed_strip_and_fan_primitives() {
    let mut b = Builder::new();
    let quad = b.floats(
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0],
        "VEC3",
    );
    b.mesh(json!({"primitives": [{"attributes": {"POSITION": quad}}, {"attributes": {"POSITION": quad}, "mode": 5}, {"attributes": {"POSITION": quad}, "mode": 6}, {"attributes": {"POSITION": quad}, "mode": 1}]}));
    let n = b.node(json!({"mesh": 0}));
    b.root(n);
    let doc = import(&b.gltf()).expect("imports");
    assert_eq!(doc.meshes.len(), 3, "the LINES primitive is skipped");
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("primitive 3") && w.contains("Lines")),
        "{:?}",
        doc.warnings
    );
    // Non-indexed TRIANGLES with 4 vertices: one triangle, the extra vertex dropped with a warning.
    assert_eq!(doc.meshes[0].indices(), &[0, 1, 2]);
    assert_eq!(doc.meshes[1].indices(), &[0, 1, 2, 2, 1, 3]);
    assert_eq!(doc.meshes[2].indices(), &[1, 2, 0, 2, 3, 0]);
    // All strip triangles face the same way (+Z).
    let m = &doc.meshes[1];
    for v in 0..4 {
        assert!(close(m.normals()[v], Vec3::Z), "{:?}", m.normals());
    }
}

#[test]
fn unsupported_extensions_and_morph_targets_are_warnings() {
    let mut b = Builder::new();
    let p = b.floats(&TRIANGLE, "VEC3");
    b.json["extensionsUsed"] = json!([
        "KHR_draco_mesh_compression",
        "KHR_materials_unlit",
        "EXT_fancy_thing"
    ]);
    b.json["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
    b.mesh(json!({"name": "m", "primitives": [
        {"attributes": {"POSITION": p}, "extensions": {"KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}},
        {"attributes": {"POSITION": p}, "targets": [{"POSITION": p}]},
    ]}));
    let n = b.node(json!({"mesh": 0}));
    b.root(n);
    let doc = import(&b.gltf()).expect("the rest still loads");
    assert_eq!(doc.meshes.len(), 1);
    assert_eq!(doc.meshes[0].primitive, 1);
    let all = doc.warnings.join("\n");
    assert!(
        all.contains("extension KHR_draco_mesh_compression is not supported"),
        "{all}"
    );
    assert!(all.contains("extension EXT_fancy_thing"), "{all}");
    assert!(!all.contains("KHR_materials_unlit"), "{all}");
    assert!(
        all.contains("primitive 0: KHR_draco_mesh_compression is not supported; primitive skipped"),
        "{all}"
    );
    assert!(
        all.contains("primitive 1: morph targets are not supported"),
        "{all}"
    );
}

#[test]
fn quantized_positions_and_normals_load() {
    // KHR_mesh_quantization: unsigned-short positions, normalized-byte normals.
    let mut b = Builder::new();
    b.json["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
    b.json["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    let p = b.u16s(&[0, 0, 0, 4, 0, 0, 0, 2, 0, 0], "VEC3", false);
    b.json["accessors"][p]["count"] = json!(3);
    let normals = b.accessor(
        &[0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0],
        BYTE,
        3,
        "VEC3",
        true,
    );
    b.json["bufferViews"][1]["byteStride"] = json!(4);
    b.mesh(json!({"primitives": [{"attributes": {"POSITION": p, "NORMAL": normals}}]}));
    let n = b.node(json!({"mesh": 0}));
    b.root(n);
    let doc = import(&b.gltf()).expect("imports");
    assert!(doc.warnings.is_empty(), "{:?}", doc.warnings);
    assert_eq!(
        doc.meshes[0].positions(),
        &[
            Vec3::ZERO,
            Vec3::new(4.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0)
        ]
    );
    assert!(!doc.meshes[0].computed_normals());
    assert_eq!(doc.meshes[0].normals()[1], Vec3::Z);
}

#[test]
fn node_names_joints_and_matrices() {
    let mut b = Builder::new();
    let r = b.node(json!({"name": "a", "children": [1, 2, 3]}));
    b.root(r);
    let (rotation, t, s) = (
        Quat::from_rotation_y(0.7),
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(2.0, 2.0, 2.0),
    );
    let m = glam::Mat4::from_scale_rotation_translation(s, rotation, t);
    b.node(json!({"name": "a", "matrix": m.to_cols_array()}));
    b.node(json!({"translation": [0.0, 1.0, 0.0]}));
    b.node(json!({"name": "", "rotation": [0.0, 0.0, 0.0, 1.0]}));
    let doc = import(&b.glb()).expect("imports");
    let names: Vec<&str> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(names, ["a", "a_1", "node2", "node3"]);
    let kinds: Vec<&str> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.joint.kind_name())
        .collect();
    assert_eq!(kinds, ["free", "ball", "fixed", "fixed"]);
    let world = fk::world_transforms(&doc.skeleton, &doc.pose);
    assert!(glam::Mat4::from(world[1]).abs_diff_eq(m, 1e-5));
    // The same document as .gltf text and as .glb imports identically.
    assert_eq!(import(&b.gltf()).expect("imports"), doc);
}

#[test]
fn step_cubic_and_scale_channels() {
    let mut b = Builder::new();
    skinned_file(&mut b, [0.0, 0.0, 0.0], json!({}));
    let times = b.floats(&[0.0, 1.0], "SCALAR");
    let steps = b.floats(&[0.0, 0.0, 0.0, 4.0, 0.0, 0.0], "VEC3");
    let h = std::f32::consts::FRAC_1_SQRT_2;
    // CUBICSPLINE rotation with zero tangents: identity → 90° about Z, smoothstep in between.
    let cubic = b.floats(
        &[
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
            0.0, h, h, 0.0, 0.0, 0.0, 0.0,
        ],
        "VEC4",
    );
    let scales = b.floats(&[1.0, 1.0, 1.0, 2.0, 2.0, 2.0], "VEC3");
    b.animation(json!({"name": "move", "samplers": [
        {"input": times, "output": steps, "interpolation": "STEP"},
        {"input": times, "output": cubic, "interpolation": "CUBICSPLINE"},
        {"input": times, "output": scales}],
        "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                     {"sampler": 1, "target": {"node": 2, "path": "rotation"}},
                     {"sampler": 2, "target": {"node": 2, "path": "scale"}},
                     {"sampler": 0, "target": {"node": 2, "path": "weights"}}]}));
    let doc = import(&b.gltf()).expect("imports");
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.starts_with("animation 0 ('move'): animated scale of node 2")),
        "{:?}",
        doc.warnings
    );
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("channel 3") && w.contains("morph target weights")),
        "{:?}",
        doc.warnings
    );
    assert_eq!(
        doc.skeleton.bones()[1].joint.kind_name(),
        "free",
        "animated translation → free joint"
    );
    let animation = &doc.animations[0];
    let world = |t: f64| fk::world_transforms(&doc.skeleton, &animation.sample(&doc.skeleton, t));
    assert_eq!(world(0.99)[1].translation.x, 0.0);
    assert_eq!(world(1.0)[1].translation.x, 4.0);
    // At u = ½ the Hermite blend of the two keys is their midpoint, renormalized: 45°.
    let w = world(0.5)[2];
    let angle = w.matrix3.x_axis.y.atan2(w.matrix3.x_axis.x).to_degrees();
    assert!((angle - 45.0).abs() < 1e-3, "{angle}");
    // At u = ¼ the weights are 27/32 and 5/32 (smoothstep), not ¼.
    let w = world(0.25)[2];
    let angle = f64::from(w.matrix3.x_axis.y.atan2(w.matrix3.x_axis.x));
    let (a, c) = (27.0 / 32.0, 5.0 / 32.0 * f64::from(h));
    let expected = 2.0 * c.atan2(a + c);
    assert!(
        (angle - expected).abs() < 1e-5,
        "{} vs {}",
        angle.to_degrees(),
        expected.to_degrees()
    );
}

#[test]
fn several_skins_and_meshes_in_one_file() {
    let mut b = Builder::new();
    skinned_file(&mut b, [0.0, 0.0, 0.0], json!({}));
    // A second skinned mesh (mesh 1) on skin 1, which has j1 as its only joint with an inverse
    // bind matrix T(0, -1, 0): at rest its vertices stay where they are.
    let position = b.floats(&TRIANGLE, "VEC3");
    let joints = b.u8s(&[0; 12], "VEC4", false);
    let weights = b.floats(&[1.0, 0.0, 0.0, 0.0].repeat(3), "VEC4");
    b.mesh(json!({"name": "second", "primitives": [{"attributes": {"POSITION": position, "JOINTS_0": joints, "WEIGHTS_0": weights}}]}));
    let ibm = b.floats(
        &[
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0,
        ],
        "MAT4",
    );
    b.skin(json!({"joints": [2], "inverseBindMatrices": ibm}));
    let n = b.node(json!({"mesh": 1, "skin": 1}));
    b.root(n);
    let doc = import(&b.glb()).expect("imports");
    let names: Vec<&str> = doc.meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["tri", "second"]);
    assert_eq!(
        doc.meshes[1].skin().bones,
        vec![doc.skeleton.bone_index("j1").expect("j1")]
    );
    assert_eq!(
        skin(&doc, 1, SkinningMethod::Lbs),
        TRIANGLE.chunks(3).map(Vec3::from_slice).collect::<Vec<_>>()
    );
}

#[test]
fn only_the_default_scene_is_imported() {
    let mut b = Builder::new();
    let a = b.node(json!({"name": "in_scene_0"}));
    b.root(a);
    b.node(json!({"name": "in_scene_1", "children": [2]}));
    b.node(json!({"name": "child", "translation": [0.0, 3.0, 0.0]}));
    b.json["scenes"] = json!([{"nodes": [0]}, {"nodes": [1]}]);
    b.json["scene"] = json!(1);
    let doc = import(&b.gltf()).expect("imports");
    let names: Vec<&str> = doc
        .skeleton
        .bones()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(names, ["in_scene_1", "child"]);
    assert!(
        doc.warnings.iter().any(|w| w.contains("2 scenes")),
        "{:?}",
        doc.warnings
    );
    // Without "scene", the first scene is the default.
    b.json.as_object_mut().expect("object").remove("scene");
    let doc = import(&b.gltf()).expect("imports");
    assert_eq!(doc.skeleton.bones()[0].name, "in_scene_0");
    assert_eq!(doc.skeleton.len(), 1);
}

#[test]
fn random_bytes_named_glb_are_not_a_gltf_file_and_the_message_names_it() {
    let dir = std::env::temp_dir().join(format!("ossa-random-glb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("noise.glb");
    // Deterministic noise (no glTF magic, no JSON).
    let bytes: Vec<u8> = (0u32..512)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(&path, &bytes).unwrap();
    let err = ossa_io::load_document(&path.display().to_string())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("noise.glb"), "names the file: {err}");
    assert!(err.contains("not a glTF or GLB file"), "{err}");
    assert!(!err.contains("JSON line"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_animation_of_absurd_length_becomes_keys_on_a_coarser_frame_grid() {
    use ossa_model::animation::{MAX_FRAMES, clip_from_imported};
    let mut b = Builder::new();
    skinned_file(&mut b, [0.0, 0.0, 0.0], json!({}));
    let far = 3.0e38_f32;
    let times = b.floats(&[0.0, far], "SCALAR");
    let h = std::f32::consts::FRAC_1_SQRT_2;
    let turns = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, h, h], "VEC4");
    b.animation(
        json!({"name": "forever", "samplers": [{"input": times, "output": turns}],
        "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}),
    );
    let doc = import(&b.gltf()).expect("imports");
    // At the guessed 30 fps the keys would span 9·10^39 frames, which nothing could bake.
    let clip = clip_from_imported(&doc.skeleton, &doc.animations[0]);
    let frames = clip.frame_count().expect("within the frame limit");
    assert!(frames <= MAX_FRAMES, "{frames}");
    let key_times = clip.key_times(None);
    assert_eq!(key_times, [0.0, f64::from(far)]);
    assert_eq!(clip.duration, f64::from(far));
}
