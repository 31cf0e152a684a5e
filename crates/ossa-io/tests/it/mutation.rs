//! Bounded-time mutation testing on stable (issue 15): a fixed-seed byte mutator turns the real
//! files (`../shared/data`) and the built-in projects into a few thousand broken inputs; every
//! reader must return a document or an error — never panic — and what it accepts must write
//! and read back. The inputs fuzzing (or a reproducer by hand) found are kept in
//! `tests/fuzz_regressions/` and checked the same way.
#![allow(clippy::unwrap_used)] // test code: unwrap is an assertion

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use ossa_io as io;

/// The reader a file goes to, by its name.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Gltf,
    Bvh,
    Project,
    Pose,
}

fn format_of(path: &Path) -> Option<Format> {
    let name = path.file_name()?.to_str()?;
    Some(match io::extension_of(path).as_str() {
        "gltf" | "glb" => Format::Gltf,
        "bvh" => Format::Bvh,
        "ossa" => Format::Project,
        "json" if name.ends_with(".pose.json") => Format::Pose,
        _ => return None,
    })
}

/// Reads `bytes` as `format` and, when accepted, writes and re-reads it. Panics on a bug.
fn exercise(format: Format, bytes: &[u8]) {
    match format {
        Format::Gltf => {
            if let Ok(doc) = io::gltf::import(bytes, None, "mutant.glb", "mutant") {
                let out = io::gltf::export(&doc, doc.clip.as_ref(), Default::default());
                if let Ok(out) = out {
                    let again = io::gltf::import(&out, None, "again.glb", "again");
                    assert!(again.is_ok(), "exported file refused: {:?}", again.err());
                }
            }
        }
        Format::Bvh => {
            let text = String::from_utf8_lossy(bytes);
            if let Ok(doc) = io::bvh::parse(&text, "mutant.bvh", "mutant") {
                let _ = io::bvh::to_bvh(&doc);
            }
        }
        Format::Project => {
            let text = String::from_utf8_lossy(bytes);
            if let Ok(doc) = io::project::parse(&text, "mutant.ossa") {
                let saved = io::project::to_string(&doc);
                let again = io::project::parse(&saved, "saved.ossa");
                assert!(again.is_ok(), "saved project refused: {:?}", again.err());
            }
        }
        Format::Pose => {
            let rig = ossa_model::rigs::humanoid();
            let mut q = rig.rest_pose();
            let text = String::from_utf8_lossy(bytes);
            if io::pose::apply_text(&rig, &text, &mut q).is_ok() {
                assert!(q.iter().all(|v| v.is_finite()));
                let _ = ossa_model::fk::first_not_finite(&rig, &q);
            }
        }
    }
}

/// xorshift64*: the same mutants on every run and machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Words that break parsers: huge, negative, non-finite, structural.
const NASTY: &[&str] = &[
    "18446744073709551615",
    "4294967295",
    "-1",
    "1e308",
    "-1e309",
    "nan",
    "0",
    "9999999",
    "{",
    "}",
    "[",
    "\"",
    "JOINT",
    "ROOT a {",
    "End Site",
    "..",
];

/// One mutant of `seed`: one to four edits (byte flips, nasty words, cuts, repeats).
fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(out.len());
        match rng.below(6) {
            0 if !out.is_empty() => out[at] ^= 1 << rng.below(8),
            1 if !out.is_empty() => out[at] = b"0123456789-.e{}[]\",:"[rng.below(20)],
            2 => {
                let word = NASTY[rng.below(NASTY.len())].as_bytes();
                // Replace the number (or word) at `at` by a nasty one.
                let end = (at..out.len())
                    .find(|&i| !out[i].is_ascii_alphanumeric() && out[i] != b'.')
                    .unwrap_or(out.len());
                out.splice(at..end, word.iter().copied());
            }
            3 => out.truncate(at),
            4 => {
                let len = rng.below(64.min(out.len() - at.min(out.len())) + 1);
                let piece: Vec<u8> = out[at..(at + len).min(out.len())].to_vec();
                for _ in 0..1 + rng.below(8) {
                    out.splice(at..at, piece.iter().copied());
                }
            }
            _ => {
                let len = rng.below(16);
                out.drain(at..(at + len).min(out.len()));
            }
        }
    }
    out
}

/// Runs `exercise` on `bytes`, turning a panic into a failure message naming `what`.
fn survives(format: Format, bytes: &[u8], what: &str) -> Result<(), String> {
    catch_unwind(AssertUnwindSafe(|| exercise(format, bytes))).map_err(|e| {
        let message = e
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| e.downcast_ref::<&str>().map(|s| (*s).to_string()))
            .unwrap_or_default();
        format!("{what}: panicked: {message}")
    })
}

/// The seed files: real files from `../shared/data` (where present) and the built-in projects.
fn seeds() -> Vec<(Format, PathBuf, Vec<u8>)> {
    let root = ossa_test_support::repo_root();
    let mut files = Vec::new();
    for dir in ["../shared/data/gltf", "../shared/data/bvh", "assets"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        let mut paths: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
        paths.sort();
        for path in paths {
            if let Some(format) = format_of(&path) {
                files.push((format, path.clone(), std::fs::read(&path).unwrap()));
            }
        }
    }
    let pose = br#"{"dofs": {"hip.tx": 0.5, "spine.x": 0.3, "hip.y": 1.0}}"#;
    files.push((Format::Pose, PathBuf::from("pose.pose.json"), pose.to_vec()));
    files
}

#[test]
fn mutated_real_files_are_read_or_refused_without_a_panic() {
    // Large files are read in full once per mutant: budget the cases by size so that a debug
    // run stays within a few seconds per seed.
    const BYTES_PER_SEED: usize = if cfg!(debug_assertions) {
        2_000_000
    } else {
        20_000_000
    };
    let started = Instant::now();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {})); // a caught panic is reported below, once
    let mut rng = Rng(0x0015_5EED_0000_0015);
    let mut failures = Vec::new();
    let mut cases = 0;
    for (format, path, bytes) in seeds() {
        let count = (BYTES_PER_SEED / bytes.len().max(1)).clamp(20, 1000);
        for k in 0..count {
            let mutant = mutate(&bytes, &mut rng);
            let what = format!("{} mutant {k}", path.display());
            if let Err(f) = survives(format, &mutant, &what) {
                failures.push(f);
            }
            cases += 1;
        }
    }
    std::panic::set_hook(previous);
    let elapsed = started.elapsed();
    eprintln!("{cases} mutants in {elapsed:?}");
    assert!(
        failures.is_empty(),
        "{} of {cases} mutants panicked:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(cases >= 2000, "only {cases} mutants");
    assert!(
        elapsed < Duration::from_secs(120),
        "{cases} mutants took {elapsed:?}"
    );
}

#[test]
fn inputs_found_by_fuzzing_are_refused_cleanly() {
    let dir = ossa_test_support::repo_path("tests/fuzz_regressions");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let Some(format) = format_of(&path) else {
            continue;
        };
        let started = Instant::now();
        // glTF files load from disk, so that their buffer URIs resolve beside them.
        let outcome = if format == Format::Gltf {
            catch_unwind(|| io::gltf::load(&path).map(|_| ()).map_err(|e| e.to_string()))
                .map_err(|_| "panicked".to_string())
                .map(|r| r.err())
        } else {
            survives(
                format,
                &std::fs::read(&path).unwrap(),
                &path.display().to_string(),
            )
            .map(|()| None)
        };
        let outcome = outcome.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if let Some(message) = outcome {
            assert!(!message.is_empty(), "{}", path.display());
        }
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "{} is slow",
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} regression files");
}
