//! The timeline: each doodle segment becomes stages with keyed poses and phases that place the
//! body — on the ground (feet planted or swinging, hips between them, legs by IK) or in the
//! air (centre of mass on half-parabolas, turning for flips).

use super::catmull::Channel;
use super::ik::two_bone;
use super::keyframes::{Ch, Keyframes, StagePose};
use super::{Clip, MotionOptions, SegmentSpan};
use crate::doodle::{Direction, Doodle, Kind, Segment, Style};
use crate::rig::{Character, NodeId, Part, Pose, Side};
use glam::DVec2;
use std::f64::consts::TAU;

/// One foot's path over a phase: from `(t, x)` to `(t, x)`, lifted up to `lift` in between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootPath {
    from: (f64, f64),
    to: (f64, f64),
    lift: f64,
}

impl FootPath {
    fn planted(x: f64) -> Self {
        Self { from: (f64::NEG_INFINITY, x), to: (f64::NEG_INFINITY, x), lift: 0.0 }
    }

    /// Ankle x and lift at `t`.
    fn at(&self, t: f64) -> (f64, f64) {
        let (t0, x0) = self.from;
        let (t1, x1) = self.to;
        if t <= t0 || t1 <= t0 {
            return (if t >= t1 { x1 } else { x0 }, 0.0);
        }
        if t >= t1 {
            return (x1, 0.0);
        }
        let u = (t - t0) / (t1 - t0);
        let s = u * u * (3.0 - 2.0 * u);
        (x0 + (x1 - x0) * s, self.lift * (std::f64::consts::PI * u).sin().powi(2))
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
    },
    /// In the air: the centre of mass on two half-parabolas meeting at the apex.
    Air {
        /// Start (leaving the ground), ms.
        t0: f64,
        /// Apex time, ms.
        tp: f64,
        /// End (touching down), ms.
        t1: f64,
        /// Centre of mass at take-off, apex and touch-down.
        com: [DVec2; 3],
        /// Turning: start, end (ms) and total angle (radians, counterclockwise positive).
        spin: Option<(f64, f64, f64)>,
        /// Leg angles at take-off and touch-down (upper, lower, foot per side), blended into
        /// the keyed air pose near the ends.
        legs: [[f64; 6]; 2],
    },
}

/// The synthesized motion, evaluable at any time.
#[derive(Clone, Debug)]
pub struct Motion<'c> {
    ch: &'c Character,
    /// Body placement phases in time order.
    pub phases: Vec<Phase>,
    channels: Vec<Channel>,
    height: Channel,
    /// Heel raise of planted feet (radians), keyed: tip-toe steps walk on the balls of the feet.
    heel: Channel,
    /// Recognized segments with their times (ms).
    segments: Vec<(Segment, f64, f64)>,
    /// Stage boundaries, ms.
    stage_times: Vec<f64>,
    /// Clip start and end, ms.
    pub span: (f64, f64),
    start_x: f64,
    idx: Indices,
    geo: Geometry,
}

#[derive(Clone, Copy, Debug)]
struct Indices {
    hips: usize,
    spine: usize,
    chest: usize,
    neck: usize,
    head: usize,
    upper_arm: [usize; 2],
    lower_arm: [usize; 2],
    upper_leg: [usize; 2],
    lower_leg: [usize; 2],
    foot: [usize; 2],
    toes: [usize; 2],
}

#[derive(Clone, Copy, Debug)]
struct Geometry {
    leg: f64,
    hip_y: f64,
    ankle_y: f64,
    thigh: f64,
    shin: f64,
    ball: f64,
    com_rest: DVec2,
}

const SIDES: [Side; 2] = [Side::Near, Side::Far];

struct Key {
    t: f64,
    pose: StagePose,
    swing: Option<usize>,
    far_offset: f64,
    extra_height: f64,
    tiptoe: bool,
}

impl<'c> Motion<'c> {
    /// Plans the motion of `ch` along `doodle`, whose first point is at canvas x `start_x`.
    #[must_use]
    pub fn new(ch: &'c Character, doodle: &Doodle, start_x: f64, opts: &MotionOptions) -> Self {
        let sk = &ch.skeleton;
        let t = |p| sk.index(NodeId::trunk(p));
        let l = |p| [sk.index(NodeId::limb(p, Side::Near)), sk.index(NodeId::limb(p, Side::Far))];
        let idx = Indices {
            hips: t(Part::Hips),
            spine: t(Part::Spine),
            chest: t(Part::Chest),
            neck: t(Part::Neck),
            head: t(Part::Head),
            upper_arm: l(Part::UpperArm),
            lower_arm: l(Part::LowerArm),
            upper_leg: l(Part::UpperLeg),
            lower_leg: l(Part::LowerLeg),
            foot: l(Part::Foot),
            toes: l(Part::Toes),
        };
        let rest = |i: usize| sk.nodes[i].rest;
        let hip = rest(idx.hips);
        let geo = Geometry {
            leg: ch.leg_length.max(1e-6),
            hip_y: hip.y,
            ankle_y: rest(idx.foot[0]).y,
            thigh: rest(idx.upper_leg[0]).distance(rest(idx.lower_leg[0])),
            shin: rest(idx.lower_leg[0]).distance(rest(idx.foot[0])),
            ball: rest(idx.foot[0]).distance(rest(idx.toes[0])),
            com_rest: ch.centre_of_mass(&sk.rest_pose()) - hip,
        };
        let kf = &opts.keyframes;
        let mut planner = Planner {
            kf,
            geo,
            keys: Vec::new(),
            phases: Vec::new(),
            stages: Vec::new(),
            feet: [0.0, 0.0],
            trailing: 0,
            tiptoe: false,
        };
        let segs = &doodle.segments;
        let t_start = segs.first().map_or(0.0, |s| s.start_ms);
        let t_end = segs.last().map_or(0.0, |s| s.end_ms).max(t_start);
        planner.key(t_start, kf.pose_or_stand("stand").clone(), None, 0.0);
        let mut spans = Vec::new();
        let mut cursor = t_start;
        for s in segs {
            let (t0, t1) = (s.start_ms.max(cursor), s.end_ms.max(s.start_ms.max(cursor)));
            if t0 > cursor {
                // A gap between segments: stand where we are.
                planner.ground(cursor, t0);
            }
            let to_x = |p: Option<DVec2>| p.map_or(0.0, |p| p.x - start_x);
            let ground_h = |p: Option<DVec2>| p.map_or(0.0, |p| doodle.params.ground_y - p.y);
            match s.kind {
                Kind::Stand => planner.stand(t0, t1),
                Kind::Step => planner.step(t0, t1, to_x(s.landing), ground_h(s.peak), s.style),
                _ => {
                    let tp = s.peak_ms.unwrap_or((t0 + t1) / 2.0).clamp(t0, t1);
                    let peak = DVec2::new(to_x(s.peak), ground_h(s.peak));
                    planner.airborne(s, t0, tp, t1, peak, to_x(s.landing));
                }
            }
            spans.push((s.clone(), t0, t1));
            cursor = t1;
        }
        planner.key(
            t_end,
            planner.keys.last().map_or_else(|| kf.pose_or_stand("stand").clone(), |k| k.pose.clone()),
            None,
            0.0,
        );
        let Planner { keys: raw_keys, phases, stages, .. } = planner;
        // Keys closer than this are merged into the later one: two poses a few ms apart would
        // make the body snap from one to the other.
        const MIN_KEY_GAP_MS: f64 = 60.0;
        let mut keys: Vec<Key> = Vec::with_capacity(raw_keys.len());
        for k in raw_keys {
            match keys.last() {
                Some(last) if k.t - last.t < MIN_KEY_GAP_MS && keys.len() > 1 => {
                    *keys.last_mut().expect("not empty") = k;
                }
                _ => keys.push(k),
            }
        }

        // Per node angle channels from the keys.
        let n = sk.nodes.len();
        let mut per_node: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
        let mut heights = Vec::new();
        let mut heels = Vec::new();
        for k in &keys {
            let a = |c: Ch| k.pose.get(c).to_radians();
            let mut set = |i: usize, v: f64| per_node[i].push((k.t, v));
            set(idx.spine, -a(Ch::Spine));
            set(idx.chest, -a(Ch::Chest));
            set(idx.neck, -a(Ch::Neck));
            set(idx.head, -a(Ch::Head));
            for (s, _) in SIDES.iter().enumerate() {
                let swing_side = k.swing.is_none_or(|w| w == s);
                let off = if s == 1 { k.far_offset.to_radians() } else { 0.0 };
                let (sh, el, hp, kn, an) = if swing_side {
                    (Ch::SwingShoulder, Ch::SwingElbow, Ch::SwingHip, Ch::SwingKnee, Ch::SwingAnkle)
                } else {
                    (Ch::StanceShoulder, Ch::StanceElbow, Ch::StanceHip, Ch::StanceKnee, Ch::StanceAnkle)
                };
                set(idx.upper_arm[s], a(sh) + off);
                set(idx.lower_arm[s], a(el));
                set(idx.upper_leg[s], a(hp) + off);
                set(idx.lower_leg[s], -a(kn));
                set(idx.foot[s], a(an));
            }
            heights.push((k.t, k.pose.height + k.extra_height));
            heels.push((k.t, if k.tiptoe { 25f64.to_radians() } else { 0.0 }));
        }
        let channels = per_node.iter().map(|keys| Channel::new(keys)).collect();
        let mut motion = Self {
            ch,
            phases,
            channels,
            height: Channel::new(&heights),
            heel: Channel::new(&heels),
            segments: spans,
            stage_times: stages,
            span: (t_start, t_end),
            start_x,
            idx,
            geo,
        };
        motion.resolve_air();
        motion
    }

    /// Fills in the air phases' take-off and touch-down states from the ground poses around
    /// them, so the flight starts and ends exactly where the body is.
    fn resolve_air(&mut self) {
        for i in 0..self.phases.len() {
            let Phase::Air { t0, t1, .. } = self.phases[i] else { continue };
            let before = self.ground_pose_at(t0, i.checked_sub(1));
            let after = self.ground_pose_at(t1, Some(i + 1));
            let com0 = self.ch.centre_of_mass(&before);
            let com1 = self.ch.centre_of_mass(&after);
            let legs_of = |p: &Pose| {
                let mut out = [[0.0; 6]; 2];
                out[0] = [
                    p.angles[self.idx.upper_leg[0]],
                    p.angles[self.idx.lower_leg[0]],
                    p.angles[self.idx.foot[0]],
                    p.angles[self.idx.upper_leg[1]],
                    p.angles[self.idx.lower_leg[1]],
                    p.angles[self.idx.foot[1]],
                ];
                out
            };
            let (l0, l1) = (legs_of(&before)[0], legs_of(&after)[0]);
            if let Phase::Air { com, legs, .. } = &mut self.phases[i] {
                com[0] = com0;
                com[2] = com1;
                // The apex must be above both ends for a flight.
                let top = com0.y.max(com1.y) + 0.02 * self.geo.leg;
                if com[1].y < top {
                    com[1].y = top;
                }
                *legs = [l0, l1];
            }
        }
    }

    fn keyed(&self, t: f64) -> Pose {
        let angles = self.channels.iter().map(|c| c.at(t)).collect();
        Pose { root: DVec2::ZERO, angles }
    }

    /// The phase index at `t`.
    fn phase_index(&self, t: f64) -> Option<usize> {
        let i = self.phases.partition_point(|p| phase_start(p) <= t);
        i.checked_sub(1).or(if self.phases.is_empty() { None } else { Some(0) })
    }

    fn ground_pose_at(&self, t: f64, phase: Option<usize>) -> Pose {
        let feet = match phase.and_then(|i| self.phases.get(i)) {
            Some(Phase::Ground { feet, .. }) => *feet,
            _ => [FootPath::planted(0.0); 2],
        };
        self.ground_pose(t, feet)
    }

    /// On the ground: hips between the feet at the keyed height, legs by IK, lifted if any
    /// vertex would go below the ground.
    fn ground_pose(&self, t: f64, feet: [FootPath; 2]) -> Pose {
        let g = self.geo;
        let pose = self.keyed(t);
        let foot_at = [feet[0].at(t), feet[1].at(t)];
        let heel = self.heel.at(t);
        let mid = (foot_at[0].0 + foot_at[1].0) / 2.0;
        let y = g.hip_y + self.height.at(t) * g.leg;
        // Low enough that both feet are in reach with the knees a little bent, so planted feet
        // never slide: a long stride lowers the hips.
        let highest = |reach: f64| {
            (0..2)
                .map(|s| {
                    let ankle = self.ankle_target(foot_at[s], heel);
                    let dx = (ankle.x - mid).abs().min(reach);
                    ankle.y + (reach * reach - dx * dx).sqrt()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let legs = g.thigh + g.shin;
        let y = y.min(highest(0.97 * legs));
        self.place_legs(pose, DVec2::new(mid, y), foot_at, heel, highest(0.999 * legs))
    }

    /// Puts the hips at `root`, solves the legs for the feet, and lifts the body if any vertex
    /// would go below the ground — but never above `max_y`, where a planted foot would have
    /// to leave its place.
    fn place_legs(
        &self,
        mut pose: Pose,
        root: DVec2,
        foot_at: [(f64, f64); 2],
        heel: f64,
        max_y: f64,
    ) -> Pose {
        let mut y = root.y;
        for _ in 0..3 {
            pose.root = DVec2::new(root.x, y);
            for (s, &at) in foot_at.iter().enumerate() {
                self.solve_leg(&mut pose, s, at, heel);
            }
            let low = self.lowest(&pose);
            if low >= -1e-9 || y >= max_y {
                break;
            }
            y = (y - low).min(max_y.max(root.y));
        }
        pose
    }

    /// Where the ankle goes for a foot at `(x, lift)` with the heel raised by `heel` radians:
    /// the ball of the foot stays where it was and the foot turns toe-down about it.
    fn ankle_target(&self, (x, lift): (f64, f64), heel: f64) -> DVec2 {
        let g = self.geo;
        DVec2::new(x + g.ball * (1.0 - heel.cos()), g.ankle_y + lift + g.ball * heel.sin())
    }

    fn solve_leg(&self, pose: &mut Pose, s: usize, at: (f64, f64), heel: f64) {
        let g = self.geo;
        let i = &self.idx;
        let root_angle = pose.angles[i.hips];
        let hip = pose.root;
        let ankle = self.ankle_target(at, heel);
        let (knee, ankle) = two_bone(hip, ankle, g.thigh, g.shin, DVec2::X);
        let down = -std::f64::consts::FRAC_PI_2;
        let thigh_world = (knee - hip).to_angle();
        let shin_world = (ankle - knee).to_angle();
        let ul = thigh_world - down - root_angle;
        let ll = shin_world - thigh_world;
        pose.angles[i.upper_leg[s]] = wrap(ul);
        pose.angles[i.lower_leg[s]] = wrap(ll);
        // The foot flat (or toe-down on tip-toe), the toes flat on the ground.
        let foot_world = -heel;
        let before_foot = root_angle + ul + ll;
        pose.angles[i.foot[s]] = wrap(foot_world - before_foot);
        pose.angles[i.toes[s]] = wrap(-foot_world);
    }

    /// The lowest vertex or joint height of a pose.
    #[must_use]
    pub fn lowest(&self, pose: &Pose) -> f64 {
        let joints =
            self.ch.skeleton.world(pose).iter().map(|m| m.translation.y).fold(f64::INFINITY, f64::min);
        joints.min(self.ch.bounds(pose).0.y)
    }

    /// The pose at time `t` ms.
    #[must_use]
    pub fn pose_at(&self, t: f64) -> Pose {
        let t = t.clamp(self.span.0, self.span.1);
        let Some(pi) = self.phase_index(t) else { return self.ch.skeleton.rest_pose() };
        match &self.phases[pi] {
            Phase::Ground { feet, .. } => self.ground_pose(t, *feet),
            Phase::Air { t0, tp, t1, com, spin, legs } => {
                let mut pose = self.keyed(t);
                let i = self.idx;
                if let Some((s0, s1, total)) = *spin {
                    let u = ((t - s0) / (s1 - s0).max(1e-9)).clamp(0.0, 1.0);
                    pose.angles[i.hips] = total * u * u * (3.0 - 2.0 * u);
                }
                // Ease the legs out of the take-off pose and into the touch-down pose.
                let span = (t1 - t0).max(1e-9);
                let w_out = (1.0 - (t - t0) / (0.25 * span)).clamp(0.0, 1.0);
                let w_in = (1.0 - (t1 - t) / (0.25 * span)).clamp(0.0, 1.0);
                for (s, _) in SIDES.iter().enumerate() {
                    for (k, node) in [i.upper_leg[s], i.lower_leg[s], i.foot[s]].into_iter().enumerate() {
                        let keyed = pose.angles[node];
                        let a = keyed + (legs[0][3 * s + k] - keyed) * smooth(w_out);
                        pose.angles[node] = a + (legs[1][3 * s + k] - a) * smooth(w_in);
                    }
                }
                let target = flight(t, *t0, *tp, *t1, com);
                pose.root = DVec2::ZERO;
                let c = self.ch.centre_of_mass(&pose);
                pose.root = target - c;
                // Never below the ground: lift the whole body if a low flip would touch it.
                let low = self.lowest(&pose);
                if low < 0.0 {
                    pose.root.y -= low;
                }
                pose
            }
        }
    }

    /// Bakes the clip at `fps` frames a second plus every stage boundary.
    #[must_use]
    pub fn bake(&self, fps: f64) -> Clip {
        let (a, b) = self.span;
        let dur = (b - a) / 1000.0;
        let mut times: Vec<f64> = (0..=((dur * fps).floor() as usize)).map(|k| k as f64 / fps).collect();
        let stage_times: Vec<f64> =
            self.stage_times.iter().map(|&t| (t - a) / 1000.0).filter(|&t| t >= 0.0 && t <= dur).collect();
        times.extend(stage_times.iter().copied());
        times.push(dur);
        times.sort_by(f64::total_cmp);
        times.dedup_by(|x, y| (*x - *y).abs() < 1e-6);
        let mut poses: Vec<Pose> = times.iter().map(|&s| self.pose_at(a + s * 1000.0)).collect();
        // Fast turns (a flip's spin) get extra samples, so no joint turns more than 10° between
        // neighbours and every importer's interpolation agrees with the motion.
        let max_step = 10f64.to_radians();
        let mut k = 1;
        while k < times.len() {
            let step = poses[k]
                .angles
                .iter()
                .zip(&poses[k - 1].angles)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            if step > max_step && times[k] - times[k - 1] > 1e-3 {
                let mid = (times[k] + times[k - 1]) / 2.0;
                times.insert(k, mid);
                poses.insert(k, self.pose_at(a + mid * 1000.0));
            } else {
                k += 1;
            }
        }
        let segments = self
            .segments
            .iter()
            .map(|(s, t0, t1)| SegmentSpan {
                kind: s.kind,
                style: s.style,
                direction: s.direction,
                rotations: s.rotations,
                start: (t0 - a) / 1000.0,
                end: (t1 - a) / 1000.0,
            })
            .collect();
        Clip { times, poses, segments, stage_times }
    }

    /// Which feet are planted (not swinging) at `t` ms: near, far.
    #[must_use]
    pub fn planted(&self, t: f64) -> [bool; 2] {
        match self.phase_index(t).map(|i| &self.phases[i]) {
            Some(Phase::Ground { feet, .. }) => feet.map(|f| {
                let p = f;
                let moving = p.from.1 != p.to.1 && t > p.from.0 && t < p.to.0;
                !moving
            }),
            _ => [false, false],
        }
    }

    /// The canvas x the motion's x = 0 stands for.
    #[must_use]
    pub fn start_x(&self) -> f64 {
        self.start_x
    }

    /// The character.
    #[must_use]
    pub fn character(&self) -> &Character {
        self.ch
    }
}

fn smooth(u: f64) -> f64 {
    u * u * (3.0 - 2.0 * u)
}

fn wrap(a: f64) -> f64 {
    let mut a = a % TAU;
    if a > std::f64::consts::PI {
        a -= TAU;
    } else if a < -std::f64::consts::PI {
        a += TAU;
    }
    a
}

fn phase_start(p: &Phase) -> f64 {
    match p {
        Phase::Ground { t0, .. } | Phase::Air { t0, .. } => *t0,
    }
}

/// The centre of mass in flight: the height on two half-parabolas in time, vertex at the apex;
/// x through take-off, apex and touch-down at their times on one quadratic in time, so the
/// horizontal speed does not jump at the apex.
fn flight(t: f64, t0: f64, tp: f64, t1: f64, com: &[DVec2; 3]) -> DVec2 {
    let [a, p, b] = *com;
    let t = t.clamp(t0, t1);
    let y = if t <= tp {
        let u = (t - t0) / (tp - t0).max(1e-9);
        p.y - (p.y - a.y) * (1.0 - u).powi(2)
    } else {
        let u = (t - tp) / (t1 - tp).max(1e-9);
        p.y - (p.y - b.y) * u * u
    };
    // Lagrange through the three (time, x) points.
    let (d0, dp, d1) = ((tp - t0).max(1e-9), (t1 - tp).max(1e-9), (t1 - t0).max(1e-9));
    let l0 = (t - tp) * (t - t1) / (d0 * d1);
    let lp = -(t - t0) * (t - t1) / (d0 * dp);
    let l1 = (t - t0) * (t - tp) / (d1 * dp);
    DVec2::new(a.x * l0 + p.x * lp + b.x * l1, y)
}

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
    /// Whether the keys being added are tip-toe.
    tiptoe: bool,
}

impl Planner<'_> {
    fn key(&mut self, t: f64, pose: StagePose, swing: Option<usize>, extra_height: f64) {
        self.keys.push(Key { t, pose, swing, far_offset: 0.0, extra_height, tiptoe: self.tiptoe });
    }

    fn planted(&self) -> [FootPath; 2] {
        [(FootPath::planted(self.feet[0])), (FootPath::planted(self.feet[1]))]
    }

    fn ground(&mut self, t0: f64, t1: f64) {
        let feet = self.planted();
        self.phases.push(Phase::Ground { t0, t1, feet });
    }

    /// Stage boundaries of `phase` over `[t0, t1]`.
    fn stage_bounds(&mut self, phase: &str, t0: f64, t1: f64) -> Vec<(String, f64, f64)> {
        let timing = self.kf.timing(phase).clone();
        let mut out = Vec::new();
        let mut a = t0;
        for (name, share) in timing.stages {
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
        let stages = self.stage_bounds("stand", t0, t1);
        let gather_end = stages.first().map_or(t1, |s| s.2);
        let front = 1 - self.trailing;
        let mut feet = self.planted();
        let tr = self.trailing;
        let lift = if (self.feet[tr] - self.feet[front]).abs() > 1e-6 { 0.06 * self.geo.leg } else { 0.0 };
        feet[tr] = FootPath { from: (t0, self.feet[tr]), to: (gather_end, self.feet[front]), lift };
        self.phases.push(Phase::Ground { t0, t1, feet });
        let stand = self.kf.pose_or_stand("stand").clone();
        self.key(gather_end, stand.clone(), None, 0.0);
        self.key(t1, stand, None, 0.0);
        self.feet[tr] = self.feet[front];
        self.trailing = 0;
    }

    fn step(&mut self, t0: f64, t1: f64, landing_x: f64, peak_h: f64, style: Style) {
        let g = self.geo;
        let swing = self.trailing;
        let stance = 1 - swing;
        let prefix = match style {
            Style::Normal => "step",
            Style::Tiptoe => "tiptoe",
            Style::Stomp => "stomp",
        };
        let stages = self.stage_bounds("step", t0, t1);
        let lift_start = stages.first().map_or(t0, |s| s.2);
        let lift = (0.5 * peak_h).clamp(0.06 * g.leg, 0.3 * g.leg);
        self.tiptoe = style == Style::Tiptoe;
        let mut feet = self.planted();
        feet[swing] = FootPath { from: (lift_start, self.feet[swing]), to: (t1, landing_x), lift };
        self.phases.push(Phase::Ground { t0, t1, feet });
        for (name, a, _) in &stages {
            let pose = self.kf.pose_or_stand(&format!("{prefix}.{name}")).clone();
            self.key(*a, pose, Some(swing), 0.0);
        }
        let contact = self.kf.pose_or_stand(&format!("{prefix}.contact")).clone();
        // The next contact is keyed with the legs' roles swapped.
        self.key(t1, contact, Some(stance), 0.0);
        self.feet[swing] = landing_x;
        self.trailing = stance;
        self.tiptoe = false;
    }

    fn airborne(&mut self, s: &Segment, t0: f64, tp: f64, t1: f64, peak: DVec2, landing_x: f64) {
        let g = self.geo;
        let flip = matches!(s.kind, Kind::FrontFlip | Kind::BackFlip);
        let (up, down, prefix) = if flip {
            ("flip_ascent", "flip_descent", "flip")
        } else {
            ("jump_ascent", "jump_descent", "jump")
        };
        let ascent = self.stage_bounds(up, t0, tp);
        self.stages.pop();
        let descent = self.stage_bounds(down, tp, t1);
        // Leave the ground at the end of the launch, touch down at the end of the first
        // descent stage that is not in the air (the one before landing).
        let launch_end = ascent.iter().find(|x| x.0 == "launch").map_or(t0, |x| x.2);
        let touch = descent.iter().find(|x| x.0 == "landing").map_or(t1, |x| x.1);
        let fall = (peak.y - 0.0).max(0.0) / g.leg;
        let far_offset = self.kf.far_offset;
        for (name, _, b) in ascent.iter().chain(descent.iter()) {
            let pose = self.kf.pose_or_stand(&format!("{prefix}.{name}")).clone();
            let extra = -pose.crouch_per_leg * fall;
            self.keys.push(Key { t: *b, pose, swing: None, far_offset, extra_height: extra, tiptoe: false });
        }
        // Before: feet planted where they are.
        let before = self.planted();
        self.phases.push(Phase::Ground { t0, t1: launch_end, feet: before });
        // In the air.
        let spin = flip.then(|| {
            let start = ascent.iter().find(|x| x.0 == "curl").map_or(launch_end, |x| x.1);
            let end = descent.iter().find(|x| x.0 == "uncurl").map_or(touch, |x| x.2);
            // Clockwise on screen (a front flip) is a negative turn.
            let sense = if s.kind == Kind::FrontFlip { -1.0 } else { 1.0 };
            (start, end, sense * TAU * f64::from(s.rotations))
        });
        let apex = DVec2::new(peak.x, peak.y + g.com_rest.y + g.hip_y);
        self.phases.push(Phase::Air {
            t0: launch_end,
            tp,
            t1: touch,
            com: [DVec2::ZERO, apex, DVec2::ZERO],
            spin,
            legs: [[0.0; 6]; 2],
        });
        // After: both feet at the landing (a leap lands on the leading foot, the other behind).
        let dir = match s.direction {
            Direction::Forward => 1.0,
            Direction::Backward => -1.0,
            Direction::InPlace => 0.0,
        };
        if s.kind == Kind::Leap {
            let lead = self.trailing;
            self.feet[lead] = landing_x;
            self.feet[1 - lead] = landing_x - dir * 0.3 * g.leg;
            self.trailing = 1 - lead;
        } else {
            self.feet = [landing_x + 0.03 * g.leg * dir.max(0.0), landing_x];
            self.trailing = 0;
        }
        let after = self.planted();
        self.phases.push(Phase::Ground { t0: touch, t1, feet: after });
    }
}
