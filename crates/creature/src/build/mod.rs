//! The body pipeline of thesis 4.1, as one pure function of the genome: blend, FFD, auto-rig,
//! sockets, skinning, spine bend, head, accessories, ride height, limbs, paint, scale and speed.

use glam::{Affine3A, Quat, Vec3};

use crate::assemble::{self, Assembly, BodyInfo};
use crate::attach::Station;
use crate::attach::walking::Fixes;
use crate::body::base;
use crate::body::ffd::{self, CREATURE_DEGREE, Lattice};
use crate::creature::{Creature, LimbKind, Mesh, Motion, PartKind};
use crate::genome::{Genome, GenomeError, Kind};
use crate::limb_genes::Limbs;
use crate::parts::PartMesh;
use crate::rig::autorig::{self, SPINE_INSET};
use crate::rig::skin::{self, INFLUENCES};

mod accessories;
mod bend;
mod head;
mod motion;
mod paint;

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
    let head_size = crate::head::HeadSize::new(&g.head, g.head_size, beak, insect, length, neck_width, body_width);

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
        let frame = crate::head::HeadFrame::facing(
            m.transform_point3(rig.points[0]),
            m.transform_vector3((front - back).normalize()),
        );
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
        *v = bend::blend_point(&skin_mats, j, w, *v);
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
    let colours = crate::head::HeadColours {
        skin: paint::lerp3(pal.back, pal.accent, 0.12),
        jaw: pal.belly,
        dark: paint::lerp3(pal.back, [0.02; 3], 0.8),
        accent: paint::lerp3(pal.accent, pal.back, 0.3),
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
        let inside = |frame: &crate::head::HeadFrame| {
            let cc = head_size.cranium_centre();
            crate::geometry::contains(frame.at(cc), body_p, body_t)
                || crate::head::eye_places(&g.head, kind, beak, &head_size, frame)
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
                &head_size,
                &frame,
                tip,
                &mut asm.skeleton,
                &mut asm.model,
                &colours,
                &mut head_parts,
            );
            if steps < 30 && head::head_clashes(asm, &head_parts, frame.origin, head_size.width, length) {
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
    let main = paint::lerp3(paint::lerp3(pal.back, pal.accent, tint), [0.0; 3], 0.1);
    let acc_colours = crate::accessories::AccessoryColours {
        main,
        dark: paint::lerp3(main, [0.02; 3], 0.55),
        keratin: g.head.keratin,
        leg: pal.back.map(|x| x * 0.6),
    };
    let grow_accessories = |asm: &mut Assembly, head: Option<&crate::HeadInfo>| {
        let nv = asm.parts[0].vertices.end;
        let mut out = Vec::new();
        let surface = crate::accessories::BodySurface {
            positions: &asm.positions[..nv],
            joints: &asm.joints[..nv],
            weights: &asm.weights[..nv],
            length,
            head: head.map(|h| (h.centre, MANE_HEAD_ROOM * h.width.max(0.5 * h.length))),
        };
        crate::accessories::grow(&g.accessories, kind, &surface, &acc_colours, &mut out);
        for (name, kind, mesh) in out {
            let k = asm.add_part(name, kind, mesh, None);
            if kind == PartKind::Mane {
                let gone = accessories::locks_in_head(asm, k, length);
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
                let mut struck = accessories::struck_accessories(&asm, length);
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
        for (k, gone) in accessories::struck_accessories(&asm, length).iter().rev() {
            asm.remove_vertices(*k, gone);
        }
    }
    // Toes, claws or hooves on the standing legs' feet.
    if kind == Kind::Walking && g.accessories.feet != crate::accessories::FootStyle::Pad {
        let ground = -ride + 1e-4 * length;
        let sites: Vec<(usize, String, crate::accessories::FootSite)> = asm
            .limbs
            .iter()
            .enumerate()
            .filter(|(_, l)| l.kind == LimbKind::Leg)
            .map(|(i, l)| {
                let site = crate::accessories::FootSite {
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
            if let Some((prefix, mesh)) = crate::accessories::foot(&g.accessories, &site, &acc_colours) {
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
    let straight_body = paint::refine_body(&mut asm, &straight_body);
    let face_colors = paint::colour_faces(g, &straight_body, &asm.positions, &asm.triangles, &asm.parts, &asm.paint);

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
    let reach = motion::foot_reach(&limbs, &parts, &asm.positions, &place);
    let inward = motion::inward_room(&limbs, &parts, &asm.positions, &place, &reach);
    let gaits = motion::gait_set(g, &limbs, &skeleton, &reach, &inward);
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
        Kind::Swimming => c.motion.swim = Some(motion::swim_rig(&c)),
        Kind::Flying => {
            let rig = motion::fly_rig(&c);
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
