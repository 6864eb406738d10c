//! Stage 1, the body (thesis 4.1.1–4.1.3): takes the genome; gives the straight body, the
//! three base bodies blended, deformed on the FFD lattice and centred, with its straight rig
//! (spine, neck and tail joints), its sockets, its hip widths and each vertex's skin weights,
//! in body space (the root at the origin, nothing bent yet). Next, [`super::head::plan`]
//! sizes the head from it and [`super::bend`] bends its neck and tail.

use glam::{Affine3A, Vec3};

use crate::body::base;
use crate::body::ffd::{self, CREATURE_DEGREE, Lattice};
use crate::genome::{Genome, Kind};
use crate::rig::autorig::{self, BodyRig, SPINE_INSET, Socket, SurfacePoint};
use crate::rig::skin::{self, INFLUENCES};

/// Skin falloff: distances below this fraction of the body length count as "on the bone".
const SKIN_FALLOFF: f32 = 0.03;

/// The straight body and its rig, as [`shape`] makes them.
pub(super) struct Body {
    /// The body's vertices, centred and straight.
    pub positions: Vec<Vec3>,
    /// The head and tail vertices, the spine's ends (4.1.3).
    pub head_vertex: usize,
    pub tail_vertex: usize,
    /// Head vertex to tail vertex, straight: the body length.
    pub length: f32,
    /// The spine's ends, inset from the head and tail vertices.
    pub front: Vec3,
    pub back: Vec3,
    /// The number of spine bones.
    pub bones: usize,
    /// The straight rig, and its joints' model transforms.
    pub rig: BodyRig,
    pub straight: Vec<Affine3A>,
    /// The sockets on the straight skin, each spine bone's hip width, and the triangle and
    /// barycentric coordinates each socket lies on.
    pub sockets: Vec<Socket>,
    pub hip_widths: Vec<f32>,
    pub socket_surface: Vec<SurfacePoint>,
    /// The skin falloff, metres.
    pub falloff: f32,
}

/// The body's triangles and each vertex's joints and weights, as [`shape`] makes them: what
/// the assembly takes over once the body is bent ([`super::bend::neck_and_tail`]).
pub(super) struct Skin {
    pub triangles: Vec<[u32; 3]>,
    pub joints: Vec<[u16; INFLUENCES]>,
    pub weights: Vec<[f32; INFLUENCES]>,
}

/// Blends, deforms, centres, rigs and skins the body the genome describes: the straight body
/// and its skin.
pub(super) fn shape(g: &Genome) -> (Body, Skin) {
    let kind = g.kind;

    // 4.1.1: blend three base bodies.
    let mut p = base::blend(&g.bodies, &g.weights);
    let tris = base::triangles();

    // 4.1.2: free-form deformation on a 3×3×11 lattice.
    let mut lattice = Lattice::around(&p, CREATURE_DEGREE);
    if kind == Kind::Swimming {
        let (sx, sy, dz) = g.fish.profile_slices(&g.ffd_x, &g.ffd_y, &g.ffd_z);
        ffd::shape_slices(&mut lattice, &sx, &sy, &dz);
    } else {
        ffd::shape_slices(&mut lattice, &g.ffd_x, &g.ffd_y, &g.ffd_z);
    }
    lattice.deform_all(&mut p);

    // 4.1.3: head and tail vertices, centred body, straight spine.
    let (head_vertex, tail_vertex) = autorig::head_and_tail(&p);
    // The body is mirror-symmetric about x = 0, so the spine runs in that plane even when the
    // chosen vertices sit just off it.
    let mid = (0.5 * (p[head_vertex] + p[tail_vertex])).with_x(0.0);
    for v in &mut p {
        *v -= mid;
    }
    let (hv, tv) = (p[head_vertex].with_x(0.0), p[tail_vertex].with_x(0.0));
    let length = hv.distance(tv);
    let front = hv.lerp(tv, SPINE_INSET);
    let back = tv.lerp(hv, SPINE_INSET);
    let n = autorig::bone_count(kind, length);
    let rig = autorig::rig(kind, front, back, n);
    let (sockets, hip_widths, socket_surface) = autorig::sockets(&rig, &p, &tris);

    let falloff = SKIN_FALLOFF * length;
    let (joints, weights): (Vec<[u16; INFLUENCES]>, Vec<[f32; INFLUENCES]>) =
        p.iter().map(|v| skin::weigh(*v, &rig.bones, falloff)).unzip();
    let straight = rig.skeleton.rest_model();
    let body = Body {
        positions: p,
        head_vertex,
        tail_vertex,
        length,
        front,
        back,
        bones: n,
        rig,
        straight,
        sockets,
        hip_widths,
        socket_surface,
        falloff,
    };
    (body, Skin { triangles: tris, joints, weights })
}
