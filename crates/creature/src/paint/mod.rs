//! The paint stage: patterns beyond colour changes, chosen by genes — countershading, spots,
//! bands along the body's length and noise mottling — on a body surface made fine enough to
//! show them by one step of midpoint subdivision (four triangles for each, same shape).

use std::collections::HashMap;
use std::hash::BuildHasherDefault;
use std::sync::OnceLock;

use glam::{Vec3, Vec4};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::kind::Kind;
use crate::rig::skin::INFLUENCES;

/// Pattern genes, each in `[0, 1]`. Genomes written before patterns had genes read as
/// [`PaintGenes::default`]: countershading only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaintGenes {
    /// How much lighter the belly is than the back.
    pub countershade: f32,
    /// Spots on the back and sides above 0.55; more of them, smaller, as it rises.
    pub spots: f32,
    /// A band along each flank, from behind the head to the tail, above 0.7.
    pub bands: f32,
    /// Noise mottling of the skin's shade.
    pub mottle: f32,
    /// Where in the noise the pattern is taken from (two creatures with the same genes but
    /// another offset have other spots).
    pub offset: f32,
}

impl Default for PaintGenes {
    fn default() -> Self {
        PaintGenes { countershade: 0.5, spots: 0.0, bands: 0.0, mottle: 0.0, offset: 0.0 }
    }
}

impl PaintGenes {
    /// Draws pattern genes for `kind` from `rng` (the ranges of [`crate::gene_spec`]).
    pub fn sample(kind: Kind, rng: &mut impl Rng) -> PaintGenes {
        use crate::gene_spec as spec;
        PaintGenes {
            countershade: spec::PAINT_COUNTERSHADE.draw(kind, rng),
            spots: spec::PAINT_SPOTS.draw(kind, rng),
            bands: spec::PAINT_BANDS.draw(kind, rng),
            mottle: spec::PAINT_MOTTLE.draw(kind, rng),
            offset: spec::PAINT_OFFSET.draw(kind, rng),
        }
    }
}

/// A triangle mesh with skin, and a second set of positions (the straight body) carried along.
pub(crate) struct Fine {
    pub positions: Vec<Vec3>,
    pub straight: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub joints: Vec<[u16; INFLUENCES]>,
    pub weights: Vec<[f32; INFLUENCES]>,
}

/// The four influences of the mean of two vertices' skins: the largest four of the merged
/// weights, renormalised.
fn mix(
    ja: [u16; INFLUENCES],
    wa: [f32; INFLUENCES],
    jb: [u16; INFLUENCES],
    wb: [f32; INFLUENCES],
) -> ([u16; 4], [f32; 4]) {
    // At most eight merged influences, kept on the stack, each with its place in the order
    // below as one integer: heaviest first (the weight's bits in `f32::total_cmp`'s order),
    // ties by joint (the joints differ, so the order is total and any sort gives the same).
    let mut acc = [(0i64, 0u16, 0f32); 2 * INFLUENCES];
    let mut len = 0;
    // The influences a skin counts (a weight that is not zero or less), a bit each.
    let counted = |w: [f32; INFLUENCES]| Vec4::from_array(w).cmple(Vec4::ZERO).bitmask() ^ 0b1111;
    let ca = counted(wa);
    let same = ja == jb
        && ca == counted(wb)
        && (0..INFLUENCES).all(|k| (k + 1..INFLUENCES).all(|m| (ca >> k) & (ca >> m) & 1 == 0 || ja[k] != ja[m]));
    if same {
        // Both skins on the same joints in the same slots (half the edges of a body): each of
        // the first skin's influences in turn, the second's weight added to it, as the merge
        // below makes them.
        for k in 0..INFLUENCES {
            if (ca >> k) & 1 != 0 {
                acc[len] = (0, ja[k], 0.5 * wa[k] + 0.5 * wb[k]);
                len += 1;
            }
        }
    } else {
        for (js, ws) in [(ja, wa), (jb, wb)] {
            for k in 0..INFLUENCES {
                let (j, w) = (js[k], ws[k]);
                if w <= 0.0 {
                    continue;
                }
                match acc[..len].iter().position(|e| e.1 == j) {
                    Some(e) => acc[e].2 += 0.5 * w,
                    None => {
                        acc[len] = (0, j, 0.5 * w);
                        len += 1;
                    }
                }
            }
        }
    }
    let acc = &mut acc[..len];
    for e in acc.iter_mut() {
        let bits = e.2.to_bits() as i32;
        let ordered = bits ^ ((((bits >> 31) as u32) >> 1) as i32);
        e.0 = (i64::from(ordered) << 16) | i64::from(u16::MAX - e.1);
    }
    // Insertion sort, largest key first.
    for i in 1..len {
        let mut k = i;
        while k > 0 && acc[k - 1].0 < acc[k].0 {
            acc.swap(k - 1, k);
            k -= 1;
        }
    }
    let acc = &acc[..len.min(INFLUENCES)];
    let sum: f32 = acc.iter().map(|e| e.2).sum();
    let mut j = [0u16; INFLUENCES];
    let mut w = [0f32; INFLUENCES];
    for (k, e) in acc.iter().enumerate() {
        j[k] = e.1;
        w[k] = e.2 / sum;
    }
    // The weights sum to 1 exactly: the rounding goes to the largest.
    let s: f32 = w.iter().sum();
    w[0] += 1.0 - s;
    (j, w)
}

/// A hasher for edge keys (two vertex indices): multiply and rotate, as the map's keys are
/// small integers from the build itself, not from outside.
#[derive(Default)]
struct EdgeHasher(u64);

impl std::hash::Hasher for EdgeHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u32(u32::from(*b));
        }
    }

    fn write_u32(&mut self, x: u32) {
        self.0 = (self.0.rotate_left(26) ^ u64::from(x)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// Where one step of midpoint subdivision of a list of triangles over `vertices` vertices puts
/// its new vertices (one for each edge, in the order the triangles first meet the edges) and
/// its four triangles for each.
pub(crate) struct Subdivision {
    source: Vec<[u32; 3]>,
    vertices: usize,
    /// Each edge's ends, as the first triangle on it meets them.
    edges: Vec<(u32, u32)>,
    triangles: Vec<[u32; 3]>,
}

impl Subdivision {
    /// The plan for `triangles` over `vertices` vertices.
    fn new(triangles: &[[u32; 3]], vertices: usize) -> Subdivision {
        let mut edges = Vec::with_capacity(3 * triangles.len() / 2);
        let mut fine = Vec::with_capacity(4 * triangles.len());
        let mut mid: HashMap<(u32, u32), u32, BuildHasherDefault<EdgeHasher>> =
            HashMap::with_capacity_and_hasher(3 * triangles.len() / 2, BuildHasherDefault::default());
        let mut midpoint = |a: u32, b: u32| -> u32 {
            let key = if a < b { (a, b) } else { (b, a) };
            *mid.entry(key).or_insert_with(|| {
                edges.push((a, b));
                (vertices + edges.len() - 1) as u32
            })
        };
        for &[a, b, c] in triangles {
            let ab = midpoint(a, b);
            let bc = midpoint(b, c);
            let ca = midpoint(c, a);
            fine.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        Subdivision { source: triangles.to_vec(), vertices, edges, triangles: fine }
    }

    /// The plan for the body's triangles ([`crate::body::base::triangles`]), which every
    /// creature shares: made once.
    fn body() -> &'static Subdivision {
        static BODY: OnceLock<Subdivision> = OnceLock::new();
        BODY.get_or_init(|| Subdivision::new(&crate::body::base::triangles(), crate::body::base::VERTEX_COUNT))
    }
}

/// The triangles one step of [`subdivide`] made `fine` from, in order: each source
/// triangle's corners are the first corner of the first of its four, the second of the
/// second's, the third of the third's (the same surface, a quarter of the triangles).
pub(crate) fn coarse(fine: &[[u32; 3]]) -> impl Iterator<Item = [u32; 3]> + '_ {
    fine.chunks_exact(4).map(|q| [q[0][0], q[1][1], q[2][2]])
}

/// One step of midpoint subdivision: every triangle into four, each edge's midpoint shared by
/// the triangles on both sides (the surface stays closed), its skin the mean of the edge's ends.
pub(crate) fn subdivide(m: &Fine) -> Fine {
    let body = Subdivision::body();
    let own;
    let plan = if body.vertices == m.positions.len() && body.source == m.triangles {
        body
    } else {
        own = Subdivision::new(&m.triangles, m.positions.len());
        &own
    };
    let n = m.positions.len() + plan.edges.len();
    let mut out = Fine {
        positions: Vec::with_capacity(n),
        straight: Vec::with_capacity(n),
        triangles: plan.triangles.clone(),
        joints: Vec::with_capacity(n),
        weights: Vec::with_capacity(n),
    };
    out.positions.extend_from_slice(&m.positions);
    out.straight.extend_from_slice(&m.straight);
    out.joints.extend_from_slice(&m.joints);
    out.weights.extend_from_slice(&m.weights);
    for &(a, b) in &plan.edges {
        let (ia, ib) = (a as usize, b as usize);
        out.positions.push(0.5 * (m.positions[ia] + m.positions[ib]));
        out.straight.push(0.5 * (m.straight[ia] + m.straight[ib]));
        let (j, w) = mix(m.joints[ia], m.weights[ia], m.joints[ib], m.weights[ib]);
        out.joints.push(j);
        out.weights.push(w);
    }
    out
}

/// The hash's factor for each axis.
const HASH_AXES: [u32; 3] = [0x8da6_b343, 0xd816_3841, 0xcb1a_b31f];

/// A lattice point's hash in `[0, 1)` from its three axes' products and the salt, xored
/// together (`x × HASH_AXES[0] ^ y × HASH_AXES[1] ^ z × HASH_AXES[2] ^ salt`).
fn finish_hash(mut h: u32) -> f32 {
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    // Below 2²⁴: as a signed integer, the same number.
    ((h >> 8) as i32) as f32 / 16_777_216.0
}

/// 1.5 × 2²³: a float below 2²² in size plus this lands in `[2²³, 2²⁴)`, where floats are
/// the integers, so the sum is the float rounded to the nearest integer, and its bits less
/// `ROUND`'s are that integer.
const ROUND: f32 = 12_582_912.0;

/// The cell of `p` (each coordinate rounded down) and its corner: the same as `p.floor()`
/// and its coordinates `as i32`, without the software `floor` a baseline x86-64 build calls or
/// the float-to-integer conversions.
fn cell_of(p: Vec3) -> ((i32, i32, i32), Vec3) {
    if p.abs().max_element() < 4_194_304.0 {
        let y = p + Vec3::splat(ROUND);
        let r = y - Vec3::splat(ROUND);
        // Rounded up: one less.
        let up = r.cmpgt(p);
        let corner = Vec3::select(up, r - Vec3::ONE, r);
        let int = |y: f32, up: bool| (y.to_bits() as i32).wrapping_sub(ROUND.to_bits() as i32) - i32::from(up);
        ((int(y.x, up.x), int(y.y, up.y), int(y.z, up.z)), corner)
    } else {
        let f = p.floor();
        ((f.x as i32, f.y as i32, f.z as i32), f)
    }
}

/// A lattice cell: its corner's coordinates.
type Cell = (i32, i32, i32);

/// How many cells [`NoiseCells`] keeps for each octave.
const NOISE_SLOTS: usize = 16;

/// The lattice values of the cells the noise looked at lately, for the next points': a body's
/// faces come strip by strip, ring after ring, so most lie in the cells of the faces before
/// (beside them on the ring, or on the ring before), and a cell's values are the same whichever
/// point looks them up. A cell keeps its slot (from its coordinates, neighbours in other
/// slots) until another cell with that slot replaces it.
pub(crate) struct NoiseCells {
    /// Each octave's of the mottling: cells and their corners' hashes.
    mottle: [Memo; 2],
}

impl Default for NoiseCells {
    fn default() -> NoiseCells {
        NoiseCells { mottle: [[None; NOISE_SLOTS]; 2] }
    }
}

/// One octave's cells in [`NoiseCells`]: each slot's cell and its corners' hashes.
type Memo = [Option<(Cell, [f32; 8])>; NOISE_SLOTS];

/// The hashes of the eight corners of `cell` (x fastest, then y, then z) for `salt`, from
/// `memo` if its slot holds that cell, else made and kept there.
#[inline]
fn corner_hashes(cell: Cell, salt: u32, memo: &mut Memo) -> [f32; 8] {
    let (x, y, z) = cell;
    let slot = (x.wrapping_add(y.wrapping_mul(3)).wrapping_add(z.wrapping_mul(5)) as u32 as usize) % NOISE_SLOTS;
    let memo = &mut memo[slot];
    match memo {
        Some((c, h)) if *c == cell => *h,
        _ => {
            // Each axis' two products made once (a corner's hash xors one of each).
            let axis =
                |v: i32, k: usize| [(v as u32).wrapping_mul(HASH_AXES[k]), ((v + 1) as u32).wrapping_mul(HASH_AXES[k])];
            let (hx, hy, hz) = (axis(x, 0), axis(y, 1), axis(z, 2));
            let corner: [u32; 8] = std::array::from_fn(|k| hx[k & 1] ^ hy[(k >> 1) & 1] ^ hz[k >> 2] ^ salt);
            let h = corner.map(finish_hash);
            *memo = Some((cell, h));
            h
        }
    }
}

/// Smooth value noise in `[0, 1]`; `memo` holds the corners' hashes of cells this `salt`
/// looked at, each in its slot.
#[inline]
fn value_noise(p: Vec3, salt: u32, memo: &mut Memo) -> f32 {
    let (cell, f) = cell_of(p);
    let t = p - f;
    let s = t * t * (Vec3::splat(3.0) - 2.0 * t);
    let h = corner_hashes(cell, salt, memo);
    let (wx, wy, wz) = ([1.0 - s.x, s.x], [1.0 - s.y, s.y], [1.0 - s.z, s.z]);
    let wxy = [wx[0] * wy[0], wx[1] * wy[0], wx[0] * wy[1], wx[1] * wy[1]];
    let mut acc = 0.0;
    for k in 0..8 {
        acc += wxy[k & 3] * wz[k >> 2] * h[k];
    }
    acc
}

/// [`value_noise`] at four points, one to a lane: each lane's arithmetic is the one point's,
/// operation for operation (the same IEEE products, sums and differences in the same order),
/// so each lane is that point's noise to the bit.
#[inline]
fn value_noise4(p: [Vec3; 4], salt: u32, memo: &mut Memo) -> Vec4 {
    let mut t = [Vec3::ZERO; 4];
    let mut h = [[0.0f32; 8]; 4];
    for l in 0..4 {
        let (cell, f) = cell_of(p[l]);
        t[l] = p[l] - f;
        h[l] = corner_hashes(cell, salt, memo);
    }
    let lanes = |a: fn(&Vec3) -> f32| Vec4::new(a(&t[0]), a(&t[1]), a(&t[2]), a(&t[3]));
    let smooth = |t: Vec4| t * t * (Vec4::splat(3.0) - 2.0 * t);
    let (sx, sy, sz) = (smooth(lanes(|v| v.x)), smooth(lanes(|v| v.y)), smooth(lanes(|v| v.z)));
    let (wx, wy, wz) = ([Vec4::ONE - sx, sx], [Vec4::ONE - sy, sy], [Vec4::ONE - sz, sz]);
    let wxy = [wx[0] * wy[0], wx[1] * wy[0], wx[0] * wy[1], wx[1] * wy[1]];
    let mut acc = Vec4::ZERO;
    for k in 0..8 {
        acc += wxy[k & 3] * wz[k >> 2] * Vec4::new(h[0][k], h[1][k], h[2][k], h[3][k]);
    }
    acc
}

/// A spot covers the points nearer than this to one of the jittered points, one per unit cell,
/// of Worley noise.
const SPOT_RADIUS: f32 = 0.3;

/// Whether `p` lies in a spot: nearer than [`SPOT_RADIUS`] to the jittered point of a unit
/// cell (its cell's, or a neighbour's). The same as the distance to the nearest point (Worley
/// noise) being less than the radius, without looking at the neighbours that cannot be that
/// near.
fn in_spot(p: Vec3, salt: u32) -> bool {
    let ((x, y, z), f) = cell_of(p);
    let point = |cx: i32, cy: i32, cz: i32| {
        let h = (cx as u32).wrapping_mul(HASH_AXES[0])
            ^ (cy as u32).wrapping_mul(HASH_AXES[1])
            ^ (cz as u32).wrapping_mul(HASH_AXES[2])
            ^ salt;
        Vec3::new(cx as f32 + finish_hash(h), cy as f32 + finish_hash(h ^ 0x9e37), cz as f32 + finish_hash(h ^ 0x7f4a))
    };
    let near = |q: Vec3| q.distance_squared(p).sqrt() < SPOT_RADIUS;
    // The own cell first: its point is the likeliest to be near.
    if near(point(x, y, z)) {
        return true;
    }
    // A neighbour's point is at least as far from `p` as `p` lies from the side they share,
    // on each axis where the neighbour lies off the cell: one is looked at only if these gaps
    // (squared and summed) come within the radius, by a margin well above their rounding and
    // the distances' (coordinates here stay below a few hundred).
    let reach = SPOT_RADIUS * SPOT_RADIUS * 1.001 + 1e-3;
    let below = p - f;
    let above = Vec3::ONE - below;
    // Each axis' cells within reach: the level one, and a side whose gap is.
    let cells = |lo: f32, hi: f32| {
        let mut c = [(0, 0.0); 3];
        let mut n = 1;
        for (d, g) in [(-1, lo * lo), (1, hi * hi)] {
            if g <= reach {
                c[n] = (d, g);
                n += 1;
            }
        }
        (c, n)
    };
    let ((cx, nx), (cy, ny), (cz, nz)) = (cells(below.x, above.x), cells(below.y, above.y), cells(below.z, above.z));
    for &(dz, gz) in &cz[..nz] {
        for &(dy, gy) in &cy[..ny] {
            for &(dx, gx) in &cx[..nx] {
                if (dx, dy, dz) != (0, 0, 0) && gx + gy + gz <= reach && near(point(x + dx, y + dy, z + dz)) {
                    return true;
                }
            }
        }
    }
    false
}

fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The body colour at a point of the straight body: `rel` is its place in the body's bounds
/// (`0..1` on each axis), `p` the point itself, `length` the body length. The build paints
/// each body face with the colour at its centroid (and a ±4% shade of its own).
#[must_use]
#[inline]
pub fn body_colour(g: &PaintGenes, pal: &crate::Palette, stripes: u8, rel: Vec3, p: Vec3, length: f32) -> [f32; 3] {
    body_colour_in(&mut NoiseCells::default(), g, pal, stripes, rel, p, length)
}

/// [`body_colour`] with the lattice values of the cells the point before looked at.
#[inline]
pub(crate) fn body_colour_in(
    cells: &mut NoiseCells,
    g: &PaintGenes,
    pal: &crate::Palette,
    stripes: u8,
    rel: Vec3,
    p: Vec3,
    length: f32,
) -> [f32; 3] {
    let mottle = (g.mottle > 0.0).then(|| {
        let q = noise_point(g, p, length);
        let [m9, m23] = &mut cells.mottle;
        value_noise(q * 9.0, 0x3011, m9) * 0.65 + value_noise(q * 23.0, 0x3012, m23) * 0.35
    });
    body_colour_with(g, pal, stripes, rel, p, length, mottle)
}

/// Where in the noise the pattern at point `p` of a body `length` long is taken from.
#[inline]
fn noise_point(g: &PaintGenes, p: Vec3, length: f32) -> Vec3 {
    p / length + Vec3::splat(13.0 * g.offset)
}

/// The mottling's noise ([`body_colour`]'s two octaves) at the points `ps` of a body `length`
/// long, four at a time ([`value_noise4`]): for each, the value [`body_colour_in`] makes.
pub(crate) fn mottles(cells: &mut NoiseCells, g: &PaintGenes, ps: &[Vec3], length: f32) -> Vec<f32> {
    let mut out = Vec::with_capacity(ps.len());
    let [m9, m23] = &mut cells.mottle;
    let mut quads = ps.chunks_exact(4);
    for quad in &mut quads {
        let q: [Vec3; 4] = std::array::from_fn(|l| noise_point(g, quad[l], length));
        let n =
            value_noise4(q.map(|q| q * 9.0), 0x3011, m9) * 0.65 + value_noise4(q.map(|q| q * 23.0), 0x3012, m23) * 0.35;
        out.extend(n.to_array());
    }
    for &p in quads.remainder() {
        let q = noise_point(g, p, length);
        out.push(value_noise(q * 9.0, 0x3011, m9) * 0.65 + value_noise(q * 23.0, 0x3012, m23) * 0.35);
    }
    out
}

/// [`body_colour`] with the mottling's noise at the point given (`None` where the genes
/// mottle nothing).
#[inline]
pub(crate) fn body_colour_with(
    g: &PaintGenes,
    pal: &crate::Palette,
    stripes: u8,
    rel: Vec3,
    p: Vec3,
    length: f32,
    mottle: Option<f32>,
) -> [f32; 3] {
    let up = rel.y;
    let u = rel.z;
    // Countershading: the belly colour underneath, shading into the back.
    let lo = 0.2 + 0.25 * (1.0 - g.countershade);
    let mut c = lerp3(pal.belly, pal.back, smoothstep(lo - 0.15, lo + 0.3, up));
    let back = smoothstep(0.35, 0.55, up);
    if stripes > 0 && up > 0.55 && (u * f32::from(stripes) + 0.25).fract() < 0.3 {
        c = pal.accent;
    }
    let q = noise_point(g, p, length);
    if g.bands > 0.7 {
        // A band along each flank, fading out at the ends.
        let centre = 0.58 + 0.1 * (g.bands - 0.7) / 0.3;
        let half = 0.05 + 0.03 * g.offset;
        let ends = smoothstep(0.05, 0.15, u) * (1.0 - smoothstep(0.85, 0.95, u));
        if (up - centre).abs() < half && ends > 0.5 {
            c = lerp3(c, pal.accent, 0.85);
        }
    }
    if g.spots > 0.55 && back > 0.0 {
        let density = 7.0 + 16.0 * (g.spots - 0.55) / 0.45;
        if in_spot(q * density, 0x5107) {
            c = lerp3(c, lerp3(pal.accent, pal.back, 0.25), back);
        }
    }
    if let Some(n) = mottle {
        let shade = 1.0 + 0.45 * g.mottle * (n - 0.5);
        c = c.map(|x| x * shade);
    }
    c.map(|x| x.clamp(0.0, 1.0))
}

/// The body's pattern as a `width × height` texture for a cylindrical mapping of a body with
/// bounds `lo..hi` (the straight body's, `z` along it): column `i` lies `(i + ½) / width` of
/// the way from the tail end to the head end, row `j` at the angle `τ (j + ½) / height` about
/// the body's axis, from the belly's midline round by the left side, on the ellipse that
/// fits the bounds' cross-section. Linear RGB, row after row.
///
/// The exporter does not use it: a body carries its pattern as per-face colours on a
/// surface subdivided to show it. This is the other way the looks issue asked to measure —
/// a generated texture with UVs — for `creature-gltf`'s `texture_study` example and the
/// `paint/` benches.
#[must_use]
pub fn cylinder_texture(
    g: &PaintGenes,
    pal: &crate::Palette,
    stripes: u8,
    (lo, hi): (Vec3, Vec3),
    width: usize,
    height: usize,
) -> Vec<[f32; 3]> {
    let size = (hi - lo).max(Vec3::splat(1e-6));
    let mut out = Vec::with_capacity(width * height);
    let mut cells = NoiseCells::default();
    for j in 0..height {
        let a = std::f32::consts::TAU * (j as f32 + 0.5) / height as f32;
        let (s, c) = a.sin_cos();
        // From the belly (rel y 0) up the left side (rel x 1) to the back and down the right.
        let (x, y) = (0.5 + 0.5 * s, 0.5 - 0.5 * c);
        for i in 0..width {
            let rel = Vec3::new(x, y, (i as f32 + 0.5) / width as f32);
            out.push(body_colour_in(&mut cells, g, pal, stripes, rel, lo + rel * size, size.z));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noise as it was first written (a lattice point's hash, the floor, each corner's
    /// weight and each neighbour's gap made one at a time), against which the faster one must
    /// agree to the bit.
    mod reference {
        use glam::Vec3;

        fn hash3(x: i32, y: i32, z: i32, salt: u32) -> f32 {
            let mut h = (x as u32).wrapping_mul(super::HASH_AXES[0])
                ^ (y as u32).wrapping_mul(super::HASH_AXES[1])
                ^ (z as u32).wrapping_mul(super::HASH_AXES[2])
                ^ salt;
            h ^= h >> 13;
            h = h.wrapping_mul(0x5bd1_e995);
            h ^= h >> 15;
            (h >> 8) as f32 / 16_777_216.0
        }

        pub fn value_noise(p: Vec3, salt: u32) -> f32 {
            let f = p.floor();
            let (x, y, z) = (f.x as i32, f.y as i32, f.z as i32);
            let t = p - f;
            let s = t * t * (Vec3::splat(3.0) - 2.0 * t);
            let (wx, wy, wz) = ([1.0 - s.x, s.x], [1.0 - s.y, s.y], [1.0 - s.z, s.z]);
            let mut acc = 0.0;
            for dz in 0..2 {
                for dy in 0..2 {
                    for dx in 0..2 {
                        let w = wx[dx] * wy[dy] * wz[dz];
                        acc += w * hash3(x + dx as i32, y + dy as i32, z + dz as i32, salt);
                    }
                }
            }
            acc
        }

        pub fn jitter(cx: i32, cy: i32, cz: i32, salt: u32) -> Vec3 {
            Vec3::new(
                cx as f32 + hash3(cx, cy, cz, salt),
                cy as f32 + hash3(cx, cy, cz, salt ^ 0x9e37),
                cz as f32 + hash3(cx, cy, cz, salt ^ 0x7f4a),
            )
        }

        pub fn cell_distance(p: Vec3, salt: u32) -> f32 {
            let f = p.floor();
            let (x, y, z) = (f.x as i32, f.y as i32, f.z as i32);
            let below = p - f;
            let above = Vec3::ONE - below;
            let gap = |d: i32, lo: f32, hi: f32| match d {
                -1 => lo,
                1 => hi,
                _ => 0.0,
            };
            let point = |cx: i32, cy: i32, cz: i32| jitter(cx, cy, cz, salt);
            let mut best = point(x, y, z).distance_squared(p);
            for dz in -1..=1 {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if (dx, dy, dz) == (0, 0, 0) {
                            continue;
                        }
                        let g =
                            Vec3::new(gap(dx, below.x, above.x), gap(dy, below.y, above.y), gap(dz, below.z, above.z));
                        if g.length_squared() > best * 1.001 + 1e-3 {
                            continue;
                        }
                        best = best.min(point(x + dx, y + dy, z + dz).distance_squared(p));
                    }
                }
            }
            best.sqrt()
        }
    }

    #[test]
    fn the_noise_is_the_reference_noise_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let mut points: Vec<Vec3> = (0..20_000)
            .map(|i| {
                let scale = [1.0, 30.0, 400.0, 1e5][i % 4];
                Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * scale
            })
            .collect();
        // Lattice points, their neighbours a rounding away, zeros of both signs and the edges
        // of the fast path.
        for v in [0.0f32, -0.0, 1.0, -1.0, 3.0, -7.0, 0.5, -0.5, 4_194_303.5, -4_194_303.5, 4_194_304.0, 3e7, -3e7] {
            for w in [v, v.next_up(), v.next_down()] {
                points.push(Vec3::new(w, -w, 0.25));
                points.push(Vec3::splat(w));
            }
        }
        // Points on the edges of spots: a rounding or two from a spot radius of a cell's point.
        for i in 0..20_000 {
            let c = [rng.random_range(-40..40), rng.random_range(-40..40), rng.random_range(-40..40)];
            let dir = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
                .normalize_or(Vec3::X);
            let r = [SPOT_RADIUS, SPOT_RADIUS.next_up(), SPOT_RADIUS.next_down(), 0.2999, 0.3001][i % 5];
            points.push(reference::jitter(c[0], c[1], c[2], [0x3011, 0x5107][i % 2]) + dir * r);
        }
        // Four at a time, one to a lane, with and without the cells before.
        let mut four = [None; NOISE_SLOTS];
        for quad in points.chunks_exact(4) {
            let q: [Vec3; 4] = std::array::from_fn(|l| quad[l]);
            let lanes = value_noise4(q, 0x3012, &mut four).to_array();
            let alone = value_noise4(q, 0x3012, &mut [None; NOISE_SLOTS]).to_array();
            for l in 0..4 {
                let want = reference::value_noise(q[l], 0x3012).to_bits();
                assert_eq!((lanes[l].to_bits(), alone[l].to_bits()), (want, want), "{}", q[l]);
            }
        }
        // Each point alone and after the ones before (whose cells it often shares).
        let mut mottle = [None; NOISE_SLOTS];
        let mut edges = 0;
        for p in points {
            for salt in [0x3011, 0x5107] {
                let want = (reference::value_noise(p, salt).to_bits(), reference::cell_distance(p, salt));
                assert_eq!(value_noise(p, salt, &mut [None; NOISE_SLOTS]).to_bits(), want.0, "{p}");
                assert_eq!(in_spot(p, salt), want.1 < SPOT_RADIUS, "{p}");
                edges += usize::from((want.1 - SPOT_RADIUS).abs() < 1e-6);
                if salt == 0x3011 {
                    assert_eq!(value_noise(p, salt, &mut mottle).to_bits(), want.0, "{p}");
                }
            }
        }
        assert!(edges > 1_000, "{edges} points on an edge");
    }

    /// The skin mix as it was first written (a general sort), against which the faster one
    /// must agree to the bit.
    fn mix_reference(
        ja: [u16; INFLUENCES],
        wa: [f32; INFLUENCES],
        jb: [u16; INFLUENCES],
        wb: [f32; INFLUENCES],
    ) -> ([u16; 4], [f32; 4]) {
        let mut acc: Vec<(u16, f32)> = Vec::new();
        for (j, w) in ja.iter().zip(wa).chain(jb.iter().zip(wb)) {
            if w <= 0.0 {
                continue;
            }
            match acc.iter_mut().find(|(k, _)| k == j) {
                Some(e) => e.1 += 0.5 * w,
                None => acc.push((*j, 0.5 * w)),
            }
        }
        acc.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        acc.truncate(INFLUENCES);
        let sum: f32 = acc.iter().map(|e| e.1).sum();
        let mut j = [0u16; INFLUENCES];
        let mut w = [0f32; INFLUENCES];
        for (k, (jj, ww)) in acc.iter().enumerate() {
            j[k] = *jj;
            w[k] = ww / sum;
        }
        let s: f32 = w.iter().sum();
        w[0] += 1.0 - s;
        (j, w)
    }

    #[test]
    fn the_skin_mix_is_the_reference_mix_to_the_bit() {
        let mut rnd = crate::test_stream(0x9e37_79b9_7f4a_7c15);
        for case in 0..50_000 {
            // Few joints, so that the two skins share some; weights zero now and then, equal
            // now and then (ties go by joint).
            let mut skin = || {
                let j: [u16; 4] = std::array::from_fn(|_| (rnd() * 6.0) as u16);
                let w: [f32; 4] = std::array::from_fn(|_| match (rnd() * 5.0) as u32 {
                    0 => 0.0,
                    1 => 0.25,
                    _ => rnd(),
                });
                (j, w)
            };
            let ((ja, wa), (mut jb, mut wb)) = (skin(), skin());
            if case % 3 == 0 {
                // On the same joints in the same slots, as most edges of a body are, with the
                // same weights now and then, and zero where the first's are.
                jb = ja;
                wb = if case % 2 == 0 { wa } else { std::array::from_fn(|k| if wa[k] <= 0.0 { 0.0 } else { wb[k] }) };
            }
            let (got, want) = (mix(ja, wa, jb, wb), mix_reference(ja, wa, jb, wb));
            assert_eq!(got.0, want.0, "case {case}");
            assert_eq!(got.1.map(f32::to_bits), want.1.map(f32::to_bits), "case {case}");
        }
    }

    #[test]
    fn the_mottling_four_at_a_time_is_each_face_s_own() {
        let pal = crate::Palette { back: [0.5, 0.3, 0.2], belly: [0.9, 0.85, 0.8], accent: [0.1, 0.1, 0.1] };
        let g = PaintGenes { mottle: 0.8, spots: 0.8, offset: 0.37, ..PaintGenes::default() };
        let mut rnd = crate::test_stream(0x1234_5678_9abc_def1);
        // Points along a body, strip by strip as faces come, and a few not a multiple of four.
        let ps: Vec<Vec3> =
            (0..1003).map(|i| Vec3::new(rnd() - 0.5, rnd() - 0.5, i as f32 / 1003.0 - 0.5) * 1.7).collect();
        let n = mottles(&mut NoiseCells::default(), &g, &ps, 1.7);
        assert_eq!(n.len(), ps.len());
        let mut cells = NoiseCells::default();
        for (p, n) in ps.iter().zip(&n) {
            let rel = (*p / 1.7 + Vec3::splat(0.5)).clamp(Vec3::ZERO, Vec3::ONE);
            let want = body_colour_in(&mut cells, &g, &pal, 3, rel, *p, 1.7);
            assert_eq!(body_colour_with(&g, &pal, 3, rel, *p, 1.7, Some(*n)), want, "{p}");
        }
    }

    #[test]
    fn subdivision_keeps_the_surface_closed_and_the_skins_valid() {
        let (p, t) = crate::body::head::sphere(Vec3::ZERO, Vec3::Z, 1.0);
        let n = p.len();
        let m = Fine {
            positions: p.clone(),
            straight: p,
            triangles: t.clone(),
            joints: (0..n)
                .map(|i| if i % 2 == 0 { [(i % 3) as u16, 5, 0, 0] } else { [(i % 3) as u16, 0, 0, 0] })
                .collect(),
            weights: (0..n).map(|i| if i % 2 == 0 { [0.7, 0.3, 0.0, 0.0] } else { [1.0, 0.0, 0.0, 0.0] }).collect(),
        };
        let f = subdivide(&m);
        assert_eq!(f.triangles.len(), 4 * t.len());
        assert!(coarse(&f.triangles).eq(t.iter().copied()), "the source triangles back");
        let mut edges = std::collections::HashSet::new();
        for tri in &f.triangles {
            for e in 0..3 {
                assert!(edges.insert((tri[e], tri[(e + 1) % 3])), "edge used twice");
            }
        }
        for &(a, b) in &edges {
            assert!(edges.contains(&(b, a)), "open edge");
        }
        for (j, w) in f.joints.iter().zip(&f.weights) {
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            for k in 0..4 {
                assert!(w[k] >= 0.0 && (w[k] > 0.0 || j[k] == 0));
            }
        }
        // Same volume: midpoints of flat triangles change no shape.
        let vol = |pos: &[Vec3], tris: &[[u32; 3]]| crate::geometry::volume_centroid(pos, tris).0;
        assert!((vol(&f.positions, &f.triangles) - vol(&m.positions, &m.triangles)).abs() < 1e-5);
    }

    #[test]
    fn the_texture_is_the_pattern_around_the_body() {
        let pal = crate::Palette { back: [0.5, 0.3, 0.2], belly: [0.9, 0.85, 0.8], accent: [0.1, 0.1, 0.1] };
        let g = PaintGenes { countershade: 1.0, ..PaintGenes::default() };
        let (w, h) = (16, 8);
        let tex = cylinder_texture(&g, &pal, 0, (Vec3::splat(-1.0), Vec3::splat(1.0)), w, h);
        assert_eq!(tex.len(), w * h);
        // The first and last rows lie by the belly's midline, the middle rows on the back.
        let lum = |c: [f32; 3]| c.iter().sum::<f32>();
        assert!(lum(tex[0]) > lum(tex[(h / 2) * w]) && lum(tex[(h - 1) * w]) > lum(tex[(h / 2 - 1) * w]));
        // Each texel is the colour at its place on the body.
        let rel = Vec3::new(
            0.5 + 0.5 * (std::f32::consts::TAU * 2.5 / 8.0).sin(),
            0.5 - 0.5 * (std::f32::consts::TAU * 2.5 / 8.0).cos(),
            3.5 / 16.0,
        );
        assert_eq!(tex[2 * w + 3], body_colour(&g, &pal, 0, rel, Vec3::splat(-1.0) + rel * 2.0, 2.0));
    }

    #[test]
    fn patterns_change_the_colours_they_claim_to() {
        let pal = crate::Palette { back: [0.5, 0.3, 0.2], belly: [0.9, 0.85, 0.8], accent: [0.1, 0.1, 0.1] };
        let plain = PaintGenes::default();
        let spotted = PaintGenes { spots: 0.9, ..plain };
        let (mut spot_faces, mut n) = (0, 0);
        for i in 0..400 {
            let rel = Vec3::new(0.5, 0.8, i as f32 / 400.0);
            let p = Vec3::new(0.1, 0.2, i as f32 / 400.0);
            n += 1;
            if body_colour(&spotted, &pal, 0, rel, p, 1.0) != body_colour(&plain, &pal, 0, rel, p, 1.0) {
                spot_faces += 1;
            }
        }
        assert!(spot_faces > n / 20 && spot_faces < n * 9 / 10, "spots on {spot_faces} of {n}");
        // Countershading: the belly is lighter than the back.
        let belly = body_colour(&plain, &pal, 0, Vec3::new(0.5, 0.05, 0.5), Vec3::ZERO, 1.0);
        let back = body_colour(&plain, &pal, 0, Vec3::new(0.5, 0.95, 0.5), Vec3::ZERO, 1.0);
        assert!(belly.iter().sum::<f32>() > back.iter().sum::<f32>());
    }
}
