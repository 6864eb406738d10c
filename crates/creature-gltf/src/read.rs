//! A `.glb` read back as an engine reads it, whatever its [`crate::Encoding`]: accessors of
//! any component type decoded to floats (normalized integers by the glTF equations), the
//! positions skinned through the inverse bind matrices (where `KHR_mesh_quantization`'s
//! dequantizing transform lives), and every animation channel sampled at its clip's key
//! times (a one-key channel holds its value). Tests and [`crate::measure`] read files through
//! this.
//!
//! ```
//! use creature::{Genome, Kind};
//! let c = creature::build(&Genome::sample(Kind::Walking, 3));
//! let glb = creature_gltf::read::read_glb(&creature_gltf::to_glb(&c)).unwrap();
//! let rest = glb.skin_positions(&glb.world(None, 0)).unwrap();
//! // The first corner of the first triangle, back in metres.
//! let p = c.mesh.positions[c.mesh.triangles[0][0] as usize];
//! assert!(rest[0].distance(p) < 1e-4);
//! ```

use glam::{Mat4, Quat, Vec3};

use crate::export::KHR_MESH_QUANTIZATION;

/// A node of the file, at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Its name (empty when it has none).
    pub name: String,
    /// Its parent node.
    pub parent: Option<usize>,
    /// Rest translation.
    pub translation: Vec3,
    /// Rest rotation.
    pub rotation: Quat,
    /// Rest scale.
    pub scale: Vec3,
}

/// The first skinned mesh primitive, decoded to floats (positions as stored: for a quantized
/// file, integer codes that the inverse bind matrices take to model space).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Skinned {
    /// `POSITION`.
    pub positions: Vec<Vec3>,
    /// `NORMAL`; for a primitive without it, the flat normals a client computes (glTF's
    /// rule): each triangle's from its corners as stored.
    pub normals: Vec<Vec3>,
    /// `COLOR_0` as RGBA.
    pub colours: Vec<[f32; 4]>,
    /// `JOINTS_0`: indices into [`Skinned::joint_nodes`].
    pub joints: Vec<[u16; 4]>,
    /// `WEIGHTS_0`.
    pub weights: Vec<[f32; 4]>,
    /// The skin's joints, as node indices.
    pub joint_nodes: Vec<usize>,
    /// The skin's inverse bind matrices.
    pub inverse_binds: Vec<Mat4>,
}

/// One animation, every channel sampled at the clip's key times.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ClipKeys {
    /// The animation's name.
    pub name: String,
    /// Key times: the longest input of its channels.
    pub times: Vec<f32>,
    /// Per node, its rotation at every key, if a channel drives it.
    pub rotations: Vec<Option<Vec<Quat>>>,
    /// Per node, its translation at every key, if a channel drives it.
    pub translations: Vec<Option<Vec<Vec3>>>,
    /// The animation's extras (`null` when it has none).
    pub extras: serde_json::Value,
}

/// A `.glb` decoded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Glb {
    /// Every node.
    pub nodes: Vec<Node>,
    /// Node indices, parents before children.
    pub order: Vec<usize>,
    /// The skinned mesh, if there is one.
    pub mesh: Option<Skinned>,
    /// Every animation.
    pub clips: Vec<ClipKeys>,
    /// The file's `extensionsRequired`.
    pub extensions_required: Vec<String>,
}

/// A parsed file: the validated document, its binary chunk, and its `extensionsRequired` as
/// written.
pub type Parsed = (gltf::Document, Option<Vec<u8>>, Vec<String>);

/// Parses a `.glb` with the `gltf` crate, which refuses files that require an extension it
/// does not know: `KHR_mesh_quantization` is taken out of `extensionsRequired` first (this
/// module decodes it), then the document is validated.
///
/// # Errors
/// If the bytes are not a valid glTF document.
pub fn parse(bytes: &[u8]) -> Result<Parsed, String> {
    let g = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| e.to_string())?;
    let blob = g.blob;
    let mut root = g.document.into_json();
    let required = root.extensions_required.clone();
    root.extensions_required.retain(|e| e != KHR_MESH_QUANTIZATION);
    let doc = gltf::Document::from_json(root).map_err(|e| e.to_string())?;
    Ok((doc, blob, required))
}

/// An accessor's values as floats, `dimensions` per element, normalized integers decoded by
/// the glTF equations (`max(c / 127, -1)`, `c / 255`, `max(c / 32767, -1)`, `c / 65535`).
///
/// # Errors
/// If the accessor is sparse, has no buffer view, or reaches past its view or the blob.
pub fn accessor_f32(acc: &gltf::Accessor, blob: &[u8]) -> Result<(Vec<f32>, usize), String> {
    use gltf::accessor::DataType;
    let view = acc.view().ok_or_else(|| format!("accessor {} has no buffer view", acc.index()))?;
    if acc.sparse().is_some() {
        return Err(format!("accessor {} is sparse", acc.index()));
    }
    let size = acc.data_type().size();
    let dims = acc.dimensions().multiplicity();
    let elem = size * dims;
    let stride = view.stride().unwrap_or(elem);
    let start = view.offset() + acc.offset();
    let count = acc.count();
    let end = if count == 0 { start } else { start + (count - 1) * stride + elem };
    if end > view.offset() + view.length() || end > blob.len() {
        return Err(format!("accessor {} reaches past its data", acc.index()));
    }
    let norm = acc.normalized();
    let mut out = Vec::with_capacity(count * dims);
    for i in 0..count {
        for c in 0..dims {
            let at = start + i * stride + c * size;
            let b = &blob[at..at + size];
            let x = match acc.data_type() {
                DataType::I8 => {
                    let v = f32::from(b[0] as i8);
                    if norm { (v / 127.0).max(-1.0) } else { v }
                }
                DataType::U8 => {
                    let v = f32::from(b[0]);
                    if norm { v / 255.0 } else { v }
                }
                DataType::I16 => {
                    let v = f32::from(i16::from_le_bytes([b[0], b[1]]));
                    if norm { (v / 32767.0).max(-1.0) } else { v }
                }
                DataType::U16 => {
                    let v = f32::from(u16::from_le_bytes([b[0], b[1]]));
                    if norm { v / 65535.0 } else { v }
                }
                DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
                DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
            };
            out.push(x);
        }
    }
    Ok((out, dims))
}

fn vec3s(acc: &gltf::Accessor, blob: &[u8]) -> Result<Vec<Vec3>, String> {
    let (v, d) = accessor_f32(acc, blob)?;
    if d != 3 {
        return Err(format!("accessor {} is not VEC3", acc.index()));
    }
    Ok(v.chunks_exact(3).map(Vec3::from_slice).collect())
}

fn vec4s(acc: &gltf::Accessor, blob: &[u8]) -> Result<Vec<[f32; 4]>, String> {
    let (v, d) = accessor_f32(acc, blob)?;
    match d {
        4 => Ok(v.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect()),
        3 => Ok(v.chunks_exact(3).map(|c| [c[0], c[1], c[2], 1.0]).collect()),
        _ => Err(format!("accessor {} is not VEC3 or VEC4", acc.index())),
    }
}

/// Decodes a `.glb`.
///
/// # Errors
/// If it does not parse (see [`parse`]), has no binary chunk, or an accessor cannot be read.
pub fn read_glb(bytes: &[u8]) -> Result<Glb, String> {
    let (doc, blob, extensions_required) = parse(bytes)?;
    let blob = blob.ok_or("no binary chunk")?;
    let mut nodes: Vec<Node> = doc
        .nodes()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            Node {
                name: n.name().unwrap_or("").to_owned(),
                parent: None,
                translation: Vec3::from(t),
                rotation: Quat::from_array(r),
                scale: Vec3::from(s),
            }
        })
        .collect();
    for n in doc.nodes() {
        for ch in n.children() {
            nodes[ch.index()].parent = Some(n.index());
        }
    }
    let mut order = Vec::with_capacity(nodes.len());
    let mut placed = vec![false; nodes.len()];
    while order.len() < nodes.len() {
        let before = order.len();
        for i in 0..nodes.len() {
            if !placed[i] && nodes[i].parent.is_none_or(|p| placed[p]) {
                placed[i] = true;
                order.push(i);
            }
        }
        if order.len() == before {
            return Err("node cycle".into());
        }
    }

    let mut mesh = None;
    if let Some(node) = doc.nodes().find(|n| n.mesh().is_some() && n.skin().is_some()) {
        let skin = node.skin().expect("checked");
        let prim = node.mesh().expect("checked").primitives().next().ok_or("a mesh without primitives")?;
        let attr = |s: gltf::Semantic| prim.get(&s).ok_or_else(|| format!("no {s:?} attribute"));
        let positions = vec3s(&attr(gltf::Semantic::Positions)?, &blob)?;
        let normals = match prim.get(&gltf::Semantic::Normals) {
            Some(a) => vec3s(&a, &blob)?,
            None => positions
                .chunks_exact(3)
                .flat_map(|t| [(t[1] - t[0]).cross(t[2] - t[0]).try_normalize().unwrap_or(Vec3::Y); 3])
                .collect(),
        };
        let colours = match prim.get(&gltf::Semantic::Colors(0)) {
            Some(a) => vec4s(&a, &blob)?,
            None => Vec::new(),
        };
        let joints =
            vec4s(&attr(gltf::Semantic::Joints(0))?, &blob)?.into_iter().map(|j| j.map(|x| x as u16)).collect();
        let weights = vec4s(&attr(gltf::Semantic::Weights(0))?, &blob)?;
        let ibm = skin.inverse_bind_matrices().ok_or("a skin without inverse bind matrices")?;
        let (m, d) = accessor_f32(&ibm, &blob)?;
        if d != 16 {
            return Err("inverse bind matrices are not MAT4".into());
        }
        mesh = Some(Skinned {
            positions,
            normals,
            colours,
            joints,
            weights,
            joint_nodes: skin.joints().map(|j| j.index()).collect(),
            inverse_binds: m.chunks_exact(16).map(Mat4::from_cols_slice).collect(),
        });
    }

    let mut clips = Vec::new();
    for anim in doc.animations() {
        let mut channels: Vec<Channel> = Vec::new();
        for ch in anim.channels() {
            let node = ch.target().node().index();
            let rot = match ch.target().property() {
                gltf::animation::Property::Rotation => true,
                gltf::animation::Property::Translation => false,
                _ => continue,
            };
            let s = ch.sampler();
            let (times, _) = accessor_f32(&s.input(), &blob)?;
            let (values, dims) = accessor_f32(&s.output(), &blob)?;
            if s.interpolation() == gltf::animation::Interpolation::CubicSpline {
                return Err(format!("animation {}: cubic spline channels are not read", anim.index()));
            }
            if values.len() != times.len() * dims || times.is_empty() {
                return Err(format!("animation {}: a channel's keys and values disagree", anim.index()));
            }
            channels.push(Channel {
                node,
                rot,
                times,
                values,
                dims,
                step: s.interpolation() == gltf::animation::Interpolation::Step,
            });
        }
        let times = channels.iter().map(|c| &c.times).max_by_key(|t| t.len()).cloned().unwrap_or_default();
        let mut rotations = vec![None; nodes.len()];
        let mut translations = vec![None; nodes.len()];
        for Channel { node, rot, times: t, values: v, dims, step } in channels {
            if rot {
                let keys: Vec<Quat> = v.chunks_exact(dims).map(|c| Quat::from_slice(c).normalize()).collect();
                rotations[node] = Some(
                    times.iter().map(|&at| sample(&t, &keys, at, step, |a, b, f| a.slerp(b, f).normalize())).collect(),
                );
            } else {
                let keys: Vec<Vec3> = v.chunks_exact(dims).map(Vec3::from_slice).collect();
                translations[node] = Some(times.iter().map(|&at| sample(&t, &keys, at, step, Vec3::lerp)).collect());
            }
        }
        let extras =
            anim.extras().as_ref().and_then(|e| serde_json::from_str(e.get()).ok()).unwrap_or(serde_json::Value::Null);
        clips.push(ClipKeys { name: anim.name().unwrap_or("").to_owned(), times, rotations, translations, extras });
    }
    Ok(Glb { nodes, order, mesh, clips, extensions_required })
}

/// One animation channel's keys, as read.
struct Channel {
    node: usize,
    /// Rotation (else translation).
    rot: bool,
    times: Vec<f32>,
    values: Vec<f32>,
    dims: usize,
    /// Stepped (else linear) interpolation.
    step: bool,
}

/// A channel's value at time `at`: held before the first key and after the last, linear (or
/// stepped) between.
fn sample<T: Copy>(times: &[f32], keys: &[T], at: f32, step: bool, mix: impl Fn(T, T, f32) -> T) -> T {
    if keys.len() == 1 || at <= times[0] {
        return keys[0];
    }
    let i = times.partition_point(|&t| t <= at);
    if i >= times.len() {
        return keys[keys.len() - 1];
    }
    let (t0, t1) = (times[i - 1], times[i]);
    if step || t1 <= t0 {
        return keys[i - 1];
    }
    mix(keys[i - 1], keys[i], (at - t0) / (t1 - t0))
}

impl Glb {
    /// The index of the node called `name`.
    #[must_use]
    pub fn node(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// Every node's local rotation at key `key` of clip `clip` (its rest rotation where no
    /// channel drives it; the rest pose for `None`).
    #[must_use]
    pub fn local_rotations(&self, clip: Option<usize>, key: usize) -> Vec<Quat> {
        let k = clip.and_then(|c| self.clips.get(c));
        (0..self.nodes.len())
            .map(|i| {
                k.and_then(|k| k.rotations[i].as_ref())
                    .and_then(|r| r.get(key).copied())
                    .unwrap_or(self.nodes[i].rotation)
            })
            .collect()
    }

    /// Every node's world matrix at key `key` of clip `clip` (the rest pose for `None`).
    #[must_use]
    pub fn world(&self, clip: Option<usize>, key: usize) -> Vec<Mat4> {
        let k = clip.and_then(|c| self.clips.get(c));
        let rot = self.local_rotations(clip, key);
        let mut w = vec![Mat4::IDENTITY; self.nodes.len()];
        for &i in &self.order {
            let n = &self.nodes[i];
            let t =
                k.and_then(|k| k.translations[i].as_ref()).and_then(|t| t.get(key).copied()).unwrap_or(n.translation);
            let m = Mat4::from_scale_rotation_translation(n.scale, rot[i], t);
            w[i] = n.parent.map_or(m, |p| w[p] * m);
        }
        w
    }

    /// The mesh's vertices skinned by the given world matrices (from [`Glb::world`]), in
    /// model space; `None` without a skinned mesh.
    #[must_use]
    pub fn skin_positions(&self, world: &[Mat4]) -> Option<Vec<Vec3>> {
        let m = self.mesh.as_ref()?;
        let skin: Vec<Mat4> = m.joint_nodes.iter().zip(&m.inverse_binds).map(|(&n, ibm)| world[n] * *ibm).collect();
        Some(
            m.positions
                .iter()
                .zip(m.joints.iter().zip(&m.weights))
                .map(|(p, (j, w))| {
                    (0..4)
                        .filter(|&i| w[i] != 0.0)
                        .map(|i| w[i] * skin.get(j[i] as usize).map_or(*p, |s| s.transform_point3(*p)))
                        .sum()
                })
                .collect(),
        )
    }
}
