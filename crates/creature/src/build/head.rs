//! The head: whether a head's parts clash with what is already on.

use glam::Vec3;

use crate::assemble::Assembly;
use crate::clash::Soup;
use crate::creature::PartKind;
use crate::parts::PartMesh;

/// Whether a head's parts cross the body (part 0) farther than `reach` from the neck's tip
/// `anchor` (the zone [`crate::clash`] allows the head), or any other part already on, by more
/// than a quarter of [`crate::quality::PARTS_TOLERANCE`].
pub(super) fn head_clashes(
    asm: &Assembly,
    head: &[(String, PartKind, PartMesh)],
    anchor: Vec3,
    reach: f32,
    length: f32,
) -> bool {
    let soup = |p: &[Vec3], t: &[[u32; 3]]| -> Vec<[Vec3; 3]> { t.iter().map(|t| t.map(|i| p[i as usize])).collect() };
    let (eps, tolerance) = (crate::clash::EPS * length, 0.25 * crate::quality::PARTS_TOLERANCE * length);
    let bounds = |p: &[Vec3]| p.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), q| (l.min(*q), h.max(*q)));
    type Bounded = ((Vec3, Vec3), Vec<[Vec3; 3]>);
    let heads: Vec<Bounded> =
        head.iter().map(|(_, _, m)| (bounds(&m.positions), soup(&m.positions, &m.triangles))).collect();
    let (lo, hi) = heads.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), (b, _)| (l.min(b.0), h.max(b.1)));
    asm.parts.iter().enumerate().any(|(k, p)| {
        let (pl, ph) = bounds(&asm.positions[p.vertices.clone()]);
        if pl.cmpgt(hi).any() || ph.cmplt(lo).any() {
            return false;
        }
        let other = Soup::of_mesh(&asm.positions, &asm.triangles[p.triangles.clone()]);
        let ball = [(anchor, reach)];
        let zone: &[(Vec3, f32)] = if k == 0 { &ball } else { &[] };
        heads.iter().any(|(b, h)| {
            !(b.0.cmpgt(ph).any() || b.1.cmplt(pl).any())
                && crate::clash::crosses_beyond(h, &other, zone, eps, tolerance)
        })
    })
}
