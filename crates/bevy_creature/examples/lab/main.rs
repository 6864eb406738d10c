//! The creature lab: one procedural creature on uneven terrain, driven by the keyboard.
//!
//! ```text
//! cargo run --release -p bevy_creature --example lab                  # a window
//! cargo run --release -p bevy_creature --example lab -- --seed 7 --kind flying
//! cargo run --release -p bevy_creature --example lab -- --seed 7 --kind walking --screenshot out.png [--frames 90]
//! cargo run --release -p bevy_creature --example lab -- --kind walking --sheet sheet.png --count 12
//! ```
//!
//! Keys: `W` / `↑` walk forward, `A` / `←` and `D` / `→` turn, `Shift` hurry, `E` / `Q` faster
//! and slower through the gaits (walk, trot, gallop… as the creature's legs allow; the line at
//! the top shows the gait and its Froude number), `N` / `Space` a new random creature, `1` `2` `3` walking, flying, swimming, `G` debug drawing. Drag
//! with the mouse to orbit, scroll to zoom.
//!
//! `--screenshot` and `--sheet` render with no window, on a machine with no GPU too (Mesa's
//! lavapipe: `apt-get install mesa-vulkan-drivers libvulkan1`).

mod headless;
mod scene;

use std::path::PathBuf;
use std::process::ExitCode;

use bevy::input::mouse::{AccumulatedMouseMotion, AccumulatedMouseScroll};
use bevy::prelude::*;
use bevy_creature::creature::Kind;
use bevy_creature::prelude::*;
use clap::Parser;

use scene::Subject;

/// The creature lab: an interactive window, or pictures with no window.
#[derive(Parser, Debug)]
#[command(name = "lab", about)]
struct Args {
    /// Seed of the (first) creature.
    #[arg(long, default_value_t = 42)]
    seed: u64,
    /// Kind: walking, flying or swimming.
    #[arg(long, default_value = "walking", value_parser = scene::parse_kind)]
    kind: Kind,
    /// Render one picture to this PNG with no window, then exit.
    #[arg(long, value_name = "PNG", conflicts_with = "sheet")]
    screenshot: Option<PathBuf>,
    /// Render a contact sheet of `--count` creatures to this PNG with no window, then exit.
    #[arg(long, value_name = "PNG")]
    sheet: Option<PathBuf>,
    /// Creatures on the contact sheet (seeds `--seed` onwards).
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u16).range(1..=64))]
    count: u16,
    /// Fixed steps (1/60 s) of motion before a picture is taken.
    #[arg(long, default_value_t = 90, value_parser = clap::value_parser!(u32).range(0..=36_000))]
    frames: u32,
    /// Picture size for `--screenshot`, pixels.
    #[arg(long, default_value_t = 960, value_parser = clap::value_parser!(u32).range(16..=4096))]
    width: u32,
    /// Picture height for `--screenshot`, pixels.
    #[arg(long, default_value_t = 540, value_parser = clap::value_parser!(u32).range(16..=4096))]
    height: u32,
    /// Draw the debug gizmos (bones, sockets, feet, support polygon, centre of mass) in
    /// `--screenshot` and `--sheet` pictures.
    #[arg(long)]
    debug: bool,
    /// Tile size of the contact sheet, pixels.
    #[arg(long, default_value_t = 320, value_parser = clap::value_parser!(u32).range(32..=1024))]
    tile: u32,
}

fn main() -> ExitCode {
    let args = match Args::try_parse() {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    // A picture takes seconds to render: refuse an unwritable place before, not after.
    for path in args.screenshot.iter().chain(&args.sheet) {
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        if !dir.is_dir() {
            eprintln!("lab: {}: the folder {} does not exist", path.display(), dir.display());
            return ExitCode::FAILURE;
        }
        if path.is_dir() {
            eprintln!("lab: {}: is a folder, not a file name", path.display());
            return ExitCode::FAILURE;
        }
    }
    let result = if let Some(path) = &args.screenshot {
        headless::screenshot(args.kind, args.seed, args.frames, (args.width, args.height), args.debug, path)
    } else if let Some(path) = &args.sheet {
        headless::sheet(args.kind, args.seed, usize::from(args.count), args.frames, args.tile, args.debug, path)
    } else {
        window(args.kind, args.seed);
        Ok(())
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("lab: {e}");
            ExitCode::FAILURE
        }
    }
}

/// What the window shows now.
#[derive(Resource, Clone, Copy, Debug)]
struct Lab {
    kind: Kind,
    seed: u64,
    /// Forward speed with `W`, as a share of the creature's cruising speed (`E` / `Q`).
    pace: f32,
}

/// How much `E` and `Q` change the pace.
const PACE_STEP: f32 = 0.25;

/// The on-screen line.
#[derive(Component)]
struct Info;

/// The orbit camera: angles and distance around a focus that follows the creature.
#[derive(Component, Debug)]
struct Orbit {
    yaw: f32,
    pitch: f32,
    distance: f32,
    focus: Vec3,
}

fn window(kind: Kind, seed: u64) {
    let ground = scene::terrain();
    App::new()
        .add_plugins(DefaultPlugins.set(WindowPlugin {
            primary_window: Some(Window { title: "creature lab".into(), ..default() }),
            ..default()
        }))
        .add_plugins(CreaturePlugin::default())
        .insert_resource(CreatureGround::new(ground.clone()))
        .insert_resource(ClearColor(scene::SKY))
        .insert_resource(Time::<Fixed>::from_hz(60.0))
        .insert_resource(Lab { kind, seed, pace: 1.0 })
        .add_systems(
            Startup,
            move |mut commands: Commands,
                  mut meshes: ResMut<Assets<Mesh>>,
                  mut materials: ResMut<Assets<StandardMaterial>>| {
                scene::spawn_world(&mut commands, &mut meshes, &mut materials, &ground, true);
                commands.spawn((
                    Camera3d::default(),
                    Orbit { yaw: 0.7, pitch: 0.35, distance: 4.0, focus: Vec3::ZERO },
                    Transform::default(),
                ));
                commands.spawn((
                    Text::new(""),
                    TextFont::from_font_size(15.0),
                    TextColor(Color::srgb(0.05, 0.08, 0.12)),
                    Node { position_type: PositionType::Absolute, top: px(10.0), left: px(12.0), ..default() },
                    Info,
                ));
            },
        )
        .add_systems(PostStartup, spawn_current)
        .add_systems(Update, (keys, describe, orbit).chain())
        .run();
}

/// Spawns the creature `Lab` names, where the previous one stood (or at the origin).
/// Swimmers swim in water: a seabed and a surface above them, gone with them.
fn spawn_current(
    mut commands: Commands,
    lab: Res<Lab>,
    old: Query<(Entity, &Transform), With<Subject>>,
    water: Query<Entity, With<scene::Water>>,
    cameras: Query<Entity, With<Camera3d>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let mut at = Transform::default();
    for (e, t) in &old {
        at = *t;
        commands.entity(e).despawn();
    }
    for e in &water {
        commands.entity(e).despawn();
    }
    let genome = CreatureGenome::sample(lab.kind, lab.seed);
    for camera in &cameras {
        commands.entity(camera).remove::<DistanceFog>();
    }
    if lab.kind == Kind::Swimming {
        let c = bevy_creature::creature::build(&genome.0);
        scene::spawn_water(&mut commands, &mut meshes, &mut materials, &scene::terrain(), &c);
        for camera in &cameras {
            commands.entity(camera).insert(scene::water_fog(&c));
        }
    }
    commands.spawn((genome, at, Subject { index: 0, seed: lab.seed }));
}

/// The next seed after `s` (SplitMix64), so a session's "new creature" sequence repeats.
fn next_seed(s: u64) -> u64 {
    let mut z = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    (z ^ (z >> 31)) % 1_000_000
}

fn keys(
    input: Res<ButtonInput<KeyCode>>,
    mut lab: ResMut<Lab>,
    mut debug: ResMut<CreatureDebug>,
    mut creatures: Query<(&mut CreatureControl, &CreatureRig), With<Subject>>,
    mut commands: Commands,
) {
    let pressed = |keys: &[KeyCode]| input.any_pressed(keys.iter().copied());
    let just = |keys: &[KeyCode]| input.any_just_pressed(keys.iter().copied());
    // E and Q step the pace (a share of the creature's cruising speed) up and down through
    // its gaits, up to its top speed.
    if just(&[KeyCode::KeyE]) {
        lab.pace += PACE_STEP;
    }
    if just(&[KeyCode::KeyQ]) {
        lab.pace = (lab.pace - PACE_STEP).max(PACE_STEP);
    }
    for (mut control, rig) in &mut creatures {
        let c = &rig.creature;
        let top = (c.motion.top_speed / c.speed.max(1e-3)).max(1.0);
        lab.pace = lab.pace.min(top);
        let hurry = if pressed(&[KeyCode::ShiftLeft, KeyCode::ShiftRight]) { 1.0 } else { 0.6 };
        let pace = (hurry * lab.pace).min(top);
        control.forward = if pressed(&[KeyCode::KeyW, KeyCode::ArrowUp]) { pace * c.speed } else { 0.0 };
        let left = f32::from(u8::from(pressed(&[KeyCode::KeyA, KeyCode::ArrowLeft])));
        let right = f32::from(u8::from(pressed(&[KeyCode::KeyD, KeyCode::ArrowRight])));
        control.turn = 1.2 * (left - right);
        // L lands a flyer and takes it off again.
        if just(&[KeyCode::KeyL]) {
            control.land = !control.land;
        }
    }
    let before = *lab;
    if just(&[KeyCode::KeyN, KeyCode::Space]) {
        lab.seed = next_seed(lab.seed);
    }
    for (key, kind) in
        [(KeyCode::Digit1, Kind::Walking), (KeyCode::Digit2, Kind::Flying), (KeyCode::Digit3, Kind::Swimming)]
    {
        if input.just_pressed(key) {
            lab.kind = kind;
        }
    }
    if just(&[KeyCode::KeyG]) {
        debug.enabled = !debug.enabled;
    }
    if lab.seed != before.seed || lab.kind != before.kind {
        commands.run_system_cached(spawn_current);
    }
}

fn describe(
    lab: Res<Lab>,
    batch: Res<CreatureBatch>,
    creatures: Query<(&Subject, &CreatureRig, &CreatureAnimator, &CreatureControl)>,
    mut info: Query<&mut Text, With<Info>>,
) {
    for (subject, rig, anim, control) in &creatures {
        let c = &rig.creature;
        let a = batch.animator(anim);
        let gait = match a.gait_name(c) {
            Some(name) => format!(
                "gait {}, Froude {:.2}, {:.2} m/s (pace {:.2} x cruise, top {:.2} m/s)",
                name.name(),
                a.froude(),
                control.forward,
                lab.pace,
                c.motion.top_speed
            ),
            None => format!("{:.2} m/s (pace {:.2} x cruise)", control.forward, lab.pace),
        };
        let line = format!(
            "{}\n{gait}\nW or Up: walk | A D or Left Right: turn | Shift: hurry | E Q: faster, slower | N or Space: new creature | 1 2 3: walking flying swimming | L: land, take off | G: debug | drag: orbit | scroll: zoom",
            scene::describe(c, subject.seed)
        );
        for mut text in &mut info {
            if text.0 != line {
                text.0.clone_from(&line);
            }
        }
    }
}

/// The lab's creature, for the camera.
type SubjectQuery<'w, 's> = Query<'w, 's, (&'static Transform, &'static CreatureRig), (With<Subject>, Without<Orbit>)>;

fn orbit(
    time: Res<Time>,
    buttons: Res<ButtonInput<MouseButton>>,
    motion: Res<AccumulatedMouseMotion>,
    scroll: Res<AccumulatedMouseScroll>,
    subjects: SubjectQuery,
    mut cameras: Query<(&mut Orbit, &mut Transform)>,
) {
    let Some((at, rig)) = subjects.iter().next() else { return };
    let (lo, hi) = rig.creature.mesh.bounds();
    let size = (hi - lo).length();
    let target = at.translation + Vec3::Y * (0.5 * (lo.y + hi.y));
    for (mut o, mut t) in &mut cameras {
        if buttons.pressed(MouseButton::Left) || buttons.pressed(MouseButton::Right) {
            o.yaw -= 0.006 * motion.delta.x;
            o.pitch = (o.pitch + 0.006 * motion.delta.y).clamp(-0.1, 1.4);
        }
        o.distance = (o.distance * (1.0 - 0.1 * scroll.delta.y)).clamp(0.6 * size, 40.0 * size.max(0.1));
        if o.focus == Vec3::ZERO {
            o.distance = 2.2 * size;
        }
        // The focus trails the creature a little, so the camera does not shake with its steps.
        let k = 1.0 - (-6.0 * time.delta_secs()).exp();
        o.focus = if o.focus == Vec3::ZERO { target } else { o.focus.lerp(target, k) };
        let dir = Quat::from_rotation_y(o.yaw) * Quat::from_rotation_x(-o.pitch) * Vec3::Z;
        *t = Transform::from_translation(o.focus + dir * o.distance).looking_at(o.focus, Vec3::Y);
    }
}
