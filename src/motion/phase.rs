//! The phases that place the body, as planning hands them to the timeline: feet on the
//! ground (planted or swinging) or the body in the air, and the keyed poses between.

use super::ease::smooth;
use super::flight::{Blend, Flight, Legs, Spin};
use super::keyframes::StagePose;
use glam::DVec2;

/// The share of a swing at each end in which the foot only rises or sets down.
const LIFT_FIRST: f64 = 0.12;

/// One foot's path over a phase: from `(t, x)` to `(t, x)`, lifted up to `lift` in between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootPath {
    pub(super) from: (f64, f64),
    pub(super) to: (f64, f64),
    pub(super) lift: f64,
}

impl FootPath {
    pub(super) fn planted(x: f64) -> Self {
        Self { from: (f64::NEG_INFINITY, x), to: (f64::NEG_INFINITY, x), lift: 0.0 }
    }

    /// Ankle x and lift at `t`. A foot lifts before it travels and sets down after: it moves
    /// across only between the first and last [`LIFT_FIRST`] of the swing, when it is already
    /// off the ground, so it never slides along the floor.
    pub(super) fn at(&self, t: f64) -> (f64, f64) {
        let (t0, x0) = self.from;
        let (t1, x1) = self.to;
        if t <= t0 || t1 <= t0 {
            return (if t >= t1 { x1 } else { x0 }, 0.0);
        }
        if t >= t1 {
            return (x1, 0.0);
        }
        let u = (t - t0) / (t1 - t0);
        let across = ((u - LIFT_FIRST) / (1.0 - 2.0 * LIFT_FIRST)).clamp(0.0, 1.0);
        (x0 + (x1 - x0) * smooth(across), self.lift * (std::f64::consts::PI * u).sin().powi(2))
    }
}

/// How the body is placed during a span of time.
#[derive(Clone, Debug, PartialEq)]
pub enum Phase {
    /// Feet on the ground (one may swing): the hips between the feet, the legs by IK.
    Ground {
        /// Start, ms.
        t0: f64,
        /// End, ms.
        t1: f64,
        /// Near and far foot.
        feet: [FootPath; 2],
        /// Where the hips blend into a take-off or out of a touch-down.
        blends: Vec<Blend>,
    },
    /// In the air: the centre of mass on two half-parabolas meeting at the apex.
    Air {
        /// The centre of mass's flight: take-off (leaving the ground), apex and touch-down.
        flight: Flight,
        /// A flip's turn.
        spin: Option<Spin>,
        /// The legs at take-off and at touch-down, as the ground phases next to the flight
        /// have them: the air pose leaves the one and arrives at the other smoothly.
        legs: Box<[Legs; 2]>,
    },
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Geometry {
    pub(super) leg: f64,
    pub(super) hip_y: f64,
    pub(super) ankle_y: f64,
    pub(super) thigh: f64,
    pub(super) shin: f64,
    pub(super) ball: f64,
    /// The back of the heel, px ahead of the ankle (so not positive): the foot turns about the
    /// ground below it when the toes are raised.
    pub(super) heel_back: f64,
    pub(super) com_rest: DVec2,
    /// The farthest joint from the hips in the reference pose.
    pub(super) reach: f64,
    /// The character's height.
    pub(super) height: f64,
}

#[derive(Clone)]
pub(super) struct Key {
    pub(super) t: f64,
    pub(super) pose: StagePose,
    pub(super) swing: Option<usize>,
    pub(super) far_offset: f64,
    pub(super) extra_height: f64,
}

/// Keys closer than this (ms) are merged into the later one: two poses a few ms apart would
/// make the body snap from one to the other.
pub(super) const MIN_KEY_GAP_MS: f64 = 60.0;
