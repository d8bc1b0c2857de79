//! The timeline: the planned phases and keys become poses at any time — on the ground the hips
//! between the feet and the legs by IK, in the air the centre of mass on its flight — and a
//! baked clip.

use super::catmull::{Channel, Channels};
use super::ease::{ease_out, smooth, soft_lift, soft_min, wrap};
use super::flight::{Flight, Legs, Spin};
use super::ik::two_bone;
use super::keyframes::Ch;
use super::plan::{plan, FootPath, Geometry, Phase, Plan, MIN_KEY_GAP_MS};
use super::{Clip, MotionOptions, SegmentSpan};
use crate::doodle::{Doodle, Segment};
use crate::rig::{Character, Extent, NodeId, Part, Pose, Side};
use glam::DVec2;

/// How far the legs extend (a fraction of their length) at take-off and touch-down: a straight
/// leg can neither push off nor absorb a landing, its knee would have to turn infinitely fast.
const CONTACT_REACH: f64 = 0.9;

/// How far the legs extend (a fraction of their length) at most on the ground.
const STAND_REACH: f64 = 0.97;

/// How gently (a fraction of the leg) the keyed hip height gives way to the legs' reach.
const SOFT_CAP: f64 = 0.02;

/// The furthest the legs extend (a fraction of their length) when the body is lifted off the
/// ground: short of straight, where the knees would snap.
const LIFT_REACH: f64 = 0.985;

/// The most the body is lifted (a fraction of the leg) to keep ink off the ground.
const MAX_LIFT: f64 = 0.35;

/// How far below the ground (a fraction of the leg) ink may dip before the body is lifted.
const GROUND_TOLERANCE: f64 = 0.002;

/// Over how much more (a fraction of the leg) the lift eases in: ink may sink at most
/// `GROUND_TOLERANCE + LIFT_SOFTNESS / 2` below the ground where lifting helps.
const LIFT_SOFTNESS: f64 = 0.004;

/// Over how much heel strike (radians, toes up) a foot's sinking blended ink comes to be
/// lifted out of the ground in full.
const HEEL_EASE: f64 = 0.05;

/// The synthesized motion, evaluable at any time.
#[derive(Clone, Debug)]
pub struct Motion<'c> {
    ch: &'c Character,
    /// Body placement phases in time order.
    pub phases: Vec<Phase>,
    /// Every node's keyed angle, then the hip height (a fraction of the leg).
    channels: Channels,
    /// The near and far foot's heel raise on the ground (radians; negative: the toes raised,
    /// the foot on its heel).
    heels: [Channel; 2],
    /// Recognized segments with their times (ms).
    segments: Vec<(Segment, f64, f64)>,
    /// Stage boundaries, ms.
    stage_times: Vec<f64>,
    /// Clip start and end, ms.
    pub span: (f64, f64),
    /// Flips given more time than drawn: segment index, drawn and given ms.
    slowed: Vec<(usize, f64, f64)>,
    shortened: Vec<(usize, f64)>,
    /// The clip's start and its second key: the straight legs of the reference pose bend
    /// between them.
    unbend: (f64, f64),
    start_x: f64,
    idx: Indices,
    geo: Geometry,
    /// All the ink and joints, and those above the feet: what lifting the hips can keep off
    /// the ground.
    all: LowPoints,
    body: LowPoints,
    /// Each foot's own ink (near, far): what rides mostly on its foot and toes.
    feet_low: [LowPoints; 2],
    /// Each foot's ball and toe tip (near, far), and their heights in the reference pose.
    toes_rest: [[(usize, f64); 2]; 2],
}

/// The fastest an upper-body joint's swing moves the farthest joint it carries, in character
/// heights a second (about 5 m/s at 1.75 m): a hand swung by shoulder, elbow and trunk at once
/// stays well under 15 m/s relative to the hips.
pub const SWING_SPEED: f64 = 3.0;

/// The fastest the body moves (character heights a second, about 9 m/s at 1.75 m) where a
/// foot leaves or meets the ground: the foot is still there, so this is how fast it moves
/// relative to the hips. An arc drawn faster leaves the ground more slowly and rises in the air.
const LIFTOFF_SPEED: f64 = 5.0;

/// The fastest the hips move where a foot leaves or meets the ground (character heights a
/// second, about 11 m/s at 1.75 m): the planted legs hold the centre of mass back, so the
/// hips move faster than it, and the foot and knee move that fast relative to them.
const LIFTOFF_HIPS_SPEED: f64 = 6.5;

/// The fastest any joint moves relative to the hips, in character heights a second (about
/// 14 m/s at 1.75 m): the upper body's swings give way where they would add up past it.
pub const MAX_LIMB_SPEED: f64 = 8.0;

/// Per baked pose: how far its farthest joint reaches from the hips, and how fast its own
/// change (the hips' turn aside) moves its fastest joint (px, px/ms).
type Limits = (f64, f64);

/// A run of [`Motion::limit_swings`]: its times, its poses as keyed and as limited, and how
/// many frames it went in runs of (each run's first frame limited from its frame before as
/// keyed, not as limited).
#[derive(Clone, Copy)]
struct Swung<'a> {
    times: &'a [f64],
    keyed: &'a [Pose],
    limited: &'a [Pose],
    run: usize,
}

/// How many of the frame times [`Motion::sample`] hands to one thread at a time: a few
/// hundred poses cost far more than starting a thread.
const SAMPLE_RUN: usize = 256;

/// How many frames [`Motion::limit_swings`] guesses at in one run: long, so that few runs
/// start in a lagging swing.
const SWING_RUN: usize = 2048;

/// Whether node `d` hangs below node `n` (`n` carries it, however many joints down).
fn carries(sk: &crate::rig::Skeleton, n: usize, d: usize) -> bool {
    let mut a = sk.nodes[d].parent;
    while let Some(p) = a {
        if p == n {
            return true;
        }
        a = sk.nodes[p].parent;
    }
    false
}

/// The positions of `nodes` (every node if none), given every node's world transform, in the
/// frame of node `frame`: where they are relative to it, however it is turned.
fn in_frame_of(world: &[glam::DAffine2], frame: usize, nodes: Option<&[usize]>) -> Vec<DVec2> {
    let inv = world[frame].inverse();
    match nodes {
        Some(ns) => ns.iter().map(|&n| inv.transform_point2(world[n].translation)).collect(),
        None => world.iter().map(|w| inv.transform_point2(w.translation)).collect(),
    }
}

/// The share of a flight over which the legs settle from the push of the take-off onto the
/// keys: gently, so a foot rises with the body before it swings towards the air pose, rather
/// than skimming the ground.
const TAKEOFF_SETTLE: f64 = 0.35;

/// Gravity in character heights per second squared (9.81 m/s² for a body 1.75 m tall).
const GRAVITY_HEIGHTS: f64 = 9.81 / 1.75;

/// The most (a fraction of the leg) a flight's apex is raised over its take-off and
/// touch-down to be as high as a thrown body's.
const MIN_FLIGHT_RISE: f64 = 0.15;

/// How high (a fraction of the leg) a foot's ink stays over the ground in the air…
const FLIGHT_CLEARANCE: f64 = 0.03;

/// …from this long (ms) after the take-off to as long before the touch-down, rising to it
/// and coming down from it in between.
const CLEARANCE_RAMP_MS: f64 = 25.0;

/// A point blended between two nodes: per node, its weight, the point relative to the node's
/// rest position and its distance from it.
type BlendedPoint = [(usize, f64, DVec2, f64); 2];

/// Ink and joints to find the lowest of in a pose, quickly: a node's hull is looked at only
/// when the node is close enough to the ground for its ink to reach below what is already
/// found (no point is further from its node than the node's reach).
#[derive(Clone, Debug)]
struct LowPoints {
    joints: Vec<usize>,
    /// Node, reach (ribbon included), hull points relative to the node's rest position, and
    /// their ribbon's half-width.
    hulls: Vec<(usize, f64, Vec<DVec2>, f64)>,
    /// Blended points, with their ribbon's half-width.
    blended: Vec<(BlendedPoint, f64)>,
}

impl LowPoints {
    fn new(sk: &crate::rig::Skeleton, extent: &Extent, joints: Vec<usize>) -> Self {
        let rest = |n: usize| sk.nodes[n].rest;
        let hulls = extent
            .hulls
            .iter()
            .filter(|(_, h, _)| !h.is_empty())
            .map(|(n, h, r)| {
                let rel: Vec<DVec2> = h.iter().map(|p| *p - rest(*n)).collect();
                let reach = rel.iter().map(|d| d.length()).fold(0.0, f64::max) + r;
                (*n, reach, rel, *r)
            })
            .collect();
        let blended = extent
            .blended
            .iter()
            .map(|(w, p, r)| (w.map(|(n, x)| (n, x, *p - rest(n), (*p - rest(n)).length())), *r))
            .collect();
        Self { joints, hulls, blended }
    }

    /// The lowest height among them (the ribbons' edges), given every node's world transform.
    fn lowest(&self, world: &[glam::DAffine2]) -> f64 {
        let mut low = self.joints.iter().map(|&i| world[i].translation.y).fold(f64::INFINITY, f64::min);
        for (n, reach, pts, r) in &self.hulls {
            let m = &world[*n];
            if m.translation.y - reach < low {
                for p in pts {
                    low = low.min(m.transform_point2(*p).y - r);
                }
            }
        }
        for (w, r) in &self.blended {
            let bound =
                w.iter().map(|(n, _, _, d)| world[*n].translation.y - d).fold(f64::INFINITY, f64::min) - r;
            if bound < low {
                low = low
                    .min(w.iter().map(|(n, x, p, _)| world[*n].transform_point2(*p).y * x).sum::<f64>() - r);
            }
        }
        low
    }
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

const SIDES: [Side; 2] = [Side::Near, Side::Far];

impl Indices {
    /// Both legs' hip, knee, ankle and toes nodes, near side first: the order of [`Legs`].
    fn legs(&self) -> [usize; 8] {
        let [a, b] = [0, 1].map(|s| [self.upper_leg[s], self.lower_leg[s], self.foot[s], self.toes[s]]);
        [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]]
    }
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
            heel_back: ch
                .extent
                .hulls
                .iter()
                .filter(|(n, _, _)| *n == idx.foot[0])
                .flat_map(|(_, h, _)| h.iter().map(|p| p.x - rest(idx.foot[0]).x))
                .fold(0.0, f64::min),
            com_rest: ch.centre_of_mass(&sk.rest_pose()) - hip,
            reach: sk.nodes.iter().map(|n| n.rest.distance(hip)).fold(0.0, f64::max),
            height: ch.height,
        };
        let Plan { keys, phases, stages, spans, span, slowed, shortened } =
            plan(&opts.keyframes, geo, doodle, start_x);
        let (t_start, t_end) = span;
        // Channels from the keys: every node's angle (0 for the unkeyed) and the hip height;
        // both heels on their own.
        let n = sk.nodes.len();
        let mut rows: Vec<(f64, Vec<f64>)> = Vec::with_capacity(keys.len());
        let mut heel_keys: [Vec<(f64, f64)>; 2] = [Vec::new(), Vec::new()];
        for k in &keys {
            let a = |c: Ch| k.pose.get(c).to_radians();
            let mut row = vec![0.0; n + 1];
            let mut set = |i: usize, v: f64| row[i] = v;
            set(idx.spine, -a(Ch::Spine));
            set(idx.chest, -a(Ch::Chest));
            set(idx.neck, -a(Ch::Neck));
            set(idx.head, -a(Ch::Head));
            for (s, _) in SIDES.iter().enumerate() {
                let swing_side = k.swing.is_none_or(|w| w == s);
                let off = if s == 1 { k.far_offset.to_radians() } else { 0.0 };
                let (sh, el, hp, kn, an, he) = if swing_side {
                    (
                        Ch::SwingShoulder,
                        Ch::SwingElbow,
                        Ch::SwingHip,
                        Ch::SwingKnee,
                        Ch::SwingAnkle,
                        Ch::SwingHeel,
                    )
                } else {
                    (
                        Ch::StanceShoulder,
                        Ch::StanceElbow,
                        Ch::StanceHip,
                        Ch::StanceKnee,
                        Ch::StanceAnkle,
                        Ch::StanceHeel,
                    )
                };
                heel_keys[s].push((k.t, a(he)));
                set(idx.upper_arm[s], a(sh) + off);
                set(idx.lower_arm[s], a(el));
                set(idx.upper_leg[s], a(hp) + off);
                set(idx.lower_leg[s], -a(kn));
                set(idx.foot[s], a(an));
            }
            set(n, k.pose.height + k.extra_height);
            rows.push((k.t, row));
        }
        // Each heel never overshooting its keys, and resting flat wherever it passes from heel
        // to ball or back: the foot then changes the point it turns about while it is still.
        let heels = heel_keys.map(|raw| {
            let mut keys: Vec<(f64, f64)> = Vec::with_capacity(raw.len());
            for (t, v) in raw {
                if let Some(&(t0, v0)) = keys.last() {
                    if v0 * v < 0.0 {
                        keys.push((t0 + (t - t0) * v0 / (v0 - v), 0.0));
                    }
                }
                keys.push((t, v));
            }
            Channel::monotone(&keys)
        });
        let toes_end = l(Part::ToesEnd);
        let feet = [idx.foot, idx.toes, toes_end].concat();
        let mut motion = Self {
            ch,
            phases,
            channels: Channels::new(&rows, &[]),
            heels,
            segments: spans,
            stage_times: stages,
            span: (t_start, t_end),
            slowed,
            shortened,
            unbend: (t_start, keys.get(1).map_or(t_start + MIN_KEY_GAP_MS, |k| k.t)),
            start_x,
            idx,
            geo,
            all: LowPoints::new(sk, &ch.extent, (0..n).collect()),
            body: LowPoints::new(
                sk,
                &ch.extent.without(&feet),
                (0..n).filter(|i| !feet.contains(i)).collect(),
            ),
            feet_low: [0, 1].map(|s| {
                let own = [idx.foot[s], idx.toes[s], toes_end[s]];
                let others: Vec<usize> = (0..n).filter(|i| !own.contains(i)).collect();
                LowPoints::new(sk, &ch.extent.without(&others), Vec::new())
            }),
            toes_rest: [0, 1].map(|s| [idx.toes[s], toes_end[s]].map(|j| (j, sk.nodes[j].rest.y))),
        };
        motion.resolve_air();
        motion.pace_spins(None);
        motion
    }

    /// Paces each flip's turn by how far its joints reach from the hips as the keys pose them,
    /// or, given a baked clip (`times` in ms, poses), by how far they reach there and how fast
    /// the pose itself moves them: the turn takes what the pose leaves of the limb bound.
    fn pace_spins(&mut self, baked: Option<(&[f64], &[Pose])>) {
        let hips = self.idx.hips;
        let max_speed = MAX_LIMB_SPEED * self.ch.height / 1000.0;
        // Every joint relative to the hips in the hips' own frame.
        let body = |pose: &Pose| in_frame_of(&self.ch.skeleton.world(pose), hips, None);
        let reach = |rel: &[DVec2]| rel.iter().map(|p| p.length()).fold(0.0, f64::max).max(1e-6);
        // Per baked pose: its reach and how fast its own change moves the fastest joint.
        let baked: Option<(&[f64], Vec<Limits>)> =
            baked.filter(|(_, p)| p.len() > 1).map(|(times, poses)| {
                // Only the poses in a flip's turn (and their neighbours) are looked at: each
                // turn's poses found by bisection, so that a long clip costs no more per pose.
                let n = poses.len();
                let mut wanted = vec![false; n];
                for p in &self.phases {
                    let Phase::Air { spin: Some(s), .. } = p else { continue };
                    let (a, b) =
                        (times.partition_point(|&t| t < s.t0), times.partition_point(|&t| t <= s.t1));
                    if a < b {
                        wanted[a.saturating_sub(1)..(b + 1).min(n)].fill(true);
                    }
                }
                let rels: Vec<Vec<DVec2>> =
                    poses.iter().zip(&wanted).map(|(p, w)| if *w { body(p) } else { Vec::new() }).collect();
                let limits = (0..n)
                    .map(|k| {
                        if rels[k].is_empty() {
                            return (1.0, 0.0);
                        }
                        let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                        let moving =
                            rels[a].iter().zip(&rels[b]).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max)
                                / (times[b] - times[a]).max(1e-9);
                        (reach(&rels[k]), moving)
                    })
                    .collect();
                (times, limits)
            });
        // Each turn's room depends on its own flight alone (the poses of the others' turns do
        // not come into it): the turns' rooms are found at once, on the cores there are.
        let spins: Vec<(usize, Spin)> = (self.phases.iter().enumerate())
            .filter_map(|(i, p)| match p {
                Phase::Air { spin: Some(spin), .. } => Some((i, spin.clone())),
                _ => None,
            })
            .collect();
        let rooms = doodle_export::cores::map(spins.len(), |s| -> Vec<f64> {
            (spins[s].1.sample_times().into_iter())
                .map(|t| match &baked {
                    Some((times, limits)) => {
                        let k = times.partition_point(|&x| x < t).min(limits.len() - 1);
                        let k =
                            if k > 0 && (times[k] - t).abs() > (t - times[k - 1]).abs() { k - 1 } else { k };
                        let (r, moving) = limits[k];
                        (max_speed - moving).max(0.1 * max_speed) / r
                    }
                    None => 1.0 / reach(&body(&self.pose_at(t))),
                })
                .collect()
        });
        for ((i, mut spin), room) in spins.into_iter().zip(rooms) {
            spin.pace(&room);
            if let Phase::Air { spin: Some(s), .. } = &mut self.phases[i] {
                *s = spin;
            }
        }
    }

    /// Fills in each flight's ends from the ground phases around it: the centre of mass at
    /// take-off and touch-down where the body is, the hips next to the flight moving so the
    /// centre of mass keeps the flight's velocity, and the legs' angles and rates there, so
    /// every joint moves on smoothly into and out of the air.
    fn resolve_air(&mut self) {
        for i in 0..self.phases.len() {
            let Phase::Air { flight: Flight { times: [t0, _, t1], .. }, .. } = self.phases[i] else {
                continue;
            };
            let feet = (self.feet_of(i.checked_sub(1)), self.feet_of(Some(i + 1)));
            let roots = (self.contact_root(t0, feet.0), self.contact_root(t1, feet.1));
            let com0 = self.ch.centre_of_mass(&self.hips_at(t0, feet.0, roots.0));
            let com1 = self.ch.centre_of_mass(&self.hips_at(t1, feet.1, roots.1));
            let mut speeds = (DVec2::ZERO, DVec2::ZERO);
            let max_speed = LIFTOFF_SPEED * self.ch.height / 1000.0;
            // The planted legs hold the centre of mass back: the hips move faster than it.
            let maps = [
                i.checked_sub(1).and_then(|j| self.hips_from_com(j, true, roots.0)),
                self.hips_from_com(i + 1, false, roots.1),
            ];
            if let Phase::Air { flight, .. } = &mut self.phases[i] {
                flight.com[0] = com0;
                flight.com[2] = com1;
                // The apex must be above both ends for a flight: by what a body thrown up for
                // this long rises (g t² / 8), up to [`MIN_FLIGHT_RISE`] (a flight drawn flat
                // would skim the floor with its feet, and a long one drawn low is the user's).
                let [f0, _, f1] = flight.times;
                let g = GRAVITY_HEIGHTS * self.ch.height / 1e6;
                let ballistic = (g * (f1 - f0).powi(2) / 8.0).min(MIN_FLIGHT_RISE * self.geo.leg);
                let top = com0.y.max(com1.y) + (0.02 * self.geo.leg).max(ballistic);
                if flight.com[1].y < top {
                    flight.com[1].y = top;
                }
                let ratio = LIFTOFF_SPEED / LIFTOFF_HIPS_SPEED;
                let hips = |end: usize, v: DVec2| {
                    maps[end].as_ref().map_or(0.0, |m: &HipsFromCom| ratio * m.velocity(v).length())
                };
                flight.limit_end_speeds(max_speed, hips);
                speeds = (flight.velocity(t0), flight.velocity(t1));
            }
            let mut legs = [Legs::default(); 2];
            let [before, after] = maps;
            if let (Some(j), Some(m)) = (i.checked_sub(1), before) {
                self.set_blend(j, &m, speeds.0);
                legs[0] = self.legs_at(t0, j, -1.0);
            }
            if let Some(m) = after {
                self.set_blend(i + 1, &m, speeds.1);
            }
            legs[1] = self.legs_at(t1, i + 1, 1.0);
            if let Phase::Air { legs: l, .. } = &mut self.phases[i] {
                **l = legs;
            }
        }
    }

    /// The hips at a take-off or touch-down at `t`: where the keys have them, but low enough
    /// for the legs to bend.
    fn contact_root(&self, t: f64, feet: [FootPath; 2]) -> DVec2 {
        let root = self.keyed_root(t, feet);
        let (foot_at, pitch) = self.feet_at(t, feet);
        DVec2::new(root.x, root.y.min(self.reach_cap(root.x, foot_at, pitch, CONTACT_REACH)))
    }

    /// The legs at `t` in ground phase `j`, with their rates from the side `dir` (-1: before).
    fn legs_at(&self, t: f64, j: usize, dir: f64) -> Legs {
        let i = self.idx;
        let h = 0.25;
        let (a, b) = (self.ground_pose_in(t, j), self.ground_pose_in(t + dir * h, j));
        let mut out = Legs { dip: (-self.lowest(&a)).max(0.0), ..Legs::default() };
        for (k, n) in i.legs().into_iter().enumerate() {
            let keyed = |t: f64| self.channels.at(t, n);
            let keyed_rate = (keyed(t + h) - keyed(t - h)) / (2.0 * h);
            out.offsets[k] = wrap(a.angles[n] - keyed(t));
            out.rates[k] = wrap(b.angles[n] - a.angles[n]) / (dir * h) - keyed_rate;
        }
        out
    }

    /// How the hips of ground phase `j`'s take-off (or touch-down) blend must move at the
    /// flight's end, at `contact`, for the centre of mass to move at a given velocity.
    fn hips_from_com(&self, j: usize, takeoff: bool, contact: DVec2) -> Option<HipsFromCom> {
        let Some(Phase::Ground { feet, blends, .. }) = self.phases.get(j) else { return None };
        let feet = *feet;
        let blend = blends.iter().position(|b| b.takeoff == takeoff)?;
        let b = blends[blend];
        let h = 0.5;
        let root = |t: f64| self.keyed_root(t, feet);
        let (t_keyed, t_flight) = if takeoff { (b.t0, b.t1) } else { (b.t1, b.t0) };
        let keyed = (root(t_keyed), (root(t_keyed + h) - root(t_keyed - h)) / (2.0 * h));
        // How the centre of mass moves with the hips held still (the keys turn the body), and
        // how it follows the hips (the legs bend to keep the feet where they are).
        let p = contact;
        let com = |t: f64, r: DVec2| self.ch.centre_of_mass(&self.rooted(t, feet, r, None));
        let c = com(t_flight, p);
        let turning = if takeoff { (c - com(t_flight - h, p)) / h } else { (com(t_flight + h, p) - c) / h };
        let e = 1e-3 * self.geo.leg;
        let jx = (com(t_flight, p + DVec2::X * e) - c) / e;
        let jy = (com(t_flight, p + DVec2::Y * e) - c) / e;
        Some(HipsFromCom { blend, takeoff, keyed, contact, turning, jx, jy })
    }

    /// Sets the ends of ground phase `j`'s blend `m` describes: the keyed hips at its far
    /// end, and at the flight's end the hips at the contact, moving so that the centre of mass
    /// moves at `com_velocity` (px/ms).
    fn set_blend(&mut self, j: usize, m: &HipsFromCom, com_velocity: DVec2) {
        let hips = (m.contact, m.velocity(com_velocity));
        let ends = if m.takeoff { [m.keyed, hips] } else { [hips, m.keyed] };
        if let Some(Phase::Ground { blends, .. }) = self.phases.get_mut(j) {
            blends[m.blend].ends = Some(ends);
        }
    }

    fn keyed(&self, t: f64) -> Pose {
        let n = self.ch.skeleton.nodes.len();
        let mut angles = vec![0.0; n + 1];
        self.channels.all_at(t, &mut angles);
        angles.truncate(n);
        Pose { root: DVec2::ZERO, angles }
    }

    /// The phase index at `t`.
    fn phase_index(&self, t: f64) -> Option<usize> {
        let i = self.phases.partition_point(|p| phase_start(p) <= t);
        i.checked_sub(1).or(if self.phases.is_empty() { None } else { Some(0) })
    }

    /// The feet of ground phase `i` (planted at the start where there is none).
    fn feet_of(&self, i: Option<usize>) -> [FootPath; 2] {
        match i.and_then(|i| self.phases.get(i)) {
            Some(Phase::Ground { feet, .. }) => *feet,
            _ => [FootPath::planted(0.0); 2],
        }
    }

    /// The pose at `t` in ground phase `i`: keyed, or where a blend has the hips.
    fn ground_pose_in(&self, t: f64, i: usize) -> Pose {
        let Some(Phase::Ground { feet, blends, .. }) = self.phases.get(i) else {
            return self.ground_pose(t, self.feet_of(None));
        };
        match blends.iter().find_map(|b| b.at(t)) {
            Some(root) => self.hips_at(t, *feet, root),
            None => self.ground_pose(t, *feet),
        }
    }

    /// The pose at `t` with the hips put at `root`, lifted if ink would go below the ground.
    fn hips_at(&self, t: f64, feet: [FootPath; 2], root: DVec2) -> Pose {
        let (foot_at, pitch) = self.feet_at(t, feet);
        let cap = self.reach_cap(root.x, foot_at, pitch, LIFT_REACH);
        self.rooted(t, feet, root, Some(cap))
    }

    /// Each foot's ankle x and lift, and heel raise, at `t`.
    fn feet_at(&self, t: f64, feet: [FootPath; 2]) -> ([(f64, f64); 2], [f64; 2]) {
        ([feet[0].at(t), feet[1].at(t)], [self.heels[0].at(t), self.heels[1].at(t)])
    }

    /// The highest the hips can be at `x` with both ankles within `reach` of the legs' length.
    fn reach_cap(&self, x: f64, foot_at: [(f64, f64); 2], pitch: [f64; 2], reach: f64) -> f64 {
        self.soft_reach_cap(x, foot_at, pitch, reach, SOFT_CAP * self.geo.leg)
    }

    /// [`Self::reach_cap`] with the passing from one foot to the other softened over `soft` px.
    fn soft_reach_cap(
        &self,
        x: f64,
        foot_at: [(f64, f64); 2],
        pitch: [f64; 2],
        reach: f64,
        soft: f64,
    ) -> f64 {
        let g = self.geo;
        let r = reach * (g.thigh + g.shin);
        let [a, b] = [0, 1].map(|s| {
            let ankle = self.ankle_target(foot_at[s], pitch[s]);
            let dx = (ankle.x - x).abs().min(r);
            ankle.y + (r * r - dx * dx).sqrt()
        });
        // Whichever foot is further is the limit; where that passes from one foot to the
        // other the hips do not jolt.
        soft_min(a, b, soft)
    }

    /// On the ground: hips between the feet at the keyed height, legs by IK, lifted if any
    /// vertex would go below the ground.
    fn ground_pose(&self, t: f64, feet: [FootPath; 2]) -> Pose {
        self.hips_at(t, feet, self.keyed_root(t, feet))
    }

    /// Where the keys put the hips on the ground, before any lifting: between the feet at the
    /// keyed height, but low enough for both feet to be in reach.
    fn keyed_root(&self, t: f64, feet: [FootPath; 2]) -> DVec2 {
        let g = self.geo;
        let (foot_at, pitch) = self.feet_at(t, feet);
        let mid = (foot_at[0].0 + foot_at[1].0) / 2.0;
        let y = g.hip_y + self.channels.at(t, self.ch.skeleton.nodes.len()) * g.leg;
        // Low enough that both feet are in reach with the knees a little bent, so planted feet
        // never slide: a long stride lowers the hips. Out of the reference pose the knees
        // bend so far by the first key after it.
        let (a, b) = self.unbend;
        let bent = smooth((t - a) / (b - a).max(1e-9));
        // Squared, so the knees start bending from rest: their offset grows as the square
        // root of how much the legs shorten.
        let reach = STAND_REACH + (1.0 - STAND_REACH) * (1.0 - bent * bent);
        // A smooth minimum: where the keyed height meets the cap the hips do not stop dead
        // (exact at the start, where both are the reference pose's).
        let soft = SOFT_CAP * g.leg * bent;
        DVec2::new(mid, soft_min(y, self.soft_reach_cap(mid, foot_at, pitch, reach, soft), soft))
    }

    /// The keyed pose at `t` with the hips at `root` and the legs solved for the feet; lifted
    /// if any vertex would go below the ground, up to `max_y` at most (`None`: not lifted).
    fn rooted(&self, t: f64, feet: [FootPath; 2], root: DVec2, max_y: Option<f64>) -> Pose {
        let (foot_at, pitch) = self.feet_at(t, feet);
        self.place_legs(self.keyed(t), root, foot_at, pitch, max_y.unwrap_or(root.y))
    }

    /// Puts the hips at `root`, solves the legs for the feet, and lifts the body if any vertex
    /// would go below the ground — but never above `max_y`, where a planted foot would have
    /// to leave its place.
    fn place_legs(
        &self,
        mut pose: Pose,
        root: DVec2,
        foot_at: [(f64, f64); 2],
        pitch: [f64; 2],
        max_y: f64,
    ) -> Pose {
        let solve = |pose: &mut Pose, y: f64| {
            pose.root = DVec2::new(root.x, y);
            for (s, &at) in foot_at.iter().enumerate() {
                self.solve_leg(pose, s, at, pitch[s]);
            }
            self.keep_heels_up(pose, foot_at, pitch);
        };
        solve(&mut pose, root.y);
        if root.y >= max_y {
            return pose;
        }
        // How far to lift: nothing for a hair below the ground (blended ink round a bent ankle
        // dips a little), then easing in, so the hips never stop dead on the ground.
        let leg = self.geo.leg;
        let sunk = -self.lowest_above_feet(&pose);
        let want = soft_lift(sunk - GROUND_TOLERANCE * leg, LIFT_SOFTNESS * leg);
        if want <= 0.0 {
            return pose;
        }
        // The lowest point rises with the hips, though not always one for one (a bent knee
        // rises by less, and less as it straightens): secant steps find the lift.
        let cap = max_y.min(root.y + MAX_LIFT * leg);
        let target = sunk - want;
        let (mut y0, mut s0) = (root.y, sunk);
        let mut y1 = (root.y + want).min(cap);
        solve(&mut pose, y1);
        let mut s1 = -self.lowest_above_feet(&pose);
        // What touches the ground hardly rising with the hips (the end of a shin bent over a
        // planted foot), lifting would only straighten the legs: then, easing out, stay put.
        let rate = (sunk - s1) / (y1 - root.y).max(1e-12);
        let worth = ((rate - 0.02) / 0.06).clamp(0.0, 1.0);
        let worth = worth * worth * (3.0 - 2.0 * worth);
        if worth <= 0.0 {
            solve(&mut pose, root.y);
            return pose;
        }
        for _ in 0..6 {
            if (s1 - target).abs() < 1e-3 * leg * LIFT_SOFTNESS || y1 >= cap {
                break;
            }
            let slope = (s0 - s1) / (y1 - y0);
            if slope.abs() < 1e-9 {
                break;
            }
            let y2 = (y1 + (s1 - target) / slope).clamp(root.y, cap);
            (y0, s0) = (y1, s1);
            y1 = y2;
            solve(&mut pose, y1);
            s1 = -self.lowest_above_feet(&pose);
        }
        if worth < 1.0 {
            solve(&mut pose, root.y + (y1 - root.y) * worth);
        }
        pose
    }

    /// Where the ankle goes for a foot at `(x, lift)` (its ankle's place when flat) pitched by
    /// `pitch` radians: heel up, the foot turning toe-down about the ball, which stays put; or
    /// with a negative pitch toes up, the foot turning about the ground below its heel.
    fn ankle_target(&self, (x, lift): (f64, f64), pitch: f64) -> DVec2 {
        let g = self.geo;
        if pitch >= 0.0 {
            DVec2::new(x + g.ball * (1.0 - pitch.cos()), g.ankle_y + lift + g.ball * pitch.sin())
        } else {
            let heel = DVec2::new(x + g.heel_back, lift);
            heel + DVec2::from_angle(-pitch).rotate(DVec2::new(-g.heel_back, g.ankle_y))
        }
    }

    /// A foot on its heel turns about the heel's rigid ink, but the skinned ink blended
    /// between the shin and the foot folds below it as the ankle flexes: each such foot is
    /// raised by what its own ink sinks (easing in from flat, where the feet stay put).
    fn keep_heels_up(&self, pose: &mut Pose, foot_at: [(f64, f64); 2], pitch: [f64; 2]) {
        if pitch.iter().all(|&p| p >= 0.0) {
            return;
        }
        let world = self.ch.skeleton.world(pose);
        for s in 0..2 {
            let on_heel = smooth(-pitch[s] / HEEL_EASE);
            if on_heel <= 0.0 {
                continue;
            }
            let sunk = -self.feet_low[s].lowest(&world) - GROUND_TOLERANCE * self.geo.leg;
            if sunk > 0.0 {
                let (x, lift) = foot_at[s];
                self.solve_leg(pose, s, (x, lift + on_heel * sunk), pitch[s]);
            }
        }
    }

    fn solve_leg(&self, pose: &mut Pose, s: usize, at: (f64, f64), pitch: f64) {
        let g = self.geo;
        let i = &self.idx;
        let root_angle = pose.angles[i.hips];
        let hip = pose.root;
        let ankle = self.ankle_target(at, pitch);
        let (knee, ankle) = two_bone(hip, ankle, g.thigh, g.shin, DVec2::X);
        let down = -std::f64::consts::FRAC_PI_2;
        let thigh_world = (knee - hip).to_angle();
        let shin_world = (ankle - knee).to_angle();
        let ul = thigh_world - down - root_angle;
        let ll = shin_world - thigh_world;
        pose.angles[i.upper_leg[s]] = wrap(ul);
        pose.angles[i.lower_leg[s]] = wrap(ll);
        // The foot flat or pitched; on the ball the toes stay flat on the ground, on the heel
        // they rise with the foot.
        let foot_world = -pitch;
        let before_foot = root_angle + ul + ll;
        pose.angles[i.foot[s]] = wrap(foot_world - before_foot);
        pose.angles[i.toes[s]] = if pitch >= 0.0 { wrap(-foot_world) } else { 0.0 };
    }

    /// In the air, `since` ms after the take-off and `until` ms before the touch-down, lifts
    /// each foot whose ink, ball or toe tip would come lower than [`FLIGHT_CLEARANCE`] over
    /// where it stands, rising to that clearance over [`CLEARANCE_RAMP_MS`] from either contact
    /// (less the contacts' own dips). A flight slowed to leave or meet the ground gently has
    /// the hips hardly rising while a leg swings through under them: without this the foot
    /// sweeps along the floor. The ankle goes straight up, the knee bends to its side and the
    /// foot keeps its angle in the world. `world` is the pose's with its hips at the origin.
    /// Returns whether it lifted any.
    fn clear_feet(
        &self,
        pose: &mut Pose,
        world: &[glam::DAffine2],
        (since, until): (f64, f64),
        legs: &[Legs; 2],
    ) -> bool {
        // Smoothly, so that no joint's velocity kinks where the lift sets in.
        let (r0, r1) = (smooth(since / CLEARANCE_RAMP_MS), smooth(until / CLEARANCE_RAMP_MS));
        let floor =
            FLIGHT_CLEARANCE * self.geo.leg * r0 * r1 - legs[0].dip * (1.0 - r0) - legs[1].dip * (1.0 - r1);
        let i = self.idx;
        let mut lifted = false;
        for s in 0..2 {
            // Its ink over the ground, and its ball and toe tip over where they stand (a foot
            // pointing down brings its toes lower than they stand while its ink clears).
            let toes = self.toes_rest[s].iter().map(|&(j, rest)| world[j].translation.y - rest);
            let low = toes.fold(self.feet_low[s].lowest(world), f64::min) + pose.root.y;
            let deficit = soft_lift(floor - low, LIFT_SOFTNESS * self.geo.leg);
            if deficit <= 0.0 {
                continue;
            }
            // The ankle straight up by the deficit, the knee bending to the side it bends to
            // and the foot keeping its angle in the world: the foot rises without sweeping
            // along the floor (as turning the shin alone about the knee would).
            let at = |n: usize| world[n].translation;
            let (hip, knee, ankle) = (at(i.upper_leg[s]), at(i.lower_leg[s]), at(i.foot[s]));
            let g = self.geo;
            let (knee2, ankle2) = two_bone(hip, ankle + DVec2::Y * deficit, g.thigh, g.shin, knee - hip);
            let chain = |p: &Pose| p.angles[i.hips] + p.angles[i.upper_leg[s]] + p.angles[i.lower_leg[s]];
            let foot_world = chain(pose) + pose.angles[i.foot[s]];
            let (thigh_world, shin_world) = ((knee2 - hip).to_angle(), (ankle2 - knee2).to_angle());
            let (thigh_was, shin_was) = ((knee - hip).to_angle(), (ankle - knee).to_angle());
            pose.angles[i.upper_leg[s]] = wrap(pose.angles[i.upper_leg[s]] + wrap(thigh_world - thigh_was));
            pose.angles[i.lower_leg[s]] = wrap(
                pose.angles[i.lower_leg[s]] + wrap(shin_world - shin_was) - wrap(thigh_world - thigh_was),
            );
            pose.angles[i.foot[s]] = wrap(foot_world - chain(pose));
            lifted = true;
        }
        lifted
    }

    /// The lowest vertex or joint height of a pose.
    #[must_use]
    pub fn lowest(&self, pose: &Pose) -> f64 {
        self.all.lowest(&self.ch.skeleton.world(pose))
    }

    /// The lowest point of the ink and joints above the feet (whose own place the feet decide).
    fn lowest_above_feet(&self, pose: &Pose) -> f64 {
        self.body.lowest(&self.ch.skeleton.world(pose))
    }

    /// The pose at time `t` ms.
    #[must_use]
    pub fn pose_at(&self, t: f64) -> Pose {
        let t = t.clamp(self.span.0, self.span.1);
        let Some(pi) = self.phase_index(t) else { return self.ch.skeleton.rest_pose() };
        match &self.phases[pi] {
            Phase::Ground { .. } => self.ground_pose_in(t, pi),
            Phase::Air { flight, spin, legs } => {
                let [t0, _, t1] = flight.times;
                let mut pose = self.keyed(t);
                let i = self.idx;
                if let Some(spin) = spin {
                    pose.angles[i.hips] = spin.angle(t);
                }
                // The legs leave the take-off as they were moving and arrive at the touch-down
                // as the landing will move them, settling onto the keys in between.
                let span = (t1 - t0).max(1e-9);
                // Over at least the time that settles the largest leg offset without a foot
                // moving faster than the limb bound, at most the whole flight (then the legs go
                // from take-off to touch-down on one smooth curve).
                let settle = |legs: &Legs, share: f64| {
                    let largest = legs.offsets.iter().fold(0.0, |m: f64, o| m.max(o.abs()));
                    let needed = 1.5 * largest * self.geo.leg / (MAX_LIMB_SPEED * self.ch.height / 1000.0);
                    (share * span).max(needed).min(span)
                };
                let (w0, w) = (settle(&legs[0], TAKEOFF_SETTLE), settle(&legs[1], 0.25));
                for (k, n) in i.legs().into_iter().enumerate() {
                    let mut off = 0.0;
                    if t - t0 < w0 {
                        off += ease_out((t - t0) / w0, legs[0].offsets[k], legs[0].rates[k] * w0);
                    }
                    if t1 - t < w {
                        off += ease_out((t1 - t) / w, legs[1].offsets[k], -legs[1].rates[k] * w);
                    }
                    pose.angles[n] += off;
                }
                let target = flight.at(t);
                // One pass of forward kinematics with the hips at the origin serves both the
                // centre of mass and the lowest point: moving the hips moves them alike.
                pose.root = DVec2::ZERO;
                let mut world = self.ch.skeleton.world(&pose);
                pose.root = target - self.ch.centre_of_mass_in(&world);
                // A leg swinging under hips that fly low lifts its foot rather than sweep it
                // along the floor; then the body is placed again.
                if self.clear_feet(&mut pose, &world, (t - t0, t1 - t), legs) {
                    pose.root = DVec2::ZERO;
                    world = self.ch.skeleton.world(&pose);
                    pose.root = target - self.ch.centre_of_mass_in(&world);
                }
                // Never below the ground: lift the whole body if a low flip would touch it — but
                // next to take-off and touch-down the ink may be as low as the ground phases
                // left it, so the body leaves and meets them where they are.
                let allowed = GROUND_TOLERANCE * self.geo.leg
                    + legs[0].dip * (1.0 - smooth((t - t0) / w))
                    + legs[1].dip * (1.0 - smooth((t1 - t) / w));
                let sunk = -(self.all.lowest(&world) + pose.root.y);
                pose.root.y += soft_lift(sunk - allowed, LIFT_SOFTNESS * self.geo.leg);
                pose
            }
        }
    }

    /// Bakes the clip at `fps` frames a second plus every stage boundary. A flip's turn is
    /// paced once more by the poses as baked (where the swings' limits hold the arms out
    /// longer than the keys would) and the clip baked again.
    #[must_use]
    pub fn bake(&self, fps: f64) -> Clip {
        let (times, raw) = self.sample(fps, None);
        let spins: Vec<(f64, f64)> = self.spins();
        if spins.is_empty() {
            return self.finish(times, raw, fps, None);
        }
        let clip = self.finish(times.clone(), raw.clone(), fps, None);
        let mut again = self.clone();
        let ms: Vec<f64> = clip.times.iter().map(|t| self.span.0 + t * 1000.0).collect();
        again.pace_spins(Some((&ms, &clip.poses)));
        // Nothing outside a flip's turn depends on how it turns: those samples stay, and so
        // do their swings wherever they pick up from the same pose.
        let known = Swung { times: &times, keyed: &raw, limited: &clip.poses, run: usize::MAX };
        let (times2, raw2) = again.sample(fps, Some((&times, &raw)));
        again.finish(times2, raw2, fps, Some(known))
    }

    /// Each flip's turn, from its start to its end (ms).
    fn spins(&self) -> Vec<(f64, f64)> {
        self.phases
            .iter()
            .filter_map(|p| match p {
                Phase::Air { spin: Some(s), .. } => Some((s.t0, s.t1)),
                _ => None,
            })
            .collect()
    }

    /// Every frame of `fps` and every stage boundary (seconds of the clip) with its pose, and
    /// more samples where the body turns fast; the poses of `reuse` at the same times are
    /// taken as they are, outside the flips' turns (the only part of the motion that pacing
    /// the turns changes).
    fn sample(&self, fps: f64, reuse: Option<(&[f64], &[Pose])>) -> (Vec<f64>, Vec<Pose>) {
        let (a, b) = self.span;
        let dur = (b - a) / 1000.0;
        let mut times: Vec<f64> = (0..=((dur * fps).floor() as usize)).map(|k| k as f64 / fps).collect();
        times.extend(self.stage_times.iter().map(|&t| (t - a) / 1000.0).filter(|&t| t >= 0.0 && t <= dur));
        times.push(dur);
        times.sort_by(f64::total_cmp);
        times.dedup_by(|x, y| (*x - *y).abs() < 1e-6);
        // Fast turns (a flip's spin) get extra samples, so no joint turns more than 10° between
        // neighbours and every importer's interpolation agrees with the motion. Each interval
        // is halved until it turns slowly enough, in one pass that appends (linear in the keys).
        let max_step = 10f64.to_radians();
        let turn = |p: &Pose, q: &Pose| {
            p.angles.iter().zip(&q.angles).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
        };
        let spins = self.spins();
        let pose = |t: f64| {
            let ms = a + t * 1000.0;
            if let Some((old_times, old)) = reuse {
                if !spins.iter().any(|&(s, e)| ms >= s - 1e-6 && ms <= e + 1e-6) {
                    let i = old_times.partition_point(|x| *x < t);
                    if old_times.get(i) == Some(&t) {
                        return old[i].clone();
                    }
                }
            }
            self.pose_at(ms)
        };
        // The times in runs of their own, each after the pose of the time before it (as it
        // would be without the runs): the poses depend on their times only.
        let run = |run: std::ops::Range<usize>| {
            let (lo, hi) = (run.start, run.end);
            let mut keys: Vec<(f64, Pose)> = Vec::with_capacity(hi - lo + 1);
            if lo > 0 {
                keys.push((times[lo - 1], pose(times[lo - 1])));
            }
            let mut pending: Vec<(f64, Pose)> = Vec::new();
            for &t in &times[lo..hi] {
                pending.push((t, pose(t)));
                while let Some((t1, p1)) = pending.pop() {
                    match keys.last() {
                        Some((t0, p0)) if turn(p0, &p1) > max_step && t1 - t0 > 1e-3 => {
                            let mid = (t0 + t1) / 2.0;
                            let p_mid = pose(mid);
                            pending.push((t1, p1));
                            pending.push((mid, p_mid));
                        }
                        _ => keys.push((t1, p1)),
                    }
                }
            }
            if lo > 0 {
                keys.remove(0);
            }
            keys
        };
        doodle_export::cores::runs(times.len(), SAMPLE_RUN, run).into_iter().flatten().unzip()
    }

    /// The clip of sampled `times` and `poses`: the swings limited (as in `known`'s, where it
    /// was limited from the same pose), the segments' times in the clip's.
    fn finish(&self, times: Vec<f64>, mut poses: Vec<Pose>, fps: f64, known: Option<Swung>) -> Clip {
        let a = self.span.0;
        let dur = (self.span.1 - a) / 1000.0;
        let stage_times: Vec<f64> =
            self.stage_times.iter().map(|&t| (t - a) / 1000.0).filter(|&t| t >= 0.0 && t <= dur).collect();
        self.limit_swings(&times, &mut poses, known);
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
        Clip { times, poses, segments, stage_times, fps }
    }

    /// Arm and trunk swings with their own timing and a speed a person has: each keyed
    /// upper-body joint follows its keyed angle but turns no faster than moves the farthest
    /// joint it carries at [`SWING_SPEED`] character heights a second, so a swing the keys
    /// ask for in 70 ms takes longer and overlaps what follows. The legs (placed by the feet)
    /// and the hips (the flips' spin) keep the drawn timing.
    ///
    /// A frame's limited pose depends only on its keyed pose, its time and the frame before
    /// it, limited: where `known` (another run) has all three the same, its limited pose is
    /// taken as it is. Without `known`, a long clip is first limited in runs on the cores
    /// there are, each from its frame before as keyed (where a swing seldom lags), and then
    /// in one pass that keeps the runs' poses wherever they picked up from the pose that
    /// frame has: the same poses as one pass alone (which is what is done when no core is
    /// free for the runs).
    fn limit_swings(&self, times: &[f64], poses: &mut [Pose], known: Option<Swung>) {
        if known.is_some() || poses.len() <= SWING_RUN || doodle_export::cores::free() == 0 {
            return self.limit_run(times, poses, known);
        }
        let keyed = poses.to_vec();
        let runs = doodle_export::cores::runs(keyed.len(), SWING_RUN, |run| {
            // From the frame before the run, as keyed.
            let lo = run.start.saturating_sub(1);
            let mut limited = keyed[lo..run.end].to_vec();
            self.limit_run(&times[lo..run.end], &mut limited, None);
            if run.start > 0 {
                limited.remove(0);
            }
            limited
        });
        let guessed: Vec<Pose> = runs.into_iter().flatten().collect();
        let known = Swung { times, keyed: &keyed, limited: &guessed, run: SWING_RUN };
        self.limit_run(times, poses, Some(known));
    }

    /// [`Motion::limit_swings`] in one pass.
    fn limit_run(&self, times: &[f64], poses: &mut [Pose], known: Option<Swung>) {
        let sk = &self.ch.skeleton;
        let i = self.idx;
        let swinging = [
            i.spine,
            i.chest,
            i.neck,
            i.head,
            i.upper_arm[0],
            i.upper_arm[1],
            i.lower_arm[0],
            i.lower_arm[1],
        ];
        // Each joint's fastest turn: the farthest joint it carries moves at SWING_SPEED.
        let rates: Vec<(usize, f64)> = swinging
            .iter()
            .filter_map(|&n| {
                let carried = |d: usize| carries(sk, n, d);
                let reach = (n + 1..sk.nodes.len())
                    .filter(|&d| carried(d))
                    .map(|d| sk.nodes[d].rest.distance(sk.nodes[n].rest))
                    .fold(0.0, f64::max);
                (reach > 0.0).then(|| (n, SWING_SPEED * self.ch.height / reach))
            })
            .collect();
        // The joints the upper body carries, relative to the hips in their own frame: how the
        // swings move them, whatever the hips do (a flip's turn is paced on its own, by how far
        // and how fast these reach).
        let upper: Vec<usize> = (0..sk.nodes.len()).filter(|&d| carries(sk, i.spine, d)).collect();
        let body = |p: &Pose| in_frame_of(&sk.world(p), i.hips, Some(&upper));
        let step =
            |a: &[DVec2], b: &[DVec2]| a.iter().zip(b).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max);
        // `before` is the body of the frame before, limited (computed when it is wanted).
        let mut before: Option<Vec<DVec2>> = None;
        let mut j = 0;
        for k in 1..poses.len() {
            if let Some(Swung { times: known_times, keyed, limited, run }) = known {
                while j + 1 < known_times.len() && known_times[j + 1] < times[k] {
                    j += 1;
                }
                // What the known frame was limited from.
                let from = || if (j + 1) % run == 0 { &keyed[j] } else { &limited[j] };
                let same = j + 1 < known_times.len()
                    && known_times[j] == times[k - 1]
                    && known_times[j + 1] == times[k]
                    && *from() == poses[k - 1]
                    && keyed[j + 1] == poses[k];
                if same {
                    poses[k].clone_from(&limited[j + 1]);
                    before = None;
                    continue;
                }
            }
            let before = before.get_or_insert_with(|| body(&poses[k - 1]));
            let dt = times[k] - times[k - 1];
            let keyed = poses[k].clone();
            let mut limited = keyed.clone();
            let mut lagging = false;
            for &(n, rate) in &rates {
                let prev = poses[k - 1].angles[n];
                limited.angles[n] = prev + (keyed.angles[n] - prev).clamp(-rate * dt, rate * dt);
                lagging |= limited.angles[n] != keyed.angles[n];
            }
            // Swings at once of several joints add up: where a joint they carry would move
            // faster than MAX_LIMB_SPEED relative to the hips, the upper body moves only as far
            // towards its keys as keeps every such joint under it.
            let max_step = MAX_LIMB_SPEED * self.ch.height * dt;
            let mut now = body(&limited);
            if step(&now, before) > max_step {
                let toward = |s: f64| {
                    let mut p = limited.clone();
                    for &(n, _) in &rates {
                        let prev = poses[k - 1].angles[n];
                        p.angles[n] = prev + (limited.angles[n] - prev) * s;
                    }
                    p
                };
                let tried: Vec<(f64, f64)> = (0..=8)
                    .map(|j| f64::from(j) / 8.0)
                    .map(|s| (s, step(&body(&toward(s)), before)))
                    .collect();
                let best = tried.iter().rev().find(|(_, d)| *d <= max_step).map_or(0.0, |b| b.0);
                limited = toward(best);
                now = body(&limited);
                lagging = true;
            }
            if !lagging {
                *before = now;
                continue;
            }
            // A lagging arm must not reach under the ground the keyed pose keeps clear: where
            // it would, it swings only as far as stays above (held where it was, if that is
            // clear), or else catches up with its keys as far as it must.
            let floor = self.lowest(&keyed).min(0.0) - 1e-6;
            if self.lowest(&limited) < floor {
                let from = |base: &Pose, s: f64| {
                    let mut p = base.clone();
                    for &(n, _) in &rates {
                        p.angles[n] += (limited.angles[n] - base.angles[n]) * s;
                    }
                    p
                };
                let mut held = limited.clone();
                for &(n, _) in &rates {
                    held.angles[n] = poses[k - 1].angles[n];
                }
                let base = if self.lowest(&held) >= floor { held } else { keyed };
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..8 {
                    let mid = (lo + hi) / 2.0;
                    if self.lowest(&from(&base, mid)) < floor {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                limited = from(&base, lo);
                now = body(&limited);
            }
            poses[k] = limited;
            *before = now;
        }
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

    /// The segments with the times the motion gives them (ms): as drawn, but later after a
    /// flip given more time than drawn (see [`Motion::slowed`]).
    pub fn segments(&self) -> impl Iterator<Item = &Segment> {
        self.segments.iter().map(|(s, _, _)| s)
    }

    /// The flips drawn quicker than a body can turn them, tucked tight: each one's segment
    /// index, the time it was drawn in and the time it was given (ms). Everything after it in
    /// the clip comes the difference later than drawn.
    #[must_use]
    pub fn slowed(&self) -> &[(usize, f64, f64)] {
        &self.slowed
    }

    /// The steps drawn longer than legs can stride: each one's segment index and how far its
    /// drawn landing was from the standing foot, in leg lengths. Each lands a stride ahead
    /// ([`MAX_STRIDE`](super::MAX_STRIDE) leg lengths).
    #[must_use]
    pub fn shortened(&self) -> &[(usize, f64)] {
        &self.shortened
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

fn phase_start(p: &Phase) -> f64 {
    match p {
        Phase::Ground { t0, .. } | Phase::Air { flight: Flight { times: [t0, ..], .. }, .. } => *t0,
    }
}

/// A take-off's or touch-down's blend and how the hips there move the centre of mass.
struct HipsFromCom {
    /// Which blend of its ground phase.
    blend: usize,
    takeoff: bool,
    /// The keyed hips (position, velocity) at the blend's far end.
    keyed: (DVec2, DVec2),
    /// The hips at the flight's end.
    contact: DVec2,
    /// The centre of mass's velocity with the hips held still.
    turning: DVec2,
    /// Its change per unit of hip movement along x and along y.
    jx: DVec2,
    jy: DVec2,
}

impl HipsFromCom {
    /// The hips' velocity that moves the centre of mass at `com_velocity`.
    fn velocity(&self, com_velocity: DVec2) -> DVec2 {
        let want = com_velocity - self.turning;
        let det = self.jx.perp_dot(self.jy);
        if det.abs() > 1e-6 {
            DVec2::new(want.perp_dot(self.jy), self.jx.perp_dot(want)) / det
        } else {
            want
        }
    }
}
