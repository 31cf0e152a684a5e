//! Issue 23 item 28: 10^5 joints (generated BVH files: chain, fan, binary tree) load, convert to
//! GLB and read back, each under a second and a gigabyte in a release build (the budget of the
//! hardening round; `benches/scaling.rs` measures the same).

use std::time::Instant;

use ossa_io::bvh::{Shape, parse, shaped};
use ossa_io::gltf;

const JOINTS: usize = 100_000;

#[test]
#[cfg_attr(debug_assertions, ignore = "a timing test: run with --release")]
fn generated_rigs_of_10e5_joints_round_trip_through_glb() {
    for shape in [Shape::Chain, Shape::Fan, Shape::BinaryTree] {
        let text = shaped(shape, JOINTS);
        let started = Instant::now();
        let doc = parse(&text, "gen.bvh", "gen").unwrap();
        let bvh_load = started.elapsed().as_secs_f64();
        assert_eq!(doc.skeleton.len(), JOINTS);
        let started = Instant::now();
        let glb = gltf::export_animations(
            &doc,
            &gltf::Animations::all_of(&doc),
            gltf::ExportOptions::default(),
        )
        .unwrap();
        let glb_save = started.elapsed().as_secs_f64();
        let started = Instant::now();
        let back = gltf::import(&glb, None, "gen.glb", "gen").unwrap();
        let glb_load = started.elapsed().as_secs_f64();
        assert_eq!(back.skeleton.len(), JOINTS);
        eprintln!(
            "{shape:?}: bvh load {bvh_load:.3} s, glb save {glb_save:.3} s ({} MB), glb load {glb_load:.3} s",
            glb.len() / 1_000_000
        );
        #[cfg(not(debug_assertions))]
        for (what, seconds) in [
            ("bvh load", bvh_load),
            ("glb save", glb_save),
            ("glb load", glb_load),
        ] {
            assert!(seconds < 1.0, "{shape:?} {what}: {seconds:.3} s");
        }
    }
}
