//! `doodle-export`: a neutral animated scene in — joints, skinned meshes, clips in glTF
//! conventions (metres, +Y up) — and skinned glTF 2.0 bytes, reload checks and PNG previews out.
//!
//! It depends on glam and its own small models only, never on the core crate, so the scene it
//! takes is the whole contract between synthesis and files. The scene model and the writers
//! arrive with the glTF export work; this crate is in place so the workspace has its final shape.
