//! Pictures with no window and no GPU: the app renders into an image (lavapipe, Mesa's
//! software Vulkan, where there is no GPU), driven frame by frame with a clock that advances
//! exactly one fixed step a frame, so a picture is the same at any rendering speed.

use std::path::Path;
use std::time::Duration;

use bevy::app::PluginsState;
use bevy::camera::RenderTarget;
use bevy::image::TextureFormatPixelInfo;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use bevy::render::view::screenshot::{Screenshot, ScreenshotCaptured};
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
use bevy_creature::creature::{Creature, Genome, Kind, build};
use bevy_creature::prelude::*;

use crate::scene::{self, Framing, SKY, Subject};

/// One fixed step, 60 Hz: the clock's advance per frame while the creatures move.
pub fn step() -> Duration {
    Duration::from_secs_f64(1.0 / 60.0)
}

/// An app that renders to images only: no window, no winit, rendering on the main thread
/// (so frames can be driven one `update` at a time), the clock stopped until
/// [`shoot`] runs it.
pub fn app() -> App {
    let mut app = App::new();
    app.add_plugins(
        DefaultPlugins
            .build()
            .disable::<bevy::render::pipelined_rendering::PipelinedRenderingPlugin>()
            .disable::<bevy::winit::WinitPlugin>()
            .set(WindowPlugin { primary_window: None, exit_condition: ExitCondition::DontExit, ..default() })
            .set(bevy::log::LogPlugin { level: bevy::log::Level::ERROR, ..default() }),
    )
    .add_plugins(CreaturePlugin::default())
    .insert_resource(ClearColor(SKY))
    .insert_resource(Time::<Fixed>::from_duration(step()))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::ZERO))
    .add_systems(Update, scene::aim_cameras);
    app
}

/// Finishes building `app` once its plugins are ready (the renderer starts asynchronously).
pub fn ready(app: &mut App) {
    while app.plugins_state() == PluginsState::Adding {
        bevy::tasks::tick_global_task_pools_on_main_thread();
    }
    app.finish();
    app.cleanup();
}

/// A render target `width` × `height`, sRGB RGBA8.
pub fn target(app: &mut App, width: u32, height: u32) -> Handle<Image> {
    let image = Image::new_target_texture(width, height, TextureFormat::Rgba8UnormSrgb, None);
    app.world_mut().resource_mut::<Assets<Image>>().add(image)
}

/// A camera drawing into `viewport` (`(x, y, w, h)` in pixels) of `target`, framing subject
/// `index`. Only the first camera of a target (`order` 0) clears it.
pub fn spawn_camera(app: &mut App, target: &Handle<Image>, viewport: (u32, u32, u32, u32), index: usize) -> Entity {
    let (x, y, w, h) = viewport;
    app.world_mut()
        .spawn((
            Camera3d::default(),
            Camera {
                order: index as isize,
                viewport: Some(bevy::camera::Viewport {
                    physical_position: UVec2::new(x, y),
                    physical_size: UVec2::new(w, h),
                    ..default()
                }),
                clear_color: if index == 0 { ClearColorConfig::Default } else { ClearColorConfig::None },
                ..default()
            },
            RenderTarget::Image(target.clone().into()),
            Projection::Perspective(PerspectiveProjection { fov: 0.6, ..default() }),
            Framing { index, zoom: 1.05 },
            Transform::default(),
        ))
        .id()
}

/// Spawns subject `index`, `kind` from `seed`, at `at` facing `+z`.
pub fn spawn_subject(app: &mut App, kind: Kind, seed: u64, index: usize, at: Vec3) -> Entity {
    app.world_mut()
        .spawn((CreatureGenome::sample(kind, seed), Transform::from_translation(at), Subject { index, seed }))
        .id()
}

/// A line of text in the top-left corner of `camera`'s viewport.
pub fn label(app: &mut App, camera: Entity, text: String, size: f32) {
    app.world_mut().spawn((
        Text::new(text),
        TextFont::from_font_size(size),
        TextColor(Color::srgb(0.05, 0.08, 0.12)),
        Node { position_type: PositionType::Absolute, top: px(6.0), left: px(8.0), ..default() },
        bevy::ui::UiTargetCamera(camera),
    ));
}

/// The on-screen line of the creature `subject` (built as it was spawned).
pub fn describe(app: &mut App, subject: Entity) -> String {
    app.world_mut().flush();
    let seed = app.world().get::<Subject>(subject).map_or(0, |s| s.seed);
    app.world().get::<CreatureRig>(subject).map_or_else(String::new, |r| scene::describe(&r.creature, seed))
}

#[derive(Resource, Default)]
struct Captured(Option<Image>);

/// Takes one picture of `target` (a few frames pass while it is read back).
fn capture(app: &mut App, target: &Handle<Image>) -> Result<Image, String> {
    app.world_mut().insert_resource(Captured(None));
    app.world_mut()
        .spawn(Screenshot::image(target.clone()))
        .observe(|shot: On<ScreenshotCaptured>, mut out: ResMut<Captured>| out.0 = Some(shot.image.clone()));
    // The read-back arrives a few frames later; on a loaded machine (a software driver
    // sharing its cores with other work) it can take many more, so wait by the clock too.
    let start = std::time::Instant::now();
    let mut frames = 0;
    while frames < 60 || start.elapsed() < std::time::Duration::from_secs(30) {
        app.update();
        frames += 1;
        if let Some(image) = app.world_mut().resource_mut::<Captured>().0.take() {
            return Ok(image);
        }
        if frames >= 60 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }
    Err(format!("the renderer returned no picture after {frames} frames and 30 s"))
}

/// Share of the picture's pixels that differ from the clear colour's pixel (the top-left
/// one for a single picture): 0 for a frame where nothing has been drawn yet.
pub fn coverage(image: &Image, background: [u8; 4]) -> f32 {
    let Some(data) = &image.data else { return 0.0 };
    let size = image.texture_descriptor.format.pixel_size().unwrap_or(4);
    let differs =
        data.chunks_exact(size).filter(|p| p.iter().zip(background).take(3).any(|(&a, b)| a.abs_diff(b) > 12)).count();
    differs as f32 / (data.len() / size).max(1) as f32
}

/// The colour of the top-left pixel.
pub fn corner(image: &Image) -> [u8; 4] {
    image.data.as_ref().and_then(|d| d.get(0..4)).map_or([0; 4], |p| [p[0], p[1], p[2], p[3]])
}

fn drawn(image: &Image) -> bool {
    coverage(image, corner(image)) > 0.002
}

fn set_cameras(app: &mut App, on: bool) {
    let world = app.world_mut();
    let mut q = world.query::<&mut Camera>();
    for mut c in q.iter_mut(world) {
        c.is_active = on;
    }
}

fn set_clock(app: &mut App, running: bool) {
    let d = if running { step() } else { Duration::ZERO };
    app.world_mut().insert_resource(TimeUpdateStrategy::ManualDuration(d));
}

/// Renders `target` after the creatures have moved for `frames` fixed steps.
///
/// First, with the clock stopped, frames are rendered until something shows (shaders compile
/// in the background for the first dozens of frames) and a few more for the remaining
/// pipelines; then the clock runs `frames` steps with the cameras off (nothing is drawn, so
/// this is fast); then the cameras come back on and the picture is taken.
pub fn shoot(app: &mut App, target: &Handle<Image>, frames: u32) -> Result<Image, String> {
    set_clock(app, false);
    let mut warm = false;
    for _ in 0..100 {
        if drawn(&capture(app, target)?) {
            warm = true;
            break;
        }
    }
    if !warm {
        return Err("nothing was drawn (no Vulkan driver? `apt-get install mesa-vulkan-drivers libvulkan1`)".into());
    }
    for _ in 0..10 {
        app.update();
    }
    set_cameras(app, false);
    set_clock(app, true);
    for _ in 0..frames {
        app.update();
    }
    set_clock(app, false);
    set_cameras(app, true);
    for _ in 0..20 {
        let image = capture(app, target)?;
        if drawn(&image) {
            return Ok(image);
        }
    }
    Err("the final picture stayed empty".to_owned())
}

/// Writes `image` as PNG to `path`, through a temporary file beside it, so a failed write
/// leaves nothing behind.
pub fn save_png(image: Image, path: &Path) -> Result<(), String> {
    let rgb = image.try_into_dynamic().map_err(|e| format!("cannot convert the picture: {e}"))?.to_rgb8();
    let name = path.file_name().ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let tmp = path.with_file_name(format!(".{}.tmp", name.to_string_lossy()));
    let result = rgb
        .save_with_format(&tmp, image::ImageFormat::Png)
        .map_err(|e| format!("{}: {e}", path.display()))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display())));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `--screenshot`: one creature on the lab's terrain, three-quarter view, mid-motion.
pub fn screenshot(
    kind: Kind,
    seed: u64,
    frames: u32,
    size: (u32, u32),
    debug: bool,
    path: &Path,
) -> Result<(), String> {
    let mut app = app();
    app.world_mut().resource_mut::<CreatureDebug>().enabled = debug;
    let ground = scene::terrain();
    app.insert_resource(CreatureGround::new(ground.clone()));
    app.add_systems(
        Startup,
        move |mut commands: Commands,
              mut meshes: ResMut<Assets<Mesh>>,
              mut materials: ResMut<Assets<StandardMaterial>>| {
            scene::spawn_world(&mut commands, &mut meshes, &mut materials, &ground, true);
            if kind == Kind::Swimming {
                let c = bevy_creature::creature::build(&bevy_creature::creature::Genome::sample(kind, seed));
                scene::spawn_water(&mut commands, &mut meshes, &mut materials, &ground, &c);
            }
        },
    );
    app.add_systems(FixedUpdate, scene::walk_on(0.8).before(bevy_creature::CreatureSystems::Tick));
    ready(&mut app);
    let target = target(&mut app, size.0, size.1);
    let camera = spawn_camera(&mut app, &target, (0, 0, size.0, size.1), 0);
    if kind == Kind::Swimming {
        let c = bevy_creature::creature::build(&bevy_creature::creature::Genome::sample(kind, seed));
        app.world_mut().entity_mut(camera).insert(scene::water_fog(&c));
    }
    let subject = spawn_subject(&mut app, kind, seed, 0, Vec3::ZERO);
    let line = describe(&mut app, subject);
    label(&mut app, camera, line, (size.1 as f32 / 36.0).clamp(8.0, 24.0));
    let image = shoot(&mut app, &target, frames)?;
    save_png(image, path)
}

/// `--sheet`: `count` creatures of `kind` (seeds `seed`, `seed + 1`, …) in a grid of
/// `tile`-pixel tiles, each after `frames` steps of motion, all in one picture: the
/// creatures stand 40 m apart on flat ground and one camera frames each into its tile.
pub fn sheet(
    kind: Kind,
    seed: u64,
    count: usize,
    frames: u32,
    tile: u32,
    debug: bool,
    path: &Path,
) -> Result<(), String> {
    let cols = (count as f32).sqrt().ceil().max(1.0) as u32;
    let cols = cols.max(if count >= 6 { 4 } else { cols });
    let rows = (count as u32).div_ceil(cols);
    let mut app = app();
    app.world_mut().resource_mut::<CreatureDebug>().enabled = debug;
    // Swimmers swim in water: a sandy seabed, and each tile's camera in a haze sized for its
    // swimmer. (No surface: one plane over creatures of many sizes would lie between some
    // tiles' cameras and their swimmers, washing those tiles out.)
    let swimmers: Vec<Creature> = if kind == Kind::Swimming {
        (0..count).map(|i| build(&Genome::sample(kind, seed + i as u64))).collect()
    } else {
        Vec::new()
    };
    let water = !swimmers.is_empty();
    app.add_systems(
        Startup,
        move |mut commands: Commands,
              mut meshes: ResMut<Assets<Mesh>>,
              mut materials: ResMut<Assets<StandardMaterial>>| {
            let plane = meshes.add(Plane3d::default().mesh().size(2000.0, 2000.0));
            let ground = if water { Color::srgb(0.78, 0.72, 0.53) } else { Color::srgb(0.42, 0.50, 0.30) };
            commands.spawn((
                Mesh3d(plane),
                MeshMaterial3d(materials.add(StandardMaterial {
                    base_color: ground,
                    perceptual_roughness: 1.0,
                    reflectance: 0.1,
                    ..default()
                })),
            ));
            scene::spawn_lights(&mut commands, true);
        },
    );
    app.add_systems(FixedUpdate, scene::walk_on(0.8).before(bevy_creature::CreatureSystems::Tick));
    ready(&mut app);
    let target = target(&mut app, cols * tile, rows * tile);
    for i in 0..count {
        let (c, r) = (i as u32 % cols, i as u32 / cols);
        let camera = spawn_camera(&mut app, &target, (c * tile, r * tile, tile, tile), i);
        if let Some(swimmer) = swimmers.get(i) {
            app.world_mut().entity_mut(camera).insert(scene::water_fog(swimmer));
        }
        spawn_subject(&mut app, kind, seed + i as u64, i, Vec3::new(40.0 * i as f32, 0.0, 0.0));
        label(&mut app, camera, format!("{kind}, seed {}", seed + i as u64), (tile as f32 / 22.0).clamp(8.0, 20.0));
    }
    let image = shoot(&mut app, &target, frames)?;
    save_png(image, path)
}
