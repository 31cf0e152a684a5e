//! Shared by the glTF tests: a tiny glTF writer (JSON + one embedded base64 buffer, or GLB) for
//! edge-case files, and an independent reference for node global transforms computed from the
//! JSON alone (f64, not through the importer).

pub mod node;
pub mod validator;

use serde_json::{Value, json};

/// Path of a shared glTF test file (`../shared/data/gltf/NAME`).
#[must_use]
pub fn data(name: &str) -> String {
    crate::shared_data(&format!("gltf/{name}"))
}

/// A glTF under construction: JSON plus the bytes of buffer 0.
pub struct Builder {
    /// The document; edit nodes, meshes, skins, animations directly.
    pub json: Value,
    /// Buffer 0.
    pub bin: Vec<u8>,
}

/// glTF component type code: signed byte.
pub const BYTE: u32 = 5120;
/// glTF component type code: unsigned byte.
pub const UNSIGNED_BYTE: u32 = 5121;
/// glTF component type code: signed short.
pub const SHORT: u32 = 5122;
/// glTF component type code: unsigned short.
pub const UNSIGNED_SHORT: u32 = 5123;
/// glTF component type code: unsigned int.
pub const UNSIGNED_INT: u32 = 5125;
/// glTF component type code: float.
pub const FLOAT: u32 = 5126;

impl Default for Builder {
    fn default() -> Builder {
        Builder::new()
    }
}

impl Builder {
    /// An empty glTF 2.0 document with one scene.
    pub fn new() -> Builder {
        Builder {
            json: json!({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [],
                          "skins": [], "animations": [], "accessors": [], "bufferViews": [], "buffers": []}),
            bin: Vec::new(),
        }
    }

    fn push(&mut self, key: &str, value: Value) -> usize {
        let list = self.json[key].as_array_mut().expect("array");
        list.push(value);
        list.len() - 1
    }

    /// Appends `bytes` (4-byte aligned) as a new buffer view; returns its index.
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.push(
            "bufferViews",
            json!({"buffer": 0, "byteOffset": offset, "byteLength": bytes.len()}),
        )
    }

    /// Adds an accessor over a new view of `bytes`.
    pub fn accessor(
        &mut self,
        bytes: &[u8],
        component_type: u32,
        count: usize,
        ty: &str,
        normalized: bool,
    ) -> usize {
        let view = self.view(bytes);
        let mut a = json!({"bufferView": view, "componentType": component_type, "count": count, "type": ty});
        if normalized {
            a["normalized"] = json!(true);
        }
        self.push("accessors", a)
    }

    /// A float accessor of `ty` (`VEC3` positions also get min/max).
    pub fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let n = components(ty);
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        let index = self.accessor(&bytes, FLOAT, data.len() / n, ty, false);
        if ty == "VEC3" && !data.is_empty() {
            let min: Vec<f32> = (0..3)
                .map(|c| {
                    data.iter()
                        .skip(c)
                        .step_by(3)
                        .copied()
                        .fold(f32::INFINITY, f32::min)
                })
                .collect();
            let max: Vec<f32> = (0..3)
                .map(|c| {
                    data.iter()
                        .skip(c)
                        .step_by(3)
                        .copied()
                        .fold(f32::NEG_INFINITY, f32::max)
                })
                .collect();
            self.json["accessors"][index]["min"] = json!(min);
            self.json["accessors"][index]["max"] = json!(max);
        }
        index
    }

    /// An unsigned-short accessor.
    pub fn u16s(&mut self, data: &[u16], ty: &str, normalized: bool) -> usize {
        let bytes: Vec<u8> = data.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.accessor(
            &bytes,
            UNSIGNED_SHORT,
            data.len() / components(ty),
            ty,
            normalized,
        )
    }

    /// An unsigned-byte accessor.
    pub fn u8s(&mut self, data: &[u8], ty: &str, normalized: bool) -> usize {
        self.accessor(
            data,
            UNSIGNED_BYTE,
            data.len() / components(ty),
            ty,
            normalized,
        )
    }

    /// Adds a node; returns its index. Root nodes must be added to the scene with [`Builder::root`].
    pub fn node(&mut self, node: Value) -> usize {
        self.push("nodes", node)
    }

    /// Lists `node` as a root of scene 0.
    pub fn root(&mut self, node: usize) {
        self.json["scenes"][0]["nodes"]
            .as_array_mut()
            .expect("array")
            .push(json!(node));
    }

    /// Adds a mesh; returns its index.
    pub fn mesh(&mut self, mesh: Value) -> usize {
        self.push("meshes", mesh)
    }

    /// Adds a skin; returns its index.
    pub fn skin(&mut self, skin: Value) -> usize {
        self.push("skins", skin)
    }

    /// Adds an animation; returns its index.
    pub fn animation(&mut self, animation: Value) -> usize {
        self.push("animations", animation)
    }

    /// The document as `.gltf` text with the buffer embedded as a base64 data URI.
    pub fn gltf(&self) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([{"byteLength": self.bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&self.bin))}]);
        json.to_string().into_bytes()
    }

    /// The document as a `.glb` binary.
    pub fn glb(&self) -> Vec<u8> {
        let mut json = self.json.clone();
        json["buffers"] = json!([{"byteLength": self.bin.len()}]);
        let mut text = json.to_string().into_bytes();
        while !text.len().is_multiple_of(4) {
            text.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let mut out = b"glTF".to_vec();
        out.extend(2u32.to_le_bytes());
        out.extend(((12 + 8 + text.len() + 8 + bin.len()) as u32).to_le_bytes());
        out.extend((text.len() as u32).to_le_bytes());
        out.extend(0x4E4F_534Au32.to_le_bytes());
        out.extend(text);
        out.extend((bin.len() as u32).to_le_bytes());
        out.extend(0x004E_4942u32.to_le_bytes());
        out.extend(bin);
        out
    }
}

/// Components of a glTF accessor type.
pub fn components(ty: &str) -> usize {
    match ty {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" | "MAT2" => 4,
        "MAT3" => 9,
        "MAT4" => 16,
        other => panic!("unknown type {other}"),
    }
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * i)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes standard base64 (padding optional; other bytes are skipped).
pub fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let sextets: Vec<u8> = text.bytes().filter_map(value).collect();
    let mut out = Vec::with_capacity(sextets.len() * 3 / 4);
    for chunk in sextets.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &s)| n | (u32::from(s) << (18 - 6 * i)));
        for i in 0..chunk.len().saturating_sub(1) {
            out.push((n >> (16 - 8 * i)) as u8);
        }
    }
    out
}

/// The JSON of a `.gltf` or `.glb` file.
pub fn json_of(bytes: &[u8]) -> Value {
    if bytes.starts_with(b"glTF") {
        let length = u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]) as usize;
        serde_json::from_slice(&bytes[20..20 + length]).expect("GLB JSON")
    } else {
        serde_json::from_slice(bytes).expect("glTF JSON")
    }
}

/// A 4×4 column-major matrix in f64.
pub type Mat = [f64; 16];

fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut out = [0.0; 16];
    for c in 0..4 {
        for r in 0..4 {
            out[c * 4 + r] = (0..4).map(|k| a[k * 4 + r] * b[c * 4 + k]).sum();
        }
    }
    out
}

fn numbers(v: &Value, default: &[f64]) -> Vec<f64> {
    v.as_array().map_or_else(
        || default.to_vec(),
        |a| a.iter().map(|x| x.as_f64().expect("number")).collect(),
    )
}

/// A node's local matrix from its JSON (`matrix`, or T·R·S), in f64.
pub fn local_matrix(node: &Value) -> Mat {
    if node.get("matrix").is_some() {
        let m = numbers(&node["matrix"], &[]);
        return std::array::from_fn(|i| m[i]);
    }
    let t = numbers(&node["translation"], &[0.0, 0.0, 0.0]);
    let q = numbers(&node["rotation"], &[0.0, 0.0, 0.0, 1.0]);
    let s = numbers(&node["scale"], &[1.0, 1.0, 1.0]);
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (x, y, z, w) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    let r = [
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y + z * w),
        2.0 * (x * z - y * w),
        2.0 * (x * y - z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z + x * w),
        2.0 * (x * z + y * w),
        2.0 * (y * z - x * w),
        1.0 - 2.0 * (x * x + y * y),
    ];
    [
        r[0] * s[0],
        r[1] * s[0],
        r[2] * s[0],
        0.0,
        r[3] * s[1],
        r[4] * s[1],
        r[5] * s[1],
        0.0,
        r[6] * s[2],
        r[7] * s[2],
        r[8] * s[2],
        0.0,
        t[0],
        t[1],
        t[2],
        1.0,
    ]
}

/// Global matrix of every node reachable from the default scene, by node index (f64).
pub fn global_matrices(json: &Value) -> Vec<Option<Mat>> {
    let nodes = json["nodes"].as_array().expect("nodes");
    let scene = json["scene"].as_u64().unwrap_or(0) as usize;
    let mut out = vec![None; nodes.len()];
    let identity: Mat = std::array::from_fn(|i| if i % 5 == 0 { 1.0 } else { 0.0 });
    let mut stack: Vec<(usize, Mat)> = json["scenes"][scene]["nodes"]
        .as_array()
        .expect("scene")
        .iter()
        .map(|n| (n.as_u64().expect("index") as usize, identity))
        .collect();
    while let Some((i, parent)) = stack.pop() {
        let global = mul(&parent, &local_matrix(&nodes[i]));
        out[i] = Some(global);
        for c in nodes[i]["children"].as_array().into_iter().flatten() {
            stack.push((c.as_u64().expect("index") as usize, global));
        }
    }
    out
}

/// The bone name the contract gives node `i`.
pub fn node_name(json: &Value, i: usize) -> String {
    json["nodes"][i]["name"]
        .as_str()
        .filter(|s| !s.is_empty())
        .map_or_else(|| format!("node{i}"), str::to_string)
}

/// SimpleSkin with a second animation that scales both joints (keys at 0, 1, 2 s, LINEAR), its
/// buffer as a data URI of its own.
pub fn scaled_simple_skin() -> Value {
    let text = std::fs::read_to_string(data("SimpleSkin.gltf")).expect("SimpleSkin.gltf");
    let mut json: Value = serde_json::from_str(&text).expect("glTF JSON");
    let times = [0.0f32, 1.0, 2.0];
    let root_scale = [1.0f32, 1.0, 1.0, 1.2, 0.8, 1.1, 1.0, 1.0, 1.0];
    let tip_scale = [1.0f32, 1.0, 1.0, 2.0, 0.5, 1.5, 0.7, 1.3, 1.0];
    let mut bytes: Vec<u8> = Vec::new();
    for x in times.iter().chain(&root_scale).chain(&tip_scale) {
        bytes.extend(x.to_le_bytes());
    }
    let buffer = json["buffers"].as_array().expect("array").len();
    json["buffers"].as_array_mut().expect("array").push(json!({
        "byteLength": bytes.len(),
        "uri": format!("data:application/gltf-buffer;base64,{}", base64(&bytes))
    }));
    let view = json["bufferViews"].as_array().expect("array").len();
    json["bufferViews"]
        .as_array_mut()
        .expect("array")
        .push(json!({"buffer": buffer, "byteOffset": 0, "byteLength": bytes.len()}));
    let first = json["accessors"].as_array().expect("array").len();
    let accessors = json["accessors"].as_array_mut().expect("array");
    accessors.push(json!({"bufferView": view, "byteOffset": 0, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0.0], "max": [2.0]}));
    accessors.push(json!({"bufferView": view, "byteOffset": 12, "componentType": 5126, "count": 3, "type": "VEC3"}));
    accessors.push(json!({"bufferView": view, "byteOffset": 48, "componentType": 5126, "count": 3, "type": "VEC3"}));
    json["animations"].as_array_mut().expect("array").push(json!({
        "name": "Breathe",
        "samplers": [{"input": first, "output": first + 1}, {"input": first, "output": first + 2}],
        "channels": [{"sampler": 0, "target": {"node": 1, "path": "scale"}},
                     {"sampler": 1, "target": {"node": 2, "path": "scale"}}]
    }));
    json
}

/// [`scaled_simple_skin`] with a plain child node "nib" under the tip joint (not a skin joint,
/// not rotated: a fixed joint, no coordinates) whose scale Breathe drives like the tip's.
pub fn scaled_simple_skin_with_fixed_nib() -> Value {
    let mut json = scaled_simple_skin();
    let nodes = json["nodes"].as_array_mut().expect("array");
    let nib = nodes.len();
    nodes.push(json!({"name": "nib", "translation": [0.0, 0.5, 0.0]}));
    let tip = &mut nodes[2];
    let children = tip["children"].as_array().cloned().unwrap_or_default();
    let mut children: Vec<Value> = children;
    children.push(json!(nib));
    tip["children"] = json!(children);
    let animation = json["animations"]
        .as_array_mut()
        .expect("array")
        .last_mut()
        .expect("Breathe");
    animation["channels"]
        .as_array_mut()
        .expect("array")
        .push(json!(
            {"sampler": 1, "target": {"node": nib, "path": "scale"}}
        ));
    json
}
