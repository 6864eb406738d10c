//! [`Kind`]: how a creature moves. Its own module, below everything that reads it (the genome,
//! the limb plan, the gene specs), so none of those need to import one another for it.

use serde::{Deserialize, Serialize};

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

    /// The salt that keeps the kinds' random streams apart ([`crate::Genome::sample`]).
    pub(crate) fn salt(self) -> u64 {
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
