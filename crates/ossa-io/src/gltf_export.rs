//! glTF 2.0 export (`.glb`, or `.gltf` with the buffer embedded as a data URI): the skeleton as a
//! node hierarchy at rest, the document's meshes (skinned meshes with their skin, rigid meshes
//! under their bone) and the clip as one animation. Channels are written exactly where glTF can
//! express them — free-joint translations with constant, linear or third-handle Bézier keys
//! (STEP, LINEAR, CUBICSPLINE) and quaternion tracks with constant, slerp (short way) or
//! Hermite keys — and baked otherwise (hinges, Euler charts, sliders, squad, mixed
//! interpolation, long-way spins): sampled at every frame and key time as LINEAR keys, so
//! re-importing reproduces q(t) at those times. The output passes the Khronos glTF-Validator
//! with no errors and no warnings.

use std::path::Path;

use glam::{Affine3A, DQuat, Mat4, Quat, Vec3};
use serde_json::{Value, json};

use super::IoError;
use ossa_model::animation::{Channel, Clip, Interpolation, RotationInterpolation};
use ossa_model::document::Document;
use ossa_model::joint::Joint;
use ossa_model::mesh::SkinnedMesh;
use ossa_model::skeleton::Skeleton;

/// What to write.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ExportOptions {
    /// Factor applied to every length (0.01 turns centimeters into meters).
    pub scale: f32,
    /// GLB (binary container) rather than `.gltf` JSON with an embedded buffer.
    pub binary: bool,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            scale: 1.0,
            binary: true,
        }
    }
}

/// Writes `doc` (skeleton, meshes and `clip`) to `path`; `.glb` is binary, `.gltf` JSON.
pub fn save(doc: &Document, clip: Option<&Clip>, path: &Path, scale: f32) -> Result<(), IoError> {
    let source = path.display().to_string();
    let ext = super::extension_of(path);
    let binary = match ext.as_str() {
        "glb" => true,
        "gltf" => false,
        _ => {
            return Err(IoError::new(
                &source,
                format!("not a glTF file name (.glb or .gltf): '.{ext}'"),
            ));
        }
    };
    let bytes =
        export(doc, clip, ExportOptions { scale, binary }).map_err(|m| IoError::new(&source, m))?;
    super::project::write_atomic(path, &bytes)
}

/// The bytes of a glTF file holding `doc` and `clip`.
pub fn export(
    doc: &Document,
    clip: Option<&Clip>,
    options: ExportOptions,
) -> Result<Vec<u8>, String> {
    if !(options.scale.is_finite() && options.scale > 0.0) {
        return Err(format!("scale {} is not a positive number", options.scale));
    }
    if let Some(c) = clip
        && !c.fits(&doc.skeleton)
    {
        return Err("the clip was made for another skeleton".into());
    }
    let mut w = Writer {
        bin: Vec::new(),
        views: Vec::new(),
        accessors: Vec::new(),
        scale: options.scale,
    };
    let mut nodes = skeleton_nodes(&doc.skeleton, options.scale);
    let mut roots: Vec<usize> = (0..doc.skeleton.len())
        .filter(|&b| doc.skeleton.bones()[b].parent.is_none())
        .collect();
    let (meshes, skins) = write_meshes(&mut w, doc, &mut nodes, &mut roots)?;
    let mut animations = Vec::new();
    if let Some(clip) = clip.filter(|c| c.has_keys()) {
        let animation = write_animation(&mut w, &doc.skeleton, &doc.pose, clip)?;
        if !animation["channels"].as_array().is_none_or(Vec::is_empty) {
            animations.push(animation);
        }
    }
    let mut root = json!({
        "asset": {"version": "2.0", "generator": concat!("ossa ", env!("CARGO_PKG_VERSION"))},
        "scene": 0,
        "scenes": [{"name": doc.name, "nodes": roots}],
        "nodes": nodes,
    });
    let object = root
        .as_object_mut()
        .ok_or("internal: glTF root is not an object")?;
    let mut put = |key: &str, list: Vec<Value>| {
        if !list.is_empty() {
            object.insert(key.to_string(), Value::Array(list));
        }
    };
    put("meshes", meshes);
    put("skins", skins);
    put("animations", animations);
    let binary_views = std::mem::take(&mut w.views);
    put("accessors", std::mem::take(&mut w.accessors));
    put("bufferViews", binary_views);
    while !w.bin.len().is_multiple_of(4) {
        w.bin.push(0);
    }
    if !w.bin.is_empty() {
        let buffer = if options.binary {
            json!({"byteLength": w.bin.len()})
        } else {
            json!({"byteLength": w.bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&w.bin))})
        };
        object.insert("buffers".into(), json!([buffer]));
    }
    let text = serde_json::to_string(&root).map_err(|e| format!("internal: {e}"))?;
    Ok(if options.binary {
        glb(text.into_bytes(), w.bin)
    } else {
        text.into_bytes()
    })
}

/// The buffer and the accessor and view lists being written.
struct Writer {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    scale: f32,
}

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

impl Writer {
    /// Appends `bytes` as a buffer view (4-byte aligned); returns its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({"buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len()});
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// A float accessor of `components`-wide elements; `bounds` adds min and max.
    fn floats(
        &mut self,
        data: &[f32],
        ty: &str,
        components: usize,
        bounds: bool,
        target: Option<u32>,
    ) -> usize {
        let view = self.view(bytemuck::cast_slice(data), target);
        let count = data.len() / components;
        let mut a = json!({"bufferView": view, "componentType": FLOAT, "count": count, "type": ty});
        if bounds {
            let mut min = vec![f32::INFINITY; components];
            let mut max = vec![f32::NEG_INFINITY; components];
            for e in data.chunks_exact(components) {
                for (k, &x) in e.iter().enumerate() {
                    min[k] = min[k].min(x);
                    max[k] = max[k].max(x);
                }
            }
            a["min"] = json!(min.iter().map(|&x| f64::from(x)).collect::<Vec<_>>());
            a["max"] = json!(max.iter().map(|&x| f64::from(x)).collect::<Vec<_>>());
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn integers(
        &mut self,
        bytes: &[u8],
        component_type: u32,
        count: usize,
        ty: &str,
        target: u32,
    ) -> usize {
        let view = self.view(bytes, Some(target));
        self.accessors.push(json!({"bufferView": view, "componentType": component_type, "count": count, "type": ty}));
        self.accessors.len() - 1
    }
}

/// The rest translation, rotation and scale of `bone`'s node (lengths scaled).
fn rest_trs(skeleton: &Skeleton, bone: usize, coords: &[f64], scale: f32) -> (Vec3, Quat, Vec3) {
    let b = &skeleton.bones()[bone];
    let t = b.joint.translation(b.offset, coords) * scale;
    let r = (b.pre_rotation.as_dquat() * b.joint.rotation(coords))
        .normalize()
        .as_quat()
        .normalize();
    (t, r, b.scale)
}

fn skeleton_nodes(skeleton: &Skeleton, scale: f32) -> Vec<Value> {
    let mut nodes = Vec::with_capacity(skeleton.len());
    for (i, b) in skeleton.bones().iter().enumerate() {
        let (t, r, s) = rest_trs(skeleton, i, &b.rest, scale);
        let mut node = json!({"name": b.name});
        if t != Vec3::ZERO {
            node["translation"] = json!(t.to_array());
        }
        if r != Quat::IDENTITY {
            node["rotation"] = json!(r.to_array());
        }
        if s != Vec3::ONE {
            node["scale"] = json!(s.to_array());
        }
        let children: Vec<usize> = (i + 1..skeleton.len())
            .filter(|&c| skeleton.bones()[c].parent == Some(i))
            .collect();
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        nodes.push(node);
    }
    nodes
}

/// Writes every mesh primitive as its own glTF mesh: skinned ones on a new root node with their
/// skin, rigid ones on a new child node of their bone.
fn write_meshes(
    w: &mut Writer,
    doc: &Document,
    nodes: &mut Vec<Value>,
    roots: &mut Vec<usize>,
) -> Result<(Vec<Value>, Vec<Value>), String> {
    let mut meshes = Vec::new();
    let mut skins = Vec::new();
    for (m, mesh) in doc.meshes.iter().enumerate() {
        if mesh.vertex_count() == 0 || mesh.triangle_count() == 0 {
            continue;
        }
        let mut attributes = serde_json::Map::new();
        let positions: Vec<f32> = mesh
            .positions()
            .iter()
            .flat_map(|p| (*p * w.scale).to_array())
            .collect();
        attributes.insert(
            "POSITION".into(),
            json!(w.floats(&positions, "VEC3", 3, true, Some(ARRAY_BUFFER))),
        );
        let normals: Vec<f32> = mesh
            .normals()
            .iter()
            .flat_map(|n| {
                let n = n.normalize_or_zero();
                if (n.length() - 1.0).abs() < 1e-4 {
                    n.to_array()
                } else {
                    [0.0, 1.0, 0.0]
                }
            })
            .collect();
        attributes.insert(
            "NORMAL".into(),
            json!(w.floats(&normals, "VEC3", 3, false, Some(ARRAY_BUFFER))),
        );
        if mesh.is_skinned() {
            write_influences(w, mesh, &mut attributes);
        }
        let max_index = mesh.indices().iter().copied().max().unwrap_or(0);
        let indices = if max_index < u32::from(u16::MAX) {
            let short: Vec<u16> = mesh.indices().iter().map(|&i| i as u16).collect();
            w.integers(
                bytemuck::cast_slice(&short),
                UNSIGNED_SHORT,
                short.len(),
                "SCALAR",
                ELEMENT_ARRAY_BUFFER,
            )
        } else {
            w.integers(
                bytemuck::cast_slice(mesh.indices()),
                UNSIGNED_INT,
                mesh.indices().len(),
                "SCALAR",
                ELEMENT_ARRAY_BUFFER,
            )
        };
        meshes.push(json!({"name": mesh.name, "primitives": [{"attributes": attributes, "indices": indices, "mode": 4}]}));
        let mesh_index = meshes.len() - 1;
        let node = nodes.len();
        if mesh.is_skinned() {
            let skin = mesh.skin();
            if skin.bones.iter().any(|&b| b >= doc.skeleton.len()) {
                return Err(format!(
                    "mesh {m} '{}': its skin names a bone the skeleton does not have",
                    mesh.name
                ));
            }
            let matrices: Vec<f32> = skin
                .bone_from_mesh
                .iter()
                .flat_map(|ibm| {
                    let mut a: Affine3A = *ibm;
                    a.translation *= w.scale;
                    Mat4::from(a).to_cols_array()
                })
                .collect();
            let ibm = w.floats(&matrices, "MAT4", 16, false, None);
            skins.push(json!({"joints": skin.bones, "inverseBindMatrices": ibm}));
            nodes.push(json!({"name": mesh.name, "mesh": mesh_index, "skin": skins.len() - 1}));
            roots.push(node);
        } else {
            let parent = mesh.node.min(doc.skeleton.len().saturating_sub(1));
            nodes.push(json!({"name": mesh.name, "mesh": mesh_index}));
            let children = nodes[parent]
                .as_object_mut()
                .ok_or("internal: node is not an object")?
                .entry("children")
                .or_insert_with(|| json!([]));
            if let Some(list) = children.as_array_mut() {
                list.push(json!(node));
            }
        }
    }
    Ok((meshes, skins))
}

/// JOINTS_n / WEIGHTS_n sets of four slots; unused slots are joint 0 with weight 0 (what the
/// validator expects), weights renormalized in f32.
fn write_influences(
    w: &mut Writer,
    mesh: &SkinnedMesh,
    attributes: &mut serde_json::Map<String, Value>,
) {
    let influences = mesh.influences();
    let n = mesh.vertex_count();
    let per = influences.per_vertex().max(1);
    let sets = per.div_ceil(4);
    let mut joints = vec![vec![0u16; n * 4]; sets];
    let mut weights = vec![vec![0f32; n * 4]; sets];
    for v in 0..n {
        let list: Vec<(u16, f32)> = influences
            .of_vertex(v)
            .filter(|(_, wt)| *wt > 0.0)
            .collect();
        let total: f32 = list.iter().map(|(_, wt)| wt).sum();
        for (slot, (j, wt)) in list.iter().enumerate().take(sets * 4) {
            joints[slot / 4][v * 4 + slot % 4] = *j;
            weights[slot / 4][v * 4 + slot % 4] = if total > 0.0 { wt / total } else { 0.0 };
        }
        if list.is_empty() {
            weights[0][v * 4] = 1.0;
        }
    }
    for s in 0..sets {
        let a = w.integers(
            bytemuck::cast_slice(&joints[s]),
            UNSIGNED_SHORT,
            n,
            "VEC4",
            ARRAY_BUFFER,
        );
        attributes.insert(format!("JOINTS_{s}"), json!(a));
        let a = w.floats(&weights[s], "VEC4", 4, false, Some(ARRAY_BUFFER));
        attributes.insert(format!("WEIGHTS_{s}"), json!(a));
    }
}

/// One output of the animation: node, path, interpolation, times and values.
struct Sampler {
    node: usize,
    path: &'static str,
    interpolation: &'static str,
    times: Vec<f32>,
    values: Vec<f32>,
}

fn write_animation(
    w: &mut Writer,
    skeleton: &Skeleton,
    base: &[f64],
    clip: &Clip,
) -> Result<Value, String> {
    let layout = skeleton.layout();
    let mut samplers: Vec<Sampler> = Vec::new();
    let mut baked_bones: Vec<(usize, bool, bool)> = Vec::new(); // (bone, translation, rotation)
    for (bone, b) in skeleton.bones().iter().enumerate() {
        let range = layout.bone_dofs(bone);
        let animated = |dofs: std::ops::Range<usize>| dofs.into_iter().any(|d| clip.is_animated(d));
        let (translation_dofs, rotation_dofs) = match &b.joint {
            Joint::Fixed => continue,
            Joint::Slider { .. } => (range.clone(), range.end..range.end),
            Joint::Hinge { .. } | Joint::Ball { .. } => (range.start..range.start, range.clone()),
            Joint::Free { .. } => (range.start..range.start + 3, range.start + 3..range.end),
        };
        let mut bake_translation = false;
        if animated(translation_dofs.clone()) {
            match exact_translation(skeleton, bone, clip, base, w.scale) {
                Some(s) => samplers.push(s),
                None => bake_translation = true,
            }
        }
        let mut bake_rotation = false;
        if animated(rotation_dofs.clone()) {
            match exact_rotation(skeleton, bone, clip) {
                Some(s) => samplers.push(s),
                None => bake_rotation = true,
            }
        }
        if bake_translation || bake_rotation {
            baked_bones.push((bone, bake_translation, bake_rotation));
        }
    }
    if !baked_bones.is_empty() {
        bake(skeleton, base, clip, &baked_bones, w.scale, &mut samplers);
    }
    let mut gltf_samplers = Vec::new();
    let mut channels = Vec::new();
    let mut inputs: Vec<(Vec<f32>, usize)> = Vec::new();
    for s in samplers {
        let components = if s.path == "rotation" { 4 } else { 3 };
        let per_key = if s.interpolation == "CUBICSPLINE" {
            3
        } else {
            1
        };
        if s.times.is_empty() || s.values.len() != s.times.len() * components * per_key {
            return Err(format!(
                "internal: sampler for node {} {} has {} values for {} times",
                s.node,
                s.path,
                s.values.len(),
                s.times.len()
            ));
        }
        let input = match inputs.iter().find(|(t, _)| *t == s.times) {
            Some((_, a)) => *a,
            None => {
                let a = w.floats(&s.times, "SCALAR", 1, true, None);
                inputs.push((s.times.clone(), a));
                a
            }
        };
        let output = w.floats(
            &s.values,
            if components == 4 { "VEC4" } else { "VEC3" },
            components,
            false,
            None,
        );
        gltf_samplers
            .push(json!({"input": input, "output": output, "interpolation": s.interpolation}));
        channels.push(
            json!({"sampler": gltf_samplers.len() - 1, "target": {"node": s.node, "path": s.path}}),
        );
    }
    let name = if clip.name.is_empty() {
        "Action"
    } else {
        clip.name.as_str()
    };
    Ok(json!({"name": name, "samplers": gltf_samplers, "channels": channels}))
}

/// Key times as f32, strictly increasing and non-negative; `None` if rounding merges two keys
/// or a key lies before 0 (then the channel is baked).
fn key_times_f32(times: &[f64]) -> Option<Vec<f32>> {
    let out: Vec<f32> = times.iter().map(|&t| t as f32).collect();
    let ok = out.first().is_some_and(|&t| t >= 0.0) && out.windows(2).all(|p| p[1] > p[0]);
    ok.then_some(out)
}

/// The glTF interpolation of scalar segments, if every key of every curve uses the same one and
/// Bézier segments have their handles at thirds (so they are Hermite cubics).
fn uniform_scalar_interpolation(clip: &Clip, dofs: &[usize]) -> Option<&'static str> {
    let mut found: Option<Interpolation> = None;
    for &d in dofs {
        let curve = clip.curve(d)?;
        for (k, key) in curve
            .keys()
            .iter()
            .enumerate()
            .take(curve.len().saturating_sub(1))
        {
            match found {
                None => found = Some(key.interpolation),
                Some(f) if f != key.interpolation => return None,
                _ => {}
            }
            if key.interpolation == Interpolation::Bezier && !curve.segment(k).has_uniform_time() {
                return None;
            }
        }
    }
    Some(match found.unwrap_or(Interpolation::Linear) {
        Interpolation::Constant => "STEP",
        Interpolation::Linear => "LINEAR",
        Interpolation::Bezier => "CUBICSPLINE",
    })
}

/// A free joint's translation written exactly: its animated curves share their key times.
fn exact_translation(
    skeleton: &Skeleton,
    bone: usize,
    clip: &Clip,
    base: &[f64],
    scale: f32,
) -> Option<Sampler> {
    let b = &skeleton.bones()[bone];
    if !matches!(b.joint, Joint::Free { .. }) {
        return None;
    }
    let start = skeleton.layout().bone_dofs(bone).start;
    let dofs: Vec<usize> = (start..start + 3)
        .filter(|&d| clip.is_animated(d))
        .collect();
    let times = clip.channel_times(Channel::Curve(dofs[0])).to_vec();
    if dofs
        .iter()
        .any(|&d| clip.channel_times(Channel::Curve(d)) != times.as_slice())
    {
        return None;
    }
    let interpolation = uniform_scalar_interpolation(clip, &dofs)?;
    let times_f32 = key_times_f32(&times)?;
    let n = times.len();
    let cubic = interpolation == "CUBICSPLINE";
    let mut values = Vec::with_capacity(n * 3 * if cubic { 3 } else { 1 });
    for k in 0..n {
        let mut in_t = [0.0f32; 3];
        let mut value = [0.0f32; 3];
        let mut out_t = [0.0f32; 3];
        for axis in 0..3 {
            let d = start + axis;
            match clip.curve(d).filter(|c| !c.is_empty()) {
                Some(curve) => {
                    value[axis] = (curve.keys()[k].value as f32) * scale;
                    if cubic {
                        if k + 1 < n {
                            let s = curve.segment(k);
                            out_t[axis] =
                                (3.0 * (s.v[1] - s.v[0]) / (s.t[3] - s.t[0])) as f32 * scale;
                        }
                        if k > 0 {
                            let s = curve.segment(k - 1);
                            in_t[axis] =
                                (3.0 * (s.v[3] - s.v[2]) / (s.t[3] - s.t[0])) as f32 * scale;
                        }
                    }
                }
                None => value[axis] = base[d] as f32 * scale,
            }
        }
        if cubic {
            values.extend_from_slice(&in_t);
        }
        values.extend_from_slice(&value);
        if cubic {
            values.extend_from_slice(&out_t);
        }
    }
    Some(Sampler {
        node: bone,
        path: "translation",
        interpolation,
        times: times_f32,
        values,
    })
}

/// A quaternion track written exactly: one interpolation throughout, slerp keys in consecutive
/// hemispheres (glTF slerps the short way).
fn exact_rotation(skeleton: &Skeleton, bone: usize, clip: &Clip) -> Option<Sampler> {
    let track = &clip.tracks()[clip.track_of_bone(bone)?].track;
    let keys = track.keys();
    let mut found: Option<RotationInterpolation> = None;
    for k in &keys[..keys.len().saturating_sub(1)] {
        match found {
            None => found = Some(k.interpolation),
            Some(f) if f != k.interpolation => return None,
            _ => {}
        }
    }
    let interpolation = match found.unwrap_or(RotationInterpolation::Linear) {
        RotationInterpolation::Constant => "STEP",
        RotationInterpolation::Linear => {
            if keys.windows(2).any(|p| p[0].quat().dot(p[1].quat()) < 0.0) {
                return None;
            }
            "LINEAR"
        }
        RotationInterpolation::CubicSpline => "CUBICSPLINE",
        RotationInterpolation::Squad => return None,
    };
    let times: Vec<f64> = keys.iter().map(|k| k.time).collect();
    let times_f32 = key_times_f32(&times)?;
    let pre = skeleton.bones()[bone].pre_rotation.as_dquat();
    let as_xyzw = |c: [f64; 4]| {
        let q = pre * DQuat::from_xyzw(c[1], c[2], c[3], c[0]);
        [q.x as f32, q.y as f32, q.z as f32, q.w as f32]
    };
    let unit = |c: [f64; 4]| {
        let q = (pre * DQuat::from_xyzw(c[1], c[2], c[3], c[0]))
            .normalize()
            .as_quat()
            .normalize();
        q.to_array()
    };
    let mut values = Vec::new();
    for k in keys {
        if interpolation == "CUBICSPLINE" {
            values.extend_from_slice(&as_xyzw(k.in_tangent));
            values.extend_from_slice(&unit(k.rotation));
            values.extend_from_slice(&as_xyzw(k.out_tangent));
        } else {
            values.extend_from_slice(&unit(k.rotation));
        }
    }
    Some(Sampler {
        node: bone,
        path: "rotation",
        interpolation,
        times: times_f32,
        values,
    })
}

/// Bakes the given bones: the clip sampled at every frame of its range and every key time, as
/// LINEAR keys (quaternions kept in consecutive hemispheres).
fn bake(
    skeleton: &Skeleton,
    base: &[f64],
    clip: &Clip,
    bones: &[(usize, bool, bool)],
    scale: f32,
    samplers: &mut Vec<Sampler>,
) {
    let frames = (clip.duration * clip.frame_rate).round().max(0.0) as i64;
    let mut times: Vec<f64> = (0..=frames).map(|f| clip.time_of_frame(f)).collect();
    times.extend(clip.key_times(None).into_iter().filter(|&t| t >= 0.0));
    times.sort_by(f64::total_cmp);
    let mut times_f32: Vec<f32> = Vec::with_capacity(times.len());
    let mut kept: Vec<f64> = Vec::with_capacity(times.len());
    for t in times {
        let f = t as f32;
        if times_f32.last().is_none_or(|&last| f > last) {
            times_f32.push(f);
            kept.push(t);
        }
    }
    let layout = skeleton.layout();
    let mut translations = vec![Vec::with_capacity(kept.len() * 3); bones.len()];
    let mut rotations = vec![Vec::with_capacity(kept.len() * 4); bones.len()];
    let mut previous: Vec<Option<Quat>> = vec![None; bones.len()];
    let mut q = base.to_vec();
    for &t in &kept {
        clip.sample_into(t, &mut q);
        for (i, &(bone, bake_t, bake_r)) in bones.iter().enumerate() {
            let coords = &q[layout.bone_dofs(bone)];
            let (translation, rotation, _) = rest_trs(skeleton, bone, coords, scale);
            if bake_t {
                translations[i].extend_from_slice(&translation.to_array());
            }
            if bake_r {
                let r = match previous[i] {
                    Some(p) if p.dot(rotation) < 0.0 => -rotation,
                    _ => rotation,
                };
                previous[i] = Some(r);
                rotations[i].extend_from_slice(&r.to_array());
            }
        }
    }
    for (i, &(bone, bake_t, bake_r)) in bones.iter().enumerate() {
        if bake_t {
            samplers.push(Sampler {
                node: bone,
                path: "translation",
                interpolation: "LINEAR",
                times: times_f32.clone(),
                values: std::mem::take(&mut translations[i]),
            });
        }
        if bake_r {
            samplers.push(Sampler {
                node: bone,
                path: "rotation",
                interpolation: "LINEAR",
                times: times_f32.clone(),
                values: std::mem::take(&mut rotations[i]),
            });
        }
    }
}

/// A GLB container: header, JSON chunk (space padded), BIN chunk (zero padded) when not empty.
fn glb(mut json: Vec<u8>, bin: Vec<u8>) -> Vec<u8> {
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let bin_chunk = if bin.is_empty() { 0 } else { 8 + bin.len() };
    let total = 12 + 8 + json.len() + bin_chunk;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// Standard base64 with padding.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_the_rfc_examples() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
