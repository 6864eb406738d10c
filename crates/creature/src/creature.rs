//! [`Creature`]: what [`crate::build`] makes from a [`crate::Genome`].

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

impl Mesh {
    /// Axis-aligned bounds `(min, max)`.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        crate::body::ffd::bounds(&self.positions)
    }
}

/// A named piece of the mesh: the body, the head, later each limb.
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// What the part is, e.g. `body` or `head`.
    pub name: String,
    /// Its vertices in [`Mesh::positions`].
    pub vertices: Range<usize>,
    /// Its triangles in [`Mesh::triangles`]; they index only the part's own vertices.
    pub triangles: Range<usize>,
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
    /// Forward speed, metres per second.
    pub speed: f32,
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

    /// The socket named `name`.
    #[must_use]
    pub fn socket(&self, name: &str) -> Option<&Socket> {
        self.sockets.iter().find(|s| s.name == name)
    }
}
