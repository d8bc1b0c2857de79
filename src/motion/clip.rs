//! What motion synthesis takes besides the character and the doodle, and what it makes: its
//! settings, and the baked clip with its segments' spans.

use super::keyframes::Keyframes;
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
