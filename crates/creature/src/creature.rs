//! [`Creature`]: what [`crate::build()`] makes from a [`crate::Genome`].

use std::ops::Range;

use glam::Vec3;

use crate::genome::{Genome, Kind};
use crate::rig::Skeleton;
use crate::rig::autorig::Socket;
use crate::rig::skin::INFLUENCES;

/// One skinned triangle mesh in model space, at rest. Vertices are shared between triangles
/// here (so geometry queries see a closed surface); exporters unweld them for flat shading.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// One linear RGB colour per triangle (flat, low-poly colouring).
    pub face_colors: Vec<[f32; 3]>,
    /// Up to four joints per vertex; unused slots are joint 0 with weight 0.
    pub joints: Vec<[u16; INFLUENCES]>,
    /// Skin weights per vertex: non-negative, summing to 1.
    pub weights: Vec<[f32; INFLUENCES]>,
}

/// How a mesh is shaded when it is drawn or exported.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Style {
    /// Flat facets: every corner carries its face's normal (the default).
    #[default]
    Lowpoly,
    /// Smooth shading: vertex normals averaged over the faces around each vertex, hard only
    /// across creases sharper than [`CREASE_DEG`].
    Smooth,
}

/// Faces meeting at more than this angle, in degrees, keep a hard edge in [`Style::Smooth`].
pub const CREASE_DEG: f32 = 65.0;

impl Style {
    /// The lowercase name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Style::Lowpoly => "lowpoly",
            Style::Smooth => "smooth",
        }
    }
}

impl std::fmt::Display for Style {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Style {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "lowpoly" | "low-poly" | "flat" => Ok(Style::Lowpoly),
            "smooth" => Ok(Style::Smooth),
            _ => Err(format!("unknown style `{}`; expected smooth or lowpoly", s.chars().take(40).collect::<String>())),
        }
    }
}

/// One corner of a triangle in the flat-shaded (unwelded) mesh, as exporters and engines
/// draw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// Position, model space at rest.
    pub position: Vec3,
    /// The face's unit normal (`+y` for a degenerate face).
    pub normal: Vec3,
    /// The face's linear RGB colour.
    pub colour: [f32; 3],
    /// The vertex's joints.
    pub joints: [u16; INFLUENCES],
    /// The vertex's skin weights.
    pub weights: [f32; INFLUENCES],
}

impl Mesh {
    /// Every triangle's three corners in order, each with the face's normal and colour: the
    /// mesh unwelded for flat shading (three times as many vertices as triangles).
    pub fn corners(&self) -> impl Iterator<Item = Corner> + '_ {
        self.triangles.iter().zip(&self.face_colors).flat_map(move |(t, &colour)| {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            let normal = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y);
            t.map(|i| {
                let i = i as usize;
                Corner { position: self.positions[i], normal, colour, joints: self.joints[i], weights: self.weights[i] }
            })
        })
    }

    /// Every triangle's three corners as [`Mesh::corners`] gives them, with normals for
    /// `style`: the face's normal ([`Style::Lowpoly`]) or the vertex's smooth normal
    /// ([`Style::Smooth`]: the area-weighted mean of the normals of the faces around it,
    /// falling back to the face's normal across creases sharper than [`CREASE_DEG`]).
    pub fn styled_corners(&self, style: Style) -> Vec<Corner> {
        let mut out: Vec<Corner> = self.corners().collect();
        if style == Style::Smooth {
            let smooth = self.smooth_normals();
            let crease = CREASE_DEG.to_radians().cos();
            for (k, t) in out.chunks_mut(3).zip(&self.triangles) {
                for (corner, &i) in k.iter_mut().zip(t) {
                    let n = smooth[i as usize];
                    if n.dot(corner.normal) >= crease {
                        corner.normal = n;
                    }
                }
            }
        }
        out
    }

    /// One unit normal per vertex: the area-weighted mean of its faces' normals (`+y` where
    /// they cancel out).
    #[must_use]
    pub fn smooth_normals(&self) -> Vec<Vec3> {
        let mut n = vec![Vec3::ZERO; self.positions.len()];
        for t in &self.triangles {
            let [a, b, c] = t.map(|i| self.positions[i as usize]);
            // The cross product's length is twice the area: area weighting for free.
            let f = (b - a).cross(c - a);
            for &i in t {
                n[i as usize] += f;
            }
        }
        n.into_iter().map(|v| v.try_normalize().unwrap_or(Vec3::Y)).collect()
    }

    /// Axis-aligned bounds `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        crate::body::ffd::bounds(&self.positions)
    }
}

/// A named piece of the mesh: the body, the head, each limb.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// Its name, e.g. `body`, `head`, `leg0_L`, `wing0_R`, `fin_dorsal1` (the `.glb`'s and
    /// the checks' reports use it).
    pub name: String,
    /// What the part is: the build's stages say so as they add it, and the checks and the
    /// build's repairs tell parts apart by it, not by their names.
    pub kind: PartKind,
    /// Where the part attaches to the body (model space), for limbs.
    pub anchor: Option<Vec3>,
    /// Its vertices in [`Mesh::positions`].
    pub vertices: Range<usize>,
    /// Its triangles in [`Mesh::triangles`]; they index only the part's own vertices.
    pub triangles: Range<usize>,
}

/// What a [`Part`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartKind {
    /// The body (part 0).
    Body,
    /// A limb of this kind; [`Creature::limbs`] holds its chain (the limb whose `part` it is).
    Limb(LimbKind),
    /// The cranium with its muzzle or snout (`head`).
    Head,
    /// The lower jaw on its own joint (`jaw`).
    Jaw,
    /// A bird's beak (`beak`).
    Beak,
    /// An eye: its index in [`Creature::eyes`] (`eye_L`, `eye_R`).
    Eye(usize),
    /// An ear (`ear_L`).
    Ear,
    /// A horn (`horn0_L`).
    Horn,
    /// An insect's antenna (`antenna0_L`).
    Antenna,
    /// A fish's gill cover (`gill_L`).
    Gill,
    /// What grows along a walker's back (`plates`, `spines`, `sail`, `shell`).
    Back(crate::accessories::BackStyle),
    /// A walker's mane (`mane`).
    Mane,
    /// The end of a tail (`tail_club`, `tail_tuft`).
    TailTip,
    /// Toes, claws, a hoof or a paw on the foot of limb `limb`, an index into
    /// [`Creature::limbs`] (`toes_leg0_L`, `claws_…`, `hoof_…`, `paw_…`).
    Foot {
        /// The leg's index in [`Creature::limbs`].
        limb: usize,
    },
    /// A fish's ridge, anal or pelvic fin (`fin_ridge`, `fin_anal`, `fin_pelvic_L`).
    FishFin,
    /// A billfish's sword (`sword`).
    Sword,
}

impl PartKind {
    /// A back, neck or tail accessory: [`PartKind::Back`], [`PartKind::Mane`] or
    /// [`PartKind::TailTip`].
    #[must_use]
    pub fn is_accessory(self) -> bool {
        matches!(self, PartKind::Back(_) | PartKind::Mane | PartKind::TailTip)
    }

    /// Toes, claws, a hoof or a paw.
    #[must_use]
    pub fn is_foot(self) -> bool {
        matches!(self, PartKind::Foot { .. })
    }

    /// A part of the head: the cranium, jaw, beak, eyes, ears, horns, antennae and gills.
    #[must_use]
    pub fn on_head(self) -> bool {
        matches!(
            self,
            PartKind::Head
                | PartKind::Jaw
                | PartKind::Beak
                | PartKind::Eye(_)
                | PartKind::Ear
                | PartKind::Horn
                | PartKind::Antenna
                | PartKind::Gill
        )
    }
}

/// What a limb is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LimbKind {
    /// A walking leg: upper, lower, foot; its foot stands on the ground.
    Leg,
    /// An arm: upper, lower, hand; its hand hangs free.
    Arm,
    /// A flyer's hanging leg: upper, lower, foot.
    HangingLeg,
    /// A wing: one rigid bone (buzzing) or four (flapping).
    Wing,
    /// A dorsal fin.
    DorsalFin,
    /// A pectoral fin.
    PectoralFin,
    /// The tail fin.
    TailFin,
}

/// One limb and what the animator and the quality checks need of it. Positions are model
/// space at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Limb {
    /// What it is.
    pub kind: LimbKind,
    /// Name, e.g. `leg0_L` (pair 0 is the front-most).
    pub name: String,
    /// Pair (or fin) number, front to back.
    pub pair: usize,
    /// Side, for paired limbs.
    pub side: Option<crate::Side>,
    /// Spine index of the bone it hangs from.
    pub spine_index: usize,
    /// Joints from the root out: for legs and arms `[upper, lower, foot or hand]`.
    pub joints: Vec<usize>,
    /// Index in [`Creature::parts`].
    pub part: usize,
    /// Root (hip, shoulder, wing or fin root), on the body surface.
    pub root: Vec3,
    /// Rest position of the tip joint (foot, hand) or of the far end of a wing or fin.
    pub tip: Vec3,
    /// Bone lengths, root to tip.
    pub lengths: Vec<f32>,
    /// Thickest radius (legs and arms) or thickness (wings and fins).
    pub radius: f32,
    /// Footprint half-width across the body (legs), hand size (arms); 0 otherwise.
    pub foot_radius: f32,
    /// Footprint half-length along the body (legs); 0 otherwise.
    pub foot_length: f32,
    /// Step length (legs and arms); 0 otherwise.
    pub step: f32,
    /// Half of the swept footprint along the body (legs and arms); 0 otherwise.
    pub half_extent: f32,
    /// Direction the knee or elbow bends towards (legs and arms).
    pub pole: Vec3,
    /// A digitigrade leg's metatarsus height, from the top of its foot pad up to the foot
    /// joint (the ankle, [`Limb::tip`]); 0 for plantigrade legs and other limbs.
    pub hock: f32,
}

impl Limb {
    /// Full length of the chain.
    #[must_use]
    pub fn length(&self) -> f32 {
        self.lengths.iter().sum()
    }
}

/// A generated creature: mesh, skeleton, sockets and motion figures, in metres, at rest,
/// standing on (or hovering above) the ground `y = 0`, facing `+z`.
#[derive(Clone, Debug, PartialEq)]
pub struct Creature {
    /// The genome it was built from.
    pub genome: Genome,
    /// The skinned mesh.
    pub mesh: Mesh,
    /// The parts of the mesh.
    pub parts: Vec<Part>,
    /// The joints; joint 0 is `root`, on the ground under the body centre.
    pub skeleton: Skeleton,
    /// Spine bones' joints, front (`0`) to back.
    pub spine: Vec<usize>,
    /// Hip width (left–right socket distance) of each spine bone, front to back; 0 for the
    /// first and last bones, which have no sockets.
    pub hip_widths: Vec<f32>,
    /// Sockets: left, right and top at every spine bone but the first and last.
    pub sockets: Vec<Socket>,
    /// Limbs, in the order they were attached.
    pub limbs: Vec<Limb>,
    /// How limbs were placed: the rule and repairs, for walkers; empty otherwise.
    pub placement: Option<crate::attach::walking::WalkPlan>,
    /// Index of the head vertex in [`Mesh::positions`].
    pub head_vertex: usize,
    /// Index of the tail vertex in [`Mesh::positions`].
    pub tail_vertex: usize,
    /// Body length (tail vertex to head vertex before bending), metres.
    pub body_length: f32,
    /// Height of the body centre above the ground (the thesis' capsule height), metres.
    pub ride_height: f32,
    /// Uniform scale applied to the whole creature.
    pub scale: f32,
    /// Forward speed, metres per second: the cruising speed of the `walk` clip and of the
    /// motion audit. For walkers at most the speed of Froude number
    /// [`crate::anim::gait::CRUISE_FR`] and within what their legs can do; for flapping
    /// flyers the speed their wing loading gives ([`crate::anim::fly::cruise_speed`]).
    pub speed: f32,
    /// What the animator needs, computed here so that a tick reads no genome and no names.
    pub motion: Motion,
    /// The head's size and place (walkers and flyers; fish heads are the body's front).
    pub head: Option<HeadInfo>,
    /// The eyes, left first.
    pub eyes: Vec<Eye>,
}

/// A head's measures, model space at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadInfo {
    /// Joint `head`.
    pub joint: usize,
    /// Joint `jaw`.
    pub jaw: usize,
    /// Back of the cranium to the tip of the snout or beak, metres.
    pub length: f32,
    /// Cranium width, metres.
    pub width: f32,
    /// Width of the neck's base (the body's width at the first neck bone), metres.
    pub neck_width: f32,
    /// Cranium centre.
    pub centre: Vec3,
    /// The highest side socket of the body's front half (the shoulders' height bound), `y`.
    pub shoulder: f32,
}

/// One eye, model space at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    /// Centre of the eyeball.
    pub centre: Vec3,
    /// Eyeball radius.
    pub radius: f32,
    /// Unit direction it looks in (through the pupil).
    pub direction: Vec3,
    /// Its joint (`eye_L`, `eye_R`): the eyeball and pupil are skinned to it alone.
    pub joint: usize,
}

/// Motion data of a creature, computed by [`crate::build()`].
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// The walker's gaits (empty for other kinds and for legless walkers).
    pub gaits: crate::anim::gait::GaitSet,
    /// The speed of its fastest comfortable gait (its `run`, `gallop` or `hop` clip), m/s;
    /// equal to [`Creature::speed`] for kinds without gaits.
    pub run_speed: f32,
    /// The fastest its legs can go (see [`crate::anim::gait::GaitSet::top_speed`]), m/s.
    pub top_speed: f32,
    /// Swing height of feet and hands, per unit of limb length.
    pub lift: f32,
    /// Wings that buzz (fast, rigid) rather than flap.
    pub buzzing: bool,
    /// A swimmer's body wave: mode, cruise frequency and amplitude, each spine bone's place
    /// on the wave (see [`crate::anim::swim`]); `None` for other kinds.
    pub swim: Option<crate::anim::swim::SwimRig>,
    /// A flyer's mass, wings, wingbeat and cruise speed (see [`crate::anim::fly`]); `None`
    /// for other kinds.
    pub fly: Option<crate::anim::fly::FlyRig>,
    /// Everything the runtime reads (joints' motions, limb chains, body constants), found
    /// once from the rest (see [`crate::anim::rig`]).
    pub rig: crate::anim::rig::MotionRig,
}

impl Creature {
    /// The creature's kind.
    #[must_use]
    pub fn kind(&self) -> Kind {
        self.genome.kind
    }

    /// The part named `name`.
    #[must_use]
    pub fn part(&self, name: &str) -> Option<&Part> {
        self.parts.iter().find(|p| p.name == name)
    }

    /// The body's part ([`PartKind::Body`]: part 0 of a built creature).
    #[must_use]
    pub fn body_part(&self) -> Option<&Part> {
        self.parts.iter().find(|p| p.kind == PartKind::Body)
    }

    /// The socket named `name`.
    #[must_use]
    pub fn socket(&self, name: &str) -> Option<&Socket> {
        self.sockets.iter().find(|s| s.name == name)
    }
}
