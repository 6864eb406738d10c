//! Turns limb plans into parts: joints in the skeleton, geometry and skin in the one mesh,
//! and a [`Limb`] record each. Works in body space (before scaling, ground at `y = -ride`).
//!
//! The build's limbs stage (`build::limbs`) calls [`walking()`], [`flying()`] or [`swimming()`]
//! with the body's stations; each asks [`crate::attach`] where its limbs go and builds them
//! with [`crate::parts`]. The [`Assembly`] is the creature under construction that every
//! stage of the build from the bend to the placing adds to.

use glam::{Affine3A, Quat, Vec2, Vec3};

use crate::attach::walking::{Fixes, WalkInput, WalkPlan, knee_pole};
use crate::attach::{MIN_KNEE_ALONG, Station, flying, swimming, unfolded_share};
use crate::clash::{Probe, Soup};
use crate::creature::{Limb, LimbKind, Part, PartKind};
use crate::limb_genes::{DorsalStyle, FlyGenes, PectoralStyle, SwimGenes, WalkGenes};
use crate::parts::leg::{self, LegSpec, Tip};
use crate::parts::wing::{self, WingSpec};
use crate::parts::{PartMesh, fin};
use crate::quality::{bone_capsules, capsule_gap};
use crate::rig::Skeleton;
use crate::rig::autorig::{Side, Socket};
use crate::rig::skeleton::{Digits, joined};
use crate::rig::skin::INFLUENCES;

/// The creature under construction.
pub(crate) struct Assembly {
    pub skeleton: Skeleton,
    /// Model-space (body space) rest transforms, in step with the skeleton.
    pub model: Vec<Affine3A>,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub joints: Vec<[u16; INFLUENCES]>,
    pub weights: Vec<[f32; INFLUENCES]>,
    pub parts: Vec<Part>,
    pub limbs: Vec<Limb>,
    /// A colour for each triangle that its part painted itself.
    pub paint: Vec<Option<[f32; 3]>>,
}

impl Assembly {
    /// Appends a part's mesh; returns the part's index.
    pub fn add_part(&mut self, name: String, kind: PartKind, mesh: PartMesh, anchor: Option<Vec3>) -> usize {
        let v0 = self.positions.len();
        let t0 = self.triangles.len();
        self.positions.extend_from_slice(&mesh.positions);
        self.triangles.extend(mesh.triangles.iter().map(|t| t.map(|i| i + v0 as u32)));
        self.joints.extend_from_slice(&mesh.joints);
        self.weights.extend_from_slice(&mesh.weights);
        if mesh.colours.len() == mesh.triangles.len() {
            self.paint.extend(mesh.colours.iter().map(|c| Some(*c)));
        } else {
            self.paint.extend(std::iter::repeat_n(None, mesh.triangles.len()));
        }
        self.parts.push(Part {
            name,
            kind,
            anchor,
            vertices: v0..self.positions.len(),
            triangles: t0..self.triangles.len(),
        });
        self.parts.len() - 1
    }

    /// How much has been added so far, to take later additions back with [`Assembly::truncate`].
    pub fn mark(&self) -> Mark {
        Mark {
            vertices: self.positions.len(),
            triangles: self.triangles.len(),
            parts: self.parts.len(),
            limbs: self.limbs.len(),
            joints: self.skeleton.len(),
        }
    }

    /// Takes back everything added since `mark`: vertices, triangles, parts, limbs and joints.
    pub fn truncate(&mut self, mark: &Mark) {
        self.positions.truncate(mark.vertices);
        self.joints.truncate(mark.vertices);
        self.weights.truncate(mark.vertices);
        self.triangles.truncate(mark.triangles);
        self.paint.truncate(mark.triangles);
        self.parts.truncate(mark.parts);
        self.limbs.truncate(mark.limbs);
        self.skeleton.names.truncate(mark.joints);
        self.skeleton.parents.truncate(mark.joints);
        self.skeleton.rest.truncate(mark.joints);
        self.model.truncate(mark.joints);
    }

    /// Removes the vertices of part `part` marked in `gone` (indexed from the part's first
    /// vertex) with every triangle that uses one, moving the later parts' indices along; a
    /// part left without triangles is removed, and the limbs' part numbers follow.
    pub fn remove_vertices(&mut self, part: usize, gone: &[bool]) {
        let p = self.parts[part].clone();
        let v0 = p.vertices.start;
        let mut map = vec![u32::MAX; p.vertices.len()];
        let mut kept = 0u32;
        for (i, g) in gone.iter().enumerate() {
            if !g {
                map[i] = v0 as u32 + kept;
                kept += 1;
            }
        }
        let dv = p.vertices.len() - kept as usize;
        let keep = |i: usize| !gone[i - v0];
        let positions: Vec<Vec3> = p.vertices.clone().filter(|&i| keep(i)).map(|i| self.positions[i]).collect();
        let joints: Vec<[u16; INFLUENCES]> = p.vertices.clone().filter(|&i| keep(i)).map(|i| self.joints[i]).collect();
        let weights: Vec<[f32; INFLUENCES]> =
            p.vertices.clone().filter(|&i| keep(i)).map(|i| self.weights[i]).collect();
        let (tris, paint): (Vec<[u32; 3]>, Vec<Option<[f32; 3]>>) = p
            .triangles
            .clone()
            .filter(|&t| self.triangles[t].iter().all(|&i| keep(i as usize)))
            .map(|t| (self.triangles[t].map(|i| map[i as usize - v0]), self.paint[t]))
            .unzip();
        let dt = p.triangles.len() - tris.len();
        self.positions.splice(p.vertices.clone(), positions);
        self.joints.splice(p.vertices.clone(), joints);
        self.weights.splice(p.vertices.clone(), weights);
        self.triangles.splice(p.triangles.clone(), tris);
        self.paint.splice(p.triangles.clone(), paint);
        let t_end = p.triangles.end - dt;
        for t in &mut self.triangles[t_end..] {
            *t = t.map(|i| i - dv as u32);
        }
        self.parts[part].vertices = v0..p.vertices.end - dv;
        self.parts[part].triangles = p.triangles.start..t_end;
        for later in &mut self.parts[part + 1..] {
            later.vertices = later.vertices.start - dv..later.vertices.end - dv;
            later.triangles = later.triangles.start - dt..later.triangles.end - dt;
        }
        if self.parts[part].triangles.is_empty() {
            self.parts.remove(part);
            for l in &mut self.limbs {
                if l.part > part {
                    l.part -= 1;
                }
            }
        }
    }

    fn position(&self, joint: usize) -> Vec3 {
        Vec3::from(self.model[joint].translation)
    }

    /// Volume and centre of mass, projected as `(x, z)`, of the parts added so far.
    pub fn centre_of_mass(&self) -> (f32, Vec2) {
        // Signed tetrahedra add up over closed parts, so the whole mesh is one sum.
        let (vol, c) = crate::geometry::volume_centroid(&self.positions, &self.triangles);
        (vol, Vec2::new(c.x, c.z))
    }
}

/// The sizes of an [`Assembly`] at one moment.
pub(crate) struct Mark {
    vertices: usize,
    triangles: usize,
    parts: usize,
    limbs: usize,
    joints: usize,
}

/// What limb placement knows of the body.
pub(crate) struct BodyInfo<'a> {
    pub stations: Vec<Station>,
    pub sockets: &'a [Socket],
    pub spine: &'a [usize],
    /// Station index of the middle spine bone.
    pub centre_station: usize,
    /// Spine index of the middle spine bone.
    pub centre_spine: usize,
    pub length: f32,
    pub ride: f32,
    /// Tail vertex position.
    pub tail_tip: Vec3,
}

impl BodyInfo<'_> {
    fn socket(&self, station: usize, side: Side) -> &Socket {
        let k = self.stations[station].spine_index;
        let i = (k - 1) * 3
            + match side {
                Side::Left => 0,
                Side::Right => 1,
                Side::Top => 2,
            };
        &self.sockets[i]
    }

    fn joint(&self, station: usize) -> usize {
        self.spine[self.stations[station].spine_index]
    }

    fn ground(&self) -> f32 {
        -self.ride + 1e-4 * self.length
    }
}

fn mirror(v: Vec3, side: Side) -> Vec3 {
    if side == Side::Right { Vec3::new(-v.x, v.y, v.z) } else { v }
}

const SIDES: [Side; 2] = [Side::Left, Side::Right];

/// Legs and arms of a walker.
pub(crate) fn walking(asm: &mut Assembly, info: &BodyInfo, g: &WalkGenes, speed_factor: f32, fixes: Fixes) -> WalkPlan {
    let (volume, com) = asm.centre_of_mass();
    let mut genes = *g;
    let plan_with = |genes: &WalkGenes| {
        let input = WalkInput {
            stations: &info.stations,
            centre: info.centre_spine,
            body_length: info.length,
            ride_height: info.ride,
            com,
            volume,
            genes,
            speed_factor,
        };
        crate::attach::walking::plan(&input, fixes)
    };
    let mut plan = plan_with(&genes);
    let ground = info.ground();
    let spec = |pair: usize, p: &crate::attach::walking::PlannedPair, side: Side| {
        let d = p.dims;
        let hip = info.socket(p.station, side).position;
        let sx = if side == Side::Right { -1.0 } else { 1.0 };
        LegSpec {
            prefix: joined(&["leg", Digits::new(pair, 0).as_str()]),
            side,
            parent: info.joint(p.station),
            hip,
            target: Vec3::new(sx * d.foot_x, ground + d.pad, hip.z),
            upper: d.upper,
            lower: d.lower,
            pole: knee_pole(g.legs.knee, side),
            radius: d.radius,
            foot_radius: d.foot_radius,
            tip: Tip::Foot { ground, half_length: d.foot_length, hock: d.hock },
        }
    };
    // A digitigrade leg stands higher on its ankle, and its knee with it: where a knee would
    // cross the body, the legs are planned again on half the hock, or flat on their feet.
    if plan.legs.iter().any(|p| p.dims.hock > 0.0) {
        let body = body_soup(asm);
        for share in [0.5, 0.0] {
            let clear = plan.legs.iter().enumerate().all(|(pair, p)| {
                if p.dims.hock == 0.0 {
                    return true;
                }
                let s = spec(pair, p, Side::Left);
                let mark = asm.mark();
                let mut mesh = PartMesh::default();
                leg::build(&s, &mut asm.skeleton, &mut asm.model, &mut mesh);
                asm.truncate(&mark);
                !in_body(&body, &Probe::new(&soup(&mesh)), s.hip, s.upper + s.radius, info.length)
            });
            if clear {
                break;
            }
            genes.legs.digitigrade = share * g.legs.digitigrade;
            plan = plan_with(&genes);
        }
    }
    for (pair, p) in plan.legs.iter().enumerate() {
        for side in SIDES {
            let d = p.dims;
            add_leg(
                asm,
                &spec(pair, p, side),
                LimbKind::Leg,
                pair,
                p.spine_index,
                d.step,
                d.half_extent,
                d.foot_length,
            );
        }
    }
    if let Some(a) = plan.arms {
        let d = a.dims;
        for side in SIDES {
            let hip = info.socket(a.station, side).position;
            let dir = mirror(Vec3::new(0.15, -0.7, 0.35).normalize(), side);
            let mut target = hip + dir * (g.legs.reach * d.length);
            target.y = target.y.max(ground + 0.1 * info.stations[a.station].height + d.foot_radius);
            // Raising the hand off the ground brings it nearer the shoulder: keep the elbow
            // between shoulder and hand, the arm never folded back through itself.
            let reach = target.distance(hip) / d.length;
            let share = unfolded_share(g.legs.upper, reach, MIN_KNEE_ALONG, 1.0 - MIN_KNEE_ALONG);
            let (upper, lower) =
                if share == g.legs.upper { (d.upper, d.lower) } else { (share * d.length, (1.0 - share) * d.length) };
            let spec = LegSpec {
                prefix: "arm0".into(),
                side,
                parent: info.joint(a.station),
                hip,
                target,
                upper,
                lower,
                pole: Vec3::new(0.0, -0.2, -1.0).normalize(),
                radius: d.radius,
                foot_radius: d.foot_radius,
                tip: Tip::Hand,
            };
            add_leg(asm, &spec, LimbKind::Arm, 0, a.spine_index, d.step, d.half_extent, d.foot_radius);
        }
    }
    plan
}

#[allow(clippy::too_many_arguments)]
fn add_leg(
    asm: &mut Assembly,
    spec: &LegSpec,
    kind: LimbKind,
    pair: usize,
    spine_index: usize,
    step: f32,
    half_extent: f32,
    foot_length: f32,
) {
    let mut mesh = leg_mesh();
    let j = leg::build(spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
    add_built_leg(asm, spec, (j, mesh), kind, pair, spine_index, step, half_extent, foot_length);
}

/// [`add_leg`] of a leg already built from `spec` (its joints `j`, the last the skeleton
/// holds, and its mesh): its part and its [`Limb`].
#[allow(clippy::too_many_arguments)]
fn add_built_leg(
    asm: &mut Assembly,
    spec: &LegSpec,
    (j, mesh): (leg::LegJoints, PartMesh),
    kind: LimbKind,
    pair: usize,
    spine_index: usize,
    step: f32,
    half_extent: f32,
    foot_length: f32,
) {
    let name = format!("{}_{}", spec.prefix, spec.side.suffix());
    let part = asm.add_part(name.clone(), PartKind::Limb(kind), mesh, Some(spec.hip));
    let tip = asm.position(j.tip);
    asm.limbs.push(Limb {
        kind,
        name,
        pair,
        side: Some(spec.side),
        spine_index,
        joints: vec![j.upper, j.lower, j.tip],
        part,
        root: spec.hip,
        tip,
        lengths: vec![spec.upper, spec.lower],
        radius: spec.radius,
        foot_radius: spec.foot_radius,
        foot_length,
        step,
        half_extent,
        pole: spec.pole,
        hock: if let leg::Tip::Foot { hock, .. } = spec.tip { hock } else { 0.0 },
    });
}

/// A chain limb (wing or fin) before its part and bone lengths are known.
struct ChainLimb {
    kind: LimbKind,
    name: String,
    pair: usize,
    side: Option<Side>,
    spine_index: usize,
    chain: Vec<usize>,
    root: Vec3,
    tip: Vec3,
    thickness: f32,
}

fn chain_limb(asm: &mut Assembly, c: ChainLimb, mesh: PartMesh) {
    let part = asm.add_part(c.name.clone(), PartKind::Limb(c.kind), mesh, Some(c.root));
    let last = *c.chain.last().expect("chains have a joint");
    let mut lengths: Vec<f32> = c.chain.windows(2).map(|w| asm.position(w[0]).distance(asm.position(w[1]))).collect();
    lengths.push(asm.position(last).distance(c.tip));
    asm.limbs.push(Limb {
        kind: c.kind,
        name: c.name,
        pair: c.pair,
        side: c.side,
        spine_index: c.spine_index,
        joints: c.chain,
        part,
        root: c.root,
        tip: c.tip,
        lengths,
        radius: c.thickness,
        foot_radius: 0.0,
        foot_length: 0.0,
        step: 0.0,
        half_extent: 0.0,
        pole: Vec3::ZERO,
        hock: 0.0,
    });
}

/// Wings and hanging legs of a flyer.
pub(crate) fn flying(asm: &mut Assembly, info: &BodyInfo, g: &FlyGenes) {
    let plan = flying::plan(&info.stations, info.centre_station, info.length, g);
    let body = body_soup(asm);
    let l = info.length;
    let ws = g.wing_scale;
    let (span, chord, thick) = if g.wing.buzzing() {
        (flying::BUZZ_SPAN * l * ws[0], flying::chord(g.wing) * l * ws[2], 0.012 * l * ws[1])
    } else {
        (flying::BIRD_SPAN * l * ws[0], flying::chord(g.wing) * l * ws[0], 0.015 * l * ws[0])
    };
    let spec = |station: usize, side: Side, dihedral: f32| {
        let socket = if g.wing.buzzing() { info.socket(station, Side::Top) } else { info.socket(station, side) };
        WingSpec {
            prefix: "wing0".into(),
            style: g.wing,
            side,
            parent: info.joint(station),
            root: socket.position,
            span,
            chord,
            thickness: thick,
            dihedral,
        }
    };
    // Wings whose span passes through the body beyond their root (an insect's on the top of a
    // wide back) rise in steps of 4°, to at most 60°, until they clear it; an insect's that
    // still reach the body (a tail curled up over the back, a neck rising in front) move to
    // the nearest bone of the front half where they clear it, else stay, raised 60°.
    let max = 60f32.to_radians();
    let steps = ((max - wing::DIHEDRAL) / 4f32.to_radians()).round() as usize;
    let mut stations = vec![plan.wing_station];
    if g.wing.buzzing() {
        let mut others: Vec<usize> = (0..=info.centre_station.min(info.stations.len() - 1))
            .filter(|&i| i != plan.wing_station && info.stations[i].width > 0.0)
            .collect();
        others.sort_by_key(|&i| i.abs_diff(plan.wing_station));
        stations.extend(others);
    }
    // An insect's wings also keep clear of its hanging legs where they will hang: each
    // pair's left leg at each of the turns below (built when first needed), with whether it
    // clears the belly there.
    let turned = |k: usize, sx: f32| Quat::from_rotation_z(sx * (5 * k) as f32 * std::f32::consts::PI / 180.0);
    let mut legs: Vec<Vec<Option<(Soup, bool)>>> =
        if g.wing.buzzing() { vec![vec![None; LEG_TURNS + 1]; plan.legs.len()] } else { Vec::new() };
    let mut choice = (plan.wing_station, max);
    'search: for &station in &stations {
        for k in 0..=steps {
            let dihedral = (wing::DIHEDRAL + k as f32 * 4f32.to_radians()).min(max);
            let spec = spec(station, Side::Left, dihedral);
            let mark = asm.mark();
            let mut mesh = PartMesh::default();
            wing::build(&spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
            let zone = span_zone(&mesh, spec.root, 1.0, dihedral, span);
            let eps = crate::clash::EPS * l;
            let tolerance = 0.25 * crate::quality::PARTS_TOLERANCE * l;
            asm.truncate(&mark);
            let wing = soup(&mesh);
            let wing = Probe::new(&wing);
            let mut clear = !in_body(&body, &wing, spec.root, zone, l);
            for (pair, turns) in legs.iter_mut().enumerate() {
                if !clear {
                    break;
                }
                // Some turn that clears the belly clears this wing, or none clears the belly.
                let h = &plan.legs[pair];
                let (mut fits, mut any) = (false, false);
                for (k, slot) in turns.iter_mut().enumerate() {
                    let (leg, free) = slot.get_or_insert_with(|| {
                        let (_, m, _) =
                            hanging_leg(asm, info, (pair, h), turned(k, 1.0) * pair_foot(h, Side::Left), Side::Left);
                        let free =
                            hanging_free(asm, info, (pair, h), (turned(k, 1.0), Side::Left), HANGING_GAP, &body, l);
                        (Soup::new(soup(&m)), free)
                    });
                    if *free {
                        any = true;
                        if !wing.crosses_beyond(leg, &[], eps, tolerance) {
                            fits = true;
                            break;
                        }
                    }
                }
                clear = fits || !any;
            }
            if clear {
                choice = (station, dihedral);
                break 'search;
            }
        }
    }
    let (wing_station, dihedral) = choice;
    for side in SIDES {
        let spec = spec(wing_station, side, dihedral);
        let sx = if side == Side::Right { -1.0 } else { 1.0 };
        let mut mesh = PartMesh::default();
        let chain = wing::build(&spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
        let tip = spec.root + Vec3::new(sx * span * dihedral.cos(), span * dihedral.sin(), 0.0);
        let limb = ChainLimb {
            kind: LimbKind::Wing,
            name: format!("wing0_{}", side.suffix()),
            pair: 0,
            side: Some(side),
            spine_index: info.stations[wing_station].spine_index,
            chain,
            root: spec.root,
            tip,
            thickness: thick,
        };
        chain_limb(asm, limb, mesh);
    }
    // An insect's wings, which its hanging legs keep clear of.
    let wings: Vec<Soup> = if g.wing.buzzing() {
        asm.limbs
            .iter()
            .filter(|w| w.kind == LimbKind::Wing)
            .map(|w| Soup::of_mesh(&asm.positions, &asm.triangles[asm.parts[w.part].triangles.clone()]))
            .collect()
    } else {
        Vec::new()
    };
    // The hanging legs placed so far: hip, knee and foot, and the thigh's radius.
    let mut placed: Vec<([Vec3; 3], f32)> = Vec::new();
    for (pair, h) in plan.legs.iter().enumerate() {
        for side in SIDES {
            let sx = if side == Side::Right { -1.0 } else { 1.0 };
            // A hanging leg whose knee, shin or foot passes through the belly swings out
            // sideways in steps of 5°, to at most 60°, until it clears it, the legs placed
            // before it and its own mirror image (the other side's), and an insect's wings
            // (else until it clears the belly and the legs, else the belly, else not at all;
            // then thinner where the legs still meet).
            // Each with its hip, knee and foot; the one that clears all with its mesh, kept
            // to add as it is.
            // First with a gap to the belly ([`HANGING_GAP`]); where no turn keeps one, without.
            let (mut best, mut apart, mut body_only) = (None, None, None);
            for gap in [HANGING_GAP, 1.0] {
                for k in 0..=LEG_TURNS {
                    // An insect's left leg was tested against the belly at this turn already,
                    // if its wings were tested against it there: the same leg, the same test.
                    let tested = if side == Side::Left && gap == HANGING_GAP {
                        legs.get(pair).and_then(|t| t[k].as_ref())
                    } else {
                        None
                    };
                    let free = tested.map_or_else(
                        || hanging_free(asm, info, (pair, h), (turned(k, sx), side), gap, &body, l),
                        |(_, free)| *free,
                    );
                    if !free {
                        continue;
                    }
                    let (spec, mesh, bones) =
                        hanging_leg(asm, info, (pair, h), turned(k, sx) * pair_foot(h, side), side);
                    body_only = body_only.or(Some((spec.clone(), bones)));
                    if clear_of_legs(&placed, bones, h.radius, l) {
                        apart = apart.or(Some((spec.clone(), bones)));
                        if !(g.wing.buzzing() && in_wing(&wings, &Probe::new(&soup(&mesh)), l)) {
                            best = Some((spec, mesh, bones));
                            break;
                        }
                    }
                }
                if body_only.is_some() {
                    break;
                }
            }
            let spine_index = info.stations[h.station].spine_index;
            let radius = if let Some((spec, mesh, [_, knee, tip])) = best {
                // Shaped on the joints it now gets.
                let j = leg::joints(&spec, (knee, tip), &mut asm.skeleton, &mut asm.model);
                add_built_leg(asm, &spec, (j, mesh), LimbKind::HangingLeg, pair, spine_index, 0.0, 0.0, 0.0);
                spec.radius
            } else {
                let legs_clear = apart.is_some();
                let (mut spec, bones) = apart.or(body_only).unwrap_or_else(|| {
                    let (spec, _, bones) = hanging_leg(asm, info, (pair, h), pair_foot(h, side), side);
                    (spec, bones)
                });
                if !legs_clear {
                    // Legs hanging in under a narrow body that no turn parts (knees leaning in
                    // towards the midline): thinner, by 5% at a time, until they clear, to at
                    // most half their thickness.
                    let mut r = h.radius;
                    while r > 0.5 * h.radius && !clear_of_legs(&placed, bones, r, l) {
                        r *= 0.95;
                    }
                    spec.radius = r;
                    spec.foot_radius = 1.1 * r;
                }
                add_leg(asm, &spec, LimbKind::HangingLeg, pair, spine_index, 0.0, 0.0, 0.0);
                spec.radius
            };
            let j = &asm.limbs[asm.limbs.len() - 1].joints;
            placed.push(([asm.position(j[0]), asm.position(j[1]), asm.position(j[2])], radius));
        }
    }
}

/// How much thicker than it is a hanging leg is when tested against the belly: the leg keeps
/// a gap to it, as a turn's bend of the neck and tail, a climb's pitch and a landing carry
/// the belly's skin a little towards the legs (over 1,000 flyers' baked clips, six whose legs
/// cleared the belly at rest crossed it in those clips, by up to 0.9% of the body length).
const HANGING_GAP: f32 = 1.5;

/// Whether hanging leg pair `h`'s leg on `side`, its foot turned by `turn`, clears the body
/// `body` at rest, `gap` times as thick as it is ([`in_body`]).
fn hanging_free(
    asm: &Assembly,
    info: &BodyInfo,
    (pair, h): (usize, &flying::HangingPair),
    (turn, side): (Quat, Side),
    gap: f32,
    body: &Soup,
    length: f32,
) -> bool {
    let fat = flying::HangingPair { radius: gap * h.radius, ..*h };
    let (_, mesh, _) = hanging_leg(asm, info, (pair, &fat), turn * pair_foot(h, side), side);
    let hip = info.socket(h.station, side).position;
    !in_body(body, &Probe::new(&soup(&mesh)), hip, h.upper + h.radius, length)
}

/// Steps of 5° a hanging leg may swing out to clear the belly and an insect's wings.
const LEG_TURNS: usize = 12;

/// A hanging leg's rest foot offset from its hip on `side`.
fn pair_foot(h: &flying::HangingPair, side: Side) -> Vec3 {
    mirror(h.foot, side)
}

/// Hanging leg pair `pair`, `h`, on `side` with its foot at `foot` from the hip: its spec, its
/// mesh and its hip, knee and foot, shaped on the joints it would get next (the assembly is
/// unchanged: [`leg::joints`] adds them, where it is kept).
fn hanging_leg(
    asm: &Assembly,
    info: &BodyInfo,
    (pair, h): (usize, &flying::HangingPair),
    foot: Vec3,
    side: Side,
) -> (LegSpec, PartMesh, [Vec3; 3]) {
    let hip = info.socket(h.station, side).position;
    let spec = LegSpec {
        prefix: joined(&["leg", Digits::new(pair, 0).as_str()]),
        side,
        parent: info.joint(h.station),
        hip,
        target: hip + foot,
        upper: h.upper,
        lower: h.length - h.upper,
        pole: mirror(h.pole, side),
        radius: h.radius,
        foot_radius: 1.1 * h.radius,
        tip: Tip::HangingFoot,
    };
    // The joints [`leg::joints`] would add, and where (a joint's rest position is where it
    // is put).
    let (knee, tip) = leg::rest_pose(&spec);
    let next = asm.skeleton.len();
    let j = leg::LegJoints { upper: next, lower: next + 1, tip: next + 2, knee };
    let mut mesh = leg_mesh();
    leg::shape(&spec, &j, tip, &mut mesh);
    (spec, mesh, [hip, knee, tip])
}

/// Whether a hanging leg with hip, knee and foot `bones` and thigh radius `radius` clears the
/// legs `placed` and its own mirror image across the midline, bone by bone, as
/// [`crate::quality::limb_clearance`] measures legs (capsules of the thigh's radius and 0.7 of
/// it for the shin), with a millionth of the body's `length` to spare for the roundings of
/// the skeleton's rest pose: two legs of a narrow body hanging in under it would otherwise
/// cross.
fn clear_of_legs(placed: &[([Vec3; 3], f32)], bones: [Vec3; 3], radius: f32, length: f32) -> bool {
    let mirrored = bones.map(|p| Vec3::new(-p.x, p.y, p.z));
    let mine = bone_capsules(bones, radius);
    std::iter::once((mirrored, radius)).chain(placed.iter().copied()).all(|(other, r)| {
        let theirs = bone_capsules(other, r);
        mine.iter().all(|&a| theirs.iter().all(|&b| capsule_gap(a, b) >= 1e-6 * length))
    })
}

/// An empty mesh with room for a leg's (four prisms: 52 vertices and 88 triangles with a
/// hand or a hanging foot, a few more with a foot), so that building one grows no list prism
/// by prism.
fn leg_mesh() -> PartMesh {
    PartMesh {
        positions: Vec::with_capacity(64),
        triangles: Vec::with_capacity(112),
        joints: Vec::with_capacity(64),
        weights: Vec::with_capacity(64),
        colours: Vec::new(),
    }
}

/// A fin's mesh (built and taken back, so the assembly is unchanged).
fn fin_mesh(asm: &mut Assembly, spec: &fin::FinSpec) -> PartMesh {
    let mark = asm.mark();
    let mut mesh = PartMesh::default();
    fin::build(spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
    asm.truncate(&mark);
    mesh
}

/// A mesh's triangles as corners.
fn soup(mesh: &PartMesh) -> Vec<[Vec3; 3]> {
    mesh.triangles.iter().map(|t| t.map(|i| mesh.positions[i as usize])).collect()
}

/// The body's (part 0's) triangles as corners.
fn body_soup(asm: &Assembly) -> Soup {
    Soup::of_mesh(&asm.positions, &asm.triangles[asm.parts[0].triangles.clone()])
}

/// Whether a limb's mesh crosses the body's triangles `body` beyond `reach` of its root (the zone
/// [`crate::clash`] allows it) by more than a quarter of
/// [`crate::quality::PARTS_TOLERANCE`].
fn in_body(body: &Soup, limb: &Probe<'_>, root: Vec3, reach: f32, length: f32) -> bool {
    let eps = crate::clash::EPS * length;
    limb.crosses_beyond(body, &[(root, reach)], eps, 0.25 * crate::quality::PARTS_TOLERANCE * length)
}

/// Whether a limb's triangles cross one of the wings `wings` by more than a quarter of
/// [`crate::quality::PARTS_TOLERANCE`].
fn in_wing(wings: &[Soup], limb: &Probe<'_>, length: f32) -> bool {
    let eps = crate::clash::EPS * length;
    wings.iter().any(|w| limb.crosses_beyond(w, &[], eps, 0.25 * crate::quality::PARTS_TOLERANCE * length))
}

/// A wing's attachment zone: [`crate::clash::ATTACH_REACH`] times its root section.
fn span_zone(mesh: &PartMesh, root: Vec3, sx: f32, dihedral: f32, span: f32) -> f32 {
    let u = Vec3::new(sx * dihedral.cos(), dihedral.sin(), 0.0) * span;
    crate::clash::ATTACH_REACH * crate::clash::root_section(&mesh.positions, root, u)
}

/// How much longer than its chord a dorsal fin keeps clear of the tail fin at rest: the body
/// wave and a turn's bend swing the tail fin up to a dorsal fin's trailing edge. Over 1,000
/// swimmers' baked clips, one sail (swimmer 390's) crossed the tail fin in `swim` and both
/// turns; at 5% longer, 18 swimmers of 1,000 have a dorsal fin a tenth smaller, and none crosses.
const DORSAL_TAIL_REACH: f32 = 1.05;

/// Fins of a swimmer.
pub(crate) fn swimming(asm: &mut Assembly, info: &BodyInfo, g: &SwimGenes) {
    let nose = asm.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
    let plan = swimming::plan(&info.stations, info.length, nose, g);
    let l = info.length;
    let t = &g.tail;
    let last = info.spine.len() - 1;
    let (span, chord) = fin::tail_size(t.style);
    let tail_spec = fin::FinSpec {
        prefix: "tailfin".into(),
        suffix: String::new(),
        parent: info.spine[last],
        root: info.tail_tip,
        span: Vec3::NEG_Z * (span * l * t.scale[0]),
        chord: Vec3::Y * (chord * l * t.scale[2]),
        thickness: 0.015 * l * t.scale[1],
        outline: fin::tail(t.style),
        bones: fin::TAIL_FIN_BONES,
    };
    let tail_fin = Soup::new(soup(&fin_mesh(asm, &tail_spec)));
    let (eps, tolerance) = (crate::clash::EPS * l, 0.25 * crate::quality::PARTS_TOLERANCE * l);
    let mut dorsals: Vec<Soup> = Vec::new();
    for f in &plan.dorsal {
        let gene = &g.dorsal[f.gene];
        let root = info.socket(f.station, Side::Top).position;
        // A dorsal fin that reaches back into the tail fin (over a tail bent up; with its chord
        // [`DORSAL_TAIL_REACH`] longer) or into the dorsal fin before it shrinks in steps of 10%,
        // to at most a quarter of its size, until it clears them; one that clears them at no size
        // (its root under the fin before it) is left out, and the fins after it take its number.
        let i = dorsals.len();
        let mut size = 1.0f32;
        let spec = loop {
            let spec = fin::FinSpec {
                prefix: format!("fin_dorsal{i}"),
                suffix: String::new(),
                parent: info.joint(f.station),
                root,
                span: Vec3::Y * (size * f.span),
                chord: Vec3::NEG_Z * (size * f.chord),
                thickness: 0.015 * l * gene.scale[1],
                outline: fin::dorsal(gene.style == DorsalStyle::Shark),
                bones: fin::FIN_BONES,
            };
            let fin = soup(&fin_mesh(asm, &spec));
            let clear = |other: &Soup| !crate::clash::crosses_beyond(&fin, other, &[], eps, tolerance);
            let long = fin::FinSpec { chord: spec.chord * DORSAL_TAIL_REACH, ..spec.clone() };
            let clear_tail =
                !crate::clash::crosses_beyond(&soup(&fin_mesh(asm, &long)), &tail_fin, &[], eps, tolerance);
            if clear_tail && dorsals.iter().all(clear) {
                dorsals.push(Soup::new(fin));
                break Some(spec);
            }
            if size < 0.25 {
                break None;
            }
            size -= 0.1;
        };
        if let Some(spec) = spec {
            add_fin(asm, &spec, LimbKind::DorsalFin, i, None, info.stations[f.station].spine_index);
        }
    }
    // A pectoral fin that reaches back into the one behind it on its side shrinks the same way.
    let mut pectorals: Vec<Soup> = Vec::new();
    for (i, f) in plan.pectoral.iter().enumerate() {
        let gene = &g.pectoral[f.gene];
        let spec = |side: Side, size: f32| fin::FinSpec {
            prefix: format!("fin_pectoral{i}"),
            suffix: format!("_{}", side.suffix()),
            parent: info.joint(f.station),
            root: info.socket(f.station, side).position,
            span: mirror(Vec3::new(1.0, -0.45, -0.25).normalize(), side) * (size * f.span),
            chord: Vec3::NEG_Z * (size * f.chord),
            thickness: 0.012 * l * gene.scale[1],
            outline: fin::pectoral(gene.style == PectoralStyle::Blade),
            bones: fin::FIN_BONES,
        };
        let mut size = 1.0f32;
        loop {
            let fin = soup(&fin_mesh(asm, &spec(Side::Left, size)));
            let clear = |other: &Soup| !crate::clash::crosses_beyond(&fin, other, &[], eps, tolerance);
            if size < 0.55 || pectorals.iter().all(clear) {
                pectorals.push(Soup::new(fin));
                break;
            }
            size -= 0.1;
        }
        for side in SIDES {
            add_fin(asm, &spec(side, size), LimbKind::PectoralFin, i, Some(side), info.stations[f.station].spine_index);
        }
    }
    add_fin(asm, &tail_spec, LimbKind::TailFin, 0, None, last);
}

fn add_fin(
    asm: &mut Assembly,
    spec: &fin::FinSpec,
    kind: LimbKind,
    pair: usize,
    side: Option<Side>,
    spine_index: usize,
) {
    let mut mesh = PartMesh::default();
    let chain = fin::build(spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
    let name = format!("{}{}", spec.prefix, spec.suffix);
    let limb = ChainLimb {
        kind,
        name,
        pair,
        side,
        spine_index,
        chain,
        root: spec.root,
        tip: spec.root + spec.span,
        thickness: spec.thickness,
    };
    chain_limb(asm, limb, mesh);
}
