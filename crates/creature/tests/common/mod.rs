//! Strategies over the whole space `Genome::validate` accepts, shared by the property tests.

#![allow(dead_code)]

use creature::accessories::{AccessoryGenes, BackStyle, FootStyle, ManeStyle, TailTip};
use creature::fish::{FishGenes, Profile};
use creature::genome::GaitGenes;
use creature::limb_genes::{
    DorsalStyle, Fin, FlyGenes, Knee, LegGenes, PectoralStyle, SwimGenes, TailStyle, WalkGenes, WingStyle,
};
use creature::{BaseBody, Genome, HeadGenes, Kind, Limbs, PaintGenes, Palette};
use proptest::prelude::*;
use proptest::sample::select;

/// A number in `[lo, hi]`, with the two ends drawn often: the corners are where builds break.
pub fn gene(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    // Between the ends (which have their own weight), a millionth-step grid: proptest 1.12's
    // float sampler trips its own debug assertion on some draws (`self.low - result <
    // initial.step`), so floats are drawn here from integers.
    prop_oneof![1 => Just(lo), 1 => Just(hi), 6 => (0u32..=1_000_000).prop_map(move |k| lo + (hi - lo) * (k as f32 * 1e-6))]
}

pub fn gene3(lo: f32, hi: f32) -> impl Strategy<Value = [f32; 3]> {
    [gene(lo, hi), gene(lo, hi), gene(lo, hi)]
}

/// Blend weights: a uniform point of the simplex (two cuts of `[0, 1]`), corners included.
fn weights() -> impl Strategy<Value = [f32; 3]> {
    (gene(0.0, 1.0), gene(0.0, 1.0)).prop_map(|(x, y)| {
        let (a, b) = if x <= y { (x, y) } else { (y, x) };
        [a, b - a, 1.0 - b]
    })
}

fn bodies() -> impl Strategy<Value = [BaseBody; 3]> {
    proptest::sample::subsequence(BaseBody::ALL.to_vec(), 3).prop_shuffle().prop_map(|v| [v[0], v[1], v[2]])
}

fn legs() -> impl Strategy<Value = LegGenes> {
    (
        select(vec![Knee::Forward, Knee::Backward, Knee::Sideways]),
        gene(0.6, 0.95),
        gene(0.3, 0.7),
        gene(0.5, 1.6),
        gene(0.5, 1.6),
        gene(0.0, 0.5),
        gene(0.0, 0.3),
    )
        .prop_map(|(knee, reach, upper, thickness, foot, splay, digitigrade)| LegGenes {
            knee,
            reach,
            upper,
            thickness,
            foot,
            splay,
            digitigrade,
        })
}

fn fin<S: Clone + std::fmt::Debug + 'static>(styles: Vec<S>) -> impl Strategy<Value = Fin<S>> {
    (select(styles), gene(0.0, 1.0), gene3(0.5, 2.0)).prop_map(|(style, bone, scale)| Fin { style, bone, scale })
}

/// A limb plan of `kind`, every gene over its accepted range.
pub fn limbs(kind: Kind) -> BoxedStrategy<Limbs> {
    match kind {
        Kind::Walking => (legs(), gene(0.0, 1.0), gene(0.3, 1.0))
            .prop_map(|(legs, arms, arm_length)| Limbs::Walking(WalkGenes { legs, arms, arm_length }))
            .boxed(),
        Kind::Flying => (
            select(vec![WingStyle::Butterfly, WingStyle::Fly, WingStyle::Bird]),
            gene3(0.5, 2.0),
            gene(0.0, 1.0),
            1..=8u8,
            any::<bool>(),
            gene(0.0, 1.0),
            gene(0.0, 1.0),
            legs(),
        )
            .prop_map(|(wing, wing_scale, wing_bone, leg_pairs, packed, packed_bone, leg_scale, legs)| {
                Limbs::Flying(FlyGenes { wing, wing_scale, wing_bone, leg_pairs, packed, packed_bone, leg_scale, legs })
            })
            .boxed(),
        Kind::Swimming => (
            proptest::collection::vec(fin(vec![DorsalStyle::Shark, DorsalStyle::Sail]), 0..=3),
            proptest::collection::vec(fin(vec![PectoralStyle::Blade, PectoralStyle::Paddle]), 0..=3),
            fin(vec![TailStyle::Forked, TailStyle::Fan, TailStyle::Lunate, TailStyle::Truncate, TailStyle::Pointed]),
        )
            .prop_map(|(dorsal, pectoral, tail)| Limbs::Swimming(SwimGenes { dorsal, pectoral, tail }))
            .boxed(),
    }
}

/// Head genes, every one over its accepted range.
fn head() -> BoxedStrategy<HeadGenes> {
    (proptest::array::uniform14(gene(0.0, 1.0)), gene3(0.0, 1.0), gene3(0.0, 1.0), gene3(0.0, 1.0))
        .prop_map(|(u, eye, pupil, keratin)| HeadGenes {
            snout: u[0],
            taper: u[1],
            jaw: u[2],
            dome: u[3],
            eye_size: u[4],
            eye_front: u[5],
            ears: u[6],
            ear_size: u[7],
            horns: u[8],
            horn_length: u[9],
            horn_curve: u[10],
            horn_twist: u[11],
            antennae: u[12],
            crest: u[13],
            eye,
            pupil,
            keratin,
        })
        .boxed()
}

/// Accessory genes, every one over its accepted range (whatever the kind).
fn accessories() -> BoxedStrategy<AccessoryGenes> {
    (
        select(vec![BackStyle::None, BackStyle::Plates, BackStyle::Spines, BackStyle::Sail, BackStyle::Shell]),
        gene3(0.0, 1.0),
        select(vec![TailTip::None, TailTip::Club, TailTip::Tuft]),
        gene3(0.0, 1.0),
        select(vec![FootStyle::Pad, FootStyle::Toes, FootStyle::Claws, FootStyle::Hooves, FootStyle::Paws]),
        select(vec![ManeStyle::None, ManeStyle::Crest, ManeStyle::Flowing]),
        gene(0.0, 1.0),
    )
        .prop_map(
            |(
                back,
                [back_size, back_count, back_extent],
                tail,
                [tail_size, tint, toe_length],
                feet,
                mane,
                mane_size,
            )| {
                AccessoryGenes {
                    back,
                    back_size,
                    back_count,
                    back_extent,
                    tail,
                    tail_size,
                    tint,
                    feet,
                    toe_length,
                    mane,
                    mane_size,
                }
            },
        )
        .boxed()
}

/// Fish genes, every one over its accepted range (whatever the kind).
fn fish() -> BoxedStrategy<FishGenes> {
    (select(vec![Profile::Fusiform, Profile::Deep, Profile::Slender]), proptest::array::uniform9(gene(0.0, 1.0)))
        .prop_map(|(profile, u)| FishGenes {
            profile,
            profile_amount: u[0],
            ridge: u[1],
            ridge_height: u[2],
            anal: u[3],
            anal_size: u[4],
            pelvic: u[5],
            pelvic_size: u[6],
            sword: u[7],
            sword_length: u[8],
        })
        .boxed()
}

/// A genome of `kind` drawn from the whole accepted space.
pub fn genome_of(kind: Kind) -> BoxedStrategy<Genome> {
    let body = (
        any::<Option<u64>>(),
        bodies(),
        weights(),
        proptest::array::uniform11(gene(0.3, 2.0)),
        proptest::array::uniform11(gene(0.3, 2.0)),
        proptest::array::uniform10(gene(0.3, 2.0)),
    );
    // Boxed in parts: one unboxed tuple of every gene's strategy overflows the test thread's
    // stack.
    let body = body.boxed();
    let rest = (
        (gene(0.0, 1.0), gene(-1.0, 1.0), gene(-1.0, 1.0), gene(0.6, 1.6), gene(0.5, 2.0), gene(0.5, 2.0)),
        (gene3(0.0, 1.0), gene3(0.0, 1.0), gene3(0.0, 1.0), 0..=8u8),
        limbs(kind),
        (gene(0.0, 1.0), gene(0.0, 1.0), gene(0.0, 1.0)),
        head(),
        (gene(0.0, 1.0), gene(0.0, 1.0), gene(0.0, 1.0), gene(0.0, 1.0), gene(0.0, 1.0)),
        accessories(),
        fish(),
    )
        .boxed();
    (body, rest)
        .prop_map(
            move |(
                (seed, bodies, weights, ffd_x, ffd_y, ffd_z),
                (
                    (ride_height, neck_bend, tail_bend, head_size, scale, speed_factor),
                    (back, belly, accent, stripes),
                    limbs,
                    (hop, bound, lead),
                    head,
                    (countershade, spots, bands, mottle, offset),
                    accessories,
                    fish,
                ),
            )| Genome {
                version: creature::genome::GENOME_VERSION,
                kind,
                seed,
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
                gait: GaitGenes { hop, bound, lead },
                head,
                paint: PaintGenes { countershade, spots, bands, mottle, offset },
                accessories,
                fish,
            },
        )
        .boxed()
}

/// A genome of any kind from the whole accepted space.
pub fn genome() -> impl Strategy<Value = Genome> {
    prop_oneof![genome_of(Kind::Walking), genome_of(Kind::Flying), genome_of(Kind::Swimming)]
}
