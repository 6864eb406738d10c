//! Every gene's two ranges in one place: the values [`crate::Genome::validate`] accepts and
//! the values [`crate::Genome::sample`] draws, per kind. The walk over the genome
//! ([`crate::genes::walk`]) hands each gene out with its [`GeneSpec`], so the checks, the
//! range table ([`crate::range_table`], whose rows carry both ranges) and breeding read the
//! accepted range from here, and every `sample` function reads its sampling range from the
//! same constant: the two cannot drift apart.
//!
//! A gene drawn in a way of its own (odds, a colour picked in HSV) keeps its logic in its
//! sampler, but its numbers live here, next to its spec.
//!
//! Sampling is bit for bit what it was before the specs: a uniform draw is always
//! [`uniform`]'s `lo + (hi - lo) * x`, and a sampler draws the same random numbers in the
//! same order whatever the kind (see [`GeneSpec::pick`] and [`GeneSpec::draw`]).

use rand::Rng;
use rand::distr::uniform::SampleUniform;

use crate::kind::Kind;

/// How one kind samples a number gene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sample {
    /// Drawn in `[lo, hi)`: uniformly ([`uniform`]), unless the gene's spec says otherwise.
    Range(f32, f32),
    /// Always this value: the kind never draws the gene (or draws it and sets it aside).
    Fixed(f32),
    /// This fixed value or a uniform draw in `[lo, hi)`, as the gene's own odds decide.
    Either(f32, (f32, f32)),
}

impl Sample {
    /// The smallest range holding every value sampled: what the range table shows.
    #[must_use]
    pub const fn hull(self) -> (f32, f32) {
        match self {
            Sample::Range(lo, hi) => (lo, hi),
            Sample::Fixed(v) => (v, v),
            Sample::Either(v, (lo, hi)) => (v.min(lo), v.max(hi)),
        }
    }
}

/// A number gene's accepted range and how each kind samples it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneSpec {
    /// The accepted range, `[lo, hi]`, both ends included.
    pub accept: (f32, f32),
    /// How each kind samples it, in [`Kind::ALL`] order; always inside `accept`.
    pub sample: [Sample; 3],
}

impl GeneSpec {
    /// A gene every kind samples alike.
    #[must_use]
    pub const fn new(accept: (f32, f32), sample: Sample) -> GeneSpec {
        GeneSpec { accept, sample: [sample; 3] }
    }

    /// A gene each kind samples in its own way.
    #[must_use]
    pub const fn per_kind(accept: (f32, f32), walking: Sample, flying: Sample, swimming: Sample) -> GeneSpec {
        GeneSpec { accept, sample: [walking, flying, swimming] }
    }

    /// How `kind` samples the gene.
    #[must_use]
    pub const fn sampled(&self, kind: Kind) -> Sample {
        self.sample[match kind {
            Kind::Walking => 0,
            Kind::Flying => 1,
            Kind::Swimming => 2,
        }]
    }

    /// The gene's value for `kind` from `x`, a uniform draw in `[0, 1)` made whatever the kind
    /// (so that the kinds draw in step): [`uniform`]'s expression for a range (the range part
    /// of a [`Sample::Either`]), the fixed value for a [`Sample::Fixed`].
    #[must_use]
    pub fn pick(&self, kind: Kind, x: f32) -> f32 {
        match self.sampled(kind) {
            Sample::Range(lo, hi) | Sample::Either(_, (lo, hi)) => lo + (hi - lo) * x,
            Sample::Fixed(v) => v,
        }
    }

    /// The gene's value for `kind`, drawn from `rng` ([`uniform`]) for a range (the range
    /// part of a [`Sample::Either`]); a [`Sample::Fixed`] gene draws nothing.
    pub fn draw(&self, kind: Kind, rng: &mut impl Rng) -> f32 {
        match self.sampled(kind) {
            Sample::Range(lo, hi) | Sample::Either(_, (lo, hi)) => uniform((lo, hi), rng),
            Sample::Fixed(v) => v,
        }
    }
}

/// A whole-number gene's (or a list length's) accepted range and sampled range, both
/// `lo..=hi`; every kind that has the gene samples it alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntSpec<T> {
    /// The accepted values.
    pub accept: (T, T),
    /// The values sampled, uniformly; inside `accept`.
    pub sample: (T, T),
}

impl<T: SampleUniform + Copy + PartialOrd> IntSpec<T> {
    /// A uniform draw from the sampled values.
    pub fn draw(&self, rng: &mut impl Rng) -> T {
        rng.random_range(self.sample.0..=self.sample.1)
    }
}

/// A uniform draw in `[lo, hi)`: `lo + (hi - lo) * x` for one `x` in `[0, 1)` from `rng`.
/// Every uniform gene is drawn by this one expression, and `[0, 1)` gives `x` itself.
pub fn uniform((lo, hi): (f32, f32), rng: &mut impl Rng) -> f32 {
    lo + (hi - lo) * rng.random::<f32>()
}

/// `[0, 1)`, the unit range.
pub const UNIT: (f32, f32) = (0.0, 1.0);

/// A gene accepted in `[0, 1]` and drawn uniformly in `[0, 1)` by every kind: a roll, a
/// share or a selector.
const UNIT_GENE: GeneSpec = GeneSpec::new(UNIT, Sample::Range(0.0, 1.0));

/// A unit gene that walkers draw and the other kinds keep at 0 (their draw is made and set
/// aside).
const WALKERS_ONLY: GeneSpec =
    GeneSpec::per_kind(UNIT, Sample::Range(0.0, 1.0), Sample::Fixed(0.0), Sample::Fixed(0.0));

/// A unit gene that swimmers draw and the other kinds keep at `rest`.
const fn swimmers_only(rest: f32) -> GeneSpec {
    GeneSpec::per_kind(UNIT, Sample::Fixed(rest), Sample::Fixed(rest), Sample::Range(0.0, 1.0))
}

// ---- The body: blend, lattice, pose, size. ----

/// The lower end of each raw blend weight, before the three are scaled to sum to 1: raw
/// weights are `WEIGHT_FLOOR + x`, `x` uniform in `[0, 1)`.
pub const WEIGHT_FLOOR: f32 = 0.05;

/// A blend weight (`weights[i]`). Not uniform: its sampled range is what the three raw
/// weights in `[WEIGHT_FLOOR, 1 + WEIGHT_FLOOR)` can give once scaled to sum to 1 (one at the
/// floor and two at the top, or the other way round).
pub const WEIGHT: GeneSpec = GeneSpec::new(
    UNIT,
    Sample::Range(
        WEIGHT_FLOOR / (WEIGHT_FLOOR + 2.0 * (1.0 + WEIGHT_FLOOR)),
        (1.0 + WEIGHT_FLOOR) / (1.0 + 3.0 * WEIGHT_FLOOR),
    ),
);

/// Range within which the lattice slice genes are accepted.
pub const FFD_RANGE: (f32, f32) = (0.3, 2.0);

/// Sideways scale of a lattice slice (`ffd_x[i]`). Fish are flatter and taller than land
/// animals (thesis 4.1.2): narrower x, taller y, shorter z ranges.
pub const FFD_X: GeneSpec =
    GeneSpec::per_kind(FFD_RANGE, Sample::Range(0.65, 1.45), Sample::Range(0.65, 1.45), Sample::Range(0.45, 0.9));
/// Vertical scale of a lattice slice (`ffd_y[i]`).
pub const FFD_Y: GeneSpec =
    GeneSpec::per_kind(FFD_RANGE, Sample::Range(0.65, 1.45), Sample::Range(0.65, 1.45), Sample::Range(0.95, 1.75));
/// Spacing of two lattice slices (`ffd_z[i]`).
pub const FFD_Z: GeneSpec =
    GeneSpec::per_kind(FFD_RANGE, Sample::Range(0.7, 1.45), Sample::Range(0.7, 1.45), Sample::Range(0.65, 1.2));

/// `ride_height`.
pub const RIDE_HEIGHT: GeneSpec = UNIT_GENE;
/// `neck_bend`: walkers and flyers mostly lift the head; swimmers, rooted at the head, have
/// no bend (and draw none).
pub const NECK_BEND: GeneSpec =
    GeneSpec::per_kind((-1.0, 1.0), Sample::Range(-0.35, 1.0), Sample::Range(-0.35, 1.0), Sample::Fixed(0.0));
/// `tail_bend`, as `neck_bend`.
pub const TAIL_BEND: GeneSpec =
    GeneSpec::per_kind((-1.0, 1.0), Sample::Range(-1.0, 1.0), Sample::Range(-1.0, 1.0), Sample::Fixed(0.0));
/// `head_size`.
pub const HEAD_SIZE: GeneSpec = GeneSpec::new((0.6, 1.6), Sample::Range(0.75, 1.2));
/// `scale`.
pub const SCALE: GeneSpec = GeneSpec::new((0.5, 2.0), Sample::Range(0.5, 2.0));
/// `speed_factor`.
pub const SPEED_FACTOR: GeneSpec = GeneSpec::new((0.5, 2.0), Sample::Range(0.7, 1.5));

// ---- Colours (each channel accepted in `[0, 1]`; drawn in HSV). ----

/// Range of every colour channel.
pub const COLOUR_RANGE: (f32, f32) = (0.0, 1.0);
/// The palette's hue, drawn uniformly.
pub const HUE: (f32, f32) = UNIT;
/// `palette.back`'s saturation.
pub const BACK_SATURATION: (f32, f32) = (0.35, 0.8);
/// `palette.back`'s value.
pub const BACK_VALUE: (f32, f32) = (0.35, 0.8);
/// `palette.belly`'s hue, off the back's by this much.
pub const BELLY_HUE_SHIFT: (f32, f32) = (-0.08, 0.08);
/// `palette.belly`'s saturation.
pub const BELLY_SATURATION: (f32, f32) = (0.1, 0.35);
/// `palette.belly`'s value.
pub const BELLY_VALUE: (f32, f32) = (0.75, 0.95);
/// Share of palettes whose accent takes the back's complementary hue ...
pub const ACCENT_COMPLEMENT_ODDS: f32 = 0.5;
/// ... this far round the hue circle ...
pub const ACCENT_COMPLEMENT: f32 = 0.5;
/// ... the others a hue near the back's, off it by this much.
pub const ACCENT_HUE_SHIFT: (f32, f32) = (-0.15, 0.15);
/// `palette.accent`'s saturation.
pub const ACCENT_SATURATION: (f32, f32) = (0.5, 0.9);
/// `palette.accent`'s value.
pub const ACCENT_VALUE: (f32, f32) = (0.2, 0.9);
/// `stripes`.
pub const STRIPES: IntSpec<u8> = IntSpec { accept: (0, 8), sample: (0, 8) };

// ---- Gait. ----

/// `gait.hop`.
pub const GAIT_HOP: GeneSpec = UNIT_GENE;
/// `gait.bound`.
pub const GAIT_BOUND: GeneSpec = UNIT_GENE;
/// `gait.lead`.
pub const GAIT_LEAD: GeneSpec = UNIT_GENE;

// ---- The head ([`crate::head::HeadGenes`]). ----

/// `head.snout`.
pub const HEAD_SNOUT: GeneSpec = UNIT_GENE;
/// `head.taper`.
pub const HEAD_TAPER: GeneSpec = UNIT_GENE;
/// `head.jaw`.
pub const HEAD_JAW: GeneSpec = UNIT_GENE;
/// `head.dome`.
pub const HEAD_DOME: GeneSpec = UNIT_GENE;
/// `head.eye_size`.
pub const HEAD_EYE_SIZE: GeneSpec = UNIT_GENE;
/// `head.eye_front`.
pub const HEAD_EYE_FRONT: GeneSpec = UNIT_GENE;
/// `head.ears`: walkers' only.
pub const HEAD_EARS: GeneSpec = WALKERS_ONLY;
/// `head.ear_size`.
pub const HEAD_EAR_SIZE: GeneSpec = UNIT_GENE;
/// `head.horns`: walkers' only.
pub const HEAD_HORNS: GeneSpec = WALKERS_ONLY;
/// `head.horn_length`.
pub const HEAD_HORN_LENGTH: GeneSpec = UNIT_GENE;
/// `head.horn_curve`.
pub const HEAD_HORN_CURVE: GeneSpec = UNIT_GENE;
/// `head.horn_twist`.
pub const HEAD_HORN_TWIST: GeneSpec = UNIT_GENE;
/// `head.antennae`.
pub const HEAD_ANTENNAE: GeneSpec = UNIT_GENE;
/// `head.crest`.
pub const HEAD_CREST: GeneSpec = UNIT_GENE;
/// `head.eye`: one of these eyeball colours, with even odds.
pub const EYE_COLOURS: [[f32; 3]; 6] =
    [[0.85, 0.75, 0.3], [0.75, 0.35, 0.08], [0.35, 0.6, 0.2], [0.85, 0.85, 0.8], [0.3, 0.5, 0.8], [0.8, 0.15, 0.1]];
/// `head.pupil`: a grey this dark, uniformly.
pub const PUPIL_DARK: (f32, f32) = (0.01, 0.05);
/// `head.keratin`: one of these colours of beaks, horns, claws and hooves, with even odds.
pub const KERATIN_COLOURS: [[f32; 3]; 5] =
    [[0.85, 0.6, 0.12], [0.55, 0.45, 0.3], [0.2, 0.18, 0.16], [0.8, 0.75, 0.6], [0.75, 0.3, 0.08]];

// ---- The skin's patterns ([`crate::paint::PaintGenes`]). ----

/// `paint.countershade`.
pub const PAINT_COUNTERSHADE: GeneSpec = UNIT_GENE;
/// `paint.spots`.
pub const PAINT_SPOTS: GeneSpec = UNIT_GENE;
/// `paint.bands`.
pub const PAINT_BANDS: GeneSpec = UNIT_GENE;
/// `paint.mottle`.
pub const PAINT_MOTTLE: GeneSpec = UNIT_GENE;
/// `paint.offset`.
pub const PAINT_OFFSET: GeneSpec = UNIT_GENE;

// ---- Accessories ([`crate::accessories::AccessoryGenes`]; their styles are choices). ----

/// `accessories.back_size`.
pub const BACK_SIZE: GeneSpec = UNIT_GENE;
/// `accessories.back_count`.
pub const BACK_COUNT: GeneSpec = UNIT_GENE;
/// `accessories.back_extent`.
pub const BACK_EXTENT: GeneSpec = UNIT_GENE;
/// `accessories.tail_size`.
pub const TAIL_SIZE: GeneSpec = UNIT_GENE;
/// `accessories.tint`.
pub const TINT: GeneSpec = UNIT_GENE;
/// `accessories.toe_length`.
pub const TOE_LENGTH: GeneSpec = UNIT_GENE;
/// `accessories.mane_size`.
pub const MANE_SIZE: GeneSpec = UNIT_GENE;

// ---- Fish looks ([`crate::fish::FishGenes`]): swimmers draw them, the other kinds keep
// `FishGenes::default()`'s values. ----

/// `fish.profile_amount`.
pub const FISH_PROFILE_AMOUNT: GeneSpec =
    GeneSpec::per_kind(UNIT, Sample::Fixed(0.0), Sample::Fixed(0.0), Sample::Range(0.3, 1.0));
/// `fish.ridge`; a slender (eel) profile draws it in [`SLENDER_RIDGE`] instead, so that
/// eels mostly carry a ridge.
pub const FISH_RIDGE: GeneSpec = swimmers_only(0.0);
/// Where a slender swimmer's `fish.ridge` lies: `lo + (hi - lo) * x` of the same draw.
pub const SLENDER_RIDGE: (f32, f32) = (0.35, 1.0);
/// `fish.ridge_height`.
pub const FISH_RIDGE_HEIGHT: GeneSpec = swimmers_only(0.5);
/// `fish.anal`.
pub const FISH_ANAL: GeneSpec = swimmers_only(0.0);
/// `fish.anal_size`.
pub const FISH_ANAL_SIZE: GeneSpec = swimmers_only(0.5);
/// `fish.pelvic`.
pub const FISH_PELVIC: GeneSpec = swimmers_only(0.0);
/// `fish.pelvic_size`.
pub const FISH_PELVIC_SIZE: GeneSpec = swimmers_only(0.5);
/// `fish.sword`; a deep profile's is scaled by [`crate::fish::SWORD_FROM`], below the
/// threshold of a sword.
pub const FISH_SWORD: GeneSpec = swimmers_only(0.0);
/// `fish.sword_length`.
pub const FISH_SWORD_LENGTH: GeneSpec = swimmers_only(0.5);

// ---- Legs ([`crate::limb_genes::LegGenes`]: walkers' standing legs, flyers' hanging ones). ----

/// `legs.reach`.
pub const LEG_REACH: GeneSpec = GeneSpec::new((0.6, 0.95), Sample::Range(0.72, 0.92));
/// `legs.upper`.
pub const LEG_UPPER: GeneSpec = GeneSpec::new((0.3, 0.7), Sample::Range(0.4, 0.6));
/// `legs.thickness`.
pub const LEG_THICKNESS: GeneSpec = GeneSpec::new((0.5, 1.6), Sample::Range(0.7, 1.4));
/// `legs.foot`.
pub const LEG_FOOT: GeneSpec = GeneSpec::new((0.5, 1.6), Sample::Range(0.8, 1.3));
/// `legs.splay`.
pub const LEG_SPLAY: GeneSpec = GeneSpec::new((0.0, 0.5), Sample::Range(0.05, 0.3));
/// A plantigrade leg's `legs.digitigrade`.
pub const PLANTIGRADE: f32 = 0.0;
/// A digitigrade walker's `legs.digitigrade`, uniformly.
pub const DIGITIGRADE_HEIGHT: (f32, f32) = (0.12, 0.24);
/// Share of walkers with forward knees that stand digitigrade (a third of walkers have such
/// knees: a fifth of all walkers).
pub const DIGITIGRADE_ODDS: f32 = 0.6;
/// `legs.digitigrade`: walkers with forward knees stand digitigrade with
/// [`DIGITIGRADE_ODDS`], the other walkers and every flyer plantigrade.
pub const LEG_DIGITIGRADE: GeneSpec = GeneSpec::per_kind(
    (0.0, 0.3),
    Sample::Either(PLANTIGRADE, DIGITIGRADE_HEIGHT),
    Sample::Fixed(PLANTIGRADE),
    Sample::Fixed(PLANTIGRADE),
);

// ---- A walker's arms. ----

/// `limbs.walking.arms`.
pub const ARMS: GeneSpec = UNIT_GENE;
/// `limbs.walking.arm_length`.
pub const ARM_LENGTH: GeneSpec = GeneSpec::new((0.3, 1.0), Sample::Range(0.45, 0.8));

// ---- A flyer's wings and legs. ----

/// Each of `limbs.flying.wing_scale`.
pub const WING_SCALE: GeneSpec = GeneSpec::new((0.5, 2.0), Sample::Range(0.75, 1.4));
/// `limbs.flying.wing_bone`.
pub const WING_BONE: GeneSpec = UNIT_GENE;
/// `limbs.flying.leg_pairs`.
pub const LEG_PAIRS: IntSpec<u8> = IntSpec { accept: (1, 8), sample: (1, 8) };
/// `limbs.flying.packed_bone`.
pub const PACKED_BONE: GeneSpec = UNIT_GENE;
/// `limbs.flying.leg_scale`.
pub const LEG_SCALE: GeneSpec = UNIT_GENE;

// ---- A swimmer's fins. ----

/// How many dorsal fins (the range table's `limbs.swimming.dorsal` count row).
pub const DORSAL_FINS: IntSpec<usize> = IntSpec { accept: (0, 3), sample: (0, 3) };
/// How many pectoral fin pairs (`limbs.swimming.pectoral`).
pub const PECTORAL_FINS: IntSpec<usize> = IntSpec { accept: (0, 3), sample: (0, 3) };
/// A dorsal or pectoral fin's `bone`.
pub const FIN_BONE: GeneSpec = UNIT_GENE;
/// The tail fin's `bone`, which nothing reads: always 0.
pub const TAIL_FIN_BONE: GeneSpec = GeneSpec::new(UNIT, Sample::Fixed(0.0));
/// Each of a fin's `scale`.
pub const FIN_SCALE: GeneSpec = GeneSpec::new((0.5, 2.0), Sample::Range(0.7, 1.4));
