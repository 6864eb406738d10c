//! Swimmers' and flyers' motion read back from the exported `.glb` (`creature_gltf::measure`
//! composes every clip's keys into world transforms with the `gltf` crate): Strouhal numbers
//! at cruise, the swimmers' tail-tip amplitude and head-to-tail wave, the flyers' bank in
//! turns, no joint turning more than 30° a tick, seams, and no fin or wing inside the body.
//! `cargo run --release -p creature-gltf --example motion_figures` reports the same over
//! 10,000 seeds.

use creature::{Genome, Kind};
use creature_gltf::measure::{ClipFigures, clip_figures};

const SEEDS: u64 = 60;

fn figures(kind: Kind, seed: u64) -> (creature::Creature, Vec<ClipFigures>) {
    let c = creature::build(&Genome::sample(kind, seed));
    let f = clip_figures(&c, &creature_gltf::to_glb(&c)).expect("the export reads back");
    (c, f)
}

fn common(kind: Kind, seed: u64, figs: &[ClipFigures]) {
    assert!(figs.len() >= 4, "{kind} {seed}: {} clips", figs.len());
    for f in figs {
        assert!(
            f.max_tick_turn_deg <= 30.0,
            "{kind} {seed} {}: a joint turns {:.1}° in a tick",
            f.name,
            f.max_tick_turn_deg
        );
        assert!(f.seam_deg < 0.5, "{kind} {seed} {}: seam {}°", f.name, f.seam_deg);
        assert_eq!(f.through_body, 0, "{kind} {seed} {}: a fin or wing joint inside the body", f.name);
    }
}

#[test]
fn swimmers_cruise_at_a_strouhal_number_of_0_2_to_0_4_with_a_wave_from_head_to_tail() {
    let mut in_range = 0;
    for seed in 0..SEEDS {
        let (c, figs) = figures(Kind::Swimming, seed);
        common(Kind::Swimming, seed, &figs);
        let swim = figs.iter().find(|f| f.name == "swim").expect("a swim clip");
        in_range += u32::from((0.2..=0.4).contains(&swim.strouhal));
        let a = swim.amplitude / c.body_length;
        assert!((0.15..=0.25).contains(&a), "seed {seed}: tail tip swings {a:.3} L");
        assert!(swim.phase_monotonic, "seed {seed}: the wave's phase does not lag head to tail");
        // The wave runs faster than the swimmer: slip U/V below 1.
        let r = c.motion.swim.as_ref().unwrap();
        let slip = swim.speed / (swim.freq * r.wavelength);
        assert!((0.5..0.9).contains(&slip), "seed {seed}: slip {slip}");
        // Hovering: a slower, smaller wave.
        let idle = figs.iter().find(|f| f.name == "idle").unwrap();
        assert!(idle.freq < swim.freq && idle.amplitude < 0.5 * swim.amplitude, "seed {seed}: idle {idle:?}");
    }
    assert!(f64::from(in_range) >= 0.95 * SEEDS as f64, "St in range for {in_range} of {SEEDS}");
}

#[test]
fn flappers_cruise_at_a_strouhal_number_of_0_2_to_0_4_and_bank_into_turns() {
    let (mut flappers, mut in_range) = (0, 0);
    for seed in 0..SEEDS {
        let (c, figs) = figures(Kind::Flying, seed);
        common(Kind::Flying, seed, &figs);
        if !c.motion.buzzing {
            flappers += 1;
            let fly = figs.iter().find(|f| f.name == "fly").expect("a fly clip");
            in_range += u32::from((0.2..=0.4).contains(&fly.strouhal));
            // The beat read from the file is the rig's.
            let rig = c.motion.fly.unwrap();
            assert!((fly.freq - rig.freq).abs() < 0.05 * rig.freq, "seed {seed}: {} Hz, rig {} Hz", fly.freq, rig.freq);
        }
        for turn in figs.iter().filter(|f| f.name.starts_with("turn_")) {
            assert!(turn.turn.abs() > 0.5, "seed {seed} {}: turns at {}", turn.name, turn.turn);
            let err = (turn.bank - turn.coordinated_bank).abs().to_degrees();
            assert!(
                err <= 5.0,
                "seed {seed} {}: bank {:.1}°, tan φ = vω/g gives {:.1}°",
                turn.name,
                turn.bank.to_degrees(),
                turn.coordinated_bank.to_degrees()
            );
            // Into the turn: a left turn drops the left wing.
            assert!(turn.bank * turn.turn < 0.0, "seed {seed} {}: banks out of the turn", turn.name);
        }
    }
    assert!(flappers > 10, "{flappers} flappers");
    assert!(f64::from(in_range) >= 0.95 * f64::from(flappers), "St in range for {in_range} of {flappers}");
}

/// The clips' parts-clear check (`creature_gltf::clear`, as `creature audit --clips` runs it)
/// over `seeds` creatures of `kind`: how many pass every clip, and the worst failure.
fn clips_clear(kind: Kind, seeds: std::ops::Range<u64>) -> (usize, Option<(u64, String, f32)>) {
    let (mut clear, mut worst) = (0, None::<(u64, String, f32)>);
    for seed in seeds {
        let c = creature::build(&Genome::sample(kind, seed));
        let clips =
            creature_gltf::clear::clips_clear(&c, &creature_gltf::to_glb(&c), 8).expect("the export reads back");
        let bad = clips.iter().min_by(|a, b| a.margin.total_cmp(&b.margin)).filter(|k| k.margin < 0.0);
        match bad {
            None => clear += 1,
            Some(k) if worst.as_ref().is_none_or(|w| k.margin < w.2) => {
                let (p, q) = k.parts.clone().unwrap_or_default();
                worst = Some((seed, format!("{} {p}×{q}", k.name), k.margin));
            }
            Some(_) => {}
        }
    }
    (clear, worst)
}

#[test]
fn fins_and_wings_keep_out_of_the_body_and_each_other_in_every_clip() {
    // Over 1,000 seeds of each kind about 99.7% of swimmers and 98.2% of flyers pass (before:
    // swimmers' pectoral fins on one side crossed where the body bends for 19%, flyers' wings
    // dipped into their bodies, folded wings crossed over the back, hanging legs swung into
    // the belly in turns: 2.4% passed; then 94.8% of flyers, their hanging feet held level
    // under a body banked into a turn, toes into the belly, and a flyer put down at once
    // standing with its feet pulled down to the ground: 95 of these 100).
    for (kind, seeds, need) in [(Kind::Swimming, 0..24, 23), (Kind::Flying, 0..100, 97)] {
        let n = seeds.end - seeds.start;
        let (clear, worst) = clips_clear(kind, seeds);
        assert!(clear >= need, "{kind}: {clear} of {n} clear; worst {worst:?}");
    }
}

#[test]
fn a_sail_near_the_tail_keeps_clear_of_the_tail_fin_as_the_tail_swings() {
    // Swimmer 390's rear dorsal fin ends just ahead of its tail fin: at rest they are clear, but
    // the body wave and the turns' bend swung the tail fin into the sail's trailing edge in
    // `swim`, `turn_left` and `turn_right` until dorsal fins kept clear of the tail fin with a
    // longer chord (`DORSAL_TAIL_REACH`).
    let (clear, worst) = clips_clear(Kind::Swimming, 390..391);
    assert_eq!(clear, 1, "{worst:?}");
}

#[test]
fn a_neck_bending_into_a_turn_keeps_the_head_out_of_the_inner_wing() {
    // These flyers' heads sit by their wings' roots: bending the whole neck into a turn swung
    // the head through the inner wing's up-stroke in `turn_left` and `turn_right` (by 0.2 of
    // a body length for 130), until the neck bent only as far as keeps the head clear of the
    // wing at the top of its stroke.
    for seed in [130, 388, 561, 660] {
        let (clear, worst) = clips_clear(Kind::Flying, seed..seed + 1);
        assert_eq!(clear, 1, "{worst:?}");
    }
}
