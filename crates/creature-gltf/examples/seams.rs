//! Prints the distribution of baked clips' raw seam errors (before the seam is spread), per
//! kind and clip, with the worst seeds.
//!     cargo run --release -p creature-gltf --example seams -- 200 [walking|flying|swimming]
fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    let only: Option<String> = std::env::args().nth(2);
    for kind in creature::Kind::ALL {
        if only.as_ref().is_some_and(|k| *k != kind.to_string()) {
            continue;
        }
        let mut by_clip: std::collections::BTreeMap<String, Vec<(f32, u64)>> = Default::default();
        for seed in 0..n {
            let c = creature::build(&creature::Genome::sample(kind, seed));
            for clip in creature_gltf::bake::bake(&c) {
                if clip.looping {
                    by_clip.entry(clip.name.clone()).or_default().push((clip.seam_deg, seed));
                }
            }
        }
        for (name, mut v) in by_clip {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            let under = v.iter().filter(|x| x.0 < 0.5).count() as f32 / v.len() as f32 * 100.0;
            let worst: Vec<String> = v.iter().rev().take(4).map(|(s, seed)| format!("{seed}: {s:.2}°")).collect();
            println!(
                "{kind:9} {name:10} n {:4}  median {:5.2}°  p90 {:5.2}°  max {:6.2}°  under 0.5°: {under:5.1}%  worst {}",
                v.len(),
                v[v.len() / 2].0,
                v[v.len() * 9 / 10].0,
                v[v.len() - 1].0,
                worst.join(", ")
            );
        }
    }
}
