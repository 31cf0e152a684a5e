//! Automatic weights on meshes with known answers: a two-bone tube (monotone along the axis,
//! symmetric about the joint), partition of unity of the heat solution, the robust Laplacian
//! against the Python package `robust_laplacian` (when installed), broken meshes that must still
//! bind, and the job's validation.

use glam::{DVec3, Vec3};
use ossa_model::bind::heat::HeatSystem;
use ossa_model::bind::laplacian::Laplacian;
use ossa_model::bind::{BindError, BindJob, BindMethod, BindOptions, BoneSegment};

/// An open tube along +Y from 0 to `length`, `rings` + 1 rings of `around` vertices, radius 0.2.
fn tube(length: f32, rings: usize, around: usize) -> (Vec<Vec3>, Vec<u32>) {
    let mut p = Vec::new();
    for r in 0..=rings {
        let y = length * r as f32 / rings as f32;
        for a in 0..around {
            let t = std::f32::consts::TAU * a as f32 / around as f32;
            p.push(Vec3::new(0.2 * t.cos(), y, 0.2 * t.sin()));
        }
    }
    let id = |r: usize, a: usize| (r * around + a % around) as u32;
    let mut idx = Vec::new();
    for r in 0..rings {
        for a in 0..around {
            idx.extend([id(r, a), id(r + 1, a), id(r + 1, a + 1)]);
            idx.extend([id(r, a), id(r + 1, a + 1), id(r, a + 1)]);
        }
    }
    (p, idx)
}

fn two_bones() -> [BoneSegment; 2] {
    [
        BoneSegment {
            bone: 0,
            head: DVec3::ZERO,
            tail: DVec3::Y,
        },
        BoneSegment {
            bone: 1,
            head: DVec3::Y,
            tail: DVec3::Y * 2.0,
        },
    ]
}

fn run(
    p: &[Vec3],
    idx: &[u32],
    segments: &[BoneSegment],
    method: BindMethod,
    k: usize,
) -> ossa_model::bind::BindOutput {
    BindJob {
        positions: p,
        indices: idx,
        segments,
        options: BindOptions {
            method,
            max_influences: k,
            ..Default::default()
        },
    }
    .run()
    .unwrap()
}

/// The weight of segment `j` at vertex `v`.
fn weight(out: &ossa_model::bind::BindOutput, v: usize, j: u16) -> f32 {
    out.influences
        .of_vertex(v)
        .filter(|(b, _)| *b == j)
        .map(|(_, w)| w)
        .sum()
}

#[test]
fn a_two_bone_tube_is_monotone_along_the_axis_and_symmetric_about_the_joint() {
    let (rings, around) = (40, 16);
    let (p, idx) = tube(2.0, rings, around);
    let out = run(&p, &idx, &two_bones(), BindMethod::Heat, 4);
    assert!(out.unbound.is_empty());
    let ring_mean = |r: usize| {
        (0..around)
            .map(|a| weight(&out, r * around + a, 0))
            .sum::<f32>()
            / around as f32
    };
    let w: Vec<f32> = (0..=rings).map(ring_mean).collect();
    for r in 0..rings {
        assert!(
            w[r + 1] <= w[r] + 1e-6,
            "ring {r}: {} then {}",
            w[r],
            w[r + 1]
        );
    }
    assert!(w[0] > 0.99 && w[rings] < 0.01, "{w:?}");
    for r in 0..=rings {
        assert!(
            (w[r] - (1.0 - w[rings - r])).abs() < 2e-3,
            "ring {r}: {} vs {}",
            w[r],
            w[rings - r]
        );
    }
    assert!(
        (w[rings / 2] - 0.5).abs() < 2e-3,
        "at the joint {}",
        w[rings / 2]
    );
    for v in 0..p.len() {
        let sum: f32 = out.influences.of_vertex(v).map(|(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-6);
    }
}

#[test]
fn heat_weights_are_a_partition_of_unity_before_truncation() {
    let (p, idx) = tube(2.0, 20, 12);
    let positions: Vec<DVec3> = p.iter().map(|v| v.as_dvec3()).collect();
    let tris: Vec<[usize; 3]> = idx
        .chunks(3)
        .map(|t| [t[0] as usize, t[1] as usize, t[2] as usize])
        .collect();
    // Five bones along the tube and one off to the side.
    let mut segments: Vec<BoneSegment> = (0..5)
        .map(|j| BoneSegment {
            bone: j,
            head: DVec3::Y * (0.4 * j as f64),
            tail: DVec3::Y * (0.4 * (j + 1) as f64),
        })
        .collect();
    segments.push(BoneSegment {
        bone: 5,
        head: DVec3::new(0.5, 1.0, 0.0),
        tail: DVec3::new(0.5, 1.0, 0.0),
    });
    let system = HeatSystem::new(&positions, &tris, &segments, 2.0, 1.0).unwrap();
    let w = system.solve(0..segments.len());
    for i in 0..positions.len() {
        let sum: f64 = (0..segments.len()).map(|j| w[(i, j)]).sum();
        assert!((sum - 1.0).abs() < 1e-9, "vertex {i}: {sum}");
        assert!((0..segments.len()).all(|j| w[(i, j)] > -1e-9));
    }
}

/// A bumpy grid with a non-manifold fin, a sliver and a separate piece.
fn awkward_mesh() -> (Vec<DVec3>, Vec<[usize; 3]>) {
    let n = 5;
    let mut p = Vec::new();
    for y in 0..=n {
        for x in 0..=n {
            let z = 0.3 * ((x * 7 + y * 3) % 5) as f64 / 5.0;
            p.push(DVec3::new(x as f64, y as f64 * 0.7, z));
        }
    }
    let id = |x: usize, y: usize| y * (n + 1) + x;
    let mut t = Vec::new();
    for y in 0..n {
        for x in 0..n {
            t.push([id(x, y), id(x + 1, y), id(x + 1, y + 1)]);
            t.push([id(x, y), id(x + 1, y + 1), id(x, y + 1)]);
        }
    }
    let base = p.len();
    p.push(DVec3::new(2.5, 1.5, 2.0)); // a fin on the interior edge (id(2,2), id(3,2))
    t.push([id(2, 2), id(3, 2), base]);
    p.push(DVec3::new(9.0, 0.0, 0.0)); // a separate sliver
    p.push(DVec3::new(12.0, 0.01, 0.0));
    p.push(DVec3::new(15.0, 0.0, 0.0));
    t.push([base + 1, base + 2, base + 3]);
    (p, t)
}

#[test]
fn the_robust_laplacian_matches_the_python_package() {
    let (p, t) = awkward_mesh();
    let ours = Laplacian::robust(&p, &t);
    let script = "import json,sys\nimport numpy as np\nimport robust_laplacian\n\
        j=json.load(sys.stdin)\nL,M=robust_laplacian.mesh_laplacian(np.array(j['p'],dtype=float),np.array(j['t'],dtype=np.int64))\n\
        print(json.dumps({'L':L.toarray().tolist(),'M':M.diagonal().tolist()}))\n";
    let job = serde_json::json!({"p": p.iter().map(|v| v.to_array()).collect::<Vec<_>>(), "t": t});
    let Some(reference) = python(script, &job.to_string()) else {
        return;
    };
    let l = reference["L"].as_array().unwrap();
    let m = reference["M"].as_array().unwrap();
    let mut dense = vec![vec![0.0; p.len()]; p.len()];
    for (i, d) in ours.diagonal.iter().enumerate() {
        dense[i][i] = *d;
    }
    for &((i, j), w) in &ours.edge_weights {
        dense[i][j] -= w;
        dense[j][i] -= w;
    }
    for i in 0..p.len() {
        let mi = m[i].as_f64().unwrap();
        assert!(
            (ours.mass[i] - mi).abs() <= 1e-9 * (1.0 + mi.abs()),
            "M[{i}]: {} vs {mi}",
            ours.mass[i]
        );
        for j in 0..p.len() {
            let lij = l[i][j].as_f64().unwrap();
            assert!(
                (dense[i][j] - lij).abs() <= 1e-8 * (1.0 + lij.abs()),
                "L[{i}][{j}]: {} vs {lij}",
                dense[i][j]
            );
        }
    }
}

/// Runs a Python `script` with `input` on stdin; `None` (with a message) without python3 or
/// its packages.
fn python(script: &str, input: &str) -> Option<serde_json::Value> {
    use std::io::Write;
    let child = std::process::Command::new("python3")
        .args(["-c", script])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn();
    let Ok(mut child) = child else {
        eprintln!("SKIPPED: no python3");
        return None;
    };
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    if !out.status.success() {
        eprintln!(
            "SKIPPED (pip install robust-laplacian scipy): {}",
            String::from_utf8_lossy(&out.stderr)
        );
        return None;
    }
    Some(serde_json::from_slice(&out.stdout).unwrap())
}

#[test]
fn broken_meshes_bind_every_vertex() {
    let (p, t) = awkward_mesh();
    let mut positions: Vec<Vec3> = p.iter().map(|v| v.as_vec3()).collect();
    let mut idx: Vec<u32> = t.iter().flatten().map(|&i| i as u32).collect();
    positions.push(Vec3::new(3.0, 3.0, 3.0)); // on no triangle
    idx.extend([0, 0, 1]); // a collapsed triangle
    let segments = [
        BoneSegment {
            bone: 3,
            head: DVec3::ZERO,
            tail: DVec3::new(4.0, 0.0, 0.0),
        },
        BoneSegment {
            bone: 7,
            head: DVec3::new(4.0, 0.0, 0.0),
            tail: DVec3::new(16.0, 0.0, 0.0),
        },
    ];
    let out = run(&positions, &idx, &segments, BindMethod::Heat, 4);
    assert_eq!(
        out.unbound,
        vec![positions.len() - 1],
        "the lone vertex is reported"
    );
    for v in 0..positions.len() {
        let sum: f32 = out.influences.of_vertex(v).map(|(_, w)| w).sum();
        assert!((sum - 1.0).abs() < 1e-5, "vertex {v}: {sum}");
    }
    // The lone vertex takes its nearest bone; the far sliver belongs to the far bone.
    assert_eq!(weight(&out, positions.len() - 1, 0), 1.0);
    assert!(weight(&out, p.len() - 1, 1) > 0.99);
}

#[test]
fn envelopes_report_what_they_do_not_reach() {
    let (mut p, idx) = tube(2.0, 10, 8);
    p.push(Vec3::new(5.0, 1.0, 0.0));
    let out = run(&p, &idx, &two_bones(), BindMethod::Envelope, 2);
    assert_eq!(out.unbound, vec![p.len() - 1]);
    assert!(weight(&out, 0, 0) > 0.99 && weight(&out, 10 * 8, 1) > 0.99);
    assert!(
        (weight(&out, 5 * 8, 0) - 0.5).abs() < 1e-5,
        "the joint ring is shared"
    );
}

#[test]
fn bad_jobs_are_refused() {
    let (p, idx) = tube(2.0, 4, 4);
    let segments = two_bones();
    let job = |positions: &[Vec3], indices: &[u32], segments: &[BoneSegment], k: usize| {
        BindJob {
            positions,
            indices,
            segments,
            options: BindOptions {
                method: BindMethod::Heat,
                max_influences: k,
                ..Default::default()
            },
        }
        .run()
        .unwrap_err()
    };
    assert_eq!(job(&p, &idx, &[], 4), BindError::NoBones);
    assert_eq!(job(&p, &idx, &segments, 0), BindError::MaxInfluences(0));
    assert!(matches!(
        job(&p, &idx[..4], &segments, 4),
        BindError::Triangles(_)
    ));
    assert!(matches!(
        job(&p, &[0, 1, 99], &segments, 4),
        BindError::Triangles(_)
    ));
    let mut nan = p.clone();
    nan[2].x = f32::NAN;
    assert!(matches!(
        job(&nan, &idx, &segments, 4),
        BindError::NotFinite(_)
    ));
}
