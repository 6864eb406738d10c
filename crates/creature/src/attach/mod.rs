//! Limb placement (thesis 4.2): where legs, arms, wings and fins go on a built body.
//!
//! Each algorithm works on [`Station`]s — the inner spine bones with their sockets, seen from
//! the ground — so it can be tested on constructed bodies as well as generated ones.

pub mod flying;
pub mod swimming;
pub mod walking;

/// An inner spine bone as limb placement sees it (body space, metres before scaling).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// Spine index of the bone (0 is the front-most).
    pub spine_index: usize,
    /// `z` of its side sockets.
    pub z: f32,
    /// Hip width: distance between its left and right sockets.
    pub width: f32,
    /// Height of its side sockets above the ground.
    pub height: f32,
    /// `x` of its left socket (the right one is mirrored).
    pub hip_x: f32,
}

/// Picks an item from `items` by a gene in `[0, 1)`.
#[must_use]
pub fn pick<T: Copy>(items: &[T], gene: f32) -> Option<T> {
    if items.is_empty() {
        return None;
    }
    let i = ((gene.clamp(0.0, 1.0) * items.len() as f32) as usize).min(items.len() - 1);
    Some(items[i])
}

/// Whether the ranges `[a.0, a.1]` and `[b.0, b.1]` overlap.
#[must_use]
pub fn overlaps(a: (f32, f32), b: (f32, f32)) -> bool {
    a.0 < b.1 && b.0 < a.1
}
