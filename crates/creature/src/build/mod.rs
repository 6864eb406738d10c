//! The body pipeline of thesis 4.1, as one pure function of the genome: blend, FFD, auto-rig,
//! sockets, skinning, spine bend, head, accessories, ride height, limbs, paint, scale and speed.

use glam::{Affine3A, Quat, Vec3};

use crate::accessories;
use crate::anim::gait::{GaitChoice, GaitSet, LegLayout};
use crate::assemble::{self, Assembly, BodyInfo};
use crate::attach::Station;
use crate::attach::walking::Fixes;
use crate::body::base;
use crate::body::ffd::{self, CREATURE_DEGREE, Lattice};
use crate::clash::Soup;
use crate::creature::{Creature, LimbKind, Mesh, Motion, Part, PartKind};
use crate::genome::{Genome, GenomeError, Kind};
use crate::head;
use crate::limb_genes::Limbs;
use crate::parts::PartMesh;
use crate::rig::autorig::{self, SPINE_INSET};
use crate::rig::skin::{self, INFLUENCES};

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

/// A standing walker's cranium centre clears its shoulders by this much, in body lengths.
const HEAD_ABOVE: f32 = 0.005;

/// A mane's locks keep this many cranium widths (or half head lengths, the larger) from the
/// cranium's centre, clear of the head, its ears and horns' roots.
const MANE_HEAD_ROOM: f32 = 0.75;

/// Skin falloff: distances below this fraction of the body length count as "on the bone".
const SKIN_FALLOFF: f32 = 0.03;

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

fn build_valid(g: &Genome, fixes: Fixes) -> Creature {
    let kind = g.kind;

    // 4.1.1: blend three base bodies.
    let mut p = base::blend(&g.bodies, &g.weights);
    let tris = base::triangles();

    // 4.1.2: free-form deformation on a 3×3×11 lattice.
    let mut lattice = Lattice::around(&p, CREATURE_DEGREE);
    if kind == Kind::Swimming {
        let (sx, sy, dz) = g.fish.profile_slices(&g.ffd_x, &g.ffd_y, &g.ffd_z);
        ffd::shape_slices(&mut lattice, &sx, &sy, &dz);
    } else {
        ffd::shape_slices(&mut lattice, &g.ffd_x, &g.ffd_y, &g.ffd_z);
    }
    lattice.deform_all(&mut p);

    // 4.1.3: head and tail vertices, centred body, straight spine.
    let (head_vertex, tail_vertex) = autorig::head_and_tail(&p);
    // The body is mirror-symmetric about x = 0, so the spine runs in that plane even when the
    // chosen vertices sit just off it.
    let mid = (0.5 * (p[head_vertex] + p[tail_vertex])).with_x(0.0);
    for v in &mut p {
        *v -= mid;
    }
    let (hv, tv) = (p[head_vertex].with_x(0.0), p[tail_vertex].with_x(0.0));
    let length = hv.distance(tv);
    let front = hv.lerp(tv, SPINE_INSET);
    let back = tv.lerp(hv, SPINE_INSET);
    let n = autorig::bone_count(kind, length);
    let rig = autorig::rig(kind, front, back, n);
    let (mut sockets, hip_widths, socket_surface) = autorig::sockets(&rig, &p, &tris);

    let falloff = SKIN_FALLOFF * length;
    let (joints, weights): (Vec<[u16; INFLUENCES]>, Vec<[f32; INFLUENCES]>) =
        p.iter().map(|v| skin::weigh(*v, &rig.bones, falloff)).unzip();
    let straight_body = p.clone();

    // The head's size: length from the body (allometry), width bounded by the neck's base
    // and the body.
    let c = n / 2;
    let neck_width = if c >= 1 && hip_widths[c - 1] > 0.0 {
        hip_widths[c - 1]
    } else {
        hip_widths.iter().copied().fold(0.0, f32::max)
    };
    let body_width = hip_widths.iter().copied().fold(0.0, f32::max);
    let beak = matches!(&g.limbs, Limbs::Flying(f) if !f.wing.buzzing());
    let insect = matches!(&g.limbs, Limbs::Flying(f) if f.wing.buzzing());
    let head_size = head::HeadSize::new(&g.head, g.head_size, beak, insect, length, neck_width, body_width);

    // 4.1.4: bend neck and tail through the rig, then bake the bent pose as the rest pose. A
    // standing walker's neck bends up as far as it must to carry the head's centre no lower
    // than the highest side socket of the body's front half (its shoulders); a grazing head
    // is a pose for the animator, not the rest shape.
    let mut skeleton = rig.skeleton.clone();
    let per_bone = (2.0 * MAX_CHAIN_BEND_DEG / n as f32).to_radians();
    let straight = rig.skeleton.rest_model();
    let straight_sockets = sockets.clone();
    let neck_tip = |skeleton: &crate::Skeleton| {
        let bent = skeleton.rest_model();
        let tip = *rig.neck.last().expect("centre-rooted rigs have a neck");
        let m = bent[tip] * straight[tip].inverse();
        let frame =
            head::HeadFrame::facing(m.transform_point3(rig.points[0]), m.transform_vector3((front - back).normalize()));
        let shoulder = straight_sockets
            .iter()
            .filter(|s| s.side != crate::Side::Top && s.spine_index <= c)
            .map(|s| (bent[s.joint] * straight[s.joint].inverse()).transform_point3(s.position).y)
            .fold(f32::MIN, f32::max);
        (frame, shoulder)
    };
    // A neck bends down no further than [`NECK_DOWN`] of the limit, so that even a grazer's
    // head stays ahead of its front legs.
    let mut neck_bend = g.neck_bend.max(-NECK_DOWN);
    for &j in &rig.neck {
        skeleton.rest[j].rotation = Quat::from_rotation_x(-neck_bend * per_bone);
    }
    if kind == Kind::Walking {
        loop {
            let (frame, shoulder) = neck_tip(&skeleton);
            if frame.at(head_size.cranium_centre()).y >= shoulder + HEAD_ABOVE * length || neck_bend >= 1.0 {
                break;
            }
            neck_bend = (neck_bend + 0.05).min(1.0);
            for &j in &rig.neck {
                skeleton.rest[j].rotation = Quat::from_rotation_x(-neck_bend * per_bone);
            }
        }
    }
    for &j in &rig.tail {
        skeleton.rest[j].rotation = Quat::from_rotation_x(g.tail_bend * per_bone);
    }
    let bent = skeleton.rest_model();
    let skin_mats: Vec<Affine3A> = bent.iter().zip(&straight).map(|(b, s)| *b * s.inverse()).collect();
    for (v, (j, w)) in p.iter_mut().zip(joints.iter().zip(&weights)) {
        *v = blend_point(&skin_mats, j, w, *v);
    }
    // Sockets stay on the skin they sit on, and hang from their bone at that offset.
    for (s, on) in sockets.iter_mut().zip(&socket_surface) {
        s.position = on.resolve(&p, &tris);
        s.offset = bent[s.joint].inverse().transform_point3(s.position);
    }

    // Room for a large creature's mesh from the start (the body subdivided, head, limbs and
    // accessories), so that adding parts does not copy the arrays as they grow.
    const VERTICES: usize = 4096;
    let mut asm = Assembly {
        skeleton,
        model: bent.clone(),
        positions: Vec::with_capacity(VERTICES),
        triangles: Vec::with_capacity(VERTICES),
        joints: Vec::with_capacity(VERTICES),
        weights: Vec::with_capacity(VERTICES),
        parts: Vec::with_capacity(64),
        limbs: Vec::new(),
        paint: Vec::with_capacity(VERTICES),
    };
    asm.add_part(
        "body".into(),
        PartKind::Body,
        PartMesh { positions: p, triangles: tris, joints, weights, colours: Vec::new() },
        None,
    );

    // The head: a procedural head at the neck tip, or a fish head on the body's front.
    let pal = g.palette;
    let colours = head::HeadColours {
        skin: lerp3(pal.back, pal.accent, 0.12),
        jaw: pal.belly,
        dark: lerp3(pal.back, [0.02; 3], 0.8),
        accent: lerp3(pal.accent, pal.back, 0.3),
    };
    // A walker's head goes on before its legs (its weight moves the centre of mass they are
    // placed under); a flyer's after its wings and legs, so that it can move clear of them.
    let grow_head = |asm: &mut Assembly| {
        let mut head_parts = Vec::new();
        let tip = *rig.neck.last().expect("centre-rooted rigs have a neck");
        let (mut frame, _) = neck_tip(&asm.skeleton);
        // The shoulders from the sockets as they sit on the bent skin.
        let shoulder = sockets
            .iter()
            .filter(|s| s.side != crate::Side::Top && s.spine_index <= c)
            .map(|s| s.position.y)
            .fold(f32::MIN, f32::max);
        // A head sunk in a bulging chest moves forward out of it.
        let (body_p, body_t) = (&asm.positions[..], &asm.triangles[..]);
        let body_rays = crate::geometry::RayMesh::new(body_p, body_t);
        let inside = |frame: &head::HeadFrame| {
            let cc = head_size.cranium_centre();
            crate::geometry::contains(frame.at(cc), body_p, body_t)
                || head::eye_places(&g.head, kind, beak, &head_size, frame)
                    .iter()
                    .any(|(c, r, d)| !head::seen_by(*c + *d * (1.1 * r), d.x.signum(), &body_rays, 4.0 * length))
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
            let built = head::grow(
                &g.head,
                kind,
                beak,
                &head_size,
                &frame,
                tip,
                &mut asm.skeleton,
                &mut asm.model,
                &colours,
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
        let info = crate::HeadInfo {
            joint: built.head.expect("walkers and flyers have a head joint"),
            jaw: built.jaw,
            length: head_size.length,
            width: head_size.width,
            neck_width,
            centre: frame.at(head_size.cranium_centre()),
            shoulder,
        };
        for (name, kind, mesh) in head_parts {
            let anchor = if kind == PartKind::Head { Some(frame.origin) } else { None };
            asm.add_part(name, kind, mesh, anchor);
        }
        (Some(info), built.eyes)
    };
    let (mut head_info, mut eyes) = (None, Vec::new());
    if kind == Kind::Walking {
        (head_info, eyes) = grow_head(&mut asm);
    }

    // Accessories on the back and the tail: a walker's after its head and before its legs
    // (they add to the centre of mass the legs are placed under), a flyer's after its head.
    let tint = g.accessories.tint;
    let main = lerp3(lerp3(pal.back, pal.accent, tint), [0.0; 3], 0.1);
    let acc_colours = accessories::AccessoryColours {
        main,
        dark: lerp3(main, [0.02; 3], 0.55),
        keratin: g.head.keratin,
        leg: pal.back.map(|x| x * 0.6),
    };
    let grow_accessories = |asm: &mut Assembly, head: Option<&crate::HeadInfo>| {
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
    };
    if kind == Kind::Walking {
        grow_accessories(&mut asm, head_info.as_ref());
    }

    // Ride height: the belly clears the ground by the genome's gap, raised if the bend or the
    // head would reach below the ground.
    let bottom = -straight_body.iter().map(|v| v.y).fold(f32::MAX, f32::min);
    let (lo, hi) = clearance_range(kind);
    let lowest = asm.positions.iter().map(|v| v.y).fold(f32::MAX, f32::min);
    // Walkers keep a little more: a bent tail or head resting on the ground would dip into it
    // as the body breathes and rolls.
    let floor = if kind == Kind::Walking { 0.04 } else { 0.002 };
    let mut ride = (bottom + (lo + (hi - lo) * g.ride_height) * length).max(-lowest + floor * length);

    // 4.2: limbs, placed from the inner bones' sockets.
    let centre_spine = if kind.centre_rooted() { n / 2 } else { (n - 1) / 2 };
    let stations: Vec<Station> = (1..n - 1)
        .map(|k| {
            let left = &sockets[(k - 1) * 3];
            Station {
                spine_index: k,
                z: left.position.z,
                width: hip_widths[k],
                height: left.position.y + ride,
                hip_x: left.position.x,
            }
        })
        .collect();
    let info = BodyInfo {
        centre_station: centre_spine - 1,
        stations,
        sockets: &sockets,
        spine: &rig.spine,
        centre_spine,
        length,
        ride,
        tail_tip: asm.positions[tail_vertex],
    };
    let placement = match &g.limbs {
        Limbs::Walking(w) => {
            // Accessories a leg would strike come off, and the legs are placed again under
            // the centre of mass of what is left (after a second try, every accessory).
            let mut mark = asm.mark();
            let mut plan = assemble::walking(&mut asm, &info, w, g.speed_factor, fixes);
            for round in 0..3 {
                let mut struck = struck_accessories(&asm, length);
                if struck.is_empty() {
                    break;
                }
                if round == 2 {
                    struck = (0..asm.parts.len())
                        .filter(|&k| asm.parts[k].kind.is_accessory())
                        .map(|k| (k, vec![true; asm.parts[k].vertices.len()]))
                        .collect();
                }
                asm.truncate(&mark);
                for (k, gone) in struck.iter().rev() {
                    asm.remove_vertices(*k, gone);
                }
                // The legs of the next round go on what is left: a mark taken before the
                // accessories shrank would keep some of them when taken back.
                mark = asm.mark();
                plan = assemble::walking(&mut asm, &info, w, g.speed_factor, fixes);
            }
            Some(plan)
        }
        Limbs::Flying(f) => {
            assemble::flying(&mut asm, &info, f);
            None
        }
        Limbs::Swimming(sw) => {
            assemble::swimming(&mut asm, &info, sw);
            None
        }
    };
    if kind == Kind::Flying {
        (head_info, eyes) = grow_head(&mut asm);
        grow_accessories(&mut asm, head_info.as_ref());
    }
    // Pieces of accessories that a wing's sweep or a hanging leg's swing would strike come off.
    if kind == Kind::Flying {
        for (k, gone) in struck_accessories(&asm, length).iter().rev() {
            asm.remove_vertices(*k, gone);
        }
    }
    // Toes, claws or hooves on the standing legs' feet.
    if kind == Kind::Walking && g.accessories.feet != accessories::FootStyle::Pad {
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
    // A fish head goes on the body's front once the fins that could hide its eyes are on.
    let eyes = if kind.centre_rooted() {
        eyes
    } else {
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
        let fish = head::FishBody {
            positions: &bp[body.vertices.clone()],
            triangles: &bt[body.triangles.clone()],
            nose: bp[head_vertex],
            length,
            occluders: (&bp, &bt),
        };
        let mut fish_parts = Vec::new();
        let built = head::grow_fish(
            &g.head,
            &fish,
            rig.spine[0],
            &mut asm.skeleton,
            &mut asm.model,
            &colours,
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
            built.eyes.iter().all(|&(centre, radius, direction)| {
                let q = centre + direction * (1.1 * radius);
                crate::geometry::ray_mesh(q + Vec3::Z * far, Vec3::NEG_Z, &m.positions, &m.triangles).is_none()
            })
        });
        if let Some(mesh) = sword {
            asm.add_part("sword".into(), PartKind::Sword, mesh, None);
        }
        built.eyes
    };
    if !matches!(kind, Kind::Walking) {
        // Hanging legs and fins may reach lower than the body: lift the creature over them.
        let lowest = asm.positions.iter().map(|v| v.y).fold(f32::MAX, f32::min);
        ride = ride.max(-lowest + 0.002 * length);
    }

    // 4× the body's triangles, so that patterns show.
    let straight_body = refine_body(&mut asm, &straight_body);
    let face_colors = colour_faces(g, &straight_body, &asm.positions, &asm.triangles, &asm.parts, &asm.paint);

    // Scale and place on the ground: model = scale × (body + ride height).
    let s = g.scale;
    let lift = Vec3::Y * ride;
    let place = |v: Vec3| s * (v + lift);
    let mut skeleton = asm.skeleton;
    for (i, t) in skeleton.rest.iter_mut().enumerate() {
        t.translation *= s;
        if skeleton.parents[i] == Some(0) {
            t.translation += s * lift;
        }
    }
    for sock in &mut sockets {
        sock.offset *= s;
        sock.position = place(sock.position);
    }
    let mut parts = asm.parts;
    for part in &mut parts {
        part.anchor = part.anchor.map(place);
    }
    let mut limbs = asm.limbs;
    for l in &mut limbs {
        l.root = place(l.root);
        l.tip = place(l.tip);
        for x in l.lengths.iter_mut() {
            *x *= s;
        }
        l.radius *= s;
        l.foot_radius *= s;
        l.foot_length *= s;
        l.step *= s;
        l.half_extent *= s;
        l.hock *= s;
    }
    let placement = placement.map(|mut p| {
        for pair in p.legs.iter_mut().chain(p.arms.iter_mut()) {
            pair.dims = pair.dims.scaled(s);
        }
        p.com *= s;
        p
    });

    // A walker cruises in its slowest gait and within what its legs can do.
    let mut speed = BASE_SPEED * s * g.speed_factor;
    let reach = foot_reach(&limbs, &parts, &asm.positions, &place);
    let inward = inward_room(&limbs, &parts, &asm.positions, &place, &reach);
    let gaits = gait_set(g, &limbs, &skeleton, &reach, &inward);
    let (run_speed, top_speed) = if gaits.is_empty() {
        (speed, speed)
    } else {
        let top = gaits.top_speed();
        speed = speed.min(gaits.speed_at(crate::anim::gait::CRUISE_FR)).min(0.8 * top);
        // Its fastest comfortable gait at least 1.3 times its cruise, so every walker has a
        // `run` of its own.
        let run = gaits.run_speed();
        if run > 0.0 {
            speed = speed.min(run / RUN_OVER_CRUISE);
        }
        (run.max(speed), top)
    };
    let motion = Motion {
        gaits,
        run_speed,
        top_speed,
        lift: 0.22 * g.speed_factor.max(1.0),
        buzzing: matches!(&g.limbs, Limbs::Flying(f) if f.wing.buzzing()),
        swim: None,
        fly: None,
        rig: crate::anim::rig::MotionRig::empty(kind),
    };

    let mut c = Creature {
        genome: g.clone(),
        mesh: Mesh {
            positions: asm.positions.into_iter().map(place).collect(),
            triangles: asm.triangles,
            face_colors,
            joints: asm.joints,
            weights: asm.weights,
        },
        parts,
        skeleton,
        spine: rig.spine,
        hip_widths: hip_widths.iter().map(|w| w * s).collect(),
        sockets,
        limbs,
        placement,
        head_vertex,
        tail_vertex,
        body_length: length * s,
        ride_height: ride * s,
        scale: s,
        speed,
        motion,
        head: head_info.map(|h| crate::HeadInfo {
            length: h.length * s,
            width: h.width * s,
            neck_width: h.neck_width * s,
            centre: place(h.centre),
            shoulder: s * (h.shoulder + ride),
            ..h
        }),
        eyes: eyes.into_iter().map(|(c, r, d)| crate::Eye { centre: place(c), radius: r * s, direction: d }).collect(),
    };
    match kind {
        Kind::Swimming => c.motion.swim = Some(swim_rig(&c)),
        Kind::Flying => {
            let rig = fly_rig(&c);
            // A flapping flyer cruises at the speed its wing loading gives.
            c.speed = rig.cruise_speed;
            c.motion.run_speed = rig.cruise_speed;
            c.motion.top_speed = rig.cruise_speed;
            c.motion.fly = Some(rig);
        }
        Kind::Walking => {}
    }
    c.motion.rig = crate::anim::rig::MotionRig::of(&c);
    c
}

/// A swimmer's body wave: its mode from the body's fineness (length over depth) and tail,
/// each spine joint's distance from the head, cruise at [`Creature::speed`].
fn swim_rig(c: &Creature) -> crate::anim::swim::SwimRig {
    let rest = c.skeleton.rest_model();
    let head_z = c.mesh.positions[c.head_vertex].z;
    let mut stations: Vec<f32> = c.spine.iter().map(|&j| head_z - rest[j].translation.z).collect();
    // The last bone ends at the tail's end of the spine: as far behind the last joint as the
    // bones are long.
    let n = stations.len();
    let last = if n >= 2 { 2.0 * stations[n - 1] - stations[n - 2] } else { c.body_length };
    stations.push(last.min(c.body_length));
    let depth = c.part("body").map_or(c.body_length, |b| {
        let v = &c.mesh.positions[b.vertices.clone()];
        let (lo, hi) = v.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.y), h.max(p.y)));
        hi - lo
    });
    let forked = matches!(&c.genome.limbs, Limbs::Swimming(s) if s.tail.style.forked());
    let mode = crate::anim::swim::SwimRig::mode_for(c.body_length, depth, forked);
    crate::anim::swim::SwimRig::new(mode, c.body_length, c.speed, &stations)
}

/// A flyer's wings and wingbeat: span between the wing tips, wing area from the wings' top
/// view, the tip's reach from the shoulder, mass from the wing area
/// ([`crate::anim::fly::isometric_mass`]). Buzzers keep the speed they were built with.
fn fly_rig(c: &Creature) -> crate::anim::fly::FlyRig {
    let wings: Vec<&crate::Limb> = c.limbs.iter().filter(|l| l.kind == LimbKind::Wing).collect();
    let (lo, hi) = wings.iter().fold((0.0f32, 0.0f32), |(l, h), w| (l.min(w.tip.x), h.max(w.tip.x)));
    let span = hi - lo;
    let mut area = 0.0;
    for w in &wings {
        for t in &c.mesh.triangles[c.parts[w.part].triangles.clone()] {
            let [a, b, p] = t.map(|i| c.mesh.positions[i as usize]);
            // Both faces of a thin wing: half of the top view's area.
            area += 0.25 * (b - a).cross(p - a).y.abs();
        }
    }
    let reach = wings.iter().map(|w| (w.tip.x - w.root.x).abs()).fold(0.0, f32::max);
    let mass = crate::anim::fly::isometric_mass(area);
    let mut rig = if c.motion.buzzing {
        crate::anim::fly::FlyRig::buzzing(mass, span, area, reach, c.speed, c.body_length)
    } else {
        crate::anim::fly::FlyRig::flapping(mass, span, area, reach, c.body_length)
    };
    // Folded where the left wing keeps clear of the body and of the right wing (its mirror),
    // and beating within the room it has.
    if let Some(w) = wings.iter().find(|w| w.side == Some(crate::Side::Left)) {
        let test = WingTest::new(c, w);
        rig.fold = test.fold();
        rig.fit(test.room(rig.stroke(0.0).1));
    }
    rig
}

/// The box of triangles `t` (empty: inverted).
fn bounds(t: &[[Vec3; 3]]) -> (Vec3, Vec3) {
    t.iter().flatten().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Whether triangles `t`'s box meets the box `b`.
fn overlap(t: &[[Vec3; 3]], b: (Vec3, Vec3)) -> bool {
    let (lo, hi) = bounds(t);
    lo.cmple(b.1).all() && b.0.cmple(hi).all()
}

/// Folds tried after ([`crate::anim::fly::FOLD_SWEEP`], [`crate::anim::fly::FOLD_FLAP`]):
/// swept back less, or raised more over the back, in this order.
const FOLDS: [(f32, f32); 7] =
    [(-1.35, 0.35), (-1.0, 0.1), (-1.0, 0.35), (-0.6, 0.2), (-0.3, 0.2), (-0.3, 0.0), (0.0, 0.0)];

/// A ball: centre and radius.
type Ball = (Vec3, f32);

/// A flyer's left wing turned about its root joint, tested against the body and against its
/// own mirror (the right wing) with the clash test's root zone and the build's tolerance.
struct WingTest {
    /// The root joint's rest rotation and position.
    r: glam::Quat,
    t: Vec3,
    wing: Vec<[Vec3; 3]>,
    body: Soup,
    /// Its side's hanging legs (they hang at rest in flight), each with its zone (the wing
    /// and a thigh may meet within both parts' zones).
    legs: Vec<(Soup, Ball)>,
    /// The head and what it carries (eyes, ears, horns, antennae, jaw, beak), and their box.
    head: Soup,
    head_box: (Vec3, Vec3),
    /// The root and its zone's radius.
    zone: Ball,
    eps: f32,
    tolerance: f32,
}

impl WingTest {
    fn new(c: &Creature, w: &crate::Limb) -> WingTest {
        let (_, r, t) = c.skeleton.rest_model()[w.joints[0]].to_scale_rotation_translation();
        let part = &c.parts[w.part];
        let corners = |tris: std::ops::Range<usize>| -> Vec<[Vec3; 3]> {
            c.mesh.triangles[tris].iter().map(|t| t.map(|i| c.mesh.positions[i as usize])).collect()
        };
        let verts = &c.mesh.positions[part.vertices.clone()];
        let zone = crate::clash::ATTACH_REACH * crate::clash::root_section(verts, w.root, w.tip - w.root);
        let head: Vec<[Vec3; 3]> =
            c.parts.iter().filter(|p| p.kind.on_head()).flat_map(|p| corners(p.triangles.clone())).collect();
        WingTest {
            r,
            t,
            wing: corners(part.triangles.clone()),
            body: Soup::new(
                c.parts
                    .iter()
                    .find(|p| p.kind == PartKind::Body)
                    .map(|p| corners(p.triangles.clone()))
                    .unwrap_or_default(),
            ),
            legs: c
                .limbs
                .iter()
                .filter(|l| l.kind == LimbKind::HangingLeg && l.side == w.side)
                .map(|l| {
                    let reach = l.lengths.first().copied().unwrap_or(0.0) + l.radius;
                    (Soup::new(corners(c.parts[l.part].triangles.clone())), (l.root, reach))
                })
                .collect(),
            head_box: bounds(&head),
            head: Soup::new(head),
            zone: (w.root, zone),
            eps: crate::clash::EPS * c.body_length,
            tolerance: 0.5 * crate::quality::PARTS_TOLERANCE * c.body_length,
        }
    }

    /// The wing swept by `sweep` and flapped by `flap` (the runtime's turns of a left wing).
    fn turned(&self, sweep: f32, flap: f32) -> Vec<[Vec3; 3]> {
        let q = self.r * glam::Quat::from_rotation_y(-sweep) * glam::Quat::from_rotation_z(flap) * self.r.inverse();
        self.wing.iter().map(|tri| tri.map(|p| self.t + q * (p - self.t))).collect()
    }

    /// Clear of the body (beyond the root zone) and of its side's hanging legs.
    fn clears_body(&self, wing: &[[Vec3; 3]]) -> bool {
        !crate::clash::crosses_beyond(wing, &self.body, &[self.zone], self.eps, self.tolerance)
            && self.legs.iter().all(|(leg, zone)| {
                !crate::clash::crosses_beyond(wing, leg, &[self.zone, *zone], self.eps, self.tolerance)
            })
    }

    /// Clear of its mirror: the two meet on the midline, where a point is as far from either
    /// root, so one zone holds for both.
    fn clears_mirror(&self, wing: &[[Vec3; 3]]) -> bool {
        // Wholly on its own side, it cannot meet its mirror.
        if wing.iter().flatten().all(|p| p.x > 0.0) {
            return true;
        }
        let mirror = Soup::new(wing.iter().map(|tri| tri.map(|p| Vec3::new(-p.x, p.y, p.z))).collect());
        !crate::clash::crosses_beyond(wing, &mirror, &[self.zone], self.eps, self.tolerance)
    }

    /// Clear of its mirror and of the head.
    fn clears_above(&self, wing: &[[Vec3; 3]]) -> bool {
        self.clears_mirror(wing)
            && (!overlap(wing, self.head_box)
                || !crate::clash::crosses_beyond(wing, &self.head, &[], self.eps, self.tolerance))
    }

    /// The first fold of the default and [`FOLDS`] that clears both; else the default.
    fn fold(&self) -> (f32, f32) {
        let first = (crate::anim::fly::FOLD_SWEEP, crate::anim::fly::FOLD_FLAP);
        std::iter::once(first)
            .chain(FOLDS)
            .find(|&(sweep, flap)| {
                let w = self.turned(sweep, flap);
                self.clears_body(&w) && self.clears_mirror(&w)
            })
            .unwrap_or(first)
    }

    /// How far the wing may turn down from its rest pose about its flap axis before it
    /// crosses the body or its legs, and up before it crosses its mirror or the head: for a
    /// stroke as wide as `amp`. Down, the whole stroke where it clears (one test), else the
    /// deepest of eighths found by halving (a wing goes only deeper into the body); up, in
    /// eighths of as high as the stroke would go raised over that room, the steps until the
    /// first that does not clear (a wing rooted by the midline crosses its mirror on the way
    /// up and may clear it again once past it).
    fn room(&self, amp: f32) -> (f32, f32) {
        let step = |k: usize, widest: f32| widest * k as f32 / 4.0;
        // Down: the whole stroke where it fits, else halving the interval three times.
        let below = |a: f32| self.clears_body(&self.turned(0.0, -a));
        let down = if below(amp) {
            amp
        } else {
            let (mut lo, mut hi) = (0.0, amp);
            for _ in 0..3 {
                let mid = 0.5 * (lo + hi);
                if below(mid) { lo = mid } else { hi = mid }
            }
            lo
        };
        let top = amp.max(2.0 * amp - down);
        let up = (1..=8).find(|&k| !self.clears_above(&self.turned(0.0, step(k, 0.5 * top)))).map_or(8, |k| k - 1);
        (down, step(up, 0.5 * top))
    }
}

/// How far each leg's foot reaches ahead of its foot joint along the body, behind it and out
/// to either side (model space, metres): the vertices of the leg's part and its toes, claws or hoof that lie
/// less than the leg's radius above the foot joint (the pad, the shin's end, the foot's
/// accessory), `positions` in the assembly's space and `place` taking them to the model's.
/// Zeros for other limbs.
fn foot_reach(
    limbs: &[crate::Limb],
    parts: &[crate::Part],
    positions: &[Vec3],
    place: &impl Fn(Vec3) -> Vec3,
) -> Vec<(f32, f32, f32)> {
    limbs
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if l.kind != LimbKind::Leg {
                return (0.0, 0.0, 0.0);
            }
            // Up to a radius over the pad (a digitigrade leg's pad lies a hock under its
            // ankle: over it, the shin and a low knee would count as the foot).
            let top = l.tip.y - l.hock + l.radius;
            let own = parts.get(l.part).into_iter();
            let foot = parts.iter().filter(|p| matches!(p.kind, PartKind::Foot { limb } if limb == i));
            own.chain(foot)
                .flat_map(|p| positions[p.vertices.clone()].iter().map(|v| place(*v)))
                .filter(|v| v.y <= top)
                .fold((0.0f32, 0.0f32, 0.0f32), |(ahead, behind, side), v| {
                    (ahead.max(v.z - l.tip.z), behind.max(l.tip.z - v.z), side.max((v.x - l.tip.x).abs()))
                })
        })
        .collect()
}

/// How far each leg's foot may move towards the middle before it meets another part than a
/// leg or a foot (the belly, a tail club or tuft hanging low; model space, metres): over the
/// ground its stance may sweep (half a leg's length either way, and its `reach`), the
/// nearest such vertex inside it lower than half the hip's height, less the foot's width and
/// a quarter of it again. Infinite where nothing is there; 0 for other limbs.
fn inward_room(
    limbs: &[crate::Limb],
    parts: &[crate::Part],
    positions: &[Vec3],
    place: &impl Fn(Vec3) -> Vec3,
    reach: &[(f32, f32, f32)],
) -> Vec<f32> {
    let legs: Vec<usize> = limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.part).collect();
    let others: Vec<Vec3> = parts
        .iter()
        .enumerate()
        .filter(|(k, p)| !legs.contains(k) && !p.kind.is_foot())
        .flat_map(|(_, p)| positions[p.vertices.clone()].iter().map(|v| place(*v)))
        .collect();
    limbs
        .iter()
        .zip(reach)
        .map(|(l, &(ahead, behind, width))| {
            if l.kind != LimbKind::Leg {
                return 0.0;
            }
            let sign = if l.side == Some(crate::Side::Left) { 1.0 } else { -1.0 };
            let half = 0.5 * l.length();
            let (lo, hi) = (l.tip.z - half - behind, l.tip.z + half + ahead);
            let nearest = others
                .iter()
                .filter(|v| v.y <= 0.5 * l.root.y && (lo..=hi).contains(&v.z) && sign * v.x <= sign * l.tip.x)
                .map(|v| sign * v.x)
                .fold(f32::NEG_INFINITY, f32::max);
            (sign * l.tip.x - nearest - 1.25 * width).max(0.0)
        })
        .collect()
}

/// The gaits of a walker's legs (none for other kinds); `reach` is each limb's foot reach
/// ([`foot_reach`]) and `inward` how far its foot may move in ([`inward_room`]).
fn gait_set(
    g: &Genome,
    limbs: &[crate::Limb],
    skeleton: &crate::Skeleton,
    reach: &[(f32, f32, f32)],
    inward: &[f32],
) -> GaitSet {
    let legs: Vec<LegLayout> = if g.kind == Kind::Walking {
        let model = skeleton.rest_model();
        limbs
            .iter()
            .enumerate()
            .filter(|(_, l)| l.kind == LimbKind::Leg)
            .map(|(k, l)| LegLayout {
                pair: l.pair,
                left: l.side == Some(crate::Side::Left),
                step: l.step,
                length: l.length(),
                hip_to_foot: l.tip - Vec3::from(model[l.joints[0]].translation),
                // Stances are planned without lowering the body (it lowers only to absorb
                // what the ground and blends add).
                drop: 0.0,
                foot: glam::Vec2::new(l.tip.x, l.tip.z),
                hip_height: model[l.joints[0]].translation.y,
                reach: (reach[k].0, reach[k].1),
                width: reach[k].2,
                inward: inward[k],
            })
            .collect()
    } else {
        Vec::new()
    };
    GaitSet::for_legs(&legs, GaitChoice { hop: g.gait.hop, bound: g.gait.bound, lead: g.gait.lead })
}

/// The pieces of back and tail accessories that the limbs' sweeps
/// ([`crate::quality::Sweeps`]) would strike, a vertex less than 0.3% of the body length
/// outside them: plates and spikes one by one, a club with its knobs, a tuft, a sail or a shell
/// whole. Each entry is a part and its vertices to remove, in ascending part order.
fn struck_accessories(asm: &Assembly, length: f32) -> Vec<(usize, Vec<bool>)> {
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
fn locks_in_head(asm: &Assembly, k: usize, length: f32) -> Vec<bool> {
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

/// Whether a head's parts cross the body (part 0) farther than `reach` from the neck's tip
/// `anchor` (the zone [`crate::clash`] allows the head), or any other part already on, by more
/// than a quarter of [`crate::quality::PARTS_TOLERANCE`].
fn head_clashes(asm: &Assembly, head: &[(String, PartKind, PartMesh)], anchor: Vec3, reach: f32, length: f32) -> bool {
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

/// Replaces the body (part 0) with its midpoint subdivision, moving the other parts' indices
/// along; returns the subdivided straight body.
fn refine_body(asm: &mut Assembly, straight: &[Vec3]) -> Vec<Vec3> {
    let body = asm.parts[0].clone();
    let (nv, nt) = (body.vertices.end, body.triangles.end);
    let fine = crate::paint::subdivide(&crate::paint::Fine {
        positions: asm.positions[..nv].to_vec(),
        straight: straight.to_vec(),
        triangles: asm.triangles[..nt].to_vec(),
        joints: asm.joints[..nv].to_vec(),
        weights: asm.weights[..nv].to_vec(),
    });
    let dv = fine.positions.len() - nv;
    let dt = fine.triangles.len() - nt;
    let shift = dv as u32;
    asm.positions.splice(..nv, fine.positions);
    asm.joints.splice(..nv, fine.joints);
    asm.weights.splice(..nv, fine.weights);
    let rest: Vec<[u32; 3]> = asm.triangles[nt..].iter().map(|t| t.map(|i| i + shift)).collect();
    asm.triangles = fine.triangles;
    asm.triangles.extend(rest);
    asm.paint.splice(..nt, std::iter::repeat_n(None, nt + dt));
    for (k, part) in asm.parts.iter_mut().enumerate() {
        if k == 0 {
            part.vertices = 0..nv + dv;
            part.triangles = 0..nt + dt;
        } else {
            part.vertices = part.vertices.start + dv..part.vertices.end + dv;
            part.triangles = part.triangles.start + dt..part.triangles.end + dt;
        }
    }
    fine.straight
}

fn blend_point(mats: &[Affine3A], j: &[u16; INFLUENCES], w: &[f32; INFLUENCES], v: Vec3) -> Vec3 {
    let mut out = Vec3::ZERO;
    for k in 0..INFLUENCES {
        if w[k] > 0.0 {
            out += w[k] * mats[j[k] as usize].transform_point3(v);
        }
    }
    out
}

fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

/// Flat colours: belly colour underneath shading into the back colour, accent stripes across
/// the back, a little per-face variation for the faceted look. The head shades the same way,
/// tinted towards the accent; legs and arms are a darker back colour, wings a pale accent,
/// fins the accent.
fn colour_faces(
    g: &Genome,
    straight: &[Vec3],
    bent: &[Vec3],
    tris: &[[u32; 3]],
    parts: &[Part],
    paint: &[Option<[f32; 3]>],
) -> Vec<[f32; 3]> {
    let pal = g.palette;
    let centroid = |p: &[Vec3], t: &[u32; 3]| (p[t[0] as usize] + p[t[1] as usize] + p[t[2] as usize]) / 3.0;
    let mut out = vec![[0.0; 3]; tris.len()];
    let mut cells = crate::paint::NoiseCells::default();
    for part in parts {
        let (lo, hi) = if part.kind == PartKind::Body {
            ffd::bounds(&straight[part.vertices.clone()])
        } else {
            ffd::bounds(&bent[part.vertices.clone()])
        };
        let size = (hi - lo).max(Vec3::splat(1e-6));
        for i in part.triangles.clone() {
            let t = &tris[i];
            let c = if let Some(c) = paint[i] {
                c
            } else {
                match part.kind {
                    PartKind::Body => {
                        let cs = centroid(straight, t);
                        let rel = ((cs - lo) / size).clamp(Vec3::ZERO, Vec3::ONE);
                        crate::paint::body_colour_in(&mut cells, &g.paint, &pal, g.stripes, rel, cs, size.z)
                    }
                    PartKind::Head => {
                        let up = ((centroid(bent, t).y - lo.y) / size.y).clamp(0.0, 1.0);
                        lerp3(lerp3(pal.belly, pal.back, smoothstep(0.15, 0.55, up)), pal.accent, 0.15)
                    }
                    PartKind::Limb(LimbKind::Leg | LimbKind::Arm | LimbKind::HangingLeg) => {
                        let up = ((centroid(bent, t).y - lo.y) / size.y).clamp(0.0, 1.0);
                        pal.back.map(|x| x * (0.55 + 0.25 * up))
                    }
                    PartKind::Limb(LimbKind::Wing) => lerp3(pal.accent, pal.belly, 0.45),
                    _ => lerp3(pal.accent, pal.back, 0.25),
                }
            };
            // A deterministic hash of the face index gives ±4% shade.
            let h = ((i as u32).wrapping_mul(2_654_435_761) >> 16) as f32 / 65_536.0;
            let shade = 0.96 + 0.08 * h;
            out[i] = c.map(|x| (x * shade).clamp(0.0, 1.0));
        }
    }
    out
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
