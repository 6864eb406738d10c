//! # creature-gltf
//!
//! Writes a [`creature::Creature`] as one binary glTF 2.0 file (`.glb`) that any engine or
//! tool loads: one skinned, flat-shaded mesh (unwelded triangles, face normals or none for
//! the client to compute flat ones, per-vertex colour), a skin whose joints are the creature's named bones with their inverse bind
//! matrices, socket nodes under their bones, and the genome as JSON in `asset.extras`, so the
//! file can be regenerated and edited.
//!
//! Numbers are stored as [`ExportOptions::encoding`] says: by default
//! [`Encoding::Quantized`] (16-bit rotation keys and positions, 8-bit colours, skin weights
//! and joint indices, no normals for flat facets, with `KHR_mesh_quantization`), under half
//! the size of the 32-bit float
//! [`Encoding::Precise`]; [`Encoding::Compact`] keeps to core glTF 2.0 for loaders without
//! the extension. [`error::measure`] reads a file back and reports how far it is from the
//! float data; [`read`] decodes any of them as an engine does.
//!
//! ```
//! use creature::{Genome, Kind};
//! let c = creature::build(&Genome::sample(Kind::Flying, 7));
//! let glb = creature_gltf::to_glb(&c);
//! assert_eq!(&glb[0..4], b"glTF");
//! let back = creature_gltf::read_summary(&glb).unwrap();
//! assert_eq!(back.joints, c.skeleton.len());
//! assert_eq!(back.genome.unwrap(), c.genome);
//! ```

pub mod bake;
pub mod clear;
pub mod error;
mod export;
pub mod measure;
mod quant;
pub mod read;
mod summary;

pub use export::{
    EXTRAS_KEY, Encoding, ExportError, ExportOptions, KHR_MESH_QUANTIZATION, contacts_from_runs, glb_from_clips,
    pack_glb, stance_runs, to_glb, to_glb_with, write_atomic, write_glb, write_glb_with,
};
pub use summary::{MAX_ERROR_CHARS, Summary, read_summary};
