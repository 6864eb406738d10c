//! The plugin under `MinimalPlugins` (no rendering): spawning, driving, agreement with the
//! core animator, drawing between ticks, rebuilding and removing, grounds with no answer.

use std::time::Duration;

use bevy::mesh::skinning::SkinnedMesh;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_creature::creature::ground::Hit;
use bevy_creature::creature::{self, Animator, Control, Flat, Genome, Ground, HeightField, Kind, LimbKind, Pose};
use bevy_creature::prelude::*;
use bevy_creature::{CreatureBuildError, CreatureJoint, CreatureSocket, CreatureTicks, HeightFieldGround};

fn step() -> Duration {
    Duration::from_secs_f64(1.0 / 60.0)
}

/// A headless app with a 60 Hz fixed step whose every `update` advances time by `frame`.
fn app_at(plugin: CreaturePlugin, frame: Duration) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default(), bevy::mesh::MeshPlugin, TransformPlugin, plugin))
        .insert_resource(Time::<Fixed>::from_duration(step()))
        .insert_resource(TimeUpdateStrategy::ManualDuration(frame));
    app
}

/// A headless app that advances exactly one 60 Hz fixed step per `update`.
fn app(plugin: CreaturePlugin) -> App {
    app_at(plugin, step())
}

/// The same with [`CreatureInterpolation`] off: each tick writes the core's pose as it is.
fn exact_app(plugin: CreaturePlugin) -> App {
    let mut app = app(plugin);
    app.insert_resource(CreatureInterpolation { enabled: false });
    app
}

fn spawn(app: &mut App, kind: Kind, seed: u64, at: Transform) -> Entity {
    let e = app.world_mut().spawn((CreatureGenome::sample(kind, seed), at)).id();
    app.update();
    e
}

/// Whether two rotations are the same up to `tol` per component (either sign). (An angle
/// between nearly equal quaternions from `acos` of their dot product is not precise enough:
/// a rounding of the dot product by one unit in the last place reads as 7e-4 radians.)
fn same_rotation(a: Quat, b: Quat, tol: f32) -> bool {
    a.abs_diff_eq(b, tol) || a.abs_diff_eq(-b, tol)
}

fn rig(app: &App, e: Entity) -> CreatureRig {
    app.world().get::<CreatureRig>(e).expect("no CreatureRig: the creature was not built").clone()
}

/// The core animator of creature `e`, from the plugin's batch.
fn animator(app: &App, e: Entity) -> &creature::Animator {
    let w = app.world();
    w.resource::<CreatureBatch>().animator(w.get::<CreatureAnimator>(e).expect("no animator"))
}

fn ticks(app: &App, e: Entity) -> u64 {
    animator(app, e).ticks()
}

#[test]
fn spawning_creates_named_joints_sockets_and_a_skinned_mesh() {
    for kind in Kind::ALL {
        for seed in 0..6 {
            let mut app = app(CreaturePlugin::default());
            let e = spawn(&mut app, kind, seed, Transform::default());
            let r = rig(&app, e);
            let c = &r.creature;
            let w = app.world();
            assert_eq!(r.joints.len(), c.skeleton.len());
            for (i, &j) in r.joints.iter().enumerate() {
                assert_eq!(w.get::<Name>(j).map(Name::as_str), Some(c.skeleton.names[i].as_str()));
                let parent = c.skeleton.parents[i].map_or(e, |p| r.joints[p]);
                assert_eq!(w.get::<ChildOf>(j).map(ChildOf::parent), Some(parent), "parent of {}", c.skeleton.names[i]);
                assert_eq!(w.get::<CreatureJoint>(j), Some(&CreatureJoint { creature: e, index: i as u16 }));
            }
            assert_eq!(r.joint("root"), Some(r.joints[0]));
            // Swimmers are rooted at the head and have no head joint of their own.
            let names: &[&str] = if kind == Kind::Swimming { &["spine_00"] } else { &["spine_00", "head"] };
            for name in names {
                assert!(r.joint(name).is_some(), "{kind} {seed}: no joint {name}");
            }
            // Every limb's joints are there by their DESIGN names, e.g. leg0_upper_L.
            for l in &c.limbs {
                for &j in &l.joints {
                    let name = &c.skeleton.names[j];
                    assert!(
                        name.starts_with(&l.name[..l.name.find('_').unwrap_or(l.name.len())]),
                        "{name} in {}",
                        l.name
                    );
                    assert!(name.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_'), "{name}");
                }
                if l.kind == LimbKind::Leg {
                    let side = if l.side == Some(creature::Side::Left) { "L" } else { "R" };
                    for part in ["upper", "lower", "foot"] {
                        let name = format!("leg{}_{part}_{side}", l.pair);
                        assert!(r.joint(&name).is_some(), "{kind} {seed}: no joint {name}");
                    }
                }
            }
            assert_eq!(r.sockets.len(), c.sockets.len());
            for (k, (&s, socket)) in r.sockets.iter().zip(&c.sockets).enumerate() {
                assert_eq!(w.get::<Name>(s).map(Name::as_str), Some(socket.name.as_str()));
                assert_eq!(w.get::<ChildOf>(s).map(ChildOf::parent), Some(r.joints[socket.joint]));
                assert_eq!(w.get::<CreatureSocket>(s).map(|x| x.index as usize), Some(k));
                assert_eq!(r.socket(&socket.name), Some(s));
            }
            let skin = w.get::<SkinnedMesh>(e).expect("no SkinnedMesh");
            assert_eq!(skin.joints, r.joints);
            let mesh = w.get::<Mesh3d>(e).expect("no Mesh3d");
            let mesh = w.resource::<Assets<Mesh>>().get(&mesh.0).expect("mesh asset missing");
            assert_eq!(mesh.count_vertices(), 3 * c.mesh.triangles.len());
        }
    }
}

#[test]
fn walking_forward_moves_the_root_forward_and_keeps_joints_finite() {
    for seed in 0..8 {
        let mut app = exact_app(CreaturePlugin::default());
        let yaw = 0.6;
        let start = Transform::from_xyz(1.0, 0.0, -2.0).with_rotation(Quat::from_rotation_y(yaw));
        let e = spawn(&mut app, Kind::Walking, seed, start);
        let speed = rig(&app, e).creature.speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = speed;
        for _ in 0..300 {
            app.update();
        }
        let n = ticks(&app, e);
        assert!((295..=301).contains(&n), "{n} fixed ticks in 300 frames of 1/60 s");
        let t = *app.world().get::<Transform>(e).unwrap();
        let moved = t.translation - start.translation;
        let heading = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        let forward = moved.dot(heading);
        let seconds = n as f32 / 60.0;
        // Speed eases in over a quarter second; the rest of the way at full speed.
        assert!(forward > 0.8 * speed * (seconds - 0.5), "seed {seed}: {forward} m forward at {speed} m/s");
        assert!((moved - heading * forward).length() < 0.02 * forward.max(0.1), "seed {seed}: drifted sideways");
        assert!((t.rotation * Vec3::Z).dot(heading) > 0.9999, "seed {seed}: heading changed");
        let r = rig(&app, e);
        for &j in r.joints.iter().chain(&r.sockets) {
            let g = app.world().get::<GlobalTransform>(j).unwrap();
            assert!(g.to_matrix().is_finite(), "seed {seed}: joint not finite");
        }
        // The world transforms Bevy propagates put the root where the animator has it.
        let root = app.world().get::<GlobalTransform>(r.joints[0]).unwrap().translation();
        let w = app.world();
        let pose = &w.resource::<CreatureBatch>().pose(w.get::<CreatureAnimator>(e).unwrap()).world[0];
        assert!((root - Vec3::from(pose.translation)).length() < 1e-4);
    }
}

/// The plugin's joints against the core animator run by hand with the same inputs: with
/// interpolation off, bit for bit the pose of the last tick; with it on, at an overstep of 0
/// (each frame exactly one tick), the pose of the tick before (rotations renormalised).
#[test]
fn joint_transforms_equal_the_core_pose() {
    for (kind, interpolated) in Kind::ALL.into_iter().flat_map(|k| [(k, false), (k, true)]) {
        let seed = 11;
        let mut app = app(CreaturePlugin::default());
        app.insert_resource(CreatureInterpolation { enabled: interpolated });
        let start = Transform::from_xyz(0.5, 0.0, 0.25).with_rotation(Quat::from_rotation_y(-1.0));
        let e = spawn(&mut app, kind, seed, start);
        let c = rig(&app, e).creature;
        let control = Control { forward: 0.7 * c.speed, turn: 0.4 };
        *app.world_mut().get_mut::<CreatureControl>(e).unwrap() =
            CreatureControl { forward: control.forward, turn: control.turn, land: false, look_at: None };
        for _ in 0..150 {
            app.update();
        }

        let mut core = Animator::new(&c, &Flat::default());
        core.position = Vec3::new(0.5, 0.0, 0.25);
        core.yaw = -1.0;
        core.reset(&c, &Flat::default());
        let mut pose = Pose::rest(&c);
        let n = ticks(&app, e);
        assert!(n > 100);
        for _ in 0..n - u64::from(interpolated) {
            core.tick(&c, &Flat::default(), control, &mut pose);
        }

        let r = rig(&app, e);
        let w = app.world();
        let entity = *w.get::<Transform>(e).unwrap();
        for (i, &j) in r.joints.iter().enumerate() {
            let t = *w.get::<Transform>(j).unwrap();
            let name = &c.skeleton.names[i];
            if i == 0 {
                // The root joint is relative to the creature entity, which carries the root motion.
                let composed = entity * t;
                let want = pose.local[0];
                assert!((composed.translation - want.translation).length() < 1e-5, "{kind}: root");
                assert!(composed.rotation.angle_between(want.rotation) < 1e-5, "{kind}: root");
            } else if interpolated {
                assert_eq!(t.translation, pose.local[i].translation, "{kind}, interpolated: {name}");
                // Drawn rotations are renormalised; the gait runtime's own are unit only to
                // within a few 1e-7.
                let want = pose.local[i].rotation.normalize();
                assert!(same_rotation(t.rotation, want, 1e-6), "{kind}, interpolated: {name}");
            } else {
                assert_eq!(t.translation, pose.local[i].translation, "{kind}: {name}");
                assert_eq!(t.rotation, pose.local[i].rotation, "{kind}: {name}");
            }
            let g = w.get::<GlobalTransform>(j).unwrap().affine();
            let want = pose.world[i];
            assert!((g.translation - want.translation).length() < 1e-4, "{kind}: world position of {name}");
        }
    }
}

#[test]
fn an_invalid_genome_is_an_error_not_a_panic() {
    let mut genome = Genome::sample(Kind::Walking, 1);
    genome.scale = 50.0;
    let err = CreatureGenome::new(genome.clone()).expect_err("scale 50 accepted");
    assert!(err.to_string().contains("scale"), "{err}");
    let mut app = app(CreaturePlugin::default());
    let e = app.world_mut().spawn(CreatureGenome(genome)).id();
    app.update();
    assert!(app.world().get::<CreatureRig>(e).is_none());
    let err = app.world().get::<CreatureBuildError>(e).expect("no CreatureBuildError");
    assert!(err.0.to_string().contains("scale"));
}

#[test]
fn creatures_walk_on_the_height_field_ground() {
    let field = HeightFieldGround::new(HeightField::rolling(30.0, 0.5, 0.3));
    let mut app = app(CreaturePlugin::default());
    app.insert_resource(CreatureGround::new(field.clone()));
    let e = spawn(&mut app, Kind::Walking, 4, Transform::default());
    let speed = rig(&app, e).creature.speed;
    app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = speed;
    let mut lows = Vec::new();
    for _ in 0..240 {
        app.update();
        let a = app.world().get::<CreatureAnimator>(e).unwrap();
        let c = a.creature();
        // Planted feet stand on the field: the foot joint at its rest height above the surface.
        let feet = app.world().resource::<CreatureBatch>().feet(a);
        for (limb, foot) in c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).zip(feet) {
            if !foot.stepping {
                let h = field.ray_down(foot.planted.with_y(100.0)).unwrap().point.y;
                lows.push((foot.planted.y - h - limb.tip.y).abs());
            }
        }
    }
    let worst = lows.iter().copied().fold(0.0, f32::max);
    assert!(!lows.is_empty() && worst < 1e-3, "a planted foot is {worst} m off the ground");
    // The entity stands on the ground under it.
    let t = app.world().get::<Transform>(e).unwrap().translation;
    assert!(t.z > 0.5, "did not walk: {t}");
}

#[test]
fn a_game_can_tick_on_its_own_ground() {
    struct Shelf;
    impl Ground for Shelf {
        fn ray_down(&self, from: Vec3) -> Option<creature::ground::Hit> {
            (from.y >= 0.4).then(|| creature::ground::Hit { point: from.with_y(0.4), normal: Vec3::Y })
        }
    }
    fn tick_on_shelf(time: Res<Time>, mut creatures: CreatureTicks) {
        bevy_creature::tick_creatures(&Shelf, time.delta_secs(), &mut creatures);
    }
    let mut app = app(CreaturePlugin::without_tick());
    app.add_systems(FixedUpdate, tick_on_shelf.in_set(CreatureSystems::Tick));
    let e = spawn(&mut app, Kind::Walking, 2, Transform::default());
    for _ in 0..180 {
        app.update();
    }
    assert!(ticks(&app, e) >= 179);
    // The body eases onto the new ground height.
    let t = app.world().get::<Transform>(e).unwrap().translation;
    assert!((t.y - 0.4).abs() < 1e-4, "the creature stands at {t}, not on the shelf");
}

/// Per-frame horizontal travel of the `root` joint (world space) at 144 frames a second, the
/// fixed step at 60 Hz, walking straight at a constant speed: its coefficient of variation
/// (standard deviation over mean) and its max/min.
fn travel_at_144_hz(interpolated: bool) -> (f32, f32) {
    let mut app = app_at(CreaturePlugin::default(), Duration::from_secs_f64(1.0 / 144.0));
    app.insert_resource(CreatureInterpolation { enabled: interpolated });
    let e = spawn(&mut app, Kind::Walking, 3, Transform::from_rotation(Quat::from_rotation_y(0.3)));
    let r = rig(&app, e);
    app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = 0.8 * r.creature.speed;
    let root = |app: &App| app.world().get::<GlobalTransform>(r.joints[0]).unwrap().translation().xz();
    // Warm-up: the speed eases in (a quarter-second time constant) and the gait settles.
    for _ in 0..3 * 144 {
        app.update();
    }
    let mut last = root(&app);
    let mut travel = Vec::new();
    for _ in 0..2 * 144 {
        app.update();
        let now = root(&app);
        travel.push(now.distance(last));
        last = now;
    }
    let n = travel.len() as f32;
    let mean = travel.iter().sum::<f32>() / n;
    let sd = (travel.iter().map(|d| (d - mean).powi(2)).sum::<f32>() / n).sqrt();
    let (lo, hi) = travel.iter().fold((f32::MAX, 0.0f32), |(lo, hi), &d| (lo.min(d), hi.max(d)));
    assert!((mean * 144.0 - 0.8 * r.creature.speed).abs() < 0.05 * r.creature.speed, "not at speed: {mean}");
    (sd / mean, hi / lo)
}

#[test]
fn interpolation_makes_travel_smooth_at_144_hz() {
    let (cv_on, ratio_on) = travel_at_144_hz(true);
    let (cv_off, ratio_off) = travel_at_144_hz(false);
    eprintln!(
        "per-frame travel of the root at 144 Hz: interpolated sd/mean {cv_on:.5} max/min {ratio_on:.4}; \
         not interpolated sd/mean {cv_off:.3} max/min {ratio_off}"
    );
    assert!(cv_on < 0.1, "interpolated travel varies by {cv_on} (sd/mean)");
    // Without interpolation most frames show no new tick: travel is 0 on some frames, a whole
    // tick's on others.
    assert!(cv_off > 0.5, "uninterpolated travel varies by only {cv_off}: the test cannot tell");
}

/// What a frame draws with interpolation on lies between the last two ticks' poses.
#[test]
fn interpolated_joints_lie_between_the_last_two_ticks() {
    let mut app = app_at(CreaturePlugin::default(), Duration::from_secs_f64(1.0 / 144.0));
    let e = spawn(&mut app, Kind::Flying, 4, Transform::default());
    let r = rig(&app, e);
    app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = r.creature.speed;
    let mut between = 0;
    // The poses of the last two ticks, with their tick counts.
    let mut history: Vec<(u64, Pose)> = Vec::new();
    for _ in 0..400 {
        app.update();
        let a = app.world().get::<CreatureAnimator>(e).unwrap();
        let alpha = app.world().resource::<Time<Fixed>>().overstep_fraction();
        let batch = app.world().resource::<CreatureBatch>();
        let ticks = batch.animator(a).ticks();
        if history.last().is_none_or(|(t, _)| *t != ticks) {
            let pose = batch.pose(a);
            history.push((ticks, Pose { local: pose.local.to_vec(), world: pose.world.to_vec() }));
            if history.len() > 2 {
                history.remove(0);
            }
        }
        if let [(t0, before), (t1, after)] = &history[..]
            && t0 + 1 == *t1
        {
            // Joints below the root: drawn at `alpha` between the two ticks' local transforms.
            for (i, &j) in r.joints.iter().enumerate().skip(1) {
                let t = app.world().get::<Transform>(j).unwrap();
                let want = before.local[i].translation.lerp(after.local[i].translation, alpha);
                assert!((t.translation - want).length() < 1e-5, "{}", r.creature.skeleton.names[i]);
                let q = before.local[i].rotation.lerp(after.local[i].rotation, alpha);
                assert!(same_rotation(t.rotation, q, 1e-6), "{}", r.creature.skeleton.names[i]);
            }
            between += 1;
        }
    }
    assert!(between > 100, "{between} frames checked");
}

#[test]
fn replacing_the_genome_rebuilds_the_creature_where_it_stands() {
    let mut app = app(CreaturePlugin::default());
    let start = Transform::from_xyz(1.0, 0.0, 2.0).with_rotation(Quat::from_rotation_y(0.5));
    let e = spawn(&mut app, Kind::Walking, 5, start);
    let old = rig(&app, e);
    app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = old.creature.speed;
    app.world_mut().get_mut::<CreatureControl>(e).unwrap().turn = 0.3;
    for _ in 0..90 {
        app.update();
    }
    // Something of the game's under the root joint, which the flyer has too.
    let prop = app.world_mut().spawn((Name::new("hat"), Transform::default(), ChildOf(old.joints[0]))).id();
    let (position, yaw) = {
        let a = animator(&app, e);
        (a.position, a.yaw)
    };
    assert!(position.distance(start.translation) > 0.5, "did not walk");

    let flyer = CreatureGenome::sample(Kind::Flying, 7);
    app.world_mut().entity_mut(e).insert(flyer.clone());
    app.world_mut().flush();
    let new = rig(&app, e);
    let w = app.world();
    assert_eq!(new.creature.genome, flyer.0);
    let want = creature::build(&flyer.0);
    let names: Vec<&str> = new.joints.iter().map(|&j| w.get::<Name>(j).unwrap().as_str()).collect();
    let want_names: Vec<&str> = want.skeleton.names.iter().map(String::as_str).collect();
    assert_eq!(names, want_names, "joints are not the flyer's");
    assert_ne!(new.joints.len(), old.joints.len());
    for &j in old.joints.iter().chain(&old.sockets) {
        assert!(w.get_entity(j).is_err(), "an old joint or socket is still there");
    }
    let mut all = app.world_mut().query::<&CreatureJoint>();
    assert_eq!(all.iter(app.world()).count(), want.skeleton.len(), "joint entities are the flyer's only");
    let w = app.world();
    assert_eq!(w.get::<ChildOf>(new.joints[0]).map(ChildOf::parent), Some(e));
    assert_eq!(w.get::<ChildOf>(prop).map(ChildOf::parent), Some(new.joints[0]), "the prop was not carried over");
    assert_eq!(w.get::<SkinnedMesh>(e).unwrap().joints, new.joints);
    let mesh = w.resource::<Assets<Mesh>>().get(&w.get::<Mesh3d>(e).unwrap().0).unwrap();
    assert_eq!(mesh.count_vertices(), 3 * want.mesh.triangles.len());
    assert_eq!(w.get::<Name>(e).map(Name::as_str), Some("creature_flying"));
    // Where it stood, facing where it faced, with the same controls.
    let a = animator(&app, e);
    assert_eq!((a.position.xz(), a.yaw), (position.xz(), yaw));
    assert_eq!(a.ticks(), 0);
    let t = *w.get::<Transform>(e).unwrap();
    assert_eq!(t.translation.xz(), position.xz());
    assert!((t.rotation * Vec3::Z).dot(Vec3::new(yaw.sin(), 0.0, yaw.cos())) > 0.9999);
    assert_eq!(w.get::<CreatureControl>(e).unwrap().forward, old.creature.speed);

    // It goes on animating as a flyer.
    let wing = new.joints[want.skeleton.names.iter().position(|n| n.starts_with("wing")).expect("no wing")];
    let mut wing_rotations = Vec::new();
    for _ in 0..120 {
        app.update();
        wing_rotations.push(app.world().get::<Transform>(wing).unwrap().rotation);
    }
    assert!(ticks(&app, e) >= 119);
    let a = animator(&app, e);
    assert!(a.position.distance(position) > 0.3 * want.speed, "the flyer did not move");
    let spread = wing_rotations.iter().map(|q| q.angle_between(wing_rotations[0])).fold(0.0, f32::max);
    assert!(spread > 0.1, "the wing does not flap");
    for &j in &new.joints {
        assert!(app.world().get::<GlobalTransform>(j).unwrap().to_matrix().is_finite());
    }
}

#[test]
fn changing_the_genome_in_place_rebuilds_too() {
    let mut app = app(CreaturePlugin::default());
    let e = spawn(&mut app, Kind::Swimming, 2, Transform::from_xyz(0.0, 0.0, 3.0));
    let old = rig(&app, e);
    let walker = Genome::sample(Kind::Walking, 9);
    app.world_mut().get_mut::<CreatureGenome>(e).unwrap().0 = walker.clone();
    app.update();
    let new = rig(&app, e);
    assert_eq!(new.creature.genome, walker);
    assert_eq!(new.joints.len(), new.creature.skeleton.len());
    assert!(old.joints.iter().all(|&j| app.world().get_entity(j).is_err()));
    // Setting the same genome again changes nothing.
    app.world_mut().get_mut::<CreatureGenome>(e).unwrap().0 = walker.clone();
    app.world_mut().entity_mut(e).insert(CreatureGenome(walker));
    app.update();
    assert_eq!(rig(&app, e).joints, new.joints);
    // A bad genome is an error; a good one after it builds again.
    let mut bad = Genome::sample(Kind::Walking, 1);
    bad.scale = 50.0;
    app.world_mut().entity_mut(e).insert(CreatureGenome(bad));
    app.update();
    assert!(app.world().get::<CreatureBuildError>(e).is_some());
    assert!(app.world().get::<CreatureRig>(e).is_none(), "a creature of a bad genome left standing");
    let mut joints = app.world_mut().query::<&CreatureJoint>();
    assert_eq!(joints.iter(app.world()).count(), 0);
    app.world_mut().entity_mut(e).insert(CreatureGenome::sample(Kind::Flying, 3));
    app.update();
    assert!(app.world().get::<CreatureBuildError>(e).is_none());
    assert_eq!(rig(&app, e).creature.kind(), Kind::Flying);
}

#[test]
fn removing_the_genome_takes_the_creature_apart() {
    let mut app = app(CreaturePlugin::default());
    let e = spawn(&mut app, Kind::Walking, 6, Transform::default());
    let other = spawn(&mut app, Kind::Flying, 1, Transform::from_xyz(5.0, 0.0, 0.0));
    let r = rig(&app, e);
    let prop = app.world_mut().spawn((Transform::default(), ChildOf(r.joints[0]))).id();
    for _ in 0..30 {
        app.update();
    }
    app.world_mut().entity_mut(e).remove::<CreatureGenome>();
    for _ in 0..3 {
        app.update();
    }
    let w = app.world();
    assert!(r.joints.iter().chain(&r.sockets).chain([&prop]).all(|&j| w.get_entity(j).is_err()));
    let mut joints = app.world_mut().query::<&CreatureJoint>();
    let left: Vec<Entity> = joints.iter(app.world()).map(|j| j.creature).collect();
    assert_eq!(left.len(), rig(&app, other).joints.len(), "joints left behind");
    assert!(left.iter().all(|&c| c == other));
    let mut sockets = app.world_mut().query::<&CreatureSocket>();
    assert!(sockets.iter(app.world()).all(|s| s.creature == other));
    let w = app.world();
    let entity = w.entity(e);
    assert!(!entity.contains::<CreatureRig>() && !entity.contains::<CreatureAnimator>());
    assert!(!entity.contains::<CreatureControl>() && !entity.contains::<Mesh3d>());
    assert!(!entity.contains::<SkinnedMesh>());
    assert!(entity.contains::<Transform>(), "the entity itself stays");
    // Despawning a creature takes its joints with it, and nothing panics.
    app.world_mut().entity_mut(other).despawn();
    app.update();
    let mut joints = app.world_mut().query::<&CreatureJoint>();
    assert_eq!(joints.iter(app.world()).count(), 0);
}

/// Rolling ground that ends at `x = 2`: beyond, rays miss (`None`) or hit at `beyond`.
struct Ends {
    field: HeightFieldGround,
    beyond: Option<f32>,
}

impl Ground for Ends {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        if from.x <= 2.0 {
            self.field.ray_down(from)
        } else {
            self.beyond.map(|y| Hit { point: from.with_y(y), normal: Vec3::splat(y) })
        }
    }
}

#[test]
fn creatures_walk_off_a_ground_with_no_answer_and_stay_finite_for_20_s() {
    for beyond in [None, Some(f32::NAN), Some(f32::INFINITY)] {
        let field = HeightFieldGround::new(HeightField::rolling(20.0, 0.5, 0.25));
        let mut app = app(CreaturePlugin::default());
        app.insert_resource(CreatureGround::new(Ends { field, beyond }));
        let facing_x = Transform::from_rotation(Quat::from_rotation_y(std::f32::consts::FRAC_PI_2));
        let creatures: Vec<Entity> = Kind::ALL
            .into_iter()
            .enumerate()
            .map(|(k, kind)| spawn(&mut app, kind, 2, facing_x.with_translation(Vec3::new(0.0, 0.0, 3.0 * k as f32))))
            .collect();
        for &e in &creatures {
            let speed = rig(&app, e).creature.speed;
            app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = speed;
        }
        for frame in 0..20 * 60 {
            app.update();
            for &e in &creatures {
                let r = rig(&app, e);
                let w = app.world();
                assert!(w.get::<Transform>(e).unwrap().is_finite(), "{beyond:?}, frame {frame}: entity");
                for &j in r.joints.iter().chain(&r.sockets) {
                    let g = w.get::<GlobalTransform>(j).unwrap();
                    assert!(g.to_matrix().is_finite(), "{beyond:?}, frame {frame}: {}", r.creature.kind());
                }
            }
        }
        for &e in &creatures {
            let x = animator(&app, e).position.x;
            assert!(x > 6.0, "{beyond:?}: only walked to x = {x}");
        }
    }
}

/// The normals of entity `e`'s mesh asset.
fn mesh_normals(app: &App, e: Entity) -> Vec<[f32; 3]> {
    let w = app.world();
    let handle = &w.get::<Mesh3d>(e).expect("no Mesh3d").0;
    let mesh = w.resource::<Assets<Mesh>>().get(handle).expect("mesh asset missing");
    match mesh.attribute(Mesh::ATTRIBUTE_NORMAL) {
        Some(bevy::mesh::VertexAttributeValues::Float32x3(n)) => n.clone(),
        other => panic!("normals: {other:?}"),
    }
}

#[test]
fn style_chooses_the_shading_and_a_change_re_meshes_in_place() {
    use bevy_creature::creature::Style;
    let mut app = app(CreaturePlugin::default());
    let genome = CreatureGenome::sample(Kind::Walking, 3);
    let e = app.world_mut().spawn((genome, CreatureStyle(Style::Smooth))).id();
    app.update();
    let c = rig(&app, e).creature;
    let want =
        |style: Style| -> Vec<[f32; 3]> { c.mesh.styled_corners(style).iter().map(|k| k.normal.to_array()).collect() };
    let (flat, smooth) = (want(Style::Lowpoly), want(Style::Smooth));
    assert_ne!(flat, smooth, "the two styles shade differently");
    assert_eq!(mesh_normals(&app, e), smooth, "spawned smooth");
    let joints = rig(&app, e).joints;
    let ticked = ticks(&app, e);
    // A change of style re-meshes the creature and keeps everything else.
    app.world_mut().get_mut::<CreatureStyle>(e).unwrap().0 = Style::Lowpoly;
    app.update();
    assert_eq!(mesh_normals(&app, e), flat, "re-meshed flat");
    assert_eq!(rig(&app, e).joints, joints, "same joints");
    assert!(ticks(&app, e) > ticked, "the same animator ticks on");
    // Without a style, a creature is flat shaded.
    let plain = spawn(&mut app, Kind::Walking, 3, Transform::default());
    assert_eq!(mesh_normals(&app, plain), flat);
    // Adding a style to a creature that is there already re-meshes it.
    app.world_mut().entity_mut(plain).insert(CreatureStyle(Style::Smooth));
    app.update();
    assert_eq!(mesh_normals(&app, plain), smooth);
}
