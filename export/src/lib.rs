//! `doodle-export`: a neutral animated scene in — joints, skinned meshes, clips, already in glTF
//! conventions (metres, +Y up, right-handed) — and skinned glTF 2.0 bytes, reload checks and
//! helpers to write files safely out.
//!
//! It depends on glam and its own small models only, never on the core crate: [`Scene`] is the
//! whole contract between synthesis and files.

pub mod check;
pub mod cores;
pub mod files;
pub mod preview;
pub mod reduce;
pub mod ribbon;
pub mod scene;
pub mod write;

pub use files::{same_file, write_atomic, write_gltf};
pub use scene::{Animation, Cut, Joint, Material, MeshNode, OrthoCamera, Primitive, Scene, ROOT};
pub use write::{to_glb, to_gltf};
