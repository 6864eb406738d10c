//! Stage 2, the head: [`plan`] sizes the head from the straight body ([`super::body`]) and
//! picks its colours, before the neck bends ([`super::bend`] lifts a walker's head by it);
//! [`grow`] then grows a walker's or a flyer's head at the bent neck's tip with
//! [`crate::head::grow`], moved forward out of a bulging chest and clear of what is on, and
//! gives its [`HeadInfo`] and eyes. A walker's head grows before its legs, a flyer's after
//! its wings and legs (see [`super::build_valid`]). A swimmer's head is the body's front:
//! [`grow_fish`] adds it with [`crate::head::grow_fish`], with the fish's other fins and its
//! sword, once the limbs' fins are on.

use glam::Vec3;

use super::body::Body;
use super::paint::lerp3;
use crate::assemble::Assembly;
use crate::clash::Soup;
use crate::creature::{Eye, HeadInfo, LimbKind, PartKind};
use crate::genome::{Genome, Kind};
use crate::head::{HeadColours, HeadFrame, HeadSize};
use crate::limb_genes::Limbs;
use crate::parts::PartMesh;
use crate::rig::Skeleton;
use crate::rig::autorig::Socket;
use crate::rig::skin;

/// A standing walker's cranium centre clears its shoulders by this much, in body lengths.
pub(super) const HEAD_ABOVE: f32 = 0.005;

/// The head's size and colours, before it grows.
pub(super) struct Plan {
    /// Length from the body (allometry), width bounded by the neck's base and the body.
    pub size: HeadSize,
    /// The width of the neck's base (the hip width at the first neck bone).
    pub neck_width: f32,
    /// A bird's beak (flapping flyers).
    pub beak: bool,
    pub colours: HeadColours,
}

/// The head's size: length from the body (allometry), width bounded by the neck's base and
/// the body; and its colours from the palette.
pub(super) fn plan(g: &Genome, body: &Body) -> Plan {
    let (hip_widths, length, n) = (&body.hip_widths, body.length, body.bones);
    let c = n / 2;
    let neck_width = if c >= 1 && hip_widths[c - 1] > 0.0 {
        hip_widths[c - 1]
    } else {
        hip_widths.iter().copied().fold(0.0, f32::max)
    };
    let body_width = hip_widths.iter().copied().fold(0.0, f32::max);
    let beak = matches!(&g.limbs, Limbs::Flying(f) if !f.wing.buzzing());
    let insect = matches!(&g.limbs, Limbs::Flying(f) if f.wing.buzzing());
    let size = HeadSize::new(&g.head, g.head_size, beak, insect, length, neck_width, body_width);
    let pal = g.palette;
    let colours = HeadColours {
        skin: lerp3(pal.back, pal.accent, 0.12),
        jaw: pal.belly,
        dark: lerp3(pal.back, [0.02; 3], 0.8),
        accent: lerp3(pal.accent, pal.back, 0.3),
    };
    Plan { size, neck_width, beak, colours }
}

/// The head's frame at the neck's tip as `skeleton` bends the straight rig, and the
/// shoulders' height there (the highest side socket of the body's front half). Centre-rooted
/// rigs only (they have a neck).
pub(super) fn neck_tip(body: &Body, skeleton: &Skeleton) -> (HeadFrame, f32) {
    let (rig, straight, c) = (&body.rig, &body.straight, body.bones / 2);
    let bent = skeleton.rest_model();
    let tip = *rig.neck.last().expect("centre-rooted rigs have a neck");
    let m = bent[tip] * straight[tip].inverse();
    let frame =
        HeadFrame::facing(m.transform_point3(rig.points[0]), m.transform_vector3((body.front - body.back).normalize()));
    let shoulder = body
        .sockets
        .iter()
        .filter(|s| s.side != crate::Side::Top && s.spine_index <= c)
        .map(|s| (bent[s.joint] * straight[s.joint].inverse()).transform_point3(s.position).y)
        .fold(f32::MIN, f32::max);
    (frame, shoulder)
}

/// A grown head: its measures and its eyes (body space).
#[derive(Default)]
pub(super) struct Grown {
    pub info: Option<HeadInfo>,
    pub eyes: Vec<Eye>,
}

/// Grows a walker's or a flyer's head at the neck's tip of the bent skeleton in `asm`, with
/// `sockets` on the bent skin.
pub(super) fn grow(asm: &mut Assembly, g: &Genome, body: &Body, sockets: &[Socket], plan: &Plan) -> Grown {
    let (kind, length, c) = (g.kind, body.length, body.bones / 2);
    let (head_size, beak) = (&plan.size, plan.beak);
    let mut head_parts = Vec::new();
    let tip = *body.rig.neck.last().expect("centre-rooted rigs have a neck");
    let (mut frame, _) = neck_tip(body, &asm.skeleton);
    // The shoulders from the sockets as they sit on the bent skin.
    let shoulder = sockets
        .iter()
        .filter(|s| s.side != crate::Side::Top && s.spine_index <= c)
        .map(|s| s.position.y)
        .fold(f32::MIN, f32::max);
    // A head sunk in a bulging chest moves forward out of it.
    let (body_p, body_t) = (&asm.positions[..], &asm.triangles[..]);
    let body_rays = crate::geometry::RayMesh::new(body_p, body_t);
    let inside = |frame: &HeadFrame| {
        let cc = head_size.cranium_centre();
        body_rays.contains(frame.at(cc))
            || crate::head::eye_places(&g.head, kind, beak, head_size, frame)
                .iter()
                .any(|(c, r, d)| !crate::head::seen_by(*c + *d * (1.1 * r), d.x.signum(), &body_rays, 4.0 * length))
    };
    for _ in 0..60 {
        if !inside(&frame) {
            break;
        }
        frame.origin += frame.forward * (0.01 * length);
    }
    // A neck bent all it may and still too low lifts the head on its tip.
    if kind == Kind::Walking {
        let short = shoulder + HEAD_ABOVE * length - frame.at(head_size.cranium_centre()).y;
        frame.origin.y += short.max(0.0);
    }
    // A head whose parts cross the body beyond the neck's tip, or a limb, moves forward
    // until they clear them (by a hundredth of the body length a step, at most 30).
    let mut steps = 0;
    let built = loop {
        let mark = asm.mark();
        let built = crate::head::grow(
            &g.head,
            kind,
            beak,
            head_size,
            &frame,
            tip,
            &mut asm.skeleton,
            &mut asm.model,
            &plan.colours,
            &mut head_parts,
        );
        if steps < 30 && head_clashes(asm, &head_parts, frame.origin, head_size.width, length) {
            asm.truncate(&mark);
            head_parts.clear();
            frame.origin += frame.forward * (0.01 * length);
            steps += 1;
            continue;
        }
        break built;
    };
    let info = HeadInfo {
        joint: built.head.expect("walkers and flyers have a head joint"),
        jaw: built.jaw,
        length: head_size.length,
        width: head_size.width,
        neck_width: plan.neck_width,
        centre: frame.at(head_size.cranium_centre()),
        shoulder,
    };
    for (name, kind, mesh) in head_parts {
        let anchor = if kind == PartKind::Head { Some(frame.origin) } else { None };
        asm.add_part(name, kind, mesh, anchor);
    }
    Grown { info: Some(info), eyes: built.eyes }
}

/// Grows a swimmer's head on the body's front, once the fins that could hide its eyes are
/// on: first the fish's ridge, anal and pelvic fins (they could hide the eyes too), then the
/// head, then a billfish's sword where it would not stand before an eye. Gives the eyes.
pub(super) fn grow_fish(asm: &mut Assembly, g: &Genome, body: &Body, colours: &HeadColours) -> Vec<Eye> {
    let (rig, falloff, length) = (&body.rig, body.falloff, body.length);
    let (head_vertex, tail_vertex) = (body.head_vertex, body.tail_vertex);
    let skin_at = |v: Vec3| skin::weigh(v, &rig.bones, falloff);
    // A ridge, anal and pelvic fins first: they could hide the eyes too.
    let z_ranges = |fin: LimbKind| -> Vec<(f32, f32)> {
        asm.parts
            .iter()
            .filter(|p| p.kind == PartKind::Limb(fin))
            .map(|p| {
                let z = asm.positions[p.vertices.clone()].iter().map(|v| v.z);
                (z.clone().fold(f32::MAX, f32::min), z.fold(f32::MIN, f32::max))
            })
            .collect()
    };
    let dorsal = z_ranges(LimbKind::DorsalFin);
    let pectoral_end = z_ranges(LimbKind::PectoralFin).iter().map(|r| r.0).reduce(f32::min);
    let body = &asm.parts[0];
    let fins_body = crate::fish::FishBody {
        positions: &asm.positions[body.vertices.clone()],
        triangles: &asm.triangles[body.triangles.clone()],
        nose: asm.positions[head_vertex],
        tail: asm.positions[tail_vertex],
        length,
        dorsal,
        pectoral_end,
    };
    let extra = crate::fish::fins(&g.fish, &fins_body, &skin_at);
    let sword = crate::fish::sword(&g.fish, &fins_body, rig.spine[0], colours.skin);
    for (name, mesh) in extra {
        asm.add_part(name, PartKind::FishFin, mesh, None);
    }
    let (bp, bt) = (asm.positions.clone(), asm.triangles.clone());
    let body = &asm.parts[0];
    let fish = crate::head::FishBody {
        positions: &bp[body.vertices.clone()],
        triangles: &bt[body.triangles.clone()],
        nose: bp[head_vertex],
        length,
        occluders: (&bp, &bt),
    };
    let mut fish_parts = Vec::new();
    let built = crate::head::grow_fish(
        &g.head,
        &fish,
        rig.spine[0],
        &mut asm.skeleton,
        &mut asm.model,
        colours,
        &skin_at,
        &mut fish_parts,
    );
    for (name, kind, mesh) in fish_parts {
        asm.add_part(name, kind, mesh, None);
    }
    // The sword after the head, so that the eyes are placed by the body and fins alone;
    // none where it would stand before an eye seen from the front (a small, flat head).
    let sword = sword.filter(|m| {
        let far = 4.0 * length;
        built.eyes.iter().all(|e| {
            let q = e.centre + e.direction * (1.1 * e.radius);
            crate::geometry::ray_mesh(q + Vec3::Z * far, Vec3::NEG_Z, &m.positions, &m.triangles).is_none()
        })
    });
    if let Some(mesh) = sword {
        asm.add_part("sword".into(), PartKind::Sword, mesh, None);
    }
    built.eyes
}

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
