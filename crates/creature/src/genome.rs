//! [`Kind`], [`Genome`]: every decision the generator makes, as plain serde data.
//!
//! [`Genome::sample`] is the only place in the crate where randomness is used. Everything
//! downstream ([`crate::build`]) is a pure function of the genome, so a genome saved as JSON
//! regenerates the same creature, byte for byte, and can be edited by hand.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::{Deserialize, Serialize};

use crate::body::BaseBody;
use crate::limb_genes::Limbs;

/// The version of the genome format written by this crate. A genome with another version
/// is rejected by [`Genome::validate`].
pub const GENOME_VERSION: u32 = 1;

/// Number of slices of the free-form-deformation lattice along the body (its `z` axis).
pub const FFD_SLICES: usize = 11;

/// How a creature moves; decides its limbs, rig root and animation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Walks on legs (thesis 4.2.3): rig rooted at the body centre, bent neck and tail.
    Walking,
    /// Flies with wings (thesis 4.2.1): rig rooted at the body centre, bent neck and tail.
    Flying,
    /// Swims with fins (thesis 4.2.2): rig rooted at the head, one chain to the tail, flatter sides.
    Swimming,
}

impl Kind {
    /// All kinds, in a fixed order.
    pub const ALL: [Kind; 3] = [Kind::Walking, Kind::Flying, Kind::Swimming];

    /// The lowercase name used in JSON and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Kind::Walking => "walking",
            Kind::Flying => "flying",
            Kind::Swimming => "swimming",
        }
    }

    /// Whether the rig is rooted at the centre with chains to head and tail and gets a spine
    /// bend and a spherical head (walkers and flyers), rather than rooted at the head (swimmers).
    #[must_use]
    pub fn centre_rooted(self) -> bool {
        !matches!(self, Kind::Swimming)
    }

    fn salt(self) -> u64 {
        match self {
            Kind::Walking => 0x5741_4c4b,
            Kind::Flying => 0x464c_5949,
            Kind::Swimming => 0x5357_494d,
        }
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Kind {
    type Err = GenomeError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "walking" | "walker" | "walk" => Ok(Kind::Walking),
            "flying" | "flyer" | "fly" => Ok(Kind::Flying),
            "swimming" | "swimmer" | "swim" => Ok(Kind::Swimming),
            _ => Err(GenomeError::UnknownKind(s.to_owned())),
        }
    }
}

/// The creature's three colours, linear RGB, each channel in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Palette {
    /// Colour of the back and sides.
    pub back: [f32; 3],
    /// Colour of the belly, blended in towards the underside.
    pub belly: [f32; 3],
    /// Colour of the stripes and the head's markings.
    pub accent: [f32; 3],
}

/// Gait genes, each in `[0, 1]` (see [`crate::anim::gait`]). Older genomes without them read
/// as [`GaitGenes::default`]: a biped that walks, a quadruped that gallops leading left.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitGenes {
    /// Bipeds hop, kangaroo style, below [`crate::anim::gait::HOP_SHARE`].
    pub hop: f32,
    /// Quadrupeds bound rather than gallop above 0.5.
    pub bound: f32,
    /// Leading leg of gallops and bounds: left below 0.5.
    pub lead: f32,
}

impl Default for GaitGenes {
    fn default() -> Self {
        GaitGenes { hop: 0.5, bound: 0.25, lead: 0.25 }
    }
}

/// Every decision of the generator for one creature. Plain data: edit it, save it as JSON,
/// breed it; [`crate::build`] turns it into a [`crate::Creature`].
///
/// Ranges are checked by [`Genome::validate`]; [`Genome::sample`] draws from narrower,
/// per-kind ranges inside them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Genome {
    /// Format version; must be [`GENOME_VERSION`].
    pub version: u32,
    /// How the creature moves.
    pub kind: Kind,
    /// The seed this genome was sampled from, if any (provenance only; [`crate::build`] ignores it).
    #[serde(default)]
    pub seed: Option<u64>,
    /// The three base bodies that are blended (thesis 4.1.1); must be distinct.
    pub bodies: [BaseBody; 3],
    /// Blend weights of `bodies`, each in `[0, 1]`, summing to 1.
    pub weights: [f32; 3],
    /// Sideways (x) scale of each lattice slice, tail to head, in `[0.3, 2]`.
    pub ffd_x: [f32; FFD_SLICES],
    /// Vertical (y) scale of each lattice slice, tail to head, in `[0.3, 2]`.
    pub ffd_y: [f32; FFD_SLICES],
    /// Spacing of consecutive lattice slices along z, relative to the rest spacing, in
    /// `[0.3, 2]`; slices are placed by accumulating these, so they never cross.
    pub ffd_z: [f32; FFD_SLICES - 1],
    /// Gap between belly and ground, as a fraction of the kind's range, in `[0, 1]`.
    pub ride_height: f32,
    /// Bend of each neck bone as a fraction of the per-bone limit (200° / bone count), in
    /// `[-1, 1]`; positive lifts the head.
    pub neck_bend: f32,
    /// Bend of each tail bone as a fraction of the per-bone limit, in `[-1, 1]`; positive lifts the tail.
    pub tail_bend: f32,
    /// Head radius relative to the neck's half-width at the second neck bone, in `[0.6, 1.6]`.
    pub head_size: f32,
    /// Uniform scale of the whole creature, in `[0.5, 2]`.
    pub scale: f32,
    /// Random factor on the scale-derived speed, in `[0.5, 2]`.
    pub speed_factor: f32,
    /// Colours.
    pub palette: Palette,
    /// Number of accent stripes across the back, in `0..=8`.
    pub stripes: u8,
    /// The limb plan; its variant must match `kind`.
    pub limbs: Limbs,
    /// How it walks, for walkers (ignored by other kinds).
    #[serde(default)]
    pub gait: GaitGenes,
}

/// A gene out of range, or an input that cannot be read as a genome.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenomeError {
    /// A number outside its allowed range.
    #[error("genome field `{field}` is {value}, allowed range is {range}")]
    OutOfRange {
        /// The field's path, e.g. `ffd_x[3]`.
        field: String,
        /// The offending value.
        value: String,
        /// The allowed range, e.g. `[0.3, 2]`.
        range: String,
    },
    /// The three base bodies must differ.
    #[error("genome field `bodies` names `{0}` twice; the three base bodies must differ")]
    DuplicateBody(String),
    /// The genome format version is not the one this crate reads.
    #[error("genome field `version` is {0}, this build reads version {GENOME_VERSION}")]
    Version(u32),
    /// A kind name that is not walking, flying or swimming.
    #[error("unknown kind `{0}`; expected walking, flying or swimming")]
    UnknownKind(String),
    /// JSON that does not parse as a genome.
    #[error("genome JSON is invalid: {0}")]
    Json(String),
}

pub(crate) fn check(field: &str, value: f32, lo: f32, hi: f32) -> Result<(), GenomeError> {
    // `contains` is false for NaN, so NaN is rejected too.
    if (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(GenomeError::OutOfRange {
            field: field.to_owned(),
            value: value.to_string(),
            range: format!("[{lo}, {hi}]"),
        })
    }
}

/// Range within which the FFD slice genes are accepted.
pub const FFD_RANGE: (f32, f32) = (0.3, 2.0);

/// Per-kind ranges that [`Genome::sample`] draws from.
struct SampleRanges {
    ffd_x: (f32, f32),
    ffd_y: (f32, f32),
    ffd_z: (f32, f32),
}

fn sample_ranges(kind: Kind) -> SampleRanges {
    match kind {
        Kind::Walking | Kind::Flying => SampleRanges { ffd_x: (0.65, 1.45), ffd_y: (0.65, 1.45), ffd_z: (0.7, 1.45) },
        // Fish are flatter and taller than land animals (thesis 4.1.2): narrower x, taller y,
        // shorter z ranges.
        Kind::Swimming => SampleRanges { ffd_x: (0.45, 0.9), ffd_y: (0.95, 1.75), ffd_z: (0.65, 1.2) },
    }
}

fn hsv(h: f32, s: f32, v: f32) -> [f32; 3] {
    let h6 = (h.rem_euclid(1.0)) * 6.0;
    let c = v * s;
    let x = c * (1.0 - (h6 % 2.0 - 1.0).abs());
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [(r + m).clamp(0.0, 1.0), (g + m).clamp(0.0, 1.0), (b + m).clamp(0.0, 1.0)]
}

impl Genome {
    /// Draws a genome for `kind` from `seed`. The same kind and seed always give the same genome
    /// (PCG-64 MCG from `rand_pcg`, independent of platform); different kinds with the same seed
    /// give unrelated genomes.
    #[must_use]
    pub fn sample(kind: Kind, seed: u64) -> Genome {
        let mut rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(32));
        let r = sample_ranges(kind);

        // Three distinct base bodies (partial Fisher–Yates), random weights normalised to 1.
        let mut pool = BaseBody::ALL;
        for i in 0..3 {
            let j = rng.random_range(i..pool.len());
            pool.swap(i, j);
        }
        let bodies = [pool[0], pool[1], pool[2]];
        let raw: [f32; 3] = std::array::from_fn(|_| 0.05 + rng.random::<f32>());
        let weights = normalise3(raw);

        let mut range = |(lo, hi): (f32, f32)| lo + (hi - lo) * rng.random::<f32>();
        let ffd_x = std::array::from_fn(|_| range(r.ffd_x));
        let ffd_y = std::array::from_fn(|_| range(r.ffd_y));
        let ffd_z = std::array::from_fn(|_| range(r.ffd_z));
        let ride_height = range((0.0, 1.0));
        let (neck_bend, tail_bend) =
            if kind.centre_rooted() { (range((-0.35, 1.0)), range((-1.0, 1.0))) } else { (0.0, 0.0) };
        let head_size = range((0.75, 1.2));
        let scale = range((0.5, 2.0));
        let speed_factor = range((0.7, 1.5));

        let hue = range((0.0, 1.0));
        let back = hsv(hue, range((0.35, 0.8)), range((0.35, 0.8)));
        let belly = hsv(hue + range((-0.08, 0.08)), range((0.1, 0.35)), range((0.75, 0.95)));
        let accent_hue = if range((0.0, 1.0)) < 0.5 { hue + 0.5 } else { hue + range((-0.15, 0.15)) };
        let accent = hsv(accent_hue, range((0.5, 0.9)), range((0.2, 0.9)));
        let stripes = rng.random_range(0..=8u8);
        let limbs = Limbs::sample(kind, &mut rng);
        // Gait genes come from a stream of their own, so adding them changed no other gene.
        let mut gait_rng = Pcg64Mcg::seed_from_u64(seed ^ kind.salt().rotate_left(17) ^ 0x6761_6974);
        let gait = GaitGenes { hop: gait_rng.random(), bound: gait_rng.random(), lead: gait_rng.random() };

        Genome {
            version: GENOME_VERSION,
            kind,
            seed: Some(seed),
            bodies,
            weights,
            ffd_x,
            ffd_y,
            ffd_z,
            ride_height,
            neck_bend,
            tail_bend,
            head_size,
            scale,
            speed_factor,
            palette: Palette { back, belly, accent },
            stripes,
            limbs,
            gait,
        }
    }

    /// Checks every gene against its allowed range; the error names the first field that is
    /// out of range and the range it must lie in.
    pub fn validate(&self) -> Result<(), GenomeError> {
        if self.version != GENOME_VERSION {
            return Err(GenomeError::Version(self.version));
        }
        for i in 0..3 {
            for j in i + 1..3 {
                if self.bodies[i] == self.bodies[j] {
                    return Err(GenomeError::DuplicateBody(self.bodies[i].name().to_owned()));
                }
            }
        }
        for (i, w) in self.weights.iter().enumerate() {
            check(&format!("weights[{i}]"), *w, 0.0, 1.0)?;
        }
        let sum: f32 = self.weights.iter().sum();
        if (sum - 1.0).abs() > 1e-3 {
            return Err(GenomeError::OutOfRange {
                field: "weights".into(),
                value: format!("summing to {sum}"),
                range: "a sum of 1 (within 0.001)".into(),
            });
        }
        let (lo, hi) = FFD_RANGE;
        for (name, genes) in [("ffd_x", &self.ffd_x[..]), ("ffd_y", &self.ffd_y[..]), ("ffd_z", &self.ffd_z[..])] {
            for (i, g) in genes.iter().enumerate() {
                check(&format!("{name}[{i}]"), *g, lo, hi)?;
            }
        }
        check("ride_height", self.ride_height, 0.0, 1.0)?;
        check("neck_bend", self.neck_bend, -1.0, 1.0)?;
        check("tail_bend", self.tail_bend, -1.0, 1.0)?;
        check("head_size", self.head_size, 0.6, 1.6)?;
        check("scale", self.scale, 0.5, 2.0)?;
        check("speed_factor", self.speed_factor, 0.5, 2.0)?;
        for (name, c) in [
            ("palette.back", self.palette.back),
            ("palette.belly", self.palette.belly),
            ("palette.accent", self.palette.accent),
        ] {
            for (i, v) in c.iter().enumerate() {
                check(&format!("{name}[{i}]"), *v, 0.0, 1.0)?;
            }
        }
        if self.stripes > 8 {
            return Err(GenomeError::OutOfRange {
                field: "stripes".into(),
                value: self.stripes.to_string(),
                range: "0..=8".into(),
            });
        }
        check("gait.hop", self.gait.hop, 0.0, 1.0)?;
        check("gait.bound", self.gait.bound, 0.0, 1.0)?;
        check("gait.lead", self.gait.lead, 0.0, 1.0)?;
        self.limbs.validate(self.kind)
    }

    /// The genome as pretty-printed JSON.
    #[must_use]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a genome always serialises")
    }

    /// Reads a genome from JSON and validates it.
    pub fn from_json(json: &str) -> Result<Genome, GenomeError> {
        let g: Genome = serde_json::from_str(json).map_err(|e| GenomeError::Json(e.to_string()))?;
        g.validate()?;
        Ok(g)
    }
}

fn normalise3(w: [f32; 3]) -> [f32; 3] {
    let sum = w[0] + w[1] + w[2];
    let a = w[0] / sum;
    let b = w[1] / sum;
    [a, b, (1.0 - a - b).max(0.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_is_deterministic_and_valid() {
        for kind in Kind::ALL {
            for seed in 0..200 {
                let a = Genome::sample(kind, seed);
                assert_eq!(a, Genome::sample(kind, seed));
                a.validate().unwrap_or_else(|e| panic!("{kind} seed {seed}: {e}"));
            }
        }
        assert_ne!(Genome::sample(Kind::Walking, 1), Genome::sample(Kind::Walking, 2));
    }

    #[test]
    fn blend_weights_sum_to_one() {
        for seed in 0..500 {
            let g = Genome::sample(Kind::Flying, seed);
            let sum: f32 = g.weights.iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "seed {seed}: sum {sum}");
            assert!(g.weights.iter().all(|w| *w > 0.0));
        }
    }

    #[test]
    fn json_round_trip_is_lossless() {
        for kind in Kind::ALL {
            for seed in [0, 1, 42, u64::MAX] {
                let g = Genome::sample(kind, seed);
                let back = Genome::from_json(&g.to_json()).unwrap();
                assert_eq!(g, back);
                // Bit-exact floats, not just approximately equal.
                assert_eq!(g.ffd_x.map(f32::to_bits), back.ffd_x.map(f32::to_bits));
                assert_eq!(g.to_json(), back.to_json());
            }
        }
    }

    #[test]
    fn validate_names_the_field_and_range() {
        let mut g = Genome::sample(Kind::Walking, 3);
        g.ffd_y[4] = 7.5;
        let e = g.validate().unwrap_err().to_string();
        assert!(e.contains("ffd_y[4]") && e.contains("7.5") && e.contains("[0.3, 2]"), "{e}");

        let mut g = Genome::sample(Kind::Walking, 3);
        g.scale = f32::NAN;
        assert!(g.validate().unwrap_err().to_string().contains("`scale`"));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.bodies[2] = g.bodies[0];
        assert!(matches!(g.validate(), Err(GenomeError::DuplicateBody(_))));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.weights = [0.5, 0.5, 0.5];
        assert!(g.validate().unwrap_err().to_string().contains("`weights`"));

        let mut g = Genome::sample(Kind::Walking, 3);
        g.stripes = 9;
        assert!(g.validate().unwrap_err().to_string().contains("`stripes`"));
    }

    #[test]
    fn bad_json_is_an_error_not_a_panic() {
        assert!(matches!(Genome::from_json("{"), Err(GenomeError::Json(_))));
        assert!(matches!(Genome::from_json("{\"kind\": \"walking\"}"), Err(GenomeError::Json(_))));
        let mut v: serde_json::Value = serde_json::from_str(&Genome::sample(Kind::Swimming, 1).to_json()).unwrap();
        v["kind"] = "crawling".into();
        assert!(matches!(Genome::from_json(&v.to_string()), Err(GenomeError::Json(_))));
    }

    #[test]
    fn gait_genes_default_for_older_files_and_are_checked() {
        let g = Genome::sample(Kind::Walking, 21);
        let mut v: serde_json::Value = serde_json::from_str(&g.to_json()).unwrap();
        v.as_object_mut().unwrap().remove("gait");
        let old = Genome::from_json(&v.to_string()).unwrap();
        assert_eq!(old.gait, GaitGenes::default());
        assert_eq!(Genome { gait: g.gait, ..old }, g, "nothing else differs");
        let mut bad = g.clone();
        bad.gait.hop = 1.5;
        assert!(bad.validate().unwrap_err().to_string().contains("`gait.hop`"));
        // The gait genes are drawn from their own stream: they vary over seeds.
        let hops: Vec<f32> = (0..50).map(|s| Genome::sample(Kind::Walking, s).gait.hop).collect();
        assert!(hops.iter().any(|&h| h < 0.3) && hops.iter().any(|&h| h > 0.7));
    }

    #[test]
    fn kind_parses_from_names() {
        for k in Kind::ALL {
            assert_eq!(k.name().parse::<Kind>().unwrap(), k);
        }
        assert!("rolling".parse::<Kind>().is_err());
    }
}
