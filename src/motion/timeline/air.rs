//! The air phases: flights between take-off and touch-down, the hips that move the centre of
//! mass onto them, the flips' turns paced by how far and fast the body reaches, and feet
//! that clear the ground.

use super::{in_frame_of, Motion, GROUND_TOLERANCE, LIFT_SOFTNESS, MAX_LIMB_SPEED};
use crate::motion::ease::{ease_out, smooth, soft_lift, wrap};
use crate::motion::flight::{Flight, Legs, Spin};
use crate::motion::ik::two_bone;
use crate::motion::phase::Phase;
use crate::rig::Pose;
use glam::DVec2;

/// The fastest the body moves (character heights a second, about 9 m/s at 1.75 m) where a
/// foot leaves or meets the ground: the foot is still there, so this is how fast it moves
/// relative to the hips. An arc drawn faster leaves the ground more slowly and rises in the air.
pub(super) const LIFTOFF_SPEED: f64 = 5.0;

/// The fastest the hips move where a foot leaves or meets the ground (character heights a
/// second, about 11 m/s at 1.75 m): the planted legs hold the centre of mass back, so the
/// hips move faster than it, and the foot and knee move that fast relative to them.
pub(super) const LIFTOFF_HIPS_SPEED: f64 = 6.5;

/// Per baked pose: how far its farthest joint reaches from the hips, and how fast its own
/// change (the hips' turn aside) moves its fastest joint (px, px/ms).
pub(super) type Limits = (f64, f64);

/// The share of a flight over which the legs settle from the push of the take-off onto the
/// keys: gently, so a foot rises with the body before it swings towards the air pose, rather
/// than skimming the ground.
pub(super) const TAKEOFF_SETTLE: f64 = 0.35;

/// Gravity in character heights per second squared (9.81 m/s² for a body 1.75 m tall).
pub(super) const GRAVITY_HEIGHTS: f64 = 9.81 / 1.75;

/// The most (a fraction of the leg) a flight's apex is raised over its take-off and
/// touch-down to be as high as a thrown body's.
pub(super) const MIN_FLIGHT_RISE: f64 = 0.15;

/// How high (a fraction of the leg) a foot's ink stays over the ground in the air…
pub(super) const FLIGHT_CLEARANCE: f64 = 0.03;

/// …from this long (ms) after the take-off to as long before the touch-down, rising to it
/// and coming down from it in between.
pub(super) const CLEARANCE_RAMP_MS: f64 = 25.0;

/// A take-off's or touch-down's blend and how the hips there move the centre of mass.
pub(super) struct HipsFromCom {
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
    pub(super) fn velocity(&self, com_velocity: DVec2) -> DVec2 {
        let want = com_velocity - self.turning;
        let det = self.jx.perp_dot(self.jy);
        if det.abs() > 1e-6 {
            DVec2::new(want.perp_dot(self.jy), self.jx.perp_dot(want)) / det
        } else {
            want
        }
    }
}
impl Motion<'_> {
    /// Paces each flip's turn by how far its joints reach from the hips as the keys pose them,
    /// or, given a baked clip (`times` in ms, poses), by how far they reach there and how fast
    /// the pose itself moves them: the turn takes what the pose leaves of the limb bound.
    pub(super) fn pace_spins(&mut self, baked: Option<(&[f64], &[Pose])>) {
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
    pub(super) fn resolve_air(&mut self) {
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

    /// How the hips of ground phase `j`'s take-off (or touch-down) blend must move at the
    /// flight's end, at `contact`, for the centre of mass to move at a given velocity.
    pub(super) fn hips_from_com(&self, j: usize, takeoff: bool, contact: DVec2) -> Option<HipsFromCom> {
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
    pub(super) fn set_blend(&mut self, j: usize, m: &HipsFromCom, com_velocity: DVec2) {
        let hips = (m.contact, m.velocity(com_velocity));
        let ends = if m.takeoff { [m.keyed, hips] } else { [hips, m.keyed] };
        if let Some(Phase::Ground { blends, .. }) = self.phases.get_mut(j) {
            blends[m.blend].ends = Some(ends);
        }
    }

    /// In the air, `since` ms after the take-off and `until` ms before the touch-down, lifts
    /// each foot whose ink, ball or toe tip would come lower than [`FLIGHT_CLEARANCE`] over
    /// where it stands, rising to that clearance over [`CLEARANCE_RAMP_MS`] from either contact
    /// (less the contacts' own dips). A flight slowed to leave or meet the ground gently has
    /// the hips hardly rising while a leg swings through under them: without this the foot
    /// sweeps along the floor. The ankle goes straight up, the knee bends to its side and the
    /// foot keeps its angle in the world. `world` is the pose's with its hips at the origin.
    /// Returns whether it lifted any.
    pub(super) fn clear_feet(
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

    /// The pose at `t` in air phase `phase`: the keys, the legs settling from the take-off and
    /// onto the touch-down, the centre of mass on its flight, and the body kept off the ground.
    pub(super) fn air_pose_in(&self, t: f64, phase: usize) -> Pose {
        let Some(Phase::Air { flight, spin, legs }) = self.phases.get(phase) else {
            return self.keyed(t);
        };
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
