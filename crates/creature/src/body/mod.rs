//! The body (thesis 4.1): base bodies and their blend, free-form deformation, the head.

pub mod base;
pub mod ffd;
pub mod head;

pub use base::BaseBody;
