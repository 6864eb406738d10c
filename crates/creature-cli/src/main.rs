//! `creature`: generate, inspect and batch-export procedural creatures as `.glb` files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};

use clap::{Parser, Subcommand};
use creature::{Creature, Genome, Kind};
use rayon::prelude::*;

use creature_studio::{gait_svg, random_seed};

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
        /// Output .glb file, replaced atomically; a symlink is followed (its target replaced),
        /// a device or FIFO such as /dev/null is written to directly.
        #[arg(long, short)]
        output: PathBuf,
        /// Shading: lowpoly (flat facets) or smooth (smooth normals).
        #[arg(long, default_value = "lowpoly")]
        style: creature::Style,
        /// How numbers are stored: quantized (smallest; KHR_mesh_quantization, which Blender
        /// and three.js read and Bevy 0.19 does not), compact (core glTF 2.0, 16-bit rotation
        /// keys, float positions) or precise (32-bit floats throughout).
        #[arg(long, default_value = "quantized")]
        encoding: creature_gltf::Encoding,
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
    /// exits non-zero if any check falls short of 100%. With --variety, measure instead how
    /// different the creatures look.
    Audit {
        /// walking, flying or swimming [default: walking; with --variety, every kind].
        #[arg(long, short)]
        kind: Option<Kind>,
        /// How many seeds [default: 1000; with --variety 500, at most 2000].
        #[arg(long, short = 'n')]
        count: Option<u64>,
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
        /// Instead of the checks, print each kind's variety: the mean difference (1 - IoU) of
        /// the side and the top silhouettes over every pair of seeds, each silhouette fitted to
        /// its box (shape), then all at one scale (shape and size).
        #[arg(long, conflicts_with_all = ["thesis", "motion", "clips"])]
        variety: bool,
        /// Also bake and export the kind's clips, read the file back and check at 8 keys of
        /// each clip that no part crosses another beyond its attachment (`parts_clear_clips`).
        #[arg(long)]
        clips: bool,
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
        /// Creatures in the batched tick's batch (made from the `--count` designs, repeated).
        #[arg(long, default_value_t = 10_000)]
        batch: u64,
    },
    /// Breed children of two genome files (each gene from one parent or the other), or mutants
    /// of one with --mutate; writes child_NNN.json and child_NNN.glb for each child, every
    /// one valid. Child i uses seed S + i: the same parents and seed give the same children.
    Breed {
        /// Parent genome JSON files: two of one kind to cross, or one to mutate.
        #[arg(required = true, num_args = 1..=2)]
        parents: Vec<PathBuf>,
        /// How many children.
        #[arg(long, short = 'n', default_value_t = 4)]
        count: u64,
        /// Seed of the first child. Random when omitted.
        #[arg(long, short)]
        seed: Option<u64>,
        /// Mutate each child: every gene changes with this probability, in [0, 1] (one
        /// parent: required).
        #[arg(long, short)]
        mutate: Option<f32>,
        /// Output directory (created if missing).
        #[arg(long, short)]
        out: PathBuf,
        /// How the children's .glb files store numbers: quantized, compact or precise (as
        /// for `new`).
        #[arg(long, default_value = "quantized")]
        encoding: creature_gltf::Encoding,
    },
    /// Start the studio: a local web page to design, breed and export creatures, with the
    /// creature walking live (W/S speed, A/D turn). Serves until stopped with Ctrl-C.
    Studio {
        /// Port to listen on (0: any free port).
        #[arg(long, short, default_value_t = 8080)]
        port: u16,
        /// Address to listen on; only this machine can reach the default. Use 0.0.0.0 to let
        /// other machines in (the studio has no login).
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::IpAddr,
        /// Open the page in the desktop's browser.
        #[arg(long)]
        open: bool,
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
        /// Shading: lowpoly (flat facets) or smooth (smooth normals).
        #[arg(long, default_value = "lowpoly")]
        style: creature::Style,
        /// How numbers are stored: quantized (smallest; KHR_mesh_quantization, which Blender
        /// and three.js read and Bevy 0.19 does not), compact (core glTF 2.0, 16-bit rotation
        /// keys, float positions) or precise (32-bit floats throughout).
        #[arg(long, default_value = "quantized")]
        encoding: creature_gltf::Encoding,
    },
}

/// Why a subcommand stopped early.
enum Failure {
    /// A problem to report on one line of standard error (exit status 1).
    Message(String),
    /// Standard output was closed by its reader (`| head`): stop quietly.
    ClosedPipe,
}

impl From<String> for Failure {
    fn from(msg: String) -> Self {
        Failure::Message(msg)
    }
}

impl From<&str> for Failure {
    fn from(msg: &str) -> Self {
        Failure::Message(msg.to_owned())
    }
}

/// The longest error line, in characters, whatever the input that it quotes.
const MAX_ERROR_CHARS: usize = 300;

/// Quoted input kept in an error line, in characters.
const QUOTE_KEEP: usize = 40;

/// `msg` as one line of at most [`MAX_ERROR_CHARS`] characters, quoted input cut to
/// [`QUOTE_KEEP`] characters (see [`creature::text::one_line`]).
fn bounded(msg: &str) -> String {
    creature::text::one_line(msg, MAX_ERROR_CHARS, QUOTE_KEEP)
}

/// Prints one line on standard error, bounded; a closed or full standard error is ignored
/// (there is nowhere left to report it).
fn say(msg: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{}", bounded(&format!("creature: {msg}")));
}

/// Writes `text` to standard output: the one way this program prints results.
fn emit(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(stdout_failure)
}

fn stdout_failure(e: std::io::Error) -> Failure {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        Failure::ClosedPipe
    } else {
        Failure::Message(format!("cannot write to standard output: {e}"))
    }
}

/// A clap error as one line that names the problem (and the argument), without the usage
/// block and the "For more information" hint.
fn usage_line(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() == ErrorKind::MissingRequiredArgument
        && let Some(ContextValue::Strings(args)) = e.get(ContextKind::InvalidArg)
    {
        // "--output <OUTPUT>" names the argument as "--output"; a positional keeps "<FILE>".
        let names: Vec<&str> = args.iter().map(|a| a.split_whitespace().next().unwrap_or(a)).collect();
        let s = if names.len() == 1 { "" } else { "s" };
        return format!("missing required argument{s} {}", names.join(", "));
    }
    let text = e.to_string();
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    let mut line = String::new();
    for l in lines {
        if !line.is_empty() {
            line.push_str(if l.starts_with("tip:") { "; " } else { " " });
        }
        line.push_str(l);
    }
    let line = line.trim_start_matches("error: ");
    if line.is_empty() { "invalid arguments".to_owned() } else { line.to_owned() }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => match e.print() {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(io) => finish(Err(stdout_failure(io))),
                },
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    ExitCode::from(2)
                }
                _ => {
                    say(&format!("error: {} (see 'creature --help')", usage_line(&e)));
                    ExitCode::from(2)
                }
            };
        }
    };
    finish(run(cli.command))
}

fn finish(r: Result<(), Failure>) -> ExitCode {
    match r {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Message(msg)) => {
            say(&format!("error: {msg}"));
            ExitCode::FAILURE
        }
    }
}

/// Largest `.glb` that `inspect` reads (creatures are a few hundred KB).
const MAX_GLB_BYTES: u64 = 256 << 20;

/// Largest genome file that `new --genome` reads.
const MAX_GENOME_BYTES: u64 = 16 << 20;

/// Reads at most `limit` bytes of `path`; a longer file (or an endless device) is an error.
fn read_limited(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let mut bytes = Vec::new();
    std::fs::File::open(path)?.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::other(format!("the file is larger than {} MiB", limit >> 20)));
    }
    Ok(bytes)
}

fn run(cmd: Command) -> Result<(), Failure> {
    match cmd {
        Command::New { kind, seed, genome, output, style, encoding } => {
            let genome = match genome {
                Some(path) => read_genome(&path)?,
                None => {
                    let seed = seed.unwrap_or_else(|| {
                        let s = random_seed();
                        say(&format!("no --seed given, using seed {s}"));
                        s
                    });
                    Genome::sample(kind, seed)
                }
            };
            let c = creature::try_build(&genome).map_err(|e| e.to_string())?;
            let options = creature_gltf::ExportOptions { style, encoding, ..Default::default() };
            creature_gltf::write_glb_with(&c, &output, options).map_err(|e| e.to_string())?;
            emit(&format!("{}\n", one_line(&c, &output)))
        }
        Command::Genome { kind, seed } => emit(&format!("{}\n", Genome::sample(kind, seed).to_json())),
        Command::Inspect { file } => {
            let bytes =
                read_limited(&file, MAX_GLB_BYTES).map_err(|e| format!("cannot read {}: {e}", file.display()))?;
            let s = creature_gltf::read_summary(&bytes).map_err(|e| format!("{}: {e}", file.display()))?;
            emit(&inspect_text(&file, &s))
        }
        Command::Batch { kind, count, start, out, style, encoding } => batch(kind, count, start, &out, style, encoding),
        Command::Audit { kind, count, start, variety: true, .. } => audit_variety(kind, count.unwrap_or(500), start),
        Command::Audit { kind, count, start, thesis, motion, clips, variety: false } => {
            audit(kind.unwrap_or(Kind::Walking), count.unwrap_or(1000), start, thesis, motion, clips)
        }
        Command::Bench { count, batch } => bench(count, batch),
        Command::Studio { port, host, open } => Ok(creature_studio::run(std::net::SocketAddr::new(host, port), open)?),
        Command::Breed { parents, count, seed, mutate, out, encoding } => {
            breed(&parents, count, seed, mutate, &out, encoding)
        }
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

/// The last of `count` seeds from `start`, when `count` is at least 1 and it fits in a u64.
fn last_seed(start: u64, count: u64) -> Result<u64, String> {
    if count == 0 {
        return Err("--count must be at least 1".into());
    }
    start
        .checked_add(count - 1)
        .ok_or_else(|| format!("--start {start} plus --count {count} runs past the largest seed, {}", u64::MAX))
}

fn read_genome(path: &Path) -> Result<Genome, String> {
    let cannot = |e: &dyn std::fmt::Display| format!("cannot read genome file {}: {e}", path.display());
    let bytes = read_limited(path, MAX_GENOME_BYTES).map_err(|e| cannot(&e))?;
    let text = String::from_utf8(bytes).map_err(|_| cannot(&"it is not UTF-8 text"))?;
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

/// A name from a file as printed: control characters (a terminal's escape sequences, line
/// breaks) escaped, so that a hostile file cannot redraw the terminal or add lines.
fn printable(name: &str) -> String {
    if name.chars().any(char::is_control) { name.escape_debug().to_string() } else { name.to_owned() }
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
    let names: Vec<String> = s.joint_names.iter().map(|n| printable(n)).collect();
    let _ = writeln!(o, "joints       {}: {}", s.joints, names.join(" "));
    let _ = writeln!(o, "sockets      {}", s.sockets.len());
    for (k, v) in &s.figures {
        let unit = match k.as_str() {
            "speed" => " m/s",
            "scale" => "",
            _ => " m",
        };
        let _ = writeln!(o, "{:<12} {v:.3}{unit}", k.replace('_', " "));
    }
    let anims: Vec<String> = s.animations.iter().map(|n| printable(n)).collect();
    let anims = if anims.is_empty() { "none".to_owned() } else { anims.join(" ") };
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

fn batch(
    kind: Kind,
    count: u64,
    start: u64,
    out: &Path,
    style: creature::Style,
    encoding: creature_gltf::Encoding,
) -> Result<(), Failure> {
    last_seed(start, count)?;
    if out.exists() && !out.is_dir() {
        return Err(format!("cannot write to {}: it exists and is not a directory", out.display()).into());
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create directory {}: {e}", out.display()))?;
    let bar = progress(count, "creatures");
    let done = AtomicUsize::new(0);
    // Offsets from `start`, so that the last seed may be u64::MAX.
    let results: Vec<Result<(u64, String), String>> = (0..count)
        .into_par_iter()
        .map(|i| {
            let seed = start + i;
            let c = creature::try_build(&Genome::sample(kind, seed)).map_err(|e| format!("seed {seed}: {e}"))?;
            let name = format!("{kind}_{seed:06}.glb");
            let options = creature_gltf::ExportOptions { style, encoding, ..Default::default() };
            let r = creature_gltf::write_glb_with(&c, &out.join(&name), options).map_err(|e| e.to_string());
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
    emit(&format!("wrote {} creatures and index.json to {}\n", done.load(Ordering::Relaxed), out.display()))
}

/// Most children one `breed` writes.
const MAX_CHILDREN: u64 = 10_000;

fn breed(
    parents: &[PathBuf],
    count: u64,
    seed: Option<u64>,
    rate: Option<f32>,
    out: &Path,
    encoding: creature_gltf::Encoding,
) -> Result<(), Failure> {
    if count == 0 || count > MAX_CHILDREN {
        return Err(format!("--count must be between 1 and {MAX_CHILDREN}, got {count}").into());
    }
    if let Some(r) = rate
        && !(0.0..=1.0).contains(&r)
    {
        return Err(format!("--mutate must be a rate between 0 and 1, got {r}").into());
    }
    let genomes: Vec<Genome> = parents.iter().map(|p| read_genome(p)).collect::<Result<_, _>>()?;
    if genomes.len() == 1 && rate.is_none() {
        return Err("one parent given: pass a second parent to cross, or --mutate RATE to mutate it".into());
    }
    if out.exists() && !out.is_dir() {
        return Err(format!("cannot write to {}: it exists and is not a directory", out.display()).into());
    }
    let seed = seed.unwrap_or_else(|| {
        let s = random_seed();
        say(&format!("no --seed given, using seed {s}"));
        s
    });
    // Every child is bred and built before anything is written.
    let children: Vec<(Genome, Vec<u8>)> = (0..count)
        .into_par_iter()
        .map(|i| {
            let s = seed.wrapping_add(i);
            let child = match genomes.as_slice() {
                [a, b] => Genome::cross(a, b, s),
                [a] => Ok(a.clone()),
                _ => unreachable!("clap takes one or two parents"),
            };
            let child = match (child, rate) {
                (Ok(c), Some(r)) => c.mutate(r, s),
                (c, _) => c,
            }
            .map_err(|e| e.to_string())?;
            let c = creature::try_build(&child).map_err(|e| e.to_string())?;
            let glb = creature_gltf::to_glb_with(&c, creature_gltf::ExportOptions::default().with_encoding(encoding));
            Ok((child, glb))
        })
        .collect::<Result<_, String>>()?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create directory {}: {e}", out.display()))?;
    let width = (count - 1).to_string().len().max(3);
    for (i, (g, glb)) in children.iter().enumerate() {
        let name = format!("child_{i:0width$}");
        for (ext, bytes) in [("json", g.to_json().into_bytes()), ("glb", glb.clone())] {
            let path = out.join(format!("{name}.{ext}"));
            creature_gltf::write_atomic(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    let how = match (genomes.len(), rate) {
        (2, None) => "crossed".to_owned(),
        (2, Some(r)) => format!("crossed and mutated at rate {r}"),
        (_, r) => format!("mutated at rate {}", r.unwrap_or(0.0)),
    };
    emit(&format!("wrote {count} children ({how}, seeds {seed} on) to {}\n", out.display()))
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

/// The audit's name for the parts-clear check over the baked clips.
const CLIPS_CHECK: &str = "parts_clear_clips";

fn audit(kind: Kind, count: u64, start: u64, thesis: bool, motion: bool, clips: bool) -> Result<(), Failure> {
    use creature::quality;
    use std::fmt::Write;
    let last = last_seed(start, count)?;
    let bar = progress(count, "creatures");
    // Offsets from `start`, so that the last seed may be u64::MAX.
    let results: Result<Vec<(u64, Vec<quality::Check>)>, String> = (0..count)
        .into_par_iter()
        .map(|i| {
            let seed = start + i;
            let fixes = if thesis {
                creature::attach::walking::Fixes { balance: false, low_sockets: false, sized_overlap: false }
            } else {
                creature::attach::walking::Fixes::default()
            };
            let c = creature::build::try_build_with(&Genome::sample(kind, seed), fixes)
                .map_err(|e| format!("seed {seed}: {e}"))?;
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
            if clips {
                let glb = creature_gltf::to_glb(&c);
                let found = creature_gltf::clear::clips_clear(&c, &glb, creature_gltf::clear::FRAMES_PER_CLIP)
                    .map_err(|e| format!("seed {seed}: {e}"))?;
                let margin = found.iter().map(|k| k.margin).fold(f32::INFINITY, f32::min);
                checks.push(quality::Check { name: CLIPS_CHECK, margin });
            }
            bar.inc(1);
            Ok((seed, checks))
        })
        .collect();
    bar.finish_and_clear();
    let results = results?;
    let mut names: Vec<&'static str> = quality::CHECKS.to_vec();
    if motion {
        names.extend(quality::MOTION_CHECKS);
    }
    if clips {
        names.push(CLIPS_CHECK);
    }
    let mut report = quality::AuditReport::new(&names);
    for (seed, checks) in &results {
        report.add(*seed, checks);
    }
    let how = if thesis { " (thesis placement, fixes off)" } else { "" };
    let mut text = format!("audit: {count} {kind} creatures, seeds {start} to {last}{how}\n");
    let _ = writeln!(text, "{:<18} {:>9}  worst margins (seed: margin, fraction of body length)", "check", "pass rate");
    for c in &report.checks {
        let rate = 100.0 * c.passed as f64 / c.total.max(1) as f64;
        let worst: Vec<String> = c.worst.iter().take(3).map(|(s, m)| format!("{s}: {m:+.4}")).collect();
        let worst = if worst.is_empty() { "n/a for this kind".to_owned() } else { worst.join(", ") };
        let _ = writeln!(text, "{:<18} {:>8.2}%  {worst}", c.name, rate);
    }
    // A closed pipe ends the printing quietly, but not the verdict: a failing audit still
    // exits non-zero, so `creature audit | head` in a script cannot hide a failure.
    let printed = emit(&text);
    if report.all_passed() {
        printed
    } else {
        let failing: Vec<&str> = report.checks.iter().filter(|c| c.passed < c.total).map(|c| c.name).collect();
        match printed {
            Err(Failure::Message(m)) => Err(Failure::Message(m)),
            _ => Err(format!("checks below 100%: {}", failing.join(", ")).into()),
        }
    }
}

/// Most seeds `audit --variety` compares: its time and memory grow with their square.
const MAX_VARIETY_SEEDS: u64 = 2000;

fn audit_variety(kind: Option<Kind>, count: u64, start: u64) -> Result<(), Failure> {
    use creature::variety::{self, GRID};
    use std::fmt::Write;
    if !(2..=MAX_VARIETY_SEEDS).contains(&count) {
        return Err(format!("--count with --variety must be between 2 and {MAX_VARIETY_SEEDS}, got {count}").into());
    }
    let last = last_seed(start, count)?;
    let kinds = kind.map_or(Kind::ALL.to_vec(), |k| vec![k]);
    let pairs = count * (count - 1) / 2;
    let mut text = format!(
        "variety: {count} seeds ({start} to {last}) per kind, {pairs} pairs, mean 1 - IoU of {GRID}x{GRID} silhouettes\n"
    );
    let _ = writeln!(text, "{:<10}{:<23}shape and size (one scale)", "", "shape (fitted)");
    let _ = writeln!(
        text,
        "{:<9} {:>6} {:>6} {:>6}   {:>6} {:>6} {:>6}",
        "kind", "side", "top", "mean", "side", "top", "mean"
    );
    let bar = progress(count * kinds.len() as u64, "creatures");
    for kind in kinds {
        // Only the geometry is kept: positions and triangles.
        let meshes: Result<Vec<creature::Mesh>, String> = (0..count)
            .into_par_iter()
            .map(|i| {
                let seed = start + i;
                let c = creature::try_build(&Genome::sample(kind, seed)).map_err(|e| format!("seed {seed}: {e}"))?;
                bar.inc(1);
                Ok(creature::Mesh { positions: c.mesh.positions, triangles: c.mesh.triangles, ..Default::default() })
            })
            .collect();
        let meshes = meshes.inspect_err(|_| bar.finish_and_clear())?;
        let refs: Vec<&creature::Mesh> = meshes.iter().collect();
        let m = variety::measure(&refs);
        let (a, b) = (m.shape, m.sized);
        let _ = writeln!(
            text,
            "{:<9} {:>6.4} {:>6.4} {:>6.4}   {:>6.4} {:>6.4} {:>6.4}",
            kind.name(),
            a.side,
            a.top,
            a.mean,
            b.side,
            b.top,
            b.mean
        );
    }
    bar.finish_and_clear();
    emit(&text)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() { 0.0 } else { v[v.len() / 2] }
}

/// Most creatures `bench --batch` takes (about 7 KB of state each).
const MAX_BENCH_BATCH: u64 = 1_000_000;

fn bench(count: u64, batch: u64) -> Result<(), Failure> {
    use creature::{Animator, AnimatorBatch, Control, Flat, Pose};
    use std::time::Instant;
    if count == 0 {
        return Err("--count must be at least 1".into());
    }
    if batch == 0 || batch > MAX_BENCH_BATCH {
        return Err(format!("--batch must be between 1 and {MAX_BENCH_BATCH}, got {batch}").into());
    }
    let threads = rayon::current_num_threads();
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
        // The batched runtime: `batch` creatures, the designs above repeated, ticked together
        // on one thread and on all of them (medians of per-creature times over 30 ticks).
        let designs: Vec<std::sync::Arc<creature::Creature>> = creatures.into_iter().map(std::sync::Arc::new).collect();
        let mut b = AnimatorBatch::new();
        for i in 0..batch as usize {
            let c = &designs[i % designs.len()];
            let at = glam::Vec3::new((i % 100) as f32 * 4.0, 0.0, (i / 100) as f32 * 4.0);
            let id = b.add(c.clone(), &ground, at, 0.0);
            b.set_control(id, Control { forward: c.speed, turn: 0.2 });
        }
        for _ in 0..30 {
            b.tick(&ground);
        }
        let per = |run: &mut dyn FnMut()| {
            let v = (0..30)
                .map(|_| {
                    let t = Instant::now();
                    run();
                    t.elapsed().as_secs_f64() * 1e6 / batch as f64
                })
                .collect();
            median(v)
        };
        let one = per(&mut || b.tick_serial(&ground));
        let all = per(&mut || b.tick(&ground));
        drop(b);
        // The same creatures as single animators, each with its own arrays and pose.
        let mut singles: Vec<(usize, Animator, Pose)> = (0..batch as usize)
            .map(|i| {
                let c = &designs[i % designs.len()];
                let mut a = Animator::new(c, &ground);
                a.position = glam::Vec3::new((i % 100) as f32 * 4.0, 0.0, (i / 100) as f32 * 4.0);
                a.reset(c, &ground);
                (i % designs.len(), a, Pose::rest(c))
            })
            .collect();
        let mut tick_singles = || {
            for (d, a, pose) in &mut singles {
                let c = &designs[*d];
                a.tick(c, &ground, Control { forward: c.speed, turn: 0.2 }, pose);
            }
        };
        for _ in 0..30 {
            tick_singles();
        }
        let singles_us = per(&mut tick_singles);
        // Sampling, building and exporting a .glb (in memory) on every core, as `creature batch`.
        let t = Instant::now();
        let bytes: usize = (0..count)
            .into_par_iter()
            .map(|s| creature_gltf::to_glb(&creature::build(&Genome::sample(kind, s))).len())
            .sum();
        let batch_per_s = count as f64 / t.elapsed().as_secs_f64();
        kinds.insert(
            kind.name().into(),
            serde_json::json!({
                "build_ms_median": median(build_ms),
                "sample_and_build_ms_median": median(sample_build_ms),
                "tick_us_median": tick,
                "batched_tick_us_median": one,
                "singles_tick_us_median": singles_us,
                "batched_tick_us_median_all_threads": all,
                "batch_size": batch,
                "batch_per_s": batch_per_s,
                "glb_kb_mean": bytes as f64 / count as f64 / 1024.0,
                "creatures_per_60hz_frame_per_core": if tick > 0.0 { (1e6 / 60.0 / tick).floor() } else { 0.0 },
                "joints_mean": joints,
                "triangles_mean": triangles,
            }),
        );
    }
    let out = serde_json::json!({
        "creature_version": env!("CARGO_PKG_VERSION"),
        "count_per_kind": count,
        "threads": threads,
        "kinds": kinds,
    });
    emit(&format!("{}\n", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_cuts_closed_quotes_keeps_the_rest_and_stays_short() {
        let long = format!("invalid value '{}' for '--seed <SEED>': bad\ndigit", "9".repeat(10_000));
        let b = bounded(&long);
        assert_eq!(b, format!("invalid value '{}…' for '--seed <SEED>': bad digit", "9".repeat(QUOTE_KEEP)));
        // An apostrophe or an unclosed quote opens no span: the text after it is kept.
        let odd = format!("can't read '{}: gone", "p".repeat(60));
        assert_eq!(bounded(&odd), odd);
        // Whatever the input, one line of at most MAX_ERROR_CHARS characters.
        for msg in ["x".repeat(100_000), "\"".repeat(100_000), "é\n".repeat(50_000), "'a".repeat(50_000)] {
            let b = bounded(&msg);
            assert!(b.chars().count() <= MAX_ERROR_CHARS && !b.contains('\n'), "{b}");
        }
    }

    #[test]
    fn last_seed_reaches_u64_max_and_no_further() {
        assert_eq!(last_seed(u64::MAX, 1), Ok(u64::MAX));
        assert_eq!(last_seed(u64::MAX - 9, 10), Ok(u64::MAX));
        assert!(last_seed(u64::MAX - 9, 11).is_err());
        assert!(last_seed(0, 0).is_err());
    }
}
