//! Procedural animation (thesis 4.3), engine-agnostic: given a creature, a
//! [`Ground`](crate::ground::Ground) and a [`Control`] input, an [`Animator`] advances the
//! creature's root motion and writes a [`Pose`] on a fixed time step.
//!
//! - Walkers follow a gait ([`gait`]: per-foot phase and duty factor on a shared clock,
//!   picked by the Froude number from the leg layout); stance feet stay where they landed
//!   (ray cast), swing feet arc to a target predicted for their next mid-stance ([`feet`]);
//!   each leg is solved with two-bone IK, roll their hips over the lifted foot, breathe, and bend
//!   neck and tail into turns.
//! - Flyers flap (buzzing wings fast, flapping wings slower and bending through damped
//!   bones), bob in the air, trail a damped tail, and let their legs hang by IK towards
//!   damped targets.
//! - Swimmers sway their head and let a damped chain carry the ripple to the tail and fins.

pub mod animator;
pub mod clock;
pub mod damped;
pub mod feet;
pub mod gait;
pub mod ik;

pub use animator::{Animator, Control, DEFAULT_STEP, Pose};
