//! Fish looks: genes that make swimmers differ in outline the way real fish do — a deep
//! (angelfish), slender (eel) or streamlined (tuna) body, a long soft fin along the back clear
//! of the dorsal fins, an anal fin under the tail, a pair of pelvic fins under the belly and a
//! billfish's sword ahead of the mouth. The tail fin's five shapes are a limb gene
//! ([`crate::limb_genes::TailStyle`]); [`FishGenes::sample`] picks them too, to suit the body.
//!
//! The profile reshapes the lattice slices before the body is deformed
//! ([`FishGenes::profile_slices`]), keeping every slice gene inside the range
//! [`crate::Genome::validate`] accepts. The fins grown here have no joints of their own: each
//! vertex takes the body's skin at its place along the spine, so they bend with the body's
//! wave exactly as the skin they stand on. The sword is rigid on the head.

use glam::{Vec2, Vec3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::gene_spec::FFD_RANGE;
use crate::genome::FFD_SLICES;
use crate::kind::Kind;
use crate::limb_genes::TailStyle;
use crate::parts::{Outline, PartMesh, rigid};
use crate::rig::skin::INFLUENCES;

/// A swimmer's body profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    /// Spindle-shaped, tapering to both ends (tuna, mackerel).
    Fusiform,
    /// Tall and short, a disc on a narrow tail stalk (angelfish, discus).
    Deep,
    /// Long, low and narrow (eel, needlefish).
    Slender,
}

/// Genes of a swimmer's looks, each in `[0, 1]`. Other kinds ignore them. Genomes written before
/// fish had these genes read as [`FishGenes::default`]: the plain spindle body, no extra fins.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FishGenes {
    /// Body profile.
    pub profile: Profile,
    /// How strongly the profile reshapes the body: 0 not at all.
    pub profile_amount: f32,
    /// A long, low soft fin along the back, on the longest stretch between a third of the
    /// way back and the tail that no dorsal fin stands on, above [`RIDGE_FROM`].
    pub ridge: f32,
    /// Its height.
    pub ridge_height: f32,
    /// An anal fin under the tail above [`ANAL_FROM`].
    pub anal: f32,
    /// Its size.
    pub anal_size: f32,
    /// A pair of pelvic fins under the belly above [`PELVIC_FROM`].
    pub pelvic: f32,
    /// Their size.
    pub pelvic_size: f32,
    /// A billfish's sword ahead of the mouth above [`SWORD_FROM`].
    pub sword: f32,
    /// Its length.
    pub sword_length: f32,
}

/// [`FishGenes::ridge`] above which a swimmer has a ridge fin.
pub const RIDGE_FROM: f32 = 0.6;
/// [`FishGenes::anal`] above which a swimmer has an anal fin.
pub const ANAL_FROM: f32 = 0.4;
/// [`FishGenes::pelvic`] above which a swimmer has pelvic fins.
pub const PELVIC_FROM: f32 = 0.5;
/// [`FishGenes::sword`] above which a swimmer has a sword.
pub const SWORD_FROM: f32 = 0.85;

impl Default for FishGenes {
    fn default() -> Self {
        FishGenes {
            profile: Profile::Fusiform,
            profile_amount: 0.0,
            ridge: 0.0,
            ridge_height: 0.5,
            anal: 0.0,
            anal_size: 0.5,
            pelvic: 0.0,
            pelvic_size: 0.5,
            sword: 0.0,
            sword_length: 0.5,
        }
    }
}

fn pick<T: Copy>(x: f32, odds: &[(f32, T)]) -> T {
    let mut acc = 0.0;
    for &(p, v) in odds {
        acc += p;
        if x < acc {
            return v;
        }
    }
    odds[odds.len() - 1].1
}

impl FishGenes {
    /// Draws fish genes from `rng` (swimmers; other kinds get the default), and the tail
    /// fin's shape to suit the profile: eels mostly pointed tails, deep bodies rounded and
    /// square ones, spindles forked and crescent ones.
    pub fn sample(kind: Kind, rng: &mut impl Rng) -> (FishGenes, TailStyle) {
        use crate::gene_spec as spec;
        // Every kind draws every gene, in this order; only swimmers keep them.
        let swimmer = Kind::Swimming;
        let mut u = || rng.random::<f32>();
        let profile = pick(u(), &[(0.4, Profile::Fusiform), (0.3, Profile::Deep), (0.3, Profile::Slender)]);
        let mut g = FishGenes {
            profile,
            profile_amount: spec::FISH_PROFILE_AMOUNT.pick(swimmer, u()),
            ridge: spec::FISH_RIDGE.pick(swimmer, u()),
            ridge_height: spec::FISH_RIDGE_HEIGHT.pick(swimmer, u()),
            anal: spec::FISH_ANAL.pick(swimmer, u()),
            anal_size: spec::FISH_ANAL_SIZE.pick(swimmer, u()),
            pelvic: spec::FISH_PELVIC.pick(swimmer, u()),
            pelvic_size: spec::FISH_PELVIC_SIZE.pick(swimmer, u()),
            sword: spec::FISH_SWORD.pick(swimmer, u()),
            sword_length: spec::FISH_SWORD_LENGTH.pick(swimmer, u()),
        };
        use TailStyle::{Fan, Forked, Lunate, Pointed, Truncate};
        let tail = match profile {
            Profile::Fusiform => {
                pick(u(), &[(0.3, Forked), (0.3, Lunate), (0.15, Truncate), (0.15, Fan), (0.1, Pointed)])
            }
            Profile::Deep => pick(u(), &[(0.2, Forked), (0.15, Lunate), (0.3, Truncate), (0.35, Fan)]),
            Profile::Slender => pick(u(), &[(0.45, Pointed), (0.2, Fan), (0.15, Truncate), (0.2, Forked)]),
        };
        // Eels mostly carry a ridge; deep bodies never a sword.
        if profile == Profile::Slender {
            let (lo, hi) = spec::SLENDER_RIDGE;
            g.ridge = lo + (hi - lo) * g.ridge;
        }
        if profile == Profile::Deep {
            g.sword *= SWORD_FROM;
        }
        // The other kinds keep the defaults (the specs' fixed values for them).
        if kind != Kind::Swimming {
            return (FishGenes::default(), tail);
        }
        (g, tail)
    }

    /// The lattice slice genes (sideways and vertical scale, tail to head, and spacing) as the
    /// profile reshapes them, each kept in the accepted range.
    #[must_use]
    pub fn profile_slices(
        &self,
        sx: &[f32; FFD_SLICES],
        sy: &[f32; FFD_SLICES],
        dz: &[f32; FFD_SLICES - 1],
    ) -> ([f32; FFD_SLICES], [f32; FFD_SLICES], [f32; FFD_SLICES - 1]) {
        let a = self.profile_amount.clamp(0.0, 1.0);
        let clamp = |v: f32| v.clamp(FFD_RANGE.0, FFD_RANGE.1);
        // 0 at the tail and head slices, 1 in the middle.
        let mid = |k: usize| (std::f32::consts::PI * k as f32 / (FFD_SLICES - 1) as f32).sin().max(0.0);
        // The head's two slices keep their genes' width and height (`w` is 0 there, 1 from the
        // ninth slice back): a flattened head would put the eyes under the dorsal fins.
        let w = |k: usize| (0.5 * (FFD_SLICES - 1 - k) as f32).min(1.0);
        // Sideways and vertical factors of slice `k`, and the spacing factor.
        let fx = |k: usize| match self.profile {
            Profile::Fusiform => 1.0 - 0.25 * a * (1.0 - mid(k)) * w(k),
            Profile::Deep => 1.0 - 0.15 * a * w(k),
            Profile::Slender => 1.0 - 0.2 * a * w(k),
        };
        let fy = |k: usize| match self.profile {
            Profile::Fusiform => 1.0 - 0.35 * a * (1.0 - mid(k)) * w(k),
            Profile::Deep => 1.0 + 0.75 * a * mid(k).powf(1.5),
            Profile::Slender => 1.0 - 0.45 * a * w(k),
        };
        let fz = match self.profile {
            Profile::Fusiform => 1.0 + 0.1 * a,
            Profile::Deep => 1.0 - 0.3 * a,
            Profile::Slender => 1.0 + 0.55 * a,
        };
        (
            std::array::from_fn(|k| clamp(sx[k] * fx(k))),
            std::array::from_fn(|k| clamp(sy[k] * fy(k))),
            std::array::from_fn(|k| clamp(dz[k] * fz)),
        )
    }
}

/// Names of the parts this module adds.
pub const PART_NAMES: [&str; 5] = ["fin_ridge", "fin_anal", "fin_pelvic_L", "fin_pelvic_R", "sword"];

type Skin = ([u16; INFLUENCES], [f32; INFLUENCES]);

/// A swimmer's body as the fins are fitted to it, in body space.
pub struct FishBody<'a> {
    /// Body vertices.
    pub positions: &'a [Vec3],
    /// Body triangles.
    pub triangles: &'a [[u32; 3]],
    /// The body's front tip.
    pub nose: Vec3,
    /// The body's back tip, where the tail fin stands.
    pub tail: Vec3,
    /// Body length.
    pub length: f32,
    /// The `(back, front)` ends in `z` of each dorsal fin.
    pub dorsal: Vec<(f32, f32)>,
    /// The back end of the pectoral fins, if any.
    pub pectoral_end: Option<f32>,
}

impl FishBody<'_> {
    /// Where a ray from outside along `dir` through `(x, ·, z)` (or `(·, y, z)`) first meets the body.
    fn hit(&self, target: Vec3, dir: Vec3) -> Option<Vec3> {
        let from = target - dir * (2.0 * self.length);
        crate::geometry::ray_mesh(from, dir, self.positions, self.triangles).map(|(t, _)| from + dir * t)
    }

    /// The height of the top (`up`) or bottom surface by the mid-line at `z` (just off it: a
    /// ray along the mirror plane runs down the seam's edges, where it can miss both sides).
    fn surface_y(&self, z: f32, up: bool) -> Option<f32> {
        let dir = if up { Vec3::NEG_Y } else { Vec3::Y };
        self.hit(Vec3::new(0.003 * self.length, self.spine_y(z), z), dir).map(|p| p.y)
    }

    /// The spine's height at `z` (it runs straight from nose to tail).
    fn spine_y(&self, z: f32) -> f32 {
        let t = ((self.nose.z - z) / (self.nose.z - self.tail.z).max(1e-6)).clamp(0.0, 1.0);
        self.nose.y + (self.tail.y - self.nose.y) * t
    }

    fn z_at(&self, t: f32) -> f32 {
        self.nose.z + (self.tail.z - self.nose.z) * t
    }
}

/// A fin along the mid-line of the back (`up`) or belly from `z0` to `z1` (`z0 > z1`), of
/// height `height(s)` at `s` in `[0, 1]` from front to back, raked back by `rake` of its
/// height, `thickness` wide; each vertex skinned as the spine at its `z`.
#[allow(clippy::too_many_arguments)]
fn median_fin(
    body: &FishBody,
    z0: f32,
    z1: f32,
    up: bool,
    height: impl Fn(f32) -> f32,
    rake: f32,
    thickness: f32,
    skin_at: &dyn Fn(Vec3) -> Skin,
) -> Option<PartMesh> {
    const N: usize = 10;
    let sign = if up { 1.0 } else { -1.0 };
    let sink = 0.01 * body.length;
    let mut rings = Vec::with_capacity(N + 1);
    for i in 0..=N {
        let s = i as f32 / N as f32;
        let z = z0 + (z1 - z0) * s;
        let root = body.surface_y(z, up)? - sign * sink;
        let h = height(s) + sink;
        let tip = Vec3::new(0.0, root + sign * h, z - rake * h);
        let base = Vec3::new(0.0, root, z);
        let half = 0.5 * thickness * (1.0 - 0.5 * s);
        rings.push(vec![
            base + Vec3::X * half,
            tip + Vec3::X * (0.4 * half),
            tip - Vec3::X * (0.4 * half),
            base - Vec3::X * half,
        ]);
    }
    let mut m = PartMesh::default();
    let front = 0.5 * (rings[0][0] + rings[0][2]) + Vec3::Z * (0.02 * body.length);
    let back = 0.5 * (rings[N][0] + rings[N][2]) - Vec3::Z * (0.01 * body.length);
    m.loft(front, &rings, back, rigid(0));
    for k in 0..m.positions.len() {
        let p = m.positions[k];
        let (j, w) = skin_at(Vec3::new(0.0, body.spine_y(p.z), p.z));
        m.joints[k] = j;
        m.weights[k] = w;
    }
    Some(m)
}

/// The extra fins of a swimmer: a ridge along the back, an anal fin and pelvic fins, as
/// `(part name, mesh)`; painted in the part's default (fin) colours.
#[must_use]
pub fn fins(g: &FishGenes, body: &FishBody, skin_at: &dyn Fn(Vec3) -> Skin) -> Vec<(String, PartMesh)> {
    let l = body.length;
    let mut out = Vec::new();
    let bump = |s: f32| (std::f32::consts::PI * s).sin().max(0.0);
    // The ridge: along the longest stretch of the back, from a third of the way back to the
    // tail's root, that no dorsal fin stands on.
    if g.ridge > RIDGE_FROM {
        let (z0, z1) = longest_gap(body.z_at(0.3), body.z_at(0.93), &body.dorsal, 0.03 * l);
        let h = (0.03 + 0.05 * g.ridge_height) * l;
        if z0 - z1 > 0.15 * l
            && let Some(m) =
                median_fin(body, z0, z1, true, |s| h * (0.35 + 0.65 * bump(s).powf(0.4)), 0.3, 0.012 * l, skin_at)
        {
            out.push(("fin_ridge".to_owned(), m));
        }
    }
    // The anal fin: under the tail, behind the vent.
    let anal_front = body.z_at(0.6);
    if g.anal > ANAL_FROM {
        let z1 = body.z_at(0.7 + 0.14 * g.anal_size);
        let h = (0.06 + 0.07 * g.anal_size) * l;
        if let Some(m) = median_fin(
            body,
            anal_front,
            z1,
            false,
            |s| h * (0.2 + 0.8 * bump(0.25 + 0.75 * s)),
            0.6,
            0.012 * l,
            skin_at,
        ) {
            out.push(("fin_anal".to_owned(), m));
        }
    }
    // Pelvic fins: a pair under the belly, behind the pectorals, ahead of the anal fin.
    if g.pelvic > PELVIC_FROM {
        let z = body.pectoral_end.map_or(body.z_at(0.4), |e| e - 0.02 * l).min(body.z_at(0.3));
        let span = (0.07 + 0.07 * g.pelvic_size) * l;
        let chord = 0.55 * span;
        if z - 0.6 * chord > anal_front + 0.04 * l
            && let Some(bottom) = body.surface_y(z, false)
        {
            for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
                let root = Vec3::new(sx * 0.015 * l, bottom + 0.012 * l, z);
                let dir = Vec3::new(sx * 0.45, -1.0, -0.55).normalize();
                let mut m = PartMesh::default();
                let skin = skin_at(Vec3::new(0.0, body.spine_y(z), z));
                m.slab(root, dir * span, Vec3::NEG_Z * chord, &pelvic_outline(), 0.01 * l, |_| skin);
                out.push((format!("fin_pelvic_{side}"), m));
            }
        }
    }
    out
}

/// The longest stretch of `front..back` (`front > back`) clear of every `(back, front)` range
/// in `taken` by `gap`, as `(front, back)`.
fn longest_gap(front: f32, back: f32, taken: &[(f32, f32)], gap: f32) -> (f32, f32) {
    let mut taken: Vec<(f32, f32)> = taken.iter().map(|&(b, f)| (b - gap, f + gap)).collect();
    taken.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut best = (front, front);
    let mut at = front;
    for (b, f) in taken.into_iter().chain(std::iter::once((f32::MIN, back))) {
        let end = f.max(back);
        if at - end > best.0 - best.1 {
            best = (at, end);
        }
        at = at.min(b);
        if at <= back {
            break;
        }
    }
    best
}

fn pelvic_outline() -> Outline {
    let p = Vec2::new;
    Outline {
        points: vec![p(-0.1, -0.3), p(0.5, -0.4), p(1.0, -0.1), p(0.9, 0.3), p(0.4, 0.5), p(-0.1, 0.35)],
        hub: p(0.35, 0.05),
    }
}

/// A billfish's sword: a flat spike from inside the head to ahead of the nose, rigid on
/// `joint`, in `colour`; `None` without the gene.
#[must_use]
pub fn sword(g: &FishGenes, body: &FishBody, joint: usize, colour: [f32; 3]) -> Option<PartMesh> {
    if g.sword <= SWORD_FROM {
        return None;
    }
    let l = body.length;
    let z_back = body.nose.z - 0.08 * l;
    let top = body.surface_y(z_back, true)?;
    let bottom = body.surface_y(z_back, false)?;
    let half_h = 0.5 * (top - bottom).max(1e-4);
    let y = body.nose.y + 0.25 * half_h;
    let reach = (0.15 + 0.25 * g.sword_length) * l;
    let (a0, b0) = (0.32 * half_h, 0.2 * half_h);
    const RING: usize = 8;
    let rings: Vec<Vec<Vec3>> = (0..5)
        .map(|i| {
            let t = i as f32 / 5.0;
            let z = z_back + (body.nose.z + reach - z_back) * t;
            let r = (1.0 - t).powf(0.8);
            (0..RING)
                .map(|k| {
                    let (s, c) = (std::f32::consts::TAU * k as f32 / RING as f32).sin_cos();
                    Vec3::new(a0 * r * c, y + b0 * r * s, z)
                })
                .collect()
        })
        .collect();
    let mut m = PartMesh::default();
    m.loft(Vec3::new(0.0, y, z_back - 0.01 * l), &rings, Vec3::new(0.0, y, body.nose.z + reach), rigid(joint));
    m.paint_from(0, colour, colour);
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Genome, Limbs};

    /// A swimmer with every extra fin and the sword, and no dorsal or pectoral fins to take their room.
    fn dressed(seed: u64) -> Genome {
        let mut g = Genome::sample(Kind::Swimming, seed);
        g.fish = FishGenes { ridge: 1.0, anal: 1.0, pelvic: 1.0, sword: 1.0, ..g.fish };
        if let Limbs::Swimming(s) = &mut g.limbs {
            s.dorsal.clear();
            s.pectoral.clear();
        }
        g
    }

    #[test]
    fn fish_genes_default_for_older_files_and_vary_over_seeds() {
        let g = Genome::sample(Kind::Swimming, 21);
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        v.as_object_mut().unwrap().remove("fish");
        let old = Genome::from_json(&v.to_string()).unwrap();
        assert_eq!(old.fish, FishGenes::default());
        assert_eq!(Genome { fish: g.fish, ..old }, g, "nothing else differs");
        let mut bad = g.clone();
        bad.fish.sword = 1.5;
        assert!(bad.validate().unwrap_err().to_string().contains("`fish.sword`"));
        // Every profile and every tail shape turns up; other kinds keep the default.
        let (mut profiles, mut tails) = (Vec::new(), Vec::new());
        for seed in 0..200 {
            let g = Genome::sample(Kind::Swimming, seed);
            profiles.push(g.fish.profile);
            if let Limbs::Swimming(s) = &g.limbs {
                tails.push(s.tail.style);
            }
            assert_eq!(Genome::sample(Kind::Walking, seed).fish, FishGenes::default());
        }
        for p in [Profile::Fusiform, Profile::Deep, Profile::Slender] {
            assert!(profiles.contains(&p), "{p:?}");
        }
        use TailStyle::*;
        for t in [Forked, Fan, Lunate, Truncate, Pointed] {
            assert!(tails.contains(&t), "{t:?}");
        }
    }

    #[test]
    fn extra_fins_ride_with_the_body_and_the_sword_with_the_head() {
        for seed in 0..6 {
            let c = crate::build(&dressed(seed));
            let nose = c.mesh.positions[c.head_vertex];
            for name in PART_NAMES {
                let part = c.part(name).unwrap_or_else(|| panic!("seed {seed}: no {name}"));
                for v in part.vertices.clone() {
                    let (j, w) = (c.mesh.joints[v], c.mesh.weights[v]);
                    assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-4, "seed {seed} {name}: weights {w:?}");
                    for (k, &x) in w.iter().enumerate() {
                        if x > 0.0 {
                            let joint = usize::from(j[k]);
                            assert!(c.spine.contains(&joint), "seed {seed} {name}: on joint {joint}, not the spine");
                            if name == "sword" {
                                assert_eq!(joint, c.spine[0], "the sword is rigid on the head");
                            }
                        }
                    }
                }
            }
            let sword = c.part("sword").unwrap();
            let tip = c.mesh.positions[sword.vertices.clone()].iter().map(|p| p.z).fold(f32::MIN, f32::max);
            assert!(tip - nose.z > 0.1 * c.body_length, "seed {seed}: the sword reaches {}", tip - nose.z);
            let anal = c.part("fin_anal").unwrap();
            let low = c.mesh.positions[anal.vertices.clone()].iter().map(|p| p.y).fold(f32::MAX, f32::min);
            assert!(low < nose.y, "seed {seed}: the anal fin hangs below the spine");
            for check in crate::quality::audit(&c) {
                assert!(check.passed(), "seed {seed}: {check:?}");
            }
        }
    }

    #[test]
    fn deep_bodies_are_deeper_for_their_length_than_slender_ones() {
        let fineness = |profile| {
            let mut g = Genome::sample(Kind::Swimming, 3);
            g.fish = FishGenes { profile, profile_amount: 1.0, ..FishGenes::default() };
            let c = crate::build(&g);
            let body = c.part("body").unwrap();
            let v = &c.mesh.positions[body.vertices.clone()];
            let (lo, hi) = v.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.y), h.max(p.y)));
            c.body_length / (hi - lo)
        };
        let (deep, plain, slender) = (fineness(Profile::Deep), fineness(Profile::Fusiform), fineness(Profile::Slender));
        assert!(deep < plain && plain < slender, "length over depth: deep {deep}, fusiform {plain}, slender {slender}");
    }

    #[test]
    fn the_ridge_takes_the_longest_stretch_clear_of_dorsal_fins() {
        assert_eq!(longest_gap(1.0, 0.0, &[], 0.0), (1.0, 0.0));
        // A fin over 0.6..0.8: the stretch behind it is longer than the one ahead.
        assert_eq!(longest_gap(1.0, 0.0, &[(0.6, 0.8)], 0.0), (0.6, 0.0));
        // Fins over 0.1..0.3 and 0.5..0.9: the gap between them.
        assert_eq!(longest_gap(1.0, 0.0, &[(0.5, 0.9), (0.1, 0.3)], 0.0), (0.5, 0.3));
        // A fin past the front end leaves the stretch behind it.
        assert_eq!(longest_gap(1.0, 0.0, &[(0.7, 1.2)], 0.0), (0.7, 0.0));
    }

    #[test]
    fn the_default_leaves_the_body_as_it_was_and_profiles_stay_in_range() {
        let sx = [0.6; FFD_SLICES];
        let sy = [1.7; FFD_SLICES];
        let dz = [1.1; FFD_SLICES - 1];
        assert_eq!(FishGenes::default().profile_slices(&sx, &sy, &dz), (sx, sy, dz));
        for profile in [Profile::Fusiform, Profile::Deep, Profile::Slender] {
            let g = FishGenes { profile, profile_amount: 1.0, ..FishGenes::default() };
            let (x, y, z) = g.profile_slices(&sx, &sy, &dz);
            for v in x.iter().chain(&y).chain(&z) {
                assert!((FFD_RANGE.0..=FFD_RANGE.1).contains(v), "{profile:?}: {v}");
            }
            // Deep bodies are taller in the middle and shorter; slender ones lower and longer.
            match profile {
                Profile::Deep => assert!(y[5] > sy[5] - 1e-6 && z[0] < dz[0]),
                Profile::Slender => assert!(y[5] < sy[5] && z[0] > dz[0]),
                Profile::Fusiform => assert!(y[0] < sy[0] && (y[5] - sy[5]).abs() < 1e-6),
            }
            // The head's slices keep their width and height.
            assert!(x[FFD_SLICES - 1] == sx[FFD_SLICES - 1] && y[FFD_SLICES - 1] >= sy[FFD_SLICES - 1], "{profile:?}");
        }
    }
}
