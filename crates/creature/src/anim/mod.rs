//! Procedural animation (thesis 4.3), engine-agnostic: given a creature, a
//! [`Ground`](crate::ground::Ground) and a [`Control`] input, an [`Animator`] advances the
//! creature's root motion and writes a [`Pose`] on a fixed time step.
//!
//! - Walkers place their feet by ray casts, step when a foot falls too far behind its rest
//!   point and the feet it waits on are planted (diagonal gaits for rows of similar legs),
//!   solve each leg with two-bone IK, roll their hips over the lifted foot, breathe, and bend
//!   neck and tail into turns.
//! - Flyers flap (buzzing wings fast, flapping wings slower and bending through damped
//!   bones), bob in the air, trail a damped tail, and let their legs hang by IK towards
//!   damped targets.
//! - Swimmers sway their head and let a damped chain carry the ripple to the tail and fins.

pub mod animator;
pub mod damped;
pub mod gait;
pub mod ik;

pub use animator::{Animator, Control, DEFAULT_STEP, Pose};
