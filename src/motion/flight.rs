//! Flights: the centre of mass on its arc, the hips' blends into a take-off and out of a
//! touch-down, and the legs' angles where the air meets the ground.

use super::ease::hermite_weights;
use glam::DVec2;

/// A stretch of a ground phase where the hips leave the keyed path for a cubic between two
/// states (position and velocity): into a take-off, arriving at the speed that puts the centre
/// of mass on the flight's arc with the flight's velocity, or out of a touch-down, leaving at
/// the speed the flight arrived with. So a landing does not pop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Blend {
    /// Start, ms.
    pub t0: f64,
    /// End, ms.
    pub t1: f64,
    /// Leads into a take-off at `t1` (else out of a touch-down at `t0`).
    pub takeoff: bool,
    /// Hip position (px) and velocity (px/ms) at the start and at the end; `None` until the
    /// flight next to it is known.
    pub(super) ends: Option<[(DVec2, DVec2); 2]>,
}

impl Blend {
    pub(super) fn new(t0: f64, t1: f64, takeoff: bool) -> Self {
        Self { t0, t1, takeoff, ends: None }
    }

    /// The hips at `t`, if the blend covers it.
    pub(super) fn at(&self, t: f64) -> Option<DVec2> {
        let [(p0, v0), (p1, v1)] = self.ends?;
        if t < self.t0 || t > self.t1 || self.t1 <= self.t0 {
            return None;
        }
        let h = self.t1 - self.t0;
        let w = hermite_weights((t - self.t0) / h);
        Some(p0 * w[0] + v0 * (h * w[1]) + p1 * w[2] + v1 * (h * w[3]))
    }
}

/// Both legs' joint angles (hip, knee, ankle, toes; near side first) at one end of a flight,
/// as the keys' air pose there plus these offsets, and their rates (per ms) as the keys' plus
/// these.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Legs {
    pub(super) offsets: [f64; 8],
    pub(super) rates: [f64; 8],
    /// How far the ink is below the ground there (px, not negative): the feet may be as low
    /// in the air next to it without the body being lifted off its arc.
    pub(super) dip: f64,
}

/// The rise of a flight's height from an end (0) to the apex (1) over `u` in [0, 1]: a cubic
/// leaving the end at slope `s` (per unit of `u`, at most 2) and arriving level. At `s = 2` it
/// is the ballistic half-parabola.
fn rise(u: f64, s: f64) -> f64 {
    1.0 - (1.0 - u) * (1.0 - u) * (1.0 + (2.0 - s) * u)
}

/// The slope of [`rise`] at `u`.
fn rise_slope(u: f64, s: f64) -> f64 {
    (1.0 - u) * (s + 3.0 * (2.0 - s) * u)
}

/// A cubic Hermite over `[0, h]` from `(x0, v0)` to `(x1, v1)`, at `t`: value and slope.
fn hermite(t: f64, h: f64, (x0, v0): (f64, f64), (x1, v1): (f64, f64)) -> (f64, f64) {
    let s = (t / h).clamp(0.0, 1.0);
    let w = hermite_weights(s);
    let x = x0 * w[0] + v0 * h * w[1] + x1 * w[2] + v1 * h * w[3];
    let s2 = s * s;
    let v =
        (x0 - x1) * (6.0 * s2 - 6.0 * s) / h + v0 * (3.0 * s2 - 4.0 * s + 1.0) + v1 * (3.0 * s2 - 2.0 * s);
    (x, v)
}

/// A flight of the centre of mass: take-off at `t0`, apex at `tp`, touch-down at `t1` (ms),
/// through `com` at those times. Ballistic in its timing — the height on two half-parabolas
/// level at the apex, x on one quadratic in time so the horizontal speed does not jump there —
/// unless `ends` slow it where it leaves and meets the ground: an arc drawn too fast for a body
/// to leave the ground at its speed leaves with a share of that velocity, and makes the way up
/// in the air (likewise at touch-down). The horizontal speed gives more than the vertical, so
/// the feet leave the ground more steeply than the arc, never skimming along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flight {
    /// Take-off, apex and touch-down, ms.
    pub times: [f64; 3],
    /// Centre of mass at take-off, apex and touch-down.
    pub com: [DVec2; 3],
    /// The share (in (0, 1]) of the ballistic velocity kept at take-off and at touch-down,
    /// horizontal and vertical.
    pub ends: [[f64; 2]; 2],
}

impl Flight {
    /// A ballistic flight.
    pub(super) fn new(times: [f64; 3], com: [DVec2; 3]) -> Self {
        Self { times, com, ends: [[1.0, 1.0]; 2] }
    }

    /// The ballistic horizontal velocity (px/ms) at `t`: the quadratic through the three
    /// (time, x) points.
    fn lagrange_vx(&self, t: f64) -> f64 {
        let [t0, tp, t1] = self.times;
        let [a, p, b] = self.com;
        let (d0, dp, d1) = ((tp - t0).max(1e-9), (t1 - tp).max(1e-9), (t1 - t0).max(1e-9));
        let l0 = ((t - tp) + (t - t1)) / (d0 * d1);
        let lp = -((t - t0) + (t - t1)) / (d0 * dp);
        let l1 = ((t - t0) + (t - tp)) / (d1 * dp);
        a.x * l0 + p.x * lp + b.x * l1
    }

    /// Position and velocity (px, px/ms) of the centre of mass at `t` ms.
    fn state(&self, t: f64) -> (DVec2, DVec2) {
        let [t0, tp, t1] = self.times;
        let [a, p, b] = self.com;
        let t = t.clamp(t0, t1);
        let (d0, dp) = ((tp - t0).max(1e-9), (t1 - tp).max(1e-9));
        let vp = self.lagrange_vx(tp);
        if t <= tp {
            let u = (t - t0) / d0;
            let s = 2.0 * self.ends[0][1];
            let (x, vx) = hermite(t - t0, d0, (a.x, self.ends[0][0] * self.lagrange_vx(t0)), (p.x, vp));
            let y = a.y + (p.y - a.y) * rise(u, s);
            (DVec2::new(x, y), DVec2::new(vx, (p.y - a.y) * rise_slope(u, s) / d0))
        } else {
            let u = (t - tp) / dp;
            let s = 2.0 * self.ends[1][1];
            let (x, vx) = hermite(t - tp, dp, (p.x, vp), (b.x, self.ends[1][0] * self.lagrange_vx(t1)));
            let y = b.y + (p.y - b.y) * rise(1.0 - u, s);
            (DVec2::new(x, y), DVec2::new(vx, -(p.y - b.y) * rise_slope(1.0 - u, s) / dp))
        }
    }

    /// The centre of mass at `t` ms.
    pub(super) fn at(&self, t: f64) -> DVec2 {
        self.state(t).0
    }

    /// The centre of mass's velocity (px/ms) at `t` ms.
    pub(super) fn velocity(&self, t: f64) -> DVec2 {
        self.state(t).1
    }

    /// Slows the ends so that the body leaves and meets the ground at no more than
    /// `max_speed` (px/ms): the foot is still there, so that is how fast it moves relative to
    /// the hips. `hips(end, v)` is how fast the hips move at end 0 (take-off) or 1 (touch-down)
    /// when the centre of mass moves at `v`: the bound holds for both.
    pub(super) fn limit_end_speeds(&mut self, max_speed: f64, hips: impl Fn(usize, DVec2) -> f64) {
        self.ends = [[1.0, 1.0]; 2];
        let [t0, _, t1] = self.times;
        for (k, t) in [t0, t1].into_iter().enumerate() {
            let v = self.velocity(t);
            // Horizontal share `s`, vertical `√s`: the speed falls as `s` does.
            let speed = |s: f64| {
                let v = v * DVec2::new(s, s.sqrt());
                v.length().max(hips(k, v))
            };
            if speed(1.0) <= max_speed {
                continue;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..40 {
                let mid = (lo + hi) / 2.0;
                if speed(mid) > max_speed {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            self.ends[k] = [lo.max(1e-3), lo.max(1e-3).sqrt()];
        }
    }
}

/// How many evenly spaced times a [`Spin`]'s pace is tabled at.
const SPIN_SAMPLES: usize = 96;

/// The share of a spin's duration at each end over which it speeds up from rest and slows to
/// rest again.
pub(super) const SPIN_EASE: f64 = 0.15;

/// A flip's turn over its flight, from rest at take-off to rest at touch-down: paced so that
/// the body turns fast when it is tucked and slowly when it is open, and the farthest joint
/// from the hips moves at one speed through the middle of the turn, the least the drawn time
/// allows.
#[derive(Clone, Debug, PartialEq)]
pub struct Spin {
    /// Start and end, ms.
    pub t0: f64,
    /// End, ms.
    pub t1: f64,
    /// Total angle, radians, counterclockwise positive.
    pub total: f64,
    /// The share of the turn made at [`SPIN_SAMPLES`] evenly spaced times from `t0` to `t1`;
    /// empty until paced (then the turn eases in and out on a smoothstep).
    progress: Vec<f64>,
}

impl Spin {
    pub(super) fn new(t0: f64, t1: f64, total: f64) -> Self {
        Self { t0, t1, total, progress: Vec::new() }
    }

    /// The hips' angle at `t` ms.
    #[must_use]
    pub fn angle(&self, t: f64) -> f64 {
        let u = ((t - self.t0) / (self.t1 - self.t0).max(1e-9)).clamp(0.0, 1.0);
        if self.progress.len() < 2 {
            return self.total * super::ease::smooth(u);
        }
        let x = u * (self.progress.len() - 1) as f64;
        let k = (x.floor() as usize).min(self.progress.len() - 2);
        let f = x - k as f64;
        self.total * (self.progress[k] + (self.progress[k + 1] - self.progress[k]) * f)
    }

    /// The times (ms) at which [`Spin::pace`] takes the room to turn.
    pub(super) fn sample_times(&self) -> Vec<f64> {
        let dt = (self.t1 - self.t0) / (SPIN_SAMPLES - 1) as f64;
        (0..SPIN_SAMPLES).map(|k| self.t0 + k as f64 * dt).collect()
    }

    /// Paces the turn by `room`, at each of [`Spin::sample_times`] how fast the body may turn
    /// there (any unit; the inverse of the farthest joint's distance from the hips moves that
    /// joint at one speed): the turn's rate goes as the ease in and out times the room.
    pub(super) fn pace(&mut self, room: &[f64]) {
        let n = room.len();
        if n < 2 {
            return;
        }
        let rate = |k: usize| {
            let u = k as f64 / (n - 1) as f64;
            super::ease::smooth(u / SPIN_EASE) * super::ease::smooth((1.0 - u) / SPIN_EASE) * room[k]
        };
        let rates: Vec<f64> = (0..n).map(rate).collect();
        let mut progress = Vec::with_capacity(n);
        let mut sum = 0.0;
        progress.push(0.0);
        for k in 1..n {
            sum += (rates[k - 1] + rates[k]) / 2.0;
            progress.push(sum);
        }
        if sum > 0.0 && sum.is_finite() {
            self.progress = progress.into_iter().map(|p| p / sum).collect();
        }
    }
}
