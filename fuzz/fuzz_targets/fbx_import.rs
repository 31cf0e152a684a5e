//! FBX bytes (binary or ASCII) → document through ufbx; an accepted document is posed by each
//! animation, skinned, and converted to glTF's space and exported, so every value the importer
//! made is used. Seed corpus: `../shared/data/fbx/*.fbx`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(doc) = ossa_io::fbx::import(data, "fuzz.fbx", "fuzz") else {
        return;
    };
    let mut skinner = ossa_model::skinning::Skinner::new();
    for animation in &doc.animations {
        let q = animation.sample(&doc.skeleton, animation.duration() * 0.5);
        let world = ossa_model::fk::world_transforms(&doc.skeleton, &q);
        for mesh in &doc.meshes {
            let _ = skinner.update_mesh(mesh, &world);
        }
    }
    let _ = ossa_io::export_bytes(&doc, "fuzz.glb");
});
