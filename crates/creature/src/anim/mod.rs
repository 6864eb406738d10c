//! Procedural animation building blocks. So far: analytic two-bone IK, shared by the rest
//! pose of every leg and arm.

pub mod ik;
