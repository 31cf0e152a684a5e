//! The pure model: rotations, skeletons, joints, generalized coordinates, FK, Jacobians, IK,
//! skinning and animation. Nothing here depends on a UI crate.

pub mod rotation;
pub mod dofs;
pub mod fk;
pub mod jacobian;
pub mod joint;
pub mod skeleton;
pub mod rigs;
pub mod document;
pub mod edit;
pub mod mesh;
pub mod skinning;
pub mod imported_animation;
pub mod ik;
pub mod body;
pub mod animation;
pub mod random;
