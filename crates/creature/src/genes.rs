//! The genome's genes one by one: the range table ([`range_table`], [`Genome::ranges`]),
//! reading and writing a gene by its path ([`Genome::gene`], [`Genome::set_gene`]), and
//! breeding ([`Genome::cross`], [`Genome::mutate`]).
//!
//! One walk over the genome ([`walk`]) hands out every gene with its path and its spec
//! ([`crate::gene_spec`]: its accepted range, and the range each kind samples it in, which
//! [`Genome::sample`] draws from). [`Genome::validate`] checks the values it hands out, the
//! range table lists them with both ranges, and crossing and mutation change them, so the
//! table, the checks, the breeding and the sampling cannot disagree about a range. Three
//! rules are not per gene and are kept outside the walk, each from one constant: the blend
//! weights sum to 1, the three base bodies differ, and a swimmer has at most [`MAX_DORSAL`]
//! dorsal fins and [`MAX_PECTORAL`] pectoral pairs (the table's `count` rows).

use std::collections::HashMap;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use crate::body::BaseBody;
pub use crate::gene_spec::COLOUR_RANGE;
use crate::gene_spec::{self as spec, GeneSpec, IntSpec};
use crate::genome::{Genome, GenomeError, Kind};
use crate::limb_genes::{
    DorsalStyle, Fin, Knee, LegGenes, Limbs, MAX_DORSAL, MAX_PECTORAL, PectoralStyle, TailStyle, WingStyle,
};

/// What sort of value a gene holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GeneKind {
    /// A real number in `[min, max]`.
    Number,
    /// A whole number in `min..=max`.
    Int,
    /// True or false (`min` 0, `max` 1).
    Bool,
    /// One of a few names, `choices`; its value is the index, `0..=max`.
    Choice,
    /// A linear RGB colour, each channel in `[min, max]`.
    Colour,
    /// The number of entries of a list (a swimmer's fins), `min..=max`.
    Count,
}

/// One row of the range table: a gene's path, as the validation errors name it, its sort,
/// the values it accepts and the values the kind samples.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GeneRange {
    /// The gene's path in the genome JSON: `scale`, `ffd_x[3]`, `limbs.walking.legs.reach`,
    /// `palette.back` (a colour is one row for its three channels).
    pub path: String,
    /// The sort of value.
    pub kind: GeneKind,
    /// Smallest accepted value (a choice's or a bool's index: 0).
    pub min: f32,
    /// Largest accepted value (a choice's: the last index; a bool's: 1).
    pub max: f32,
    /// The names of a choice, in index order; empty for the other sorts.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub choices: Vec<&'static str>,
    /// Smallest value [`Genome::sample`] gives this gene for the genome's kind (a number's,
    /// an int's or a count's; absent for the other sorts). Equal to `sample_max` where the
    /// kind keeps the gene at one value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_min: Option<f32>,
    /// Largest value [`Genome::sample`] gives (for a number, the upper end of a half-open draw).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_max: Option<f32>,
}

/// A gene's value, as [`Genome::gene`] reads it and [`Genome::set_gene`] writes it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GeneValue {
    /// A number gene's value.
    Number(f32),
    /// An int gene's value.
    Int(u8),
    /// A bool gene's value.
    Bool(bool),
    /// A choice gene's index into its choices.
    Choice(usize),
    /// A colour gene's three channels.
    Colour([f32; 3]),
}

/// An enum gene: one of a fixed list of names.
pub trait Choice {
    /// The names, in index order.
    fn names(&self) -> &'static [&'static str];
    /// This value's index into [`Choice::names`].
    fn index(&self) -> usize;
    /// Sets the value to the one at `index`; an index past the end is ignored.
    fn set_index(&mut self, index: usize);
}

macro_rules! choice {
    ($ty:ty: $($variant:ident = $name:literal),+) => {
        impl Choice for $ty {
            fn names(&self) -> &'static [&'static str] {
                &[$($name),+]
            }
            fn index(&self) -> usize {
                [$(<$ty>::$variant),+].iter().position(|v| v == self).unwrap_or(0)
            }
            fn set_index(&mut self, index: usize) {
                if let Some(v) = [$(<$ty>::$variant),+].get(index) {
                    *self = *v;
                }
            }
        }
    };
}

choice!(Knee: Forward = "forward", Backward = "backward", Sideways = "sideways");
choice!(WingStyle: Butterfly = "butterfly", Fly = "fly", Bird = "bird");
choice!(DorsalStyle: Shark = "shark", Sail = "sail");
choice!(PectoralStyle: Blade = "blade", Paddle = "paddle");
choice!(TailStyle: Forked = "forked", Fan = "fan", Lunate = "lunate", Truncate = "truncate", Pointed = "pointed");
choice!(crate::fish::Profile: Fusiform = "fusiform", Deep = "deep", Slender = "slender");
choice!(crate::accessories::BackStyle: None = "none", Plates = "plates", Spines = "spines", Sail = "sail",
    Shell = "shell");
choice!(crate::accessories::TailTip: None = "none", Club = "club", Tuft = "tuft");
choice!(crate::accessories::ManeStyle: None = "none", Crest = "crest", Flowing = "flowing");
choice!(crate::accessories::FootStyle: Pad = "pad", Toes = "toes", Claws = "claws", Hooves = "hooves",
    Paws = "paws");
choice!(BaseBody: Hound = "hound", Boar = "boar", Lizard = "lizard", Beetle = "beetle", Serpent = "serpent",
    Toad = "toad", Hare = "hare", Bird = "bird", Shark = "shark");

/// One gene as [`walk`] hands it out: a place to read and write, with its spec.
pub enum Gene<'a> {
    /// A number, accepted in its spec's `accept` range.
    Number(&'a mut f32, &'static GeneSpec),
    /// A whole number, accepted in its spec's `accept` range.
    Int(&'a mut u8, &'static IntSpec<u8>),
    /// A bool.
    Bool(&'a mut bool),
    /// An enum.
    Choice(&'a mut dyn Choice),
    /// A colour, each channel in `[0, 1]`.
    Colour(&'a mut [f32; 3]),
}

impl Gene<'_> {
    fn value(&self) -> GeneValue {
        match self {
            Gene::Number(v, ..) => GeneValue::Number(**v),
            Gene::Int(v, ..) => GeneValue::Int(**v),
            Gene::Bool(v) => GeneValue::Bool(**v),
            Gene::Choice(c) => GeneValue::Choice(c.index()),
            Gene::Colour(c) => GeneValue::Colour(**c),
        }
    }

    /// Writes `value` if it is of this gene's sort (unchecked: it may be out of range).
    fn set(self, value: GeneValue) -> bool {
        match (self, value) {
            (Gene::Number(v, ..), GeneValue::Number(x)) => *v = x,
            (Gene::Int(v, ..), GeneValue::Int(x)) => *v = x,
            (Gene::Bool(v), GeneValue::Bool(x)) => *v = x,
            (Gene::Choice(c), GeneValue::Choice(i)) if i < c.names().len() => c.set_index(i),
            (Gene::Colour(c), GeneValue::Colour(x)) => *c = x,
            _ => return false,
        }
        true
    }

    /// The gene's row of the range table, with what a genome of `of` samples.
    fn range(&self, path: &str, of: Kind) -> GeneRange {
        let (kind, (min, max), choices, sample) = match self {
            Gene::Number(_, s) => (GeneKind::Number, s.accept, Vec::new(), Some(s.sampled(of).hull())),
            Gene::Int(_, s) => {
                let wide = |(lo, hi): (u8, u8)| (f32::from(lo), f32::from(hi));
                (GeneKind::Int, wide(s.accept), Vec::new(), Some(wide(s.sample)))
            }
            Gene::Bool(_) => (GeneKind::Bool, (0.0, 1.0), Vec::new(), None),
            Gene::Choice(c) => (GeneKind::Choice, (0.0, (c.names().len() - 1) as f32), c.names().to_vec(), None),
            Gene::Colour(_) => (GeneKind::Colour, COLOUR_RANGE, Vec::new(), None),
        };
        let (sample_min, sample_max) = sample.unzip();
        GeneRange { path: path.to_owned(), kind, min, max, choices, sample_min, sample_max }
    }

    /// The first value out of range, as the validation error.
    fn check(&self, path: &str) -> Result<(), GenomeError> {
        match self {
            Gene::Number(v, s) => crate::genome::check(path, **v, s.accept.0, s.accept.1),
            Gene::Int(v, s) if !(s.accept.0..=s.accept.1).contains(*v) => Err(GenomeError::OutOfRange {
                field: path.to_owned(),
                value: v.to_string(),
                range: format!("{}..={}", s.accept.0, s.accept.1),
            }),
            Gene::Colour(c) => {
                for (i, v) in c.iter().enumerate() {
                    crate::genome::check(&format!("{path}[{i}]"), *v, COLOUR_RANGE.0, COLOUR_RANGE.1)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
}

/// Calls `f` with every gene of `g`, its path and its spec, in a fixed order: bodies,
/// weights, the lattice, the body genes, colours, stripes, gait, head, paint, accessories, fish, then the limb plan.
pub fn walk(g: &mut Genome, f: &mut dyn FnMut(&str, Gene<'_>)) {
    for (i, b) in g.bodies.iter_mut().enumerate() {
        f(&format!("bodies[{i}]"), Gene::Choice(b));
    }
    for (i, w) in g.weights.iter_mut().enumerate() {
        f(&format!("weights[{i}]"), Gene::Number(w, &spec::WEIGHT));
    }
    for (name, genes, s) in [
        ("ffd_x", &mut g.ffd_x[..], &spec::FFD_X),
        ("ffd_y", &mut g.ffd_y[..], &spec::FFD_Y),
        ("ffd_z", &mut g.ffd_z[..], &spec::FFD_Z),
    ] {
        for (i, v) in genes.iter_mut().enumerate() {
            f(&format!("{name}[{i}]"), Gene::Number(v, s));
        }
    }
    f("ride_height", Gene::Number(&mut g.ride_height, &spec::RIDE_HEIGHT));
    f("neck_bend", Gene::Number(&mut g.neck_bend, &spec::NECK_BEND));
    f("tail_bend", Gene::Number(&mut g.tail_bend, &spec::TAIL_BEND));
    f("head_size", Gene::Number(&mut g.head_size, &spec::HEAD_SIZE));
    f("scale", Gene::Number(&mut g.scale, &spec::SCALE));
    f("speed_factor", Gene::Number(&mut g.speed_factor, &spec::SPEED_FACTOR));
    f("palette.back", Gene::Colour(&mut g.palette.back));
    f("palette.belly", Gene::Colour(&mut g.palette.belly));
    f("palette.accent", Gene::Colour(&mut g.palette.accent));
    f("stripes", Gene::Int(&mut g.stripes, &spec::STRIPES));
    f("gait.hop", Gene::Number(&mut g.gait.hop, &spec::GAIT_HOP));
    f("gait.bound", Gene::Number(&mut g.gait.bound, &spec::GAIT_BOUND));
    f("gait.lead", Gene::Number(&mut g.gait.lead, &spec::GAIT_LEAD));
    let h = &mut g.head;
    for (name, v, s) in [
        ("head.snout", &mut h.snout, &spec::HEAD_SNOUT),
        ("head.taper", &mut h.taper, &spec::HEAD_TAPER),
        ("head.jaw", &mut h.jaw, &spec::HEAD_JAW),
        ("head.dome", &mut h.dome, &spec::HEAD_DOME),
        ("head.eye_size", &mut h.eye_size, &spec::HEAD_EYE_SIZE),
        ("head.eye_front", &mut h.eye_front, &spec::HEAD_EYE_FRONT),
        ("head.ears", &mut h.ears, &spec::HEAD_EARS),
        ("head.ear_size", &mut h.ear_size, &spec::HEAD_EAR_SIZE),
        ("head.horns", &mut h.horns, &spec::HEAD_HORNS),
        ("head.horn_length", &mut h.horn_length, &spec::HEAD_HORN_LENGTH),
        ("head.horn_curve", &mut h.horn_curve, &spec::HEAD_HORN_CURVE),
        ("head.horn_twist", &mut h.horn_twist, &spec::HEAD_HORN_TWIST),
        ("head.antennae", &mut h.antennae, &spec::HEAD_ANTENNAE),
        ("head.crest", &mut h.crest, &spec::HEAD_CREST),
    ] {
        f(name, Gene::Number(v, s));
    }
    f("head.eye", Gene::Colour(&mut h.eye));
    f("head.pupil", Gene::Colour(&mut h.pupil));
    f("head.keratin", Gene::Colour(&mut h.keratin));
    let p = &mut g.paint;
    for (name, v, s) in [
        ("paint.countershade", &mut p.countershade, &spec::PAINT_COUNTERSHADE),
        ("paint.spots", &mut p.spots, &spec::PAINT_SPOTS),
        ("paint.bands", &mut p.bands, &spec::PAINT_BANDS),
        ("paint.mottle", &mut p.mottle, &spec::PAINT_MOTTLE),
        ("paint.offset", &mut p.offset, &spec::PAINT_OFFSET),
    ] {
        f(name, Gene::Number(v, s));
    }
    let a = &mut g.accessories;
    f("accessories.back", Gene::Choice(&mut a.back));
    f("accessories.back_size", Gene::Number(&mut a.back_size, &spec::BACK_SIZE));
    f("accessories.back_count", Gene::Number(&mut a.back_count, &spec::BACK_COUNT));
    f("accessories.back_extent", Gene::Number(&mut a.back_extent, &spec::BACK_EXTENT));
    f("accessories.tail", Gene::Choice(&mut a.tail));
    f("accessories.tail_size", Gene::Number(&mut a.tail_size, &spec::TAIL_SIZE));
    f("accessories.tint", Gene::Number(&mut a.tint, &spec::TINT));
    f("accessories.feet", Gene::Choice(&mut a.feet));
    f("accessories.toe_length", Gene::Number(&mut a.toe_length, &spec::TOE_LENGTH));
    f("accessories.mane", Gene::Choice(&mut a.mane));
    f("accessories.mane_size", Gene::Number(&mut a.mane_size, &spec::MANE_SIZE));
    let fish = &mut g.fish;
    f("fish.profile", Gene::Choice(&mut fish.profile));
    for (name, v, s) in [
        ("fish.profile_amount", &mut fish.profile_amount, &spec::FISH_PROFILE_AMOUNT),
        ("fish.ridge", &mut fish.ridge, &spec::FISH_RIDGE),
        ("fish.ridge_height", &mut fish.ridge_height, &spec::FISH_RIDGE_HEIGHT),
        ("fish.anal", &mut fish.anal, &spec::FISH_ANAL),
        ("fish.anal_size", &mut fish.anal_size, &spec::FISH_ANAL_SIZE),
        ("fish.pelvic", &mut fish.pelvic, &spec::FISH_PELVIC),
        ("fish.pelvic_size", &mut fish.pelvic_size, &spec::FISH_PELVIC_SIZE),
        ("fish.sword", &mut fish.sword, &spec::FISH_SWORD),
        ("fish.sword_length", &mut fish.sword_length, &spec::FISH_SWORD_LENGTH),
    ] {
        f(name, Gene::Number(v, s));
    }
    walk_limbs(&mut g.limbs, f);
}

/// [`walk`] over the limb plan alone.
pub fn walk_limbs(limbs: &mut Limbs, f: &mut dyn FnMut(&str, Gene<'_>)) {
    match limbs {
        Limbs::Walking(w) => {
            walk_legs("limbs.walking.legs", &mut w.legs, f);
            f("limbs.walking.arms", Gene::Number(&mut w.arms, &spec::ARMS));
            f("limbs.walking.arm_length", Gene::Number(&mut w.arm_length, &spec::ARM_LENGTH));
        }
        Limbs::Flying(w) => {
            f("limbs.flying.wing", Gene::Choice(&mut w.wing));
            for (i, s) in w.wing_scale.iter_mut().enumerate() {
                f(&format!("limbs.flying.wing_scale[{i}]"), Gene::Number(s, &spec::WING_SCALE));
            }
            f("limbs.flying.wing_bone", Gene::Number(&mut w.wing_bone, &spec::WING_BONE));
            f("limbs.flying.leg_pairs", Gene::Int(&mut w.leg_pairs, &spec::LEG_PAIRS));
            f("limbs.flying.packed", Gene::Bool(&mut w.packed));
            f("limbs.flying.packed_bone", Gene::Number(&mut w.packed_bone, &spec::PACKED_BONE));
            f("limbs.flying.leg_scale", Gene::Number(&mut w.leg_scale, &spec::LEG_SCALE));
            walk_legs("limbs.flying.legs", &mut w.legs, f);
        }
        Limbs::Swimming(s) => {
            for (i, fin) in s.dorsal.iter_mut().enumerate() {
                walk_fin(&format!("limbs.swimming.dorsal[{i}]"), fin, &spec::FIN_BONE, f);
            }
            for (i, fin) in s.pectoral.iter_mut().enumerate() {
                walk_fin(&format!("limbs.swimming.pectoral[{i}]"), fin, &spec::FIN_BONE, f);
            }
            walk_fin("limbs.swimming.tail", &mut s.tail, &spec::TAIL_FIN_BONE, f);
        }
    }
}

fn walk_legs(at: &str, l: &mut LegGenes, f: &mut dyn FnMut(&str, Gene<'_>)) {
    f(&format!("{at}.knee"), Gene::Choice(&mut l.knee));
    f(&format!("{at}.reach"), Gene::Number(&mut l.reach, &spec::LEG_REACH));
    f(&format!("{at}.upper"), Gene::Number(&mut l.upper, &spec::LEG_UPPER));
    f(&format!("{at}.thickness"), Gene::Number(&mut l.thickness, &spec::LEG_THICKNESS));
    f(&format!("{at}.foot"), Gene::Number(&mut l.foot, &spec::LEG_FOOT));
    f(&format!("{at}.splay"), Gene::Number(&mut l.splay, &spec::LEG_SPLAY));
    f(&format!("{at}.digitigrade"), Gene::Number(&mut l.digitigrade, &spec::LEG_DIGITIGRADE));
}

fn walk_fin<S: Choice>(at: &str, fin: &mut Fin<S>, bone: &'static GeneSpec, f: &mut dyn FnMut(&str, Gene<'_>)) {
    f(&format!("{at}.style"), Gene::Choice(&mut fin.style));
    f(&format!("{at}.bone"), Gene::Number(&mut fin.bone, bone));
    for (i, s) in fin.scale.iter_mut().enumerate() {
        f(&format!("{at}.scale[{i}]"), Gene::Number(s, &spec::FIN_SCALE));
    }
}

impl Limbs {
    /// Checks every limb gene's range, naming the field.
    pub fn validate(&self, kind: Kind) -> Result<(), GenomeError> {
        if self.kind() != kind {
            return Err(GenomeError::OutOfRange {
                field: "limbs".into(),
                value: format!("a {} plan", self.kind()),
                range: format!("a {kind} plan, matching `kind`"),
            });
        }
        check_limbs(self)
    }
}

/// The first gene of `limbs` out of its range (the walk's checks), for [`Limbs::validate`].
fn check_limbs(limbs: &Limbs) -> Result<(), GenomeError> {
    if let Limbs::Swimming(s) = limbs {
        for (name, count, max) in [("dorsal", s.dorsal.len(), MAX_DORSAL), ("pectoral", s.pectoral.len(), MAX_PECTORAL)]
        {
            if count > max {
                return Err(GenomeError::OutOfRange {
                    field: format!("limbs.swimming.{name}"),
                    value: format!("{count} fins"),
                    range: format!("at most {max}"),
                });
            }
        }
    }
    let mut copy = limbs.clone();
    let mut first = Ok(());
    walk_limbs(&mut copy, &mut |path, gene| {
        if first.is_ok() {
            first = gene.check(path);
        }
    });
    first
}

/// The first gene of `g`, outside the limb plan, out of its range.
pub(crate) fn check_body(g: &Genome) -> Result<(), GenomeError> {
    let mut copy = g.clone();
    let mut first = Ok(());
    walk(&mut copy, &mut |path, gene| {
        if first.is_ok() && !path.starts_with("limbs.") {
            first = gene.check(path);
        }
    });
    first
}

/// The range table of `kind`: every gene a genome of that kind can have, with its path and
/// accepted values. A swimmer's fin rows are listed for the most fins
/// ([`MAX_DORSAL`], [`MAX_PECTORAL`]), after the two `count` rows.
#[must_use]
pub fn range_table(kind: Kind) -> Vec<GeneRange> {
    let mut g = Genome::sample(kind, 0);
    if let Limbs::Swimming(s) = &mut g.limbs {
        let (d, p) = (s.dorsal.first().copied(), s.pectoral.first().copied());
        let d = d.unwrap_or(Fin { style: DorsalStyle::Shark, bone: 0.5, scale: [1.0; 3] });
        let p = p.unwrap_or(Fin { style: PectoralStyle::Blade, bone: 0.5, scale: [1.0; 3] });
        s.dorsal.resize(MAX_DORSAL, d);
        s.pectoral.resize(MAX_PECTORAL, p);
    }
    g.ranges()
}

fn count_rows(g: &Genome) -> Vec<GeneRange> {
    if !matches!(g.limbs, Limbs::Swimming(_)) {
        return Vec::new();
    }
    [("limbs.swimming.dorsal", spec::DORSAL_FINS), ("limbs.swimming.pectoral", spec::PECTORAL_FINS)]
        .into_iter()
        .map(|(path, s)| GeneRange {
            path: path.to_owned(),
            kind: GeneKind::Count,
            min: s.accept.0 as f32,
            max: s.accept.1 as f32,
            choices: Vec::new(),
            sample_min: Some(s.sample.0 as f32),
            sample_max: Some(s.sample.1 as f32),
        })
        .collect()
}

/// Salt of the crossing stream, so that crossing and mutating with one seed differ.
const CROSS_SALT: u64 = 0x6372_6f73_7365_6421;
/// Salt of the mutation stream.
const MUTATE_SALT: u64 = 0x6d75_7461_7465_2121;

/// A triangular random step in `[-1, 1]`, most often near 0.
fn step(rng: &mut impl Rng) -> f32 {
    rng.random::<f32>() - rng.random::<f32>()
}

/// The genome made valid again after its genes were changed one by one: blend weights that
/// no longer sum to 1 are scaled to do so, and a base body named twice is replaced by the
/// first base body not named.
fn repair(g: &mut Genome) {
    let sum: f32 = g.weights.iter().sum();
    if (sum - 1.0).abs() > 1e-4 {
        g.weights = if sum > 1e-6 { crate::genome::normalise3(g.weights) } else { [1.0 / 3.0; 3] };
    }
    for i in 1..3 {
        if g.bodies[..i].contains(&g.bodies[i]) {
            let bodies = g.bodies;
            if let Some(free) = BaseBody::ALL.iter().find(|b| !bodies.contains(b)) {
                g.bodies[i] = *free;
            }
        }
    }
}

impl Genome {
    /// This genome's range table: a row for each of its genes (for a swimmer, its own fins,
    /// after the two `count` rows). [`range_table`] lists every gene a kind can have.
    #[must_use]
    pub fn ranges(&self) -> Vec<GeneRange> {
        let mut rows = count_rows(self);
        let mut copy = self.clone();
        let kind = self.kind;
        walk(&mut copy, &mut |path, gene| rows.push(gene.range(path, kind)));
        rows
    }

    /// The value of the gene at `path` (a row of [`Genome::ranges`]), if there is one.
    #[must_use]
    pub fn gene(&self, path: &str) -> Option<GeneValue> {
        let mut copy = self.clone();
        let mut found = None;
        walk(&mut copy, &mut |p, gene| {
            if p == path {
                found = Some(gene.value());
            }
        });
        found
    }

    /// Writes `value` into the gene at `path`, unchecked ([`Genome::validate`] says whether
    /// the result is accepted). False where there is no such gene or the value is of another
    /// sort (or a choice index past the end).
    pub fn set_gene(&mut self, path: &str, value: GeneValue) -> bool {
        let mut done = false;
        walk(self, &mut |p, gene| {
            if p == path {
                done = gene.set(value);
            }
        });
        done
    }

    /// A child of `a` and `b`, deterministic in `seed`: each gene is taken from one parent or
    /// the other with even odds (a colour whole; a base body with its blend weight's place),
    /// a swimmer's fin count from one parent and each fin gene by gene from the parents that
    /// have that fin. Blend weights are then scaled to sum to 1 and a base body named twice
    /// replaced, so the child of any two valid parents is valid, and passes the rest checks
    /// of [`crate::quality::audit`] as every valid genome does. The child has no `seed`.
    ///
    /// Errors: a parent that does not validate (its error), or parents of different kinds
    /// ([`GenomeError::CrossKinds`]): their limb plans have nothing in common.
    pub fn cross(a: &Genome, b: &Genome, seed: u64) -> Result<Genome, GenomeError> {
        a.validate()?;
        b.validate()?;
        if a.kind != b.kind {
            return Err(GenomeError::CrossKinds { a: a.kind, b: b.kind });
        }
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ CROSS_SALT);
        let mut child = a.clone();
        child.seed = None;
        if let (Limbs::Swimming(c), Limbs::Swimming(sb)) = (&mut child.limbs, &b.limbs) {
            let n = if rng.random::<bool>() { c.dorsal.len() } else { sb.dorsal.len() };
            c.dorsal = (0..n).filter_map(|i| c.dorsal.get(i).or(sb.dorsal.get(i)).copied()).collect();
            let n = if rng.random::<bool>() { c.pectoral.len() } else { sb.pectoral.len() };
            c.pectoral = (0..n).filter_map(|i| c.pectoral.get(i).or(sb.pectoral.get(i)).copied()).collect();
        }
        let mut from_b = HashMap::new();
        walk(&mut b.clone(), &mut |path, gene| {
            from_b.insert(path.to_owned(), gene.value());
        });
        // Bodies and weights cross in pairs: the same coin for `bodies[i]` and `weights[i]`.
        let mut pair = [false; 3];
        walk(&mut child, &mut |path, gene| {
            let take_b = if let Some(i) = path.strip_prefix("weights[").and_then(|s| s[..1].parse::<usize>().ok()) {
                pair[i]
            } else {
                let coin = rng.random::<bool>();
                if let Some(i) = path.strip_prefix("bodies[").and_then(|s| s[..1].parse::<usize>().ok()) {
                    pair[i] = coin;
                }
                coin
            };
            if take_b && let Some(v) = from_b.get(path) {
                gene.set(*v);
            }
        });
        repair(&mut child);
        Ok(child)
    }

    /// A mutant of this genome, deterministic in `seed`: each gene changes with probability
    /// `rate` (clamped to `[0, 1]`; NaN counts as 0). A number moves by a random step of up
    /// to a fifth of its range (most often less) and is clamped to it, an int by one, a bool
    /// flips, a choice takes another of its names, a colour's channels move by up to 0.15;
    /// a swimmer gains or loses a fin with probability `rate` per fin list. Weights and
    /// bodies are then made valid as in [`Genome::cross`], so the mutant of a valid genome is
    /// valid. Rate 0 gives the genome back unchanged but for its `seed`, which a mutant
    /// never has.
    ///
    /// Errors: the genome does not validate.
    pub fn mutate(&self, rate: f32, seed: u64) -> Result<Genome, GenomeError> {
        self.validate()?;
        let rate = if rate.is_nan() { 0.0 } else { rate.clamp(0.0, 1.0) };
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ MUTATE_SALT);
        let mut child = self.clone();
        child.seed = None;
        if let Limbs::Swimming(s) = &mut child.limbs {
            if rng.random::<f32>() < rate {
                let grow = s.dorsal.is_empty() || (s.dorsal.len() < MAX_DORSAL && rng.random::<bool>());
                if grow {
                    let style = if rng.random::<bool>() { DorsalStyle::Shark } else { DorsalStyle::Sail };
                    s.dorsal.push(Fin { style, bone: rng.random(), scale: [1.0; 3] });
                } else {
                    let i = rng.random_range(0..s.dorsal.len());
                    s.dorsal.remove(i);
                }
            }
            if rng.random::<f32>() < rate {
                let grow = s.pectoral.is_empty() || (s.pectoral.len() < MAX_PECTORAL && rng.random::<bool>());
                if grow {
                    let style = if rng.random::<bool>() { PectoralStyle::Blade } else { PectoralStyle::Paddle };
                    s.pectoral.push(Fin { style, bone: rng.random(), scale: [1.0; 3] });
                } else {
                    let i = rng.random_range(0..s.pectoral.len());
                    s.pectoral.remove(i);
                }
            }
        }
        walk(&mut child, &mut |_, gene| {
            if rng.random::<f32>() >= rate {
                return;
            }
            match gene {
                Gene::Number(v, s) => {
                    let (lo, hi) = s.accept;
                    *v = (*v + 0.2 * (hi - lo) * step(&mut rng)).clamp(lo, hi);
                }
                Gene::Int(v, s) => {
                    let (lo, hi) = s.accept;
                    let up = *v == lo || (*v < hi && rng.random::<bool>());
                    *v = if up { v.saturating_add(1).min(hi) } else { v.saturating_sub(1).max(lo) };
                }
                Gene::Bool(v) => *v = !*v,
                Gene::Choice(c) => {
                    let n = c.names().len();
                    let other = (c.index() + rng.random_range(1..n)) % n;
                    c.set_index(other);
                }
                Gene::Colour(c) => {
                    for ch in c.iter_mut() {
                        *ch = (*ch + 0.15 * step(&mut rng)).clamp(COLOUR_RANGE.0, COLOUR_RANGE.1);
                    }
                }
            }
        });
        repair(&mut child);
        Ok(child)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every row's sampling range lies inside its accepted range, for every kind; numbers,
    /// ints and counts have one, the other sorts none.
    #[test]
    fn sampling_ranges_lie_inside_the_accepted_ranges() {
        for kind in Kind::ALL {
            for r in range_table(kind) {
                let sampled = matches!(r.kind, GeneKind::Number | GeneKind::Int | GeneKind::Count);
                assert_eq!(r.sample_min.is_some(), sampled, "{kind} {}", r.path);
                assert_eq!(r.sample_max.is_some(), sampled, "{kind} {}", r.path);
                if let (Some(lo), Some(hi)) = (r.sample_min, r.sample_max) {
                    assert!(
                        r.min <= lo && lo <= hi && hi <= r.max,
                        "{kind} {}: [{lo}, {hi}] in [{}, {}]",
                        r.path,
                        r.min,
                        r.max
                    );
                }
            }
        }
    }

    /// Over thousands of sampled genomes of each kind, every number and int gene read through
    /// the walk lies inside its row's sampling range, and the values reach both ends of it (to
    /// 2% of its width): a spec that does not say what `Genome::sample` draws fails here.
    /// Blend weights are exempt from reaching the ends (three raw weights must all be at
    /// their extremes for one to be).
    #[test]
    fn sampled_genes_lie_in_their_sampling_ranges_and_fill_them() {
        for kind in Kind::ALL {
            // Path -> (sampling range, smallest and largest value seen).
            let mut seen: HashMap<String, ((f32, f32), f32, f32)> = HashMap::new();
            for seed in 0..3000 {
                let mut g = Genome::sample(kind, seed);
                let rows: HashMap<String, GeneRange> = g.ranges().into_iter().map(|r| (r.path.clone(), r)).collect();
                let mut counts = Vec::new();
                if let Limbs::Swimming(s) = &g.limbs {
                    counts =
                        vec![("limbs.swimming.dorsal", s.dorsal.len()), ("limbs.swimming.pectoral", s.pectoral.len())];
                }
                let mut values: Vec<(String, f32)> =
                    counts.into_iter().map(|(p, n)| (p.to_owned(), n as f32)).collect();
                walk(&mut g, &mut |path, gene| match gene {
                    Gene::Number(v, _) => values.push((path.to_owned(), *v)),
                    Gene::Int(v, _) => values.push((path.to_owned(), f32::from(*v))),
                    _ => {}
                });
                for (path, v) in values {
                    let r = &rows[&path];
                    let (lo, hi) = (r.sample_min.unwrap(), r.sample_max.unwrap());
                    assert!((lo..=hi).contains(&v), "{kind} seed {seed}: {path} = {v}, sampled in [{lo}, {hi}]");
                    let e = seen.entry(path).or_insert(((lo, hi), v, v));
                    assert_eq!(e.0, (lo, hi), "one sampling range per row and kind");
                    (e.1, e.2) = (e.1.min(v), e.2.max(v));
                }
            }
            for (path, ((lo, hi), min, max)) in seen {
                if path.starts_with("weights") {
                    continue;
                }
                let slack = 0.02 * (hi - lo);
                assert!(
                    min - lo <= slack && hi - max <= slack,
                    "{kind} {path}: seen [{min}, {max}], sampled in [{lo}, {hi}]"
                );
            }
        }
    }

    #[test]
    fn cross_refuses_parents_of_different_kinds() {
        let a = Genome::sample(Kind::Walking, 1);
        let b = Genome::sample(Kind::Flying, 1);
        let e = Genome::cross(&a, &b, 0).unwrap_err();
        assert_eq!(e, GenomeError::CrossKinds { a: Kind::Walking, b: Kind::Flying });
        assert!(e.to_string().contains("walking") && e.to_string().contains("flying"), "{e}");
    }

    #[test]
    fn breeding_refuses_an_invalid_parent() {
        let mut a = Genome::sample(Kind::Walking, 1);
        a.scale = 9.0;
        let b = Genome::sample(Kind::Walking, 2);
        assert!(Genome::cross(&a, &b, 0).unwrap_err().to_string().contains("`scale`"));
        assert!(Genome::cross(&b, &a, 0).unwrap_err().to_string().contains("`scale`"));
        assert!(a.mutate(0.5, 0).unwrap_err().to_string().contains("`scale`"));
    }

    #[test]
    fn set_gene_writes_what_gene_reads() {
        let mut g = Genome::sample(Kind::Flying, 4);
        assert!(g.set_gene("limbs.flying.legs.reach", GeneValue::Number(0.61)));
        assert_eq!(g.gene("limbs.flying.legs.reach"), Some(GeneValue::Number(0.61)));
        assert_eq!(
            match &g.limbs {
                Limbs::Flying(f) => f.legs.reach,
                _ => 0.0,
            },
            0.61
        );
        assert!(g.set_gene("limbs.flying.wing", GeneValue::Choice(2)));
        assert_eq!(
            match &g.limbs {
                Limbs::Flying(f) => f.wing,
                _ => WingStyle::Fly,
            },
            WingStyle::Bird
        );
        assert!(!g.set_gene("limbs.flying.wing", GeneValue::Choice(3)), "past the end");
        assert!(!g.set_gene("scale", GeneValue::Bool(true)), "another sort");
        assert!(!g.set_gene("limbs.walking.arms", GeneValue::Number(0.5)), "not a flyer's gene");
        assert_eq!(g.gene("nothing"), None);
    }
}
