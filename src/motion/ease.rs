//! Easing curves and angle arithmetic shared by the planner, the flights and the timeline.

use std::f64::consts::TAU;

/// How far to lift for ink `x` below where it may be: nothing for `x <= 0`, then a parabola
/// over `k` easing into `x - k / 2`, so the lift has no kink.
pub(super) fn soft_lift(x: f64, k: f64) -> f64 {
    if x <= 0.0 {
        0.0
    } else if x < k {
        x * x / (2.0 * k)
    } else {
        x - k / 2.0
    }
}

/// Below both `a` and `b`, and within `k / 2` of the lesser, with no kink where they cross.
pub(super) fn soft_min(a: f64, b: f64, k: f64) -> f64 {
    (a + b - ((a - b) * (a - b) + k * k).sqrt()) / 2.0
}

/// Smoothstep of `u` clamped to [0, 1]: 0 to 1 with no slope at either end.
pub(super) fn smooth(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * (3.0 - 2.0 * u)
}

/// A cubic that starts at `d` with slope `m` (per unit of `u`) and comes to rest at 0 at
/// `u = 1`.
pub(super) fn ease_out(u: f64, d: f64, m: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    let r = 1.0 - u;
    d * r * r * (1.0 + 2.0 * u) + m * u * r * r
}

pub(super) fn wrap(a: f64) -> f64 {
    let mut a = a % TAU;
    if a > std::f64::consts::PI {
        a -= TAU;
    } else if a < -std::f64::consts::PI {
        a += TAU;
    }
    a
}

/// The cubic Hermite weights at `s` in [0, 1] of the start value, the start slope (per unit of
/// `s`), the end value and the end slope.
pub(super) fn hermite_weights(s: f64) -> [f64; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2]
}
