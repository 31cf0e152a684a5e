//! `ossa bind IN OUT [--skeleton RIG] [--method heat|envelope] [--max-influences K] [--json]`:
//! computes skinning weights from geometry (`ossa_model::bind`). Every mesh primitive of IN, as
//! it stands at IN's rest pose, is bound to IN's skeleton, or to RIG's at its rest pose (OUT is
//! then RIG with IN's meshes); existing weights are replaced. OUT is written as `ossa convert`
//! writes it (`.glb`/`.gltf` carry the new skin; a project file keeps no geometry). `--json`
//! prints `{"method", "vertices", "bones", "seconds", "unbound_vertices"}`.

use std::io::Write;
use std::path::PathBuf;

use super::CliError;
use crate::error::InputError;
use crate::model::bind::{BindMethod, BindOptions, MAX_INFLUENCES, bind_document};
use crate::options::{JsonFlag, LoadFlags, NumberError, PoseArgs, count};

/// The weighting method of `--method`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Bone heat (Baran and Popović 2007) on the robust Laplacian: any mesh binds.
    Heat,
    /// Distance to bone capsules.
    Envelope,
}

impl From<Method> for BindMethod {
    fn from(m: Method) -> BindMethod {
        match m {
            Method::Heat => BindMethod::Heat,
            Method::Envelope => BindMethod::Envelope,
        }
    }
}

/// `ossa bind IN OUT [--skeleton RIG] [--method heat|envelope] [--max-influences K] [--json]`.
#[derive(clap::Args, Debug)]
pub struct BindArgs {
    /// The file whose meshes are bound: .gltf/.glb, .obj, .fbx, a project file, or builtin:NAME
    #[arg(value_name = "IN")]
    pub input: String,
    /// The file to write, its format by extension (as `ossa convert`): .glb/.gltf, .ossa, .bvh, .obj
    #[arg(value_name = "OUT")]
    pub output: PathBuf,
    /// Bind to this rig's skeleton at its rest pose (any FILE or builtin:NAME) instead of IN's
    #[arg(long, value_name = "RIG")]
    pub skeleton: Option<String>,
    /// How the weights are computed
    #[arg(long, value_enum, ignore_case = true, default_value = "heat")]
    pub method: Method,
    /// At most K bones per vertex (1 to 16; glTF's JOINTS_0 holds 4)
    #[arg(long, value_name = "K", default_value = "4", value_parser = influences)]
    pub max_influences: usize,
    /// How IN is read.
    #[command(flatten)]
    pub load: LoadFlags,
    /// `--json`.
    #[command(flatten)]
    pub json: JsonFlag,
}

/// `--max-influences K`: a whole number from 1 to [`MAX_INFLUENCES`].
fn influences(text: &str) -> Result<usize, NumberError> {
    let k = count(text)?;
    if !(1..=MAX_INFLUENCES).contains(&k) {
        return Err(NumberError::OutOfRange {
            value: k as f64,
            min: 1.0,
            max: MAX_INFLUENCES as f64,
        });
    }
    Ok(k)
}

/// Runs `ossa bind`.
pub fn run(a: &BindArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let input = a.input.as_str();
    let doc = super::load_with(input, &a.load.options())?;
    if doc.meshes.is_empty() {
        return Err(CliError::input(input, InputError::NoMeshes));
    }
    let rig = a.skeleton.as_deref().map(super::load).transpose()?;
    let options = BindOptions {
        method: a.method.into(),
        max_influences: a.max_influences,
        ..BindOptions::default()
    };
    let start = std::time::Instant::now();
    let (bound, report) = bind_document(&doc, rig.as_ref(), options)
        .map_err(|e| CliError::input(input, InputError::Bind(e)))?;
    let seconds = start.elapsed().as_secs_f64();
    let unbound = report.unbound_vertices();
    if unbound > 0 {
        eprintln!(
            "ossa: warning: {input}: {unbound} vertices no bone reached were bound to their nearest bone"
        );
    }
    let written = super::convert::write_document(bound, input, &a.output, &PoseArgs::default())?;
    if a.json.json {
        let json = serde_json::json!({
            "method": options.method.name(),
            "vertices": report.vertices,
            "bones": report.bones,
            "seconds": seconds,
            "unbound_vertices": unbound,
        });
        writeln!(out, "{json}")?;
    } else {
        writeln!(
            out,
            "bound {} vertices to {} bones ({}, {seconds:.3} s, {unbound} unbound); wrote {}: {written}",
            report.vertices,
            report.bones,
            options.method.name(),
            a.output.display()
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

    use serde_json::Value;

    fn run(args: &[&str]) -> Result<String, crate::CliError> {
        let args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
        let mut out = Vec::new();
        crate::run(&args, &mut std::io::empty(), &mut out)?;
        Ok(String::from_utf8(out).unwrap())
    }

    fn out_dir() -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ossa-cli-bind-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn fox() -> String {
        format!(
            "{}/../../../shared/data/gltf/Fox.glb",
            env!("CARGO_MANIFEST_DIR")
        )
    }

    #[test]
    fn fox_rebinds_to_its_own_skeleton_and_reports_json() {
        let out = out_dir().join("fox_bound.glb");
        let text = run(&["bind", &fox(), out.to_str().unwrap(), "--json"]).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["method"], "heat");
        assert_eq!(v["vertices"], 1728);
        assert_eq!(v["unbound_vertices"], 0);
        assert!(v["bones"].as_u64().unwrap() > 10, "{v}");
        assert!(v["seconds"].as_f64().unwrap() >= 0.0);
        let doc = crate::io::load_document(out.to_str().unwrap()).unwrap();
        assert!(doc.meshes[0].is_skinned());
        assert!(doc.meshes[0].influences().per_vertex() <= 4);
    }

    #[test]
    fn the_humanoid_body_as_obj_binds_to_the_humanoid() {
        let dir = out_dir();
        let obj = dir.join("body.obj");
        run(&["skin", "builtin:humanoid", "--obj", obj.to_str().unwrap()]).unwrap();
        let out = dir.join("body_bound.glb");
        let (obj, out) = (obj.to_str().unwrap(), out.to_str().unwrap());
        let args = [
            "bind",
            obj,
            out,
            "--skeleton",
            "builtin:humanoid",
            "--method",
            "envelope",
        ];
        let text = run(&[&args[..], &["--max-influences", "2", "--json"]].concat()).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["method"], "envelope");
        let doc = crate::io::load_document(out).unwrap();
        let rig = crate::io::load_document("builtin:humanoid").unwrap();
        assert_eq!(doc.skeleton.len(), rig.skeleton.len());
        assert!(!doc.meshes.is_empty());
        assert!(
            doc.meshes
                .iter()
                .all(|m| m.is_skinned() && m.influences().per_vertex() <= 2)
        );
    }

    #[test]
    fn bad_flags_are_usage_errors_and_a_file_without_meshes_an_input_error() {
        let out = out_dir().join("x.glb");
        let (out, fox) = (out.to_str().unwrap(), fox());
        for args in [
            vec!["bind", &fox, out, "--method", "paint"],
            vec!["bind", &fox, out, "--max-influences", "0"],
            vec!["bind", &fox],
        ] {
            let e = run(&args).unwrap_err();
            assert!(matches!(e, crate::CliError::Usage(_)), "{args:?}: {e}");
            assert_eq!(e.exit_code(), 2);
        }
        let e = run(&["bind", "builtin:arm", out]).unwrap_err();
        assert!(e.to_string().contains("no meshes"), "{e}");
    }
}
