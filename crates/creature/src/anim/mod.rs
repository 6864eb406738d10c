//! Procedural animation (thesis 4.3), engine-agnostic: given a creature, a
//! [`Ground`](crate::ground::Ground) and a [`Control`] input, an [`Animator`] advances the
//! creature's root motion and writes a [`Pose`] on a fixed time step.
//!
//! - Walkers follow a gait ([`gait`]: per-foot phase and duty factor on a shared clock,
//!   picked by the Froude number from the leg layout); stance feet stay where they landed
//!   (ray cast), swing feet arc to a target predicted for their next mid-stance ([`feet`]);
//!   each leg is solved with two-bone IK, roll their hips over the lifted foot, breathe, and bend
//!   neck and tail into turns.
//! - Flyers ([`fly`]) flap at Pennycuick's wingbeat frequency for their size and cruise at
//!   the speed their wing loading gives, the stroke sized for a Strouhal number of 0.3
//!   (buzzing wings beat fast and rigid), bob in the air, bank into turns, pitch with climb,
//!   trail a damped tail, and let their legs hang by IK towards damped targets.
//! - Swimmers ([`swim`]) send a travelling wave from head to tail (anguilliform,
//!   carangiform or thunniform from their shape), its frequency and amplitude from speed and
//!   size for a Strouhal number of 0.27–0.36 at cruise; fins lag through damped bones,
//!   pectorals scull when hovering, and turns bend the body into a C.

pub mod animator;
pub mod batch;
pub mod clock;
pub mod damped;
pub mod feet;
pub mod fly;
pub mod gait;
pub mod ik;
mod legs;
mod pass;
pub mod rig;
pub mod root;
pub mod swim;

pub use animator::{Animator, Control, DEFAULT_STEP, Pose};
pub use batch::{AnimatorBatch, Instance, Run};
