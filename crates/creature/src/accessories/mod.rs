//! The accessories stage: plates, spines, a sail or a shell along a walker's back, a mane on
//! its neck, a club or a tuft at the end of a tail, and toes, claws, hooves or paws on a
//! walker's feet, chosen by the genes of [`AccessoryGenes`].
//!
//! Back and tail pieces are fitted to the body's rings (the base bodies share one topology,
//! [`crate::body::base`]): each piece stands on the ring vertices it grows from, sunk a little
//! into the skin, and takes those vertices' skin weights, so it moves with the spine and
//! tail bones exactly as the skin under it does. They grow up and back from the surface, above
//! the side sockets the legs hang from; the rest check [`crate::quality::accessories_margin`]
//! measures that they keep clear of the legs' swing and the wings' sweep and touch the body.
//! Feet are fitted to each standing leg's foot pad and are rigid on its foot joint.

use glam::{Vec2, Vec3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::body::base::{RINGS, SEGMENTS, ring_t};
use crate::creature::PartKind;
use crate::kind::Kind;
use crate::parts::{Outline, PartMesh, rigid};
use crate::rig::skin::INFLUENCES;

/// What grows along a walker's back.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackStyle {
    /// Nothing.
    None,
    /// A row of upright plates along the spine, onto the tail.
    Plates,
    /// Rows of spikes raked back along the spine.
    Spines,
    /// A membrane sail over the middle of the back.
    Sail,
    /// A domed shell over the back, from the shoulders to the hips.
    Shell,
}

/// What ends a tail.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TailTip {
    /// Nothing.
    None,
    /// A bony club with knobs (walkers).
    Club,
    /// A tuft of hair or feathers.
    Tuft,
}

/// What grows along a walker's neck, from behind its head towards the shoulders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ManeStyle {
    /// Nothing.
    None,
    /// A short upright brush along the top of the neck (a zebra's or a foal's).
    Crest,
    /// Long locks falling back and down over both sides of the neck (a horse's or a lion's).
    Flowing,
}

/// What a walker's feet end in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FootStyle {
    /// The plain pad.
    Pad,
    /// Three toes in front of the pad.
    Toes,
    /// Three toes, each ending in a claw.
    Claws,
    /// A hoof around the pad.
    Hooves,
    /// Four short round toes close together in an arc on the front of the pad (a cat's or a
    /// dog's paw).
    Paws,
}

/// Accessory genes. Genomes written before accessories had genes read as
/// [`AccessoryGenes::default`]: none.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccessoryGenes {
    /// What grows along the back (walkers only; other kinds ignore it).
    pub back: BackStyle,
    /// Height of plates, spines and sail, thickness of a shell, in `[0, 1]`.
    pub back_size: f32,
    /// How close together plates and spines stand, in `[0, 1]`: on every other ring of the
    /// body below 0.35, on every ring above; spines above 0.6 get two more rows on the flanks.
    pub back_count: f32,
    /// How far along the back and onto the tail they reach, in `[0, 1]`.
    pub back_extent: f32,
    /// What ends the tail (a club: walkers only; a tuft: walkers and flyers).
    pub tail: TailTip,
    /// Size of the club or tuft, in `[0, 1]`.
    pub tail_size: f32,
    /// Colour of the pieces: 0 the back colour, 1 the accent.
    pub tint: f32,
    /// What a walker's feet end in.
    pub feet: FootStyle,
    /// Length of toes and claws, in `[0, 1]`.
    pub toe_length: f32,
    /// What grows along the neck (walkers only). Genomes written before manes read as none.
    #[serde(default = "no_mane")]
    pub mane: ManeStyle,
    /// Length of the mane's locks, in `[0, 1]`.
    #[serde(default = "half")]
    pub mane_size: f32,
}

fn no_mane() -> ManeStyle {
    ManeStyle::None
}

fn half() -> f32 {
    0.5
}

impl Default for AccessoryGenes {
    fn default() -> Self {
        AccessoryGenes {
            back: BackStyle::None,
            back_size: 0.5,
            back_count: 0.5,
            back_extent: 0.5,
            tail: TailTip::None,
            tail_size: 0.5,
            tint: 0.5,
            feet: FootStyle::Pad,
            toe_length: 0.5,
            mane: ManeStyle::None,
            mane_size: 0.5,
        }
    }
}

impl AccessoryGenes {
    /// Draws accessory genes for `kind` from `rng`: walkers get each back style, tail tip and
    /// foot style with fixed odds; flyers at most a tail tuft; swimmers none.
    pub fn sample(kind: Kind, rng: &mut impl Rng) -> AccessoryGenes {
        use crate::gene_spec as spec;
        let mut u = || rng.random::<f32>();
        let (back, tail, feet) = (u(), u(), u());
        let mut g = AccessoryGenes {
            back: pick(
                back,
                &[0.35, 0.15, 0.15, 0.15, 0.2],
                &[BackStyle::None, BackStyle::Plates, BackStyle::Spines, BackStyle::Sail, BackStyle::Shell],
            ),
            back_size: spec::BACK_SIZE.pick(kind, u()),
            back_count: spec::BACK_COUNT.pick(kind, u()),
            back_extent: spec::BACK_EXTENT.pick(kind, u()),
            tail: pick(tail, &[0.5, 0.2, 0.3], &[TailTip::None, TailTip::Club, TailTip::Tuft]),
            tail_size: spec::TAIL_SIZE.pick(kind, u()),
            tint: spec::TINT.pick(kind, u()),
            feet: pick(
                feet,
                &[0.3, 0.25, 0.25, 0.2],
                &[FootStyle::Pad, FootStyle::Toes, FootStyle::Claws, FootStyle::Hooves],
            ),
            toe_length: spec::TOE_LENGTH.pick(kind, u()),
            mane: ManeStyle::None,
            mane_size: 0.5,
        };
        // Drawn after every earlier gene, so adding them moved none of those.
        let (mane, mane_size, paws) = (u(), u(), u());
        g.mane = pick(mane, &[0.6, 0.18, 0.22], &[ManeStyle::None, ManeStyle::Crest, ManeStyle::Flowing]);
        g.mane_size = spec::MANE_SIZE.pick(kind, mane_size);
        // Half the plain pads become paws.
        if g.feet == FootStyle::Pad && paws < 0.5 {
            g.feet = FootStyle::Paws;
        }
        match kind {
            Kind::Walking => {}
            Kind::Flying => {
                g.mane = ManeStyle::None;
                g.back = BackStyle::None;
                g.feet = FootStyle::Pad;
                g.tail = if tail < 0.4 { TailTip::Tuft } else { TailTip::None };
            }
            Kind::Swimming => {
                g.mane = ManeStyle::None;
                g.back = BackStyle::None;
                g.tail = TailTip::None;
                g.feet = FootStyle::Pad;
            }
        }
        g
    }
}

fn pick<T: Copy>(x: f32, odds: &[f32], of: &[T]) -> T {
    let mut acc = 0.0;
    for (p, v) in odds.iter().zip(of) {
        acc += p;
        if x < acc {
            return *v;
        }
    }
    of[of.len() - 1]
}

/// The colours accessories are painted with.
#[derive(Clone, Copy, Debug)]
pub struct AccessoryColours {
    /// Main colour of plates, spines, sail and shell.
    pub main: [f32; 3],
    /// A darker shade for patterns on them.
    pub dark: [f32; 3],
    /// Claws, hooves, spikes of a club.
    pub keratin: [f32; 3],
    /// Toes: the legs' colour.
    pub leg: [f32; 3],
}

/// The body as the stage sees it: its vertices (the base topology, after bending) with their
/// skin, and its length.
pub struct BodySurface<'a> {
    /// Body vertices, [`crate::body::base::VERTEX_COUNT`] of them.
    pub positions: &'a [Vec3],
    /// Their joints.
    pub joints: &'a [[u16; INFLUENCES]],
    /// Their weights.
    pub weights: &'a [[f32; INFLUENCES]],
    /// Body length.
    pub length: f32,
    /// The head's cranium centre and a radius about it that a mane keeps out of, where the
    /// head is on already.
    pub head: Option<(Vec3, f32)>,
}

type Skin = ([u16; INFLUENCES], [f32; INFLUENCES]);

impl BodySurface<'_> {
    fn index(r: usize, s: usize) -> usize {
        1 + r * SEGMENTS + s % SEGMENTS
    }

    fn at(&self, r: usize, s: usize) -> Vec3 {
        self.positions[Self::index(r, s)]
    }

    fn skin(&self, v: usize) -> Skin {
        (self.joints[v], self.weights[v])
    }

    fn centre(&self, r: usize) -> Vec3 {
        (0..SEGMENTS).map(|s| self.at(r, s)).sum::<Vec3>() / SEGMENTS as f32
    }

    /// Outward direction at ring `r`, segment `s`.
    fn normal(&self, r: usize, s: usize) -> Vec3 {
        (self.at(r, s) - self.centre(r)).normalize_or(Vec3::Y)
    }

    /// Unit vector along the body at ring `r`, towards the head.
    fn forward(&self, r: usize) -> Vec3 {
        let (a, b) = (r.saturating_sub(1), (r + 1).min(RINGS - 1));
        (self.centre(b) - self.centre(a)).normalize_or(Vec3::Z)
    }

    /// Rings whose place along the body (0 the tail end, 1 the head end) lies in `[lo, hi]`.
    fn rings(lo: f32, hi: f32) -> Vec<usize> {
        (0..RINGS).filter(|&r| (lo..=hi).contains(&ring_t(r))).collect()
    }
}

/// The segment on top of each ring.
const TOP: usize = SEGMENTS / 4;

/// Gives the vertices of `m` from `v0` on the skin `skin`.
fn skin_from(m: &mut PartMesh, v0: usize, skin: Skin) {
    for k in v0..m.positions.len() {
        m.joints[k] = skin.0;
        m.weights[k] = skin.1;
    }
}

/// A cone from `base` to `tip`, `sides` sided, on `skin`.
fn cone(m: &mut PartMesh, base: Vec3, tip: Vec3, r: f32, sides: usize, skin: Skin) {
    let v0 = m.positions.len();
    m.prism(base, tip, r, 0.08 * r, sides, 0);
    skin_from(m, v0, skin);
}

/// Adds the back and tail accessories of a walker or flyer to `out` as `(name, mesh)`.
pub fn grow(
    g: &AccessoryGenes,
    kind: Kind,
    body: &BodySurface,
    colours: &AccessoryColours,
    out: &mut Vec<(String, PartKind, PartMesh)>,
) {
    if body.positions.len() != crate::body::base::VERTEX_COUNT {
        return;
    }
    if kind == Kind::Walking {
        match g.back {
            BackStyle::None => {}
            BackStyle::Plates => out.push(("plates".into(), PartKind::Back(g.back), plates(g, body, colours))),
            BackStyle::Spines => out.push(("spines".into(), PartKind::Back(g.back), spines(g, body, colours))),
            BackStyle::Sail => out.push(("sail".into(), PartKind::Back(g.back), sail(g, body, colours))),
            BackStyle::Shell => out.push(("shell".into(), PartKind::Back(g.back), shell(g, body, colours))),
        }
        if g.mane != ManeStyle::None {
            out.push(("mane".into(), PartKind::Mane, mane(g, body, colours)));
        }
    }
    match (g.tail, kind) {
        (TailTip::Club, Kind::Walking) => out.push(("tail_club".into(), PartKind::TailTip, club(g, body, colours))),
        (TailTip::Tuft, Kind::Walking | Kind::Flying) => {
            out.push(("tail_tuft".into(), PartKind::TailTip, tuft(g, body, colours)));
        }
        _ => {}
    }
    out.retain(|(_, _, m)| !m.triangles.is_empty());
}

/// The rings plates and spines stand on: from behind the shoulders back, onto the tail as
/// far as `back_extent` says, every ring or every other.
fn row(g: &AccessoryGenes) -> Vec<usize> {
    let rings = BodySurface::rings(0.38 - 0.3 * g.back_extent, 0.76);
    let every = if g.back_count > 0.35 { 1 } else { 2 };
    rings.into_iter().rev().step_by(every).collect()
}

/// Height profile along a row: highest in its middle.
fn profile(i: usize, n: usize) -> f32 {
    let s = if n > 1 { i as f32 / (n - 1) as f32 } else { 0.5 };
    0.45 + 0.55 * (std::f32::consts::PI * s).sin().max(0.0)
}

fn plates(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let rings = row(g);
    let l = body.length;
    let n = rings.len();
    for (i, &r) in rings.iter().enumerate() {
        let v = BodySurface::index(r, TOP);
        let base = body.positions[v];
        let up = body.normal(r, TOP);
        let fwd = (body.forward(r) - up * body.forward(r).dot(up)).normalize_or(Vec3::Z);
        let h = l * (0.045 + 0.08 * g.back_size) * profile(i, n);
        let half = 0.6 * h;
        let outline = Outline {
            points: vec![
                Vec2::new(-1.0, -0.3),
                Vec2::new(0.0, -0.35),
                Vec2::new(1.0, -0.3),
                Vec2::new(0.55, 0.45),
                Vec2::new(0.0, 1.0),
                Vec2::new(-0.75, 0.5),
            ],
            hub: Vec2::new(0.0, 0.2),
        };
        let t0 = m.triangles.len();
        let v0 = m.positions.len();
        m.slab(base, fwd * half, up * h, &outline, 0.14 * h, |_| rigid(0));
        skin_from(&mut m, v0, body.skin(v));
        // Darker towards the plate's rim.
        for t in &m.triangles[t0..] {
            let cen = t.iter().map(|&k| m.positions[k as usize]).sum::<Vec3>() / 3.0;
            let up_by = ((cen - base).dot(up) / h).clamp(0.0, 1.0);
            m.colours.push(lerp3(c.main, c.dark, 0.6 * up_by));
        }
    }
    m
}

fn spines(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let rings = row(g);
    let l = body.length;
    let n = rings.len();
    let flanks = g.back_count > 0.6;
    for (i, &r) in rings.iter().enumerate() {
        let h = l * (0.035 + 0.055 * g.back_size) * profile(i, n);
        let segs: &[usize] = if flanks { &[TOP, TOP - 1, TOP + 1] } else { &[TOP] };
        for &s in segs {
            let v = BodySurface::index(r, s);
            let base = body.positions[v];
            let out = body.normal(r, s);
            let back = -body.forward(r);
            let h = if s == TOP { h } else { 0.6 * h };
            let dir = (out + 0.45 * back).normalize_or(out);
            let rb = 0.16 * h + 0.004 * l;
            let t0 = m.triangles.len();
            cone(&mut m, base - out * (0.6 * rb), base + dir * h, rb, 4, body.skin(v));
            m.colours.resize(t0, c.main);
            for t in &m.triangles[t0..] {
                let cen = t.iter().map(|&k| m.positions[k as usize]).sum::<Vec3>() / 3.0;
                let up_by = ((cen - base).dot(dir) / h).clamp(0.0, 1.0);
                m.colours.push(lerp3(c.main, c.keratin, up_by));
            }
        }
    }
    m
}

fn sail(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let rings: Vec<usize> = BodySurface::rings(0.36 - 0.08 * g.back_extent, 0.7).into_iter().rev().collect();
    if rings.len() < 3 {
        return m;
    }
    let l = body.length;
    let th = 0.012 * l;
    let height = l * (0.1 + 0.16 * g.back_size);
    let n = rings.len();
    let mut sections = Vec::with_capacity(n);
    let mut skins = Vec::with_capacity(n);
    for (i, &r) in rings.iter().enumerate() {
        let v = BodySurface::index(r, TOP);
        let base = body.positions[v];
        let up = body.normal(r, TOP);
        let left = up.cross(body.forward(r)).normalize_or(Vec3::X);
        let s = i as f32 / (n - 1) as f32;
        // A rounded top with a scallop at every ray.
        let h = height * ((std::f32::consts::PI * s).sin().max(0.0).powf(0.7) * (0.9 + 0.1 * (i % 2) as f32)).max(0.08);
        let sink = 0.35 * th + 0.01 * l;
        let (lo, hi) = (base - up * sink, base + up * h);
        sections.push(vec![lo - left * th, lo + left * th, hi + left * (0.5 * th), hi - left * (0.5 * th)]);
        skins.push(body.skin(v));
    }
    let start = sections[0].iter().sum::<Vec3>() / 4.0;
    let end = sections[n - 1].iter().sum::<Vec3>() / 4.0;
    let base_y = rings.iter().map(|&r| body.at(r, TOP)).sum::<Vec3>() / n as f32;
    m.loft(start, &sections, end, skins[0]);
    // Each section on the skin of the ring it stands on (the loft's vertices: start, the
    // sections in order, end).
    for (k, skin) in skins.iter().enumerate() {
        for j in 0..4 {
            let v = 1 + 4 * k + j;
            m.joints[v] = skin.0;
            m.weights[v] = skin.1;
        }
    }
    let last = m.positions.len() - 1;
    m.joints[last] = skins[n - 1].0;
    m.weights[last] = skins[n - 1].1;
    m.colours = m
        .triangles
        .iter()
        .map(|t| {
            let cen = t.iter().map(|&k| m.positions[k as usize]).sum::<Vec3>() / 3.0;
            let up_by = ((cen.y - base_y.y) / height).clamp(0.0, 1.0);
            lerp3(c.dark, c.main, 0.3 + 0.7 * up_by)
        })
        .collect();
    m
}

fn shell(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let rings: Vec<usize> =
        BodySurface::rings(0.3 - 0.08 * g.back_extent, 0.68 + 0.05 * g.back_extent).into_iter().rev().collect();
    if rings.len() < 3 {
        return m;
    }
    let l = body.length;
    let thick = l * (0.02 + 0.035 * g.back_size);
    let n = rings.len();
    // Segments of the upper half above the sides, where the side sockets (and legs) are.
    let arc: Vec<usize> = (1..SEGMENTS / 2).collect();
    let mut sections = Vec::with_capacity(n);
    let mut skins: Vec<Vec<Skin>> = Vec::with_capacity(n);
    for (i, &r) in rings.iter().enumerate() {
        let s = i as f32 / (n - 1) as f32;
        let t = thick * (0.15 + 0.85 * (std::f32::consts::PI * s).sin().max(0.0).powf(0.6));
        let mut outer = Vec::new();
        let mut inner = Vec::new();
        let mut sk = Vec::new();
        for (a, &seg) in arc.iter().enumerate() {
            // The rim halfway up from the lowest segment to the next, well above the sides.
            let edge = a == 0 || a == arc.len() - 1;
            let inward = if a == 0 { seg + 1 } else { seg - 1 };
            let (p, nrm) = if edge {
                (body.at(r, seg).lerp(body.at(r, inward), 0.5), body.normal(r, seg).lerp(body.normal(r, inward), 0.5))
            } else {
                (body.at(r, seg), body.normal(r, seg))
            };
            // Thinner towards the rim.
            let rim = if edge { 0.45 } else { 1.0 };
            outer.push(p + nrm * (t * rim));
            inner.push(p - nrm * (0.004 * l + 0.2 * t));
            sk.push(body.skin(BodySurface::index(r, seg)));
        }
        inner.reverse();
        let mut ring_sk = sk.clone();
        ring_sk.extend(sk.iter().rev());
        outer.extend(inner);
        sections.push(outer);
        skins.push(ring_sk);
    }
    let m_pts = sections[0].len();
    let start = sections[0].iter().sum::<Vec3>() / m_pts as f32;
    let end = sections[n - 1].iter().sum::<Vec3>() / m_pts as f32;
    m.loft(start, &sections, end, skins[0][arc.len() / 2]);
    for (k, sk) in skins.iter().enumerate() {
        for (j, skin) in sk.iter().enumerate() {
            let v = 1 + m_pts * k + j;
            m.joints[v] = skin.0;
            m.weights[v] = skin.1;
        }
    }
    let last = m.positions.len() - 1;
    m.joints[last] = skins[n - 1][arc.len() / 2].0;
    m.weights[last] = skins[n - 1][arc.len() / 2].1;
    // Scutes: a checker of shades over the dome, by ring pair and segment.
    let centre: Vec3 = rings.iter().map(|&r| body.centre(r)).sum::<Vec3>() / n as f32;
    let span = (body.centre(rings[0]).z - body.centre(rings[n - 1]).z).abs().max(1e-4);
    m.colours = m
        .triangles
        .iter()
        .map(|t| {
            let cen = t.iter().map(|&k| m.positions[k as usize]).sum::<Vec3>() / 3.0;
            let along = ((cen.z - centre.z) / span * 4.0 + 8.0).floor() as i32;
            let around = (((cen.y - centre.y).atan2(cen.x - centre.x)) / 0.6 + 8.0).floor() as i32;
            if (along + around) % 2 == 0 { c.main } else { lerp3(c.main, c.dark, 0.45) }
        })
        .collect();
    m
}

/// The rings a mane grows from: the neck's, from behind the head to in front of the
/// shoulders, where the back's pieces (which end at `t = 0.76`) do not reach.
const MANE_RINGS: (f32, f32) = (0.79, 0.95);

/// A mane: locks or bristles standing on the top segments of the neck's rings, each on the
/// skin of the vertex it grows from, longest in the middle of the row; none closer to the
/// head than [`BodySurface::head`] allows.
fn mane(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let rings: Vec<usize> = BodySurface::rings(MANE_RINGS.0, MANE_RINGS.1).into_iter().rev().collect();
    let l = body.length;
    let n = rings.len();
    let flowing = g.mane == ManeStyle::Flowing;
    // A flowing mane covers the top five segments, a crest the top one twice (two bristles
    // a ring, front and back).
    let segs: &[usize] = if flowing { &[TOP, TOP - 1, TOP + 1, TOP - 2, TOP + 2] } else { &[TOP] };
    let locks: &[f32] = if flowing { &[0.0] } else { &[-0.25, 0.25] };
    for (i, &r) in rings.iter().enumerate() {
        let along = profile(i, n);
        let forward = body.forward(r);
        let back = -forward;
        for &s in segs {
            let v = BodySurface::index(r, s);
            let base = body.positions[v];
            let out = body.normal(r, s);
            let side = (s as f32 - TOP as f32) / 2.0;
            for &shift in locks {
                let (len, dir, rb) = if flowing {
                    // Back and down the side it hangs on; the top locks part to either side.
                    let len = l * (0.07 + 0.11 * g.mane_size) * along * (1.0 - 0.15 * side.abs());
                    let drop = if s == TOP { 0.1 } else { 0.35 + 0.2 * side.abs() };
                    let dir = (0.8 * out + back - Vec3::Y * drop).normalize_or(out);
                    (len, dir, 0.13 * len + 0.005 * l)
                } else {
                    let len = l * (0.02 + 0.035 * g.mane_size) * along;
                    (len, (out + 0.3 * back).normalize_or(out), 0.18 * len + 0.003 * l)
                };
                let foot = base + forward * (shift * 0.04 * l) - out * (0.6 * rb);
                let tip = foot + dir * len;
                if body.head.is_some_and(|(centre, reach)| {
                    crate::geometry::point_segment_distance(centre, foot, tip) < reach + rb
                }) {
                    continue;
                }
                let t0 = m.triangles.len();
                cone(&mut m, foot, tip, rb, 4, body.skin(v));
                m.paint_from(t0, if flowing { c.dark } else { lerp3(c.dark, c.main, 0.3) }, c.dark);
            }
        }
    }
    m
}

/// The tail's end: the tail pole vertex, the direction the tail points there, and the tail's
/// radius near its end.
fn tail_end(body: &BodySurface) -> (Vec3, Vec3, f32) {
    let tip = body.positions[0];
    let c1 = body.centre(1);
    let dir = (tip - body.centre(2)).normalize_or(Vec3::NEG_Z);
    let r = (0..SEGMENTS).map(|s| body.at(1, s).distance(c1)).fold(0.0, f32::max);
    (tip, dir, r)
}

fn club(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let (tip, dir, r_tail) = tail_end(body);
    let l = body.length;
    let r = (l * (0.035 + 0.035 * g.tail_size)).max(1.3 * r_tail);
    let skin = body.skin(0);
    let centre = tip + dir * (0.25 * r);
    let v0 = m.positions.len();
    crate::head::sphere_into(&mut m, centre, dir, r, rigid(0));
    skin_from(&mut m, v0, skin);
    m.paint_from(0, c.main, c.main);
    // Knobs to the sides and above.
    let side = Vec3::Y.cross(dir).normalize_or(Vec3::X);
    let up = dir.cross(side).normalize_or(Vec3::Y);
    for d in [side, -side, up] {
        let t0 = m.triangles.len();
        cone(&mut m, centre + d * (0.7 * r), centre + d * (1.45 * r), 0.35 * r, 4, skin);
        m.paint_from(t0, c.keratin, c.main);
    }
    m
}

fn tuft(g: &AccessoryGenes, body: &BodySurface, c: &AccessoryColours) -> PartMesh {
    let mut m = PartMesh::default();
    let (tip, dir, r_tail) = tail_end(body);
    let l = body.length;
    let len = l * (0.06 + 0.09 * g.tail_size);
    let r = (0.012 * l).max(0.5 * r_tail);
    let skin = body.skin(0);
    let side = Vec3::Y.cross(dir).normalize_or(Vec3::X);
    let up = dir.cross(side).normalize_or(Vec3::Y);
    let base = tip - dir * (0.5 * r);
    let t0 = m.triangles.len();
    cone(&mut m, base, base + dir * len, r, 5, skin);
    for k in 0..5 {
        let a = std::f32::consts::TAU * k as f32 / 5.0;
        let splay = (side * a.cos() + up * a.sin()) * 0.45;
        cone(&mut m, base, base + (dir + splay).normalize() * (0.85 * len), 0.8 * r, 4, skin);
    }
    m.paint_from(t0, c.dark, c.dark);
    m
}

/// One standing leg's foot as [`foot`] needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootSite {
    /// The foot joint.
    pub joint: usize,
    /// The top of the pad, at its centre: the foot joint's position, or a digitigrade leg's
    /// ([`crate::parts::leg::sole_top`]) ahead of and below it.
    pub tip: Vec3,
    /// Ground height under the foot.
    pub ground: f32,
    /// Pad half-width across the body.
    pub radius: f32,
    /// Pad half-length along the body.
    pub half_length: f32,
}

/// Toes, claws, a hoof or a paw's toes for the foot at `site`, rigid on its foot joint, or
/// nothing for [`FootStyle::Pad`]. The name is `toes_…`, `claws_…`, `hoof_…` or `paw_…`.
#[must_use]
pub fn foot(g: &AccessoryGenes, site: &FootSite, colours: &AccessoryColours) -> Option<(&'static str, PartMesh)> {
    let mut m = PartMesh::default();
    let height = (site.tip.y - site.ground).max(1e-4);
    let skin = rigid(site.joint);
    match g.feet {
        FootStyle::Pad => None,
        FootStyle::Hooves => {
            // A keratin band around the lower part of the pad, a little wider than it.
            let h = 0.75 * height;
            let centre = Vec3::new(site.tip.x, site.ground + 0.5 * h, site.tip.z + 0.05 * site.half_length);
            let pts: Vec<Vec2> = (0..8)
                .map(|i| {
                    let (s, c) = (std::f32::consts::TAU * i as f32 / 8.0).sin_cos();
                    Vec2::new(c, s)
                })
                .collect();
            m.slab(
                centre,
                Vec3::X * (1.08 * site.radius),
                Vec3::Z * (1.08 * site.half_length),
                &Outline { points: pts, hub: Vec2::ZERO },
                h,
                |_| skin,
            );
            m.paint_from(0, colours.keratin, colours.keratin);
            Some(("hoof_", m))
        }
        FootStyle::Paws => {
            // Four toes across the pad's width, the outer two set back, each a short
            // tapered prism resting on the ground, a little darker than the leg.
            let r = (0.42 * height).min(0.27 * site.radius).max(1e-4);
            let y = site.ground + r;
            let colour = lerp3(colours.leg, [0.02; 3], 0.25);
            for k in [-1.5f32, -0.5, 0.5, 1.5] {
                let a = 0.16 * k;
                let d = Vec3::new(a.sin(), 0.0, a.cos());
                let back = 0.18 * (k.abs() - 0.5) * site.half_length;
                let from = Vec3::new(site.tip.x + 0.5 * k * site.radius, y, site.tip.z + 0.5 * site.half_length - back);
                let t0 = m.triangles.len();
                m.prism(from, from + d * (0.4 * site.half_length + 0.6 * r), r, 0.7 * r, 5, site.joint);
                m.paint_from(t0, colour, colour);
            }
            Some(("paw_", m))
        }
        FootStyle::Toes | FootStyle::Claws => {
            let r = (0.32 * height).min(0.3 * site.radius).max(1e-4);
            let y = site.ground + r;
            let len = site.half_length * (0.45 + 0.5 * g.toe_length);
            for k in [-1.0f32, 0.0, 1.0] {
                let a = 0.38 * k;
                let d = Vec3::new(a.sin(), 0.0, a.cos());
                let from = Vec3::new(site.tip.x + 0.45 * k * site.radius, y, site.tip.z + 0.5 * site.half_length);
                let to = from + d * len;
                let t0 = m.triangles.len();
                m.prism(from, to, r, 0.8 * r, 5, site.joint);
                m.paint_from(t0, colours.leg, colours.leg);
                if g.feet == FootStyle::Claws {
                    let t0 = m.triangles.len();
                    let tip = to + d * (0.35 * len + 1.5 * r) - Vec3::Y * (0.6 * r);
                    m.prism(to - d * (0.3 * r), tip, 0.75 * r, 0.1 * r, 4, site.joint);
                    m.paint_from(t0, colours.keratin, colours.leg);
                }
            }
            Some((if g.feet == FootStyle::Toes { "toes_" } else { "claws_" }, m))
        }
    }
}

fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sampling_follows_the_kind() {
        let mut rng = rand_pcg::Pcg64Mcg::new(7);
        let mut backs = std::collections::HashSet::new();
        for _ in 0..300 {
            let w = AccessoryGenes::sample(Kind::Walking, &mut rng);
            backs.insert(w.back);
            let f = AccessoryGenes::sample(Kind::Flying, &mut rng);
            assert!(f.back == BackStyle::None && f.tail != TailTip::Club && f.feet == FootStyle::Pad);
            let s = AccessoryGenes::sample(Kind::Swimming, &mut rng);
            assert!(s.back == BackStyle::None && s.tail == TailTip::None);
        }
        assert_eq!(backs.len(), 5, "every back style is drawn: {backs:?}");
    }

    #[test]
    fn genes_are_in_the_range_table_and_checked() {
        let rows = crate::genes::range_table(Kind::Walking);
        let back = rows.iter().find(|r| r.path == "accessories.back").expect("a row for the back");
        assert_eq!(back.choices, ["none", "plates", "spines", "sail", "shell"]);
        assert!(rows.iter().any(|r| r.path == "accessories.feet" && r.choices.len() == 5));
        let mane = rows.iter().find(|r| r.path == "accessories.mane").expect("a row for the mane");
        assert_eq!(mane.choices, ["none", "crest", "flowing"]);
        let mut g = crate::Genome::sample(Kind::Walking, 2);
        assert!(g.set_gene("accessories.tail", crate::genes::GeneValue::Choice(1)));
        assert_eq!(g.accessories.tail, TailTip::Club);
        g.accessories.back_size = 1.5;
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("`accessories.back_size`") && e.contains("[0, 1]"), "{e}");
    }

    #[test]
    fn default_genes_add_nothing() {
        let mut g = crate::Genome::sample(Kind::Walking, 11);
        g.accessories = AccessoryGenes::default();
        let c = crate::build(&g);
        assert!(c.parts.iter().all(|p| !p.kind.is_accessory() && !p.kind.is_foot()));
        // Older genomes without the field read as the default.
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        v.as_object_mut().unwrap().remove("accessories");
        assert_eq!(crate::Genome::from_json(&v.to_string()).unwrap(), g);
        // And genomes written before manes as having none.
        let mut g = crate::Genome::sample(Kind::Walking, 0);
        assert_ne!(g.accessories.mane, ManeStyle::None, "seed 0 has a mane");
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        let a = v["accessories"].as_object_mut().unwrap();
        a.remove("mane");
        a.remove("mane_size");
        g.accessories.mane = ManeStyle::None;
        g.accessories.mane_size = 0.5;
        assert_eq!(crate::Genome::from_json(&v.to_string()).unwrap(), g);
    }

    #[test]
    fn manes_grow_on_the_neck_clear_of_the_head() {
        for seed in 0..8 {
            for style in [ManeStyle::Crest, ManeStyle::Flowing] {
                let mut g = crate::Genome::sample(Kind::Walking, seed);
                g.accessories.mane = style;
                g.accessories.mane_size = 0.8;
                let c = crate::build(&g);
                let mane = c.part("mane").unwrap_or_else(|| panic!("a {style:?} mane on seed {seed}"));
                let head = c.head.as_ref().expect("walkers have heads");
                let neck: std::collections::HashSet<usize> = c
                    .skeleton
                    .names
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| n.starts_with("neck"))
                    .map(|(k, _)| k)
                    .collect();
                let body = c.part("body").unwrap();
                let body_mid = c.mesh.positions[body.vertices.clone()].iter().map(|p| p.z).sum::<f32>()
                    / body.vertices.len() as f32;
                let mut on_neck = 0.0;
                for v in mane.vertices.clone() {
                    let p = c.mesh.positions[v];
                    assert!(p.distance(head.centre) > 0.5 * head.width, "seed {seed}: a lock in the head");
                    assert!(p.z > body_mid, "seed {seed}: {style:?} behind the body's middle");
                    let (j, w) = (c.mesh.joints[v], c.mesh.weights[v]);
                    on_neck +=
                        j.iter().zip(w).filter(|(j, _)| neck.contains(&(**j as usize))).map(|(_, w)| w).sum::<f32>();
                }
                // The locks follow the neck as the skin under them does.
                assert!(on_neck > 0.5 * mane.vertices.len() as f32, "seed {seed}: {style:?} not on the neck");
            }
        }
    }

    #[test]
    fn paws_have_four_toes_on_the_ground_in_front_of_each_foot() {
        for seed in 0..6 {
            let mut g = crate::Genome::sample(Kind::Walking, seed);
            g.accessories.feet = FootStyle::Paws;
            let c = crate::build(&g);
            let ground = c.mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
            let model = c.skeleton.rest_model();
            for leg in c.limbs.iter().filter(|l| l.kind == crate::LimbKind::Leg) {
                let paw = c.part(&format!("paw_{}", leg.name)).unwrap_or_else(|| panic!("a paw on {}", leg.name));
                let tris = &c.mesh.triangles[paw.triangles.clone()];
                let (_, toes) = crate::quality::piece_ids(tris, paw.vertices.start, paw.vertices.len());
                assert_eq!(toes, 4, "seed {seed} {}", leg.name);
                let foot = Vec3::from(model[leg.joints[2]].translation);
                let v = &c.mesh.positions[paw.vertices.clone()];
                let low = v.iter().map(|p| p.y).fold(f32::MAX, f32::min);
                assert!((low - ground).abs() < 0.01 * c.body_length, "seed {seed}: paw {low} above ground {ground}");
                assert!(v.iter().all(|p| p.z > foot.z), "seed {seed}: a toe behind the foot joint");
            }
        }
    }

    #[test]
    fn every_style_builds_its_parts_on_the_body_skin() {
        for (back, name) in [
            (BackStyle::Plates, "plates"),
            (BackStyle::Spines, "spines"),
            (BackStyle::Sail, "sail"),
            (BackStyle::Shell, "shell"),
        ] {
            for seed in 0..6 {
                let mut g = crate::Genome::sample(Kind::Walking, seed);
                g.accessories.back = back;
                g.accessories.feet = FootStyle::Claws;
                let c = crate::build(&g);
                let part = c.part(name).unwrap_or_else(|| panic!("{name} on seed {seed}"));
                // Skinned to spine bones only (the ones the skin under it follows), never to a leg.
                let spine: std::collections::HashSet<usize> = c.spine.iter().copied().collect();
                for v in part.vertices.clone() {
                    for (j, w) in c.mesh.joints[v].iter().zip(c.mesh.weights[v]) {
                        assert!(w == 0.0 || spine.contains(&(*j as usize)), "{name}: joint {j}");
                    }
                }
                let legs = c.limbs.iter().filter(|l| l.kind == crate::LimbKind::Leg).count();
                assert_eq!(c.parts.iter().filter(|p| p.kind.is_foot() && p.name.starts_with("claws_")).count(), legs);
            }
        }
    }
}
