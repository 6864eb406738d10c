//! Reading a `.glb` back: counts and the creature data in `asset.extras`.

use creature::Genome;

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
pub fn read_summary(bytes: &[u8]) -> Result<Summary, ExportError> {
    let g = gltf::Gltf::from_slice(bytes).map_err(|e| ExportError::Parse(e.to_string()))?;
    let doc = &g.document;
    let mut vertices = 0;
    let mut triangles = 0;
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let count = prim.get(&gltf::Semantic::Positions).map_or(0, |a| a.count());
            vertices += count;
            triangles += prim.indices().map_or(count, |a| a.count()) / 3;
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
        let v: serde_json::Value =
            serde_json::from_str(extras.get()).map_err(|e| ExportError::Genome(e.to_string()))?;
        if let Some(data) = v.get(EXTRAS_KEY) {
            let gv = data.get("genome").ok_or_else(|| ExportError::Genome("`genome` is missing".into()))?;
            let parsed: Genome = serde_json::from_value(gv.clone()).map_err(|e| ExportError::Genome(e.to_string()))?;
            parsed.validate().map_err(|e| ExportError::Genome(e.to_string()))?;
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
