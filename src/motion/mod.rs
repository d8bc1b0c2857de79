//! Motion synthesis: the read doodle becomes a clip of the rigged character — stages keyed
//! from the keyframe database and interpolated with Catmull-Rom, feet placed by the doodle and
//! held by leg IK while on the ground, the centre of mass on the doodle's arcs in the air,
//! flips turning about it.
//!
//! Frame (as in [`crate::rig::skeleton`]): x forward in canvas px measured from the doodle's
//! first point, y up from the ground, times in ms of the input.

pub mod catmull;
mod clip;
mod ease;
mod flight;
pub mod ik;
pub mod keyframes;
mod phase;
mod plan;
mod timeline;

pub use clip::{Clip, MotionOptions, SegmentSpan};
pub use flight::{Flight, Spin};
pub use keyframes::{KeyframeError, Keyframes};
pub use phase::Phase;
pub use plan::MAX_STRIDE;
pub use timeline::Motion;
