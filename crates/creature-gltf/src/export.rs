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
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;

/// Binary chunk under construction: views appended 4-byte aligned.
struct Bin {
    data: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Bin {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.data.len().is_multiple_of(4) {
            self.data.push(0);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": self.data.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            v["target"] = t.into();
        }
        self.data.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor(&mut self, view: usize, component: u32, count: usize, ty: &str, extra: Value) -> usize {
        let mut a = json!({ "bufferView": view, "componentType": component, "count": count, "type": ty });
        if let (Value::Object(a), Value::Object(e)) = (&mut a, extra) {
            a.extend(e);
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }
}

fn f32_bytes(values: impl IntoIterator<Item = f32>) -> Vec<u8> {
    values.into_iter().flat_map(f32::to_le_bytes).collect()
}

/// What to write besides the rigged mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExportOptions {
    /// Bake and write the kind's clips (idle, move, turn left, turn right). The default is
    /// `true`.
    pub clips: bool,
    /// Shading: flat facets (the default) or smooth normals.
    pub style: creature::Style,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions { clips: true, style: creature::Style::Lowpoly }
    }
}

/// The creature as `.glb` bytes, with its baked clips. The same creature always gives the
/// same bytes.
#[must_use]
pub fn to_glb(c: &Creature) -> Vec<u8> {
    to_glb_with(c, ExportOptions::default())
}

/// The creature as `.glb` bytes, with the given options.
#[must_use]
pub fn to_glb_with(c: &Creature, options: ExportOptions) -> Vec<u8> {
    let m = &c.mesh;
    // Unweld: three vertices per triangle, each with the face's normal and colour.
    let n = m.triangles.len() * 3;
    let mut pos = Vec::with_capacity(n);
    let mut nor = Vec::with_capacity(n);
    let mut col = Vec::with_capacity(n);
    let mut jnt = Vec::with_capacity(n * 4);
    let mut wgt = Vec::with_capacity(n * 4);
    for k in m.styled_corners(options.style) {
        pos.push(k.position);
        nor.push(k.normal);
        col.push(k.colour);
        jnt.extend(k.joints);
        wgt.extend(k.weights);
    }
    let (lo, hi) = pos.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(l, h), p| (l.min(*p), h.max(*p)));

    let mut bin = Bin { data: Vec::new(), views: Vec::new(), accessors: Vec::new() };
    let v = bin.view(&f32_bytes(pos.iter().flat_map(|p| p.to_array())), Some(ARRAY_BUFFER));
    let a_pos = bin.accessor(v, FLOAT, n, "VEC3", json!({ "min": lo.to_array(), "max": hi.to_array() }));
    let v = bin.view(&f32_bytes(nor.iter().flat_map(|p| p.to_array())), Some(ARRAY_BUFFER));
    let a_nor = bin.accessor(v, FLOAT, n, "VEC3", json!({}));
    let v = bin.view(&f32_bytes(col.iter().flatten().copied()), Some(ARRAY_BUFFER));
    let a_col = bin.accessor(v, FLOAT, n, "VEC3", json!({}));
    let jbytes: Vec<u8> = jnt.iter().flat_map(|j| j.to_le_bytes()).collect();
    let v = bin.view(&jbytes, Some(ARRAY_BUFFER));
    let a_jnt = bin.accessor(v, UNSIGNED_SHORT, n, "VEC4", json!({}));
    let v = bin.view(&f32_bytes(wgt.iter().copied()), Some(ARRAY_BUFFER));
    let a_wgt = bin.accessor(v, FLOAT, n, "VEC4", json!({}));

    let rest = c.skeleton.rest_model();
    let ibm = f32_bytes(rest.iter().flat_map(|a| Mat4::from(a.inverse()).to_cols_array()));
    let v = bin.view(&ibm, None);
    let a_ibm = bin.accessor(v, FLOAT, rest.len(), "MAT4", json!({}));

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

    let clips = if options.clips { crate::bake::bake(c) } else { Vec::new() };
    let animations: Vec<Value> = clips.iter().map(|clip| animation(&mut bin, clip)).collect();

    let extras = json!({ EXTRAS_KEY: {
        "genome": serde_json::to_value(&c.genome).expect("a genome always serialises"),
        "body_length": c.body_length,
        "ride_height": c.ride_height,
        "scale": c.scale,
        "speed": c.speed,
    }});
    let root = json!({
        "asset": {
            "version": "2.0",
            "generator": concat!("creature ", env!("CARGO_PKG_VERSION")),
            "extras": extras,
        },
        "scene": 0,
        "scenes": [{ "name": c.kind().name(), "nodes": [0, mesh_node] }],
        "nodes": nodes,
        "meshes": [{ "name": "creature", "primitives": [{
            "attributes": {
                "POSITION": a_pos, "NORMAL": a_nor, "COLOR_0": a_col, "JOINTS_0": a_jnt, "WEIGHTS_0": a_wgt,
            },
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
    pack_glb(&serde_json::to_vec(&root).expect("JSON always serialises"), bin.data)
}

/// Writes one clip's keys and returns its glTF animation: a rotation channel for every joint
/// that moves, and the root's translation (root motion).
fn animation(bin: &mut Bin, clip: &crate::bake::Clip) -> Value {
    let keys = clip.times.len();
    let v = bin.view(&f32_bytes(clip.times.iter().copied()), None);
    let t_max = clip.times.last().copied().unwrap_or(0.0);
    let input = bin.accessor(v, FLOAT, keys, "SCALAR", json!({ "min": [0.0], "max": [t_max] }));
    let mut samplers = Vec::new();
    let mut channels = Vec::new();
    for (joint, rot) in clip.rotations.iter().enumerate() {
        let still = rot.iter().all(|q| q.angle_between(rot[0]) < 1e-5);
        if still && joint != 0 {
            continue;
        }
        let v = bin.view(&f32_bytes(rot.iter().flat_map(|q| q.normalize().to_array())), None);
        let out = bin.accessor(v, FLOAT, keys, "VEC4", json!({}));
        samplers.push(json!({ "input": input, "output": out, "interpolation": "LINEAR" }));
        channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": joint, "path": "rotation" } }));
    }
    let v = bin.view(&f32_bytes(clip.root_translation.iter().flat_map(|p| p.to_array())), None);
    let out = bin.accessor(v, FLOAT, keys, "VEC3", json!({}));
    samplers.push(json!({ "input": input, "output": out, "interpolation": "LINEAR" }));
    channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": 0, "path": "translation" } }));
    json!({
        "name": clip.name,
        "samplers": samplers,
        "channels": channels,
        "extras": {
            "seam_deg": clip.seam_deg,
            "loop": clip.looping,
            "cycles": clip.cycles,
            // Per leg foot: 1 where it is planted at that key, 0 in the air.
            "contacts": clip.contacts.iter().map(|(name, on)| (name.clone(), json!(on.iter().map(|&p| u8::from(p)).collect::<Vec<u8>>()))).collect::<serde_json::Map<String, Value>>(),
        },
    })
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
