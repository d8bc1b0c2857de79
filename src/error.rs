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
    /// One segment of the doodle asks for more than a person's motion can be.
    #[error("motion segment {segment} ({what}, {start_ms:.0}–{end_ms:.0} ms) {past}")]
    Segment {
        /// Segment index, from 0.
        segment: usize,
        /// What it was read as.
        what: String,
        /// Its start, input ms.
        start_ms: f64,
        /// Its end, input ms.
        end_ms: f64,
        /// The limit it passes.
        past: SegmentLimit,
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
            Error::PenPathTooLong { .. } | Error::Segment { .. } | Error::TooShort { .. } => "limit",
            Error::NonFinite { .. } => "non_finite",
        }
    }
}

/// The limit one segment passes, with what it asks for.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SegmentLimit {
    /// Loops in one flight.
    #[error("loops {0} times in one flight, over the limit of {MAX_TURNS_PER_FLIGHT}: draw fewer loops")]
    Turns(u32),
    /// Its peak, leg lengths above the ground.
    #[error(
        "rises {0:.0} leg lengths above the ground, over the limit of {MAX_RISE_LEGS}: draw the \
         ground line (or the doodle's lowest points) where the character stands"
    )]
    Rise(f64),
    /// Seconds in the air.
    #[error(
        "stays in the air {0:.1} s, over the limit of {limit} s: draw the arc without resting the \
         pen in the air",
        limit = MAX_FLIGHT_MS / 1000.0
    )]
    InTheAir(f64),
}

impl SegmentLimit {
    /// The first limit segment `s` passes, for a character with legs `leg` px long over the
    /// ground at canvas `ground_y`.
    #[must_use]
    pub fn of(s: &crate::doodle::Segment, leg: f64, ground_y: f64) -> Option<Self> {
        let rise = s.peak.map_or(0.0, |p| (ground_y - p.y) / leg);
        let air_ms = s.end_ms - s.start_ms;
        if s.rotations > MAX_TURNS_PER_FLIGHT {
            Some(Self::Turns(s.rotations))
        } else if rise > MAX_RISE_LEGS {
            Some(Self::Rise(rise))
        } else if s.kind.is_airborne() && air_ms > MAX_FLIGHT_MS {
            Some(Self::InTheAir(air_ms / 1000.0))
        } else {
            None
        }
    }
}
