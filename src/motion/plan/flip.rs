//! Jumps and flips: their stages over the flight, and the time a flip needs to turn.

use super::Planner;
use crate::doodle::{Direction, Kind, Segment};
use crate::motion::flight::{Blend, Flight, Legs, Spin};
use crate::motion::keyframes::{Ch, Family, Movement, Stage};
use crate::motion::phase::{Key, Phase};
use glam::DVec2;
use std::f64::consts::TAU;

/// The fastest a flip turns the joint farthest from the hips, in character heights a second
/// (about 13 m/s at 1.75 m), when the drawn time allows.
const SPIN_SPEED: f64 = 7.5;

/// A flip's average turning speed over its flight as a share of its fastest: the turn eases
/// in and out and goes slower where the body is open. Its ground stages shrink for air
/// enough to turn at it, and a flip that would need them shorter still is given more time.
const SPIN_EFFICIENCY: f64 = 0.65;

/// [`SPIN_EFFICIENCY`] as the tuck of a quick flip is worked out: lower, so that it tucks
/// tight enough for the turn's uneven pace.
const TUCK_SPIN_EFFICIENCY: f64 = 0.5;

/// The stages of a jump or flip spent on the ground.
const FLIP_GROUND_STAGES: [Stage; 5] =
    [Stage::Anticipate, Stage::Crouch, Stage::Launch, Stage::Landing, Stage::FollowThrough];

/// The least share of their drawn time a quick flip's ground stages keep.
const MIN_GROUND_SCALE: f64 = 0.2;

/// A flip given more time than drawn gets this much more than it takes tucked tight, for the
/// turn's uneven pace…
const QUICK_FLIP_MARGIN: f64 = 1.1;

/// …and its apex comes no nearer than this share of its time to either end.
const SLOWED_APEX_MARGIN: f64 = 0.4;

/// The tightest tuck of a flip drawn too quick to turn open: the back rounded and the head
/// down to the knees, the hands on the shins (degrees of flexion per channel).
const TIGHT_TUCK: [(Ch, f64); 6] = [
    (Ch::Spine, 60.0),
    (Ch::Chest, 50.0),
    (Ch::Neck, 30.0),
    (Ch::Head, 20.0),
    (Ch::SwingShoulder, 45.0),
    (Ch::SwingElbow, 115.0),
];

/// About how far the farthest joint reaches from the hips in [`TIGHT_TUCK`], as a share of
/// the reference pose's reach.
const TIGHT_TUCK_REACH: f64 = 0.6;

impl Planner<'_> {
    /// How long (ms) flip `s` takes to turn in the air with its body open: its farthest
    /// joint at [`SPIN_SPEED`] on average `efficiency` of the time.
    fn flip_turn_time(&self, s: &Segment, efficiency: f64) -> f64 {
        let g = self.geo;
        let turn = TAU * f64::from(s.rotations);
        turn * g.reach.max(1e-9) / (SPIN_SPEED * g.height.max(1e-9) / 1000.0 * efficiency)
    }

    /// A flip's time (ms) from `t0` over its apex at `tp` to `t1`: in the air, and on the
    /// ground in the stages that may shrink.
    fn flip_air(&self, t0: f64, tp: f64, t1: f64) -> (f64, f64) {
        let air = |movement: Movement, d: f64| {
            let on_ground = self.kf.timing(movement).share(&FLIP_GROUND_STAGES);
            (d * (1.0 - on_ground), d * on_ground)
        };
        let ((a_air, a_ground), (d_air, d_ground)) =
            (air(Movement::FlipAscent, tp - t0), air(Movement::FlipDescent, t1 - tp));
        (a_air + d_air, a_ground + d_ground)
    }

    /// How long (ms) flip `s`, drawn from `t0` over its apex at `tp` to `t1`, must last for
    /// the body to turn it tucked tight, if that is longer than drawn; and the share of that
    /// time its apex comes at.
    pub(super) fn flip_needs(&self, s: &Segment, t0: f64, tp: f64, t1: f64) -> Option<(f64, f64)> {
        if !matches!(s.kind, Kind::FrontFlip | Kind::BackFlip) {
            return None;
        }
        let need = self.flip_turn_time(s, SPIN_EFFICIENCY) * TIGHT_TUCK_REACH;
        let drawn = t1 - t0;
        // Drawn in time enough, its ground stages as short as they go.
        let (air, ground) = self.flip_air(t0, tp, t1);
        if air + ground * (1.0 - MIN_GROUND_SCALE) >= need {
            return None;
        }
        let need = need * QUICK_FLIP_MARGIN;
        // Else its drawn timing is given up for a body's own: the apex no nearer either end
        // than a flip has it, and air enough with the ground stages at their full share (the
        // planning shrinks them as it needs; given less, the legs fold and push faster than
        // the limb bound). The air scales with the length.
        let share = if drawn > 1e-6 { (tp - t0) / drawn } else { 0.5 };
        let share = share.clamp(SLOWED_APEX_MARGIN, 1.0 - SLOWED_APEX_MARGIN);
        let (air, _) = self.flip_air(0.0, share, 1.0);
        (air > 0.0).then(|| ((need / air).max(drawn), share))
    }

    pub(super) fn airborne(&mut self, s: &Segment, t0: f64, tp: f64, t1: f64, peak: DVec2, landing_x: f64) {
        let g = self.geo;
        let flip = matches!(s.kind, Kind::FrontFlip | Kind::BackFlip);
        let (up, down, family) = if flip {
            (Movement::FlipAscent, Movement::FlipDescent, Family::Flip)
        } else {
            (Movement::JumpAscent, Movement::JumpDescent, Family::Jump)
        };
        // A flip drawn too quick to turn in the air at a speed a body can turn at leaves the
        // ground sooner and meets it later: the ground stages shrink, to a fifth at most.
        let ground_stages = FLIP_GROUND_STAGES;
        // And if even that air is too short, it tucks tighter in the curl and the spin,
        // bringing the head and hands in towards the hips.
        let (mut scale, mut tuck) = (1.0, 0.0);
        if flip {
            let (air, ground) = self.flip_air(t0, tp, t1);
            let max_speed = SPIN_SPEED * g.height / 1000.0;
            let need = self.flip_turn_time(s, SPIN_EFFICIENCY);
            if need > air && ground > 0.0 {
                scale = (1.0 - (need - air) / ground).clamp(MIN_GROUND_SCALE, 1.0);
            }
            let in_air = air + ground * (1.0 - scale);
            let speed = max_speed * self.flip_turn_time(s, TUCK_SPIN_EFFICIENCY) / in_air.max(1e-9);
            if speed > max_speed {
                tuck = ((speed - max_speed) / (speed * (1.0 - TIGHT_TUCK_REACH))).clamp(0.0, 1.0);
            }
        }
        let ascent = self.stage_bounds_scaled(up, t0, tp, &ground_stages, scale);
        self.stages.pop();
        let descent = self.stage_bounds_scaled(down, tp, t1, &ground_stages, scale);
        // Leave the ground at the end of the launch, touch down at the end of the first
        // descent stage that is not in the air (the one before landing).
        let launch = ascent.iter().find(|x| x.0 == Stage::Launch).map_or((t0, t0), |x| (x.1, x.2));
        let landing = descent.iter().find(|x| x.0 == Stage::Landing).map_or((t1, t1), |x| (x.1, x.2));
        let (launch_end, touch) = (launch.1, landing.0);
        let fall = (peak.y - 0.0).max(0.0) / g.leg;
        let far_offset = self.kf.far_offset;
        let tucked = |stage: Stage| {
            let mut pose = self.kf.pose_or_stand(family, stage).clone();
            for (c, deg) in TIGHT_TUCK {
                let a = &mut pose.angles[c as usize];
                *a += (deg - *a) * tuck;
            }
            pose
        };
        for (name, _, b) in ascent.iter().chain(descent.iter()) {
            let mut pose = self.kf.pose_or_stand(family, *name).clone();
            if tuck > 0.0 {
                // The ascent's reach up and the uncurl's opening out go towards the tuck too:
                // a hurried flip goes straight into its tuck and opens late.
                let toward = match name {
                    Stage::Curl | Stage::Spin => Some((tucked(*name), 1.0)),
                    Stage::Ascent => Some((tucked(Stage::Curl), tuck)),
                    Stage::Uncurl => Some((tucked(Stage::Spin), 0.5 * tuck)),
                    _ => None,
                };
                if let Some((target, w)) = toward {
                    for (a, b) in pose.angles.iter_mut().zip(target.angles) {
                        *a += (b - *a) * w;
                    }
                }
            }
            let extra = -pose.crouch_per_leg * fall;
            self.keys.push(Key { t: *b, pose, swing: None, far_offset, extra_height: extra });
        }
        // Before: feet planted where they are.
        let before = self.planted();
        self.phases.push(Phase::Ground {
            t0,
            t1: launch_end,
            feet: before,
            blends: vec![Blend::new(launch.0, launch.1, true)],
        });
        // In the air.
        // A flip turns over the whole flight (paced once the poses are known).
        let spin = flip.then(|| {
            // Clockwise on screen (a front flip) is a negative turn.
            let sense = if s.kind == Kind::FrontFlip { -1.0 } else { 1.0 };
            Spin::new(launch_end, touch, sense * TAU * f64::from(s.rotations))
        });
        let apex = DVec2::new(peak.x, peak.y + g.com_rest.y + g.hip_y);
        self.phases.push(Phase::Air {
            flight: Flight::new([launch_end, tp, touch], [DVec2::ZERO, apex, DVec2::ZERO]),
            spin,
            legs: Box::new([Legs::default(); 2]),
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
        self.phases.push(Phase::Ground {
            t0: touch,
            t1,
            feet: after,
            blends: vec![Blend::new(landing.0, landing.1, false)],
        });
        self.after_step = false;
    }
}
