//! Prints the parts that cross beyond their attachment at rest, per seed:
//! `cargo run --release -p creature --example clash_report -- walking 0 100`.

use creature::{Genome, Kind, clash};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(path) = args.get(1).filter(|a| a.ends_with(".json")) {
        let text = std::fs::read_to_string(path).expect("a readable genome file");
        let c = creature::build(&Genome::from_json(&text).expect("a genome"));
        let atts = clash::attachments(&c);
        for k in clash::clashes(&c, &atts, &clash::rest_triangles(&c), &c.skeleton.rest_model()) {
            let (a, b) = (&c.parts[k.parts.0].name, &c.parts[k.parts.1].name);
            println!("{a}×{b} {:.4} at {:.3?}", k.length / c.body_length, (k.at / c.body_length).to_array());
        }
        for check in creature::quality::audit(&c).iter().filter(|k| !k.passed()) {
            println!("{} fails by {}", check.name, check.margin);
        }
        return;
    }
    let kind: Kind = args.get(1).and_then(|k| k.parse().ok()).unwrap_or(Kind::Walking);
    let from: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let count: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(100);
    let mut failing = 0;
    for seed in from..from + count {
        let c = creature::build(&Genome::sample(kind, seed));
        let atts = clash::attachments(&c);
        let found = clash::clashes(&c, &atts, &clash::rest_triangles(&c), &c.skeleton.rest_model());
        let l = c.body_length;
        let bad: Vec<String> = found
            .iter()
            .filter(|k| k.length / l > creature::quality::PARTS_TOLERANCE)
            .map(|k| {
                let (a, b) = (&c.parts[k.parts.0].name, &c.parts[k.parts.1].name);
                // Where it is, from the limb's root, in the limb's radii and lengths.
                let limb = c.limbs.iter().find(|x| x.part == k.parts.1 || x.part == k.parts.0);
                let from = limb.map_or(String::new(), |x| {
                    let d = k.at.distance(x.root);
                    format!(" ({:.1} radii, {:.2} lengths from its root)", d / x.radius, d / x.length())
                });
                format!("{a}×{b} {:.4} at {:.3?}{from}", k.length / l, (k.at / l).to_array())
            })
            .collect();
        if !bad.is_empty() {
            failing += 1;
            let buzz = if c.motion.buzzing { " (buzzing)" } else { "" };
            println!("{kind} {seed}{buzz}: {}", bad.join("; "));
        }
    }
    println!("{kind}: {failing} of {count} fail");
}
