//! Project file text → document, and the document back to project text when it is accepted.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(doc) = ossa_io::project::parse(text, "fuzz.ossa") {
        let saved = ossa_io::project::to_string(&doc);
        assert!(
            ossa_io::project::parse(&saved, "saved.ossa").is_ok(),
            "a saved project reopens"
        );
    }
});
