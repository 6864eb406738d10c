//! Renders creatures headless (Mesa's lavapipe where there is no GPU) through the lab's own
//! headless code and checks the pictures: something is drawn, and the creature fills a
//! sensible share of the frame it is framed in.

#[path = "../examples/lab/headless.rs"]
#[allow(dead_code)]
mod headless;
#[path = "../examples/lab/scene.rs"]
#[allow(dead_code)]
mod scene;

use bevy::prelude::*;
use bevy_creature::creature::Kind;

#[test]
fn a_headless_screenshot_shows_the_creature() {
    let (w, h) = (192, 160);
    let mut app = headless::app();
    // Light only, no terrain: everything that is not sky is creature.
    app.add_systems(Startup, |mut commands: Commands| scene::spawn_lights(&mut commands, false));
    app.add_systems(FixedUpdate, scene::walk_on(0.8).before(bevy_creature::CreatureSystems::Tick));
    headless::ready(&mut app);
    let target = headless::target(&mut app, w, h);
    headless::spawn_camera(&mut app, &target, (0, 0, w, h), 0);
    let mut shares = Vec::new();
    // The walker last: the debug check below draws its feet and support polygon.
    for (i, kind) in [Kind::Swimming, Kind::Flying, Kind::Walking].into_iter().enumerate() {
        if i > 0 {
            // One creature at a time in front of the camera.
            let world = app.world_mut();
            let old: Vec<Entity> = world.query_filtered::<Entity, With<scene::Subject>>().iter(world).collect();
            for e in old {
                world.entity_mut(e).despawn();
            }
        }
        headless::spawn_subject(&mut app, kind, 5, 0, Vec3::ZERO);
        let image = headless::shoot(&mut app, &target, 30).unwrap_or_else(|e| panic!("{kind}: {e}"));
        assert_eq!((image.width(), image.height()), (w, h));
        let sky = headless::corner(&image);
        let share = headless::coverage(&image, sky);
        shares.push((kind, share));
    }
    // Debug drawing shows: the same moment (the clock does not run) with gizmos on has more
    // drawn pixels than without (the support polygon and feet lie outside the body).
    let plain = headless::shoot(&mut app, &target, 0).unwrap();
    let plain = headless::coverage(&plain, headless::corner(&plain));
    app.world_mut().resource_mut::<bevy_creature::CreatureDebug>().enabled = true;
    let mut with_debug = 0.0;
    for _ in 0..10 {
        // The gizmo pipeline compiles in the background on first use.
        let image = headless::shoot(&mut app, &target, 0).unwrap();
        with_debug = headless::coverage(&image, headless::corner(&image));
        if with_debug > plain + 0.002 {
            break;
        }
    }
    assert!(with_debug > plain + 0.002, "debug drawing added nothing: {plain} -> {with_debug}");
    for (kind, share) in shares {
        // Framed by its bounding sphere, a creature covers well under the whole frame but far
        // more than a speck.
        assert!((0.04..0.75).contains(&share), "{kind}: the creature covers {:.1}% of the picture", 100.0 * share);
    }
}
