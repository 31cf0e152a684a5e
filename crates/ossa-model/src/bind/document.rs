//! Binding every mesh of a document (`ossa bind`, the editor's "bind with automatic weights"):
//! the meshes as they stand at the document's rest pose are bound to the document's own skeleton,
//! or to another rig's skeleton at its rest pose.

use super::{BindError, BindOptions, BindTarget, deform_bones, rebind};
use crate::document::Document;
use crate::fk;

/// What a document bind did.
#[derive(Clone, Debug, PartialEq)]
pub struct BindReport {
    /// The options used.
    pub options: BindOptions,
    /// Vertices bound (all meshes).
    pub vertices: usize,
    /// Bones that may take weight.
    pub bones: usize,
    /// Vertices no bone reached, per mesh (bound to their nearest bone).
    pub unbound: Vec<Vec<usize>>,
}

impl BindReport {
    /// Unbound vertices over all meshes.
    pub fn unbound_vertices(&self) -> usize {
        self.unbound.iter().map(Vec::len).sum()
    }
}

/// `doc` with every mesh rebound to `rig`'s skeleton (the rig's document, its animations and
/// clip, with `doc`'s meshes) or, without a rig, to its own. The weight-taking bones are
/// [`deform_bones`] of the target; existing weights are replaced. The result's meshes are its
/// own (no `mesh_source`: they no longer match the file they came from).
pub fn bind_document(
    doc: &Document,
    rig: Option<&Document>,
    options: BindOptions,
) -> Result<(Document, BindReport), BindError> {
    let source_world = fk::world_transforms(&doc.skeleton, &doc.skeleton.rest_pose());
    let target_doc = rig.unwrap_or(doc);
    let target_world = fk::world_transforms(&target_doc.skeleton, &target_doc.skeleton.rest_pose());
    let bones = deform_bones(target_doc);
    let target = BindTarget {
        skeleton: &target_doc.skeleton,
        world_from_bone: &target_world,
        bones: &bones,
    };
    let mut report = BindReport {
        options,
        vertices: 0,
        bones: bones.len(),
        unbound: Vec::new(),
    };
    let mut meshes = Vec::with_capacity(doc.meshes.len());
    for mesh in &doc.meshes {
        let rebound = rebind(mesh, &source_world, &target, options)?;
        report.vertices += mesh.vertex_count();
        report.unbound.push(rebound.unbound);
        meshes.push(rebound.mesh);
    }
    let mut out = target_doc.clone();
    out.meshes = meshes;
    out.mesh_source = None;
    Ok((out, report))
}
