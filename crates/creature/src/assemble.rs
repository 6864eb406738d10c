//! Turns limb plans into parts: joints in the skeleton, geometry and skin in the one mesh,
//! and a [`Limb`] record each. Works in body space (before scaling, ground at `y = -ride`).

use glam::{Affine3A, Vec2, Vec3};

use crate::attach::walking::{Fixes, WalkInput, WalkPlan};
use crate::attach::{MIN_KNEE_ALONG, Station, flying, swimming, unfolded_share};
use crate::creature::{Limb, LimbKind, Part};
use crate::limb_genes::{DorsalStyle, FlyGenes, Knee, PectoralStyle, SwimGenes, WalkGenes};
use crate::parts::leg::{self, LegSpec, Tip};
use crate::parts::wing::{self, WingSpec};
use crate::parts::{PartMesh, fin};
use crate::rig::Skeleton;
use crate::rig::autorig::{Side, Socket};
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
    pub fn add_part(&mut self, name: String, mesh: PartMesh, anchor: Option<Vec3>) -> usize {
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
        self.parts.push(Part { name, anchor, vertices: v0..self.positions.len(), triangles: t0..self.triangles.len() });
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

fn knee_pole(knee: Knee, side: Side) -> Vec3 {
    let sx = if side == Side::Right { -1.0 } else { 1.0 };
    match knee {
        Knee::Forward => Vec3::Z,
        Knee::Backward => Vec3::NEG_Z,
        Knee::Sideways => Vec3::new(sx, 0.3, 0.0).normalize(),
    }
}

const SIDES: [Side; 2] = [Side::Left, Side::Right];

/// Legs and arms of a walker.
pub(crate) fn walking(asm: &mut Assembly, info: &BodyInfo, g: &WalkGenes, speed_factor: f32, fixes: Fixes) -> WalkPlan {
    let (volume, com) = asm.centre_of_mass();
    let input = WalkInput {
        stations: &info.stations,
        centre: info.centre_spine,
        body_length: info.length,
        ride_height: info.ride,
        com,
        volume,
        genes: g,
        speed_factor,
    };
    let plan = crate::attach::walking::plan(&input, fixes);
    let ground = info.ground();
    for (pair, p) in plan.legs.iter().enumerate() {
        let d = p.dims;
        for side in SIDES {
            let hip = info.socket(p.station, side).position;
            let sx = if side == Side::Right { -1.0 } else { 1.0 };
            let target = Vec3::new(sx * d.foot_x, ground + d.pad, hip.z);
            let spec = LegSpec {
                prefix: format!("leg{pair}"),
                side,
                parent: info.joint(p.station),
                hip,
                target,
                upper: d.upper,
                lower: d.lower,
                pole: knee_pole(g.legs.knee, side),
                radius: d.radius,
                foot_radius: d.foot_radius,
                tip: Tip::Foot { ground, half_length: d.foot_length },
            };
            add_leg(asm, &spec, LimbKind::Leg, pair, p.spine_index, d.step, d.half_extent, d.foot_length);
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
    let mut mesh = PartMesh::default();
    let j = leg::build(spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
    let name = format!("{}_{}", spec.prefix, spec.side.suffix());
    let part = asm.add_part(name.clone(), mesh, Some(spec.hip));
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
    let part = asm.add_part(c.name.clone(), mesh, Some(c.root));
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
    });
}

/// Wings and hanging legs of a flyer.
pub(crate) fn flying(asm: &mut Assembly, info: &BodyInfo, g: &FlyGenes) {
    let plan = flying::plan(&info.stations, info.centre_station, info.length, g);
    let l = info.length;
    let ws = g.wing_scale;
    let (span, chord, thick) = if g.wing.buzzing() {
        (flying::BUZZ_SPAN * l * ws[0], flying::chord(g.wing) * l * ws[2], 0.012 * l * ws[1])
    } else {
        (flying::BIRD_SPAN * l * ws[0], flying::chord(g.wing) * l * ws[0], 0.015 * l * ws[0])
    };
    for side in SIDES {
        let socket = if g.wing.buzzing() {
            info.socket(plan.wing_station, Side::Top)
        } else {
            info.socket(plan.wing_station, side)
        };
        let spec = WingSpec {
            prefix: "wing0".into(),
            style: g.wing,
            side,
            parent: info.joint(plan.wing_station),
            root: socket.position,
            span,
            chord,
            thickness: thick,
        };
        let mut mesh = PartMesh::default();
        let chain = wing::build(&spec, &mut asm.skeleton, &mut asm.model, &mut mesh);
        let sx = if side == Side::Right { -1.0 } else { 1.0 };
        let tip = spec.root + Vec3::new(sx * span * 12f32.to_radians().cos(), span * 12f32.to_radians().sin(), 0.0);
        let spine_index = info.stations[plan.wing_station].spine_index;
        let limb = ChainLimb {
            kind: LimbKind::Wing,
            name: format!("wing0_{}", side.suffix()),
            pair: 0,
            side: Some(side),
            spine_index,
            chain,
            root: spec.root,
            tip,
            thickness: thick,
        };
        chain_limb(asm, limb, mesh);
    }
    for (pair, h) in plan.legs.iter().enumerate() {
        for side in SIDES {
            let hip = info.socket(h.station, side).position;
            let spec = LegSpec {
                prefix: format!("leg{pair}"),
                side,
                parent: info.joint(h.station),
                hip,
                target: hip + mirror(h.foot, side),
                upper: h.upper,
                lower: h.length - h.upper,
                pole: mirror(h.pole, side),
                radius: h.radius,
                foot_radius: 1.1 * h.radius,
                tip: Tip::Hand,
            };
            add_leg(asm, &spec, LimbKind::HangingLeg, pair, info.stations[h.station].spine_index, 0.0, 0.0, 0.0);
        }
    }
}

/// Fins of a swimmer.
pub(crate) fn swimming(asm: &mut Assembly, info: &BodyInfo, g: &SwimGenes) {
    let nose = asm.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
    let plan = swimming::plan(&info.stations, info.length, nose, g);
    let l = info.length;
    for (i, f) in plan.dorsal.iter().enumerate() {
        let gene = &g.dorsal[f.gene];
        let root = info.socket(f.station, Side::Top).position;
        let spec = fin::FinSpec {
            prefix: format!("fin_dorsal{i}"),
            suffix: String::new(),
            parent: info.joint(f.station),
            root,
            span: Vec3::Y * f.span,
            chord: Vec3::NEG_Z * f.chord,
            thickness: 0.015 * l * gene.scale[1],
            outline: fin::dorsal(gene.style == DorsalStyle::Shark),
            bones: fin::FIN_BONES,
        };
        add_fin(asm, &spec, LimbKind::DorsalFin, i, None, info.stations[f.station].spine_index);
    }
    for (i, f) in plan.pectoral.iter().enumerate() {
        let gene = &g.pectoral[f.gene];
        for side in SIDES {
            let root = info.socket(f.station, side).position;
            let spec = fin::FinSpec {
                prefix: format!("fin_pectoral{i}"),
                suffix: format!("_{}", side.suffix()),
                parent: info.joint(f.station),
                root,
                span: mirror(Vec3::new(1.0, -0.45, -0.25).normalize(), side) * f.span,
                chord: Vec3::NEG_Z * f.chord,
                thickness: 0.012 * l * gene.scale[1],
                outline: fin::pectoral(gene.style == PectoralStyle::Blade),
                bones: fin::FIN_BONES,
            };
            add_fin(asm, &spec, LimbKind::PectoralFin, i, Some(side), info.stations[f.station].spine_index);
        }
    }
    let t = &g.tail;
    let last = info.spine.len() - 1;
    let (span, chord) = fin::tail_size(t.style);
    let spec = fin::FinSpec {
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
    add_fin(asm, &spec, LimbKind::TailFin, 0, None, last);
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
