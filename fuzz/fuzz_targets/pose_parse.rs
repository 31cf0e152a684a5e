//! Pose file text applied to the humanoid: an error, or a pose whose FK is finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ossa_model::rigs::Rig;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let skeleton = Rig::Humanoid.skeleton();
    let mut q = skeleton.rest_pose();
    if ossa_io::pose::apply_text(&skeleton, text, &mut q).is_ok() {
        assert!(q.iter().all(|v| v.is_finite()), "an accepted pose is finite");
    }
});
