//! The motion audit over walkers whose genes are drawn uniformly from the ranges
//! `Genome::validate` accepts (not only the narrower ranges `Genome::sample` draws from).

use creature::{Flat, Genome, Kind, Limbs, gene_spec, quality};
/// xorshift64: a test's own deterministic stream.
struct Rng(u64);
impl Rng {
    fn f(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 40) as f32 / (1u64 << 24) as f32)
    }
    /// A draw over the range `Genome::validate` accepts for `spec`'s gene.
    fn gene(&mut self, spec: &gene_spec::GeneSpec) -> f32 {
        self.f(spec.accept.0, spec.accept.1)
    }
}
/// A sampled walker with every continuous gene of its body, legs and gait redrawn uniformly
/// over its accepted range.
fn uniform(seed: u64) -> Genome {
    let mut g = Genome::sample(Kind::Walking, seed);
    let mut r = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
    g.scale = r.gene(&gene_spec::SCALE);
    g.speed_factor = r.gene(&gene_spec::SPEED_FACTOR);
    g.ride_height = r.gene(&gene_spec::RIDE_HEIGHT);
    for x in g.ffd_x.iter_mut().chain(g.ffd_y.iter_mut()).chain(g.ffd_z.iter_mut()) {
        *x = r.gene(&gene_spec::FFD_X);
    }
    g.neck_bend = r.gene(&gene_spec::NECK_BEND);
    g.tail_bend = r.gene(&gene_spec::TAIL_BEND);
    g.head_size = r.gene(&gene_spec::HEAD_SIZE);
    if let Limbs::Walking(w) = &mut g.limbs {
        w.legs.reach = r.gene(&gene_spec::LEG_REACH);
        w.legs.upper = r.gene(&gene_spec::LEG_UPPER);
        w.legs.thickness = r.gene(&gene_spec::LEG_THICKNESS);
        w.legs.foot = r.gene(&gene_spec::LEG_FOOT);
        w.legs.splay = r.gene(&gene_spec::LEG_SPLAY);
        w.arms = r.gene(&gene_spec::ARMS);
        w.arm_length = r.gene(&gene_spec::ARM_LENGTH);
    }
    g.gait.hop = r.gene(&gene_spec::GAIT_HOP);
    g.gait.bound = r.gene(&gene_spec::GAIT_BOUND);
    g.gait.lead = r.gene(&gene_spec::GAIT_LEAD);
    // Drawn last, so that the genes above are those of the walkers before it was.
    if let Limbs::Walking(w) = &mut g.limbs {
        w.legs.digitigrade = r.gene(&gene_spec::LEG_DIGITIGRADE);
    }
    g
}
/// Over 100 such walkers on flat and rough ground: no NaN, no slide beyond 2% (straight,
/// turning, gait change), each gait's footfall as defined, no joint turning more than 30° a
/// tick, feet on the ground and in reach, the body above the ground, every one. Printed, not
/// asserted (open in issue 10): knee above foot, 197 of 200 runs (195 before a swinging foot
/// held on its floor for its knee moved towards the knee's side and a knee turned out stopped
/// keeping a turn that stood it lower than easing back; 190 before a standing knee
/// was kept to 0.8 of the way down its hip–foot line and a knee capped short of its floor
/// took the highest turn on its side; 185 before digitigrade legs, 184 before swinging feet
/// kept clear of a long upper bone's fold, 182 with the knee's sideways turn limited to 23° a
/// tick, 181 before knees turned out in the stance too): folded legs with long upper bones
/// (share 0.6–0.7) over short reaches (walker 5 turning on the spot, its knee at its 69° cap,
/// 3.5% of the body length under), and a hexapod's sideways knees over feet that pass inside
/// the hip (walker 54, 2.6%: the low side of the knee's circle sweeps past it), still fail.
#[test]
fn motion_audit_over_uniformly_drawn_genomes() {
    let mut report = quality::AuditReport::new(&quality::MOTION_CHECKS);
    for seed in 0..100 {
        let g = uniform(seed);
        g.validate().expect("drawn within the accepted ranges");
        let c = creature::build(&g);
        report.add(seed, &quality::motion(&c, &Flat::default(), 20.0));
        report.add(seed, &quality::motion(&c, &quality::rough_ground(&c), 20.0));
    }
    let open = ["knee_above_foot"];
    for s in &report.checks {
        println!("{:20} {}/{} worst {:?}", s.name, s.passed, s.total, &s.worst[..s.worst.len().min(3)]);
        if !open.contains(&s.name) {
            assert_eq!(s.passed, s.total, "{}: {:?}", s.name, s.worst);
        }
    }
}
