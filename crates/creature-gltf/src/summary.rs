//! Reading a `.glb` back: counts and the creature data in `asset.extras`.
//!
//! The reader trusts nothing: before anything is counted, the GLB container (header length,
//! chunk order and bounds) and the document (buffer, view and accessor extents, the node
//! hierarchy) are checked, and every error is one line of bounded length, whatever the input.

use creature::Genome;
use gltf::accessor::Dimensions;

use crate::export::{EXTRAS_KEY, ExportError};

/// What a `.glb` holds, as `creature inspect` prints it.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Vertices of all mesh primitives (after unwelding: three per triangle).
    pub vertices: usize,
    /// Triangles of all mesh primitives.
    pub triangles: usize,
    /// Joints of the first skin.
    pub joints: usize,
    /// Names of the joints of the first skin.
    pub joint_names: Vec<String>,
    /// Names of the nodes named `socket_*`.
    pub sockets: Vec<String>,
    /// Names of the animations.
    pub animations: Vec<String>,
    /// The genome in `asset.extras`, when there is one.
    pub genome: Option<Genome>,
    /// The derived figures in `asset.extras` (`body_length`, `ride_height`, `scale`, `speed`).
    pub figures: Vec<(String, f64)>,
}

/// Reads a `.glb` (or `.gltf` JSON) and summarises it. A file without creature data still
/// summarises, with `genome` empty; creature data that is not a valid genome is an error.
///
/// A GLB must be well formed: its header length equal to the file's, the JSON chunk first,
/// every chunk inside the file, the BIN chunk as long as the buffer it holds; every buffer
/// view inside its buffer, every accessor inside its view, the nodes a forest (no node its
/// own ancestor, none with two parents). Anything else is refused with an error of one line
/// (at most [`MAX_ERROR_CHARS`] characters after its prefix) that names the problem.
pub fn read_summary(bytes: &[u8]) -> Result<Summary, ExportError> {
    let bin = if bytes.starts_with(b"glTF") { Some(check_container(bytes)?) } else { None };
    let g = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| parse_error(&e.to_string()))?;
    let mut root = g.document.into_json();
    // The `gltf` crate refuses any required extension it does not implement; this reader
    // counts, and `KHR_mesh_quantization` changes no count.
    root.extensions_required.retain(|e| e != crate::export::KHR_MESH_QUANTIZATION);
    // The `gltf` crate's validation indexes the accessors with a POSITION attribute's index
    // unchecked (a panic on a bad index): check those indices first.
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(a) = prim.attributes.values().find(|a| a.value() >= root.accessors.len()) {
                return Err(parse_error(&format!(
                    "mesh {m} primitive {p} names accessor {}, but there are {}",
                    a.value(),
                    root.accessors.len()
                )));
            }
        }
    }
    let doc = &gltf::Document::from_json(root).map_err(|e| parse_error(&e.to_string()))?;
    check_document(doc, bin)?;
    let mut vertices = 0usize;
    let mut triangles = 0usize;
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let count = prim.get(&gltf::Semantic::Positions).map_or(0, |a| a.count());
            vertices = vertices.saturating_add(count);
            triangles = triangles.saturating_add(prim.indices().map_or(count, |a| a.count()) / 3);
        }
    }
    let joint_names: Vec<String> =
        doc.skins().next().map(|s| s.joints().map(|j| j.name().unwrap_or("").to_owned()).collect()).unwrap_or_default();
    let sockets =
        doc.nodes().filter_map(|n| n.name()).filter(|n| n.starts_with("socket_")).map(str::to_owned).collect();
    let animations = doc.animations().map(|a| a.name().unwrap_or("").to_owned()).collect();
    let mut genome = None;
    let mut figures = Vec::new();
    if let Some(extras) = &doc.as_json().asset.extras {
        let v: serde_json::Value = serde_json::from_str(extras.get()).map_err(|e| genome_error(&e.to_string()))?;
        if let Some(data) = v.get(EXTRAS_KEY) {
            let gv = data.get("genome").ok_or_else(|| genome_error("`genome` is missing"))?;
            let parsed = Genome::from_json_value(gv).map_err(|e| genome_error(&e.to_string()))?;
            genome = Some(parsed);
            for key in ["body_length", "ride_height", "scale", "speed"] {
                if let Some(x) = data.get(key).and_then(serde_json::Value::as_f64) {
                    figures.push((key.to_owned(), x));
                }
            }
        }
    }
    Ok(Summary { vertices, triangles, joints: joint_names.len(), joint_names, sockets, animations, genome, figures })
}

/// The longest message (in characters) that [`read_summary`] puts in an error.
pub const MAX_ERROR_CHARS: usize = 240;

/// Quoted input kept in an error message, in characters; the rest becomes `…`.
const QUOTE_KEEP: usize = 32;

fn parse_error(msg: &str) -> ExportError {
    ExportError::Parse(bounded(msg))
}

fn genome_error(msg: &str) -> ExportError {
    ExportError::Genome(bounded(msg))
}

/// `msg` as one line of at most [`MAX_ERROR_CHARS`] characters, quoted input cut to
/// [`QUOTE_KEEP`] characters (see [`creature::text::one_line`]).
fn bounded(msg: &str) -> String {
    creature::text::one_line(msg, MAX_ERROR_CHARS, QUOTE_KEEP)
}

const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

fn u32_at(bytes: &[u8], at: usize) -> Option<u32> {
    let b = bytes.get(at..at.checked_add(4)?)?;
    Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
}

/// Checks the GLB container and returns the length of its BIN chunk, if it has one.
fn check_container(bytes: &[u8]) -> Result<Option<u64>, ExportError> {
    let (Some(version), Some(length)) = (u32_at(bytes, 4), u32_at(bytes, 8)) else {
        return Err(parse_error(&format!("the GLB header is cut short ({} of 12 bytes)", bytes.len())));
    };
    if version != 2 {
        return Err(parse_error(&format!("GLB version {version}, only version 2 is read")));
    }
    if u64::from(length) != bytes.len() as u64 {
        return Err(parse_error(&format!(
            "the GLB header gives a length of {length} bytes, the file has {} bytes",
            bytes.len()
        )));
    }
    let mut at = 12usize;
    let mut index = 0usize;
    let mut bin = None;
    while at < bytes.len() {
        let (Some(len), Some(ty)) = (u32_at(bytes, at), u32_at(bytes, at + 4)) else {
            return Err(parse_error(&format!(
                "{} stray bytes after the last chunk (at byte {at}), too few for a chunk header",
                bytes.len() - at
            )));
        };
        let left = bytes.len() - at - 8;
        if len as usize > left {
            return Err(parse_error(&format!(
                "chunk {index} at byte {at} says it has {len} bytes, but only {left} bytes follow its header"
            )));
        }
        match (index, ty) {
            (0, CHUNK_JSON) => {}
            (0, _) => return Err(parse_error(&format!("the first chunk is not JSON (its type is 0x{ty:08x})"))),
            (_, CHUNK_JSON) => return Err(parse_error(&format!("chunk {index} is a second JSON chunk"))),
            (1, CHUNK_BIN) => bin = Some(u64::from(len)),
            (_, CHUNK_BIN) => return Err(parse_error(&format!("chunk {index} is a BIN chunk, which must be chunk 1"))),
            // Chunks of other types are ignored, as the glTF specification says.
            _ => {}
        }
        at += 8 + len as usize;
        index += 1;
    }
    if index == 0 {
        return Err(parse_error("the GLB has no JSON chunk"));
    }
    Ok(bin)
}

/// Bytes of one element of an accessor, with the column padding of small matrices.
fn element_size(a: &gltf::Accessor) -> u64 {
    let c = a.data_type().size() as u64;
    let column = |rows: u64| (rows * c).div_ceil(4) * 4;
    match a.dimensions() {
        Dimensions::Mat2 => 2 * column(2),
        Dimensions::Mat3 => 3 * column(3),
        Dimensions::Mat4 => 4 * column(4),
        d => d.multiplicity() as u64 * c,
    }
}

/// Checks that `count` elements of `elem` bytes, `stride` apart from `offset`, fit in
/// `view_len` bytes.
fn fits(offset: u64, count: u64, stride: u64, elem: u64, view_len: u64) -> bool {
    count
        .checked_sub(1)
        .and_then(|n| n.checked_mul(stride))
        .and_then(|n| n.checked_add(offset))
        .and_then(|n| n.checked_add(elem))
        .is_some_and(|end| end <= view_len)
}

/// Checks extents and the node hierarchy, which the `gltf` crate's validation leaves out.
fn check_document(doc: &gltf::Document, bin: Option<Option<u64>>) -> Result<(), ExportError> {
    for b in doc.buffers() {
        let (i, len) = (b.index(), b.length() as u64);
        if let gltf::buffer::Source::Bin = b.source() {
            let Some(Some(bin_len)) = bin else {
                return Err(parse_error(&format!("buffer {i} has no uri and the file has no BIN chunk")));
            };
            if i != 0 {
                return Err(parse_error(&format!("buffer {i} has no uri; only buffer 0 can be the BIN chunk")));
            }
            if len > bin_len || bin_len - len > 3 {
                return Err(parse_error(&format!(
                    "buffer {i} is {len} bytes long, but the BIN chunk holds {bin_len} bytes"
                )));
            }
        }
    }
    for v in doc.views() {
        let (i, blen) = (v.index(), v.buffer().length() as u64);
        let end = (v.offset() as u64).checked_add(v.length() as u64);
        if end.is_none_or(|e| e > blen) {
            return Err(parse_error(&format!(
                "buffer view {i} (offset {}, {} bytes) reaches past the end of buffer {} ({blen} bytes)",
                v.offset(),
                v.length(),
                v.buffer().index()
            )));
        }
        if let Some(s) = v.stride()
            && !(4..=252).contains(&s)
        {
            return Err(parse_error(&format!("buffer view {i} has a byteStride of {s}, not in 4..=252")));
        }
    }
    for a in doc.accessors() {
        let (i, count) = (a.index(), a.count() as u64);
        if count == 0 {
            return Err(parse_error(&format!("accessor {i} has a count of 0")));
        }
        let elem = element_size(&a);
        if let Some(v) = a.view() {
            let stride = v.stride().map_or(elem, |s| s as u64);
            if !fits(a.offset() as u64, count, stride, elem, v.length() as u64) {
                return Err(parse_error(&format!(
                    "accessor {i} ({count} elements of {elem} bytes from offset {}) reaches past the end of \
                     buffer view {} ({} bytes)",
                    a.offset(),
                    v.index(),
                    v.length()
                )));
            }
        }
        if let Some(sp) = a.sparse() {
            let n = sp.count() as u64;
            let (idx, val) = (sp.indices(), sp.values());
            let idx_size = idx.index_type().size() as u64;
            if n > count
                || !fits(idx.offset() as u64, n, idx_size, idx_size, idx.view().length() as u64)
                || !fits(val.offset() as u64, n, elem, elem, val.view().length() as u64)
            {
                return Err(parse_error(&format!(
                    "accessor {i}: its {n} sparse elements do not fit its count or their buffer views"
                )));
            }
        }
    }
    for m in doc.meshes() {
        for p in m.primitives() {
            let mut counts = p.attributes().map(|(s, a)| (s, a.count()));
            if let Some((first, n)) = counts.next()
                && let Some((other, k)) = counts.find(|(_, k)| *k != n)
            {
                return Err(parse_error(&format!(
                    "mesh {} primitive {}: attribute {other:?} has {k} elements, {first:?} has {n}",
                    m.index(),
                    p.index()
                )));
            }
        }
    }
    check_hierarchy(doc)
}

/// The nodes must form a forest: no node its own child or ancestor, none with two parents,
/// and scenes list only roots.
fn check_hierarchy(doc: &gltf::Document) -> Result<(), ExportError> {
    let n = doc.nodes().len();
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for node in doc.nodes() {
        for child in node.children() {
            let (p, c) = (node.index(), child.index());
            if c == p {
                return Err(parse_error(&format!("node {p} is its own child")));
            }
            if let Some(q) = parent[c] {
                return Err(parse_error(&format!("node {c} is a child of both node {q} and node {p}")));
            }
            parent[c] = Some(p);
            children[p].push(c);
        }
    }
    // With one parent each, a node that no root reaches is on (or under) a cycle.
    let mut reached = vec![false; n];
    let mut stack: Vec<usize> = (0..n).filter(|&i| parent[i].is_none()).collect();
    while let Some(i) = stack.pop() {
        reached[i] = true;
        stack.extend(&children[i]);
    }
    if let Some(i) = reached.iter().position(|r| !r) {
        return Err(parse_error(&format!("node {i} is its own ancestor (the node hierarchy has a cycle)")));
    }
    for scene in doc.scenes() {
        if let Some(node) = scene.nodes().find(|node| parent[node.index()].is_some()) {
            return Err(parse_error(&format!(
                "scene {} lists node {}, which is not a root (it has a parent)",
                scene.index(),
                node.index()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_cuts_long_quotes_and_keeps_one_line() {
        let long = format!("invalid type: string \"{}\", expected f32\nat line 1 column 9", "x".repeat(100_000));
        let b = bounded(&long);
        assert!(b.chars().count() <= MAX_ERROR_CHARS, "{b}");
        assert!(!b.contains('\n'));
        assert!(b.contains("xxx…\""), "{b}");
        assert!(b.ends_with("expected f32 at line 1 column 9"), "{b}");
        assert_eq!(bounded("short `field` here"), "short `field` here");
        assert_eq!(bounded(&"y".repeat(10_000)).chars().count(), MAX_ERROR_CHARS);
        // An escaped quote does not end the span.
        let esc = format!("s \"{}\\\"{}\" end", "a".repeat(40), "b".repeat(40));
        assert_eq!(bounded(&esc), format!("s \"{}…\" end", "a".repeat(QUOTE_KEEP)));
        // An unclosed quote opens no span: what follows it is kept (within the limit).
        let open = format!("a \"{} tail", "c".repeat(50));
        assert_eq!(bounded(&open), open);
    }
}
