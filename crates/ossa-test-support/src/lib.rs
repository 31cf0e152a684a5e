//! What ossa's tests and benchmarks share, one copy each: where the repository and the shared
//! test data are ([`repo_path`], [`shared_data`]), the one tracking allocator
//! ([`alloc::Tracking`]: allocations and the largest request, per thread) and the calling
//! thread's CPU time ([`thread_cpu_ns`]).
//!
//! A test binary that measures allocations installs the allocator itself:
//! `#[global_allocator] static GLOBAL: ossa_test_support::alloc::Tracking = ossa_test_support::alloc::Tracking;`

pub mod alloc;
pub mod gltf;

use std::path::{Path, PathBuf};

/// The repository's root folder (the one with the top-level `Cargo.toml`).
#[must_use]
pub fn repo_root() -> &'static Path {
    // This crate is `crates/ossa-test-support` of the repository.
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .and_then(Path::parent)
        .expect("ossa-test-support lies two folders below the repository root")
}

/// `rel` below the repository's root (`assets/arm.ossa`, `tests/fuzz_regressions`).
#[must_use]
pub fn repo_path(rel: &str) -> PathBuf {
    repo_root().join(rel)
}

/// The path, as text, of `rel` in the shared test data (`../shared/data/` beside the
/// repository, see its CREDITS.md): `shared_data("gltf/Fox.glb")`.
#[must_use]
pub fn shared_data(rel: &str) -> String {
    repo_root()
        .join("../shared/data")
        .join(rel)
        .display()
        .to_string()
}

/// A fresh, empty folder in the system's temporary folder for one test (`name` tells the tests
/// apart; the process id keeps parallel runs apart).
#[must_use]
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ossa-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    dir
}

/// CPU time of the calling thread in nanoseconds (`CLOCK_THREAD_CPUTIME_ID`): for benchmarks on
/// a shared machine, where wall time also counts the time other processes hold the core.
#[must_use]
pub fn thread_cpu_ns() -> u64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to fill in.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    assert!(ok, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
}
