//! Planning: each doodle segment becomes stages with keyed poses and phases that place the
//! body — on the ground (feet planted or swinging) or in the air (a flight, turning for flips).

mod flip;

use super::keyframes::{Ch, Family, Keyframes, Movement, Stage, StagePose};
use super::phase::{FootPath, Geometry, Key, Phase, MIN_KEY_GAP_MS};
use crate::doodle::{Direction, Doodle, Kind, Segment, Style};
use glam::DVec2;

/// How close (a share of the segment) the apex may come to a flight's start or end.
const APEX_MARGIN: f64 = 0.2;

/// What planning makes of a doodle: keys, body phases and stage boundaries in time order.
pub(super) struct Plan {
    pub keys: Vec<Key>,
    pub phases: Vec<Phase>,
    pub stages: Vec<f64>,
    /// Each segment with the times it was given.
    pub spans: Vec<(Segment, f64, f64)>,
    /// Clip start and end, ms.
    pub span: (f64, f64),
    /// The flips drawn quicker than a body can turn them: segment index, the time drawn and
    /// the time given (ms). Everything after such a flip comes the difference later.
    pub slowed: Vec<(usize, f64, f64)>,
    /// The steps drawn longer than a stride: segment index and how far from the standing foot
    /// the drawn landing was (leg lengths). Each is cut to [`MAX_STRIDE`].
    pub shortened: Vec<(usize, f64)>,
}

/// Plans `doodle` (whose first point is at canvas x `start_x`) for a body of geometry `geo`.
pub(super) fn plan(kf: &Keyframes, geo: Geometry, doodle: &Doodle, start_x: f64) -> Plan {
    let mut planner = Planner {
        kf,
        geo,
        keys: Vec::new(),
        phases: Vec::new(),
        stages: Vec::new(),
        feet: [0.0, 0.0],
        trailing: 0,
        after_step: false,
        last_strike: (f64::NEG_INFINITY, 0.0),
    };
    let segs = &doodle.segments;
    let t_start = segs.first().map_or(0.0, |s| s.start_ms);
    // The clip starts standing in the reference pose, as drawn.
    let reference = StagePose { height: 0.0, crouch_per_leg: 0.0, angles: [0.0; 16] };
    planner.key(t_start, reference, None, 0.0);
    let mut spans = Vec::new();
    let mut cursor = t_start;
    // How much later than drawn the segments come, after flips given the time they need.
    let mut delay = 0.0;
    let mut slowed = Vec::new();
    let mut shortened = Vec::new();
    for (index, s) in segs.iter().enumerate() {
        let start = s.start_ms + delay;
        let (t0, mut t1) = (start.max(cursor), (s.end_ms + delay).max(start.max(cursor)));
        if t0 > cursor {
            // A gap between segments: stand where we are.
            planner.ground(cursor, t0);
        }
        let to_x = |p: Option<DVec2>| p.map_or(0.0, |p| p.x - start_x);
        let ground_h = |p: Option<DVec2>| p.map_or(0.0, |p| doodle.params.ground_y - p.y);
        let mut apex = None;
        match s.kind {
            Kind::Stand => planner.stand(t0, t1),
            Kind::Step => {
                let backward = s.direction == Direction::Backward;
                // No farther from the standing foot than legs can stride: a step drawn
                // longer (after a gap the doodle drags along the ground) is cut to a stride.
                let stance_x = planner.feet[1 - planner.trailing];
                let wanted = to_x(s.landing) - stance_x;
                let stride = MAX_STRIDE * geo.leg;
                if wanted.abs() > stride {
                    shortened.push((index, wanted.abs() / geo.leg.max(1e-9)));
                }
                let landing = stance_x + wanted.clamp(-stride, stride);
                planner.step(t0, t1, landing, ground_h(s.peak), s.style, backward);
            }
            // A stomp in place is one foot's: the trailing foot lifts and stamps down beside
            // the other, from where the feet are (never both feet hopping, or dragged).
            Kind::StompInPlace => {
                let beside = planner.feet[1 - planner.trailing];
                planner.step(t0, t1, beside, ground_h(s.peak), Style::Stomp, false);
            }
            _ => {
                // The apex inside the flight: a doodle that ends in the air (its peak its last
                // point) still comes down.
                let margin = APEX_MARGIN * (t1 - t0);
                let mut tp = s.peak_ms.map_or((t0 + t1) / 2.0, |t| t + delay).clamp(t0 + margin, t1 - margin);
                // A flip drawn quicker than a body turns, even tucked tight, takes the time it
                // needs; what follows comes later.
                if let Some((needs, share)) = planner.flip_needs(s, t0, tp, t1) {
                    let drawn = t1 - t0;
                    tp = t0 + needs * share;
                    t1 = t0 + needs;
                    delay += needs - drawn;
                    slowed.push((index, drawn, needs));
                }
                let peak = DVec2::new(to_x(s.peak), ground_h(s.peak));
                planner.airborne(s, t0, tp, t1, peak, to_x(s.landing));
                apex = Some(tp);
            }
        }
        spans.push((given_times(s, t0, apex, t1), t0, t1));
        cursor = t1;
    }
    let t_end = segs.last().map_or(0.0, |s| s.end_ms + delay).max(cursor).max(t_start);
    // The clip ends holding the last key as it was, roles and all (the foot that came down
    // last stays on its heel or ball).
    match planner.keys.last() {
        Some(last) => {
            let end = Key { t: t_end, ..last.clone() };
            planner.keys.push(end);
        }
        None => planner.key(t_end, kf.stand().clone(), None, 0.0),
    }
    let Planner { keys: raw_keys, phases, stages, .. } = planner;
    let mut keys: Vec<Key> = Vec::with_capacity(raw_keys.len());
    for k in raw_keys {
        match keys.last() {
            Some(last) if k.t - last.t < MIN_KEY_GAP_MS && keys.len() > 1 => {
                *keys.last_mut().expect("not empty") = k;
            }
            _ => keys.push(k),
        }
    }
    // The first key (the reference pose) is kept: a segment starting with the clip keys
    // its first pose a little later.
    if keys.len() > 1 && keys[1].t < keys[0].t + MIN_KEY_GAP_MS {
        keys[1].t = keys[0].t + MIN_KEY_GAP_MS;
        let t1 = keys[1].t;
        let later = keys.split_off(2);
        keys.extend(later.into_iter().filter(|k| k.t > t1));
    }

    Plan { keys, phases, stages, spans, span: (t_start, t_end), slowed, shortened }
}

/// `s` with the times the motion gives it: start `t0`, apex `tp` (airborne segments) and end
/// `t1` (ms), every drawn time in between moved in proportion.
fn given_times(s: &Segment, t0: f64, tp: Option<f64>, t1: f64) -> Segment {
    let drawn_peak = s.peak_ms.unwrap_or((s.start_ms + s.end_ms) / 2.0);
    let peak = tp.unwrap_or(t0 + (drawn_peak - s.start_ms).clamp(0.0, t1 - t0));
    let map = |t: f64| {
        let lerp = |(a, b): (f64, f64), (c, d): (f64, f64)| {
            if b - a > 1e-9 {
                c + (t - a) / (b - a) * (d - c)
            } else {
                c
            }
        };
        if t <= drawn_peak {
            lerp((s.start_ms, drawn_peak), (t0, peak))
        } else {
            lerp((drawn_peak, s.end_ms), (peak, t1))
        }
    };
    let mut given = s.clone();
    given.start_ms = t0;
    given.end_ms = t1;
    given.peak_ms = s.peak_ms.map(|_| peak);
    if let Some((up, down)) = &mut given.flight {
        for half in [up, down] {
            half.from.0 = map(half.from.0);
            half.to.0 = map(half.to.0);
        }
    }
    given
}

/// The longest stride (leg lengths) from the standing foot to where a step lands: legs
/// apart at that, the hips come down by a fifth of a leg.
pub const MAX_STRIDE: f64 = 1.2;

/// A step that starts within this long (ms) of the last one's end starts with the front foot
/// as it came down.
const STRIKE_HOLD_MS: f64 = 150.0;

/// How far ahead of the standing foot (leg lengths) a step must land for the full heel strike
/// of its contact pose; nearer, the strike is that much flatter.
const STRIKE_FULL_REACH: f64 = 0.3;

struct Planner<'k> {
    kf: &'k Keyframes,
    geo: Geometry,
    keys: Vec<Key>,
    phases: Vec<Phase>,
    stages: Vec<f64>,
    /// Ankle x of the near and far foot.
    feet: [f64; 2],
    /// Which foot is behind and swings next.
    trailing: usize,
    /// Whether the last segment was a step, so the front foot has just struck with its heel.
    after_step: bool,
    /// When the last step ended, and the heel raise its foot arrived with.
    last_strike: (f64, f64),
}

impl Planner<'_> {
    fn key(&mut self, t: f64, pose: StagePose, swing: Option<usize>, extra_height: f64) {
        self.keys.push(Key { t, pose, swing, far_offset: 0.0, extra_height });
    }

    fn planted(&self) -> [FootPath; 2] {
        [(FootPath::planted(self.feet[0])), (FootPath::planted(self.feet[1]))]
    }

    fn ground(&mut self, t0: f64, t1: f64) {
        let feet = self.planted();
        self.phases.push(Phase::Ground { t0, t1, feet, blends: Vec::new() });
    }

    /// Stage boundaries of `part` over `[t0, t1]`.
    fn stage_bounds(&mut self, movement: Movement, t0: f64, t1: f64) -> Vec<(Stage, f64, f64)> {
        self.stage_bounds_scaled(movement, t0, t1, &[], 1.0)
    }

    /// Stage boundaries of `part` over `[t0, t1]`, the stages in `scaled` taking `scale` of
    /// their share and the others the rest in proportion.
    fn stage_bounds_scaled(
        &mut self,
        movement: Movement,
        t0: f64,
        t1: f64,
        scaled: &[Stage],
        scale: f64,
    ) -> Vec<(Stage, f64, f64)> {
        let timing = self.kf.timing(movement);
        let shrunk = timing.share(scaled);
        let others = (1.0 - shrunk).max(1e-9);
        let grow = (others + shrunk * (1.0 - scale)) / others;
        let mut out = Vec::new();
        let mut a = t0;
        for &(name, share) in &timing.stages {
            let share = if scaled.contains(&name) { share * scale } else { share * grow };
            let b = a + share * (t1 - t0);
            out.push((name, a, b));
            self.stages.push(a);
            a = b;
        }
        self.stages.push(t1);
        out
    }

    fn stand(&mut self, t0: f64, t1: f64) {
        // The trailing foot comes forward beside the other.
        let stages = self.stage_bounds(Movement::Stand, t0, t1);
        let gather_end = stages.first().map_or(t1, |s| s.2);
        let front = 1 - self.trailing;
        let mut feet = self.planted();
        let tr = self.trailing;
        let lift = if (self.feet[tr] - self.feet[front]).abs() > 1e-6 { 0.06 * self.geo.leg } else { 0.0 };
        feet[tr] = FootPath { from: (t0, self.feet[tr]), to: (gather_end, self.feet[front]), lift };
        self.phases.push(Phase::Ground { t0, t1, feet, blends: Vec::new() });
        let stand = self.kf.stand().clone();
        self.key(gather_end, stand.clone(), None, 0.0);
        self.key(t1, stand, None, 0.0);
        self.feet[tr] = self.feet[front];
        self.trailing = 0;
        self.after_step = false;
    }

    fn step(&mut self, t0: f64, t1: f64, landing_x: f64, peak_h: f64, style: Style, backward: bool) {
        let g = self.geo;
        let swing = self.trailing;
        let stance = 1 - swing;
        let family = match style {
            Style::Normal => Family::Step,
            Style::Tiptoe => Family::Tiptoe,
            Style::Stomp => Family::Stomp,
        };
        let stages = self.stage_bounds(Movement::Step, t0, t1);
        let lift_start = stages.first().map_or(t0, |s| s.2);
        let lift = (0.5 * peak_h).clamp(0.06 * g.leg, 0.3 * g.leg);
        let mut feet = self.planted();
        feet[swing] = FootPath { from: (lift_start, self.feet[swing]), to: (t1, landing_x), lift };
        self.phases.push(Phase::Ground { t0, t1, feet, blends: Vec::new() });
        for (k, (name, a, _)) in stages.iter().enumerate() {
            let mut pose = self.kf.pose_or_stand(family, *name).clone();
            // The front foot at contact is as the last step brought it down — on its heel after
            // a stomp — or, when it has stood a while, at least flat.
            if k == 0 {
                let heel = &mut pose.angles[Ch::StanceHeel as usize];
                let (end, strike) = self.last_strike;
                if self.after_step && t0 - end < STRIKE_HOLD_MS {
                    *heel = strike;
                } else {
                    *heel = heel.max(0.0);
                }
            }
            self.key(*a, pose, Some(swing), 0.0);
        }
        let mut contact = self.kf.pose_or_stand(family, Stage::Contact).clone();
        let heel = &mut contact.angles[Ch::StanceHeel as usize];
        // Stepping backward the foot comes down toes first: a heel strike turned round.
        if backward {
            *heel = heel.abs();
        }
        // A foot put down close beside the other comes down nearly flat: only a foot reaching
        // ahead lands on its heel (or, backward, its toes).
        let reach = (landing_x - self.feet[stance]).abs() / (STRIKE_FULL_REACH * g.leg);
        *heel *= reach.clamp(0.0, 1.0);
        self.last_strike = (t1, contact.get(Ch::StanceHeel));
        // The next contact is keyed with the legs' roles swapped.
        self.key(t1, contact, Some(stance), 0.0);
        self.feet[swing] = landing_x;
        self.trailing = stance;
        self.after_step = true;
    }
}
