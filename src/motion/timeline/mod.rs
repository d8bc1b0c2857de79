//! The timeline: the planned phases and keys become poses at any time — on the ground the hips
//! between the feet and the legs by IK, in the air the centre of mass on its flight — and a
//! baked clip.
//!
//! Here the motion and the pose at a time; `ground` and `air` make the poses of each kind of
//! phase, `low` finds a pose's lowest ink, `bake` samples the clip and `swing` limits how fast
//! the upper body swings.

use super::catmull::{Channel, Channels};
use super::clip::MotionOptions;
use super::flight::Flight;
use super::keyframes::Ch;
use super::phase::{FootPath, Geometry, Phase, MIN_KEY_GAP_MS};
use super::plan::{plan, Plan};
use crate::doodle::{Doodle, Segment};
use crate::rig::{Character, NodeId, Part, Pose, Side};
use glam::DVec2;

mod air;
mod bake;
mod ground;
mod low;
mod swing;

use low::LowPoints;

/// How far below the ground (a fraction of the leg) ink may dip before the body is lifted.
const GROUND_TOLERANCE: f64 = 0.002;

/// Over how much more (a fraction of the leg) the lift eases in: ink may sink at most
/// `GROUND_TOLERANCE + LIFT_SOFTNESS / 2` below the ground where lifting helps.
const LIFT_SOFTNESS: f64 = 0.004;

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

/// The fastest any joint moves relative to the hips, in character heights a second (about
/// 14 m/s at 1.75 m): the upper body's swings give way where they would add up past it.
pub const MAX_LIMB_SPEED: f64 = 8.0;

/// The positions of `nodes` (every node if none), given every node's world transform, in the
/// frame of node `frame`: where they are relative to it, however it is turned.
fn in_frame_of(world: &[glam::DAffine2], frame: usize, nodes: Option<&[usize]>) -> Vec<DVec2> {
    let inv = world[frame].inverse();
    match nodes {
        Some(ns) => ns.iter().map(|&n| inv.transform_point2(world[n].translation)).collect(),
        None => world.iter().map(|w| inv.transform_point2(w.translation)).collect(),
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
    /// Both legs' hip, knee, ankle and toes nodes, near side first: the order of [`Legs`](super::flight::Legs).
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
            Phase::Air { .. } => self.air_pose_in(t, pi),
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
