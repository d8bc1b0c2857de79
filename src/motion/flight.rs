//! Flights: the centre of mass on its arc, the hips' blends into a take-off and out of a
//! touch-down, and the legs' angles where the air meets the ground.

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
        let s = (t - self.t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        Some(
            p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
                + v0 * (h * (s3 - 2.0 * s2 + s))
                + p1 * (3.0 * s2 - 2.0 * s3)
                + v1 * (h * (s3 - s2)),
        )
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

/// The centre of mass in flight: the height on two half-parabolas in time, vertex at the apex;
/// x through take-off, apex and touch-down at their times on one quadratic in time, so the
/// horizontal speed does not jump at the apex.
pub(super) fn flight(t: f64, t0: f64, tp: f64, t1: f64, com: &[DVec2; 3]) -> DVec2 {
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

/// The centre of mass's velocity (px/ms) at `t` on [`flight`]'s path.
pub(super) fn flight_velocity(t: f64, t0: f64, tp: f64, t1: f64, com: &[DVec2; 3]) -> DVec2 {
    let [a, p, b] = *com;
    let t = t.clamp(t0, t1);
    let (d0, dp, d1) = ((tp - t0).max(1e-9), (t1 - tp).max(1e-9), (t1 - t0).max(1e-9));
    let vy = if t <= tp {
        2.0 * (p.y - a.y) * (tp - t) / (d0 * d0)
    } else {
        -2.0 * (p.y - b.y) * (t - tp) / (dp * dp)
    };
    let l0 = ((t - tp) + (t - t1)) / (d0 * d1);
    let lp = -((t - t0) + (t - t1)) / (d0 * dp);
    let l1 = ((t - t0) + (t - tp)) / (d1 * dp);
    DVec2::new(a.x * l0 + p.x * lp + b.x * l1, vy)
}
