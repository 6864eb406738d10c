//! File sizes of exported `.glb` files with all clips, per kind and encoding: min, median,
//! mean and max over seeds `0..N` (KB of 1,000 bytes), with the worst quantization errors
//! read back from the files; a second argument picks one encoding.
//!     cargo run --release -p creature-gltf --example sizes -- 50
//!     cargo run --release -p creature-gltf --example sizes -- 200 quantized
use creature_gltf::{Encoding, ExportOptions, bake, error, glb_from_clips};

fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    let only: Option<Encoding> = std::env::args().nth(2).map(|a| a.parse().expect("an encoding"));
    for kind in creature::Kind::ALL {
        let mut sizes = vec![Vec::new(); Encoding::ALL.len()];
        let mut worst = vec![(0.0f32, 0.0f32); Encoding::ALL.len()];
        for seed in 0..n {
            let c = creature::build(&creature::Genome::sample(kind, seed));
            let clips = bake::bake(&c);
            for (e, enc) in Encoding::ALL.iter().enumerate() {
                if only.is_some_and(|o| o != *enc) {
                    continue;
                }
                let glb = glb_from_clips(&c, &clips, ExportOptions::default().with_encoding(*enc));
                sizes[e].push(glb.len());
                let r = error::measure(&c, &clips, creature::Style::Lowpoly, &glb).expect("reads back");
                worst[e] = (worst[e].0.max(r.rotation_deg), worst[e].1.max(r.position_mm));
            }
        }
        for (e, enc) in Encoding::ALL.iter().enumerate() {
            let s = &mut sizes[e];
            if s.is_empty() {
                continue;
            }
            s.sort_unstable();
            println!(
                "{kind:9} {enc:9} n {n}  min {:6.1} KB  median {:6.1} KB  mean {:6.1} KB  max {:6.1} KB  worst rotation {:.4}°  worst vertex {:.4} mm",
                s[0] as f64 / 1000.0,
                s[s.len() / 2] as f64 / 1000.0,
                s.iter().sum::<usize>() as f64 / s.len() as f64 / 1000.0,
                s[s.len() - 1] as f64 / 1000.0,
                worst[e].0,
                worst[e].1
            );
        }
    }
}
