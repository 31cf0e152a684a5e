//! The pose a subcommand evaluates, as `--anim/--time/--frame/--pose` ([`PoseArgs`]) select it.

use crate::error::{CliError, InputError};
use crate::model::animation::imported::find_animation;
use crate::model::document::Document;
use crate::options::PoseArgs;

/// Sets the bone scales the imported animation `--anim` drives at `--time` into `doc`'s
/// skeleton (scale is not a coordinate of q, so [`posed`] cannot carry it). `file` names the
/// document in errors.
pub fn apply_animated_scale(doc: &mut Document, file: &str, a: &PoseArgs) -> Result<(), CliError> {
    let Some(spec) = a.anim.as_deref() else {
        return Ok(());
    };
    let Some(i) = find_animation(&doc.animations, spec) else {
        return Ok(());
    };
    let time = a.time.unwrap_or(0.0);
    if let Some(scales) = doc.animations[i].sample_scales(&doc.skeleton, time) {
        doc.skeleton = doc.skeleton.with_scales(&scales).map_err(|source| {
            CliError::input(
                file,
                InputError::AnimatedScale {
                    anim: spec.to_string(),
                    time,
                    source,
                },
            )
        })?;
    }
    Ok(())
}

/// The names of every animation of `doc`: its imported ones, then its own clip.
pub(crate) fn animation_names(doc: &Document) -> Vec<String> {
    let mut names: Vec<String> = doc.animations.iter().map(|x| x.name.clone()).collect();
    names.extend(doc.clip.as_ref().map(|c| c.name.clone()));
    names
}

/// The pose q that `--pose` (and, where the file has animations, `--anim/--time/--frame`)
/// select; `file` names the document in errors.
pub fn posed(doc: &Document, file: &str, a: &PoseArgs) -> Result<Vec<f64>, CliError> {
    let mut q = doc.pose.clone();
    let time = a.time.unwrap_or(0.0);
    if let Some(spec) = a.anim.as_deref() {
        let imported = find_animation(&doc.animations, spec);
        let own_clip = doc
            .clip
            .as_ref()
            .filter(|c| imported.is_none() && (c.name == spec || spec.trim() == "0"));
        match (own_clip, imported) {
            (Some(clip), _) => clip.sample_into(time, &mut q),
            (None, Some(found)) => doc.animations[found].sample_into(&doc.skeleton, time, &mut q),
            (None, None) => {
                let available = doc.animations.iter().map(|x| x.name.clone()).collect();
                let spec = spec.to_string();
                return Err(CliError::input(
                    file,
                    InputError::NoAnimation { spec, available },
                ));
            }
        }
    }
    if let Some(frame) = a.frame {
        let clip = doc
            .clip
            .as_ref()
            .ok_or_else(|| CliError::input(file, InputError::NoFrames))?;
        let frames = (clip.duration * clip.frame_rate).round() as i64 + 1;
        if !(0..frames).contains(&frame) {
            let last = frames - 1;
            return Err(CliError::input(
                file,
                InputError::FrameOutOfRange { frame, last },
            ));
        }
        clip.sample_into(clip.time_of_frame(frame), &mut q);
    }
    if let Some(path) = &a.pose {
        let shown = path.display();
        let text = std::fs::read_to_string(path)
            .map_err(|e| CliError::input(&shown, InputError::Unreadable(e)))?;
        crate::io::pose::apply_text(&doc.skeleton, &text, &mut q)
            .map_err(|e| CliError::input(&shown, InputError::Pose(e)))?;
    }
    refuse_not_finite(doc, file, &q)?;
    Ok(q)
}

/// An input error naming the coordinate whose value makes the pose's FK not finite (so that no
/// output holds `null` where a number belongs).
fn refuse_not_finite(doc: &Document, file: &str, q: &[f64]) -> Result<(), CliError> {
    let Some(found) = crate::model::fk::first_not_finite(&doc.skeleton, q) else {
        return Ok(());
    };
    let bone = doc.skeleton.bones()[found.bone].name.clone();
    let error = match found.dof {
        Some(d) => InputError::NotFiniteCoordinate {
            coordinate: doc.skeleton.layout().dofs()[d].name.clone(),
            value: q[d],
            bone,
        },
        None => InputError::NotFiniteBone { bone },
    };
    Err(CliError::input(file, error))
}
