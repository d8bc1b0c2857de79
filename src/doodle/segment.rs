//! What the doodle says: segments of motion with their kind, style, direction, timing and the
//! points and parabolas that place them.

use glam::DVec2;

/// What kind of motion a segment is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// A walking step.
    Step,
    /// Both feet to both feet.
    Jump,
    /// From a walk onto one foot.
    Leap,
    /// A forward somersault (clockwise on screen).
    FrontFlip,
    /// A backward somersault (counterclockwise on screen).
    BackFlip,
    /// A low up-and-down without travel.
    StompInPlace,
    /// Standing still.
    Stand,
}

impl Kind {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Step => "step",
            Kind::Jump => "jump",
            Kind::Leap => "leap",
            Kind::FrontFlip => "front_flip",
            Kind::BackFlip => "back_flip",
            Kind::StompInPlace => "stomp_in_place",
            Kind::Stand => "stand",
        }
    }

    /// Whether the character leaves the ground.
    #[must_use]
    pub fn is_airborne(self) -> bool {
        matches!(self, Kind::Jump | Kind::Leap | Kind::FrontFlip | Kind::BackFlip | Kind::StompInPlace)
    }
}

/// Where the peak of a step sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Style {
    /// Peak in the middle (and every non-step).
    Normal,
    /// Peak early.
    Tiptoe,
    /// Peak late.
    Stomp,
}

impl Style {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Style::Normal => "normal",
            Style::Tiptoe => "tiptoe",
            Style::Stomp => "stomp",
        }
    }
}

/// Which way a segment travels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Canvas +x.
    Forward,
    /// Canvas −x.
    Backward,
    /// No travel.
    InPlace,
}

impl Direction {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Backward => "backward",
            Direction::InPlace => "in_place",
        }
    }
}

/// Half a ballistic arc: x linear in time, height a parabola with its vertex at the peak.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfParabola {
    /// Start (ms, canvas x, height above ground px).
    pub from: (f64, f64, f64),
    /// End.
    pub to: (f64, f64, f64),
    /// Whether the vertex is at the end (ascent) or the start (descent).
    pub vertex_at_end: bool,
}

impl HalfParabola {
    /// Position (canvas x, height) at time `t` ms, clamped to the half's span.
    #[must_use]
    pub fn at(&self, t: f64) -> DVec2 {
        let (t0, x0, h0) = self.from;
        let (t1, x1, h1) = self.to;
        let span = (t1 - t0).max(1e-9);
        let u = ((t - t0) / span).clamp(0.0, 1.0);
        let x = x0 + (x1 - x0) * u;
        let h =
            if self.vertex_at_end { h1 - (h1 - h0) * (1.0 - u).powi(2) } else { h0 - (h0 - h1) * u.powi(2) };
        DVec2::new(x, h)
    }
}

/// One recognized piece of motion. Points are canvas px of the input.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Kind.
    pub kind: Kind,
    /// Style (steps; `Normal` for the rest).
    pub style: Style,
    /// Direction.
    pub direction: Direction,
    /// Loops of a flip, 0 for the rest.
    pub rotations: u32,
    /// Start time, ms.
    pub start_ms: f64,
    /// End time, ms.
    pub end_ms: f64,
    /// Where it leaves the ground (none for a stand).
    pub takeoff: Option<DVec2>,
    /// Its highest point, after any raise (none for a stand).
    pub peak: Option<DVec2>,
    /// Its peak time, ms.
    pub peak_ms: Option<f64>,
    /// Where it lands (none for a stand).
    pub landing: Option<DVec2>,
    /// For airborne segments, the ascent and the descent in (ms, canvas x, height above the
    /// ground px).
    pub flight: Option<(HalfParabola, HalfParabola)>,
    /// The drawn peak was too low for an airborne motion and was raised to the lowest feasible
    /// height.
    pub raised: bool,
    /// The mode key said what this arc reads as (`step` or `jump`), not its height and length.
    pub mode: Option<doodle_import::ArcMode>,
    /// What the label was decided from (none for a stand).
    pub reading: Option<Reading>,
}

/// What a segment's label was decided from, in the doodle's own measures, so that a user can
/// see what to redraw.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reading {
    /// Where the peak is along the travel, from take-off (0) to landing (1): below the tip-toe
    /// threshold a tip-toe step, above the stomp threshold a stomp. None in place.
    pub peak_fraction: Option<f64>,
    /// The peak's height above the ground, px (as drawn, before any raise).
    pub peak_height: f64,
    /// Horizontal travel from take-off to landing, px (signed: negative backward).
    pub travel: f64,
    /// Loops drawn in the air, in turns (clockwise positive): each whole loop beyond the arc's
    /// own turn is a flip's rotation.
    pub loop_turns: f64,
}
