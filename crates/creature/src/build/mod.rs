//! The build: the body pipeline of thesis 4.1–4.2 as one pure function of the genome, in
//! stages, each a module with explicit inputs and outputs, called in order by `build_valid`:
//!
//! 1. `body`: blend the base bodies, deform them on the FFD lattice, centre the body, rig
//!    the straight spine, find the sockets and skin the vertices (4.1.1–4.1.3);
//! 2. `head` (its plan): the head's size from the body, and its colours;
//! 3. `bend`: bend the neck and tail and bake the bent pose (4.1.4), starting the assembly
//!    the next stages add parts to;
//! 4. the head (`head`) and the back, neck and tail accessories (`accessories`) of a
//!    walker, before its legs: their weight moves the centre of mass the legs are placed
//!    under;
//! 5. `limbs`: legs, arms, wings and fins (4.2, through [`crate::attach`] and
//!    `crate::assemble`), from the ride height `place` sets;
//! 6. the head and accessories of a flyer, after its wings and legs so that they can move
//!    clear of them; a walker's toes, claws or hooves; a swimmer's head, fins and sword;
//! 7. `paint`: subdivide the body and colour the faces;
//! 8. `place`: scale and lift onto the ground;
//! 9. `motion`: gaits and speed, a swimmer's or a flyer's rig, the joints' motions.
//!
//! `crate::assemble::Assembly` carries the growing mesh, skeleton, parts and limbs from the
//! bend to the placing; every stage works in body space (the root at the origin, the ground
//! at `y = -ride`) until `place` scales and lifts it.

use crate::attach::walking::Fixes;
use crate::creature::Creature;
use crate::genome::{Genome, GenomeError, Kind};

mod accessories;
mod bend;
mod body;
mod head;
mod limbs;
mod motion;
mod paint;
mod place;

/// Forward speed of a creature of scale 1 and speed factor 1, metres per second.
/// A creature's speed is `BASE_SPEED × scale × speed_factor`, for walkers at most their
/// cruising speed (Froude number [`crate::anim::gait::CRUISE_FR`]), 80% of their legs' top
/// speed and their fastest comfortable speed over [`RUN_OVER_CRUISE`].
pub const BASE_SPEED: f32 = 1.0;

/// A walker cruises at most at its fastest comfortable speed over this, so its `run` clip is
/// a run of its own.
pub const RUN_OVER_CRUISE: f32 = 1.3;

/// Largest total bend of the neck or the tail; each bone may bend `2 × MAX_CHAIN_BEND / bones`.
pub const MAX_CHAIN_BEND_DEG: f32 = 100.0;

/// The furthest a neck bends down, as a fraction of the per-bone limit (the genome's
/// `neck_bend` below `-NECK_DOWN` acts as `-NECK_DOWN`).
pub const NECK_DOWN: f32 = 0.35;

/// Gap between belly and ground at `ride_height = 0` and `1`, in body lengths.
#[must_use]
pub fn clearance_range(kind: Kind) -> (f32, f32) {
    match kind {
        Kind::Walking => (0.08, 0.45),
        Kind::Flying => (0.5, 1.2),
        Kind::Swimming => (0.3, 0.8),
    }
}

/// Builds the creature a genome describes, after checking the genome.
pub fn try_build(genome: &Genome) -> Result<Creature, GenomeError> {
    genome.validate()?;
    Ok(build_valid(genome, Fixes::default()))
}

/// Builds the creature a genome describes.
///
/// # Panics
/// If the genome is invalid (see [`Genome::validate`]); use [`try_build`] for genomes that
/// come from users or files.
#[must_use]
pub fn build(genome: &Genome) -> Creature {
    match try_build(genome) {
        Ok(c) => c,
        Err(e) => panic!("invalid genome: {e}"),
    }
}

/// Builds with some of the fixes to the thesis' limb placement turned off, to reproduce its
/// failures (for regression tests and comparisons). [`build`] applies them all.
pub fn try_build_with(genome: &Genome, fixes: Fixes) -> Result<Creature, GenomeError> {
    genome.validate()?;
    Ok(build_valid(genome, fixes))
}

/// The stages in order (see the module's documentation), for a valid genome.
fn build_valid(g: &Genome, fixes: Fixes) -> Creature {
    let kind = g.kind;
    // 4.1.1–4.1.3: the straight body, rigged and skinned; the head's size from it; 4.1.4: the
    // neck and tail bent, and the assembly started with the bent body.
    let (body, skin) = body::shape(g);
    let plan = head::plan(g, &body);
    let (mut asm, sockets) = bend::neck_and_tail(g, &body, skin, &plan);

    // A walker's head and accessories go on before its legs (their weight moves the centre
    // of mass the legs are placed under); a flyer's after its wings and legs, so that they
    // can move clear of them.
    let mut grown = head::Grown::default();
    if kind == Kind::Walking {
        grown = head::grow(&mut asm, g, &body, &sockets, &plan);
        accessories::grow(&mut asm, g, body.length, grown.info.as_ref());
    }
    // The belly's gap over the ground, then 4.2: the limbs, placed from it.
    let mut ride = place::ride_height(g, &body, &asm);
    let placement = limbs::attach(&mut asm, g, &body, &sockets, ride, fixes);
    if kind == Kind::Flying {
        grown = head::grow(&mut asm, g, &body, &sockets, &plan);
        accessories::grow(&mut asm, g, body.length, grown.info.as_ref());
        // Pieces of accessories that a wing's sweep or a hanging leg's swing would strike
        // come off.
        accessories::strike(&mut asm, body.length);
    }
    // Toes, claws or hooves on a walker's standing legs.
    if kind == Kind::Walking {
        accessories::feet(&mut asm, g, ride, body.length);
    }
    // A fish head goes on the body's front once the fins that could hide its eyes are on.
    if kind == Kind::Swimming {
        grown.eyes = head::grow_fish(&mut asm, g, &body, &plan.colours);
    }
    // Hanging legs and fins may reach lower than the body: lift the creature over them.
    if kind != Kind::Walking {
        ride = place::over_hanging_limbs(&asm, ride, body.length);
    }

    // Paint, scale and place on the ground, and the motion data last.
    let face_colors = paint::faces(&mut asm, g, &body.positions);
    let placed = place::on_ground(asm, sockets, placement, g.scale, ride);
    let (speed, motion) = motion::gaits(g, &placed, body.length * g.scale);
    motion::rigs(placed.creature(g, &body, grown, face_colors, speed, motion))
}
