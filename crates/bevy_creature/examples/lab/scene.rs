//! What the lab's window and its headless pictures share: terrain, light, framing, the
//! creature it drives and the line that describes it.

use bevy::light::{CascadeShadowConfigBuilder, NotShadowCaster, NotShadowReceiver};
use bevy::prelude::*;
use bevy_creature::creature::{Creature, Kind, LimbKind, Limbs};
use bevy_creature::prelude::*;
use bevy_creature::{HeightFieldGround, terrain_mesh};

/// Sky colour, the clear colour of every picture.
pub const SKY: Color = Color::srgb(0.62, 0.75, 0.86);

/// The lab's terrain: 60 m of rolling ground on a 0.5 m grid, up to about 0.3 m high.
pub fn terrain() -> HeightFieldGround {
    HeightFieldGround::new(bevy_creature::creature::HeightField::rolling(60.0, 0.5, 0.3))
}

/// The creature the lab drives (one per tile in a contact sheet).
#[derive(Component, Clone, Copy, Debug)]
pub struct Subject {
    /// Its tile in a contact sheet; 0 otherwise.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
}

/// A camera that frames one subject from its front-left, three-quarter view.
#[derive(Component, Clone, Copy, Debug)]
pub struct Framing {
    /// The subject's index.
    pub index: usize,
    /// Extra distance factor (1 frames the creature tightly).
    pub zoom: f32,
}

/// Spawns the terrain mesh for `ground` and the lights.
pub fn spawn_world(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
    ground: &HeightFieldGround,
    shadows: bool,
) {
    let mesh = terrain_mesh(ground, [0.05, 0.11, 0.03], [0.20, 0.25, 0.09]);
    commands.spawn((
        Mesh3d(meshes.add(mesh)),
        MeshMaterial3d(materials.add(StandardMaterial { perceptual_roughness: 1.0, reflectance: 0.1, ..default() })),
        Name::new("terrain"),
    ));
    spawn_lights(commands, shadows);
}

/// Water for a swimmer, marked so it goes with the swimmer: a sandy seabed over the terrain and
/// a translucent surface high enough above the ground's highest point that the swimmer
/// (following the ground at its ride height) stays under it.
#[derive(Component, Clone, Copy, Debug)]
pub struct Water;

/// Spawns the seabed and the water's surface for swimmer `c` over `ground`.
pub fn spawn_water(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
    ground: &HeightFieldGround,
    c: &Creature,
) {
    let f = ground.field();
    let top = f.heights.iter().copied().fold(f32::MIN, f32::max);
    let size = (f.nx.max(f.nz) - 1) as f32 * f.cell;
    let surface = top + c.ride_height + 0.5 * c.body_length + 0.3;
    let seabed = terrain_mesh(ground, [0.66, 0.60, 0.42], [0.86, 0.80, 0.60]);
    commands.spawn((
        Mesh3d(meshes.add(seabed)),
        MeshMaterial3d(materials.add(StandardMaterial { perceptual_roughness: 1.0, reflectance: 0.1, ..default() })),
        Transform::from_xyz(0.0, 0.01, 0.0),
        Water,
        Name::new("seabed"),
    ));
    // The surface, seen from below: a bright, unlit, translucent ceiling that neither shades
    // the water under it (a blended plane casting the sun's shadow made the whole scene dark)
    // nor takes shadows.
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(size, size))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgba(0.55, 0.86, 0.92, 0.45),
            alpha_mode: AlphaMode::Blend,
            unlit: true,
            double_sided: true,
            cull_mode: None,
            fog_enabled: false,
            ..default()
        })),
        Transform::from_xyz(f.origin.0 + 0.5 * size, surface, f.origin.1 + 0.5 * size),
        NotShadowCaster,
        NotShadowReceiver,
        Water,
        Name::new("water surface"),
    ));
}

/// Underwater haze for a camera looking at swimmer `c`: blue-green, thickening with distance,
/// so that the seabed fades into the water some twenty body lengths off, and glowing towards
/// the sun.
pub fn water_fog(c: &Creature) -> DistanceFog {
    DistanceFog {
        color: Color::srgb(0.16, 0.45, 0.54),
        directional_light_color: Color::srgba(0.75, 0.92, 0.90, 0.35),
        directional_light_exponent: 10.0,
        falloff: FogFalloff::from_visibility((20.0 * c.body_length).clamp(6.0, 40.0)),
    }
}

/// A sun from the upper left-front and soft sky light.
pub fn spawn_lights(commands: &mut Commands, shadows: bool) {
    commands.spawn((
        DirectionalLight { illuminance: 9_000.0, shadow_maps_enabled: shadows, ..default() },
        Transform::from_xyz(4.0, 9.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
        CascadeShadowConfigBuilder { num_cascades: 1, maximum_distance: 25.0, ..default() }.build(),
    ));
    commands.insert_resource(GlobalAmbientLight { color: Color::WHITE, brightness: 250.0, ..default() });
}

/// Where a camera goes to frame `c` standing at `at` (its entity transform): distance from
/// the bounding sphere and the vertical field of view.
pub fn frame(c: &Creature, at: &Transform, fov: f32, zoom: f32) -> Transform {
    let (lo, hi) = c.mesh.bounds();
    let centre = at.transform_point((lo + hi) * 0.5);
    let radius = 0.5 * (hi - lo).length();
    let distance = zoom * radius / (0.5 * fov).sin();
    let dir = at.rotation * Vec3::new(0.75, 0.42, 0.85).normalize();
    Transform::from_translation(centre + dir * distance).looking_at(centre, Vec3::Y)
}

/// Keeps every [`Framing`] camera on its subject.
pub fn aim_cameras(
    subjects: Query<(&Subject, &Transform, &CreatureRig), Without<Framing>>,
    mut cameras: Query<(&Framing, &Projection, &mut Transform)>,
) {
    for (framing, projection, mut t) in &mut cameras {
        let fov = match projection {
            Projection::Perspective(p) => p.fov,
            _ => std::f32::consts::FRAC_PI_4,
        };
        if let Some((_, at, rig)) = subjects.iter().find(|(s, _, _)| s.index == framing.index) {
            *t = frame(&rig.creature, at, fov, framing.zoom);
        }
    }
}

/// Every subject moves on at `fraction` of its natural speed.
pub fn walk_on(fraction: f32) -> impl FnMut(Query<(&mut CreatureControl, &CreatureRig), With<Subject>>) {
    move |mut q| {
        for (mut control, rig) in &mut q {
            control.forward = fraction * rig.creature.speed;
        }
    }
}

/// The on-screen line: seed, kind and the main genome figures.
pub fn describe(c: &Creature, seed: u64) -> String {
    let g = &c.genome;
    let limbs = match &g.limbs {
        Limbs::Walking(_) => {
            let legs = c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).count() / 2;
            let arms = c.limbs.iter().filter(|l| l.kind == LimbKind::Arm).count() / 2;
            match (legs, arms) {
                (0, 0) => "no legs (slithers)".to_owned(),
                (l, 0) => format!("{l} leg pair{}", if l == 1 { "" } else { "s" }),
                (l, a) => format!("{l} leg pair{}, {a} arm pair{}", plural(l), plural(a)),
            }
        }
        Limbs::Flying(_) => {
            let wings = c.limbs.iter().filter(|l| l.kind == LimbKind::Wing).count();
            let hanging = c.limbs.iter().filter(|l| l.kind == LimbKind::HangingLeg).count() / 2;
            format!("{wings} wings, {hanging} hanging leg pair{}", plural(hanging))
        }
        Limbs::Swimming(_) => {
            let fins = c
                .limbs
                .iter()
                .filter(|l| matches!(l.kind, LimbKind::DorsalFin | LimbKind::PectoralFin | LimbKind::TailFin))
                .count();
            format!("{fins} fins")
        }
    };
    format!(
        "seed {seed}, {}, {:.2} m long, scale {:.2}, {limbs}, {} bones, {} triangles, speed {:.2} m/s",
        c.kind(),
        c.body_length,
        c.scale,
        c.skeleton.len(),
        c.mesh.triangles.len(),
        c.speed
    )
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// Parses a kind name as the CLI does.
pub fn parse_kind(s: &str) -> Result<Kind, String> {
    s.parse::<Kind>().map_err(|e| e.to_string())
}
