//! Skeleton, auto-rig, sockets and skinning (thesis 4.1.3).

pub mod autorig;
pub mod skeleton;
pub mod skin;

pub use skeleton::{Skeleton, Transform};
