//! `creature`: generate, inspect and batch-export procedural creatures as `.glb` files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::{Parser, Subcommand};
use creature::{Creature, Genome, Kind};
use rayon::prelude::*;

mod gait_svg;

#[derive(Parser)]
#[command(
    name = "creature",
    version,
    about = "Procedural creatures: generate, inspect and batch-export rigged, skinned .glb files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Generate one creature and write it as a .glb file.
    New {
        /// walking, flying or swimming.
        #[arg(long, short, default_value = "walking", conflicts_with = "genome")]
        kind: Kind,
        /// Seed; the same kind and seed always give the same file. Random when omitted.
        #[arg(long, short, conflicts_with = "genome")]
        seed: Option<u64>,
        /// Build from a genome JSON file (as printed by `creature genome`) instead of a seed.
        #[arg(long, short)]
        genome: Option<PathBuf>,
        /// Output .glb file.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Print the genome JSON of a kind and seed.
    Genome {
        /// walking, flying or swimming.
        #[arg(long, short, default_value = "walking")]
        kind: Kind,
        /// Seed.
        #[arg(long, short)]
        seed: u64,
    },
    /// Describe a .glb file: vertices, triangles, joints, sockets, scale, speed, ride height, genome.
    Inspect {
        /// The .glb file.
        file: PathBuf,
    },
    /// Run the believability checks over many seeds and print pass rates and worst offenders;
    /// exits non-zero if any check falls short of 100%.
    Audit {
        /// walking, flying or swimming.
        #[arg(long, short, default_value = "walking")]
        kind: Kind,
        /// How many seeds.
        #[arg(long, short = 'n', default_value_t = 1000)]
        count: u64,
        /// First seed.
        #[arg(long, default_value_t = 0)]
        start: u64,
        /// Place walkers' legs as the thesis did, without its three fixes, for comparison.
        #[arg(long)]
        thesis: bool,
        /// Also simulate 20 s of walking, turning and stopping on flat and on rough ground
        /// and check the motion (foot slide, gait, ground, reach).
        #[arg(long)]
        motion: bool,
    },
    /// Draw a walker's footfall (Hildebrand) diagram as SVG: one row per foot, stance as bars
    /// over two gait cycles, measured from the animator, with the gait, Froude number, duty
    /// factors and phases.
    Gait {
        /// walking (the other kinds have no legs to walk on).
        #[arg(long, short, default_value = "walking")]
        kind: Kind,
        /// Seed.
        #[arg(long, short)]
        seed: u64,
        /// Speed in m/s; the creature's cruising speed when omitted.
        #[arg(long)]
        speed: Option<f32>,
        /// Output .svg file.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// Measure generation and animation speed on this machine and print JSON.
    Bench {
        /// Creatures per kind.
        #[arg(long, short = 'n', default_value_t = 200)]
        count: u64,
    },
    /// Generate many creatures in parallel, one file per seed, with an index.json.
    Batch {
        /// walking, flying or swimming.
        #[arg(long, short, default_value = "walking")]
        kind: Kind,
        /// How many creatures.
        #[arg(long, short = 'n')]
        count: u64,
        /// First seed; seeds run from here upwards.
        #[arg(long, default_value_t = 0)]
        start: u64,
        /// Output directory (created if missing).
        #[arg(long, short)]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments").trim_start_matches("error: ");
            eprintln!("creature: error: {first} (see 'creature --help')");
            return ExitCode::from(2);
        }
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("creature: error: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(cmd: Command) -> Result<(), String> {
    match cmd {
        Command::New { kind, seed, genome, output } => {
            let genome = match genome {
                Some(path) => read_genome(&path)?,
                None => {
                    let seed = seed.unwrap_or_else(|| {
                        let s = random_seed();
                        eprintln!("creature: no --seed given, using seed {s}");
                        s
                    });
                    Genome::sample(kind, seed)
                }
            };
            let c = creature::try_build(&genome).map_err(|e| e.to_string())?;
            creature_gltf::write_glb(&c, &output).map_err(|e| e.to_string())?;
            println!("{}", one_line(&c, &output));
            Ok(())
        }
        Command::Genome { kind, seed } => {
            println!("{}", Genome::sample(kind, seed).to_json());
            Ok(())
        }
        Command::Inspect { file } => {
            let bytes = std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
            let s = creature_gltf::read_summary(&bytes).map_err(|e| format!("{}: {e}", file.display()))?;
            print!("{}", inspect_text(&file, &s));
            Ok(())
        }
        Command::Batch { kind, count, start, out } => batch(kind, count, start, &out),
        Command::Audit { kind, count, start, thesis, motion } => audit(kind, count, start, thesis, motion),
        Command::Bench { count } => bench(count),
        Command::Gait { kind, seed, speed, output } => {
            let c = creature::build(&Genome::sample(kind, seed));
            let f = gait_svg::measure(&c, speed.unwrap_or(c.speed))?;
            let title = format!("{kind} seed {seed}: {}", f.gait);
            creature_gltf::write_atomic(&output, gait_svg::svg(&f, &title).as_bytes())
                .map_err(|e| format!("{}: {e}", output.display()))?;
            println!("wrote {} ({}, Froude number {:.2})", output.display(), f.gait, f.froude);
            Ok(())
        }
    }
}

fn random_seed() -> u64 {
    let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64);
    // SplitMix64 finaliser: nearby times give unrelated seeds.
    let mut z = t.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) % 1_000_000_000
}

fn read_genome(path: &Path) -> Result<Genome, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read genome file {}: {e}", path.display()))?;
    Genome::from_json(&text).map_err(|e| format!("genome file {}: {e}", path.display()))
}

fn one_line(c: &Creature, path: &Path) -> String {
    format!(
        "wrote {} ({} {}, {} triangles, {} joints, {} sockets, scale {:.2}, {:.2} m long)",
        path.display(),
        c.kind(),
        c.genome.seed.map_or_else(|| "from genome".to_owned(), |s| format!("seed {s}")),
        c.mesh.triangles.len(),
        c.skeleton.len(),
        c.sockets.len(),
        c.scale,
        c.body_length
    )
}

fn inspect_text(file: &Path, s: &creature_gltf::Summary) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "file         {}", file.display());
    if let Some(g) = &s.genome {
        let _ = writeln!(o, "kind         {}", g.kind);
        let _ = writeln!(
            o,
            "seed         {}",
            g.seed.map_or_else(|| "none (edited or bred genome)".into(), |s| s.to_string())
        );
    }
    let _ = writeln!(o, "vertices     {}", s.vertices);
    let _ = writeln!(o, "triangles    {}", s.triangles);
    let _ = writeln!(o, "joints       {}: {}", s.joints, s.joint_names.join(" "));
    let _ = writeln!(o, "sockets      {}", s.sockets.len());
    for (k, v) in &s.figures {
        let unit = match k.as_str() {
            "speed" => " m/s",
            "scale" => "",
            _ => " m",
        };
        let _ = writeln!(o, "{:<12} {v:.3}{unit}", k.replace('_', " "));
    }
    let anims = if s.animations.is_empty() { "none".to_owned() } else { s.animations.join(" ") };
    let _ = writeln!(o, "animations   {anims}");
    match &s.genome {
        Some(g) => {
            let bodies: Vec<String> =
                g.bodies.iter().zip(g.weights).map(|(b, w)| format!("{} {w:.2}", b.name())).collect();
            let _ = writeln!(o, "bodies       {}", bodies.join(", "));
            let _ = writeln!(
                o,
                "genome       ride height {:.2}, neck bend {:+.2}, tail bend {:+.2}, head size {:.2}, speed factor {:.2}, stripes {}",
                g.ride_height, g.neck_bend, g.tail_bend, g.head_size, g.speed_factor, g.stripes
            );
        }
        None => {
            let _ = writeln!(o, "genome       none (not written by creature)");
        }
    }
    o
}

fn batch(kind: Kind, count: u64, start: u64, out: &Path) -> Result<(), String> {
    if count == 0 {
        return Err("--count must be at least 1".into());
    }
    let end = start.checked_add(count).ok_or("--start plus --count overflows")?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create directory {}: {e}", out.display()))?;
    let bar = progress(count, "creatures");
    let done = AtomicUsize::new(0);
    let results: Vec<Result<(u64, String), String>> = (start..end)
        .into_par_iter()
        .map(|seed| {
            let c = creature::build(&Genome::sample(kind, seed));
            let name = format!("{kind}_{seed:06}.glb");
            let r = creature_gltf::write_glb(&c, &out.join(&name)).map_err(|e| e.to_string());
            done.fetch_add(1, Ordering::Relaxed);
            bar.inc(1);
            r.map(|()| (seed, name))
        })
        .collect();
    bar.finish_and_clear();
    let mut index = Vec::with_capacity(results.len());
    for r in results {
        let (seed, file) = r?;
        index.push(serde_json::json!({ "seed": seed, "kind": kind.name(), "file": file }));
    }
    let json = serde_json::to_string_pretty(&serde_json::json!({ "kind": kind.name(), "creatures": index }))
        .map_err(|e| e.to_string())?;
    creature_gltf::write_atomic(&out.join("index.json"), json.as_bytes()).map_err(|e| e.to_string())?;
    println!("wrote {} creatures and index.json to {}", done.load(Ordering::Relaxed), out.display());
    Ok(())
}

fn progress(count: u64, what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(count);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{spinner}} {{wide_bar}} {{pos}}/{{len}} {what}, {{per_sec}}, eta {{eta}}"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

fn audit(kind: Kind, count: u64, start: u64, thesis: bool, motion: bool) -> Result<(), String> {
    use creature::quality;
    if count == 0 {
        return Err("--count must be at least 1".into());
    }
    let end = start.checked_add(count).ok_or("--start plus --count overflows")?;
    let bar = progress(count, "creatures");
    let results: Vec<(u64, Vec<quality::Check>)> = (start..end)
        .into_par_iter()
        .map(|seed| {
            let fixes = if thesis {
                creature::attach::walking::Fixes { balance: false, low_sockets: false, sized_overlap: false }
            } else {
                creature::attach::walking::Fixes::default()
            };
            let c =
                creature::build::try_build_with(&Genome::sample(kind, seed), fixes).expect("sampled genomes are valid");
            let mut checks = quality::audit(&c).to_vec();
            if motion {
                let flat = quality::motion(&c, &creature::Flat::default(), 20.0);
                let rough = quality::motion(&c, &quality::rough_ground(&c), 20.0);
                checks.extend(
                    flat.iter()
                        .zip(&rough)
                        .map(|(a, b)| quality::Check { name: a.name, margin: a.margin.min(b.margin) }),
                );
            }
            bar.inc(1);
            (seed, checks)
        })
        .collect();
    bar.finish_and_clear();
    let mut names: Vec<&'static str> = quality::CHECKS.to_vec();
    if motion {
        names.extend(quality::MOTION_CHECKS);
    }
    let mut report = quality::AuditReport::new(&names);
    for (seed, checks) in &results {
        report.add(*seed, checks);
    }
    let how = if thesis { " (thesis placement, fixes off)" } else { "" };
    println!("audit: {count} {kind} creatures, seeds {start}..{end}{how}");
    println!("{:<16} {:>9}  worst margins (seed: margin, fraction of body length)", "check", "pass rate");
    for c in &report.checks {
        let rate = 100.0 * c.passed as f64 / c.total.max(1) as f64;
        let worst: Vec<String> = c.worst.iter().take(3).map(|(s, m)| format!("{s}: {m:+.4}")).collect();
        let worst = if worst.is_empty() { "n/a for this kind".to_owned() } else { worst.join(", ") };
        println!("{:<16} {:>8.2}%  {worst}", c.name, rate);
    }
    if report.all_passed() {
        Ok(())
    } else {
        let failing: Vec<&str> = report.checks.iter().filter(|c| c.passed < c.total).map(|c| c.name).collect();
        Err(format!("checks below 100%: {}", failing.join(", ")))
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() { 0.0 } else { v[v.len() / 2] }
}

fn bench(count: u64) -> Result<(), String> {
    use creature::{Animator, Control, Flat, Pose};
    use std::time::Instant;
    if count == 0 {
        return Err("--count must be at least 1".into());
    }
    let ground = Flat::default();
    let mut kinds = serde_json::Map::new();
    for kind in Kind::ALL {
        let genomes: Vec<Genome> = (0..count).map(|s| Genome::sample(kind, s)).collect();
        let mut build_ms = Vec::new();
        let mut sample_build_ms = Vec::new();
        let mut creatures = Vec::new();
        for (seed, g) in genomes.iter().enumerate() {
            let t = Instant::now();
            let c = creature::build(g);
            build_ms.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            let _ = std::hint::black_box(creature::build(&Genome::sample(kind, seed as u64)));
            sample_build_ms.push(t.elapsed().as_secs_f64() * 1e3);
            creatures.push(c);
        }
        let mut tick_us = Vec::new();
        for c in &creatures {
            let mut a = Animator::new(c, &ground);
            let mut pose = Pose::rest(c);
            let control = Control { forward: c.speed, turn: 0.2 };
            for _ in 0..60 {
                a.tick(c, &ground, control, &mut pose);
            }
            let t = Instant::now();
            for _ in 0..120 {
                a.tick(c, &ground, control, &mut pose);
            }
            tick_us.push(t.elapsed().as_secs_f64() * 1e6 / 120.0);
            std::hint::black_box(&pose);
        }
        let joints = creatures.iter().map(|c| c.skeleton.len()).sum::<usize>() as f64 / count as f64;
        let triangles = creatures.iter().map(|c| c.mesh.triangles.len()).sum::<usize>() as f64 / count as f64;
        let tick = median(tick_us);
        kinds.insert(
            kind.name().into(),
            serde_json::json!({
                "build_ms_median": median(build_ms),
                "sample_and_build_ms_median": median(sample_build_ms),
                "tick_us_median": tick,
                "creatures_per_60hz_frame_per_core": if tick > 0.0 { (1e6 / 60.0 / tick).floor() } else { 0.0 },
                "joints_mean": joints,
                "triangles_mean": triangles,
            }),
        );
    }
    let out = serde_json::json!({
        "creature_version": env!("CARGO_PKG_VERSION"),
        "count_per_kind": count,
        "threads": 1,
        "kinds": kinds,
    });
    println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
    Ok(())
}
