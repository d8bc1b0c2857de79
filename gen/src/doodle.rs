//! Motion doodles drawn from action scripts, with the segments a reader should find.

use super::hand::{Hand, Sample};
use super::Rng;
use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Where the peak of a step sits along its travel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepStyle {
    /// Peak in the middle.
    Normal,
    /// Peak early (below 0.35 of the way).
    Tiptoe,
    /// Peak late (beyond 0.65 of the way).
    Stomp,
}

impl StepStyle {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            StepStyle::Normal => "normal",
            StepStyle::Tiptoe => "tiptoe",
            StepStyle::Stomp => "stomp",
        }
    }
}

/// Which way a motion travels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Travel {
    /// Canvas +x.
    Forward,
    /// Canvas −x.
    Backward,
    /// Up and down without travel.
    InPlace,
}

impl Travel {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Travel::Forward => "forward",
            Travel::Backward => "backward",
            Travel::InPlace => "in_place",
        }
    }

    fn sign(self) -> f64 {
        match self {
            Travel::Forward => 1.0,
            Travel::Backward => -1.0,
            Travel::InPlace => 0.0,
        }
    }
}

/// One scripted action.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// A low arc shorter than the longest step.
    Step(StepStyle, Travel),
    /// A high arc from both feet to both feet.
    Jump(Travel),
    /// A high arc from a walk.
    Leap(Travel),
    /// A jump with `rotations` loops; `front` means clockwise on screen.
    Flip {
        /// Front (clockwise on screen) or back flip.
        front: bool,
        /// Full loops.
        rotations: u32,
        /// Travel.
        travel: Travel,
    },
    /// A low up-and-down without travel.
    StompInPlace,
    /// The pen still for a while.
    Stand,
}

/// A segment the doodle reader should report.
#[derive(Clone, Debug, PartialEq)]
pub struct Expected {
    /// `step`, `jump`, `leap`, `front_flip`, `back_flip`, `stomp_in_place` or `stand`.
    pub kind: &'static str,
    /// `normal`, `tiptoe` or `stomp`.
    pub style: &'static str,
    /// `forward`, `backward` or `in_place`.
    pub direction: &'static str,
    /// Loops of a flip.
    pub rotations: u32,
    /// Where it leaves the ground (none for a stand).
    pub takeoff: Option<DVec2>,
    /// Its highest point.
    pub peak: Option<DVec2>,
    /// Where it lands.
    pub landing: Option<DVec2>,
    /// Start and end time, ms.
    pub span: (f64, f64),
    /// How its arc or loop is drawn.
    pub shape: Shape,
    /// The pen paused in the air partway through it.
    pub paused: bool,
}

/// How an arc or a loop is drawn: the plain shapes, and the ones a varied doodle
/// ([`DoodleSpec::variety`]) adds, as people draw them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shape {
    /// A smooth arc with one peak; a flip's loops on a high arc, creeping forward.
    Plain,
    /// A broad top falling slowly from its peak.
    FlatTop,
    /// A top with a small wobble on it.
    WobblyTop,
    /// A second, lower hump beside the peak.
    DoubleHump,
    /// A long arc lower than the walk height: a jump by its length.
    LongLow,
    /// A big loop on a low arc, its bottom near the ground.
    LowLoop,
    /// Two to four loops drawn over one another.
    Coil,
    /// A stand.
    Rest,
}

impl Shape {
    /// A name for reports.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Shape::Plain => "plain",
            Shape::FlatTop => "flat top",
            Shape::WobblyTop => "wobbly top",
            Shape::DoubleHump => "double hump",
            Shape::LongLow => "long low arc",
            Shape::LowLoop => "low loop",
            Shape::Coil => "coil",
            Shape::Rest => "rest",
        }
    }
}

/// The scale of a doodle.
#[derive(Clone, Debug)]
pub struct DoodleSpec {
    /// Canvas x of the first point.
    pub start_x: f64,
    /// The ground's canvas y.
    pub ground_y: f64,
    /// The character's leg length, px: steps and jumps are sized from it.
    pub leg: f64,
    /// Multiplies every duration (2 = drawn twice as slowly).
    pub slowness: f64,
    /// Make landings overshoot and hook back, as hurried hands do.
    pub overshoot: bool,
    /// Draw what people draw beyond the plain shapes (issue 15): steps skewed further with
    /// flat, wobbly or double-humped tops; jumps of every height and length, long low ones
    /// included; loops of every size on arcs of every height, bottoms near the ground; coils
    /// of up to four turns drawn over one another; hooks of every size; pauses mid-arc.
    pub variety: bool,
}

/// A generated doodle.
#[derive(Clone, Debug)]
pub struct Doodle {
    /// Pen samples, one stroke.
    pub samples: Vec<Sample>,
    /// The segments in order.
    pub expected: Vec<Expected>,
}

/// `0 → 1 → 0` with the peak at `f`.
fn bump(u: f64, f: f64) -> f64 {
    if u < f {
        (FRAC_PI_2 * u / f).sin()
    } else {
        (FRAC_PI_2 * (u - f) / (1.0 - f)).cos()
    }
}

/// Draws the script.
pub fn doodle(actions: &[Action], spec: &DoodleSpec, hand: &Hand, rng: &mut Rng) -> Doodle {
    let g = spec.ground_y;
    let leg = spec.leg;
    let mut x = spec.start_x;
    let mut t = 0.0;
    let mut samples: Vec<Sample> = Vec::new();
    let mut expected = Vec::new();
    let push = |samples: &mut Vec<Sample>, mut part: Vec<Sample>| {
        if !samples.is_empty() && !part.is_empty() {
            part.remove(0);
        }
        samples.extend(part);
    };
    for &action in actions {
        let from = DVec2::new(x, g);
        let t0 = t;
        let (kind, style, dir, rotations): (&str, StepStyle, Travel, u32) = match action {
            Action::Step(s, d) => ("step", s, d, 0),
            Action::Jump(d) => ("jump", StepStyle::Normal, d, 0),
            Action::Leap(d) => ("leap", StepStyle::Normal, d, 0),
            Action::Flip { front, rotations, travel } => {
                (if front { "front_flip" } else { "back_flip" }, StepStyle::Normal, travel, rotations)
            }
            Action::StompInPlace => ("stomp_in_place", StepStyle::Normal, Travel::InPlace, 0),
            Action::Stand => ("stand", StepStyle::Normal, Travel::InPlace, 0),
        };
        if let Action::Stand = action {
            // However fast the hand, a stand is a real rest (the reader needs 500 ms).
            let dur = (rng.range(700.0, 1100.0) * spec.slowness).max(rng.range(650.0, 800.0));
            push(&mut samples, hand.hold(from, t, dur, rng));
            t += dur;
            expected.push(Expected {
                kind,
                style: "normal",
                direction: "in_place",
                rotations: 0,
                takeoff: None,
                peak: None,
                landing: None,
                span: (t0, t),
                shape: Shape::Rest,
                paused: false,
            });
            continue;
        }
        let (drawn, peak, landing, shape, paused) = if spec.variety {
            let v = varied(action, from, spec, rng);
            let flip_rotations = if let Action::Flip { rotations, .. } = action { rotations } else { 0 };
            let mut dur = v.dur * spec.slowness;
            // However slow, the hand keeps moving faster than a resting pen (a twentieth of
            // the leg in half a second) would, even where it slows at the ends.
            let length: f64 = v.path.windows(2).map(|w| w[0].distance(w[1])).sum();
            // However fast, an arc takes the hand a moment, and the tablet samples it often.
            dur = dur.min(length / (MIN_PEN_SPEED * leg) * 1000.0).max(MIN_ARC_MS);
            if flip_rotations > 0 {
                dur = dur.max(MIN_LOOP_MS * f64::from(flip_rotations) + MIN_ARCS_MS);
            }
            let mut path = v.path;
            let sign = if dir == Travel::InPlace { 1.0 } else { dir.sign() };
            if sign < 0.0 {
                for p in &mut path {
                    p.x = 2.0 * x - p.x;
                }
            }
            let landing = *path.last().expect("paths are not empty");
            let peak = path.iter().copied().fold(from, |a, b| if b.y < a.y { b } else { a });
            let mut drawn = hand.draw_for(&path, t, dur, 0.5, rng);
            if spec.overshoot && dir != Travel::InPlace && rng.chance(0.5) {
                // Overshoot past the landing and below the ground by some amount, then hook
                // back up: a flick, however slow the arc.
                let (past, below) = (rng.range(0.01, 0.06) * leg, rng.range(0.02, 0.08) * leg);
                let (back, up) = (rng.range(0.01, 0.07) * leg, rng.range(0.005, 0.04) * leg);
                let end = drawn.last().map_or(landing, |s| s.0);
                let hook =
                    [end, landing + DVec2::new(sign * past, below), landing + DVec2::new(-sign * back, -up)];
                let t_end = drawn.last().map_or(t, |s| s.1);
                let mut flick = hand.draw_for(&hook, t_end, rng.range(60.0, 160.0), 0.3, rng);
                flick.remove(0);
                drawn.extend(flick);
            }
            // A pause mid-arc, in the air: shorter than a stand with the pen's own slowing
            // around it (an arc's low parts are as low as a resting pen may be).
            let paused = rng.chance(0.15);
            if paused {
                let k = ((drawn.len() as f64 * rng.range(0.25, 0.75)) as usize).min(drawn.len() - 1);
                let pause = rng.range(60.0, 300.0);
                let (at, when) = drawn[k];
                let hold = hand.hold(at, when, pause, rng);
                for q in &mut drawn[k + 1..] {
                    q.1 += pause;
                }
                drawn.splice(k + 1..k + 1, hold);
            }
            (drawn, peak, landing, v.shape, paused)
        } else {
            let (len, height, peak_f, dur) = match action {
                Action::Step(s, _) => {
                    let f = match s {
                        StepStyle::Normal => rng.range(0.42, 0.58),
                        StepStyle::Tiptoe => rng.range(0.1, 0.22),
                        StepStyle::Stomp => rng.range(0.78, 0.9),
                    };
                    (leg * rng.range(0.45, 0.8), leg * rng.range(0.15, 0.32), f, rng.range(380.0, 560.0))
                }
                Action::Jump(Travel::InPlace) => {
                    (leg * 0.04, leg * rng.range(0.8, 1.3), 0.5, rng.range(600.0, 800.0))
                }
                Action::Jump(_) | Action::Leap(_) => (
                    leg * rng.range(1.3, 2.0),
                    leg * rng.range(0.8, 1.3),
                    rng.range(0.42, 0.58),
                    rng.range(700.0, 950.0),
                ),
                Action::StompInPlace => {
                    (leg * 0.01, leg * rng.range(0.2, 0.32), 0.5, rng.range(380.0, 500.0))
                }
                Action::Flip { travel, rotations, .. } => {
                    let len = if travel == Travel::InPlace { leg * 0.03 } else { leg * rng.range(1.4, 2.0) };
                    (
                        len,
                        leg * rng.range(1.1, 1.5),
                        0.5,
                        rng.range(900.0, 1200.0) + 500.0 * f64::from(rotations),
                    )
                }
                Action::Stand => unreachable!("handled above"),
            };
            let sign = if dir == Travel::InPlace { 1.0 } else { dir.sign() };
            let mut dur = dur * spec.slowness;
            if let Action::Flip { rotations, .. } = action {
                // However hurried, people draw a loop in no less than about 450 ms (the fastest of
                // the raw Quick, Draw! circles and spirals, tests/data/pen's source, take 444 to
                // 550 ms a turn), and the arcs into and out of it take their time too.
                dur = dur.max(MIN_LOOP_MS * f64::from(rotations) + MIN_ARCS_MS);
            }
            let mut path: Vec<DVec2> = match action {
                Action::Flip { front, rotations, .. } => {
                    // Loops are drawn forward-travelling and mirrored for backward travel, which
                    // turns their sense: draw the opposite sense before mirroring.
                    let clockwise = front == (sign > 0.0);
                    let in_place = dir == Travel::InPlace;
                    flip_path(from, len, height, leg * rng.range(0.25, 0.35), rotations, clockwise, in_place)
                }
                _ if dir == Travel::InPlace => {
                    // Up and back down, a hair apart so the pen visibly returns.
                    let n = 60;
                    (0..=n)
                        .map(|k| {
                            let u = k as f64 / n as f64;
                            DVec2::new(x + len * u, g - height * bump(u, 0.5))
                        })
                        .collect()
                }
                _ => {
                    let n = 80;
                    (0..=n)
                        .map(|k| {
                            let u = k as f64 / n as f64;
                            DVec2::new(x + len * u, g - height * bump(u, peak_f))
                        })
                        .collect()
                }
            };
            if sign < 0.0 {
                for p in &mut path {
                    p.x = 2.0 * x - p.x;
                }
            }
            let landing = *path.last().expect("paths are not empty");
            if spec.overshoot && dir != Travel::InPlace && rng.chance(0.5) {
                // Overshoot past the landing and below the ground, then hook back up.
                let back = DVec2::new(-sign * leg * 0.04, 0.0);
                path.push(landing + DVec2::new(sign * leg * 0.03, leg * 0.04));
                path.push(landing + back * 0.5 + DVec2::new(0.0, leg * 0.02));
            }
            let peak = path.iter().copied().fold(from, |a, b| if b.y < a.y { b } else { a });
            let drawn = hand.draw_for(&path, t, dur, 0.5, rng);
            (drawn, peak, landing, Shape::Plain, false)
        };
        t = drawn.last().map_or(t, |s| s.1);
        x = drawn.last().map_or(x, |s| s.0.x);
        push(&mut samples, drawn);
        expected.push(Expected {
            kind,
            style: style.as_str(),
            direction: dir.as_str(),
            rotations,
            takeoff: Some(from),
            peak: Some(peak),
            landing: Some(landing),
            span: (t0, t),
            shape,
            paused,
        });
        // A tiny pause at footfalls, as people make.
        if rng.chance(0.3) {
            let pause = rng.range(20.0, 80.0);
            let at = samples.last().map_or(from, |s| s.0);
            push(&mut samples, hand.hold(at, t, pause, rng));
            t += pause;
        }
    }
    Doodle { samples, expected }
}

/// A flip drawn travelling +x, the way people draw one: rise, curl `rotations` loops that
/// creep forward like cursive, then come down to land. Clockwise: enter the loop at its left
/// side going up and leave at its right side going down. Counterclockwise: enter at its right
/// side going up and leave along its bottom going right.
/// In place, both senses leave at the far side going down.
fn flip_path(
    from: DVec2,
    len: f64,
    height: f64,
    radius: f64,
    rotations: u32,
    clockwise: bool,
    in_place: bool,
) -> Vec<DVec2> {
    coiled_flip_path(from, len, height, radius, rotations, (clockwise, in_place), 0.35, (0.0, 0.0))
}

/// [`flip_path`] with the loops creeping forward by `creep` radii a turn (0: drawn over one
/// another) and their radius swelling and shrinking by `swell.0` of itself at phase `swell.1`.
#[allow(clippy::too_many_arguments)]
fn coiled_flip_path(
    from: DVec2,
    len: f64,
    height: f64,
    radius: f64,
    rotations: u32,
    (clockwise, in_place): (bool, bool),
    creep: f64,
    swell: (f64, f64),
) -> Vec<DVec2> {
    let centre = DVec2::new(from.x + len / 2.0, from.y - height + radius);
    let landing = DVec2::new(from.x + len, from.y);
    let creep = radius * creep;
    let n = f64::from(rotations);
    // Screen angles (y down): increasing angle is clockwise on screen.
    let (enter, spin, total) = match (clockwise, in_place) {
        (true, _) => (PI, 1.0, TAU * n + PI),
        (false, true) => (0.0, -1.0, TAU * n + PI),
        (false, false) => (0.0, -1.0, TAU * (n - 1.0) + 1.5 * PI),
    };
    let on = |turned: f64| {
        let c = centre + DVec2::new(creep * (turned / TAU - n / 2.0), 0.0);
        let r = radius * (1.0 + swell.0 * (0.9 * turned / TAU + swell.1).sin());
        c + r * DVec2::from_angle(enter + spin * turned)
    };
    let bezier = |p0: DVec2, p1: DVec2, p2: DVec2, p3: DVec2, u: f64| {
        let v = 1.0 - u;
        v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3
    };
    let mut path = Vec::new();
    let entry = on(0.0);
    let rise = (entry - from).length();
    // Leave the ground up and forward, arrive going straight up.
    let (c1, c2) = (from + DVec2::new(0.35, -0.35) * rise * 0.5, entry + DVec2::new(0.0, 0.4 * rise));
    for k in 0..40 {
        path.push(bezier(from, c1, c2, entry, k as f64 / 40.0));
    }
    let steps = (total / 0.06).ceil() as usize;
    for k in 0..=steps {
        path.push(on(total * k as f64 / steps as f64));
    }
    let exit = *path.last().expect("loop points");
    let fall = (landing - exit).length();
    let out_dir = if clockwise || in_place { DVec2::new(0.0, 1.0) } else { DVec2::new(1.0, 0.0) };
    let (d1, d2) = (exit + out_dir * 0.4 * fall, landing + DVec2::new(-0.35, -0.35) * fall * 0.5);
    for k in 1..=40 {
        path.push(bezier(exit, d1, d2, landing, k as f64 / 40.0));
    }
    path
}

/// A varied arc or loop, drawn travelling +x from `from` (mirrored for backward travel).
struct Varied {
    path: Vec<DVec2>,
    dur: f64,
    shape: Shape,
}

/// A step's or jump's height profile, `0 → 1 → 0` over `u`, peaked at `f`, in `shape`; `k`
/// holds the shape's own numbers.
fn profile(u: f64, f: f64, shape: Shape, k: [f64; 4]) -> f64 {
    match shape {
        Shape::FlatTop => {
            // Up to `1 - drop` by `a`, up to 1 at `f`, down to `1 - drop` by `b`, then down.
            let [drop, a, b, _] = k;
            if u < a {
                (1.0 - drop) * (FRAC_PI_2 * u / a).sin()
            } else if u < f {
                1.0 - drop * ((f - u) / (f - a).max(1e-9))
            } else if u < b {
                1.0 - drop * ((u - f) / (b - f).max(1e-9))
            } else {
                (1.0 - drop) * (FRAC_PI_2 * (u - b) / (1.0 - b).max(1e-9)).cos()
            }
        }
        Shape::WobblyTop => {
            let [amp, cycles, phase, _] = k;
            let b = bump(u, f);
            b + if b > 0.8 { amp * (b - 0.8) / 0.2 * (TAU * cycles * u + phase).sin() } else { 0.0 }
        }
        Shape::DoubleHump => {
            // A second hump of height `h2` at `f2`, `w` wide on either side.
            let [h2, f2, w, _] = k;
            let second = if (u - f2).abs() < w { h2 * (FRAC_PI_2 * (u - f2) / w).cos() } else { 0.0 };
            bump(u, f).max(second)
        }
        _ => bump(u, f),
    }
}

/// The varied shapes of [`DoodleSpec::variety`] for `action` from `from`.
fn varied(action: Action, from: DVec2, spec: &DoodleSpec, rng: &mut Rng) -> Varied {
    let leg = spec.leg;
    let arc = |len: f64, height: f64, f: f64, shape: Shape, k: [f64; 4]| -> Vec<DVec2> {
        let n = 120;
        (0..=n)
            .map(|j| {
                let u = f64::from(j) / f64::from(n);
                from + DVec2::new(len * u, -height * profile(u, f, shape, k))
            })
            .collect()
    };
    // A top shape for a peak at `f`, and its numbers.
    let top = |rng: &mut Rng, f: f64, humps: bool| -> (Shape, [f64; 4]) {
        match rng.below(if humps { 4 } else { 3 }) {
            0 => (Shape::Plain, [0.0; 4]),
            1 => {
                // Broad on the longer side of the peak, falling from it by more than a hand's
                // wobble there, so the peak is still where the ink shows it.
                let drop = rng.range(0.1, 0.2);
                let (near, far) = (rng.range(0.02, 0.08), rng.range(0.15, 0.35));
                let (a, b) = if f < 0.5 { (f - near * f, f + far) } else { (f - far, f + near * (1.0 - f)) };
                (Shape::FlatTop, [drop, a.max(0.03), b.min(0.97), 0.0])
            }
            2 => (Shape::WobblyTop, [rng.range(0.01, 0.03), rng.range(4.0, 9.0), rng.range(0.0, TAU), 0.0]),
            _ => {
                // The lower hump on the far side of the peak from its nearer end.
                let f2 = if f < 0.5 { rng.range(0.6, 0.8) } else { rng.range(0.2, 0.4) };
                (Shape::DoubleHump, [rng.range(0.72, 0.85), f2, rng.range(0.12, 0.2), 0.0])
            }
        }
    };
    match action {
        Action::Step(style, _) => {
            let f = match style {
                StepStyle::Normal => rng.range(0.43, 0.57),
                StepStyle::Tiptoe => rng.range(0.08, 0.23),
                StepStyle::Stomp => rng.range(0.77, 0.92),
            };
            let (len, height) = (leg * rng.range(0.3, 0.9), leg * rng.range(0.1, 0.4));
            let (shape, k) = top(rng, f, style != StepStyle::Normal);
            Varied { path: arc(len, height, f, shape, k), dur: rng.range(250.0, 700.0), shape }
        }
        Action::Jump(Travel::InPlace) => {
            let height = leg * rng.range(0.65, 2.0);
            Varied {
                path: arc(leg * 0.04, height, 0.5, Shape::Plain, [0.0; 4]),
                dur: rng.range(500.0, 1000.0),
                shape: Shape::Plain,
            }
        }
        Action::Jump(_) | Action::Leap(_) => {
            if rng.chance(0.2) {
                let (len, height) = (leg * rng.range(1.3, 2.5), leg * rng.range(0.15, 0.4));
                let path = arc(len, height, rng.range(0.4, 0.6), Shape::Plain, [0.0; 4]);
                return Varied { path, dur: rng.range(450.0, 900.0), shape: Shape::LongLow };
            }
            let (len, height, f) =
                (leg * rng.range(1.1, 3.0), leg * rng.range(0.65, 2.0), rng.range(0.3, 0.7));
            let (shape, k) = top(rng, f, false);
            Varied { path: arc(len, height, f, shape, k), dur: rng.range(450.0, 1300.0), shape }
        }
        Action::StompInPlace => {
            let height = leg * rng.range(0.12, 0.38);
            Varied {
                path: arc(leg * 0.01, height, 0.5, Shape::Plain, [0.0; 4]),
                dur: rng.range(300.0, 550.0),
                shape: Shape::Plain,
            }
        }
        Action::Flip { front, rotations, travel } => {
            let sign = if travel == Travel::Backward { -1.0 } else { 1.0 };
            let clockwise = front == (sign > 0.0);
            let in_place = travel == Travel::InPlace;
            let len = if in_place { leg * 0.03 } else { leg * rng.range(1.0, 2.5) };
            let coil = rotations >= 2 && rng.chance(0.5);
            // The loops swell and shrink by up to a tenth of their radius as they go round.
            let swell = (rng.range(0.0, 0.1), rng.range(0.0, TAU));
            let (height, radius, shape) = if rng.chance(0.3) {
                // A big loop on a low arc: its bottom 0.1 to 0.3 leg lengths off the ground,
                // however it swells.
                let height = leg * rng.range(0.8, 1.6);
                let bottom = leg * rng.range(0.1, 0.3);
                (height, (height - bottom) / (2.0 + swell.0), if coil { Shape::Coil } else { Shape::LowLoop })
            } else {
                let height = leg * rng.range(0.8, 2.0);
                let radius = leg * rng.range(0.15, 0.6).min((height / leg - 0.35) / (2.0 + swell.0));
                (height, radius, if coil { Shape::Coil } else { Shape::Plain })
            };
            // Travelling, the loops fit between the take-off and the landing.
            let len = if in_place { len } else { len.max(2.4 * radius) };
            let creep = if coil { rng.range(0.0, 0.1) } else { rng.range(0.2, 0.5) };
            let path =
                coiled_flip_path(from, len, height, radius, rotations, (clockwise, in_place), creep, swell);
            Varied { path, dur: rng.range(700.0, 1200.0) + 500.0 * f64::from(rotations), shape }
        }
        Action::Stand => unreachable!("stands are drawn by the caller"),
    }
}

/// The least mean pen speed of a varied doodle, leg lengths a second: at half of it, where
/// the hand slows down and turns back up, it still leaves a stand's radius within the time
/// of a stand.
const MIN_PEN_SPEED: f64 = 0.6;

/// The least time a hand takes to draw an arc, ms.
const MIN_ARC_MS: f64 = 120.0;

/// The least time a hand takes to draw one loop of a flip, ms.
const MIN_LOOP_MS: f64 = 450.0;

/// The least time a hand takes to draw a flip's arcs up to its loops and down from them, ms.
const MIN_ARCS_MS: f64 = 250.0;

/// A random script of `n` actions that follows the feet rules: a jump-like arc is a `Jump`
/// when the feet are together (at the start, after a stand, a jump, a stomp or a flip) and a
/// `Leap` after walking.
pub fn random_script(n: usize, rng: &mut Rng) -> Vec<Action> {
    random_script_turning(n, 3, rng)
}

/// [`random_script`] with flips of up to `max_rotations` loops.
pub fn random_script_turning(n: usize, max_rotations: u32, rng: &mut Rng) -> Vec<Action> {
    let mut out = Vec::with_capacity(n);
    let mut feet_together = true;
    let travel = |rng: &mut Rng| if rng.chance(0.5) { Travel::Forward } else { Travel::Backward };
    while out.len() < n {
        let a = match rng.below(10) {
            0..=3 => {
                let style = [StepStyle::Normal, StepStyle::Tiptoe, StepStyle::Stomp][rng.below(3)];
                Action::Step(style, travel(rng))
            }
            4 | 5 => {
                let d = travel(rng);
                if feet_together {
                    Action::Jump(d)
                } else {
                    Action::Leap(d)
                }
            }
            6 => {
                let t = [Travel::Forward, Travel::Backward, Travel::InPlace][rng.below(3)];
                Action::Flip {
                    front: rng.chance(0.5),
                    rotations: 1 + rng.below(max_rotations.max(1) as usize) as u32,
                    travel: t,
                }
            }
            7 => Action::StompInPlace,
            8 if feet_together => Action::Jump(Travel::InPlace),
            8 => continue,
            _ => {
                if matches!(out.last(), Some(Action::Stand) | None) {
                    continue;
                }
                Action::Stand
            }
        };
        feet_together = !matches!(a, Action::Step(..) | Action::Leap(_));
        out.push(a);
    }
    out
}
