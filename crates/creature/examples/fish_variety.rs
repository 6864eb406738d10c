//! Swimmers' variety (`creature::variety`, seeds `0..N`) with parts of the fish looks turned
//! off, to see what each adds to the figure `creature audit --variety` prints.
//!     cargo run --release -p creature --example fish_variety -- 500
use creature::fish::FishGenes;
use creature::{Genome, Kind, variety};

/// A change to a sampled genome.
type Edit<'a> = &'a dyn Fn(&mut Genome);

fn measure(n: u64, edit: Edit) -> variety::Measures {
    let creatures: Vec<_> = (0..n)
        .map(|s| {
            let mut g = Genome::sample(Kind::Swimming, s);
            edit(&mut g);
            creature::build(&g)
        })
        .collect();
    let meshes: Vec<&creature::Mesh> = creatures.iter().map(|c| &c.mesh).collect();
    variety::measure(&meshes)
}

fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(500);
    let rows: [(&str, Edit); 5] = [
        ("everything", &|_| {}),
        ("no fish genes (tail shapes only)", &|g| g.fish = FishGenes::default()),
        ("profile only (no extra fins)", &|g| {
            g.fish = FishGenes { ridge: 0.0, anal: 0.0, pelvic: 0.0, sword: 0.0, ..g.fish };
        }),
        ("no sword", &|g| g.fish.sword = 0.0),
        ("no profile", &|g| g.fish.profile_amount = 0.0),
    ];
    println!("{n} swimmers: shape (side, top, mean), sized mean");
    for (name, edit) in rows {
        let m = measure(n, edit);
        println!("{name:>34}  {:.4} {:.4} {:.4}  {:.4}", m.shape.side, m.shape.top, m.shape.mean, m.sized.mean);
    }
}
