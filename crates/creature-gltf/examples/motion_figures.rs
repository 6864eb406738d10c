//! Swimmers' and flyers' motion figures over many seeds, measured from their exported `.glb`
//! files: `cargo run --release -p creature-gltf --example motion_figures -- [SEEDS] [KIND]`
//! (default 10000 seeds, both kinds).

use creature::{Genome, Kind};
use creature_gltf::measure::clip_figures;

fn main() {
    let mut args = std::env::args().skip(1);
    let seeds: u64 = match args.next().map(|a| a.parse()) {
        None => 10_000,
        Some(Ok(n)) => n,
        Some(Err(_)) => {
            eprintln!("error: SEEDS must be a whole number");
            std::process::exit(2);
        }
    };
    let kinds: Vec<Kind> = match args.next().as_deref() {
        None => vec![Kind::Swimming, Kind::Flying],
        Some("swimming") => vec![Kind::Swimming],
        Some("flying") => vec![Kind::Flying],
        Some(k) => {
            eprintln!("error: unknown kind `{k}` (swimming or flying)");
            std::process::exit(2);
        }
    };
    let verbose = args.next().is_some();
    for kind in kinds {
        let moving = if kind == Kind::Swimming { "swim" } else { "fly" };
        let (mut n, mut st_ok, mut amp_ok, mut phase_ok, mut bank_ok, mut turn_ok, mut seam_ok, mut body_ok) =
            (0u32, 0u32, 0u32, 0u32, 0u32, 0u32, 0u32, 0u32);
        let mut flappers = 0u32;
        let mut sts = Vec::new();
        // Frequencies (Hz) and speeds (body lengths a second) in the moving clip; swimmers'
        // modes.
        let (mut freqs, mut speeds) = (Vec::new(), Vec::new());
        let mut modes = std::collections::BTreeMap::new();
        let mut worst_turn = (0.0f32, 0u64, String::new());
        let mut worst_bank = (0.0f32, 0u64);
        for seed in 0..seeds {
            let c = creature::build(&Genome::sample(kind, seed));
            let figs = clip_figures(&c, &creature_gltf::to_glb(&c)).expect("our own file reads");
            n += 1;
            if verbose {
                println!(
                    "seed {seed}: L {:.3} speed {:.3} swim {:?} fly {:?}",
                    c.body_length,
                    c.speed,
                    c.motion.swim.as_ref().map(|r| (r.mode, r.cruise_freq, r.cruise_amp)),
                    c.motion.fly
                );
                for f in &figs {
                    println!("  {f:?}");
                }
            }
            let m = figs.iter().find(|f| f.name == moving).expect("a moving clip");
            let counts = kind == Kind::Swimming || !c.motion.buzzing;
            if let Some(r) = &c.motion.swim {
                *modes.entry(format!("{:?}", r.mode)).or_insert(0u32) += 1;
            }
            if counts {
                freqs.push(m.freq);
                speeds.push(m.speed / c.body_length);
                flappers += 1;
                sts.push(m.strouhal);
                st_ok += u32::from((0.2..=0.4).contains(&m.strouhal));
            }
            if kind == Kind::Swimming {
                let a = m.amplitude / c.body_length;
                amp_ok += u32::from((0.15..=0.25).contains(&a));
                phase_ok += u32::from(m.phase_monotonic);
            }
            let banks = figs.iter().filter(|f| f.name.starts_with("turn")).all(|f| {
                let e = (f.bank - f.coordinated_bank).abs().to_degrees();
                if e > worst_bank.0 {
                    worst_bank = (e, seed);
                }
                e <= 5.0
            });
            bank_ok += u32::from(banks);
            let turns = figs.iter().all(|f| {
                if f.max_tick_turn_deg > worst_turn.0 {
                    worst_turn = (f.max_tick_turn_deg, seed, f.name.clone());
                }
                f.max_tick_turn_deg <= 30.0
            });
            turn_ok += u32::from(turns);
            seam_ok += u32::from(figs.iter().all(|f| f.seam_deg < 0.5));
            body_ok += u32::from(figs.iter().all(|f| f.through_body == 0));
        }
        sts.sort_by(f32::total_cmp);
        freqs.sort_by(f32::total_cmp);
        speeds.sort_by(f32::total_cmp);
        let q = |p: f32| sts.get(((sts.len() as f32 - 1.0) * p) as usize).copied().unwrap_or(0.0);
        let range = |v: &[f32]| {
            let at = |p: f32| v.get(((v.len() as f32 - 1.0) * p) as usize).copied().unwrap_or(0.0);
            format!("{:.2}–{:.2} (median {:.2})", at(0.0), at(1.0), at(0.5))
        };
        let pct = |k: u32, of: u32| 100.0 * f64::from(k) / f64::from(of.max(1));
        println!("{kind}: {n} seeds");
        println!(
            "  St in `{moving}` 0.2–0.4: {:.2}% of {flappers} (min {:.3}, 5% {:.3}, median {:.3}, 95% {:.3}, max {:.3})",
            pct(st_ok, flappers),
            q(0.0),
            q(0.05),
            q(0.5),
            q(0.95),
            q(1.0)
        );
        println!("  `{moving}` frequency {} Hz, speed {} L/s", range(&freqs), range(&speeds));
        if kind == Kind::Swimming {
            println!("  modes: {modes:?}");
            println!("  tail-tip amplitude 0.15–0.25 L: {:.2}%", pct(amp_ok, n));
            println!("  wave phase lag monotonic head to tail: {:.2}%", pct(phase_ok, n));
        } else {
            println!(
                "  turn clips' bank within 5° of atan(v·ω/g): {:.2}% (worst {:.2}° seed {})",
                pct(bank_ok, n),
                worst_bank.0,
                worst_bank.1
            );
        }
        println!(
            "  no joint over 30° a tick: {:.2}% (worst {:.1}° seed {} {})",
            pct(turn_ok, n),
            worst_turn.0,
            worst_turn.1,
            worst_turn.2
        );
        println!("  seams under 0.5°: {:.2}%", pct(seam_ok, n));
        println!("  no fin or wing joint inside the body: {:.2}%", pct(body_ok, n));
    }
}
