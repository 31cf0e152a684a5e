//! glTF skins → [`Skin`]s: joints resolved to bones, inverse bind matrices read and checked.

use glam::{Affine3A, Mat4, Vec4};
use gltf::json::Root;
use gltf::json::accessor::{ComponentType, Type};

use super::accessor::Reader;
use super::error::ImportError;
use super::nodes::SceneGraph;
use ossa_model::mesh::Skin;

/// The skins, resolved against the skeleton (`None` where a joint is outside the scene).
pub(super) fn import(
    root: &Root,
    reader: &Reader,
    graph: &SceneGraph,
    warnings: &mut Vec<String>,
) -> Result<Vec<Option<Skin>>, ImportError> {
    let mut out = Vec::with_capacity(root.skins.len());
    for (s, skin) in root.skins.iter().enumerate() {
        let mut bones = Vec::with_capacity(skin.joints.len());
        for j in &skin.joints {
            let node = j.value();
            if node >= root.nodes.len() {
                return Err(ImportError::broken(format!(
                    "skin {s}: joint node {node} does not exist (the file has {} nodes)",
                    root.nodes.len()
                )));
            }
            bones.push(graph.bone_of_node[node]);
        }
        let Some(bones) = bones.into_iter().collect::<Option<Vec<usize>>>() else {
            warnings.push(format!(
                "skin {s}: a joint is outside the default scene; its meshes are skipped"
            ));
            out.push(None);
            continue;
        };
        if bones.is_empty() {
            return Err(ImportError::broken(format!("skin {s}: has no joints")));
        }
        let bone_from_mesh = match skin.inverse_bind_matrices {
            None => vec![Affine3A::IDENTITY; bones.len()],
            Some(a) => inverse_bind_matrices(reader, s, a.value(), bones.len())?,
        };
        out.push(Some(Skin {
            bones,
            bone_from_mesh,
        }));
    }
    Ok(out)
}

/// The first `joints` matrices of accessor `accessor`, skin `skin`'s inverse bind matrices;
/// each must be finite and affine.
fn inverse_bind_matrices(
    reader: &Reader,
    skin: usize,
    accessor: usize,
    joints: usize,
) -> Result<Vec<Affine3A>, ImportError> {
    let (s, a) = (skin, accessor);
    let values = reader
        .read_as(
            a,
            "inverseBindMatrices",
            &[Type::Mat4],
            &[ComponentType::F32],
        )
        .map_err(|e| ImportError::broken(format!("skin {s}: {e}")))?;
    if values.count < joints {
        return Err(ImportError::broken(format!(
            "skin {s}: inverseBindMatrices (accessor {a}) has {} matrices for {joints} joints",
            values.count,
        )));
    }
    let mut matrices = Vec::with_capacity(joints);
    for j in 0..joints {
        let e = values.element(j);
        let cols: [f32; 16] = std::array::from_fn(|k| e[k] as f32);
        if cols.iter().any(|v| !v.is_finite()) {
            return Err(ImportError::broken(format!(
                "skin {s}: inverse bind matrix {j} (accessor {a}) is not finite"
            )));
        }
        let m = Mat4::from_cols_array(&cols);
        if !m.row(3).abs_diff_eq(Vec4::W, 1e-5) {
            return Err(ImportError::broken(format!(
                "skin {s}: inverse bind matrix {j} (accessor {a}) is not affine (last row {:?})",
                m.row(3).to_array()
            )));
        }
        matrices.push(Affine3A::from_mat4(m));
    }
    Ok(matrices)
}
