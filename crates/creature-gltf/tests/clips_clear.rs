//! Walkers' legs in their baked clips, read back from the exported `.glb`: a walker's front
//! and hind feet on one side pass each other (the odd pair's foot steps inside or outside
//! the other's when their stances fill the ground between them), so that the mesh–mesh part
//! test of `creature::clash` finds no leg crossing a neighbour's leg or foot at any sampled
//! key of most walkers' clips; knees and hanging legs keep out of the belly.

use creature::{Genome, Kind};

/// Legs that cross another leg or its toes, claws or hoof, in any clip of walker `seed`.
fn crossing_legs(seed: u64) -> Vec<String> {
    let c = creature::build(&Genome::sample(Kind::Walking, seed));
    let glb = creature_gltf::to_glb(&c);
    let clips = creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap();
    let leg = |n: &str| {
        c.part(n).is_some_and(|p| p.kind == creature::PartKind::Limb(creature::LimbKind::Leg) || p.kind.is_foot())
    };
    clips
        .into_iter()
        .filter(|k| k.margin < 0.0)
        .filter_map(|k| k.parts.map(|(a, b)| (k.name, a, b)))
        .filter(|(_, a, b)| leg(a) && leg(b))
        .map(|(clip, a, b)| format!("{seed} {clip}: {a} × {b}"))
        .collect()
}

#[test]
fn most_walkers_legs_pass_each_other_in_every_clip() {
    // Before the feet passed each other, 18 of these 32 walkers had parts crossing in a clip,
    // nearly all of them legs.
    let seeds = 0..32u64;
    let bad: Vec<Vec<String>> = seeds.clone().map(crossing_legs).filter(|b| !b.is_empty()).collect();
    assert!(bad.len() <= 5, "{} of {} walkers cross legs: {bad:?}", bad.len(), seeds.count());
}

#[test]
fn walkers_whose_feet_could_not_pass_whole_clear_every_clip() {
    // In these walkers neither the hind foot going in nor going out could pass the front foot
    // of its side whole (the belly or the middle in the way, the leg too straight to reach
    // out): the hind foot went in part of the way, onto the front foot's line, and the two
    // crossed in a clip (leg × leg, toes, claws or hooves). Now the front foot moves the rest
    // of the way the other way, and no part crosses another in any clip.
    for seed in [1, 19, 39, 58, 102, 209, 241, 294, 347, 363] {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let glb = creature_gltf::to_glb(&c);
        for k in creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap() {
            assert!(k.margin >= 0.0, "walker {seed} {}: {:?} cross by {} at {} s", k.name, k.parts, k.margin, k.time);
        }
    }
}

#[test]
fn tail_tips_that_would_swing_into_a_turning_leg_keep_clear() {
    // These walkers' tufts hang between their hind legs: bent into a turn with the rest of
    // the tail, each swung into the hind leg coming in under it (by up to 19% of the body
    // length). Their tails now bend only as far as keeps the tip clear of the legs' turning
    // sweeps (`creature::anim::rig::TURN_STANCE_YAW`), and no part crosses another in any clip.
    for seed in [255, 526, 761] {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        assert!(c.parts.iter().any(|p| p.kind == creature::PartKind::TailTip), "walker {seed} has no tail tip");
        let glb = creature_gltf::to_glb(&c);
        for k in creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap() {
            assert!(k.margin >= 0.0, "walker {seed} {}: {:?} cross by {} at {} s", k.name, k.parts, k.margin, k.time);
        }
    }
}

/// Walker `seed` has both turn clips, and no part crosses another in either.
fn turns_clear(seed: u64) {
    let c = creature::build(&Genome::sample(Kind::Walking, seed));
    let glb = creature_gltf::to_glb(&c);
    let clips = creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap();
    assert_eq!(clips.iter().filter(|k| k.name.starts_with("turn_")).count(), 2);
    for k in clips.iter().filter(|k| k.name.starts_with("turn_")) {
        assert!(k.margin >= 0.0, "walker {seed} {}: {:?} cross by {} at {} s", k.name, k.parts, k.margin, k.time);
    }
}

#[test]
fn a_turns_outer_feet_keep_clear_of_their_neighbours() {
    // Turning, the outer side's feet travel farther than walking straight, and across the
    // body, so that they cannot step aside to pass: the front and hind legs of that side met
    // in these walkers' turn clips (395 by 41% of the body length, 975 by 37%, 153 by 20%).
    // Their stances now keep within the room between them (the clock runs faster), and
    // neither turn clip has a part crossing another.
    for seed in [89, 153, 395, 505, 613, 975] {
        turns_clear(seed);
    }
}

#[test]
fn a_turning_pairs_feet_keep_clear_of_each_other() {
    // Turning, the body carries both planted feet of a pair sideways the same way, so that a
    // pair stepping against each other comes together by a stance's sideways travel: in these
    // walkers' turn clips a leg crossed its pair's toes or claws (727 by 7% of the body
    // length). Their stances now shorten until that travel keeps within the room across
    // between the pair's feet (`Passing::across`), and where it cannot shorten enough the
    // feet step out for the rest (`Passing::spread`): neither turn clip has a part crossing
    // another.
    for seed in [389, 681, 727] {
        turns_clear(seed);
    }
}

/// Clips of walker `seed` in which a leg crosses the body beyond its attachment (the thigh
/// may lie in the flank up to the knee; the knee and shin may not).
fn legs_in_body(seed: u64) -> Vec<String> {
    let c = creature::build(&Genome::sample(Kind::Walking, seed));
    let glb = creature_gltf::to_glb(&c);
    let clips = creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap();
    let kind = |n: &str| c.part(n).map(|p| p.kind);
    clips
        .into_iter()
        .filter(|k| k.margin < 0.0)
        .filter_map(|k| k.parts.map(|(a, b)| (k.name, k.margin, a, b)))
        .filter(|(_, _, a, b)| {
            let (a, b) = (kind(a), kind(b));
            let leg = Some(creature::PartKind::Limb(creature::LimbKind::Leg));
            (a == Some(creature::PartKind::Body) && b == leg) || (b == Some(creature::PartKind::Body) && a == leg)
        })
        .map(|(clip, margin, a, b)| format!("{seed} {clip}: {a} × {b} by {margin}"))
        .collect()
}

#[test]
fn legs_passing_inside_or_striding_long_keep_out_of_the_belly() {
    // A foot that passes its neighbour inside leaned its leg in under the belly, and the
    // knee and shin crossed it at the stance's front or in the swing (186: by 7% of the body
    // length); other legs crossed it at a long stance's ends (12, 173, 272). The feet now move
    // in only as far as the leg clears the body over its stance and swing, and a leg that
    // crosses even so takes shorter stances: none of these legs crosses the body in any clip.
    // Walkers 0-63 had one such walker (12).
    let bad: Vec<String> = [173, 186, 272].into_iter().chain(0..64).flat_map(legs_in_body).collect();
    assert!(bad.is_empty(), "legs in the body: {bad:?}");
}

#[test]
fn knees_that_reach_under_the_belly_turn_out_round_it() {
    // A forward knee raised ahead of a hind hip (866's walk, 408's and 516's trot, 620's
    // gallop) or a backward one folded up behind a front hip (936, 752) came up into the
    // belly as the foot reached towards the knee's side, its shin through it by up to 9% of
    // the body length, in walkers whose stances were already as short as a stance may be. The
    // knee now turns out to the side round the belly as the foot comes forward
    // (`creature::anim::gait::KneeTilt`), and no leg crosses the body in any of their clips.
    let seeds = [327, 408, 415, 516, 620, 661, 703, 752, 834, 858, 866, 879, 880, 936];
    for seed in seeds {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        assert!(c.motion.gaits.knee_tilts.iter().any(|t| t.any()), "walker {seed}'s knees do not turn out");
    }
    let bad: Vec<String> = seeds.into_iter().flat_map(legs_in_body).collect();
    assert!(bad.is_empty(), "legs in the body: {bad:?}");
}

/// Every clip of flyer `seed`, read back from its file, has no parts crossing.
fn flyer_clear(seed: u64) {
    let c = creature::build(&Genome::sample(Kind::Flying, seed));
    let glb = creature_gltf::to_glb(&c);
    for k in creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP).unwrap() {
        assert!(k.margin >= 0.0, "flyer {seed} {}: {:?} cross by {} at {} s", k.name, k.parts, k.margin, k.time);
    }
}

#[test]
fn hanging_legs_keep_a_gap_to_the_belly_through_turns_takeoffs_and_landings() {
    // These flyers' hanging legs cleared the belly at rest with next to no gap, and a turn's
    // bend of the neck, a climb's pitch or a landing carried the belly's skin into a knee (by
    // up to 0.9% of the body length over the tolerance). The legs now swing out until they
    // clear it half as thick again, and no clip of theirs has parts crossing.
    for seed in [50, 198, 385, 471, 905] {
        flyer_clear(seed);
    }
}

#[test]
fn wings_keep_clear_of_the_legs_as_they_sweep_the_back_raised_and_a_turning_head() {
    // A slow wing sweeps forward and back as it beats (a hoverer's by ±0.6 rad), and swept
    // low it met a leg that the stroke's lowest point cleared: the front leg of 3, 197 and
    // 377 hovering in `idle`, and of 794, 849 and 904 as their wings opened or folded on the
    // ground in `takeoff` and `land` (by up to 5% of the body length). A standing flyer's legs
    // bent by a tenth of their length raised a splayed knee into a folding wing (720) and a
    // hind knee into the belly (258). A raised butterfly wing turned its hind lobe down into
    // the back (430, in every clip). And buzzer 341's neck, bent into a turn, brought its head
    // beside the wing's root into the wing below the top of its stroke, where alone the bend
    // was tested. The stroke now fits the legs at points either side of its lowest and the
    // back at its highest, standing legs bend by 4%, the neck bends only as far as keeps the
    // head clear of the whole beat, and none of these clips has parts crossing.
    for seed in [3, 197, 258, 341, 377, 430, 720, 794, 849, 904] {
        flyer_clear(seed);
    }
}
