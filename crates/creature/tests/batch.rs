//! The batched runtime gives the single animator's poses, bit for bit, whatever the number
//! of threads, and keeps each creature's state through additions and removals.

use std::sync::Arc;

use creature::anim::batch::{AnimatorBatch, CHUNK, Instance};
use creature::{Animator, Control, Creature, Flat, Genome, Kind, Pose, build};
use glam::Vec3;

/// Every kind, several layouts of each.
fn creatures() -> Vec<Arc<Creature>> {
    Kind::ALL.into_iter().flat_map(|k| (0..5).map(move |s| Arc::new(build(&Genome::sample(k, s))))).collect()
}

/// Instance `i`'s control at tick `t`: speeds and turns that change over the run.
fn control(c: &Creature, i: usize, t: usize) -> Control {
    let phase = (t / 40 + i) % 4;
    let forward = c.speed * [0.0, 0.5, 1.0, 1.3][phase];
    let turn = [0.0, 0.6, -0.4, 0.2][(t / 55 + i) % 4];
    Control { forward, turn }
}

struct Single {
    c: Arc<Creature>,
    a: Animator,
    pose: Pose,
}

fn same(batch: &AnimatorBatch, id: Instance, s: &Single, what: &str) {
    assert_eq!(batch.local(id), &s.pose.local[..], "{what}: locals differ");
    assert_eq!(batch.world(id), &s.pose.world[..], "{what}: worlds differ");
    assert_eq!(batch.feet(id), s.a.feet(), "{what}: feet differ");
    let b = batch.animator(id);
    assert_eq!((b.position, b.yaw, b.ticks()), (s.a.position, s.a.yaw, s.a.ticks()), "{what}: root differs");
}

#[test]
fn a_batch_gives_the_single_animators_poses_bit_for_bit() {
    let ground = creature::HeightField::rolling(120.0, 0.5, 0.25);
    let cs = creatures();
    let mut batch = AnimatorBatch::new();
    let mut singles = Vec::new();
    let mut ids = Vec::new();
    // Three of each creature, so groups hold several rows.
    for (i, c) in cs.iter().cycle().take(3 * cs.len()).enumerate() {
        let at = Vec3::new(4.0 * (i % 9) as f32, 0.0, 4.0 * (i / 9) as f32);
        let yaw = 0.3 * i as f32;
        ids.push(batch.add(c.clone(), &ground, at, yaw));
        let mut a = Animator::new(c, &ground);
        a.position = at;
        a.yaw = yaw;
        a.reset(c, &ground);
        singles.push(Single { c: c.clone(), a, pose: Pose::rest(c) });
    }
    assert_eq!(batch.len(), 3 * cs.len());
    assert!(batch.groups() > 3, "several layouts: {}", batch.groups());
    for t in 0..240 {
        for (i, (&id, s)) in ids.iter().zip(&mut singles).enumerate() {
            let k = control(&s.c, i, t);
            batch.set_control(id, k);
            // Flyers land and take off again; heads look at a point for a while.
            if t == 100 && i % 2 == 0 {
                batch.land(id);
                s.a.land();
            }
            if t == 180 {
                batch.take_off(id);
                s.a.take_off();
            }
            let look = (t > 60 && t < 120).then_some(Vec3::new(0.0, 1.0, 10.0));
            batch.look_at(id, look);
            s.a.look_at(look);
            s.a.tick(&s.c, &ground, k, &mut s.pose);
        }
        if t % 2 == 0 { batch.tick(&ground) } else { batch.tick_serial(&ground) }
    }
    for (i, (&id, s)) in ids.iter().zip(&singles).enumerate() {
        same(&batch, id, s, &format!("instance {i} ({} {:?})", s.c.kind(), s.c.genome.seed));
    }
    // Moving and putting down creatures goes through the same code.
    for (i, (&id, s)) in ids.iter().zip(&mut singles).enumerate().step_by(3) {
        let at = Vec3::new(-5.0, 0.0, i as f32);
        batch.teleport(id, &ground, at, 1.0);
        s.a.position = at;
        s.a.yaw = 1.0;
        s.a.reset(&s.c, &ground);
        batch.land_now(id, &ground);
        s.a.land_now(&s.c, &ground);
    }
    for t in 0..30 {
        for (i, (&id, s)) in ids.iter().zip(&mut singles).enumerate() {
            let k = control(&s.c, i, t);
            batch.set_control(id, k);
            s.a.tick(&s.c, &ground, k, &mut s.pose);
        }
        batch.tick(&ground);
    }
    for (i, (&id, s)) in ids.iter().zip(&singles).enumerate() {
        same(&batch, id, s, &format!("after teleports, instance {i}"));
    }
}

#[test]
fn the_same_bits_on_any_number_of_threads() {
    let ground = Flat::default();
    let walker = Arc::new(build(&Genome::sample(Kind::Walking, 3)));
    let swimmer = Arc::new(build(&Genome::sample(Kind::Swimming, 3)));
    // Groups longer than a chunk, so the parallel tick really splits them.
    let make = || {
        let mut b = AnimatorBatch::new();
        for i in 0..(3 * CHUNK + 5) {
            let c = if i % 3 == 0 { &swimmer } else { &walker };
            let id = b.add(c.clone(), &ground, Vec3::new(i as f32, 0.0, 0.0), 0.0);
            b.set_control(id, Control { forward: c.speed * (i % 7) as f32 / 6.0, turn: 0.1 * (i % 5) as f32 });
        }
        b
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut b = make();
        pool.install(|| {
            for _ in 0..90 {
                b.advance(&ground, 1.0 / 60.0);
            }
        });
        b
    };
    let one = run(1);
    let ids: Vec<Instance> = one.instances().collect();
    assert_eq!(ids.len(), 3 * CHUNK + 5);
    assert_eq!(one.animator(ids[0]).ticks(), 90);
    for threads in [2, 3, 8] {
        let many = run(threads);
        for &id in &ids {
            assert_eq!(one.world(id), many.world(id), "{threads} threads, {id:?}");
            assert_eq!(one.local(id), many.local(id), "{threads} threads, {id:?}");
        }
    }
    // Runs ticked on threads of our own, in reverse order, give the same bits too.
    let mut own = make();
    for _ in 0..90 {
        let runs = own.runs();
        assert!(runs.iter().all(|r| !r.is_empty() && r.len() <= CHUNK));
        assert_eq!(runs.iter().map(|r| r.len()).sum::<usize>(), ids.len());
        std::thread::scope(|s| {
            for run in runs.into_iter().rev() {
                s.spawn(|| run.tick(&ground));
            }
        });
    }
    for &id in &ids {
        assert_eq!(one.world(id), own.world(id), "own runs, {id:?}");
        assert_eq!(one.animator(id).ticks(), own.animator(id).ticks());
    }
}

#[test]
fn removing_creatures_keeps_the_others_state() {
    let ground = Flat::default();
    let cs = creatures();
    let mut batch = AnimatorBatch::new();
    let mut kept = AnimatorBatch::new();
    let mut pairs = Vec::new();
    for (i, c) in cs.iter().cycle().take(40).enumerate() {
        let at = Vec3::new(3.0 * i as f32, 0.0, 0.0);
        let id = batch.add(c.clone(), &ground, at, 0.0);
        let k = Control { forward: c.speed * 0.8, turn: 0.3 };
        batch.set_control(id, k);
        // The survivors, in a batch of their own that never sees the removed ones.
        if i % 3 != 1 {
            let kid = kept.add(c.clone(), &ground, at, 0.0);
            kept.set_control(kid, k);
            pairs.push((id, Some(kid)));
        } else {
            pairs.push((id, None));
        }
    }
    for t in 0..120 {
        if t == 50 {
            for &(id, k) in &pairs {
                if k.is_none() {
                    assert!(batch.remove(id));
                    assert!(!batch.contains(id) && !batch.remove(id));
                }
            }
        }
        // The removed ones tick with the rest until they go; the survivors' twins never
        // share a batch with them.
        batch.tick(&ground);
        kept.tick(&ground);
    }
    assert_eq!(batch.len(), kept.len());
    for &(id, k) in &pairs {
        if let Some(k) = k {
            assert_eq!(batch.world(id), kept.world(k));
            assert_eq!(batch.animator(id).position, kept.animator(k).position);
        }
    }
    // A freed slot is reused by the next creature added.
    let c = cs[0].clone();
    let new = batch.add(c, &ground, Vec3::ZERO, 0.0);
    assert!(pairs.iter().any(|&(id, k)| k.is_none() && id == new));
    assert_eq!(batch.instances().count(), batch.len());
}
