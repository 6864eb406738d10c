//! Accessories: the repairs that take back pieces of them a limb would strike or that lie in
//! the head.

use glam::Vec3;

use crate::accessories;
use crate::assemble::Assembly;
use crate::clash::Soup;
use crate::creature::PartKind;

/// The pieces of back and tail accessories that the limbs' sweeps
/// ([`crate::quality::Sweeps`]) would strike, a vertex less than 0.3% of the body length
/// outside them: plates and spikes one by one, a club with its knobs, a tuft, a sail or a shell
/// whole. Each entry is a part and its vertices to remove, in ascending part order.
pub(super) fn struck_accessories(asm: &Assembly, length: f32) -> Vec<(usize, Vec<bool>)> {
    let sweeps = crate::quality::Sweeps::new(&asm.limbs, &asm.model, &asm.positions, &asm.parts);
    let margin = 0.003 * length;
    let mut out = Vec::new();
    for (k, part) in asm.parts.iter().enumerate() {
        if !part.kind.is_accessory() {
            continue;
        }
        let (ids, count) =
            crate::quality::piece_ids(&asm.triangles[part.triangles.clone()], part.vertices.start, part.vertices.len());
        let mut struck = vec![false; count];
        for (i, v) in part.vertices.clone().enumerate() {
            let (swing, wing) = sweeps.clearance(asm.positions[v], margin);
            if swing.min(wing) < margin {
                struck[ids[i]] = true;
            }
        }
        if struck.iter().any(|s| *s) {
            // Plates, spikes and locks come off one by one; a sail, a shell, a club or a tuft whole.
            let whole = !matches!(
                part.kind,
                PartKind::Back(accessories::BackStyle::Plates | accessories::BackStyle::Spines) | PartKind::Mane
            );
            out.push((k, ids.iter().map(|&p| whole || struck[p]).collect()));
        }
    }
    out
}

/// The vertices of the mane (part `k`) whose locks cross or lie in a part of the head (its
/// cranium with any crest, jaw, eyes, ears and horns), for [`Assembly::remove_vertices`].
pub(super) fn locks_in_head(asm: &Assembly, k: usize, length: f32) -> Vec<bool> {
    let head: Vec<[Vec3; 3]> = asm
        .parts
        .iter()
        .filter(|p| p.kind.on_head())
        .flat_map(|p| asm.triangles[p.triangles.clone()].iter().map(|t| t.map(|v| asm.positions[v as usize])))
        .collect();
    let part = &asm.parts[k];
    let n = part.vertices.len();
    if head.is_empty() {
        return vec![false; n];
    }
    let soup = Soup::new(head);
    let tris = &asm.triangles[part.triangles.clone()];
    let (ids, count) = crate::quality::piece_ids(tris, part.vertices.start, n);
    let mut pieces = vec![Vec::new(); count];
    for t in tris {
        pieces[ids[t[0] as usize - part.vertices.start]].push(t.map(|v| asm.positions[v as usize]));
    }
    let eps = crate::clash::EPS * length;
    let struck: Vec<bool> = pieces.iter().map(|p| crate::clash::crosses_beyond(p, &soup, &[], eps, 0.0)).collect();
    ids.iter().map(|&p| struck[p]).collect()
}
