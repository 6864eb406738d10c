//! The accessories stage: [`grow`] adds what grows on the back, the neck and the tail
//! ([`crate::accessories::grow`]), taking back a mane's locks that would lie in the head; a
//! walker's after its head and before its legs (they add to the centre of mass the legs are
//! placed under), a flyer's after its head, which goes on after its wings and legs (see
//! [`super::build_valid`]). [`struck_accessories`] finds the pieces the limbs' sweeps would
//! strike: the limbs stage ([`super::limbs`]) takes them back before it places a walker's
//! legs again, and [`strike`] takes them off a flyer. [`feet`] puts toes, claws or hooves
//! on a walker's standing legs once they are on.

use glam::Vec3;

use super::paint::lerp3;
use crate::accessories::{self, AccessoryColours};
use crate::assemble::Assembly;
use crate::clash::Soup;
use crate::creature::{HeadInfo, LimbKind, PartKind};
use crate::genome::Genome;

/// A mane's locks keep this many cranium widths (or half head lengths, the larger) from the
/// cranium's centre, clear of the head, its ears and horns' roots.
const MANE_HEAD_ROOM: f32 = 0.75;

/// The accessories' colours, from the palette and the accessories' tint.
fn colours(g: &Genome) -> AccessoryColours {
    let pal = g.palette;
    let tint = g.accessories.tint;
    let main = lerp3(lerp3(pal.back, pal.accent, tint), [0.0; 3], 0.1);
    AccessoryColours {
        main,
        dark: lerp3(main, [0.02; 3], 0.55),
        keratin: g.head.keratin,
        leg: pal.back.map(|x| x * 0.6),
    }
}

/// Grows the back, neck and tail accessories on the body (part 0 of `asm`), clear of the
/// head `head` where there is one; `length` is the body length.
pub(super) fn grow(asm: &mut Assembly, g: &Genome, length: f32, head: Option<&HeadInfo>) {
    let kind = g.kind;
    let acc_colours = colours(g);
    let nv = asm.parts[0].vertices.end;
    let mut out = Vec::new();
    let surface = accessories::BodySurface {
        positions: &asm.positions[..nv],
        joints: &asm.joints[..nv],
        weights: &asm.weights[..nv],
        length,
        head: head.map(|h| (h.centre, MANE_HEAD_ROOM * h.width.max(0.5 * h.length))),
    };
    accessories::grow(&g.accessories, kind, &surface, &acc_colours, &mut out);
    for (name, kind, mesh) in out {
        let k = asm.add_part(name, kind, mesh, None);
        if kind == PartKind::Mane {
            let gone = locks_in_head(asm, k, length);
            if gone.iter().any(|g| *g) {
                asm.remove_vertices(k, &gone);
            }
        }
    }
}

/// Takes off the pieces of accessories that a wing's sweep or a hanging leg's swing would
/// strike.
pub(super) fn strike(asm: &mut Assembly, length: f32) {
    for (k, gone) in struck_accessories(asm, length).iter().rev() {
        asm.remove_vertices(*k, gone);
    }
}

/// Toes, claws or hooves on a walker's standing legs' feet (none for pads), the ground at
/// `-ride`.
pub(super) fn feet(asm: &mut Assembly, g: &Genome, ride: f32, length: f32) {
    if g.accessories.feet == accessories::FootStyle::Pad {
        return;
    }
    let acc_colours = colours(g);
    let ground = -ride + 1e-4 * length;
    let sites: Vec<(usize, String, accessories::FootSite)> = asm
        .limbs
        .iter()
        .enumerate()
        .filter(|(_, l)| l.kind == LimbKind::Leg)
        .map(|(i, l)| {
            let site = accessories::FootSite {
                joint: l.joints[2],
                tip: crate::parts::leg::sole_top(l.tip, l.hock),
                ground,
                radius: l.foot_radius,
                half_length: l.foot_length,
            };
            (i, l.name.clone(), site)
        })
        .collect();
    for (limb, name, site) in sites {
        if let Some((prefix, mesh)) = accessories::foot(&g.accessories, &site, &acc_colours) {
            asm.add_part(format!("{prefix}{name}"), PartKind::Foot { limb }, mesh, None);
        }
    }
}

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
