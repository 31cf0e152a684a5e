//! The pure model: rotations, skeletons, joints, generalized coordinates, FK, Jacobians, IK,
//! skinning and animation. Nothing here depends on a UI crate.

pub mod animation;
pub mod body;
pub mod document;
pub mod dofs;
pub mod edit;
pub mod fk;
pub mod ik;
pub mod imported_animation;
pub mod jacobian;
pub mod joint;
pub mod mesh;
pub mod random;
pub mod rigs;
pub mod rotation;
pub mod skeleton;
pub mod skinning;
