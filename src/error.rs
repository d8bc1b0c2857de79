//! Why a validated sketch could not be converted: the rig cannot be understood, the doodle asks
//! for more than the documented limits, or (a bug, never a file) a value stopped being finite.

use crate::rig::RigError;

/// The longest pen path of a motion doodle, in leg lengths of the character: a ten-minute
/// walk is a few thousand. It bounds the doodle reader's work, which samples the path at a
/// fiftieth of a leg.
pub const MAX_PEN_PATH_LEGS: f64 = 20_000.0;

/// The most turns one flight may loop: the paper's doodles draw one to four.
pub const MAX_TURNS_PER_FLIGHT: u32 = 10;

/// The longest a segment may stay in the air, ms: a jump drawn over half a minute is a pen
/// resting mid-arc, and each second of flight costs keys.
pub const MAX_FLIGHT_MS: f64 = 30_000.0;

/// The highest a segment may rise above the ground, in leg lengths: a jump drawn fifty times
/// the leg's height is a misplaced ground line, and its flight would take minutes of keys.
pub const MAX_RISE_LEGS: f64 = 50.0;

/// Why a conversion failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// The skeleton could not be understood.
    #[error(transparent)]
    Rig(#[from] RigError),
    /// The doodle's pen path is too long for the character.
    #[error(
        "the motion doodle's pen path is {legs:.0} leg lengths long, over the limit of \
         {MAX_PEN_PATH_LEGS}: draw a shorter doodle, or the character larger"
    )]
    PenPathTooLong {
        /// Its length in leg lengths.
        legs: f64,
    },
    /// One flight loops too often.
    #[error(
        "motion segment {segment} ({what}, {start_ms:.0}–{end_ms:.0} ms) loops {turns} times in one \
         flight, over the limit of {MAX_TURNS_PER_FLIGHT}: draw fewer loops"
    )]
    TooManyTurns {
        /// Segment index, from 0.
        segment: usize,
        /// What it was read as.
        what: String,
        /// Its start, input ms.
        start_ms: f64,
        /// Its end, input ms.
        end_ms: f64,
        /// The loops drawn.
        turns: u32,
    },
    /// A segment rises implausibly high above the ground.
    #[error(
        "motion segment {segment} ({what}, {start_ms:.0}–{end_ms:.0} ms) rises {legs:.0} leg lengths \
         above the ground, over the limit of {MAX_RISE_LEGS}: draw the ground line (or the doodle's \
         lowest points) where the character stands"
    )]
    TooHigh {
        /// Segment index, from 0.
        segment: usize,
        /// What it was read as.
        what: String,
        /// Its start, input ms.
        start_ms: f64,
        /// Its end, input ms.
        end_ms: f64,
        /// Its peak above the ground, leg lengths.
        legs: f64,
    },
    /// A segment stays in the air too long.
    #[error(
        "motion segment {segment} ({what}, {start_ms:.0}–{end_ms:.0} ms) stays in the air {:.1} s, \
         over the limit of {} s: draw the arc without resting the pen in the air",
        (end_ms - start_ms) / 1000.0,
        MAX_FLIGHT_MS / 1000.0
    )]
    TooLongInTheAir {
        /// Segment index, from 0.
        segment: usize,
        /// What it was read as.
        what: String,
        /// Its start, input ms.
        start_ms: f64,
        /// Its end, input ms.
        end_ms: f64,
    },
    /// The doodle's segments take no time to speak of.
    #[error(
        "the motion doodle's segments last {ms:.3} ms in all, too short to animate: draw the \
         doodle at the speed of the motion"
    )]
    TooShort {
        /// Their span, ms.
        ms: f64,
    },
    /// A computed value is NaN or infinite.
    #[error(
        "the conversion computed a value that is not a finite number ({place}); no file was \
         written: please report this sketch"
    )]
    NonFinite {
        /// Where.
        place: String,
    },
}

impl Error {
    /// A short stable code for `--json` error output.
    #[must_use]
    pub fn code(&self) -> &'static str {
        match self {
            Error::Rig(_) => "rig",
            Error::PenPathTooLong { .. }
            | Error::TooManyTurns { .. }
            | Error::TooHigh { .. }
            | Error::TooLongInTheAir { .. }
            | Error::TooShort { .. } => "limit",
            Error::NonFinite { .. } => "non_finite",
        }
    }
}
