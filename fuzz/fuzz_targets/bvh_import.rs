//! BVH text → document, and the document back to BVH when it is accepted.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(doc) = ossa_io::bvh::parse(text, "fuzz.bvh", "fuzz") {
        let _ = ossa_io::bvh::to_bvh(&doc);
    }
});
