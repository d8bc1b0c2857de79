//! The ground phases: the hips between the feet, keyed or blended into a flight, and the
//! legs placed by IK on their footholds, heels and ink kept out of the ground.

use super::{Motion, GROUND_TOLERANCE, LIFT_SOFTNESS};
use crate::motion::ease::{smooth, soft_lift, soft_min, wrap};
use crate::motion::flight::Legs;
use crate::motion::ik::two_bone;
use crate::motion::phase::{FootPath, Phase};
use crate::rig::Pose;
use glam::DVec2;

/// How far the legs extend (a fraction of their length) at take-off and touch-down: a straight
/// leg can neither push off nor absorb a landing, its knee would have to turn infinitely fast.
pub(super) const CONTACT_REACH: f64 = 0.9;

/// How far the legs extend (a fraction of their length) at most on the ground.
pub(super) const STAND_REACH: f64 = 0.97;

/// How gently (a fraction of the leg) the keyed hip height gives way to the legs' reach.
pub(super) const SOFT_CAP: f64 = 0.02;

/// The furthest the legs extend (a fraction of their length) when the body is lifted off the
/// ground: short of straight, where the knees would snap.
pub(super) const LIFT_REACH: f64 = 0.985;

/// The most the body is lifted (a fraction of the leg) to keep ink off the ground.
pub(super) const MAX_LIFT: f64 = 0.35;

/// Over how much heel strike (radians, toes up) a foot's sinking blended ink comes to be
/// lifted out of the ground in full.
pub(super) const HEEL_EASE: f64 = 0.05;
impl Motion<'_> {
    /// The hips at a take-off or touch-down at `t`: where the keys have them, but low enough
    /// for the legs to bend.
    pub(super) fn contact_root(&self, t: f64, feet: [FootPath; 2]) -> DVec2 {
        let root = self.keyed_root(t, feet);
        let (foot_at, pitch) = self.feet_at(t, feet);
        DVec2::new(root.x, root.y.min(self.reach_cap(root.x, foot_at, pitch, CONTACT_REACH)))
    }

    /// The legs at `t` in ground phase `j`, with their rates from the side `dir` (-1: before).
    pub(super) fn legs_at(&self, t: f64, j: usize, dir: f64) -> Legs {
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

    /// The pose at `t` in ground phase `i`: keyed, or where a blend has the hips.
    pub(super) fn ground_pose_in(&self, t: f64, i: usize) -> Pose {
        let Some(Phase::Ground { feet, blends, .. }) = self.phases.get(i) else {
            return self.ground_pose(t, self.feet_of(None));
        };
        match blends.iter().find_map(|b| b.at(t)) {
            Some(root) => self.hips_at(t, *feet, root),
            None => self.ground_pose(t, *feet),
        }
    }

    /// The pose at `t` with the hips put at `root`, lifted if ink would go below the ground.
    pub(super) fn hips_at(&self, t: f64, feet: [FootPath; 2], root: DVec2) -> Pose {
        let (foot_at, pitch) = self.feet_at(t, feet);
        let cap = self.reach_cap(root.x, foot_at, pitch, LIFT_REACH);
        self.rooted(t, feet, root, Some(cap))
    }

    /// Each foot's ankle x and lift, and heel raise, at `t`.
    pub(super) fn feet_at(&self, t: f64, feet: [FootPath; 2]) -> ([(f64, f64); 2], [f64; 2]) {
        ([feet[0].at(t), feet[1].at(t)], [self.heels[0].at(t), self.heels[1].at(t)])
    }

    /// The highest the hips can be at `x` with both ankles within `reach` of the legs' length.
    pub(super) fn reach_cap(&self, x: f64, foot_at: [(f64, f64); 2], pitch: [f64; 2], reach: f64) -> f64 {
        self.soft_reach_cap(x, foot_at, pitch, reach, SOFT_CAP * self.geo.leg)
    }

    /// [`Self::reach_cap`] with the passing from one foot to the other softened over `soft` px.
    pub(super) fn soft_reach_cap(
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
    pub(super) fn ground_pose(&self, t: f64, feet: [FootPath; 2]) -> Pose {
        self.hips_at(t, feet, self.keyed_root(t, feet))
    }

    /// Where the keys put the hips on the ground, before any lifting: between the feet at the
    /// keyed height, but low enough for both feet to be in reach.
    pub(super) fn keyed_root(&self, t: f64, feet: [FootPath; 2]) -> DVec2 {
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
    pub(super) fn rooted(&self, t: f64, feet: [FootPath; 2], root: DVec2, max_y: Option<f64>) -> Pose {
        let (foot_at, pitch) = self.feet_at(t, feet);
        self.place_legs(self.keyed(t), root, foot_at, pitch, max_y.unwrap_or(root.y))
    }

    /// Puts the hips at `root`, solves the legs for the feet, and lifts the body if any vertex
    /// would go below the ground — but never above `max_y`, where a planted foot would have
    /// to leave its place.
    pub(super) fn place_legs(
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
    pub(super) fn ankle_target(&self, (x, lift): (f64, f64), pitch: f64) -> DVec2 {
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
    pub(super) fn keep_heels_up(&self, pose: &mut Pose, foot_at: [(f64, f64); 2], pitch: [f64; 2]) {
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

    pub(super) fn solve_leg(&self, pose: &mut Pose, s: usize, at: (f64, f64), pitch: f64) {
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
}
