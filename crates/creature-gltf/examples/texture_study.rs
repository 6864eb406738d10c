//! Per-face colours on a subdivided body (what the exporter writes) against a generated
//! texture with UVs (what the looks issue asked to weigh it against), in bytes, per kind over
//! seeds `0..N`: today's default `.glb`; the body's share of it (each face's corners its own
//! vertices, since its colour is the face's); the body welded (each
//! corner shared by the faces around it, as a texture lets it be: its colour no longer
//! differs from face to face) with 16-bit UVs and a seam; the body's pattern as a PNG at
//! three sizes (`creature::paint::cylinder_texture`, sRGB, 8 bits a channel); and the
//! whole file with a textured body at each size. Medians over the seeds.
//!     cargo run --release -p creature-gltf --example texture_study -- 100
//! The time the texture's colours take against the faces' is the `paint/` group of
//! `cargo bench -p creature --bench generate`.
use std::collections::HashSet;

use creature_gltf::{ExportOptions, bake, glb_from_clips};

/// Bytes a vertex takes in a quantized file: a u16 position padded to 8 bytes, u8 colour,
/// joints and weights (4 each); a textured vertex swaps the colour for two u16 UVs.
const VERTEX_BYTES: usize = 20;
/// The glTF JSON a texture adds: an image, a texture, a sampler, a material's texture slot
/// and the UV accessor and buffer views (measured on a hand-written file: about 400 bytes).
const TEXTURE_JSON: usize = 400;
const SIZES: [(usize, usize); 3] = [(64, 32), (128, 64), (256, 128)];

fn png_bytes(texels: &[[f32; 3]], w: usize, h: usize) -> usize {
    let srgb = |x: f32| {
        let x = x.clamp(0.0, 1.0);
        let s = if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 };
        (s * 255.0).round() as u8
    };
    let raw: Vec<u8> = texels.iter().flat_map(|c| c.map(srgb)).collect();
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, w as u32, h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::High);
    let mut writer = enc.write_header().expect("png header");
    writer.write_image_data(&raw).expect("png data");
    writer.finish().expect("png end");
    out.len()
}

fn median(v: &mut [usize]) -> usize {
    v.sort_unstable();
    v[v.len() / 2]
}

/// The median of byte counts `v`, in KB.
fn median_kb(v: &mut [usize]) -> f64 {
    median(v) as f64 / 1000.0
}

fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(50);
    println!("medians over seeds 0..{n}, KB of 1,000 bytes; faces and vertices are the body's");
    for kind in creature::Kind::ALL {
        let (mut files, mut faces, mut welded, mut body_now, mut body_tex) = (vec![], vec![], vec![], vec![], vec![]);
        let mut pngs = vec![Vec::new(); SIZES.len()];
        let mut textured = vec![Vec::new(); SIZES.len()];
        for seed in 0..n {
            let g = creature::Genome::sample(kind, seed);
            let c = creature::build(&g);
            let glb = glb_from_clips(&c, &bake::bake(&c), ExportOptions::default());
            let body = c.part("body").expect("a body");
            let m = &c.mesh;
            // The welded body: one vertex for each place and skin, and a second for each on
            // the texture's seam (the belly's midline, x = 0 below the body's axis).
            let vs = body.vertices.clone();
            let key = |v: usize| {
                let (p, j, w) = (m.positions[v], m.joints[v], m.weights[v]);
                (p.to_array().map(f32::to_bits), j, w.map(f32::to_bits))
            };
            let unique: HashSet<_> = vs.clone().map(key).collect();
            let mid_y = m.positions[vs.clone()].iter().map(|p| p.y).sum::<f32>() / vs.len() as f32;
            let seam: HashSet<_> =
                vs.clone().filter(|&v| m.positions[v].x.abs() < 1e-6 && m.positions[v].y < mid_y).map(key).collect();
            let f = body.triangles.len();
            let v = unique.len() + seam.len();
            // Unwelded, as the exporter writes it: every corner its own vertex, no indices.
            let now = 3 * f * VERTEX_BYTES;
            let tex_mesh = v * VERTEX_BYTES + 3 * f * 2;
            let (lo, hi) = m.positions[vs.clone()]
                .iter()
                .fold((glam::Vec3::MAX, glam::Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
            for (k, &(w, h)) in SIZES.iter().enumerate() {
                let t = creature::paint::cylinder_texture(&g.paint, &g.palette, g.stripes, (lo, hi), w, h);
                let b = png_bytes(&t, w, h);
                pngs[k].push(b);
                textured[k].push(glb.len() - now + tex_mesh + b + TEXTURE_JSON);
            }
            files.push(glb.len());
            faces.push(f);
            welded.push(v);
            body_now.push(now);
            body_tex.push(tex_mesh);
        }
        let faces = median(&mut faces);
        println!(
            "{kind:9} file {:6.1} KB | body: {faces} faces, {} vertices → {} welded; {:5.1} KB → {:5.1} KB",
            median_kb(&mut files),
            3 * faces,
            median(&mut welded),
            median_kb(&mut body_now),
            median_kb(&mut body_tex),
        );
        for (k, &(w, h)) in SIZES.iter().enumerate() {
            println!(
                "          texture {w:3}×{h:<3} PNG {:5.1} KB → file with a textured body {:6.1} KB",
                median_kb(&mut pngs[k]),
                median_kb(&mut textured[k])
            );
        }
    }
}
