//! # creature
//!
//! Procedural creatures for games: a seeded [`Genome`] becomes a [`Creature`] (body mesh,
//! skeleton, skin weights, sockets, limbs, motion figures) in well under a millisecond, and an
//! [`Animator`] walks, flies or swims it procedurally on any [`Ground`].
//!
//! ## Data flow
//! ```text
//! seed (u64) + Kind ──Genome::sample──▶ Genome    (all randomness ends here; serde JSON)
//! Genome ──build (pure)──▶ Creature               (mesh, skeleton, sockets, limbs, motion figures)
//! Creature + Ground + Control ──Animator::tick──▶ Pose   (fixed step; caller-owned buffer)
//! ```
//!
//! ## Conventions
//! - Units: metres, seconds, radians.
//! - Axes: right-handed, `+y` up, the creature faces `+z` (glTF's convention), `+x` is the
//!   creature's left. The ground is `y = 0`; the `root` joint stands on it under the body centre.
//! - Joint names use letters, digits and `_` only: `root`, `spine_00`, `neck_00`, `tail_00`,
//!   `head`; sockets `socket_05_L`, `socket_05_R`, `socket_05_top`, numbered by spine bone from
//!   the front, parented to that bone.
//! - Determinism: the same kind, seed and crate version give the same creature, bit for bit.
//!
//! ## Example
//! ```
//! use creature::{Genome, Kind};
//!
//! let genome = Genome::sample(Kind::Walking, 42);
//! let c = creature::try_build(&genome).expect("sampled genomes are valid");
//! assert!(c.mesh.positions.iter().all(|p| p.y >= 0.0)); // nothing below the ground
//! assert_eq!(c.skeleton.names[0], "root");
//! // Round-trip the genome through JSON and rebuild the same creature.
//! let again = creature::build(&Genome::from_json(&genome.to_json()).unwrap());
//! assert_eq!(again, c);
//!
//! // Walk it forward for a second on flat ground, at any frame rate.
//! let ground = creature::Flat::default();
//! let mut anim = creature::Animator::new(&c, &ground);
//! let mut pose = creature::Pose::rest(&c);
//! for _ in 0..30 {
//!     anim.advance(&c, &ground, creature::Control { forward: c.speed, turn: 0.0 }, 1.0 / 30.0, &mut pose);
//! }
//! assert_eq!(anim.ticks(), 60);
//! assert!(anim.position.z > 0.0);
//! ```

pub mod accessories;
pub mod anim;
mod assemble;
pub mod attach;
pub mod body;
pub mod build;
pub mod clash;
pub mod creature;
pub mod fish;
pub mod gene_spec;
pub mod genes;
pub mod genome;
pub mod geometry;
pub mod ground;
pub mod head;
mod kind;
pub mod limb_genes;
pub mod paint;
pub mod parts;
pub mod quality;
pub mod rig;
pub mod text;
pub mod variety;

/// A small deterministic stream of numbers in `[0, 1)` for unit tests (xorshift64 from
/// `seed`, 24 bits a number).
#[cfg(test)]
pub(crate) fn test_stream(mut seed: u64) -> impl FnMut() -> f32 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    }
}

pub use anim::{Animator, AnimatorBatch, Control, Pose};
pub use body::BaseBody;
pub use build::{build, try_build};
pub use creature::{Corner, Creature, Eye, HeadInfo, Limb, LimbKind, Mesh, Motion, Part, PartKind, Style};
pub use genes::{GeneKind, GeneRange, GeneValue, range_table};
pub use genome::{Genome, GenomeError, Kind, Palette};
pub use ground::{Flat, Ground, HeightField};
pub use head::HeadGenes;
pub use limb_genes::{Knee, Limbs, WingStyle};
pub use paint::PaintGenes;
pub use rig::autorig::{Side, Socket};
pub use rig::{Skeleton, Transform};
