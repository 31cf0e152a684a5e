//! A synthetic ASCII FBX character for benchmarks and tests (ufbx only reads, so ossa writes
//! its own): a chain of `joints` limb nodes one unit apart along +X, a sheet of `columns` ×
//! `rows` vertices over the chain in quads, skinned by one cluster per joint (four influences
//! per vertex), and one stack "Take 001" that turns every joint linearly from 0° to 10° about
//! Z over one second.

use std::fmt::Write;

/// FBX time units per second.
const TICKS_PER_SECOND: i64 = 46_186_158_000;

/// An ASCII FBX 7.4 file (see the module docs); `columns` and `rows` at least 2, `joints` at
/// least 1.
pub fn character(joints: usize, columns: usize, rows: usize) -> String {
    let (joints, columns, rows) = (joints.max(1), columns.max(2), rows.max(2));
    let mut out = String::with_capacity(columns * rows * 80);
    out.push_str(HEADER);
    out.push_str("Objects:  {\n");
    write_geometry(&mut out, joints, columns, rows);
    out.push_str("\tModel: 2000, \"Model::body\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n");
    write_joints(&mut out, joints);
    write_skin(&mut out, joints, columns, rows);
    write_animation(&mut out, joints);
    out.push_str("}\nConnections:  {\n");
    write_connections(&mut out, joints);
    out.push_str("}\n");
    out
}

const HEADER: &str = "; FBX 7.4.0 project file
FBXHeaderExtension:  {
\tFBXHeaderVersion: 1003
\tFBXVersion: 7400
}
GlobalSettings:  {
\tVersion: 1000
\tProperties70:  {
\t\tP: \"UpAxis\", \"int\", \"Integer\", \"\",1
\t\tP: \"UpAxisSign\", \"int\", \"Integer\", \"\",1
\t\tP: \"FrontAxis\", \"int\", \"Integer\", \"\",2
\t\tP: \"FrontAxisSign\", \"int\", \"Integer\", \"\",1
\t\tP: \"CoordAxis\", \"int\", \"Integer\", \"\",0
\t\tP: \"CoordAxisSign\", \"int\", \"Integer\", \"\",1
\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\",1
\t\tP: \"TimeMode\", \"enum\", \"\", \"\",11
\t}
}
";

/// `name: *N { a: v,v,… }` of `values`.
fn write_array(out: &mut String, name: &str, values: impl ExactSizeIterator<Item = String>) {
    let _ = write!(out, "\t\t{name}: *{} {{\n\t\t\ta: ", values.len());
    for (i, v) in values.enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&v);
    }
    out.push_str("\n\t\t}\n");
}

/// The position of vertex (`c`, `r`): the sheet spans the chain's length in x.
fn vertex(joints: usize, columns: usize, c: usize, r: usize) -> [f64; 3] {
    let x = c as f64 * joints as f64 / (columns - 1) as f64;
    [x, r as f64 * 0.01 - 0.5, 0.1 * (r % 2) as f64]
}

fn write_geometry(out: &mut String, joints: usize, columns: usize, rows: usize) {
    out.push_str("\tGeometry: 1000, \"Geometry::body\", \"Mesh\" {\n");
    let coords =
        (0..rows * columns).flat_map(|i| vertex(joints, columns, i % columns, i / columns));
    let coords: Vec<String> = coords.map(|v| v.to_string()).collect();
    write_array(out, "Vertices", coords.into_iter());
    let quads = (0..rows - 1).flat_map(|r| (0..columns - 1).map(move |c| (r, c)));
    let mut indices = Vec::with_capacity((rows - 1) * (columns - 1) * 4);
    for (r, c) in quads {
        let v = (r * columns + c) as i64;
        let w = v + columns as i64;
        // The last corner of a polygon is written as -(index + 1).
        indices.extend([v, v + 1, w + 1, -(w + 1)]);
    }
    write_array(
        out,
        "PolygonVertexIndex",
        indices.into_iter().map(|i| i.to_string()),
    );
    out.push_str("\t\tGeometryVersion: 124\n\t}\n");
}

fn write_joints(out: &mut String, joints: usize) {
    for j in 0..joints {
        let _ = writeln!(
            out,
            "\tNodeAttribute: {}, \"NodeAttribute::\", \"LimbNode\" {{\n\t\tTypeFlags: \"Skeleton\"\n\t}}",
            3000 + j
        );
        let x = if j == 0 { 0 } else { 1 };
        let _ = writeln!(
            out,
            "\tModel: {}, \"Model::joint{j}\", \"LimbNode\" {{\n\t\tVersion: 232\n\t\tProperties70:  {{\n\t\t\tP: \"Lcl Translation\", \"Lcl Translation\", \"\", \"A\",{x},0,0\n\t\t}}\n\t}}",
            4000 + j
        );
    }
}

/// The four `(joint, weight)` influences of the vertex in column `c`.
fn influences(joints: usize, columns: usize, c: usize) -> [(usize, f64); 4] {
    let x = c as f64 * joints as f64 / (columns - 1) as f64;
    let a = (x.floor() as usize).min(joints - 1);
    let f = (x - a as f64).clamp(0.0, 1.0);
    let at = |k: usize| (a + k).min(joints - 1);
    [
        (a, 0.7 * (1.0 - f) + 0.05),
        (at(1), 0.7 * f + 0.05),
        (at(2), 0.1),
        (a.saturating_sub(1), 0.1),
    ]
}

fn write_skin(out: &mut String, joints: usize, columns: usize, rows: usize) {
    out.push_str("\tDeformer: 5000, \"Deformer::\", \"Skin\" {\n\t\tVersion: 101\n\t}\n");
    let mut members: Vec<Vec<(usize, f64)>> = vec![Vec::new(); joints];
    for v in 0..rows * columns {
        for (j, w) in influences(joints, columns, v % columns) {
            members[j].push((v, w));
        }
    }
    for (j, list) in members.iter().enumerate() {
        let _ = writeln!(
            out,
            "\tDeformer: {}, \"SubDeformer::\", \"Cluster\" {{\n\t\tVersion: 100",
            6000 + j
        );
        write_array(out, "Indexes", list.iter().map(|(v, _)| v.to_string()));
        write_array(out, "Weights", list.iter().map(|(_, w)| w.to_string()));
        // Column-major 4×4: `Transform` takes the mesh to the bone at bind time,
        // `TransformLink` is the bone's world transform then (the joint sits at x = j).
        let identity = [
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        let (mut bone_from_mesh, mut link) = (identity, identity);
        bone_from_mesh[12] = -(j as f64);
        link[12] = j as f64;
        write_array(
            out,
            "Transform",
            bone_from_mesh.iter().map(|v| v.to_string()),
        );
        write_array(out, "TransformLink", link.iter().map(|v| v.to_string()));
        out.push_str("\t}\n");
    }
}

fn write_animation(out: &mut String, joints: usize) {
    let _ = writeln!(
        out,
        "\tAnimationStack: 7000, \"AnimStack::Take 001\", \"\" {{\n\t\tProperties70:  {{\n\t\t\tP: \"LocalStop\", \"KTime\", \"Time\", \"\",{TICKS_PER_SECOND}\n\t\t}}\n\t}}\n\tAnimationLayer: 7001, \"AnimLayer::BaseLayer\", \"\" {{\n\t}}"
    );
    for j in 0..joints {
        let _ = writeln!(
            out,
            "\tAnimationCurveNode: {}, \"AnimCurveNode::R\", \"\" {{\n\t\tProperties70:  {{\n\t\t\tP: \"d|X\", \"Number\", \"\", \"A\",0\n\t\t\tP: \"d|Y\", \"Number\", \"\", \"A\",0\n\t\t\tP: \"d|Z\", \"Number\", \"\", \"A\",0\n\t\t}}\n\t}}",
            8000 + j
        );
        let _ = writeln!(
            out,
            "\tAnimationCurve: {}, \"AnimCurve::\", \"\" {{\n\t\tDefault: 0\n\t\tKeyVer: 4009\n\t\tKeyTime: *2 {{\n\t\t\ta: 0,{TICKS_PER_SECOND}\n\t\t}}\n\t\tKeyValueFloat: *2 {{\n\t\t\ta: 0,10\n\t\t}}\n\t\tKeyAttrFlags: *1 {{\n\t\t\ta: 4\n\t\t}}\n\t\tKeyAttrDataFloat: *4 {{\n\t\t\ta: 0,0,0,0\n\t\t}}\n\t\tKeyAttrRefCount: *1 {{\n\t\t\ta: 2\n\t\t}}\n\t}}",
            9000 + j
        );
    }
}

fn write_connections(out: &mut String, joints: usize) {
    out.push_str("\tC: \"OO\",2000,0\n\tC: \"OO\",1000,2000\n\tC: \"OO\",5000,1000\n");
    out.push_str("\tC: \"OO\",7001,7000\n");
    for j in 0..joints {
        let parent = if j == 0 { 0 } else { 4000 + j - 1 };
        let _ = writeln!(out, "\tC: \"OO\",{},{parent}", 4000 + j);
        let _ = writeln!(out, "\tC: \"OO\",{},{}", 3000 + j, 4000 + j);
        let _ = writeln!(out, "\tC: \"OO\",{},5000", 6000 + j);
        let _ = writeln!(out, "\tC: \"OO\",{},{}", 4000 + j, 6000 + j);
        let _ = writeln!(out, "\tC: \"OO\",{},7001", 8000 + j);
        let _ = writeln!(
            out,
            "\tC: \"OP\",{},{}, \"Lcl Rotation\"",
            8000 + j,
            4000 + j
        );
        let _ = writeln!(out, "\tC: \"OP\",{},{}, \"d|Z\"", 9000 + j, 8000 + j);
    }
}
