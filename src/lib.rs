//! `motion-doodles`: a sketched character and a motion doodle in, an animated skinned glTF out.
//!
//! The pipeline runs one way (`docs/formats.md` states the conventions):
//! `doodle-import` turns files into a validated [`Sketch`](doodle_import::Sketch); this crate
//! infers the rig, reads the doodle and synthesizes the motion; `doodle-export` writes glTF and
//! previews. The `doodle` binary is thin glue over these.

pub mod addon;
mod approx;
pub mod check;
pub mod doodle;
#[cfg(feature = "draw")]
pub mod draw;
pub mod error;
pub mod motion;
pub mod pipeline;
pub mod preview;
pub mod report;
pub mod rig;
pub mod scene;
pub mod world;

pub use doodle_import as import;
pub use error::Error;
