//! The plugin under `MinimalPlugins` (no rendering): spawning, driving, and agreement with the
//! core animator.

use std::time::Duration;

use bevy::mesh::skinning::SkinnedMesh;
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_creature::creature::{self, Animator, Control, Flat, Genome, Ground, HeightField, Kind, LimbKind, Pose};
use bevy_creature::prelude::*;
use bevy_creature::{CreatureBuildError, CreatureJoint, CreatureSocket, CreatureTicks, HeightFieldGround};

fn step() -> Duration {
    Duration::from_secs_f64(1.0 / 60.0)
}

/// A headless app that advances exactly one 60 Hz fixed step per `update`.
fn app(plugin: CreaturePlugin) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, AssetPlugin::default(), bevy::mesh::MeshPlugin, TransformPlugin, plugin))
        .insert_resource(Time::<Fixed>::from_duration(step()))
        .insert_resource(TimeUpdateStrategy::ManualDuration(step()));
    app
}

fn spawn(app: &mut App, kind: Kind, seed: u64, at: Transform) -> Entity {
    let e = app.world_mut().spawn((CreatureGenome::sample(kind, seed), at)).id();
    app.update();
    e
}

fn rig(app: &App, e: Entity) -> CreatureRig {
    app.world().get::<CreatureRig>(e).expect("no CreatureRig: the creature was not built").clone()
}

fn ticks(app: &App, e: Entity) -> u64 {
    app.world().get::<CreatureAnimator>(e).expect("no animator").animator().ticks()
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
        let mut app = app(CreaturePlugin::default());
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
        let pose = &app.world().get::<CreatureAnimator>(e).unwrap().pose().world[0];
        assert!((root - Vec3::from(pose.translation)).length() < 1e-4);
    }
}

/// The plugin's joints against the core animator run by hand with the same inputs.
#[test]
fn joint_transforms_equal_the_core_pose() {
    for kind in Kind::ALL {
        let seed = 11;
        let mut app = app(CreaturePlugin::default());
        let start = Transform::from_xyz(0.5, 0.0, 0.25).with_rotation(Quat::from_rotation_y(-1.0));
        let e = spawn(&mut app, kind, seed, start);
        let c = rig(&app, e).creature;
        let control = Control { forward: 0.7 * c.speed, turn: 0.4 };
        *app.world_mut().get_mut::<CreatureControl>(e).unwrap() =
            CreatureControl { forward: control.forward, turn: control.turn };
        for _ in 0..150 {
            app.update();
        }

        let mut core = Animator::new(&c, &Flat::default());
        core.position = Vec3::new(0.5, 0.0, 0.25);
        core.yaw = -1.0;
        core.reset(&c, &Flat::default());
        let mut pose = Pose::rest(&c);
        for _ in 0..ticks(&app, e) {
            core.tick(&c, &Flat::default(), control, &mut pose);
        }

        let r = rig(&app, e);
        let w = app.world();
        let entity = *w.get::<Transform>(e).unwrap();
        for (i, &j) in r.joints.iter().enumerate() {
            let t = *w.get::<Transform>(j).unwrap();
            if i == 0 {
                // The root joint is relative to the creature entity, which carries the root motion.
                let composed = entity * t;
                let want = pose.local[0];
                assert!((composed.translation - want.translation).length() < 1e-5, "{kind}: root");
                assert!(composed.rotation.angle_between(want.rotation) < 1e-5, "{kind}: root");
            } else {
                assert_eq!(t.translation, pose.local[i].translation, "{kind}: {}", c.skeleton.names[i]);
                assert_eq!(t.rotation, pose.local[i].rotation, "{kind}: {}", c.skeleton.names[i]);
            }
            let g = w.get::<GlobalTransform>(j).unwrap().affine();
            let want = pose.world[i];
            assert!(
                (g.translation - want.translation).length() < 1e-4,
                "{kind}: world position of {}",
                c.skeleton.names[i]
            );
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
        for (limb, foot) in c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).zip(a.animator().feet()) {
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
