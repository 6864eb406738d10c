//! What creatures stand on, on the Bevy side: the [`CreatureGround`] resource, and a terrain
//! ([`HeightFieldGround`], [`terrain_mesh`]) whose drawn triangles are exactly the surface the
//! feet are placed on.

use std::sync::Arc;

use bevy::asset::RenderAssetUsages;
use bevy::ecs::resource::Resource;
use bevy::math::Vec3;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology};
use creature::ground::Hit;
use creature::{Flat, Ground, HeightField};

/// The ground every creature of the app walks on, asked by the plugin's tick system.
///
/// The default is flat ground at `y = 0`. Replace it with any [`Ground`]:
///
/// ```
/// # use bevy_creature::{CreatureGround, HeightFieldGround};
/// # use bevy_creature::creature::HeightField;
/// let field = HeightField::rolling(40.0, 0.5, 0.3);
/// let ground = CreatureGround::new(HeightFieldGround::new(field));
/// // app.insert_resource(ground);
/// ```
///
/// A ground that needs the ECS (a physics engine's ray cast, a voxel world in components)
/// cannot live in a resource; turn the plugin's tick off with
/// [`CreaturePlugin::without_tick`](crate::CreaturePlugin::without_tick) and call
/// [`tick_creatures`](crate::tick_creatures) from your own system with an adapter that
/// implements [`Ground`] over your system parameters.
///
/// [`Flat`] and [`HeightFieldGround`] are recognised and ticked through code specialised for
/// them; any other ground is asked through a `dyn Ground` call per ray, which measured about
/// 1.6 times slower for 1,000 walkers (the animator cannot inline it).
#[derive(Resource, Clone)]
pub struct CreatureGround(pub(crate) Source);

#[derive(Clone)]
pub(crate) enum Source {
    Flat(Flat),
    Field(Arc<HeightFieldGround>),
    Custom(Arc<dyn Ground + Send + Sync>),
}

impl CreatureGround {
    /// Wraps a ground.
    #[must_use]
    pub fn new(ground: impl Ground + Send + Sync + 'static) -> CreatureGround {
        let any: &dyn std::any::Any = &ground;
        if let Some(flat) = any.downcast_ref::<Flat>() {
            return CreatureGround(Source::Flat(*flat));
        }
        if let Some(field) = any.downcast_ref::<HeightFieldGround>() {
            return CreatureGround(Source::Field(Arc::new(field.clone())));
        }
        CreatureGround(Source::Custom(Arc::new(ground)))
    }
}

impl Ground for CreatureGround {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        match &self.0 {
            Source::Flat(g) => g.ray_down(from),
            Source::Field(g) => g.ray_down(from),
            Source::Custom(g) => g.ray_down(from),
        }
    }
}

impl Default for CreatureGround {
    fn default() -> Self {
        CreatureGround::new(Flat::default())
    }
}

impl std::fmt::Debug for CreatureGround {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self.0 {
            Source::Flat(_) => "CreatureGround(Flat)",
            Source::Field(_) => "CreatureGround(HeightFieldGround)",
            Source::Custom(_) => "CreatureGround(..)",
        })
    }
}

/// A [`HeightField`] as the triangles [`terrain_mesh`] draws: each grid cell is split along
/// its diagonal from sample `(i, j)` to `(i + 1, j + 1)` and the height is linear on each
/// half, so a foot placed on this ground touches the drawn surface exactly. (The core's
/// [`HeightField`] itself is bilinear: within a cell it can differ from the two flat
/// triangles by a quarter of the cell's twist.) Outside the grid the edge heights continue.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightFieldGround {
    field: HeightField,
}

impl HeightFieldGround {
    /// Wraps `field`, which [`HeightField::new`] or [`HeightField::rolling`] made (at least
    /// two samples each way).
    #[must_use]
    pub fn new(field: HeightField) -> HeightFieldGround {
        HeightFieldGround { field }
    }

    /// The samples.
    #[must_use]
    pub fn field(&self) -> &HeightField {
        &self.field
    }

    fn at(&self, i: usize, j: usize) -> f32 {
        self.field.heights[j * self.field.nx + i]
    }

    /// Height and unit normal of the drawn surface at `(x, z)`.
    #[must_use]
    pub fn sample(&self, x: f32, z: f32) -> (f32, Vec3) {
        let f = &self.field;
        let locate = |p: f32, origin: f32, n: usize| {
            let g = ((p - origin) / f.cell).clamp(0.0, (n - 1) as f32);
            let i = (g.floor() as usize).min(n - 2);
            (i, g - i as f32)
        };
        let (i, u) = locate(x, f.origin.0, f.nx);
        let (j, v) = locate(z, f.origin.1, f.nz);
        let (h00, h10, h01, h11) = (self.at(i, j), self.at(i + 1, j), self.at(i, j + 1), self.at(i + 1, j + 1));
        // Slopes along x and z of the half the point is on.
        let (dx, dz) = if u >= v { (h10 - h00, h11 - h10) } else { (h11 - h01, h01 - h00) };
        let h = h00 + u * dx + v * dz;
        (h, Vec3::new(-dx / f.cell, 1.0, -dz / f.cell).normalize())
    }
}

impl Ground for HeightFieldGround {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        let (h, normal) = self.sample(from.x, from.z);
        (from.y >= h).then(|| Hit { point: from.with_y(h), normal })
    }
}

/// A flat-shaded mesh of `ground`'s grid: two triangles a cell, split as
/// [`HeightFieldGround`] samples them, face normals, and vertex colours from `low` (the
/// lowest sample) to `high` (the highest), linear RGB.
#[must_use]
pub fn terrain_mesh(ground: &HeightFieldGround, low: [f32; 3], high: [f32; 3]) -> Mesh {
    let f = ground.field();
    let (lo, hi) = f.heights.iter().fold((f32::MAX, f32::MIN), |(a, b), &h| (a.min(h), b.max(h)));
    let span = (hi - lo).max(1e-6);
    let point =
        |i: usize, j: usize| Vec3::new(f.origin.0 + i as f32 * f.cell, ground.at(i, j), f.origin.1 + j as f32 * f.cell);
    let cells = (f.nx - 1) * (f.nz - 1);
    let mut positions = Vec::with_capacity(cells * 6);
    let mut normals = Vec::with_capacity(cells * 6);
    let mut colours = Vec::with_capacity(cells * 6);
    for j in 0..f.nz - 1 {
        for i in 0..f.nx - 1 {
            let (p00, p10, p01, p11) = (point(i, j), point(i + 1, j), point(i, j + 1), point(i + 1, j + 1));
            // Counter-clockwise seen from above.
            for tri in [[p00, p11, p10], [p00, p01, p11]] {
                let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
                let t = ((tri[0].y + tri[1].y + tri[2].y) / 3.0 - lo) / span;
                let c = [0, 1, 2].map(|k| low[k] + (high[k] - low[k]) * t);
                for p in tri {
                    positions.push(p.to_array());
                    normals.push(n.to_array());
                    colours.push([c[0], c[1], c[2], 1.0]);
                }
            }
        }
    }
    let n = positions.len() as u32;
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
        .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colours)
        .with_inserted_indices(Indices::U32((0..n).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::mesh::VertexAttributeValues;

    fn field() -> HeightFieldGround {
        HeightFieldGround::new(HeightField::rolling(6.0, 0.5, 0.4))
    }

    /// Height of the drawn triangle under `(x, z)`, by barycentric interpolation of the mesh.
    fn drawn_height(mesh: &Mesh, x: f32, z: f32) -> Option<f32> {
        let Some(VertexAttributeValues::Float32x3(p)) = mesh.attribute(Mesh::ATTRIBUTE_POSITION) else {
            panic!("positions missing");
        };
        for t in p.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(Vec3::from);
            let d = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
            let wb = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / d;
            let wc = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / d;
            let wa = 1.0 - wb - wc;
            if wa >= -1e-5 && wb >= -1e-5 && wc >= -1e-5 {
                return Some(wa * a.y + wb * b.y + wc * c.y);
            }
        }
        None
    }

    #[test]
    fn feet_land_on_the_drawn_triangles() {
        let g = field();
        let mesh = terrain_mesh(&g, [0.1, 0.3, 0.1], [0.5, 0.6, 0.3]);
        let mut worst: f32 = 0.0;
        for k in 0..400 {
            // Points spread over the grid, off the sample lines.
            let x = -2.9 + 5.8 * ((k as f32 * 0.618_034) % 1.0);
            let z = -2.9 + 5.8 * ((k as f32 * 0.414_214 + 0.1) % 1.0);
            let want = drawn_height(&mesh, x, z).expect("point off the terrain");
            let hit = g.ray_down(Vec3::new(x, 10.0, z)).expect("ray missed");
            worst = worst.max((hit.point.y - want).abs());
        }
        assert!(worst < 1e-5, "ground and mesh differ by {worst}");
    }

    #[test]
    fn normals_are_the_drawn_faces() {
        let g = field();
        let (_, n) = g.sample(0.3, 0.1);
        let (h0, _) = g.sample(0.3, 0.1);
        let (hx, _) = g.sample(0.3 + 1e-3, 0.1);
        let (hz, _) = g.sample(0.3, 0.1 + 1e-3);
        let slope = Vec3::new(-(hx - h0) / 1e-3, 1.0, -(hz - h0) / 1e-3).normalize();
        assert!(n.dot(slope) > 0.9999, "normal {n} against slope {slope}");
        assert!((n.length() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn edges_continue_and_rays_from_below_miss() {
        let g = field();
        let f = g.field();
        let corner = f.heights[0];
        assert_eq!(g.sample(f.origin.0 - 5.0, f.origin.1 - 5.0).0, corner);
        assert!(g.ray_down(Vec3::new(0.0, -10.0, 0.0)).is_none());
    }

    #[test]
    fn built_in_grounds_are_recognised_and_answer_alike() {
        struct Own;
        impl Ground for Own {
            fn ray_down(&self, from: Vec3) -> Option<Hit> {
                Flat { height: 0.25 }.ray_down(from)
            }
        }
        let flat = CreatureGround::new(Flat { height: 0.5 });
        let field = CreatureGround::new(field());
        let own = CreatureGround::new(Own);
        assert!(matches!(flat.0, Source::Flat(_)) && matches!(field.0, Source::Field(_)));
        assert!(matches!(own.0, Source::Custom(_)));
        let p = Vec3::new(0.7, 9.0, -0.3);
        assert_eq!(flat.ray_down(p).map(|h| h.point.y), Some(0.5));
        assert_eq!(field.ray_down(p), self::field().ray_down(p));
        assert_eq!(own.ray_down(p).map(|h| h.point.y), Some(0.25));
    }

    #[test]
    fn terrain_faces_point_up() {
        let mesh = terrain_mesh(&field(), [0.0; 3], [1.0; 3]);
        let Some(VertexAttributeValues::Float32x3(n)) = mesh.attribute(Mesh::ATTRIBUTE_NORMAL) else {
            panic!("normals missing");
        };
        assert!(n.iter().all(|n| n[1] > 0.5));
    }
}
