#![doc = include_str!("../README.md")]

pub mod animation;
pub mod bind;
pub mod body;
pub mod clock;
pub mod document;
pub mod dofs;
pub mod edit;
pub mod fk;
pub mod ik;
pub mod jacobian;
pub mod joint;
pub mod lesson;
pub mod mesh;
pub mod posing;
pub mod retarget;

pub mod mocap;
pub mod parallel;
pub mod plant_track;
pub mod random;
pub mod rigs;
pub mod rotation;
pub mod skeleton;
pub mod skinning;
pub mod space;
