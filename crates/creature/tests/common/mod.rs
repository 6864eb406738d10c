//! Strategies over the whole space `Genome::validate` accepts, shared by the property tests.

#![allow(dead_code)]

use creature::accessories::{AccessoryGenes, BackStyle, FootStyle, ManeStyle, TailTip};
use creature::fish::{FishGenes, Profile};
use creature::gene_spec::{self as spec, GeneSpec};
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

/// [`gene`] over the range `spec` accepts.
pub fn accepted(spec: &GeneSpec) -> impl Strategy<Value = f32> {
    gene(spec.accept.0, spec.accept.1)
}

/// [`gene3`] over the range `spec` accepts.
pub fn accepted3(spec: &GeneSpec) -> impl Strategy<Value = [f32; 3]> {
    gene3(spec.accept.0, spec.accept.1)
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
        accepted(&spec::LEG_REACH),
        accepted(&spec::LEG_UPPER),
        accepted(&spec::LEG_THICKNESS),
        accepted(&spec::LEG_FOOT),
        accepted(&spec::LEG_SPLAY),
        accepted(&spec::LEG_DIGITIGRADE),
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

fn fin<S: Clone + std::fmt::Debug + 'static>(styles: Vec<S>, bone: &GeneSpec) -> impl Strategy<Value = Fin<S>> {
    (select(styles), accepted(bone), accepted3(&spec::FIN_SCALE)).prop_map(|(style, bone, scale)| Fin {
        style,
        bone,
        scale,
    })
}

/// A limb plan of `kind`, every gene over its accepted range.
pub fn limbs(kind: Kind) -> BoxedStrategy<Limbs> {
    match kind {
        Kind::Walking => (legs(), accepted(&spec::ARMS), accepted(&spec::ARM_LENGTH))
            .prop_map(|(legs, arms, arm_length)| Limbs::Walking(WalkGenes { legs, arms, arm_length }))
            .boxed(),
        Kind::Flying => (
            select(vec![WingStyle::Butterfly, WingStyle::Fly, WingStyle::Bird]),
            accepted3(&spec::WING_SCALE),
            accepted(&spec::WING_BONE),
            spec::LEG_PAIRS.accept.0..=spec::LEG_PAIRS.accept.1,
            any::<bool>(),
            accepted(&spec::PACKED_BONE),
            accepted(&spec::LEG_SCALE),
            legs(),
        )
            .prop_map(|(wing, wing_scale, wing_bone, leg_pairs, packed, packed_bone, leg_scale, legs)| {
                Limbs::Flying(FlyGenes { wing, wing_scale, wing_bone, leg_pairs, packed, packed_bone, leg_scale, legs })
            })
            .boxed(),
        Kind::Swimming => (
            proptest::collection::vec(
                fin(vec![DorsalStyle::Shark, DorsalStyle::Sail], &spec::FIN_BONE),
                spec::DORSAL_FINS.accept.0..=spec::DORSAL_FINS.accept.1,
            ),
            proptest::collection::vec(
                fin(vec![PectoralStyle::Blade, PectoralStyle::Paddle], &spec::FIN_BONE),
                spec::PECTORAL_FINS.accept.0..=spec::PECTORAL_FINS.accept.1,
            ),
            fin(
                vec![TailStyle::Forked, TailStyle::Fan, TailStyle::Lunate, TailStyle::Truncate, TailStyle::Pointed],
                &spec::TAIL_FIN_BONE,
            ),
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
        proptest::array::uniform11(accepted(&spec::FFD_X)),
        proptest::array::uniform11(accepted(&spec::FFD_Y)),
        proptest::array::uniform10(accepted(&spec::FFD_Z)),
    );
    // Boxed in parts: one unboxed tuple of every gene's strategy overflows the test thread's
    // stack.
    let body = body.boxed();
    let rest = (
        (
            accepted(&spec::RIDE_HEIGHT),
            accepted(&spec::NECK_BEND),
            accepted(&spec::TAIL_BEND),
            accepted(&spec::HEAD_SIZE),
            accepted(&spec::SCALE),
            accepted(&spec::SPEED_FACTOR),
        ),
        (gene3(0.0, 1.0), gene3(0.0, 1.0), gene3(0.0, 1.0), spec::STRIPES.accept.0..=spec::STRIPES.accept.1),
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
