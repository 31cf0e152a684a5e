//! The undo history's budget: estimates of the heap memory of what a snapshot holds.

use crate::animation::Clip;
use crate::animation::imported::ImportedAnimation;
use crate::document::Document;
use crate::mesh::SkinnedMesh;
use crate::skeleton::Skeleton;

/// An estimate of the heap memory of a skeleton (bones, names, rest values, layout, name index).
pub(super) fn skeleton_bytes(skeleton: &Skeleton) -> usize {
    let per_bone: usize = skeleton
        .bones()
        .iter()
        .map(|b| std::mem::size_of_val(b) + 2 * b.name.len() + b.rest.len() * 8 + 64)
        .sum();
    let per_dof = skeleton
        .layout()
        .dofs()
        .iter()
        .map(|d| std::mem::size_of_val(d) + d.name.len())
        .sum::<usize>();
    per_bone + per_dof
}

/// An estimate of the heap memory of a document, meshes and imported animations included.
/// Whoever adds a large field to [`Document`] adds its size here, so that the undo history stays
/// within its budget.
pub(super) fn document_bytes(doc: &Document) -> usize {
    std::mem::size_of::<Document>()
        + doc.name.len()
        + skeleton_bytes(&doc.skeleton)
        + doc.pose.len() * 8
        + doc.pins.len() * 8
        + doc.clip.as_ref().map_or(0, Clip::heap_bytes)
        + plant_track_bytes(&doc.plant_track)
        + doc
            .meshes
            .iter()
            .map(SkinnedMesh::heap_bytes)
            .sum::<usize>()
        + doc
            .animations
            .iter()
            .map(ImportedAnimation::heap_bytes)
            .sum::<usize>()
        + doc.warnings.iter().map(String::len).sum::<usize>()
}

/// An estimate of the heap memory a plant track holds.
pub(super) fn plant_track_bytes(track: &crate::plant_track::PlantTrack) -> usize {
    track.plants.len() * std::mem::size_of::<crate::mocap::Plant>()
        + track
            .feet
            .iter()
            .map(|f| std::mem::size_of_val(f) + f.name.len())
            .sum::<usize>()
        + track.original.as_ref().map_or(0, Clip::heap_bytes)
}
