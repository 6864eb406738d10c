//! The `.glb` writer.

use std::io::Write;
use std::path::Path;

use creature::Creature;
use glam::{Mat4, Vec3};
use serde_json::{Value, json};

/// The key under `asset.extras` that holds the generator's data: `genome` (the genome JSON)
/// and the derived figures `body_length`, `ride_height`, `scale` and `speed`.
pub const EXTRAS_KEY: &str = "creature";

/// Why a `.glb` could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The file could not be created, written or moved into place.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes are not a glTF file this crate can read.
    #[error("not a readable glTF file: {0}")]
    Parse(String),
    /// The file has no creature data, or data that does not read as a genome.
    #[error("no creature genome in the file: {0}")]
    Genome(String),
}

const ARRAY_BUFFER: u32 = 34962;
const BYTE: u32 = 5120;
const UNSIGNED_BYTE: u32 = 5121;
const SHORT: u32 = 5122;
const UNSIGNED_SHORT: u32 = 5123;
const FLOAT: u32 = 5126;

/// The glTF extension that lets mesh attributes be stored as 8- and 16-bit integers; a file
/// in [`Encoding::Quantized`] names it in `extensionsUsed` and `extensionsRequired`.
pub const KHR_MESH_QUANTIZATION: &str = "KHR_mesh_quantization";

/// A joint whose rotation stays within this angle (radians) of one value over a clip is
/// written with one key; one that stays this close to its rest rotation in every clip gets no
/// rotation channel at all.
const STILL_RAD: f32 = 1e-5;

/// Binary chunk under construction: views appended 4-byte aligned.
#[derive(Default)]
struct Bin {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    fn view(&mut self, bytes: &[u8], target: Option<u32>, stride: Option<usize>) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": self.data.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            v["target"] = t.into();
        }
        if let Some(s) = stride {
            v["byteStride"] = s.into();
        }
        self.data.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    /// An accessor at `offset` bytes into `view`; `extra` adds `min`, `max`, `normalized`.
    fn accessor(&mut self, view: usize, offset: usize, component: u32, count: usize, ty: &str, extra: Value) -> usize {
        let mut a = json!({ "bufferView": view, "componentType": component, "count": count, "type": ty });
        if offset != 0 {
            a["byteOffset"] = offset.into();
        }
        if let (Value::Object(a), Value::Object(e)) = (&mut a, extra) {
            a.extend(e);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// A vertex attribute: `values` of `width` bytes each, padded to a stride of a multiple of 4.
    fn attribute(&mut self, values: &[&[u8]], component: u32, ty: &str, extra: Value) -> usize {
        let width = values.first().map_or(4, |v| v.len());
        let stride = width.div_ceil(4) * 4;
        let mut bytes = Vec::with_capacity(values.len() * stride);
        for v in values {
            bytes.extend_from_slice(v);
            bytes.resize(bytes.len() + stride - v.len(), 0);
        }
        let view = self.view(&bytes, Some(ARRAY_BUFFER), (stride != width).then_some(stride));
        self.accessor(view, 0, component, values.len(), ty, extra)
    }
}

fn f32_bytes(values: impl IntoIterator<Item = f32>) -> Vec<u8> {
    values.into_iter().flat_map(f32::to_le_bytes).collect()
}

/// How the numbers of a `.glb` are stored: a trade of file size against precision and
/// against which loaders read the file.
///
/// | | [`Precise`](Encoding::Precise) | [`Compact`](Encoding::Compact) | [`Quantized`](Encoding::Quantized) (default) |
/// |---|---|---|---|
/// | rotation keys | float | normalized `i16` | normalized `i16` |
/// | positions | float | float | normalized `u16` (`KHR_mesh_quantization`) |
/// | normals | float | float | none for flat facets (clients compute flat normals), normalized `i8` (`KHR_mesh_quantization`) for [`creature::Style::Smooth`] |
/// | colours | float | normalized `u8` | normalized `u8` |
/// | skin weights | float | normalized `u16` | normalized `u8`, chosen per vertex for the clips' poses |
/// | joint indices | `u16` | `u8` | `u8` |
///
/// (Joint indices stay `u16` for a skeleton of more than 256 joints.) Whatever the
/// encoding, a joint that no clip moves gets no channel, and a channel that holds still
/// through a clip is written with one key; JSON numbers are the shortest decimals that read
/// back as the same `f32`.
///
/// `Quantized` is the default: the smallest files, within 0.01° of the baked rotations and
/// under half a millimetre of the float geometry at every key (see [`crate::error::measure`]),
/// and loaded by Blender, three.js and other loaders that implement `KHR_mesh_quantization`.
/// Its flat-faceted mesh has no `NORMAL`: glTF tells a client to compute flat normals then,
/// and as every corner of the unwelded mesh is its own vertex even a client that averages
/// normals per vertex gets the faces' own (three.js turns on flat shading, Blender and
/// Bevy 0.19 compute flat normals). A client that keeps a mesh without normals unlit or
/// welds its vertices first (Godot 4's importer re-indexes a surface and computes no
/// normals) needs `Compact`. Loaders without `KHR_mesh_quantization` (Bevy 0.19's among
/// them) refuse a quantized file: for them, `Compact` keeps to core glTF 2.0, with normals,
/// and is still about half the size of `Precise`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// Every attribute, key and matrix as a 32-bit float.
    Precise,
    /// Core glTF 2.0 only: quantized rotation keys, colours, skin weights and joint indices,
    /// float positions and normals.
    Compact,
    /// `Compact` plus `KHR_mesh_quantization` positions (normalized 16-bit integers, the
    /// dequantizing scale and offset folded into the skin's inverse bind matrices, as the
    /// extension prescribes for skinned meshes), 8-bit skin weights, and no normals for flat
    /// facets (normalized 8-bit ones for smooth shading).
    #[default]
    Quantized,
}

impl Encoding {
    /// Every encoding, smallest files last.
    pub const ALL: [Encoding; 3] = [Encoding::Precise, Encoding::Compact, Encoding::Quantized];

    /// The lowercase name used on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Precise => "precise",
            Encoding::Compact => "compact",
            Encoding::Quantized => "quantized",
        }
    }
}

impl std::fmt::Display for Encoding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Encoding {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "precise" | "float" | "f32" => Ok(Encoding::Precise),
            "compact" => Ok(Encoding::Compact),
            "quantized" | "quantised" => Ok(Encoding::Quantized),
            _ => Err(format!(
                "unknown encoding `{}`; expected quantized, compact or precise",
                s.chars().take(40).collect::<String>()
            )),
        }
    }
}

/// What to write besides the rigged mesh, and how.
///
/// ```
/// use creature_gltf::{Encoding, ExportOptions};
/// let opts = ExportOptions::default().with_encoding(Encoding::Compact).with_clips(false);
/// assert_eq!(opts.encoding, Encoding::Compact);
/// assert_eq!(ExportOptions::default().encoding, Encoding::Quantized);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportOptions {
    /// Bake and write the kind's clips (idle, move, turn left, turn right). The default is
    /// `true`.
    pub clips: bool,
    /// Shading: flat facets (the default) or smooth normals.
    pub style: creature::Style,
    /// How numbers are stored (the default: [`Encoding::Quantized`]).
    pub encoding: Encoding,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions { clips: true, style: creature::Style::Lowpoly, encoding: Encoding::default() }
    }
}

impl ExportOptions {
    /// These options with clips on or off.
    #[must_use]
    pub fn with_clips(self, clips: bool) -> Self {
        ExportOptions { clips, ..self }
    }

    /// These options with the given shading style.
    #[must_use]
    pub fn with_style(self, style: creature::Style) -> Self {
        ExportOptions { style, ..self }
    }

    /// These options with the given encoding.
    #[must_use]
    pub fn with_encoding(self, encoding: Encoding) -> Self {
        ExportOptions { encoding, ..self }
    }
}

/// The creature as `.glb` bytes, with its baked clips, in the default encoding. The same
/// creature always gives the same bytes.
#[must_use]
pub fn to_glb(c: &Creature) -> Vec<u8> {
    to_glb_with(c, ExportOptions::default())
}

/// The creature as `.glb` bytes, with the given options.
#[must_use]
pub fn to_glb_with(c: &Creature, options: ExportOptions) -> Vec<u8> {
    let clips = if options.clips { crate::bake::bake(c) } else { Vec::new() };
    glb_from_clips(c, &clips, options)
}

/// The `.glb` of a creature with clips already baked (see [`crate::bake::bake`]): for callers
/// that also need the clips, such as the quantization error report.
///
/// # Panics
/// If a clip was baked from a creature with another skeleton (fewer joints than `c`).
#[must_use]
pub fn glb_from_clips(c: &Creature, clips: &[crate::bake::Clip], options: ExportOptions) -> Vec<u8> {
    use crate::quant;
    let enc = options.encoding;
    let small = enc != Encoding::Precise;
    let corners = c.mesh.styled_corners(options.style);
    let n = corners.len();
    let (lo, hi) = corners
        .iter()
        .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(l, h), k| (l.min(k.position), h.max(k.position)));

    let mut bin = Bin::default();
    let (a_pos, dequantize) = if enc == Encoding::Quantized {
        let (q, dequantize) = quant::positions(corners.iter().map(|k| k.position), lo, hi);
        let (qlo, qhi) = q.iter().fold(([u16::MAX; 3], [u16::MIN; 3]), |(mut l, mut h), p| {
            for a in 0..3 {
                l[a] = l[a].min(p[a]);
                h[a] = h[a].max(p[a]);
            }
            (l, h)
        });
        let bytes: Vec<Vec<u8>> = q.iter().map(|p| p.iter().flat_map(|x| x.to_le_bytes()).collect()).collect();
        let refs: Vec<&[u8]> = bytes.iter().map(Vec::as_slice).collect();
        // A normalized accessor's bounds are its raw integers.
        let extra = json!({ "normalized": true, "min": qlo, "max": qhi });
        (bin.attribute(&refs, UNSIGNED_SHORT, "VEC3", extra), dequantize)
    } else {
        let v = bin.view(&f32_bytes(corners.iter().flat_map(|k| k.position.to_array())), Some(ARRAY_BUFFER), None);
        (bin.accessor(v, 0, FLOAT, n, "VEC3", json!({ "min": lo.to_array(), "max": hi.to_array() })), Mat4::IDENTITY)
    };
    // Flat facets in the quantized encoding carry no normals: a glTF client computes flat
    // normals for a primitive without them (the spec's rule), and every corner of this
    // unwelded mesh is its own vertex, so even a client that averages normals per vertex
    // gets the faces' own.
    let flat_normals = enc == Encoding::Quantized && options.style == creature::Style::Lowpoly;
    let a_nor = if flat_normals {
        None
    } else if enc == Encoding::Quantized {
        let bytes: Vec<[u8; 3]> =
            corners.iter().map(|k| quant::normal_snorm8(k.normal).map(|x| x.to_le_bytes()[0])).collect();
        let refs: Vec<&[u8]> = bytes.iter().map(|b| b.as_slice()).collect();
        Some(bin.attribute(&refs, BYTE, "VEC3", json!({ "normalized": true })))
    } else {
        let v = bin.view(&f32_bytes(corners.iter().flat_map(|k| k.normal.to_array())), Some(ARRAY_BUFFER), None);
        Some(bin.accessor(v, 0, FLOAT, n, "VEC3", json!({})))
    };
    let a_col = if small {
        let bytes: Vec<[u8; 3]> = corners.iter().map(|k| k.colour.map(quant::unorm8)).collect();
        let refs: Vec<&[u8]> = bytes.iter().map(|b| b.as_slice()).collect();
        bin.attribute(&refs, UNSIGNED_BYTE, "VEC3", json!({ "normalized": true }))
    } else {
        let v = bin.view(&f32_bytes(corners.iter().flat_map(|k| k.colour)), Some(ARRAY_BUFFER), None);
        bin.accessor(v, 0, FLOAT, n, "VEC3", json!({}))
    };
    let (a_jnt, a_wgt) = if small {
        // Quantized: 8-bit weights where they keep every vertex within BYTE_WEIGHTS_M of
        // the float skin at every key; else, and in compact, 16-bit (integers summing to
        // 255 or 65535).
        let bytes = if enc == Encoding::Quantized { byte_weights_for_clips(c, clips) } else { None };
        let byte_weights = bytes.is_some();
        let weights: Vec<[u16; 4]> = if let Some(per_vertex) = bytes {
            c.mesh.triangles.iter().flatten().map(|&v| per_vertex[v as usize].map(u16::from)).collect()
        } else {
            corners.iter().map(|k| quant::weights_unorm16(k.weights)).collect()
        };
        // An influence whose weight rounds to 0 names joint 0 (the validator's
        // ACCESSOR_JOINTS_USED_ZERO_WEIGHT).
        let joints: Vec<[u16; 4]> = corners
            .iter()
            .zip(&weights)
            .map(|(k, w)| std::array::from_fn(|i| if w[i] == 0 { 0 } else { k.joints[i] }))
            .collect();
        let a_jnt = if c.skeleton.len() <= 256 {
            let bytes: Vec<[u8; 4]> = joints.iter().map(|j| j.map(|x| x as u8)).collect();
            let refs: Vec<&[u8]> = bytes.iter().map(|b| b.as_slice()).collect();
            bin.attribute(&refs, UNSIGNED_BYTE, "VEC4", json!({}))
        } else {
            let bytes: Vec<u8> = joints.iter().flatten().flat_map(|j| j.to_le_bytes()).collect();
            let v = bin.view(&bytes, Some(ARRAY_BUFFER), None);
            bin.accessor(v, 0, UNSIGNED_SHORT, n, "VEC4", json!({}))
        };
        let a_wgt = if byte_weights {
            let bytes: Vec<u8> = weights.iter().flatten().map(|&w| w as u8).collect();
            let v = bin.view(&bytes, Some(ARRAY_BUFFER), None);
            bin.accessor(v, 0, UNSIGNED_BYTE, n, "VEC4", json!({ "normalized": true }))
        } else {
            let bytes: Vec<u8> = weights.iter().flatten().flat_map(|w| w.to_le_bytes()).collect();
            let v = bin.view(&bytes, Some(ARRAY_BUFFER), None);
            bin.accessor(v, 0, UNSIGNED_SHORT, n, "VEC4", json!({ "normalized": true }))
        };
        (a_jnt, a_wgt)
    } else {
        let bytes: Vec<u8> = corners.iter().flat_map(|k| k.joints).flat_map(|j| j.to_le_bytes()).collect();
        let v = bin.view(&bytes, Some(ARRAY_BUFFER), None);
        let a_jnt = bin.accessor(v, 0, UNSIGNED_SHORT, n, "VEC4", json!({}));
        let v = bin.view(&f32_bytes(corners.iter().flat_map(|k| k.weights)), Some(ARRAY_BUFFER), None);
        (a_jnt, bin.accessor(v, 0, FLOAT, n, "VEC4", json!({})))
    };

    // Quantized positions lie in the unit cube: the dequantizing transform comes first in every
    // inverse bind matrix (a skinned mesh ignores its node's transform).
    let rest = c.skeleton.rest_model();
    let ibm = f32_bytes(rest.iter().flat_map(|a| (Mat4::from(a.inverse()) * dequantize).to_cols_array()));
    let v = bin.view(&ibm, None, None);
    let a_ibm = bin.accessor(v, 0, FLOAT, rest.len(), "MAT4", json!({}));

    // Nodes: the joints first (same indices as the skeleton), then sockets, then the mesh.
    let joints = c.skeleton.len();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); joints];
    for (i, p) in c.skeleton.parents.iter().enumerate() {
        if let Some(p) = p {
            children[*p].push(i);
        }
    }
    for (s, sock) in c.sockets.iter().enumerate() {
        children[sock.joint].push(joints + s);
    }
    let mut nodes: Vec<Value> = (0..joints)
        .map(|i| {
            let t = c.skeleton.rest[i];
            let mut node = json!({ "name": c.skeleton.names[i] });
            if t.translation != Vec3::ZERO {
                node["translation"] = json!(t.translation.to_array());
            }
            let q = t.rotation.normalize();
            if q != glam::Quat::IDENTITY {
                node["rotation"] = json!(q.to_array());
            }
            if !children[i].is_empty() {
                node["children"] = json!(children[i]);
            }
            node
        })
        .collect();
    for s in &c.sockets {
        nodes.push(json!({ "name": s.name, "translation": s.offset.to_array() }));
    }
    let mesh_node = nodes.len();
    nodes.push(json!({ "name": "creature", "mesh": 0, "skin": 0 }));

    let animations = Animations::new(c, clips, enc).write(&mut bin, clips);

    let extras = json!({ EXTRAS_KEY: {
        "genome": serde_json::to_value(&c.genome).expect("a genome always serialises"),
        "body_length": c.body_length,
        "ride_height": c.ride_height,
        "scale": c.scale,
        "speed": c.speed,
    }});
    let mut attributes = json!({ "POSITION": a_pos, "COLOR_0": a_col, "JOINTS_0": a_jnt, "WEIGHTS_0": a_wgt });
    if let Some(a) = a_nor {
        attributes["NORMAL"] = a.into();
    }
    let mut root = json!({
        "asset": {
            "version": "2.0",
            "generator": concat!("creature ", env!("CARGO_PKG_VERSION")),
            "extras": extras,
        },
        "scene": 0,
        "scenes": [{ "name": c.kind().name(), "nodes": [0, mesh_node] }],
        "nodes": nodes,
        "meshes": [{ "name": "creature", "primitives": [{
            "attributes": attributes,
            "material": 0,
        }]}],
        "materials": [{
            "name": "creature",
            "pbrMetallicRoughness": { "baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.85 },
        }],
        "skins": [{ "name": "skeleton", "inverseBindMatrices": a_ibm, "joints": (0..joints).collect::<Vec<_>>(), "skeleton": 0 }],
        "animations": animations,
        "accessors": bin.accessors,
        "bufferViews": bin.views,
        "buffers": [{ "byteLength": bin.data.len() }],
    });
    if enc == Encoding::Quantized {
        root["extensionsUsed"] = json!([KHR_MESH_QUANTIZATION]);
        root["extensionsRequired"] = json!([KHR_MESH_QUANTIZATION]);
    }
    shorten_floats(&mut root);
    pack_glb(&serde_json::to_vec(&root).expect("JSON always serialises"), bin.data)
}

/// The most that 8-bit skin weights may move a vertex from where float weights put it, at
/// any key of any clip, metres: past it a file keeps 16-bit weights (a few swimmers, whose
/// bodies bend far between bones that share vertices). The rest of the half millimetre
/// allowed is for the positions' and rotation keys' own rounding.
const BYTE_WEIGHTS_M: f32 = 0.3e-3;

/// Every mesh vertex's skin weights as normalized `u8`, each chosen for the poses of
/// `clips` (every key; see `quant::weights_unorm8_for`), or `None` where some vertex would
/// still stray more than [`BYTE_WEIGHTS_M`].
fn byte_weights_for_clips(c: &Creature, clips: &[crate::bake::Clip]) -> Option<Vec<[u8; 4]>> {
    let n = c.skeleton.len();
    let rest_inv: Vec<Mat4> = c.skeleton.rest_model().iter().map(|a| Mat4::from(a.inverse())).collect();
    // Skin matrices (world × inverse bind) at every key of every clip;
    // the rest pose's are the identity and move no vertex apart, so they are left out.
    let mut poses: Vec<Vec<glam::Affine3A>> = Vec::new();
    for clip in clips {
        for k in 0..clip.times.len() {
            let mut world = vec![Mat4::IDENTITY; n];
            for j in 0..n {
                let t = if j == 0 { clip.root_translation[k] } else { c.skeleton.rest[j].translation };
                let m = Mat4::from_rotation_translation(clip.rotations[j][k].normalize(), t);
                world[j] = c.skeleton.parents[j].map_or(m, |p| world[p] * m);
            }
            poses.push(world.iter().zip(&rest_inv).map(|(w, i)| glam::Affine3A::from_mat4(*w * *i)).collect());
        }
    }
    c.mesh
        .positions
        .iter()
        .zip(c.mesh.joints.iter().zip(&c.mesh.weights))
        .map(|(&p, (j, &w))| {
            if w.iter().filter(|&&x| x > 0.0).count() < 2 {
                // One bone: nothing to choose.
                return Some(crate::quant::weights_unorm8(w));
            }
            let skinned: Vec<[Vec3; 4]> = poses
                .iter()
                .map(|m| {
                    std::array::from_fn(|i| {
                        if w[i] > 0.0 { m.get(j[i] as usize).map_or(p, |m| m.transform_point3(p)) } else { p }
                    })
                })
                .collect();
            let (codes, off) = crate::quant::weights_unorm8_for(w, &skinned);
            (off <= BYTE_WEIGHTS_M).then_some(codes)
        })
        .collect()
}

/// Writes every JSON number that holds an `f32` (they all do here: positions, rotations,
/// bounds, the genome's genes) as the shortest decimal that reads back as the same `f32`
/// (an `f32` widened to `f64` prints with up to 17 digits: `0.1f32` as
/// `0.10000000149011612`). Numbers that are not exactly an `f32`, and those whose short form
/// would not read back through `serde_json` as the same `f32`, stay as they are.
fn shorten_floats(v: &mut Value) {
    match v {
        Value::Number(n) if n.is_f64() => {
            let Some(x) = n.as_f64() else { return };
            let f = x as f32;
            if f64::from(f) != x || !f.is_finite() {
                return;
            }
            let short = format!("{f}");
            if serde_json::from_str::<f32>(&short).ok() != Some(f) {
                return;
            }
            if let Ok(Value::Number(m)) = serde_json::from_str::<Value>(&short) {
                *n = m;
            }
        }
        Value::Array(a) => a.iter_mut().for_each(shorten_floats),
        Value::Object(o) => o.values_mut().for_each(shorten_floats),
        _ => {}
    }
}

/// Which channels the clips need, decided over all of them: a joint that some clip turns
/// gets a rotation channel in every clip (one key where it holds still), so that playing one
/// clip after another never leaves a joint where the last clip put it.
struct Animations {
    encoding: Encoding,
    parents: Vec<Option<usize>>,
    rest: Vec<glam::Quat>,
    rotated: Vec<bool>,
    translated: bool,
    /// The shared one-key input accessor, once written.
    one_key: Option<usize>,
}

impl Animations {
    fn new(c: &Creature, clips: &[crate::bake::Clip], encoding: Encoding) -> Self {
        let rotated = (0..c.skeleton.len())
            .map(|j| {
                let rest = c.skeleton.rest[j].rotation.normalize();
                clips.iter().any(|k| k.rotations[j].iter().any(|q| crate::quant::angle(*q, rest) > STILL_RAD))
            })
            .collect();
        let rest = c.skeleton.rest[0].translation;
        let translated = clips.iter().any(|k| k.root_translation.iter().any(|t| t.distance(rest) > 1e-6));
        Animations {
            encoding,
            parents: c.skeleton.parents.clone(),
            rest: c.skeleton.rest.iter().map(|t| t.rotation.normalize()).collect(),
            rotated,
            translated,
            one_key: None,
        }
    }

    fn write(mut self, bin: &mut Bin, clips: &[crate::bake::Clip]) -> Vec<Value> {
        clips.iter().map(|clip| self.animation(bin, clip)).collect()
    }

    /// The clip's rotation keys as normalized `i16`, joint by joint down each chain: each
    /// joint's key is the local rotation that puts it, under its parent as the file has it
    /// (quantized), nearest its float world rotation. Rounding errors then do not add up
    /// along a chain: a wing tip or tail tip is as close as a hip. A joint that holds still
    /// through the clip gets one key, likewise chosen for the first key.
    fn rotation_codes(&self, clip: &crate::bake::Clip) -> Vec<Vec<[i16; 4]>> {
        use crate::quant::{quat_from_snorm16, quat_snorm16};
        let keys = clip.times.len();
        let n = clip.rotations.len();
        let mut float_world: Vec<Vec<glam::Quat>> = Vec::with_capacity(n);
        let mut file_world: Vec<Vec<glam::Quat>> = Vec::with_capacity(n);
        let mut codes = vec![Vec::new(); n];
        for (j, rot) in clip.rotations.iter().enumerate() {
            let parent = self.parents[j];
            let of = |w: &Vec<Vec<glam::Quat>>, k: usize| parent.map_or(glam::Quat::IDENTITY, |p| w[p][k]);
            let fw: Vec<glam::Quat> = (0..keys).map(|k| (of(&float_world, k) * rot[k]).normalize()).collect();
            let still = rot.iter().all(|q| crate::quant::angle(*q, rot[0]) <= STILL_RAD);
            let local: Vec<glam::Quat> = if !self.rotated[j] {
                vec![self.rest[j]; keys]
            } else if still {
                // Compensated at the first key: a chain of still joints (a bent neck) does
                // not add up its rounding either.
                let mut target = (of(&file_world, 0).inverse() * fw[0]).normalize();
                if target.dot(rot[0]) < 0.0 {
                    target = -target;
                }
                codes[j] = vec![quat_snorm16(target)];
                vec![quat_from_snorm16(codes[j][0]); keys]
            } else {
                let mut prev = rot[0];
                (0..keys)
                    .map(|k| {
                        let mut target = (of(&file_world, k).inverse() * fw[k]).normalize();
                        // Neighbouring keys in one hemisphere, so interpolation takes the
                        // short way.
                        if target.dot(prev) < 0.0 {
                            target = -target;
                        }
                        let c = quat_snorm16(target);
                        codes[j].push(c);
                        prev = quat_from_snorm16(c);
                        prev
                    })
                    .collect()
            };
            let world = (0..keys).map(|k| (of(&file_world, k) * local[k]).normalize()).collect();
            file_world.push(world);
            float_world.push(fw);
        }
        codes
    }

    fn one_key(&mut self, bin: &mut Bin) -> usize {
        *self.one_key.get_or_insert_with(|| {
            let v = bin.view(&f32_bytes([0.0]), None, None);
            bin.accessor(v, 0, FLOAT, 1, "SCALAR", json!({ "min": [0.0], "max": [0.0] }))
        })
    }

    /// Writes one clip's keys and returns its glTF animation: a rotation channel for every
    /// joint that moves in some clip, and the root's translation (root motion).
    fn animation(&mut self, bin: &mut Bin, clip: &crate::bake::Clip) -> Value {
        let keys = clip.times.len();
        let v = bin.view(&f32_bytes(clip.times.iter().copied()), None, None);
        let t_max = clip.times.last().copied().unwrap_or(0.0);
        let input = bin.accessor(v, 0, FLOAT, keys, "SCALAR", json!({ "min": [0.0], "max": [t_max] }));
        let small = self.encoding != Encoding::Precise;
        // All rotation outputs of the clip in one buffer view.
        let mut bytes = Vec::new();
        let mut outputs = Vec::new();
        let codes = if small { Some(self.rotation_codes(clip)) } else { None };
        for (joint, rot) in clip.rotations.iter().enumerate() {
            if !self.rotated[joint] {
                continue;
            }
            if let Some(codes) = &codes {
                let c = &codes[joint];
                outputs.push((joint, bytes.len(), c.len()));
                bytes.extend(c.iter().flatten().flat_map(|x| x.to_le_bytes()));
            } else {
                let still = rot.iter().all(|q| crate::quant::angle(*q, rot[0]) <= STILL_RAD);
                let used = if still { &rot[..1] } else { &rot[..] };
                outputs.push((joint, bytes.len(), used.len()));
                bytes.extend(f32_bytes(used.iter().flat_map(|q| q.normalize().to_array())));
            }
        }
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        if !outputs.is_empty() {
            let view = bin.view(&bytes, None, None);
            for (joint, offset, count) in outputs {
                let out = if small {
                    bin.accessor(view, offset, SHORT, count, "VEC4", json!({ "normalized": true }))
                } else {
                    bin.accessor(view, offset, FLOAT, count, "VEC4", json!({}))
                };
                let input = if count == 1 { self.one_key(bin) } else { input };
                samplers.push(json!({ "input": input, "output": out }));
                channels
                    .push(json!({ "sampler": samplers.len() - 1, "target": { "node": joint, "path": "rotation" } }));
            }
        }
        if self.translated {
            let t = &clip.root_translation;
            let still = t.iter().all(|p| p.distance(t[0]) <= 1e-6);
            let used = if still { &t[..1] } else { &t[..] };
            let v = bin.view(&f32_bytes(used.iter().flat_map(|p| p.to_array())), None, None);
            let out = bin.accessor(v, 0, FLOAT, used.len(), "VEC3", json!({}));
            let input = if still { self.one_key(bin) } else { input };
            samplers.push(json!({ "input": input, "output": out }));
            channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": 0, "path": "translation" } }));
        }
        json!({
            "name": clip.name,
            "samplers": samplers,
            "channels": channels,
            "extras": {
                "seam_deg": clip.seam_deg,
                "loop": clip.looping,
                "cycles": clip.cycles,
                // Per leg foot: the runs of keys where it is planted (see [`stance_runs`]).
                "contacts": clip.contacts.iter().map(|(name, on)| (name.clone(), json!(stance_runs(on)))).collect::<serde_json::Map<String, Value>>(),
            },
        })
    }
}

/// A foot's contact curve as the runs of keys where it is planted: `[first, end]` pairs,
/// `end` exclusive, in key order (`[[0, 12], [30, 41]]`: planted at keys 0 to 11 and 30 to
/// 40). [`contacts_from_runs`] reads it back.
#[must_use]
pub fn stance_runs(on: &[bool]) -> Vec<[usize; 2]> {
    let mut runs = Vec::new();
    let mut start = None;
    for (k, &p) in on.iter().chain([&false]).enumerate() {
        match (p, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                runs.push([s, k]);
                start = None;
            }
            _ => {}
        }
    }
    runs
}

/// A contact curve of `keys` keys from its runs (as [`stance_runs`] writes them, read from a
/// clip's `contacts` extras); `None` if the value is not a list of `[first, end]` pairs
/// within `0..=keys`.
#[must_use]
pub fn contacts_from_runs(runs: &Value, keys: usize) -> Option<Vec<bool>> {
    let mut on = vec![false; keys];
    for r in runs.as_array()? {
        let (a, b) = (r.get(0)?.as_u64()? as usize, r.get(1)?.as_u64()? as usize);
        if a > b || b > keys {
            return None;
        }
        on[a..b].fill(true);
    }
    Some(on)
}

/// Packs a JSON chunk and a binary chunk into a GLB container (version 2), padding the JSON
/// with spaces and the binary with zeros to 4 bytes and writing every length; for tools and
/// tests that edit an exported file's JSON and pack it again.
///
/// ```
/// let glb = creature_gltf::pack_glb(br#"{"asset":{"version":"2.0"}}"#, vec![1, 2, 3]);
/// assert_eq!(&glb[0..4], b"glTF");
/// assert_eq!(u32::from_le_bytes(glb[8..12].try_into().unwrap()) as usize, glb.len());
/// assert_eq!(glb.len() % 4, 0);
/// ```
#[must_use]
pub fn pack_glb(json: &[u8], mut bin: Vec<u8>) -> Vec<u8> {
    let mut json = json.to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Writes `bytes` to `path` atomically: to a temporary file beside it, then renamed into
/// place, so a failure never leaves a partial file at `path`.
///
/// As other tools do, a symbolic link at `path` is followed and the file it points to is
/// replaced (the link stays), and a path that is not a regular file (a character device such
/// as `/dev/null`, a FIFO) is written to directly, never replaced. A directory is an error.
/// The temporary file (`.creature-<pid>-<n>.tmp`, short whatever the target's name) is
/// removed on error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let err = |source| ExportError::Write { path: path.display().to_string(), source };
    let target = resolve_links(path).map_err(err)?;
    match std::fs::metadata(&target) {
        Ok(m) if m.is_dir() => return Err(err(std::io::Error::other("it is a directory"))),
        Ok(m) if !m.is_file() => {
            // A device or a FIFO: write through, as a shell redirection does.
            let mut f = std::fs::OpenOptions::new().write(true).open(&target).map_err(err)?;
            return f.write_all(bytes).and_then(|()| f.flush()).map_err(err);
        }
        _ => {}
    }
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    if target.file_name().is_none() {
        return Err(err(std::io::Error::other("the path has no file name")));
    }
    let (tmp, mut f) = temp_file(&dir).map_err(err)?;
    let result = (|| {
        f.write_all(bytes)?;
        if let Ok(m) = std::fs::metadata(&target) {
            // Replacing a file keeps its permissions.
            f.set_permissions(m.permissions())?;
        }
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, &target)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(err(e));
    }
    Ok(())
}

/// Follows symbolic links at the last component of `path` (dangling ones too: their target
/// is where the file goes).
fn resolve_links(path: &Path) -> std::io::Result<std::path::PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// Creates a new, short-named temporary file in `dir`.
fn temp_file(dir: &Path) -> std::io::Result<(std::path::PathBuf, std::fs::File)> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    loop {
        let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let tmp = dir.join(format!(".creature-{}-{n}.tmp", std::process::id()));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            // Left behind by an earlier process with the same id: try the next number.
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1_000_000 => {}
            Err(e) => return Err(e),
        }
    }
}

/// Writes the creature as a `.glb` file, atomically (see [`to_glb`]).
pub fn write_glb(c: &Creature, path: &Path) -> Result<(), ExportError> {
    write_atomic(path, &to_glb(c))
}

/// Writes the creature's `.glb` with the given options, as [`write_glb`] does.
pub fn write_glb_with(c: &Creature, path: &Path, options: ExportOptions) -> Result<(), ExportError> {
    write_atomic(path, &to_glb_with(c, options))
}
