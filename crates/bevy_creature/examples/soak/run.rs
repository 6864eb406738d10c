//! The soak, shared by the `soak` example (full length) and `tests/soak.rs` (short): creatures
//! of every kind driven by random controls on rough ground through the plugin, checked every
//! frame.

use std::fmt;
use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_creature::creature::{Ground, HeightField, LimbKind};
use bevy_creature::prelude::*;
use bevy_creature::{CreatureJoint, CreatureSocket};

/// How long a soak runs, and on what.
#[derive(Clone, Copy, Debug)]
pub struct Soak {
    /// Simulated minutes.
    pub minutes: f64,
    /// Creatures of each kind.
    pub count: usize,
    /// Seed of the controls and of the creatures' genomes.
    pub seed: u64,
}

/// Frames are this long: six fixed ticks of 1/60 s (up to rounding), then a check.
const FRAME: f64 = 0.1;
/// Side of the terrain, metres; creatures are steered back inside `LEASH` of the centre.
const SIZE: f32 = 160.0;
const LEASH: f32 = 60.0;
/// A planted foot may be this far (metres) from its rest height above the ground.
const PLANT_TOLERANCE: f32 = 1e-3;
/// A planted foot may be at most this many leg lengths (upper plus lower bone) from its hip,
/// across the ground (horizontally).
const REACH: f32 = 1.0;
/// The body (its first spine joint) may be at most this many leg lengths higher or lower
/// above its planted feet than at rest.
const BODY: f32 = 0.75;

/// What a soak found, worst cases first.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Creatures soaked.
    pub creatures: usize,
    /// Fixed ticks run (each creature ticked each).
    pub ticks: u64,
    /// Frames checked.
    pub checks: u64,
    /// The largest distance of a planted foot from its rest height above the ground, metres.
    pub worst_plant: f32,
    /// The largest distance of a planted foot from its hip across the ground, in leg lengths.
    pub worst_reach: f32,
    /// The lowest and highest height of the body (its first spine joint) above the planted
    /// feet, less its height above them at rest, in leg lengths.
    pub body: (f32, f32),
    /// Where the largest reach was seen.
    pub worst_reach_at: String,
    /// The leg of the largest reach: its length (metres), and the foot's height below the hip
    /// in leg lengths.
    pub worst_reach_leg: (f32, f32),
    /// Wall-clock time taken.
    pub wall: Duration,
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} creatures, {:.1} simulated min ({} ticks, {} checks) in {:.1} s: planted feet within {:.2e} m \
             of the ground, within {:.3} leg lengths of their hips ({}, a {:.2} m leg, the foot {:+.2} leg lengths above the hip), body {:+.3}..{:+.3} leg lengths off its \
             rest height above the feet",
            self.creatures,
            self.ticks as f64 / 3600.0,
            self.ticks,
            self.checks,
            self.wall.as_secs_f64(),
            self.worst_plant,
            self.worst_reach,
            self.worst_reach_at,
            self.worst_reach_leg.0,
            self.worst_reach_leg.1,
            self.body.0,
            self.body.1
        )
    }
}

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * ((self.next() >> 40) as f32 / (1u64 << 24) as f32)
    }
}

/// One creature's random driver.
struct Driver {
    entity: Entity,
    rng: Rng,
    speed: f32,
    /// Simulated time of the next change of controls.
    next: f64,
    control: CreatureControl,
}

impl Driver {
    /// New controls now and then: stops (sometimes turning on the spot), walks at any speed
    /// up to a fifth above the creature's own, straight or turning either way.
    fn drive(&mut self, now: f64, position: Vec3, yaw: f32) -> CreatureControl {
        if now >= self.next {
            self.next = now + f64::from(self.rng.range(0.3, 4.0));
            let r = self.rng.range(0.0, 1.0);
            let forward = if r < 0.2 { 0.0 } else { self.rng.range(0.0, 1.2 * self.speed) };
            let turn = if self.rng.range(0.0, 1.0) < 0.4 { 0.0 } else { self.rng.range(-1.5, 1.5) };
            self.control = CreatureControl { forward, turn, land: false, look_at: None };
        }
        let mut c = self.control;
        // Heading away from the centre beyond the leash: turn back towards it.
        let out = position.xz();
        let facing = Vec2::new(yaw.sin(), yaw.cos());
        if out.length() > LEASH && facing.dot(out) > 0.0 {
            let left = Vec2::new(facing.y, -facing.x);
            c.turn = if left.dot(out) > 0.0 { -1.0 } else { 1.0 };
        }
        c
    }
}

/// Runs a soak: `count` creatures of each kind for `minutes` simulated minutes, every frame
/// checking that every joint's and socket's `GlobalTransform` is finite, that walkers' planted
/// feet stand on the ground and lie within their legs' reach of the hips (across the ground),
/// and that the body stays over the feet at about its rest height.
///
/// # Errors
/// The first failed check, naming the creature, the time and what failed.
pub fn soak(cfg: Soak) -> Result<Report, String> {
    let wall = Instant::now();
    let field = HeightFieldGround::new(HeightField::rolling(SIZE, 0.5, 0.3));
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, TransformPlugin, CreaturePlugin::default()))
        .insert_resource(CreatureGround::new(field.clone()))
        .insert_resource(Time::<Fixed>::from_hz(60.0))
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(FRAME)));

    let total = 3 * cfg.count;
    let side = (total as f32).sqrt().ceil() as usize;
    let mut drivers = Vec::with_capacity(total);
    for (k, kind) in Kind::ALL.into_iter().enumerate() {
        for i in 0..cfg.count {
            let n = k * cfg.count + i;
            let at =
                Vec3::new((n % side) as f32, 0.0, (n / side) as f32) * 4.0 - Vec3::new(2.0, 0.0, 2.0) * side as f32;
            let seed = cfg.seed.wrapping_mul(1_000_003).wrapping_add(n as u64);
            let genome = CreatureGenome::sample(kind, seed);
            let yaw = (n as f32 * 2.4) % std::f32::consts::TAU;
            let entity = app
                .world_mut()
                .spawn((genome, Transform::from_translation(at).with_rotation(Quat::from_rotation_y(yaw))))
                .id();
            let Some(rig) = app.world().get::<CreatureRig>(entity) else {
                return Err(format!("{kind} seed {seed}: not built"));
            };
            let speed = rig.creature.speed;
            drivers.push(Driver {
                entity,
                rng: Rng(seed ^ 0xA5A5_5A5A_0F0F_F0F0),
                speed,
                next: 0.0,
                control: CreatureControl::default(),
            });
        }
    }

    // Bevy's first update starts the clock (no time passes in it).
    app.update();
    let mut report = Report { creatures: total, body: (f32::MAX, f32::MIN), ..Report::default() };
    let frames = (cfg.minutes * 60.0 / FRAME).round() as u64;
    let mut joints = app.world_mut().query::<(&CreatureJoint, &GlobalTransform)>();
    let mut sockets = app.world_mut().query::<(&CreatureSocket, &GlobalTransform)>();
    for frame in 0..frames {
        let now = frame as f64 * FRAME;
        for d in &mut drivers {
            let w = app.world();
            let anim = w.get::<CreatureAnimator>(d.entity).ok_or("an animator went missing")?;
            let a = w.resource::<CreatureBatch>().animator(anim);
            let (position, yaw) = (a.position, a.yaw);
            let control = d.drive(now, position, yaw);
            *app.world_mut().get_mut::<CreatureControl>(d.entity).ok_or("a control went missing")? = control;
        }
        app.update();
        report.checks += 1;
        let at = |e: Entity, app: &App| {
            let c = app.world().get::<CreatureRig>(e).map(|r| &r.creature);
            format!(
                "{} seed {:?} at {now:.1} s",
                c.map_or("?".into(), |c| c.kind().to_string()),
                c.and_then(|c| c.genome.seed)
            )
        };
        for (j, g) in joints.iter(app.world()) {
            if !g.to_matrix().is_finite() {
                return Err(format!("{}: a joint's GlobalTransform is not finite", at(j.creature, &app)));
            }
        }
        for (s, g) in sockets.iter(app.world()) {
            if !g.to_matrix().is_finite() {
                return Err(format!("{}: a socket's GlobalTransform is not finite", at(s.creature, &app)));
            }
        }
        for d in &drivers {
            let Some(anim) = app.world().get::<CreatureAnimator>(d.entity) else {
                return Err("an animator went missing".into());
            };
            let batch = app.world().resource::<CreatureBatch>();
            if frame == frames - 1 {
                report.ticks += batch.animator(anim).ticks();
            }
            let reach = report.worst_reach;
            check_walker(anim, batch, &field, &mut report).map_err(|e| format!("{}: {e}", at(d.entity, &app)))?;
            if report.worst_reach > reach {
                report.worst_reach_at = at(d.entity, &app);
            }
        }
    }
    report.ticks /= total.max(1) as u64;
    report.wall = wall.elapsed();
    if frames == 0 {
        report.body = (0.0, 0.0);
    }
    Ok(report)
}

/// The walker checks on one creature's last tick (nothing for flyers, swimmers and walkers
/// without legs).
fn check_walker(
    anim: &CreatureAnimator,
    batch: &CreatureBatch,
    ground: &HeightFieldGround,
    report: &mut Report,
) -> Result<(), String> {
    let c = anim.creature();
    if c.kind() != Kind::Walking || batch.animator(anim).ticks() == 0 {
        return Ok(());
    }
    let pose = batch.pose(anim);
    let rest = c.skeleton.rest_model();
    let walking = c.limbs.iter().filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::Arm));
    let (mut feet, mut rest_feet, mut legs, mut n) = (0.0, 0.0, 0.0, 0.0);
    for (limb, foot) in walking.zip(batch.feet(anim)) {
        if limb.kind != LimbKind::Leg || foot.stepping {
            continue;
        }
        let Some(hit) = ground.ray_down(foot.planted.with_y(1.0e4)) else {
            return Err(format!("no ground under a planted foot at {}", foot.planted));
        };
        let off = (foot.planted.y - hit.point.y - limb.tip.y).abs();
        report.worst_plant = report.worst_plant.max(off);
        if off.is_nan() || off > PLANT_TOLERANCE {
            return Err(format!("a planted foot ({}) is {off} m off the ground", limb.name));
        }
        let hip = Vec3::from(pose.world[limb.joints[0]].translation);
        let leg = limb.lengths[0] + limb.lengths[1];
        // Across the ground: on bumps higher than a small walker's legs are long, a foot can
        // be planted in a dip deeper than its leg reaches (the body check covers heights).
        let reach = foot.planted.xz().distance(hip.xz()) / leg;
        if reach > report.worst_reach {
            report.worst_reach = reach;
            report.worst_reach_leg = (leg, (foot.planted.y - hip.y) / leg);
        }
        if reach.is_nan() || reach > REACH {
            return Err(format!("a planted foot ({}) is {reach} leg lengths from its hip", limb.name));
        }
        feet += foot.planted.y;
        rest_feet += limb.tip.y;
        legs += limb.lengths[0] + limb.lengths[1];
        n += 1.0;
    }
    if n > 0.0 {
        let spine = c.skeleton.find("spine_00").unwrap_or(0);
        let above = pose.world[spine].translation.y - feet / n;
        let off = (above - (rest[spine].translation.y - rest_feet / n)) / (legs / n);
        report.body = (report.body.0.min(off), report.body.1.max(off));
        if off.is_nan() || off.abs() > BODY {
            return Err(format!("the body is {off:+} leg lengths off its rest height above the planted feet"));
        }
    }
    Ok(())
}
