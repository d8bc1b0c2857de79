//! Motion synthesis: the read doodle becomes a clip of the rigged character — stages keyed
//! from the keyframe database and interpolated with Catmull-Rom, feet placed by the doodle and
//! held by leg IK while on the ground, the centre of mass on the doodle's arcs in the air,
//! flips turning about it.
//!
//! Frame (as in [`crate::rig::skeleton`]): x forward in canvas px measured from the doodle's
//! first point, y up from the ground, times in ms of the input.

pub mod catmull;
mod ease;
mod flight;
pub mod ik;
pub mod keyframes;
mod phase;
mod plan;
mod timeline;

pub use flight::{Flight, Spin};
pub use keyframes::{KeyframeError, Keyframes};
pub use phase::Phase;
pub use plan::MAX_STRIDE;
pub use timeline::Motion;

use crate::doodle::{Direction, Kind, Style};
use crate::rig::Pose;

/// Settings of motion synthesis.
#[derive(Clone, Debug, Default)]
pub struct MotionOptions {
    /// The keyframe database. Default: the built-in one.
    pub keyframes: Keyframes,
}

/// A segment's span in the clip, for `extras.segments` and for checks.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentSpan {
    /// Kind.
    pub kind: Kind,
    /// Style.
    pub style: Style,
    /// Direction.
    pub direction: Direction,
    /// Loops of a flip.
    pub rotations: u32,
    /// Start, seconds of the clip.
    pub start: f64,
    /// End, seconds of the clip.
    pub end: f64,
}

/// A baked clip: poses at increasing times (seconds from the clip start).
#[derive(Clone, Debug)]
pub struct Clip {
    /// Sample times, seconds, increasing, the first 0.
    pub times: Vec<f64>,
    /// One pose per time.
    pub poses: Vec<Pose>,
    /// The recognized segments.
    pub segments: Vec<SegmentSpan>,
    /// Every stage boundary, seconds.
    pub stage_times: Vec<f64>,
    /// The frames a second it was baked at: every whole frame's time is among `times`.
    pub fps: f64,
}

impl Clip {
    /// Duration in seconds.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}
