//! Prints the distribution of baked clips' raw seam errors (before the seam is spread).
//!     cargo run --release -p creature-gltf --example seams -- 100
fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    for kind in creature::Kind::ALL {
        let mut by_clip: std::collections::BTreeMap<String, Vec<f32>> = Default::default();
        for seed in 0..n {
            let c = creature::build(&creature::Genome::sample(kind, seed));
            for clip in creature_gltf::bake::bake(&c) {
                by_clip.entry(clip.name.clone()).or_default().push(clip.seam_deg);
            }
        }
        for (name, mut v) in by_clip {
            v.sort_by(f32::total_cmp);
            let under2 = v.iter().filter(|x| **x <= 2.0).count() as f32 / v.len() as f32 * 100.0;
            println!(
                "{kind:9} {name:10} median {:5.2}°  p90 {:5.2}°  max {:6.2}°  within 2°: {under2:5.1}%",
                v[v.len() / 2],
                v[v.len() * 9 / 10],
                v[v.len() - 1]
            );
        }
    }
}
