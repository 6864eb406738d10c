//! Limb genes: the part of the [`crate::Genome`] that plans legs, arms, wings and fins
//! (thesis 4.2). Where a rule picks among candidates that exist only once the body is built
//! ("a random bone in the front half"), a gene in `[0, 1)` selects among them.

use rand::Rng;
use serde::{Deserialize, Serialize};

pub use crate::gene_spec::DIGITIGRADE_ODDS;
use crate::gene_spec::{self as spec, GeneSpec, PLANTIGRADE};
use crate::kind::Kind;

/// Which way a knee bends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Knee {
    /// Towards `+z`, like a human knee.
    Forward,
    /// Towards `-z`, like a bird's ankle or a dog's hind leg.
    Backward,
    /// Outwards, like an insect or a lizard.
    Sideways,
}

/// Shape of a two-bone leg or arm.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegGenes {
    /// Knee direction, chosen once per creature.
    pub knee: Knee,
    /// Rest distance hip to foot as a fraction of the leg's full length, in `[0.6, 0.95]`.
    pub reach: f32,
    /// Upper bone's share of the leg length, in `[0.3, 0.7]`. Where the reach leaves the knee
    /// no room (a long upper bone and a short reach would put the knee past the foot, under
    /// the ground), the build moves the share towards 0.5 just enough; see
    /// [`crate::attach::unfolded_share`].
    pub upper: f32,
    /// Thickness relative to the default, in `[0.5, 1.6]`.
    pub thickness: f32,
    /// Foot footprint relative to the default, in `[0.5, 1.6]`.
    pub foot: f32,
    /// Sideways offset of the foot from under the hip, per unit of hip height, in `[0, 0.5]`.
    pub splay: f32,
    /// How high the hock stands, as a share of the hip's height, in `[0, 0.3]`: 0 is
    /// plantigrade (the ankle right over its foot pad, as a bear's or a human's), above it
    /// digitigrade (the ankle raised on a long metatarsus sloping down to the toes, as a dog's
    /// or a horse's). Walkers' standing legs with forward knees only: a backward knee is
    /// already the hock of a bird's or a dog's hind leg, and sideways knees sprawl. Genomes
    /// written before it read as 0.
    #[serde(default)]
    pub digitigrade: f32,
}

/// Limb plan of a walker.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkGenes {
    /// Legs.
    pub legs: LegGenes,
    /// Roll for arms in `[0, 1)`: arms are added when it is below the room-based chance.
    pub arms: f32,
    /// Arm length relative to the arm socket's height above the ground, in `[0.3, 1]`.
    pub arm_length: f32,
}

/// Wing style of a flyer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WingStyle {
    /// Buzzing, rigid, broad rounded wings on the back.
    Butterfly,
    /// Buzzing, rigid, narrow swept wings on the back.
    Fly,
    /// Flapping, four-boned bird wings on the sides of the middle bone.
    Bird,
}

impl WingStyle {
    /// Whether the wings buzz (rigid, fast) rather than flap.
    #[must_use]
    pub fn buzzing(self) -> bool {
        !matches!(self, WingStyle::Bird)
    }
}

/// Limb plan of a flyer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlyGenes {
    /// Wing style.
    pub wing: WingStyle,
    /// Wing scale along span, thickness and chord, each in `[0.5, 2]`; bird wings use the
    /// first for a uniform scale.
    pub wing_scale: [f32; 3],
    /// Selects the front-half bone whose top socket carries buzzing wings, in `[0, 1)`.
    pub wing_bone: f32,
    /// Pairs of hanging legs, `1..=8`.
    pub leg_pairs: u8,
    /// Whether legs are packed closely from a front-half bone rather than spread evenly.
    pub packed: bool,
    /// Selects the front-half bone where packed legs start, in `[0, 1)`.
    pub packed_bone: f32,
    /// Leg size within the range the pair count allows, in `[0, 1]`.
    pub leg_scale: f32,
    /// Leg shape.
    pub legs: LegGenes,
}

/// Dorsal fin style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DorsalStyle {
    /// A tall, swept-back triangle.
    Shark,
    /// A long, low, rounded sail.
    Sail,
}

/// Pectoral fin style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PectoralStyle {
    /// A narrow swept blade.
    Blade,
    /// A broad rounded paddle.
    Paddle,
}

/// Tail (caudal) fin style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TailStyle {
    /// Two lobes, up and down (herring, trout).
    Forked,
    /// One rounded fan (goby, grouper).
    Fan,
    /// A tall, thin crescent (tuna, swordfish).
    Lunate,
    /// A square-cut edge (carp, salmon parr).
    Truncate,
    /// A long point, continuing the body (eel, lungfish).
    Pointed,
}

impl TailStyle {
    /// Whether the fin has two high-aspect lobes, as fast cruisers' do (it lets a stout body
    /// swim thunniform, [`crate::anim::swim::SwimRig::mode_for`]).
    #[must_use]
    pub fn forked(self) -> bool {
        matches!(self, TailStyle::Forked | TailStyle::Lunate)
    }
}

/// One fin (or pair of fins).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fin<S> {
    /// Style.
    pub style: S,
    /// Selects among the free bones, in `[0, 1)` (unused by the tail fin).
    pub bone: f32,
    /// Scale along span, thickness and chord, each in `[0.5, 2]`.
    pub scale: [f32; 3],
}

/// Limb plan of a swimmer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwimGenes {
    /// Dorsal fins, at most 3.
    pub dorsal: Vec<Fin<DorsalStyle>>,
    /// Pectoral fin pairs, at most 3.
    pub pectoral: Vec<Fin<PectoralStyle>>,
    /// The tail fin.
    pub tail: Fin<TailStyle>,
}

/// The limb plan, one variant per kind.
///
/// In JSON an object with exactly one key, the kind's name: `{"walking": {...}}`. Reading
/// refuses a second key (an unknown one, or a second plan) by name, where serde's derived
/// enum reader would only say "expected value".
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Limbs {
    /// Legs and arms.
    Walking(WalkGenes),
    /// Wings and hanging legs.
    Flying(FlyGenes),
    /// Fins.
    Swimming(SwimGenes),
}

/// The names of the plans, as JSON keys.
const PLAN_NAMES: &[&str] = &["walking", "flying", "swimming"];

impl<'de> Deserialize<'de> for Limbs {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(LimbsVisitor)
    }
}

struct LimbsVisitor;

impl<'de> serde::de::Visitor<'de> for LimbsVisitor {
    type Value = Limbs;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("an object with one key, `walking`, `flying` or `swimming`")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Limbs, A::Error> {
        use serde::de::Error;
        let Some(key) = map.next_key::<PlanKey>()? else {
            return Err(A::Error::invalid_length(0, &self));
        };
        let limbs = match key {
            PlanKey::Walking => Limbs::Walking(map.next_value()?),
            PlanKey::Flying => Limbs::Flying(map.next_value()?),
            PlanKey::Swimming => Limbs::Swimming(map.next_value()?),
        };
        // A second key: name it.
        if let Some(extra) = map.next_key::<String>()? {
            if PLAN_NAMES.contains(&extra.as_str()) {
                return Err(A::Error::custom(format!(
                    "a second limb plan `{extra}`; keep only the one that matches `kind`"
                )));
            }
            return Err(A::Error::unknown_field(&extra, &[]));
        }
        Ok(limbs)
    }
}

/// The key of a limb plan.
enum PlanKey {
    Walking,
    Flying,
    Swimming,
}

impl<'de> Deserialize<'de> for PlanKey {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let name = String::deserialize(deserializer)?;
        match name.as_str() {
            "walking" => Ok(PlanKey::Walking),
            "flying" => Ok(PlanKey::Flying),
            "swimming" => Ok(PlanKey::Swimming),
            other => Err(serde::de::Error::unknown_field(other, PLAN_NAMES)),
        }
    }
}

/// Most dorsal fins.
pub const MAX_DORSAL: usize = spec::DORSAL_FINS.accept.1;
/// Most pectoral fin pairs.
pub const MAX_PECTORAL: usize = spec::PECTORAL_FINS.accept.1;

fn scale3(rng: &mut impl Rng, kind: Kind, gene: &GeneSpec) -> [f32; 3] {
    [gene.draw(kind, rng), gene.draw(kind, rng), gene.draw(kind, rng)]
}

fn sample_legs(kind: Kind, rng: &mut impl Rng) -> LegGenes {
    let knee = match rng.random_range(0..3) {
        0 => Knee::Forward,
        1 => Knee::Backward,
        _ => Knee::Sideways,
    };
    LegGenes {
        knee,
        reach: spec::LEG_REACH.draw(kind, rng),
        upper: spec::LEG_UPPER.draw(kind, rng),
        thickness: spec::LEG_THICKNESS.draw(kind, rng),
        foot: spec::LEG_FOOT.draw(kind, rng),
        splay: spec::LEG_SPLAY.draw(kind, rng),
        // Drawn later, from a stream of its own ([`sample_digitigrade`]).
        digitigrade: PLANTIGRADE,
    }
}

/// A walker's [`LegGenes::digitigrade`]: [`PLANTIGRADE`] for most, in
/// [`spec::DIGITIGRADE_HEIGHT`] for [`DIGITIGRADE_ODDS`] of them (the caller keeps
/// [`PLANTIGRADE`] for other knees than forward ones).
pub fn sample_digitigrade(rng: &mut impl Rng) -> f32 {
    let (roll, height) = (rng.random::<f32>(), spec::uniform(spec::DIGITIGRADE_HEIGHT, rng));
    if roll < DIGITIGRADE_ODDS { height } else { PLANTIGRADE }
}

impl Limbs {
    /// Draws a limb plan for `kind`.
    pub fn sample(kind: Kind, rng: &mut impl Rng) -> Limbs {
        match kind {
            Kind::Walking => Limbs::Walking(WalkGenes {
                legs: sample_legs(kind, rng),
                arms: spec::ARMS.draw(kind, rng),
                arm_length: spec::ARM_LENGTH.draw(kind, rng),
            }),
            Kind::Flying => {
                let wing = match rng.random_range(0..3) {
                    0 => WingStyle::Butterfly,
                    1 => WingStyle::Fly,
                    _ => WingStyle::Bird,
                };
                Limbs::Flying(FlyGenes {
                    wing,
                    wing_scale: scale3(rng, kind, &spec::WING_SCALE),
                    wing_bone: spec::WING_BONE.draw(kind, rng),
                    leg_pairs: spec::LEG_PAIRS.draw(rng),
                    packed: rng.random::<bool>(),
                    packed_bone: spec::PACKED_BONE.draw(kind, rng),
                    leg_scale: spec::LEG_SCALE.draw(kind, rng),
                    legs: sample_legs(kind, rng),
                })
            }
            Kind::Swimming => {
                let dorsal = (0..spec::DORSAL_FINS.draw(rng))
                    .map(|_| Fin {
                        style: if rng.random::<bool>() { DorsalStyle::Shark } else { DorsalStyle::Sail },
                        bone: spec::FIN_BONE.draw(kind, rng),
                        scale: scale3(rng, kind, &spec::FIN_SCALE),
                    })
                    .collect();
                let pectoral = (0..spec::PECTORAL_FINS.draw(rng))
                    .map(|_| Fin {
                        style: if rng.random::<bool>() { PectoralStyle::Blade } else { PectoralStyle::Paddle },
                        bone: spec::FIN_BONE.draw(kind, rng),
                        scale: scale3(rng, kind, &spec::FIN_SCALE),
                    })
                    .collect();
                let tail = Fin {
                    style: if rng.random::<bool>() { TailStyle::Forked } else { TailStyle::Fan },
                    bone: spec::TAIL_FIN_BONE.draw(kind, rng),
                    scale: scale3(rng, kind, &spec::FIN_SCALE),
                };
                Limbs::Swimming(SwimGenes { dorsal, pectoral, tail })
            }
        }
    }

    /// The kind this plan is for.
    #[must_use]
    pub fn kind(&self) -> Kind {
        match self {
            Limbs::Walking(_) => Kind::Walking,
            Limbs::Flying(_) => Kind::Flying,
            Limbs::Swimming(_) => Kind::Swimming,
        }
    }
}
