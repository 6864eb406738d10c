//! Procedural creatures in Bevy 0.19: spawn one from a seed and drive it live.
//!
//! ```no_run
//! use bevy::prelude::*;
//! use bevy_creature::prelude::*;
//!
//! fn main() {
//!     App::new()
//!         .add_plugins((DefaultPlugins, CreaturePlugin::default()))
//!         .add_systems(Startup, setup)
//!         .add_systems(Update, walk)
//!         .run();
//! }
//!
//! fn setup(mut commands: Commands) {
//!     commands.spawn(CreatureGenome::sample(Kind::Walking, 42));
//!     commands.spawn((Camera3d::default(), Transform::from_xyz(3.0, 2.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y)));
//!     commands.spawn((DirectionalLight::default(), Transform::from_xyz(1.0, 3.0, 2.0).looking_at(Vec3::ZERO, Vec3::Y)));
//! }
//!
//! fn walk(mut creatures: Query<(&mut CreatureControl, &CreatureRig)>) {
//!     for (mut control, rig) in &mut creatures {
//!         control.forward = 0.8 * rig.creature.speed; // metres per second
//!         control.turn = 0.3; // radians per second, to the left
//!     }
//! }
//! ```
//!
//! - **Spawning**: adding a [`CreatureGenome`] to an entity builds the creature with the core
//!   ([`creature::try_build`]) and gives the entity one skinned, flat-shaded, vertex-coloured
//!   [`Mesh3d`](bevy::mesh::Mesh3d), a hierarchy of joint entities named as the skeleton
//!   (`root`, `spine_00`, `neck_00`, `leg0_upper_L`, …), socket entities under their joints
//!   (`socket_05_L`, …, for attaching props), a [`CreatureRig`] listing them, a
//!   [`CreatureAnimator`] and a [`CreatureControl`].
//! - **Driving**: in `FixedUpdate` the core's [`creature::AnimatorBatch`] ticks every creature
//!   once a fixed step ([`CreatureSystems::Tick`]), in parallel on Bevy's compute task pool;
//!   the [`CreatureBatch`] resource holds it, and reads each creature's animator, pose and
//!   feet. Nothing is re-implemented here: a batch gives a single [`creature::Animator`]'s
//!   poses bit for bit. The creature entity's
//!   `Transform` is the root motion: on the ground under the creature, turned to its heading.
//!   [`CreatureControl`] (forward speed, turn rate) is the only input.
//! - **Drawing between ticks** ([`CreatureInterpolation`], on by default): each frame the
//!   creature entity's and its joints' `Transform`s are written between the poses of the last
//!   two ticks, by the fixed timestep's overstep, before `PostUpdate`'s transform
//!   propagation, so motion is smooth at any display rate. Switched off, each tick writes its
//!   pose to the `Transform`s itself.
//! - **Changing and removing**: inserting a different [`CreatureGenome`] (or changing it in
//!   place) rebuilds the creature where it stands; removing it despawns the joints and sockets
//!   and removes the creature's components (see [`CreatureGenome`]).
//! - **Ground**: creatures ask the [`CreatureGround`] resource (flat `y = 0` by default).
//!   Where a ground has no answer (past its edge, a hole, a NaN hit) creatures keep the last
//!   ground height they know (see [`creature::Ground`]).
//!   [`HeightFieldGround`] and [`terrain_mesh`] give a terrain whose drawn triangles are the
//!   surface the feet land on; a game's own ground (a physics ray cast) goes through
//!   [`tick_creatures`].
//! - **Debug drawing** (`debug_draw` feature, on by default): set [`CreatureDebug::enabled`]
//!   to draw bones, sockets, feet and IK targets, the support polygon and the centre of mass
//!   with gizmos (when the app has the gizmo plugin).
//!
//! Conventions are the core's: metres, seconds, radians, `+y` up, creatures face `+z` at yaw
//! 0, `+x` is their left. Set the fixed timestep as you like (`Time::<Fixed>::from_hz`): the
//! animator's motion is the same at any step it is run at, up to the step's resolution.
//!
//! Features: `pbr` (default) gives creatures a `StandardMaterial` when the app has one, and
//! visibility components; `debug_draw` (default) adds [`CreatureDebug`]. The plugin needs
//! only `bevy_asset` and `bevy_mesh` besides those: everything else is the game's choice.

mod animate;
#[cfg(feature = "debug_draw")]
mod debug;
mod ground;
mod mesh;
mod spawn;

use bevy::app::{App, FixedUpdate, Plugin, PostUpdate, RunFixedMainLoop, RunFixedMainLoopSystems};
use bevy::ecs::schedule::IntoScheduleConfigs;

pub use animate::{
    CreatureAnimator, CreatureBatch, CreatureControl, CreatureInterpolation, CreaturePose, CreatureSystems,
    CreatureTicks, tick_creatures,
};
/// The engine-agnostic core, re-exported so its version always matches the plugin's.
pub use creature;
#[cfg(feature = "debug_draw")]
pub use debug::{CreatureDebug, CreatureGizmos};
pub use ground::{CreatureGround, HeightFieldGround, terrain_mesh};
pub use mesh::{creature_mesh, creature_mesh_styled, inverse_bindposes};
pub use spawn::{CreatureBuildError, CreatureGenome, CreatureJoint, CreatureRig, CreatureSocket, CreatureStyle};

/// What a game needs in scope.
pub mod prelude {
    #[cfg(feature = "debug_draw")]
    pub use crate::CreatureDebug;
    pub use crate::{
        CreatureAnimator, CreatureBatch, CreatureControl, CreatureGenome, CreatureGround, CreatureInterpolation,
        CreaturePlugin, CreatureRig, CreatureStyle, CreatureSystems, HeightFieldGround,
    };
    pub use creature::{Genome, Kind};
}

/// Adds creatures to an app: the observers that build, rebuild and remove creatures (and a
/// `PostUpdate` system for genomes changed in place), the `FixedUpdate` tick, the
/// interpolation between ticks, the [`CreatureGround`], [`CreatureInterpolation`] and
/// [`CreatureBatch`] resources (unless they are already there) and, with `debug_draw`, [`CreatureDebug`].
///
/// The app must have `AssetPlugin` and `MeshPlugin` (both in `DefaultPlugins`) for creatures
/// to get meshes; without them creatures are still built and animated (a server, a test).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreaturePlugin {
    /// Whether the plugin ticks creatures on the [`CreatureGround`] itself. The default is
    /// `true`; see [`CreaturePlugin::without_tick`].
    pub tick: bool,
}

impl Default for CreaturePlugin {
    fn default() -> Self {
        CreaturePlugin { tick: true }
    }
}

impl CreaturePlugin {
    /// A plugin that leaves ticking to you: call [`tick_creatures`] from a `FixedUpdate`
    /// system in [`CreatureSystems::Tick`] with your own [`creature::Ground`]; it writes the
    /// joints too.
    #[must_use]
    pub fn without_tick() -> CreaturePlugin {
        CreaturePlugin { tick: false }
    }
}

impl Plugin for CreaturePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<CreatureGround>()
            .init_resource::<CreatureInterpolation>()
            .init_resource::<CreatureBatch>()
            .add_observer(spawn::build_creature)
            .add_observer(spawn::remove_creature)
            .add_systems(
                PostUpdate,
                (spawn::rebuild_changed, spawn::restyle).chain().before(bevy::transform::TransformSystems::Propagate),
            );
        if self.tick {
            app.add_systems(FixedUpdate, animate::tick.in_set(CreatureSystems::Tick));
        }
        let on = |i: bevy::ecs::system::Res<CreatureInterpolation>| i.enabled;
        app.configure_sets(
            RunFixedMainLoop,
            CreatureSystems::Interpolate.in_set(RunFixedMainLoopSystems::AfterFixedMainLoop),
        )
        .add_systems(RunFixedMainLoop, animate::interpolate.run_if(on).in_set(CreatureSystems::Interpolate));
        #[cfg(feature = "debug_draw")]
        app.init_resource::<CreatureDebug>();
    }

    fn finish(&self, app: &mut App) {
        // Gizmos exist only where the app has the gizmo plugin (not under MinimalPlugins).
        #[cfg(feature = "debug_draw")]
        if app.world().contains_resource::<bevy::gizmos::config::GizmoConfigStore>() {
            use bevy::gizmos::AppGizmoBuilder;
            let mut config = bevy::gizmos::config::GizmoConfig { depth_bias: -1.0, ..Default::default() };
            config.line.width = 2.0;
            app.insert_gizmo_config(CreatureGizmos, config);
            let on = |d: bevy::ecs::system::Res<CreatureDebug>| d.enabled;
            app.add_systems(
                bevy::app::PostUpdate,
                debug::draw.run_if(on).after(bevy::transform::TransformSystems::Propagate),
            );
        }
    }
}
