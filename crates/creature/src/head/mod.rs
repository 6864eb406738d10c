//! Procedural heads: a cranium and a muzzle, snout or beak of gene-chosen length and taper, a
//! lower jaw on its own joint (`jaw`), eyes (eyeball and pupil, to the side for prey-like heads,
//! to the front for predator-like ones), and optional ears, horns, antennae and crests. Fish
//! get fish heads: lateral eyes, a terminal mouth on a `jaw` joint and a gill line on each side,
//! all on the body's front.
//!
//! Everything is built in the head's own frame ([`HeadFrame`]) from lofted rings, prisms and
//! slabs, rigid on the `head`, `jaw` and `eye_L`/`eye_R` joints.

use glam::{Affine3A, Vec2, Vec3};
use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::creature::{Eye, PartKind};
use crate::kind::Kind;
use crate::parts::{Outline, PartMesh, rigid};
use crate::rig::Skeleton;
use crate::rig::skin::INFLUENCES;

/// Head length (back of the cranium to the tip of the snout or beak) at the smallest and the
/// largest `head_size`, in body lengths: the allometric bounds the audit checks.
pub const LENGTH_RANGE: (f32, f32) = (0.12, 0.35);

/// A head is never wider than the neck's base by more than this factor.
pub const WIDTH_FACTOR: f32 = 1.3;

/// A head is never wider than this fraction of the body's widest point.
pub const BODY_WIDTH_SHARE: f32 = 0.85;

/// Genes of the head, each in `[0, 1]` unless said otherwise. Genomes written before heads had
/// genes read as [`HeadGenes::default`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadGenes {
    /// Snout (or beak) length relative to the cranium: 0 a flat face, 1 a long muzzle.
    pub snout: f32,
    /// How much the snout narrows towards its tip (and how much a beak hooks).
    pub taper: f32,
    /// Depth of the lower jaw.
    pub jaw: f32,
    /// Cranium height relative to its width.
    pub dome: f32,
    /// Eye size.
    pub eye_size: f32,
    /// Where the eyes look: 0 to the sides (prey), 1 to the front (predator).
    pub eye_front: f32,
    /// Ears (walkers): none below 0.4, pointed up to 0.75, round above.
    pub ears: f32,
    /// Ear size.
    pub ear_size: f32,
    /// Horns (walkers): a pair above 0.6.
    pub horns: f32,
    /// Horn length.
    pub horn_length: f32,
    /// How far horns curve back.
    pub horn_curve: f32,
    /// How much horns twist about their own axis.
    pub horn_twist: f32,
    /// Antennae (buzzing flyers): a pair above 0.25.
    pub antennae: f32,
    /// A crest along the top of the head above 0.7.
    pub crest: f32,
    /// Eyeball colour, linear RGB.
    pub eye: [f32; 3],
    /// Pupil colour, linear RGB.
    pub pupil: [f32; 3],
    /// Colour of beaks, horns, claws and hooves, linear RGB.
    pub keratin: [f32; 3],
}

impl Default for HeadGenes {
    fn default() -> Self {
        HeadGenes {
            snout: 0.4,
            taper: 0.4,
            jaw: 0.5,
            dome: 0.5,
            eye_size: 0.5,
            eye_front: 0.3,
            ears: 0.0,
            ear_size: 0.5,
            horns: 0.0,
            horn_length: 0.5,
            horn_curve: 0.5,
            horn_twist: 0.5,
            antennae: 0.0,
            crest: 0.0,
            eye: [0.8, 0.7, 0.35],
            pupil: [0.02, 0.02, 0.02],
            keratin: [0.55, 0.45, 0.3],
        }
    }
}

impl HeadGenes {
    /// Draws head genes for `kind` from `rng`.
    pub fn sample(kind: Kind, rng: &mut impl Rng) -> HeadGenes {
        use crate::gene_spec as spec;
        // Every kind draws every gene, in this order; a kind that has no ears or horns sets
        // its draw aside ([`spec::GeneSpec::pick`]).
        let mut u = || rng.random::<f32>();
        let snout = spec::HEAD_SNOUT.pick(kind, u());
        let taper = spec::HEAD_TAPER.pick(kind, u());
        let jaw = spec::HEAD_JAW.pick(kind, u());
        let dome = spec::HEAD_DOME.pick(kind, u());
        let eye_size = spec::HEAD_EYE_SIZE.pick(kind, u());
        let eye_front = spec::HEAD_EYE_FRONT.pick(kind, u());
        let (ears, ear_size) = (spec::HEAD_EARS.pick(kind, u()), spec::HEAD_EAR_SIZE.pick(kind, u()));
        let (horns, horn_length, horn_curve, horn_twist) = (
            spec::HEAD_HORNS.pick(kind, u()),
            spec::HEAD_HORN_LENGTH.pick(kind, u()),
            spec::HEAD_HORN_CURVE.pick(kind, u()),
            spec::HEAD_HORN_TWIST.pick(kind, u()),
        );
        let antennae = spec::HEAD_ANTENNAE.pick(kind, u());
        let crest = spec::HEAD_CREST.pick(kind, u());
        let eye_hue = u();
        let eye =
            spec::EYE_COLOURS[((eye_hue * spec::EYE_COLOURS.len() as f32) as usize).min(spec::EYE_COLOURS.len() - 1)];
        let (lo, hi) = spec::PUPIL_DARK;
        let pupil_dark = lo + (hi - lo) * u();
        let keratin_pick = u();
        let keratin = spec::KERATIN_COLOURS
            [((keratin_pick * spec::KERATIN_COLOURS.len() as f32) as usize).min(spec::KERATIN_COLOURS.len() - 1)];
        HeadGenes {
            snout,
            taper,
            jaw,
            dome,
            eye_size,
            eye_front,
            ears,
            ear_size,
            horns,
            horn_length,
            horn_curve,
            horn_twist,
            antennae,
            crest,
            eye,
            pupil: [pupil_dark; 3],
            keratin,
        }
    }
}

/// What a head is built around: its origin (the neck tip) and axes, in body space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadFrame {
    /// The neck tip, where the head joint sits.
    pub origin: Vec3,
    /// Unit vector the head faces.
    pub forward: Vec3,
    /// Unit vector up, square to `forward`.
    pub up: Vec3,
    /// Unit vector to the creature's left, `up × forward`.
    pub left: Vec3,
}

impl HeadFrame {
    /// A frame at `origin` facing the way the body does (`+z`), pitched as `dir` is but no
    /// more than 30° down or 25° up (a neck curled past the vertical still faces forward).
    #[must_use]
    pub fn facing(origin: Vec3, dir: Vec3) -> HeadFrame {
        let flat = Vec3::Z;
        let pitch = dir.normalize_or(Vec3::Z).y.clamp(-1.0, 1.0).asin().clamp(-30f32.to_radians(), 25f32.to_radians());
        let forward = (flat * pitch.cos() + Vec3::Y * pitch.sin()).normalize();
        let left = Vec3::Y.cross(forward).normalize_or(Vec3::X);
        let up = forward.cross(left).normalize();
        HeadFrame { origin, forward, up, left }
    }

    /// A point given in head coordinates (`x` left, `y` up, `z` forward).
    #[must_use]
    pub fn at(&self, p: Vec3) -> Vec3 {
        self.origin + self.left * p.x + self.up * p.y + self.forward * p.z
    }

    /// A direction given in head coordinates.
    #[must_use]
    pub fn dir(&self, d: Vec3) -> Vec3 {
        self.left * d.x + self.up * d.y + self.forward * d.z
    }
}

/// Size of a head, in body space (before the creature's scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadSize {
    /// Back of the cranium to the tip of the snout or beak.
    pub length: f32,
    /// Cranium width.
    pub width: f32,
    /// Cranium height.
    pub height: f32,
    /// Cranium length.
    pub cranium: f32,
}

impl HeadSize {
    /// The size of a head for a body `body_length` long whose neck base is `neck_width` wide
    /// and widest point `body_width` wide: length from `head_size` (in `[0.6, 1.6]`) within
    /// [`LENGTH_RANGE`], split between cranium and snout by the snout gene; width bounded by
    /// the neck's base ([`WIDTH_FACTOR`]) and the body ([`BODY_WIDTH_SHARE`]).
    #[must_use]
    pub fn new(
        g: &HeadGenes,
        head_size: f32,
        beak: bool,
        insect: bool,
        body_length: f32,
        neck_width: f32,
        body_width: f32,
    ) -> HeadSize {
        let (lo, hi) = LENGTH_RANGE;
        let hs = ((head_size - 0.6) / 1.0).clamp(0.0, 1.0).powf(0.7);
        // A little inside the bounds, so rounding never puts a head on them.
        let length = body_length * (lo + 0.01 + (hi - lo - 0.02) * hs);
        let snout = match (beak, insect) {
            (true, _) => 0.35 + 0.9 * g.snout,
            (false, true) => 0.1 + 0.35 * g.snout,
            (false, false) => 0.15 + 1.05 * g.snout,
        };
        let cranium = length / (1.0 + snout);
        let width = (cranium * (0.72 + 0.3 * g.dome))
            .min(WIDTH_FACTOR * 0.98 * neck_width)
            .min(BODY_WIDTH_SHARE * 0.98 * body_width)
            .max(1e-4);
        let height = width * (0.78 + 0.35 * g.dome);
        HeadSize { length, width, height, cranium }
    }

    /// Cranium centre in head coordinates: ahead of the neck tip and a little above it (the
    /// neck meets the skull at its back and underside).
    #[must_use]
    pub fn cranium_centre(&self) -> Vec3 {
        Vec3::new(0.0, 0.22 * self.height, 0.3 * self.cranium)
    }
}

/// What was built of a head, in body space.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadParts {
    /// The `head` joint (walkers and flyers).
    pub head: Option<usize>,
    /// The `jaw` joint.
    pub jaw: usize,
    /// The eyes (left first), in body space, each with its joint.
    pub eyes: Vec<Eye>,
}

/// Each eye's centre, radius and outward direction (left, then right), in body space.
#[must_use]
pub fn eye_places(g: &HeadGenes, kind: Kind, beak: bool, size: &HeadSize, frame: &HeadFrame) -> [(Vec3, f32, Vec3); 2] {
    let (w, h, lc) = (size.width, size.height, size.cranium);
    let cc = size.cranium_centre();
    let cr = Vec3::new(0.5 * w, 0.5 * h, 0.5 * lc);
    let r_eye = (0.11 + 0.08 * g.eye_size) * w.min(h) * if kind == Kind::Flying && !beak { 1.4 } else { 1.0 };
    [1.0f32, -1.0].map(|sx| {
        let f = g.eye_front;
        let d = Vec3::new(sx * (1.0 - 0.55 * f), 0.45, 0.25 + 0.75 * f).normalize();
        // The point of the cranium's surface in direction `d` from its centre.
        let centre = cc + Vec3::new(0.0, 0.0, 0.1 * cr.z);
        let k = 1.0 / ((d.x / cr.x).powi(2) + (d.y / cr.y).powi(2) + (d.z / cr.z).powi(2)).sqrt();
        let eye_c = centre + d * (k - 0.45 * r_eye);
        (frame.at(eye_c), r_eye, frame.dir(d).normalize())
    })
}

/// Whether a camera at the side `sx` (`+1` left, `-1` right) or in front sees the point `q`
/// past the mesh `(positions, triangles)`; `far` is the cameras' distance.
#[must_use]
pub fn seen(q: Vec3, sx: f32, positions: &[Vec3], triangles: &[[u32; 3]], far: f32) -> bool {
    seen_by(q, sx, &crate::geometry::RayMesh::new(positions, triangles), far)
}

/// [`seen`] against a mesh made ready for many rays.
pub(crate) fn seen_by(q: Vec3, sx: f32, mesh: &crate::geometry::RayMesh, far: f32) -> bool {
    [Vec3::X * sx, Vec3::Z]
        .iter()
        .any(|&cam| mesh.cast(q + cam * far, -cam).is_none_or(|(t, _)| t >= far * (1.0 - 1e-6)))
}

/// Vertices around a lofted ring.
const RING: usize = 10;

fn ring(frame: &HeadFrame, z: f32, y: f32, a: f32, b: f32) -> Vec<Vec3> {
    (0..RING)
        .map(|i| {
            let (s, c) = (std::f32::consts::TAU * i as f32 / RING as f32).sin_cos();
            frame.at(Vec3::new(a.max(1e-5) * c, y + b.max(1e-5) * s, z))
        })
        .collect()
}

/// A section of the head at one station along it: centre height, half-width, half-height.
#[derive(Clone, Copy)]
struct Section {
    y: f32,
    a: f32,
    b: f32,
}

/// Stations `0..=n` from `z0` to `z1`, denser near both ends.
fn stations(z0: f32, z1: f32, n: usize) -> impl Iterator<Item = f32> {
    (1..n).map(move |i| {
        let t = i as f32 / n as f32;
        let t = 0.5 - 0.5 * (std::f32::consts::PI * t).cos();
        z0 + (z1 - z0) * t
    })
}

fn ellipsoid(z: f32, c: Vec3, r: Vec3) -> Option<(f32, f32, f32)> {
    let t = (z - c.z) / r.z;
    (t.abs() < 1.0).then(|| {
        let e = (1.0 - t * t).sqrt();
        (r.x * e, c.y + r.y * e, c.y - r.y * e)
    })
}

/// The colours a head is painted with.
#[derive(Clone, Copy, Debug)]
pub struct HeadColours {
    /// Cranium and snout.
    pub skin: [f32; 3],
    /// Lower jaw, chin and throat.
    pub jaw: [f32; 3],
    /// Nose, lips and mouth.
    pub dark: [f32; 3],
    /// Ears, crests and frills.
    pub accent: [f32; 3],
}

/// Adds a walker's or flyer's head at `frame` under the neck tip joint `parent`: the `head`,
/// `jaw` and eye joints to the skeleton, the parts to `out` as `(name, mesh)`.
#[allow(clippy::too_many_arguments)]
pub fn grow(
    g: &HeadGenes,
    kind: Kind,
    beak: bool,
    size: &HeadSize,
    frame: &HeadFrame,
    parent: usize,
    skeleton: &mut Skeleton,
    model: &mut Vec<Affine3A>,
    colours: &HeadColours,
    out: &mut Vec<(String, PartKind, PartMesh)>,
) -> HeadParts {
    let (w, h, lc) = (size.width, size.height, size.cranium);
    let cc = size.cranium_centre();
    let cr = Vec3::new(0.5 * w, 0.5 * h, 0.5 * lc);
    let head = skeleton.push_at(model, "head", parent, frame.at(cc));
    let tip_z = cc.z - cr.z + size.length;
    let snout_len = tip_z - (cc.z + 0.5 * cr.z);
    let snout_z0 = cc.z + 0.1 * cr.z;
    // The snout (or beak) section at `z`, where there is one.
    let snout_at = |z: f32| -> Option<Section> {
        let s = (z - snout_z0) / (tip_z - snout_z0);
        if !(0.0..=1.0).contains(&s) {
            return None;
        }
        let round = if s > 0.8 { (1.0 - ((s - 0.8) / 0.2).powi(2)).max(0.0).sqrt() } else { 1.0 };
        Some(if beak {
            let sharp = 1.0 - s;
            Section {
                y: cc.y - 0.05 * h - 0.25 * h * g.taper * s * s,
                a: 0.28 * w * sharp.powf(0.8) * round.max(0.3),
                b: 0.2 * h * sharp.powf(0.7) * round.max(0.3),
            }
        } else {
            Section {
                y: cc.y - 0.12 * h - 0.06 * h * s,
                a: 0.36 * w * (1.0 - 0.6 * g.taper * s) * round,
                b: 0.3 * h * (1.0 - 0.45 * g.taper * s) * round,
            }
        })
    };

    // Cranium and snout as one loft (mammals, reptiles, insects); a beak is its own part.
    let mut m = PartMesh::default();
    let skin = rigid(head);
    let z_back = cc.z - cr.z;
    let z_end = if beak { cc.z + cr.z } else { tip_z };
    let n = if beak { 7 } else { 10 };
    let rings: Vec<Vec<Vec3>> = stations(z_back, z_end, n)
        .map(|z| {
            let e = ellipsoid(z, cc, cr);
            let sn = if beak { None } else { snout_at(z) };
            let (a, top, bot) = match (e, sn) {
                (Some((a, t, b)), Some(s)) => (a.max(s.a), t.max(s.y + s.b), b.min(s.y - s.b)),
                (Some(e), None) => e,
                (None, Some(s)) => (s.a, s.y + s.b, s.y - s.b),
                (None, None) => (1e-4, cc.y, cc.y),
            };
            ring(frame, z, 0.5 * (top + bot), a, 0.5 * (top - bot))
        })
        .collect();
    let end_y = if beak { cc.y } else { snout_at(tip_z).map_or(cc.y, |s| s.y) };
    m.loft(frame.at(Vec3::new(0.0, cc.y, z_back)), &rings, frame.at(Vec3::new(0.0, end_y, z_end)), skin);
    // Countershaded skin, a dark nose at the snout's tip.
    let nose_from = tip_z - 0.05 * size.length;
    m.colours = m
        .triangles
        .iter()
        .map(|t| {
            let c = t.iter().map(|&i| m.positions[i as usize]).sum::<Vec3>() / 3.0 - frame.origin;
            let (y, z) = (c.dot(frame.up), c.dot(frame.forward));
            if !beak && kind != Kind::Flying && z > nose_from {
                colours.dark
            } else {
                lerp3(colours.jaw, colours.skin, smoothstep(-0.3 * h, 0.25 * h, y - cc.y))
            }
        })
        .collect();
    // The crest along the top.
    if g.crest > 0.7 {
        let ht = (0.3 + 0.6 * (g.crest - 0.7) / 0.3) * h;
        let pts = vec![
            Vec2::new(-0.55 * lc, 0.0),
            Vec2::new(-0.45 * lc, 0.8 * ht),
            Vec2::new(-0.1 * lc, ht),
            Vec2::new(0.25 * lc, 0.55 * ht),
            Vec2::new(0.45 * lc, 0.0),
        ];
        let t0 = m.triangles.len();
        let origin = frame.at(cc + Vec3::new(0.0, 0.42 * h, 0.0));
        m.slab(
            origin,
            frame.forward,
            frame.up,
            &Outline { points: pts, hub: Vec2::new(-0.05 * lc, 0.3 * ht) },
            0.06 * w,
            |_| skin,
        );
        m.paint_from(t0, colours.accent, colours.skin);
    }
    out.push(("head".into(), PartKind::Head, m));

    if beak {
        let mut b = PartMesh::default();
        let z0 = cc.z + 0.2 * cr.z;
        let rings: Vec<Vec<Vec3>> = stations(z0, tip_z, 6)
            .map(|z| {
                let s = snout_at(z).unwrap_or(Section { y: cc.y, a: 1e-4, b: 1e-4 });
                ring(frame, z, s.y, s.a, s.b)
            })
            .collect();
        let tip = snout_at(tip_z).map_or(cc.y, |s| s.y);
        b.loft(frame.at(Vec3::new(0.0, cc.y - 0.05 * h, z0)), &rings, frame.at(Vec3::new(0.0, tip, tip_z)), skin);
        b.paint_from(0, g.keratin, g.keratin);
        out.push(("beak".into(), PartKind::Beak, b));
    }

    // The lower jaw, hinged under the back of the cranium.
    let hinge = Vec3::new(0.0, cc.y - 0.25 * h, cc.z - if beak { -0.25 } else { 0.15 } * cr.z);
    let jaw = skeleton.push_at(model, "jaw", head, frame.at(hinge));
    let depth = (0.12 + 0.2 * g.jaw) * h;
    let jaw_end = tip_z - if beak { 0.08 } else { 0.06 } * snout_len.max(0.2 * lc);
    let mut jm = PartMesh::default();
    let rings: Vec<Vec<Vec3>> = stations(hinge.z, jaw_end, 7)
        .map(|z| {
            let s = snout_at(z).unwrap_or(Section { y: cc.y - 0.2 * h, a: 0.36 * w, b: 0.25 * h });
            let t = ((z - hinge.z) / (jaw_end - hinge.z)).clamp(0.0, 1.0);
            let bottom_of_upper = s.y - s.b;
            let top = bottom_of_upper + 0.35 * s.b.min(0.25 * h);
            let thin = if beak { 1.0 - t } else { 1.0 - 0.5 * t };
            let bot = bottom_of_upper - depth * thin * (1.0 - 0.3 * t);
            let a = (0.88 * s.a).min(0.4 * w) * if beak { (1.0 - 0.8 * t).max(0.1) } else { 1.0 };
            ring(frame, z, 0.5 * (top + bot), a, 0.5 * (top - bot))
        })
        .collect();
    let jaw_tip_y = snout_at(jaw_end).map_or(hinge.y, |s| s.y - s.b);
    jm.loft(frame.at(hinge), &rings, frame.at(Vec3::new(0.0, jaw_tip_y - 0.3 * depth, jaw_end)), rigid(jaw));
    jm.paint_from(0, if beak { g.keratin } else { colours.jaw }, colours.jaw);
    out.push(("jaw".into(), PartKind::Jaw, jm));

    // Eyes on the cranium, to the side or to the front.
    let mut eyes = Vec::new();
    for ((c_body, r_eye, d_body), side) in eye_places(g, kind, beak, size, frame).into_iter().zip(["L", "R"]) {
        let joint = skeleton.push_at(model, format!("eye_{side}"), head, c_body);
        out.push((format!("eye_{side}"), PartKind::Eye(eyes.len()), eye_mesh(c_body, d_body, r_eye, joint, g)));
        eyes.push(Eye { centre: c_body, radius: r_eye, direction: d_body, joint });
    }

    // Ears: slabs on the top of the cranium, leaning out.
    if g.ears > 0.4 && kind == Kind::Walking {
        let round = g.ears > 0.75;
        let len = (0.35 + 0.55 * g.ear_size) * h * if g.horns > 0.6 { 0.7 } else { 1.0 };
        // Beside horns, ears are smaller, sit lower on the side and stand out sideways and
        // back, under the horns' sweep (as a cow's do), so that the horns do not pass through
        // them.
        let horned = g.horns > 0.6;
        for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
            let (at, lean) = if horned {
                (Vec3::new(sx * 0.85, 0.35, -0.35), Vec3::new(sx * 0.95, 0.2, -0.2))
            } else {
                (Vec3::new(sx * 0.55, 0.8, -0.25), Vec3::new(sx * 0.45, 0.9, -0.15))
            };
            let d = at.normalize();
            let k = 1.0 / ((d.x / cr.x).powi(2) + (d.y / cr.y).powi(2) + (d.z / cr.z).powi(2)).sqrt();
            let root = frame.at(cc + d * (0.85 * k));
            let out_dir = frame.dir(lean).normalize();
            let across = frame.forward;
            let pts: Vec<Vec2> = if round {
                let mut v: Vec<Vec2> = (0..9)
                    .map(|i| {
                        let a = std::f32::consts::PI * i as f32 / 8.0;
                        Vec2::new(0.4 * a.cos(), 0.1 + 0.8 * a.sin())
                    })
                    .collect();
                v.push(Vec2::new(0.0, -0.05));
                v
            } else {
                vec![Vec2::new(0.35, 0.0), Vec2::new(0.0, 1.0), Vec2::new(-0.3, 0.0), Vec2::new(0.0, -0.1)]
            };
            let mut e = PartMesh::default();
            e.slab(
                root,
                across * len,
                out_dir * len,
                &Outline { points: pts, hub: Vec2::new(0.0, 0.25) },
                0.08 * len,
                |_| skin,
            );
            e.paint_from(0, colours.accent, colours.accent);
            out.push((format!("ear_{side}"), PartKind::Ear, e));
        }
    }

    // Horns: tapered, curving back and out, twisting.
    if g.horns > 0.6 && kind == Kind::Walking {
        let len = (0.5 + 1.1 * g.horn_length) * h;
        let r0 = 0.13 * w;
        for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
            let d = Vec3::new(sx * 0.5, 0.85, 0.15).normalize();
            let k = 1.0 / ((d.x / cr.x).powi(2) + (d.y / cr.y).powi(2) + (d.z / cr.z).powi(2)).sqrt();
            let base = cc + d * (0.8 * k);
            let mut hm = PartMesh::default();
            let segs = 6;
            let mut pts = Vec::new();
            let mut p = base;
            let mut dir = Vec3::new(sx * 0.55, 0.8, 0.1).normalize();
            let bend = (0.2 + 1.2 * g.horn_curve) / segs as f32;
            for _ in 0..=segs {
                pts.push(p);
                p += dir * (len / segs as f32);
                // Curve back (towards -z) and a little out.
                dir = (dir + Vec3::new(sx * 0.15, -0.25, -1.0) * bend).normalize();
            }
            let sides = 4;
            let rings: Vec<Vec<Vec3>> = pts[..segs]
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let t = i as f32 / segs as f32;
                    let axis = (pts[i + 1] - pts[i]).normalize();
                    let x = axis.cross(Vec3::Z).try_normalize().unwrap_or(Vec3::X);
                    let y = axis.cross(x);
                    let r = r0 * (1.0 - 0.85 * t);
                    let twist = g.horn_twist * std::f32::consts::PI * t;
                    (0..sides)
                        .map(|j| {
                            let (s, co) = (std::f32::consts::TAU * j as f32 / sides as f32 + twist).sin_cos();
                            // A flattened section shows the twist.
                            frame.at(*c + x * (r * co) + y * (0.6 * r * s))
                        })
                        .collect()
                })
                .collect();
            hm.loft(frame.at(base - d * (0.3 * r0)), &rings, frame.at(pts[segs]), skin);
            hm.paint_from(0, g.keratin, g.keratin);
            out.push((format!("horn0_{side}"), PartKind::Horn, hm));
        }
    }

    // Antennae: thin curving feelers with a knob.
    if g.antennae > 0.25 && kind == Kind::Flying && !beak {
        let len = (0.6 + 1.2 * (g.antennae - 0.25) / 0.75) * size.length;
        let r = 0.035 * w;
        for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
            let base = cc + Vec3::new(sx * 0.25 * w, 0.4 * h, 0.35 * cr.z);
            let mut am = PartMesh::default();
            let mut p = base;
            let mut dir = Vec3::new(sx * 0.35, 0.75, 0.55).normalize();
            for _ in 0..4 {
                let q = p + dir * (len / 4.0);
                am.prism(frame.at(p), frame.at(q), r, 0.85 * r, 3, head);
                p = q;
                dir = (dir + Vec3::new(0.0, -0.25, 0.25)).normalize();
            }
            am.prism(frame.at(p), frame.at(p + dir * (3.0 * r)), 1.8 * r, 1.2 * r, 4, head);
            am.paint_from(0, colours.dark, colours.dark);
            out.push((format!("antenna0_{side}"), PartKind::Antenna, am));
        }
    }
    HeadParts { head: Some(head), jaw, eyes }
}

fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// An eyeball with its pupil: two spheres, the pupil standing a little out of the eyeball
/// along `dir`, rigid on `joint`.
fn eye_mesh(centre: Vec3, dir: Vec3, radius: f32, joint: usize, g: &HeadGenes) -> PartMesh {
    let mut m = PartMesh::default();
    sphere_into(&mut m, centre, dir, radius, rigid(joint));
    m.paint_from(0, g.eye, g.eye);
    let t = m.triangles.len();
    sphere_into(&mut m, centre + dir * (0.62 * radius), dir, 0.5 * radius, rigid(joint));
    m.paint_from(t, g.pupil, g.eye);
    m
}

/// A low-poly UV sphere appended to `m`.
pub fn sphere_into(
    m: &mut PartMesh,
    centre: Vec3,
    axis: Vec3,
    radius: f32,
    skin: ([u16; INFLUENCES], [f32; INFLUENCES]),
) {
    let (p, t) = crate::body::head::sphere(centre, axis, radius);
    let v0 = m.positions.len() as u32;
    for v in p {
        m.positions.push(v);
        m.joints.push(skin.0);
        m.weights.push(skin.1);
    }
    m.triangles.extend(t.iter().map(|f| f.map(|i| i + v0)));
}

/// What a fish head is fitted to: the body mesh after bending, in body space.
pub struct FishBody<'a> {
    /// Body vertices.
    pub positions: &'a [Vec3],
    /// Body triangles.
    pub triangles: &'a [[u32; 3]],
    /// The head vertex (the body's front tip).
    pub nose: Vec3,
    /// Body length.
    pub length: f32,
    /// Everything that could hide an eye (the whole mesh so far: body and fins).
    pub occluders: (&'a [Vec3], &'a [[u32; 3]]),
}

/// Adds a fish head to the front of a swimmer's body: eyes on the sides, a terminal mouth on
/// a `jaw` joint under `parent` and a gill line each side. `skin_at` gives the body's
/// influences at a point, so that the gills follow the body as it bends.
#[allow(clippy::too_many_arguments)]
pub fn grow_fish(
    g: &HeadGenes,
    body: &FishBody,
    parent: usize,
    skeleton: &mut Skeleton,
    model: &mut Vec<Affine3A>,
    colours: &HeadColours,
    skin_at: &dyn Fn(Vec3) -> ([u16; INFLUENCES], [f32; INFLUENCES]),
    out: &mut Vec<(String, PartKind, PartMesh)>,
) -> HeadParts {
    let l = body.length;
    let nose = body.nose;
    // The body's height and width a little behind the nose, the eyes moved forward where a
    // fin would hide them from the side and the front.
    let (op, ot) = body.occluders;
    let occluders = crate::geometry::RayMesh::new(op, ot);
    let seen = |q: Vec3, sx: f32| seen_by(q, sx, &occluders, 4.0 * l);
    // Where a ray from outside towards `target` along `dir` first meets the body.
    let body_rays = crate::geometry::RayMesh::new(body.positions, body.triangles);
    let surface = |target: Vec3, dir: Vec3| {
        let from = target - dir * body.length;
        body_rays.cast(from, dir).map(|(t, _)| from + dir * t)
    };
    let mut z_eye = nose.z - (0.08 + 0.04 * g.snout) * l;
    let top = surface(Vec3::new(0.0, nose.y, z_eye), Vec3::NEG_Y).map_or(nose.y + 0.05 * l, |p| p.y);
    let bottom = surface(Vec3::new(0.0, nose.y, z_eye), Vec3::Y).map_or(nose.y - 0.05 * l, |p| p.y);
    let half_h = 0.5 * (top - bottom).max(1e-4);
    let mid = 0.5 * (top + bottom);
    let r_eye = (0.16 + 0.1 * g.eye_size) * half_h;
    // An eye at station `z`, `up` of the half-height `half_h` above the middle `mid`.
    let eye_at = |z: f32, up: f32, sx: f32, (mid, half_h): (f32, f32)| {
        let on = surface(Vec3::new(0.0, mid + up * half_h, z), Vec3::new(-sx, 0.0, 0.0))?;
        let d = Vec3::new(sx, 0.15 + 0.5 * (up - 0.3), 0.2).normalize();
        Some((on - d * (0.4 * r_eye), d))
    };
    // The first place, going forward and then up, where nothing hides the eye.
    let (mut eye_up, mut eye_section, mut found) = (0.3, (mid, half_h), false);
    'search: for up in [0.3, 0.45, 0.6, 0.75] {
        for k in 0..12 {
            let z = nose.z - (0.08 + 0.04 * g.snout) * l + 0.01 * l * k as f32;
            if let Some((c, d)) = eye_at(z, up, 1.0, eye_section)
                && seen(c + d * (1.1 * r_eye), 1.0)
            {
                (z_eye, eye_up, found) = (z, up, true);
                break 'search;
            }
        }
    }
    // Where a fin hides all of those (a fin root taller than a thin front), the first place
    // back from the nose over the front third, each station with its own height.
    if !found {
        'wide: for k in 1..=30 {
            let z = nose.z - 0.01 * l * k as f32;
            let (Some(t), Some(b)) =
                (surface(Vec3::new(0.0, nose.y, z), Vec3::NEG_Y), surface(Vec3::new(0.0, nose.y, z), Vec3::Y))
            else {
                continue;
            };
            let section = (0.5 * (t.y + b.y), 0.5 * (t.y - b.y).max(1e-4));
            for up in [0.3, 0.6, 0.9, 0.0, -0.3, -0.6] {
                if let Some((c, d)) = eye_at(z, up, 1.0, section)
                    && seen(c + d * (1.1 * r_eye), 1.0)
                {
                    (z_eye, eye_up, eye_section) = (z, up, section);
                    break 'wide;
                }
            }
        }
    }
    let mut eyes = Vec::new();
    for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
        let Some((c, d)) = eye_at(z_eye, eye_up, sx, eye_section) else {
            continue;
        };
        let joint = skeleton.push_at(model, format!("eye_{side}"), parent, c);
        out.push((format!("eye_{side}"), PartKind::Eye(eyes.len()), eye_mesh(c, d, r_eye, joint, g)));
        eyes.push(Eye { centre: c, radius: r_eye, direction: d, joint });
    }
    // A terminal mouth: a lower lip under the nose.
    let hinge = Vec3::new(0.0, nose.y - 0.25 * half_h, nose.z - 0.07 * l);
    let jaw = skeleton.push_at(model, "jaw", parent, hinge);
    let mut jm = PartMesh::default();
    let depth = (0.18 + 0.2 * g.jaw) * half_h;
    let frame = HeadFrame { origin: Vec3::ZERO, forward: Vec3::Z, up: Vec3::Y, left: Vec3::X };
    let rings: Vec<Vec<Vec3>> = stations(hinge.z, nose.z + 0.005 * l, 5)
        .map(|z| {
            let t = (z - hinge.z) / (nose.z - hinge.z);
            let w = surface(Vec3::new(0.0, nose.y - 0.1 * half_h, z), Vec3::NEG_X)
                .map_or(0.2 * half_h, |p| p.x.abs())
                .max(0.15 * half_h);
            let y = nose.y - 0.15 * half_h - 0.5 * depth;
            ring(&frame, z, y - 0.1 * t * depth, 0.9 * w * (1.0 - 0.4 * t), 0.5 * depth * (1.0 - 0.3 * t))
        })
        .collect();
    jm.loft(hinge, &rings, Vec3::new(0.0, nose.y - 0.2 * half_h - 0.5 * depth, nose.z + 0.015 * l), rigid(jaw));
    jm.paint_from(0, colours.dark, colours.dark);
    out.push(("jaw".into(), PartKind::Jaw, jm));
    // Gill lines: an arc of thin prisms on the body's surface each side.
    let z_gill = nose.z - (0.2 + 0.05 * g.snout) * l;
    for (side, sx) in [("L", 1.0f32), ("R", -1.0)] {
        let pts: Vec<Vec3> = (0..=6)
            .filter_map(|i| {
                let s = -0.7 + 1.4 * i as f32 / 6.0;
                let z = z_gill + 0.05 * l * (1.0 - s * s);
                surface(Vec3::new(0.0, mid + s * half_h, z), Vec3::new(-sx, 0.0, 0.0))
            })
            .collect();
        if pts.len() < 2 {
            continue;
        }
        let mut gm = PartMesh::default();
        let r = 0.012 * l;
        for w in pts.windows(2) {
            let t0 = gm.positions.len();
            gm.prism(w[0], w[1], r, r, 3, 0);
            let skin = skin_at(0.5 * (w[0] + w[1]));
            for k in t0..gm.positions.len() {
                gm.joints[k] = skin.0;
                gm.weights[k] = skin.1;
            }
        }
        gm.paint_from(0, colours.dark, colours.dark);
        out.push((format!("gill_{side}"), PartKind::Gill, gm));
    }
    HeadParts { head: None, jaw, eyes }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_pitch_is_limited() {
        for dir in [Vec3::Z, Vec3::new(0.0, 1.0, 0.1), Vec3::new(0.0, -1.0, 0.3), Vec3::new(0.0, -0.3, -1.0)] {
            let f = HeadFrame::facing(Vec3::ZERO, dir);
            assert!((f.forward.length() - 1.0).abs() < 1e-5 && (f.up.length() - 1.0).abs() < 1e-5);
            assert!(f.forward.dot(f.up).abs() < 1e-5 && f.forward.dot(f.left).abs() < 1e-5);
            assert!(f.forward.y <= 25f32.to_radians().sin() + 1e-5 && f.forward.y >= -30f32.to_radians().sin() - 1e-5);
            assert!(f.up.y > 0.0 && f.forward.z > 0.8, "{f:?}");
        }
    }

    #[test]
    fn head_size_keeps_the_allometric_bounds() {
        let g = HeadGenes::default();
        for hs in [0.6, 1.0, 1.6] {
            for beak in [false, true] {
                for (neck, body) in [(0.2, 0.4), (0.4, 0.3), (1.0, 1.0)] {
                    let s = HeadSize::new(&g, hs, beak, false, 1.0, neck, body);
                    assert!(s.length > LENGTH_RANGE.0 && s.length < LENGTH_RANGE.1, "{s:?}");
                    assert!(s.width <= WIDTH_FACTOR * neck, "{s:?}");
                    assert!(s.width <= BODY_WIDTH_SHARE * body, "{s:?}");
                }
            }
        }
    }
}
