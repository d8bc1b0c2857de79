//! Reading the motion doodle: its arcs, loops, pauses, heights and timing become segments of
//! motion (`docs/formats.md` §4).

pub mod encode;
mod online;
mod segment;

pub use online::Segmenter;
pub use segment::{Direction, HalfParabola, Kind, Reading, Segment, Style};

use doodle_import::{Layer, ModeKey, Sketch};
use glam::DVec2;

/// The thresholds of `docs/formats.md` §4, as fractions of the leg length.
#[derive(Clone, Debug, PartialEq)]
pub struct Thresholds {
    /// Walk height above the ground: lower arcs are steps. Default: 0.5.
    pub walk_height: f64,
    /// Longest step: longer low arcs are jumps. Default: 1.0.
    pub max_step: f64,
    /// The pen moving less than this… Default: 0.05.
    pub stand_radius: f64,
    /// …for this long (ms) is a stand. Default: 500.
    pub stand_ms: f64,
    /// A step whose peak is before this fraction of its travel is a tip-toe. Default: 0.35.
    pub tiptoe_below: f64,
    /// A step whose peak is after this fraction is a stomp. Default: 0.65.
    pub stomp_above: f64,
    /// An arc travelling less than this times its height is in place. Default: 0.15.
    pub in_place_ratio: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            walk_height: 0.5,
            max_step: 1.0,
            stand_radius: 0.05,
            stand_ms: 500.0,
            tiptoe_below: 0.35,
            stomp_above: 0.65,
            in_place_ratio: 0.15,
        }
    }
}

/// Thresholds in px for one character and ground.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// The ground's canvas y.
    pub ground_y: f64,
    /// Upper plus lower leg, px.
    pub leg: f64,
    /// `h_walk`, px above the ground.
    pub h_walk: f64,
    /// `d_maxstep`, px.
    pub max_step: f64,
    /// Stand radius, px.
    pub stand_radius: f64,
    /// Stand duration, ms.
    pub stand_ms: f64,
    /// Tip-toe fraction.
    pub tiptoe_below: f64,
    /// Stomp fraction.
    pub stomp_above: f64,
    /// In-place ratio.
    pub in_place_ratio: f64,
}

impl Thresholds {
    /// The thresholds for a character with legs `leg` px long over the ground at `ground_y`.
    #[must_use]
    pub fn params(&self, leg: f64, ground_y: f64) -> Params {
        Params {
            ground_y,
            leg,
            h_walk: self.walk_height * leg,
            max_step: self.max_step * leg,
            stand_radius: self.stand_radius * leg,
            stand_ms: self.stand_ms,
            tiptoe_below: self.tiptoe_below,
            stomp_above: self.stomp_above,
            in_place_ratio: self.in_place_ratio,
        }
    }
}

/// The doodle's pen path: every motion stroke in time order, the pen resting at the end of a
/// stroke until the next begins.
#[must_use]
pub fn pen_path(sketch: &Sketch) -> Vec<(DVec2, f64)> {
    let mut out: Vec<(DVec2, f64)> = Vec::new();
    for (_, s) in sketch.layer(Layer::Motion) {
        if let (Some(&(last, _)), Some(first)) = (out.last(), s.points().first()) {
            // The time between strokes counts as the pen standing still.
            out.push((last, first.t));
        }
        out.extend(s.points().iter().map(|p| (p.pos, p.t)));
    }
    out
}

/// The ground: the explicit line, else the doodle's lowest point, else `fallback`.
#[must_use]
pub fn ground_y(sketch: &Sketch, path: &[(DVec2, f64)], fallback: f64) -> f64 {
    sketch.ground_y().unwrap_or_else(|| path.iter().map(|p| p.0.y).reduce(f64::max).unwrap_or(fallback))
}

/// A read doodle.
#[derive(Clone, Debug)]
pub struct Doodle {
    /// The thresholds used, in px.
    pub params: Params,
    /// The segments in time order.
    pub segments: Vec<Segment>,
}

/// Reads a whole doodle (a loop over the online segmenter).
#[must_use]
pub fn read(path: &[(DVec2, f64)], params: Params, modes: &[ModeKey]) -> Doodle {
    read_so_far(path, params, modes).0
}

/// Reads a doodle still being drawn: all its segments, the pen taken as lifted at the end,
/// and how many of them the online segmenter had committed before that (the rest may still
/// change as the pen moves on). The mode key's presses (`Sketch::modes`) decide the arcs they
/// name.
#[must_use]
pub fn read_so_far(path: &[(DVec2, f64)], params: Params, modes: &[ModeKey]) -> (Doodle, usize) {
    let mut seg = Segmenter::new(params.clone()).with_modes(modes);
    let mut segments = Vec::new();
    for &(p, t) in path {
        segments.extend(seg.push(p, t));
    }
    let committed = segments.len();
    segments.extend(seg.finish());
    (Doodle { params, segments }, committed)
}
