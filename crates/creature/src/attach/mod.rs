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

/// Least fraction of the way from root to tip at which a two-bone limb's knee may project on
/// the root–tip line: a smaller one would fold the upper bone back behind the root.
pub const MIN_KNEE_ALONG: f32 = 0.1;

/// The upper bone's share of a two-bone limb whose tip rests `reach` of its full length from
/// its root, moved as little as possible (and not at all when it already fits) so that the
/// knee projects on the root–tip line between `lo` and `hi` of the way to the tip: the limb
/// then neither folds back through itself past its tip (`hi ≤ 1`) nor behind its root.
///
/// With bones `u` and `1 - u` and the tip at `r`, the knee projects at
/// `(2u - 1 + r²) / (2r²)` of the way, which grows with `u`. Where `lo > hi` the lower bound
/// wins.
#[must_use]
pub fn unfolded_share(share: f32, reach: f32, lo: f32, hi: f32) -> f32 {
    let r2 = reach * reach;
    let at = |t: f32| 0.5 * (1.0 - r2 + 2.0 * r2 * t);
    share.min(at(hi)).max(at(lo))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn unfolded_share_keeps_fitting_shares_and_moves_the_others_into_range() {
        // Sampled legs (upper 0.4–0.6, reach 0.72–0.92) fit: unchanged, bit for bit.
        for (u, r) in [(0.5f32, 0.8f32), (0.4, 0.72), (0.6, 0.72), (0.6, 0.92)] {
            assert_eq!(unfolded_share(u, r, MIN_KNEE_ALONG, 0.9).to_bits(), u.to_bits());
        }
        for u in [0.3, 0.4, 0.5, 0.6, 0.7] {
            for r in [0.3, 0.6, 0.8, 0.95] {
                let s = unfolded_share(u, r, MIN_KNEE_ALONG, 0.9);
                // Where the solver puts the knee of that chain, as a share of the way down.
                let (knee, tip) = crate::anim::ik::solve(Vec3::ZERO, Vec3::new(0.0, -r, 0.0), s, 1.0 - s, Vec3::Z);
                let t = -knee.y / r;
                assert!(
                    (MIN_KNEE_ALONG - 1e-4..=0.9 + 1e-4).contains(&t),
                    "upper {u} reach {r}: share {s}, knee at {t}"
                );
                assert!(tip.distance(Vec3::new(0.0, -r, 0.0)) < 1e-4, "the foot still lands");
            }
        }
    }
}
