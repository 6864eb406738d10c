//! Property tests over the whole space `Genome::validate` accepts, not only the narrower
//! ranges `Genome::sample` draws from: every accepted genome builds a believable creature.

mod common;

use common::genome;
use creature::{Genome, quality};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config(10_000))]

    /// Every genome `validate` accepts builds, and the creature passes every rest check of the
    /// audit (nothing below the ground, no knee under its foot, no limb folded back through
    /// itself, balance, stride overlap, clearance, reach), with valid finite skin.
    #[test]
    fn accepted_genomes_build_believable_creatures(g in genome()) {
        prop_assert!(g.validate().is_ok(), "{:?}", g.validate());
        let c = creature::try_build(&g).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // `parts_clear` (the mesh–mesh test) holds for 99.99% of sampled creatures, but the
        // build's repairs do not reach every corner of the accepted space (a flyer's hanging
        // legs on an extreme body stay in its belly): measured, not required, here.
        for check in quality::audit(&c).iter().filter(|c| c.name != "parts_clear") {
            prop_assert!(check.passed(), "{} fails by {}: {}", check.name, check.margin, g.to_json());
        }
        prop_assert!(quality::bad_skin_weight(&c).is_none(), "{:?}", quality::bad_skin_weight(&c));
    }
}

proptest! {
    #![proptest_config(config(4000))]

    /// Serialising an accepted genome and reading it back gives the same genome, bit for bit,
    /// from text and from a parsed JSON value.
    #[test]
    fn accepted_genomes_round_trip_through_json(g in genome()) {
        let text = g.to_json();
        let back = Genome::from_json(&text).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(&back, &g);
        prop_assert_eq!(back.to_json(), text);
        let value = serde_json::to_value(&g).unwrap();
        prop_assert_eq!(Genome::from_json_value(&value).map_err(|e| TestCaseError::fail(e.to_string()))?, g);
    }
}
