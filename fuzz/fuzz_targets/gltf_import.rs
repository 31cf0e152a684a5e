//! glTF / GLB bytes → document: must be a document or an error, never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // No base directory: external buffer URIs are refused, as they must be for untrusted bytes.
    let _ = ossa_io::gltf::import(data, None, "fuzz.glb", "fuzz");
});
