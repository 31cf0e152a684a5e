//! What the glTF importer accepts is exported (GLB and .gltf) and imported again.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ossa_io::gltf::{ExportOptions, export, import};

fuzz_target!(|data: &[u8]| {
    let Ok(doc) = import(data, None, "fuzz.glb", "fuzz") else {
        return;
    };
    for binary in [true, false] {
        let options = ExportOptions {
            scale: 1.0,
            binary,
        };
        if let Ok(bytes) = export(&doc, doc.clip.as_ref(), options) {
            if let Err(e) = import(&bytes, None, "exported.glb", "exported") {
                panic!("an exported file does not import again: {e}");
            }
        }
    }
});
