//! `doodle-export`: a neutral animated scene in — joints, pen strokes as ribbons (skinned or
//! static), an unreduced clip, already in glTF conventions (metres, +Y up, right-handed) — and
//! skinned glTF 2.0 bytes out, with every glTF decision on the way (tessellation, key
//! reduction, quantization), reload checks and helpers to write files safely.
//!
//! It depends on glam and its own small models only, never on the core crate: [`Scene`] is the
//! whole contract between synthesis and files.

pub mod check;
pub mod cores;
mod error;
pub mod files;
pub mod names;
pub mod preview;
pub mod reduce;
pub mod ribbon;
pub mod scene;
mod spans;
pub mod write;

pub use error::Error;
pub use files::{same_file, write_atomic, write_gltf};
pub use scene::{
    Animation, Cut, Cycle, Joint, Material, MeshNode, OrthoCamera, Primitive, Ribbon, Scene, ROOT,
};
pub use write::{to_glb, to_gltf};
