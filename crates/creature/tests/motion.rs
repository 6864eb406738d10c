//! The animation runtime over many creatures: fixed-step determinism and the motion audit.

use creature::{Animator, Control, Flat, Genome, Kind, LimbKind, Pose, quality};

#[test]
fn pose_is_identical_at_30_60_and_144_hz() {
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 12));
        let g = Flat::default();
        let control = Control { forward: c.speed, turn: 0.4 };
        let mut poses = Vec::new();
        for hz in [30u32, 60, 144] {
            let mut a = Animator::new(&c, &g);
            let mut pose = Pose::rest(&c);
            for _ in 0..2 * hz {
                a.advance(&c, &g, control, 1.0 / hz as f32, &mut pose);
            }
            assert_eq!(a.ticks(), 120, "{kind} at {hz} Hz");
            poses.push(pose);
        }
        assert_eq!(poses[0], poses[1], "{kind}: 30 Hz and 60 Hz differ");
        assert_eq!(poses[1], poses[2], "{kind}: 60 Hz and 144 Hz differ");
    }
}

#[test]
fn walking_forward_moves_the_root_forward_and_turning_turns() {
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 3));
        let g = Flat::default();
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        for _ in 0..300 {
            a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        }
        assert!(a.position.z > 2.0 * c.speed, "{kind}: moved {}", a.position.z);
        assert!(pose.world.iter().all(|m| m.is_finite()));
        let root = glam::Vec3::from(pose.world[0].translation);
        assert!((root.z - a.position.z).abs() < 1e-4, "the root joint carries the root motion");
        for _ in 0..120 {
            a.tick(&c, &g, Control { forward: 0.0, turn: 1.0 }, &mut pose);
        }
        assert!(a.yaw > 1.0, "{kind}: turned {}", a.yaw);
    }
}

#[test]
fn a_standing_walker_plants_every_foot() {
    for seed in 0..20 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let g = Flat::default();
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        for _ in 0..120 {
            a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        }
        for _ in 0..180 {
            a.tick(&c, &g, Control::default(), &mut pose);
        }
        for (i, l) in c.limbs.iter().enumerate() {
            if l.kind == LimbKind::Leg {
                assert_eq!(a.foot_stepping(&c, i), Some(false), "seed {seed} {} left hanging", l.name);
                let tip = pose.world[l.joints[2]].translation;
                assert!((tip.y - l.tip.y).abs() < 1e-3, "seed {seed} {}: foot on the ground", l.name);
            }
        }
    }
}

/// Walking while turning, every foot steps on its clock, once a cycle (twice for a small pair
/// stepping twice): also a foot that stands near the turn's centre (seed 42's middle left
/// foot, which used to stand and drift round its rest point once a turn), so a steady turn
/// repeats every cycle and its baked clip loops.
#[test]
fn turning_walkers_step_every_foot_every_cycle() {
    for seed in (0..40).chain([42, 169]) {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        if c.motion.gaits.is_empty() {
            continue;
        }
        for turn in [0.9f32, -0.9] {
            // The bake's turning speed.
            let control = Control { forward: 0.5 * c.motion.run_speed.min(1.3 * c.speed), turn };
            let g = Flat::default();
            let mut a = Animator::new(&c, &g);
            let mut pose = Pose::rest(&c);
            for _ in 0..240 {
                a.tick(&c, &g, control, &mut pose);
            }
            let legs: Vec<_> = c.motion.rig.legs.iter().filter(|l| l.kind == LimbKind::Leg).collect();
            let mut lifts = vec![0u32; a.feet().len()];
            let mut was: Vec<bool> = a.feet().iter().map(|f| f.stepping).collect();
            let ticks = 600;
            for _ in 0..ticks {
                a.tick(&c, &g, control, &mut pose);
                for (f, (n, w)) in a.feet().iter().zip(lifts.iter_mut().zip(&mut was)) {
                    *n += u32::from(f.stepping && !*w);
                    *w = f.stepping;
                }
            }
            let cycles = ticks as f32 * a.step * a.frequency();
            for l in legs {
                let want = cycles * l.rate;
                let got = lifts[l.foot] as f32;
                assert!(
                    (got - want).abs() <= 1.0,
                    "seed {seed} turn {turn}: foot {} lifted {got} times in {want} cycles",
                    l.foot
                );
            }
        }
    }
}

const SEEDS: u64 = 150;

/// The motion audit on flat and rough ground: every check passes for every creature.
#[test]
fn motion_audit_over_seeds() {
    for kind in Kind::ALL {
        let mut report = quality::AuditReport::new(&quality::MOTION_CHECKS);
        for seed in 0..SEEDS {
            let c = creature::build(&Genome::sample(kind, seed));
            report.add(seed, &quality::motion(&c, &Flat::default(), 20.0));
            report.add(seed, &quality::motion(&c, &quality::rough_ground(&c), 20.0));
        }
        for s in &report.checks {
            assert_eq!(s.passed, s.total, "{kind} {}: {:?}", s.name, s.worst);
        }
    }
}

/// A tail bent into a turn on the spot, over rough ground: walker 1197's tail tip swung out
/// over a bump that its unbent place did not have, and dipped 0.03% of its body length into
/// it. The body now clears the ground where the bend carries each belly probe.
#[test]
fn a_tail_bent_into_a_turn_clears_rough_ground() {
    let c = creature::build(&Genome::sample(Kind::Walking, 1197));
    let checks = quality::motion(&c, &quality::rough_ground(&c), 20.0);
    let body = checks.iter().find(|k| k.name == "body_above_ground").expect("the check");
    assert!(body.passed(), "{body:?}");
}

/// A course for one walker: flat, a 30° ramp up, a landing, then stairs up with risers of 40%
/// of its shortest leg's length, straight along `+z`.
struct Course {
    ramp_start: f32,
    ramp_top: f32,
    stairs_start: f32,
    riser: f32,
    tread: f32,
    steps: u32,
}

impl Course {
    fn for_creature(c: &creature::Creature) -> Course {
        let leg = c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.length()).fold(f32::MAX, f32::min);
        let l = c.body_length;
        Course {
            ramp_start: 2.0 * l,
            ramp_top: 0.5 * l,
            stairs_start: 5.0 * l,
            riser: 0.4 * leg,
            tread: 1.2 * l,
            steps: 4,
        }
    }

    fn height(&self, z: f32) -> f32 {
        let slope = 30f32.to_radians().tan();
        let ramp_len = self.ramp_top / slope;
        let mut h = ((z - self.ramp_start) / ramp_len).clamp(0.0, 1.0) * self.ramp_top;
        if z >= self.stairs_start {
            let k = (((z - self.stairs_start) / self.tread).floor() as u32 + 1).min(self.steps);
            h += k as f32 * self.riser;
        }
        h
    }
}

impl creature::Ground for Course {
    fn ray_down(&self, from: glam::Vec3) -> Option<creature::ground::Hit> {
        let y = self.height(from.z);
        (from.y >= y).then(|| creature::ground::Hit { point: from.with_y(y), normal: glam::Vec3::Y })
    }
}

/// Walkers climb a 30° ramp and stairs with risers of 40% of their legs: nothing breaks, every
/// walker gets to the top, no foot goes more than 2% of the body length into the ground and no
/// planted foot hovers more than 2% over it at any tick (seeds 0–29; 12 of them put a foot
/// into a step before landing points kept clear of steps' edges and swings stopped being held
/// low before one). Over 300 walkers ([`course_figures`], measured again on 1e3dedb and after
/// it, the same lists): a foot goes inside for 9 (8 as measured on the branch that moved
/// swinging feet held on their floor towards their knee's side, 7 before it; 6 before
/// digitigrade legs, 99 before), 4 of them among the 6 (eight-legged and long bodies) that do
/// not reach the top in a minute; a planted foot hovers for none (1 on that branch, 26
/// before). The knee of a leg goes below its foot at some tick for 5 of 300 (7 on that
/// branch; issue 10, open); on that branch by more than 1% of the body length for 3 (18 and 4 before a swinging foot held on its floor for its knee moved towards
/// the knee's side, `legs::SWING_SHIFT`, and a knee turned out stopped keeping a turn that
/// stood it lower than easing back; 35 and 16 before a swinging foot held low for its knee was
/// held over a floor rising ahead of a step's edge and knees could turn out to 69° rather than
/// 45°, `legs::FLOOR_SLOPE`, `KNEE_TURN_MOST`; 55 before the body was kept up for the knees
/// and landing points fitted to them; 57 before digitigrade legs, 98 before the footing, 123
/// with it until swinging feet were kept 0.4 of their leg under their hips, `SWING_UNDER_HIP`,
/// 81 until a knee could turn out 40° a tick, `KNEE_TICK`); the deepest 0.036 of the body
/// length (walker 286, a long body's front hips sunk towards the ramp, its backward knee at
/// its 69° cap: 0.031 before the swinging foot's shift), 0.044 before (walker 76, a sideways
/// knee that kept its turn as its foot swung inside the hip up a step: 0.020 now), 0.068
/// before that (walker 286) and 0.106 before that (walker 66). Here no knee goes more than 1%
/// of the body length under its foot (walker 6's went 5.3%, and walker 16's 2.2% until the
/// changes above; walker 7's goes 0.7% for a tick). The body pitches with the slope under its
/// feet but does not roll.
#[test]
fn walkers_climb_a_ramp_and_stairs() {
    let mut climbed = 0;
    for seed in 0..30 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        if !c.limbs.iter().any(|l| l.kind == LimbKind::Leg) {
            continue;
        }
        let r = climb(&c);
        assert!(r.top, "seed {seed}: stuck");
        assert!(!r.inside, "seed {seed}: a foot more than 2% of the body length inside the ground");
        assert!(!r.hover, "seed {seed}: a planted foot more than 2% of the body length over the ground");
        assert!(r.knee_depth < 0.01, "seed {seed}: a knee {} of the body length under its foot", r.knee_depth);
        climbed += 1;
    }
    assert!(climbed > 20);
}

/// Knees that went under their feet on the course stay over them: walker 66's backward
/// knees (10.6% of its body length under, its body lowered on the ramp for its hind legs'
/// reach and its front feet landing high up it), walker 199's forward ones (4.4%, swinging
/// feet held over the ground of their landing points high up the ramp and the steps while
/// they passed their hips), walker 16's backward ones (2.2%, a foot held low for its knee
/// rising onto a step in the tick it passed the edge, its knee turning out faster than the
/// chain follows) and walker 1's (0.5%, a front foot landing high up the ramp under a hip
/// too low for a knee turned out 45° to clear it); and walkers 140's and 217's backward knees
/// and 241's sideways ones (0.9%, 1.1% and 0.9%, a swinging foot held on its floor rising
/// onto a step, its knee turning out 40° in a tick that the chain lagged behind, until the
/// foot moved towards the knee's side instead).
#[test]
fn knees_stay_over_their_feet_up_the_course() {
    for seed in [1, 16, 66, 140, 199, 217, 241] {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let r = climb(&c);
        assert!(r.top && !r.knee, "walker {seed}: {r:?}");
    }
}

/// What a walker does on the course, climbing it straight at its cruising speed: whether it
/// reached the top within a minute, and at any tick whether a foot was more than 2% of the body
/// length inside the ground, a knee below its foot, or a planted foot more than 2% over the
/// ground.
#[derive(Clone, Copy, Debug, Default)]
struct CourseRun {
    top: bool,
    inside: bool,
    knee: bool,
    /// How far the lowest knee went below its foot, in body lengths (0 if never).
    knee_depth: f32,
    hover: bool,
}

fn climb(c: &creature::Creature) -> CourseRun {
    let course = Course::for_creature(c);
    let mut a = Animator::new(c, &course);
    let mut pose = Pose::rest(c);
    let end = course.stairs_start + course.tread * course.steps as f32;
    let mut run = CourseRun::default();
    let bl = c.body_length;
    let mut ticks = 0;
    while a.position.z < end && ticks < 60 * 60 {
        a.tick(c, &course, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        ticks += 1;
        assert!(pose.world.iter().all(|m| m.is_finite()), "NaN");
        for (i, l) in c.limbs.iter().enumerate().filter(|(_, l)| l.kind == LimbKind::Leg) {
            let tip = glam::Vec3::from(pose.world[l.joints[2]].translation);
            let knee = glam::Vec3::from(pose.world[l.joints[1]].translation);
            let g = course.height(tip.z) + l.tip.y;
            run.inside |= g - tip.y > 0.02 * bl;
            run.knee |= knee.y < tip.y;
            run.knee_depth = run.knee_depth.max((tip.y - knee.y) / bl);
            run.hover |= a.foot_stepping(c, i) == Some(false) && tip.y - g > 0.02 * bl;
        }
    }
    run.top = a.position.z >= end;
    run
}

/// The course's figures over 300 walkers (seeds 0–299): how many fail each measure.
///     cargo test --release -p creature --test motion course_figures -- --ignored --nocapture
#[test]
#[ignore = "a measure (about a minute): prints the course's figures over 300 walkers"]
fn course_figures() {
    let (mut n, mut stuck, mut inside, mut knee, mut hover) = (0, Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut deepest = (0.0f32, 0u64);
    for seed in 0..300 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        if !c.limbs.iter().any(|l| l.kind == LimbKind::Leg) {
            continue;
        }
        n += 1;
        let r = climb(&c);
        if r.knee_depth > deepest.0 {
            deepest = (r.knee_depth, seed);
        }
        for (bad, list) in [(!r.top, &mut stuck), (r.inside, &mut inside), (r.knee, &mut knee), (r.hover, &mut hover)] {
            if bad {
                list.push(seed);
            }
        }
    }
    println!("{n} walkers with legs on the course");
    for (name, list) in [
        ("not at the top", &stuck),
        ("a foot inside", &inside),
        ("a knee below its foot", &knee),
        ("a planted foot hovering", &hover),
    ] {
        println!("{name}: {} {:?}", list.len(), &list[..list.len().min(30)]);
    }
    println!("the deepest knee: {:.3} of the body length below its foot (walker {})", deepest.0, deepest.1);
}
