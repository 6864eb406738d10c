//! Prints, per seed, each baked clip whose parts cross beyond their attachment, with the
//! moment and the parts: `cargo run --release -p creature-gltf --example clip_clash -- flying 0 20`.

use std::io::Write;

use creature::{Genome, Kind};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind: Kind = args.get(1).and_then(|k| k.parse().ok()).unwrap_or(Kind::Walking);
    let from: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let count: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(20);
    let frames: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(creature_gltf::clear::FRAMES_PER_CLIP);
    let mut failing = 0;
    // Stops quietly where the reader goes away (`| head`) instead of panicking in `println!`.
    let mut out = std::io::stdout().lock();
    for seed in from..from + count {
        let c = creature::build(&Genome::sample(kind, seed));
        let glb = creature_gltf::to_glb(&c);
        let clips = creature_gltf::clear::clips_clear(&c, &glb, frames).expect("the file reads back");
        let bad: Vec<String> = clips
            .iter()
            .filter(|k| k.margin < 0.0)
            .map(|k| {
                let (a, b) = k.parts.clone().unwrap_or_default();
                format!("{} {:+.4} at {:.2} s ({a}×{b})", k.name, k.margin, k.time)
            })
            .collect();
        if !bad.is_empty() {
            failing += 1;
            if writeln!(out, "{kind} {seed}: {}", bad.join("; ")).is_err() {
                return;
            }
        }
    }
    let _ = writeln!(out, "{kind}: {failing} of {count} fail");
}
