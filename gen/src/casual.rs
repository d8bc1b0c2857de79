//! Casual stick figures as people really draw them, with the joints they mean: a head loop, a
//! torso line, arms and legs grouped into strokes however the hand went (both arms in one stroke
//! across the body, the legs as one inverted V, the torso running on into a leg, every link on
//! its own), ends that miss or overshoot the line they meet, a few doodled decorations. And
//! sketches that are clearly not a figure (text, scribbles, boxes, a lone face), for the
//! negative cases.

use super::doodle::{doodle, random_script, DoodleSpec};
use super::figure::GenStroke;
use super::hand::{Hand, Sample};
use super::write::GenSketch;
use super::Rng;
use doodle_import::Layer;
use glam::DVec2;
use motion_doodles::rig::LinkRole;
use std::f64::consts::TAU;

/// How the figure is seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Facing the viewer: an arm and a leg on either side of the torso.
    Front,
    /// In profile: the limbs on the same side or swinging fore and aft, the feet pointing the
    /// way it faces.
    Side,
}

/// What a casual figure's strokes mean. Joints are exact: every link is drawn from the true
/// joint positions (before the hand's wobble); only the ends where a stroke meets another line
/// miss or overshoot it, and the head sits a little off the torso's top end.
#[derive(Clone, Debug)]
pub struct CasualTruth {
    /// Index (into the strokes) of the head loop.
    pub head: usize,
    /// Indices of the decoration strokes: eyes, mouth, hair, hat, buttons.
    pub decorations: Vec<usize>,
    /// Where head meets torso: the torso's top end.
    pub neck: DVec2,
    /// Where the legs meet the torso: the torso's bottom end.
    pub hip: DVec2,
    /// Per drawn arm, where it meets the torso (a point on the torso line). The arms are
    /// listed in the order of their wrists' canvas x, in all three arm lists.
    pub shoulders: Vec<DVec2>,
    /// Per drawn arm, the elbow.
    pub elbows: Vec<DVec2>,
    /// Per drawn arm, its free end.
    pub wrists: Vec<DVec2>,
    /// Per drawn leg, the knee. The legs are listed in the order of their ankles' canvas x,
    /// in all three leg lists.
    pub knees: Vec<DVec2>,
    /// Per drawn leg, where shin meets foot; the leg's free end when no foot is drawn.
    pub ankles: Vec<DVec2>,
    /// Per drawn leg, the foot's tip when a foot is drawn.
    pub toes: Vec<Option<DVec2>>,
    /// Figure height, top of the head loop to the lowest ink, px.
    pub height: f64,
    /// The largest canvas y of the figure's ink.
    pub lowest_y: f64,
    /// How the figure is seen.
    pub view: View,
    /// Side view: true when it faces canvas +x; `None` for front views.
    pub facing_right: Option<bool>,
    /// Short tags naming how the figure was grouped into strokes: `paper-links` (every link
    /// its own stroke) or `torso-separate` / `torso-and-leg`; `arms-two-strokes` /
    /// `arms-one-stroke` / `one-arm`; `legs-two-strokes` / `legs-inverted-v` / `one-leg` (no
    /// leg tag when the torso runs on into one leg and the other is its own stroke);
    /// `limb-one-bent-line` (a limb stroke turns 20° to 90° at its elbow or knee) and
    /// `limb-straight` (one turns under 10°); `no-feet` or `feet-drawn` with
    /// `feet-in-leg-stroke` / `feet-separate`.
    pub grouping: Vec<&'static str>,
    /// `standing`, `walking`, `arms-up`, `arms-out`, `arms-down`, `knee-raised` or `seated`.
    pub pose: &'static str,
}

/// A casual stick figure and what it means.
#[derive(Clone, Debug)]
pub struct CasualFigure {
    /// The strokes in drawing order: the figure's on layer Skeleton, decorations on layer
    /// Annotation.
    pub strokes: Vec<GenStroke>,
    /// Where everything is.
    pub truth: CasualTruth,
}

/// A sketch that is clearly not a stick figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NotFigure {
    /// Three to six handwritten letter-like strokes in a row.
    Text,
    /// One or two long tangled strokes.
    Scribble,
    /// A rectangle, as one closed stroke or four lines.
    Box,
    /// A head loop with eyes and a mouth, no body.
    FaceOnly,
}

/// The figure's ink.
const INK: &str = "#222222";

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// The unit vector at angle `a` from straight down (canvas +y) towards +x.
fn down(a: f64) -> DVec2 {
    DVec2::new(a.sin(), a.cos())
}

/// The unit vector at angle `a` from straight up towards +x.
fn up(a: f64) -> DVec2 {
    DVec2::new(a.sin(), -a.cos())
}

/// Triangular on (−1, 1): most junctions land close, a few miss by the full reach.
fn tri(rng: &mut Rng) -> f64 {
    rng.unit() + rng.unit() - 1.0
}

/// Where a stroke that should end at `joint`, travelling along `arriving`, really ends:
/// short of it or past it by up to `reach`.
fn junction(joint: DVec2, arriving: DVec2, reach: f64, rng: &mut Rng) -> DVec2 {
    joint + arriving.normalize_or_zero() * reach * tri(rng)
}

fn weighted<T: Copy>(table: &[(T, f64)], rng: &mut Rng) -> T {
    let total: f64 = table.iter().map(|e| e.1).sum();
    let mut x = rng.unit() * total;
    for &(v, w) in table {
        if x < w {
            return v;
        }
        x -= w;
    }
    table[table.len() - 1].0
}

fn path_len(path: &[DVec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// A straight segment bowed sideways by `bow` of its length at the middle; its ends stay put.
fn bowed(a: DVec2, b: DVec2, bow: f64) -> Vec<DVec2> {
    let normal = (b - a).perp();
    (0..=16)
        .map(|k| {
            let u = f64::from(k) / 16.0;
            a.lerp(b, u) + normal * bow * 4.0 * u * (1.0 - u)
        })
        .collect()
}

/// A pen-down polyline through `keys`, each leg slightly bowed, cut into parts where it turns
/// by more than 15° because the pen slows at such a corner (see [`draw_parts`]).
fn lines(keys: &[DVec2], rng: &mut Rng) -> Vec<Vec<DVec2>> {
    let mut parts = vec![vec![keys[0]]];
    for i in 1..keys.len() {
        let (a, b) = (keys[i - 1], keys[i]);
        if i >= 2 && (a - keys[i - 2]).angle_to(b - a).abs() > deg(15.0) {
            parts.push(vec![a]);
        }
        let seg = bowed(a, b, rng.range(-0.03, 0.03));
        if let Some(part) = parts.last_mut() {
            part.extend_from_slice(&seg[1..]);
        }
    }
    parts
}

/// Catmull–Rom through `keys`, `per` points a span: the round letters of handwriting.
fn smooth(keys: &[DVec2], per: usize) -> Vec<DVec2> {
    let n = keys.len();
    if n < 3 {
        return keys.to_vec();
    }
    let mut out = Vec::with_capacity(n * per);
    for i in 0..n - 1 {
        let (p0, p1, p2, p3) = (keys[i.saturating_sub(1)], keys[i], keys[i + 1], keys[(i + 2).min(n - 1)]);
        for k in 0..per {
            let t = k as f64 / per as f64;
            let (t2, t3) = (t * t, t * t * t);
            out.push(
                0.5 * (2.0 * p1
                    + (p2 - p0) * t
                    + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2
                    + (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3),
            );
        }
    }
    out.push(keys[n - 1]);
    out
}

/// A hand-drawn loop around `c`: an ellipse of semi-axes `rx`, `ry` turned by `tilt`, a
/// little lumpy, started anywhere, either way round, closing with an overshoot, just closing,
/// or leaving a gap of up to 12% of the way round.
fn loop_path(c: DVec2, rx: f64, ry: f64, tilt: f64, rng: &mut Rng) -> Vec<DVec2> {
    let start = rng.range(0.0, TAU);
    let sense = if rng.chance(0.5) { 1.0 } else { -1.0 };
    let turns = match rng.below(3) {
        0 => rng.range(1.03, 1.15),
        1 => rng.range(0.99, 1.02),
        _ => rng.range(0.88, 0.975),
    };
    // The end drifts in or out, so that an overshoot crosses the start rather than retracing it.
    let drift = rng.range(-0.05, 0.05);
    let (a2, p2, a3, p3) =
        (rng.range(0.0, 0.03), rng.range(0.0, TAU), rng.range(0.0, 0.02), rng.range(0.0, TAU));
    let rot = DVec2::from_angle(tilt);
    let n = 120;
    (0..=n)
        .map(|k| {
            let u = f64::from(k) / f64::from(n);
            let th = start + sense * turns * TAU * u;
            let r = 1.0 + drift * u + a2 * (2.0 * th + p2).cos() + a3 * (3.0 * th + p3).cos();
            c + rot.rotate(DVec2::new(rx * th.cos(), ry * th.sin()) * r)
        })
        .collect()
}

/// A dot as a pen makes one: a tiny loop.
fn dot(c: DVec2, rng: &mut Rng) -> Vec<DVec2> {
    let r = rng.range(0.6, 1.2);
    loop_path(c, r, r, 0.0, rng)
}

/// Draws a stroke given as parts (see [`lines`]): one part as one movement; several with the
/// pen slowing, not stopping, at each corner between them.
fn draw_parts(hand: &Hand, parts: &[Vec<DVec2>], t0: f64, rng: &mut Rng) -> Vec<Sample> {
    if parts.len() == 1 {
        return hand.draw(&parts[0], t0, rng);
    }
    let mut out: Vec<Sample> = Vec::new();
    let mut t = t0;
    for part in parts {
        let duration = (path_len(part) / hand.speed * 1000.0).max(40.0);
        let mut drawn = hand.draw_for(part, t, duration, 0.85, rng);
        if let Some(&(last, _)) = out.last() {
            // Each part wobbles on its own: fade the jump at the corner out so the line stays
            // continuous, and drop the repeated corner sample.
            let jump = drawn[0].0 - last;
            let fade = (drawn.len() as f64 * 0.3).max(1.0);
            for (i, s) in drawn.iter_mut().enumerate() {
                s.0 -= jump * (1.0 - i as f64 / fade).max(0.0);
            }
            drawn.remove(0);
        }
        t = drawn.last().map_or(t, |s| s.1);
        out.extend(drawn);
    }
    out
}

/// Draws strokes one after another from `t0`, lifting the pen 150 to 500 ms between them.
fn draw_all(hand: &Hand, plans: Vec<Plan>, t0: f64, width: f64, rng: &mut Rng) -> Vec<GenStroke> {
    let mut t = t0;
    let mut out = Vec::with_capacity(plans.len());
    for (i, plan) in plans.into_iter().enumerate() {
        if i > 0 {
            t += rng.range(150.0, 500.0);
        }
        // Small marks are drawn slower than long lines.
        let slow;
        let by = if plan.deco {
            slow = Hand { speed: hand.speed * 0.6, ..hand.clone() };
            &slow
        } else {
            hand
        };
        let samples = draw_parts(by, &plan.parts, t, rng);
        t = samples.last().map_or(t, |s| s.1);
        out.push(GenStroke {
            samples,
            layer: if plan.deco { Layer::Annotation } else { Layer::Skeleton },
            link: plan.role,
            color: INK,
            width,
        });
    }
    out
}

/// A stroke before the hand draws it.
#[derive(Clone, Debug)]
struct Plan {
    /// The path as pen-continuous parts (see [`lines`]).
    parts: Vec<Vec<DVec2>>,
    /// The main link it draws, or the one a decoration belongs to.
    role: Option<LinkRole>,
    /// A decoration.
    deco: bool,
}

impl Plan {
    fn new(parts: Vec<Vec<DVec2>>, role: LinkRole) -> Self {
        Self { parts, role: Some(role), deco: false }
    }

    fn deco(parts: Vec<Vec<DVec2>>, role: LinkRole) -> Self {
        Self { parts, role: Some(role), deco: true }
    }

    /// The same stroke drawn from its other end, with probability `p`.
    fn maybe_reversed(mut self, p: f64, rng: &mut Rng) -> Self {
        if rng.chance(p) {
            self.parts.reverse();
            for part in &mut self.parts {
                part.reverse();
            }
        }
        self
    }

    fn map(&mut self, f: impl Fn(DVec2) -> DVec2) {
        for q in self.parts.iter_mut().flatten() {
            *q = f(*q);
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Act {
    Standing,
    Walking,
    ArmsUp,
    ArmsOut,
    ArmsDown,
    KneeRaised,
    Seated,
}

impl Act {
    fn name(self) -> &'static str {
        match self {
            Act::Standing => "standing",
            Act::Walking => "walking",
            Act::ArmsUp => "arms-up",
            Act::ArmsOut => "arms-out",
            Act::ArmsDown => "arms-down",
            Act::KneeRaised => "knee-raised",
            Act::Seated => "seated",
        }
    }

    /// Walking and seated read only in profile, so front views do without them.
    fn pick(view: View, rng: &mut Rng) -> Self {
        use Act::*;
        match view {
            View::Front => weighted(
                &[(Standing, 0.25), (ArmsUp, 0.18), (ArmsOut, 0.2), (ArmsDown, 0.17), (KneeRaised, 0.2)],
                rng,
            ),
            View::Side => weighted(
                &[
                    (Standing, 0.18),
                    (Walking, 0.3),
                    (ArmsUp, 0.1),
                    (ArmsOut, 0.12),
                    (ArmsDown, 0.1),
                    (KneeRaised, 0.1),
                    (Seated, 0.1),
                ],
                rng,
            ),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Arms {
    Two,
    Across,
    One,
    Paper,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Legs {
    Two,
    InvertedV,
    One,
    Paper,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Feet {
    None,
    InLeg,
    Separate,
}

/// An elbow or knee: nearly straight with probability `p_straight`, else bent `lo`° to `hi`°.
fn bend(rng: &mut Rng, p_straight: f64, lo: f64, hi: f64) -> f64 {
    if rng.chance(p_straight) {
        rng.range(0.0, deg(7.0))
    } else {
        rng.range(deg(lo), deg(hi))
    }
}

/// One front-view arm as (upper, lower) angles from straight down towards its own side.
fn front_arm(act: Act, relax: f64, rng: &mut Rng) -> (f64, f64) {
    let (upper, b) = match act {
        Act::ArmsDown => (rng.range(deg(8.0), deg(18.0)), bend(rng, 0.6, 20.0, 45.0)),
        Act::ArmsOut => (rng.range(deg(75.0), deg(105.0)), bend(rng, 0.5, 20.0, 90.0)),
        Act::ArmsUp => (rng.range(deg(115.0), deg(160.0)) - relax * deg(20.0), bend(rng, 0.5, 20.0, 60.0)),
        Act::KneeRaised if rng.chance(0.5) => (rng.range(deg(60.0), deg(100.0)), bend(rng, 0.5, 20.0, 80.0)),
        _ => (rng.range(deg(20.0), deg(50.0)), bend(rng, 0.5, 20.0, 70.0)),
    };
    // The forearm turns up or down, as long as it stays on its own side and no higher than
    // straight up (a raised one no lower than level); a hanging arm only bends outward
    // (inward it would cross the body).
    let mut signs = if rng.chance(0.5) { [1.0, -1.0] } else { [-1.0, 1.0] };
    if act == Act::ArmsDown {
        signs = [1.0, 1.0];
    }
    let lowest = if act == Act::ArmsUp { deg(90.0) } else { 0.0 };
    for s in signs {
        let lower = upper + s * b;
        if (lowest..=deg(178.0)).contains(&lower) {
            return (upper, lower);
        }
    }
    (upper, (upper + b).clamp(lowest, deg(178.0)))
}

/// Both arms' (upper, lower) angles from straight down towards local +x. Front: arm 0 is on
/// the canvas left. Side (facing +x): arm 0 is the one further forward. `relax` (0 to 1)
/// lowers raised arms, for a big head they would otherwise run into.
fn arm_angles(view: View, act: Act, relax: f64, rng: &mut Rng) -> [(f64, f64); 2] {
    match view {
        View::Front => {
            let left = front_arm(act, relax, rng);
            // Symmetric-ish more often than not: the second arm copies the first, loosely.
            let right = if rng.chance(0.6) {
                let upper = left.0 + rng.range(deg(-8.0), deg(8.0));
                (upper, (left.1 + rng.range(deg(-8.0), deg(8.0))).clamp(0.0, deg(178.0)))
            } else {
                front_arm(act, relax, rng)
            };
            [(-left.0, -left.1), right]
        }
        View::Side => {
            let (fwd, fwd_bend, back, back_bend) = match act {
                Act::ArmsDown => (
                    rng.range(deg(5.0), deg(14.0)),
                    bend(rng, 0.7, 20.0, 40.0),
                    rng.range(deg(-14.0), deg(-5.0)),
                    bend(rng, 0.7, 20.0, 40.0),
                ),
                Act::ArmsOut => {
                    let a = rng.range(deg(65.0), deg(105.0));
                    (
                        a,
                        bend(rng, 0.5, 20.0, 90.0),
                        a - rng.range(deg(8.0), deg(25.0)),
                        bend(rng, 0.5, 20.0, 90.0),
                    )
                }
                Act::ArmsUp => {
                    // Up and forward: straight up they would run into the head.
                    let a = rng.range(deg(115.0), deg(155.0)) - relax * deg(20.0);
                    let b = (a - rng.range(deg(8.0), deg(25.0))).max(deg(100.0));
                    (a, bend(rng, 0.6, 20.0, 35.0), b, bend(rng, 0.6, 20.0, 35.0))
                }
                Act::Seated => (
                    rng.range(deg(10.0), deg(45.0)),
                    rng.range(deg(30.0), deg(80.0)),
                    rng.range(deg(-15.0), deg(20.0)),
                    rng.range(deg(20.0), deg(70.0)),
                ),
                Act::Walking => (
                    rng.range(deg(20.0), deg(50.0)),
                    rng.range(deg(15.0), deg(75.0)),
                    rng.range(deg(-50.0), deg(-20.0)),
                    bend(rng, 0.5, 20.0, 40.0),
                ),
                Act::KneeRaised if rng.chance(0.5) => (
                    rng.range(deg(20.0), deg(50.0)),
                    rng.range(deg(15.0), deg(75.0)),
                    rng.range(deg(-50.0), deg(-20.0)),
                    bend(rng, 0.5, 20.0, 40.0),
                ),
                _ => (
                    rng.range(deg(5.0), deg(30.0)),
                    bend(rng, 0.5, 20.0, 70.0),
                    rng.range(deg(-30.0), deg(-5.0)),
                    bend(rng, 0.5, 20.0, 60.0),
                ),
            };
            // An elbow only flexes one way: the forearm turns forward of the upper arm.
            [(fwd, fwd + fwd_bend), (back, back + back_bend)]
        }
    }
}

/// Both legs' (thigh, shin, foot) angles from straight down towards local +x. Front: leg 0 is
/// on the canvas left, its foot pointing left. Side (facing +x): leg 0 is the front leg.
fn leg_angles(view: View, act: Act, rng: &mut Rng) -> [(f64, f64, f64); 2] {
    match view {
        View::Front => {
            let raised = rng.below(2);
            let feet_down = rng.chance(0.2);
            let mut legs = [(0.0, 0.0, 0.0); 2];
            for (i, leg) in legs.iter_mut().enumerate() {
                let (thigh, shin) = if act == Act::KneeRaised && i == raised {
                    // The thigh out to the side and up, the shin hanging.
                    let thigh = rng.range(deg(55.0), deg(100.0));
                    (thigh, rng.range(deg(-5.0), deg(25.0)).max(thigh - deg(90.0)))
                } else if act == Act::KneeRaised {
                    let thigh = rng.range(deg(3.0), deg(12.0));
                    (thigh, thigh + rng.range(deg(-3.0), deg(3.0)))
                } else if rng.chance(0.75) {
                    let thigh = rng.range(deg(10.0), deg(25.0));
                    (thigh, thigh + rng.range(deg(-5.0), deg(5.0)))
                } else if rng.chance(0.5) {
                    // Bow-legged: the knee out, the shin back in, the foot still out on its side.
                    let thigh = rng.range(deg(18.0), deg(26.0));
                    (thigh, thigh - rng.range(deg(15.0), deg(25.0)))
                } else {
                    // Knock-kneed: the knee in, the shin out.
                    let thigh = rng.range(deg(8.0), deg(14.0));
                    (thigh, thigh + rng.range(deg(15.0), deg(25.0)))
                };
                let foot = if act == Act::KneeRaised && i == raised {
                    shin + rng.range(deg(70.0), deg(100.0))
                } else if feet_down {
                    // Down and out, turned off the shin by enough to see (a foot drawn straight
                    // on from the shin is no foot anyone can tell).
                    shin + rng.range(deg(25.0), deg(50.0))
                } else {
                    rng.range(deg(70.0), deg(100.0))
                };
                let side = if i == 0 { -1.0 } else { 1.0 };
                *leg = (side * thigh, side * shin, side * foot);
            }
            if act != Act::KneeRaised && rng.chance(0.5) {
                // Drawn as a mirror pair, loosely.
                let (t, s, f) = legs[0];
                let n = |rng: &mut Rng| rng.range(deg(-4.0), deg(4.0));
                legs[1] = (-t + n(rng), -s + n(rng), -f + n(rng));
            }
            legs
        }
        View::Side => {
            let (front, back) = match act {
                Act::Walking => {
                    let a = rng.range(deg(18.0), deg(35.0));
                    let b = rng.range(deg(-35.0), deg(-15.0));
                    ((a, a - rng.range(0.0, deg(15.0))), (b, b - rng.range(deg(15.0), deg(40.0))))
                }
                Act::KneeRaised => {
                    let a = rng.range(deg(55.0), deg(100.0));
                    let b = rng.range(deg(-8.0), deg(6.0));
                    (
                        (a, rng.range(deg(-10.0), deg(20.0)).max(a - deg(90.0))),
                        (b, b - rng.range(0.0, deg(5.0))),
                    )
                }
                Act::Seated => {
                    // Thighs near horizontal, shins down to the floor.
                    let a = rng.range(deg(80.0), deg(100.0));
                    let b = a - rng.range(deg(4.0), deg(12.0));
                    let shin =
                        |rng: &mut Rng, thigh: f64| rng.range(deg(-12.0), deg(15.0)).max(thigh - deg(90.0));
                    ((a, shin(rng, a)), (b, shin(rng, b)))
                }
                _ => {
                    let a = rng.range(deg(3.0), deg(15.0));
                    let b = rng.range(deg(-12.0), deg(-2.0));
                    let knee = |rng: &mut Rng| {
                        if rng.chance(0.7) {
                            rng.range(0.0, deg(6.0))
                        } else {
                            rng.range(deg(15.0), deg(30.0))
                        }
                    };
                    ((a, a - knee(rng)), (b, b - knee(rng)))
                }
            };
            // The feet point the way the figure faces, square to the shin, give or take.
            let foot = |rng: &mut Rng, shin: f64| shin + rng.range(deg(80.0), deg(105.0));
            [(front.0, front.1, foot(rng, front.1)), (back.0, back.1, foot(rng, back.1))]
        }
    }
}

/// The head and torso, for placing decorations.
struct Body {
    head_c: DVec2,
    rx: f64,
    ry: f64,
    neck: DVec2,
    hip: DVec2,
    height: f64,
    view: View,
}

impl Body {
    /// The head loop's point in direction `dir` from its centre.
    fn rim(&self, dir: DVec2) -> DVec2 {
        let r = 1.0 / ((dir.x / self.rx).powi(2) + (dir.y / self.ry).powi(2)).sqrt();
        self.head_c + dir * r
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Deco {
    Eyes,
    Mouth,
    Hair,
    Hat,
    Buttons,
}

/// The strokes of one decoration, in the figure's local frame (forward is +x).
fn decoration(kind: Deco, b: &Body, rng: &mut Rng) -> Vec<Plan> {
    let c = b.head_c;
    let (rx, ry) = (b.rx, b.ry);
    let d = 2.0 * ry;
    let side = b.view == View::Side;
    let spot = |rng: &mut Rng, at: DVec2, r: f64, circle: bool| {
        if circle {
            vec![loop_path(at, r, r, 0.0, rng)]
        } else {
            vec![dot(at, rng)]
        }
    };
    match kind {
        Deco::Eyes => {
            let y = c.y - ry * rng.range(0.05, 0.3);
            let xs = if !side {
                let w = rx * rng.range(0.28, 0.45);
                vec![c.x - w, c.x + w]
            } else if rng.chance(0.6) {
                vec![c.x + rx * rng.range(0.35, 0.6)]
            } else {
                let x1 = rx * rng.range(0.1, 0.3);
                vec![c.x + x1, c.x + x1 + rx * rng.range(0.25, 0.35)]
            };
            let circle = rng.chance(0.4);
            let r = d * rng.range(0.04, 0.07);
            xs.into_iter()
                .map(|x| {
                    let at = DVec2::new(x, y + ry * rng.range(-0.04, 0.04));
                    Plan::deco(spot(rng, at, r, circle), LinkRole::Head)
                })
                .collect()
        }
        Deco::Mouth => {
            let (mid, half) = if side {
                (
                    c + DVec2::new(rx * rng.range(0.3, 0.5), ry * rng.range(0.35, 0.5)),
                    rx * rng.range(0.1, 0.2),
                )
            } else {
                (
                    c + DVec2::new(rx * rng.range(-0.08, 0.08), ry * rng.range(0.3, 0.55)),
                    rx * rng.range(0.25, 0.45),
                )
            };
            // Mostly a smile (the middle lower), sometimes flat or a frown.
            let sag = half * rng.range(-0.2, 0.5);
            let path = (0..=12)
                .map(|k| {
                    let u = f64::from(k) / 6.0 - 1.0;
                    mid + DVec2::new(half * u, sag * (1.0 - u * u))
                })
                .collect();
            vec![Plan::deco(vec![path], LinkRole::Head).maybe_reversed(0.5, rng)]
        }
        Deco::Hair => {
            // On top of the head, a little towards the back in profile.
            let centre = if side { -rng.range(deg(10.0), deg(35.0)) } else { rng.range(deg(-8.0), deg(8.0)) };
            let spread = rng.range(deg(20.0), deg(55.0));
            if rng.chance(0.6) {
                let n = 2 + rng.below(4);
                (0..n)
                    .map(|i| {
                        let a =
                            centre + spread * (2.0 * i as f64 / (n - 1) as f64 - 1.0) + rng.range(-0.1, 0.1);
                        let dir = up(a);
                        let start = b.rim(dir) + dir * d * rng.range(0.03, 0.07);
                        let end = start
                            + DVec2::from_angle(rng.range(-0.3, 0.3)).rotate(dir) * d * rng.range(0.12, 0.3);
                        Plan::deco(lines(&[start, end], rng), LinkRole::Head).maybe_reversed(0.2, rng)
                    })
                    .collect()
            } else {
                // One zigzag along the top, just outside the loop.
                let teeth = 2 * (3 + rng.below(4));
                let (out, amp) = (rng.range(0.04, 0.08) * d, rng.range(0.06, 0.12) * d);
                let keys: Vec<DVec2> = (0..=teeth)
                    .map(|i| {
                        let a = centre + spread * (2.0 * i as f64 / teeth as f64 - 1.0);
                        let dir = up(a);
                        b.rim(dir) + dir * (out + if i % 2 == 1 { amp } else { 0.0 })
                    })
                    .collect();
                vec![Plan::deco(lines(&keys, rng), LinkRole::Head).maybe_reversed(0.5, rng)]
            }
        }
        Deco::Hat => {
            // Its base crosses the top of the loop, so that it touches the head.
            let top = c - DVec2::new(0.0, ry);
            let base = top.y + d * rng.range(0.0, 0.05);
            let x0 = top.x + d * rng.range(-0.05, 0.05);
            let tilt = DVec2::from_angle(rng.range(deg(-8.0), deg(8.0)));
            let turn = |q: DVec2| top + tilt.rotate(q - top);
            let mut corners: Vec<DVec2> = if rng.chance(0.5) {
                let w = rx * rng.range(0.55, 0.85);
                let h = d * rng.range(0.25, 0.5);
                vec![
                    DVec2::new(x0 - w, base),
                    DVec2::new(x0 + w, base),
                    DVec2::new(x0 + w, base - h),
                    DVec2::new(x0 - w, base - h),
                ]
            } else {
                let w = rx * rng.range(0.45, 0.75);
                let h = d * rng.range(0.35, 0.75);
                vec![DVec2::new(x0 - w, base), DVec2::new(x0 + w, base), DVec2::new(x0, base - h)]
            };
            corners.iter_mut().for_each(|q| *q = turn(*q));
            let k = rng.below(corners.len());
            corners.rotate_left(k);
            if rng.chance(0.5) {
                corners.reverse();
            }
            // Closing the shape: a little past or short of the first corner.
            let close = junction(corners[0], corners[0] - corners[corners.len() - 1], 0.08 * d, rng);
            corners.push(close);
            vec![Plan::deco(lines(&corners, rng), LinkRole::Head)]
        }
        Deco::Buttons => {
            let n = 1 + rng.below(3);
            let f0 = rng.range(0.3, 0.45);
            let step = rng.range(0.12, 0.2);
            let axis = b.hip - b.neck;
            let beside = if side || rng.chance(0.6) { 0.0 } else { rng.range(0.02, 0.04) * b.height };
            let beside = if rng.chance(0.5) { beside } else { -beside };
            let circle = rng.chance(0.5);
            let r = b.height * rng.range(0.01, 0.018);
            (0..n)
                .map(|i| {
                    let f = (f0 + step * i as f64).min(0.9);
                    let at = b.neck + axis * f + axis.normalize().perp() * beside;
                    Plan::deco(spot(rng, at, r, circle), LinkRole::Torso)
                })
                .collect()
        }
    }
}

/// Whether an arm from `s` through `e` to `w` stays clear of the head, above the ground, and
/// (front view, `side` ±1) out on its own side of the body.
fn arm_clear(body: &Body, s: DVec2, e: DVec2, w: DVec2, ground: f64, side: Option<f64>) -> bool {
    let inside = |p: DVec2| {
        let q = p - body.head_c;
        (q.x / body.rx).powi(2) + (q.y / body.ry).powi(2) < 1.12f64.powi(2)
    };
    let hits = (0..=20).any(|k| {
        let u = f64::from(k) / 20.0;
        (u > 0.2 && inside(s.lerp(e, u))) || inside(e.lerp(w, u))
    });
    let low = e.y.max(w.y) > ground - 0.05 * body.height;
    let crosses = side.is_some_and(|sd| sd * e.x < 0.01 * body.height || sd * w.x < 0.02 * body.height);
    !hits && !low && !crosses
}

/// A casual stick figure as people draw them, standing on the ground at canvas y `feet_y`
/// with its hip at canvas x `x`, its first stroke starting at `t0` ms. The hand draws at its
/// own speed, 250 to 700 px/s, whatever `hand.speed` says.
#[must_use]
pub fn casual_figure(rng: &mut Rng, hand: &Hand, x: f64, feet_y: f64, t0: f64) -> CasualFigure {
    let hand = Hand { speed: rng.range(250.0, 700.0), ..hand.clone() };
    let view = if rng.chance(0.5) { View::Front } else { View::Side };
    let facing_right = rng.chance(0.5);
    let act = Act::pick(view, rng);

    // How the hand groups the links into strokes.
    let paper = rng.chance(0.12);
    let arms_mode = match (paper, view) {
        (true, _) => Arms::Paper,
        (false, View::Front) => weighted(&[(Arms::Two, 0.55), (Arms::Across, 0.45)], rng),
        (false, View::Side) => weighted(&[(Arms::Two, 0.4), (Arms::Across, 0.25), (Arms::One, 0.35)], rng),
    };
    let torso_leg = !paper && rng.chance(0.25);
    // One leg only where the pose reads without the other.
    let one_leg_ok = view == View::Side && !matches!(act, Act::Walking | Act::KneeRaised);
    let legs_mode = if paper {
        Legs::Paper
    } else if torso_leg {
        if one_leg_ok && rng.chance(0.4) {
            Legs::One
        } else {
            Legs::Two
        }
    } else if one_leg_ok {
        weighted(&[(Legs::Two, 0.4), (Legs::InvertedV, 0.25), (Legs::One, 0.35)], rng)
    } else {
        weighted(&[(Legs::Two, 0.55), (Legs::InvertedV, 0.45)], rng)
    };
    let feet = if paper {
        weighted(&[(Feet::None, 0.5), (Feet::Separate, 0.5)], rng)
    } else {
        weighted(&[(Feet::None, 0.5), (Feet::InLeg, 0.3), (Feet::Separate, 0.2)], rng)
    };

    // Sizes: the whole height, the head's share of it, how far junctions may miss.
    let height = rng.range(125.0, 315.0);
    let head_d = height * rng.range(0.165, 0.335);
    let reach = 0.04 * height;
    // The head's bottom above the torso's top end: touching, a gap, or the torso poking in.
    let neck_gap = height
        * match rng.below(3) {
            0 => rng.range(0.0, 0.04),
            1 => rng.range(-0.008, 0.008),
            _ => -rng.range(0.0, 0.03),
        };

    // Proportions in torso lengths.
    let upper_arm = rng.range(0.45, 0.72);
    let lower_arm = upper_arm * rng.range(0.85, 1.15);
    let upper_leg = rng.range(0.45, 1.05);
    let lower_leg = upper_leg * rng.range(0.85, 1.15);
    let foot_len = (upper_leg + lower_leg) * rng.range(0.18, 0.3);
    let lean = match (view, act) {
        (View::Front, _) => rng.range(deg(-3.0), deg(3.0)),
        (View::Side, Act::Walking) => rng.range(deg(2.0), deg(10.0)),
        (View::Side, Act::Seated) => rng.range(deg(-8.0), deg(4.0)),
        (View::Side, _) => rng.range(deg(-5.0), deg(6.0)),
    };
    let leg_dirs = leg_angles(view, act, rng);
    let drawn_legs: Vec<usize> = if legs_mode == Legs::One { vec![rng.below(2)] } else { vec![0, 1] };
    let leg_at = |i: usize| {
        let (thigh, shin, foot) = leg_dirs[i];
        let knee = down(thigh) * upper_leg;
        let ankle = knee + down(shin) * lower_leg;
        (knee, ankle, ankle + down(foot) * foot_len)
    };
    let neck_unit = up(lean);
    let lowest_unit = drawn_legs
        .iter()
        .map(|&i| {
            let (knee, ankle, toe) = leg_at(i);
            let y = knee.y.max(ankle.y);
            if feet == Feet::None {
                y
            } else {
                y.max(toe.y)
            }
        })
        .fold(f64::NEG_INFINITY, f64::max);
    // px per torso length, so that head top to lowest ink comes to `height`.
    let scale = (height - head_d - neck_gap) / (lowest_unit - neck_unit.y);

    // Everything from here on is in px, hip at the origin, y down, forward +x.
    let hip = DVec2::ZERO;
    let neck = neck_unit * scale;
    let legs: Vec<(DVec2, DVec2, DVec2)> = (0..2)
        .map(|i| {
            let (k, a, t) = leg_at(i);
            (k * scale, a * scale, t * scale)
        })
        .collect();
    let ground = lowest_unit * scale;
    let head_tilt = match view {
        View::Front => rng.range(deg(-4.0), deg(4.0)),
        View::Side => lean + rng.range(deg(-6.0), deg(6.0)),
    };
    let ry = head_d / 2.0;
    let rx = ry
        * if rng.chance(0.5) {
            rng.range(0.95, 1.05)
        } else if rng.chance(0.5) {
            rng.range(0.75, 0.92)
        } else {
            rng.range(1.08, 1.25)
        };
    let body = Body { head_c: neck + up(head_tilt) * (neck_gap + ry), rx, ry, neck, hip, height, view };

    // The arms hang from the torso a little below the neck, and below the head even when the
    // torso pokes into it.
    let min_f = ((-neck_gap).max(0.0) + 0.02 * height) / scale;
    let f_base = rng.range(0.06, 0.22).max(min_f);
    let mut arm_f = if view == View::Front && matches!(arms_mode, Arms::Two | Arms::Paper) {
        [(f_base + rng.range(-0.03, 0.03)).max(min_f), (f_base + rng.range(-0.03, 0.03)).max(min_f)]
    } else {
        [f_base; 2]
    };
    let drawn_arms: Vec<usize> = if arms_mode == Arms::One { vec![rng.below(2)] } else { vec![0, 1] };
    let arm_at = |dirs: &[(f64, f64); 2], f: &[f64; 2], i: usize| {
        let s = neck + (hip - neck) * f[i];
        let e = s + down(dirs[i].0) * upper_arm * scale;
        (s, e, e + down(dirs[i].1) * lower_arm * scale)
    };
    let side_of = |i: usize| (view == View::Front).then_some(if i == 0 { -1.0 } else { 1.0 });
    let clear = |dirs: &[(f64, f64); 2], f: &[f64; 2]| {
        drawn_arms.iter().all(|&i| {
            let (s, e, w) = arm_at(dirs, f, i);
            arm_clear(&body, s, e, w, ground, side_of(i))
        })
    };
    // Resample until the arms clear the head, lowering raised arms and the shoulders bit by
    // bit when the head is big.
    let tries = 60;
    let mut arm_dirs = arm_angles(view, act, 0.0, rng);
    for k in 0..tries {
        if clear(&arm_dirs, &arm_f) {
            break;
        }
        let relax = f64::from(k) / f64::from(tries);
        if k >= 20 {
            arm_f = arm_f.map(|f| (f + 0.005).min(0.3));
        }
        arm_dirs = arm_angles(view, act, relax, rng);
    }
    if !clear(&arm_dirs, &arm_f) {
        // Rare: no sample cleared the head. Straight out sideways, or hanging forward, clears it.
        arm_dirs = match view {
            View::Front => [(deg(-90.0), deg(-90.0)), (deg(90.0), deg(90.0))],
            View::Side => [(deg(25.0), deg(50.0)), (deg(-20.0), deg(10.0))],
        };
    }
    let arms: Vec<(DVec2, DVec2, DVec2)> = (0..2).map(|i| arm_at(&arm_dirs, &arm_f, i)).collect();

    // The strokes, each from its canonical end (shoulder, hip, neck), reversed at random later.
    let mut grouping: Vec<&'static str> = Vec::new();
    let mut bends: Vec<f64> = Vec::new();
    let head = Plan::new(vec![loop_path(body.head_c, rx, ry, head_tilt, rng)], LinkRole::Head);
    let torso_leg_i = drawn_legs[rng.below(drawn_legs.len())];
    let with_toe = |keys: &mut Vec<DVec2>, i: usize| {
        if feet == Feet::InLeg {
            keys.push(legs[i].2);
        }
    };
    let torso = if torso_leg {
        let (knee, ankle, _) = legs[torso_leg_i];
        let mut keys = vec![neck, hip, knee, ankle];
        with_toe(&mut keys, torso_leg_i);
        bends.push((leg_dirs[torso_leg_i].0 - leg_dirs[torso_leg_i].1).abs());
        Plan::new(lines(&keys, rng), LinkRole::Torso).maybe_reversed(0.2, rng)
    } else {
        Plan::new(lines(&[neck, hip], rng), LinkRole::Torso).maybe_reversed(0.2, rng)
    };

    // Arms, as chunks of strokes drawn together.
    let mut arm_chunks: Vec<Vec<Plan>> = Vec::new();
    match arms_mode {
        Arms::Across => {
            let ((s, e0, w0), (_, e1, w1)) = (arms[0], arms[1]);
            arm_chunks.push(vec![
                Plan::new(lines(&[w0, e0, s, e1, w1], rng), LinkRole::UpperArm).maybe_reversed(0.5, rng)
            ]);
            bends.extend(arm_dirs.iter().map(|d| (d.1 - d.0).abs()));
        }
        Arms::Paper => {
            for &i in &drawn_arms {
                let (s, e, w) = arms[i];
                let upper = Plan::new(lines(&[junction(s, s - e, reach, rng), e], rng), LinkRole::UpperArm);
                let lower = Plan::new(lines(&[junction(e, e - w, reach, rng), w], rng), LinkRole::LowerArm);
                let mut chunk = vec![upper.maybe_reversed(0.3, rng), lower.maybe_reversed(0.3, rng)];
                if rng.chance(0.2) {
                    chunk.reverse();
                }
                arm_chunks.push(chunk);
            }
        }
        Arms::Two | Arms::One => {
            for &i in &drawn_arms {
                let (s, e, w) = arms[i];
                let keys = [junction(s, s - e, reach, rng), e, w];
                arm_chunks
                    .push(vec![Plan::new(lines(&keys, rng), LinkRole::UpperArm).maybe_reversed(0.4, rng)]);
                bends.push((arm_dirs[i].1 - arm_dirs[i].0).abs());
            }
        }
    }
    rng.shuffle(&mut arm_chunks);

    // Legs likewise; a separate foot goes right after its leg, or is added at the very end.
    let mut leg_chunks: Vec<Vec<Plan>> = Vec::new();
    let mut late: Vec<Plan> = Vec::new();
    let foot_plan = |i: usize, rng: &mut Rng| {
        let (_, ankle, toe) = legs[i];
        Plan::new(lines(&[junction(ankle, ankle - toe, reach, rng), toe], rng), LinkRole::Foot)
            .maybe_reversed(0.25, rng)
    };
    let mut separate_feet = |chunk: &mut Vec<Plan>, legs_here: &[usize], rng: &mut Rng| {
        if feet == Feet::Separate {
            for &i in legs_here {
                let foot = foot_plan(i, rng);
                if rng.chance(0.7) {
                    chunk.push(foot);
                } else {
                    late.push(foot);
                }
            }
        }
    };
    match legs_mode {
        Legs::InvertedV => {
            let apex = hip + (neck - hip).normalize() * reach * tri(rng);
            let mut keys = Vec::new();
            if feet == Feet::InLeg {
                keys.push(legs[0].2);
            }
            keys.extend([legs[0].1, legs[0].0, apex, legs[1].0, legs[1].1]);
            with_toe(&mut keys, 1);
            let mut chunk = vec![Plan::new(lines(&keys, rng), LinkRole::UpperLeg).maybe_reversed(0.5, rng)];
            separate_feet(&mut chunk, &[0, 1], rng);
            leg_chunks.push(chunk);
            bends.extend(leg_dirs.iter().map(|d| (d.0 - d.1).abs()));
        }
        Legs::Paper => {
            for &i in &drawn_legs {
                let (knee, ankle, _) = legs[i];
                let upper =
                    Plan::new(lines(&[junction(hip, hip - knee, reach, rng), knee], rng), LinkRole::UpperLeg);
                let lower = Plan::new(
                    lines(&[junction(knee, knee - ankle, reach, rng), ankle], rng),
                    LinkRole::LowerLeg,
                );
                let mut chunk = vec![upper.maybe_reversed(0.3, rng), lower.maybe_reversed(0.3, rng)];
                if rng.chance(0.2) {
                    chunk.reverse();
                }
                separate_feet(&mut chunk, &[i], rng);
                leg_chunks.push(chunk);
            }
        }
        Legs::Two | Legs::One => {
            for &i in &drawn_legs {
                let mut chunk = Vec::new();
                if !(torso_leg && i == torso_leg_i) {
                    let (knee, ankle, _) = legs[i];
                    let mut keys = vec![junction(hip, hip - knee, reach, rng), knee, ankle];
                    with_toe(&mut keys, i);
                    chunk.push(Plan::new(lines(&keys, rng), LinkRole::UpperLeg).maybe_reversed(0.3, rng));
                    bends.push((leg_dirs[i].0 - leg_dirs[i].1).abs());
                }
                separate_feet(&mut chunk, &[i], rng);
                if !chunk.is_empty() {
                    leg_chunks.push(chunk);
                }
            }
        }
    }
    rng.shuffle(&mut leg_chunks);

    // Drawing order: mostly head, torso, arms, legs, but people vary.
    let mut limbs: Vec<Plan> = if rng.chance(0.65) {
        arm_chunks.into_iter().chain(leg_chunks).flatten().collect()
    } else {
        leg_chunks.into_iter().chain(arm_chunks).flatten().collect()
    };
    if paper && rng.chance(0.25) {
        rng.shuffle(&mut limbs);
    }
    limbs.extend(late);
    let mut plans: Vec<Plan> = match weighted(&[(0, 0.72), (1, 0.16), (2, 0.12)], rng) {
        0 => [head, torso].into_iter().chain(limbs).collect(),
        1 => [torso, head].into_iter().chain(limbs).collect(),
        _ => std::iter::once(torso).chain(limbs).chain(std::iter::once(head)).collect(),
    };

    // Decorations: none to three kinds, often drawn right after the head, sometimes last.
    let n_deco = weighted(&[(0, 0.35), (1, 0.3), (2, 0.2), (3, 0.15)], rng);
    let mut kinds = [Deco::Eyes, Deco::Mouth, Deco::Hair, Deco::Hat, Deco::Buttons];
    rng.shuffle(&mut kinds);
    let mut chosen: Vec<Deco> = Vec::new();
    for k in kinds {
        // Hair and a hat would fight over the top of the head.
        let clash = |a: Deco, b: Deco| matches!((a, b), (Deco::Hair, Deco::Hat) | (Deco::Hat, Deco::Hair));
        if chosen.len() < n_deco && !chosen.iter().any(|&c| clash(c, k)) {
            chosen.push(k);
        }
    }
    let head_at = plans.iter().position(|p| p.role == Some(LinkRole::Head)).unwrap_or(0);
    let mut after_head = head_at + 1;
    for kind in chosen {
        let strokes = decoration(kind, &body, rng);
        let n = strokes.len();
        let at = match weighted(&[(0, 0.45), (1, 0.35), (2, 0.2)], rng) {
            0 => after_head,
            1 => plans.len(),
            _ => head_at + 1 + rng.below(plans.len() - head_at),
        };
        if at <= after_head {
            after_head += n;
        }
        plans.splice(at..at, strokes);
    }

    // Place on the canvas: mirrored when it faces left, its lowest ink on the ground.
    let mirror = if view == View::Side && !facing_right { -1.0 } else { 1.0 };
    let lowest_planned = plans
        .iter()
        .filter(|p| !p.deco)
        .flat_map(|p| p.parts.iter().flatten().map(|q| q.y))
        .fold(f64::NEG_INFINITY, f64::max);
    let shift = DVec2::new(x, feet_y - lowest_planned);
    let place = |q: DVec2| DVec2::new(q.x * mirror, q.y) + shift;
    for plan in &mut plans {
        plan.map(place);
    }
    let head_index = plans.iter().position(|p| !p.deco && p.role == Some(LinkRole::Head)).unwrap_or(0);
    let decorations: Vec<usize> = (0..plans.len()).filter(|&i| plans[i].deco).collect();
    let width = rng.range(2.0, 3.0);
    let strokes = draw_all(&hand, plans, t0, width, rng);

    // Grouping tags.
    if paper {
        grouping.push("paper-links");
    } else {
        grouping.push(if torso_leg { "torso-and-leg" } else { "torso-separate" });
        grouping.push(match arms_mode {
            Arms::Across => "arms-one-stroke",
            Arms::One => "one-arm",
            _ => "arms-two-strokes",
        });
        match legs_mode {
            Legs::InvertedV => grouping.push("legs-inverted-v"),
            Legs::One => grouping.push("one-leg"),
            Legs::Two if !torso_leg => grouping.push("legs-two-strokes"),
            _ => {}
        }
        if bends.iter().any(|&b| b >= deg(20.0)) {
            grouping.push("limb-one-bent-line");
        }
        if bends.iter().any(|&b| b < deg(10.0)) {
            grouping.push("limb-straight");
        }
    }
    match feet {
        Feet::None => grouping.push("no-feet"),
        Feet::InLeg => grouping.extend(["feet-drawn", "feet-in-leg-stroke"]),
        Feet::Separate => grouping.extend(["feet-drawn", "feet-separate"]),
    }

    // The truth, limbs in order of their free end's canvas x.
    let mut arm_truth: Vec<(DVec2, DVec2, DVec2)> =
        drawn_arms.iter().map(|&i| (place(arms[i].0), place(arms[i].1), place(arms[i].2))).collect();
    arm_truth.sort_by(|a, b| a.2.x.total_cmp(&b.2.x));
    let mut leg_truth: Vec<(DVec2, DVec2, Option<DVec2>)> = drawn_legs
        .iter()
        .map(|&i| (place(legs[i].0), place(legs[i].1), (feet != Feet::None).then(|| place(legs[i].2))))
        .collect();
    leg_truth.sort_by(|a, b| a.1.x.total_cmp(&b.1.x));
    let lowest_y =
        strokes.iter().flat_map(|s| s.samples.iter().map(|q| q.0.y)).fold(f64::NEG_INFINITY, f64::max);
    let head_top = strokes[head_index].samples.iter().map(|q| q.0.y).fold(f64::INFINITY, f64::min);
    let truth = CasualTruth {
        head: head_index,
        decorations,
        neck: place(neck),
        hip: place(hip),
        shoulders: arm_truth.iter().map(|a| a.0).collect(),
        elbows: arm_truth.iter().map(|a| a.1).collect(),
        wrists: arm_truth.iter().map(|a| a.2).collect(),
        knees: leg_truth.iter().map(|l| l.0).collect(),
        ankles: leg_truth.iter().map(|l| l.1).collect(),
        toes: leg_truth.iter().map(|l| l.2).collect(),
        height: lowest_y - head_top,
        lowest_y,
        view,
        facing_right: (view == View::Side).then_some(facing_right),
        grouping,
        pose: act.name(),
    };
    CasualFigure { strokes, truth }
}

/// A casual figure standing on the ground at canvas y 600 with a random motion doodle of 3 to
/// 5 actions drawn after it, beside it (a doodle that travels back starts further on), as a
/// sketch with its layers (the figure's strokes `skeleton`, its decorations `annotation`, the
/// doodle `motion`), and the figure's truth.
pub fn casual_sketch(rng: &mut Rng) -> (GenSketch, CasualTruth) {
    let hand = Hand { speed: rng.range(250.0, 700.0), ..Hand::default() };
    let ground = 600.0;
    let fig = casual_figure(rng, &hand, 400.0, ground, 0.0);
    let mut strokes = fig.strokes;
    let t = strokes.iter().flat_map(|s| s.samples.last()).map(|p| p.1).fold(0.0, f64::max) + 600.0;
    let spec = DoodleSpec {
        start_x: 400.0 + 0.6 * fig.truth.height,
        ground_y: ground,
        leg: 0.45 * fig.truth.height,
        slowness: 1.0,
        overshoot: rng.chance(0.3),
        variety: false,
    };
    let script = random_script(3 + rng.below(3), rng);
    let d = doodle(&script, &spec, &hand, rng);
    let right = strokes.iter().flat_map(|s| &s.samples).map(|p| p.0.x).fold(f64::NEG_INFINITY, f64::max);
    let left = d.samples.iter().map(|p| p.0.x).fold(f64::INFINITY, f64::min);
    let shift = (right + rng.range(0.1, 0.5) * fig.truth.height - left).max(0.0);
    strokes.push(GenStroke {
        samples: d.samples.into_iter().map(|(p, dt)| (p + DVec2::new(shift, 0.0), dt + t)).collect(),
        layer: Layer::Motion,
        link: None,
        color: "#cc0000",
        width: 1.5,
    });
    (GenSketch { canvas: DVec2::new(1600.0, 800.0), ground_y: None, strokes }, fig.truth)
}

/// A letter-like shape in a box one unit tall (0 the top of a tall letter, 1 the baseline):
/// its key points, whether it is drawn round, and its width.
fn glyph(i: usize) -> (Vec<DVec2>, bool, f64) {
    let v = |pts: &[(f64, f64)]| pts.iter().map(|&(x, y)| DVec2::new(x, y)).collect::<Vec<_>>();
    match i {
        // o
        0 => (
            (0..=12)
                .map(|k| DVec2::new(0.25, 0.7) + DVec2::from_angle(-1.8 - k as f64 * 0.55) * 0.27)
                .collect(),
            true,
            0.5,
        ),
        // e
        1 => (
            v(&[
                (0.05, 0.72),
                (0.45, 0.68),
                (0.42, 0.48),
                (0.25, 0.42),
                (0.05, 0.6),
                (0.08, 0.9),
                (0.3, 1.0),
                (0.5, 0.9),
            ]),
            true,
            0.5,
        ),
        // l
        2 => (
            v(&[
                (0.0, 1.0),
                (0.22, 0.55),
                (0.32, 0.12),
                (0.24, 0.0),
                (0.12, 0.14),
                (0.14, 0.6),
                (0.2, 0.95),
                (0.38, 1.0),
            ]),
            true,
            0.38,
        ),
        // n
        3 => {
            (v(&[(0.0, 0.42), (0.02, 1.0), (0.06, 0.6), (0.25, 0.42), (0.44, 0.55), (0.47, 1.0)]), true, 0.5)
        }
        // m
        4 => (
            v(&[
                (0.0, 0.42),
                (0.0, 1.0),
                (0.05, 0.6),
                (0.2, 0.42),
                (0.33, 0.6),
                (0.35, 1.0),
                (0.4, 0.6),
                (0.55, 0.42),
                (0.68, 0.6),
                (0.7, 1.0),
            ]),
            true,
            0.7,
        ),
        // u
        5 => {
            (v(&[(0.0, 0.42), (0.02, 0.85), (0.2, 1.0), (0.42, 0.85), (0.45, 0.42), (0.46, 1.0)]), true, 0.48)
        }
        // v
        6 => (v(&[(0.0, 0.42), (0.24, 1.0), (0.48, 0.42)]), false, 0.48),
        // w
        7 => (v(&[(0.0, 0.42), (0.17, 1.0), (0.34, 0.6), (0.51, 1.0), (0.68, 0.42)]), false, 0.68),
        // z
        8 => (v(&[(0.0, 0.42), (0.45, 0.42), (0.0, 1.0), (0.48, 1.0)]), false, 0.48),
        // s
        9 => (
            v(&[
                (0.42, 0.48),
                (0.22, 0.42),
                (0.04, 0.52),
                (0.12, 0.68),
                (0.38, 0.78),
                (0.42, 0.92),
                (0.22, 1.0),
                (0.0, 0.94),
            ]),
            true,
            0.45,
        ),
        // h
        10 => (v(&[(0.0, 0.0), (0.0, 1.0), (0.05, 0.6), (0.25, 0.42), (0.44, 0.55), (0.47, 1.0)]), true, 0.5),
        // a
        _ => (
            v(&[
                (0.44, 0.52),
                (0.25, 0.42),
                (0.04, 0.58),
                (0.04, 0.9),
                (0.24, 1.0),
                (0.44, 0.8),
                (0.46, 0.42),
                (0.46, 0.95),
                (0.54, 1.0),
            ]),
            true,
            0.55,
        ),
    }
}

/// Strokes that are clearly not a stick figure, about `size` px tall and centred at `centre`,
/// the first starting at `t0` ms; all on layer Skeleton with no link, as an unsorted sketch
/// would have them.
#[must_use]
pub fn not_figure(
    rng: &mut Rng,
    hand: &Hand,
    kind: NotFigure,
    centre: DVec2,
    size: f64,
    t0: f64,
) -> Vec<GenStroke> {
    let hand = Hand { speed: rng.range(250.0, 700.0), ..hand.clone() };
    let strokes: Vec<Vec<Vec<DVec2>>> = match kind {
        NotFigure::Text => {
            let n = 3 + rng.below(4);
            let shapes: Vec<(Vec<DVec2>, bool, f64)> = (0..n).map(|_| glyph(rng.below(12))).collect();
            let gap = 0.15;
            let total: f64 = shapes.iter().map(|g| g.2 + gap).sum::<f64>() - gap;
            let slant = rng.range(0.0, 0.25);
            let mut pen_x = -total / 2.0;
            shapes
                .into_iter()
                .map(|(keys, round, w)| {
                    let grow = rng.range(0.9, 1.1);
                    let lift = rng.range(-0.03, 0.03);
                    let keys: Vec<DVec2> = keys
                        .iter()
                        .map(|k| {
                            let (gx, gy) = (k.x * grow, (k.y - 1.0) * grow + 1.0 + lift);
                            // The row is centred on its middle height, and leans like handwriting.
                            centre + DVec2::new(pen_x + gx + slant * (1.0 - gy), gy - 0.5) * size
                        })
                        .collect();
                    pen_x += w + gap;
                    if round {
                        vec![smooth(&keys, 8)]
                    } else {
                        lines(&keys, rng)
                    }
                })
                .collect()
        }
        NotFigure::Scribble => {
            let n = 1 + rng.below(2);
            (0..n)
                .map(|_| {
                    let path: Vec<DVec2> = if rng.chance(0.5) {
                        // A tangle: a sum of sines in x and y at unrelated frequencies.
                        let waves: Vec<(f64, f64, f64, f64)> = (0..3)
                            .map(|_| {
                                (
                                    rng.range(0.5, 1.0),
                                    rng.range(0.7, 3.3),
                                    rng.range(0.0, TAU),
                                    rng.range(0.0, TAU),
                                )
                            })
                            .collect();
                        let span = rng.range(2.0, 4.0) * TAU;
                        let raw: Vec<DVec2> = (0..=500)
                            .map(|k| {
                                let t = span * f64::from(k) / 500.0;
                                waves.iter().fold(DVec2::ZERO, |acc, &(a, w, px, py)| {
                                    acc + a * DVec2::new((w * t + px).sin(), (w * 1.3 * t + py).cos())
                                })
                            })
                            .collect();
                        let (lo, hi) = raw
                            .iter()
                            .fold((DVec2::splat(f64::MAX), DVec2::splat(f64::MIN)), |(lo, hi), &p| {
                                (lo.min(p), hi.max(p))
                            });
                        let fit = size / (hi - lo).max_element().max(1e-9);
                        let mid = (lo + hi) / 2.0;
                        raw.into_iter().map(|p| centre + (p - mid) * fit).collect()
                    } else {
                        // A coil running across: loop after loop, wandering up and down.
                        let loops = rng.range(5.0, 10.0);
                        let (w, r) = (size * rng.range(1.0, 1.8), size * rng.range(0.25, 0.45));
                        let wander = rng.range(0.0, TAU);
                        (0..=400)
                            .map(|k| {
                                let u = f64::from(k) / 400.0;
                                let th = u * loops * TAU;
                                centre
                                    + DVec2::new(
                                        -w / 2.0 + w * u + r * th.cos(),
                                        r * 1.2 * th.sin() + size * 0.12 * (u * 5.0 + wander).sin(),
                                    )
                            })
                            .collect()
                    };
                    vec![path]
                })
                .collect()
        }
        NotFigure::Box => {
            let half = DVec2::new(size * rng.range(0.35, 0.75), size / 2.0);
            let turn = DVec2::from_angle(rng.range(deg(-5.0), deg(5.0)));
            let mut corners: Vec<DVec2> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(sx, sy)| centre + turn.rotate(half * DVec2::new(sx, sy)))
                .collect();
            let k = rng.below(4);
            corners.rotate_left(k);
            if rng.chance(0.5) {
                corners.reverse();
            }
            let reach = 0.04 * size;
            if rng.chance(0.5) {
                let close = junction(corners[0], corners[0] - corners[3], reach, rng);
                corners.push(close);
                vec![lines(&corners, rng)]
            } else {
                (0..4)
                    .map(|i| {
                        let (a, b) = (corners[i], corners[(i + 1) % 4]);
                        lines(&[junction(a, a - b, reach, rng), junction(b, b - a, reach, rng)], rng)
                    })
                    .collect()
            }
        }
        NotFigure::FaceOnly => {
            let ry = size / 2.0;
            let rx = ry * rng.range(0.8, 1.15);
            let body = Body {
                head_c: centre,
                rx,
                ry,
                neck: centre + DVec2::new(0.0, ry),
                hip: centre + DVec2::new(0.0, 2.0 * ry),
                height: size,
                view: View::Front,
            };
            let mut out = vec![vec![loop_path(centre, rx, ry, rng.range(-0.1, 0.1), rng)]];
            out.extend(decoration(Deco::Eyes, &body, rng).into_iter().map(|p| p.parts));
            out.extend(decoration(Deco::Mouth, &body, rng).into_iter().map(|p| p.parts));
            out
        }
    };
    let plans = strokes.into_iter().map(|parts| Plan { parts, role: None, deco: false }).collect();
    draw_all(&hand, plans, t0, rng.range(2.0, 3.0), rng)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TAGS: [&str; 14] = [
        "paper-links",
        "torso-separate",
        "torso-and-leg",
        "arms-two-strokes",
        "arms-one-stroke",
        "one-arm",
        "legs-two-strokes",
        "legs-inverted-v",
        "one-leg",
        "limb-one-bent-line",
        "limb-straight",
        "no-feet",
        "feet-in-leg-stroke",
        "feet-separate",
    ];

    fn vertical_extent(s: &GenStroke) -> f64 {
        let ys = s.samples.iter().map(|q| q.0.y);
        ys.clone().fold(f64::NEG_INFINITY, f64::max) - ys.fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn casual_figures_are_well_formed_and_varied() {
        let hand = Hand::default();
        let n = 500;
        let mut tags = std::collections::HashMap::new();
        let mut front = 0;
        for seed in 0..n {
            let mut rng = Rng::new(seed);
            let fig = casual_figure(&mut rng, &hand, 400.0, 500.0, 1000.0);
            let t = &fig.truth;
            let skeleton = fig.strokes.iter().filter(|s| s.layer == Layer::Skeleton).count();
            assert!((3..=12).contains(&skeleton), "seed {seed}: {skeleton} figure strokes");
            let mut last = f64::NEG_INFINITY;
            for s in &fig.strokes {
                assert!(s.samples.len() >= 2, "seed {seed}");
                for &(p, time) in &s.samples {
                    assert!(p.is_finite() && time.is_finite(), "seed {seed}");
                    assert!(time >= last, "seed {seed}: time goes back");
                    last = time;
                }
            }
            assert!(last > 1000.0);
            assert_eq!(fig.strokes[t.head].layer, Layer::Skeleton, "seed {seed}");
            for &d in &t.decorations {
                assert_eq!(fig.strokes[d].layer, Layer::Annotation, "seed {seed}");
            }
            let decorations = fig.strokes.iter().filter(|s| s.layer == Layer::Annotation).count();
            assert_eq!(decorations, t.decorations.len(), "seed {seed}");
            assert!((117.0..=323.0).contains(&t.height), "seed {seed}: height {}", t.height);
            let ratio = vertical_extent(&fig.strokes[t.head]) / t.height;
            assert!((0.14..=0.36).contains(&ratio), "seed {seed}: head {ratio}");
            assert!((t.lowest_y - 500.0).abs() < 4.0, "seed {seed}: lowest {}", t.lowest_y);
            assert_eq!(t.shoulders.len(), t.wrists.len());
            assert_eq!(t.elbows.len(), t.wrists.len());
            assert_eq!(t.knees.len(), t.ankles.len());
            assert_eq!(t.toes.len(), t.ankles.len());
            assert!(!t.wrists.is_empty() && !t.ankles.is_empty());
            assert_eq!(t.facing_right.is_some(), t.view == View::Side);
            if t.pose == "arms-up" {
                for (w, s) in t.wrists.iter().zip(&t.shoulders) {
                    assert!(w.y < s.y, "seed {seed}: arms-up with a hand below its shoulder");
                }
            }
            if t.view == View::Front {
                front += 1;
                assert_eq!(t.wrists.len(), 2, "seed {seed}");
                assert_eq!(t.ankles.len(), 2, "seed {seed}");
            }
            for tag in &t.grouping {
                *tags.entry(*tag).or_insert(0usize) += 1;
            }
        }
        for tag in TAGS {
            let share = tags.get(tag).copied().unwrap_or(0) as f64 / n as f64;
            assert!(share >= 0.05, "{tag}: {share}");
        }
        let front = f64::from(front) / n as f64;
        assert!((0.3..=0.7).contains(&front), "front views {front}");
    }

    #[test]
    fn not_figures_are_well_formed() {
        let hand = Hand::default();
        for seed in 0..100 {
            let mut rng = Rng::new(seed);
            for kind in [NotFigure::Text, NotFigure::Scribble, NotFigure::Box, NotFigure::FaceOnly] {
                let strokes = not_figure(&mut rng, &hand, kind, DVec2::new(300.0, 300.0), 120.0, 0.0);
                assert!(!strokes.is_empty());
                let mut last = f64::NEG_INFINITY;
                for s in &strokes {
                    assert_eq!(s.layer, Layer::Skeleton);
                    for &(p, time) in &s.samples {
                        assert!(p.is_finite() && time >= last);
                        assert!(p.distance(DVec2::new(300.0, 300.0)) < 300.0, "{kind:?}");
                        last = time;
                    }
                }
            }
        }
    }
}
