//! BVH (Biovision hierarchy), read ([`load`], [`parse`]) and written ([`save`], [`to_bvh`]).
//!
//! Import: HIERARCHY becomes the skeleton: a joint with position channels becomes a free joint
//! (translation = OFFSET + channel values, or the channel values alone: at frame 0, over the
//! joints with position channels, the channels replace the OFFSETs when Σ|c − o| < Σ|c| — see
//! [`PositionChannels::detect`](ossa_model::document::PositionChannels::detect) — unless the
//! caller says which; the document's `bvh_positions` records it), one with three rotation channels a ball joint on the
//! Euler chart of the file's channel order (`Zrotation Xrotation Yrotation` is intrinsic ZXY:
//! R = Rz·Rx·Ry), one rotation channel a hinge, none a fixed joint; an End Site gives the bone
//! its tail and makes it an end effector. MOTION becomes a clip with a linear key per channel and
//! frame (frame k at k / frame rate seconds; degrees become radians). Broken or truncated files
//! are refused with a message naming the line.
//!
//! Export: the skeleton as HIERARCHY, the clip (or, without one, the current pose) as MOTION
//! sampled once per frame at the clip's frame rate. Every bone gets three rotation channels
//! holding its whole local rotation (pre-rotation · joint rotation) as Euler angles in degrees —
//! the bone's own order when its ball is on an intrinsic Tait–Bryan chart, else `Z X Y` — chosen
//! nearest to the previous frame so that curves do not jump by 360°. The root and every joint
//! that translates (free, slider) also get position channels (translation − OFFSET, or the
//! translation itself when the document's BVH file had its channels replace the OFFSETs). Leaves end in an End Site at their tail; several roots are several ROOT
//! blocks; whitespace in names becomes `_`. BVH has no scale: a scaled bone is refused with a
//! message naming it.

mod error;
mod export;
mod hierarchy;
mod import;
mod synthetic;
mod tokens;

pub use error::ParseError;
pub use export::{ExportError, SCALE_TOLERANCE, check, frames, save, scale_off, to_bvh};
pub use import::{load, load_with, parse, parse_document, parse_with};
pub use synthetic::fan;
