//! A hand drawing a path: a bell-shaped pen speed, tablet sampling, wobble and tremor.

use super::Rng;
use glam::DVec2;

/// How the hand draws.
#[derive(Clone, Debug)]
pub struct Hand {
    /// Tablet sampling rate, Hz. Default: 120.
    pub rate_hz: f64,
    /// Mean pen speed, px/s. Default: 350.
    pub speed: f64,
    /// Slow wobble across the path, px. Default: 1.0.
    pub wobble: f64,
    /// Sample-to-sample tremor, px. Default: 0.25.
    pub tremor: f64,
}

impl Default for Hand {
    fn default() -> Self {
        Self { rate_hz: 120.0, speed: 350.0, wobble: 1.0, tremor: 0.25 }
    }
}

/// A pen sample: position and time in ms.
pub type Sample = (DVec2, f64);

fn cumulative(path: &[DVec2]) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out = Vec::with_capacity(path.len());
    for (i, p) in path.iter().enumerate() {
        if i > 0 {
            acc += p.distance(path[i - 1]);
        }
        out.push(acc);
    }
    out
}

/// The point at arc length `s` along `path`.
#[must_use]
pub fn at_length(path: &[DVec2], cum: &[f64], s: f64) -> DVec2 {
    let i = cum.partition_point(|&c| c < s).clamp(1, path.len().max(2) - 1);
    if path.len() < 2 {
        return path[0];
    }
    let (a, b) = (cum[i - 1], cum[i]);
    let f = if b > a { ((s - a) / (b - a)).clamp(0.0, 1.0) } else { 0.0 };
    path[i - 1].lerp(path[i], f)
}

impl Hand {
    /// Draws a dense polyline starting at `t0` ms with the hand's mean speed; the speed follows
    /// a minimum-jerk profile (slow at both ends).
    pub fn draw(&self, path: &[DVec2], t0: f64, rng: &mut Rng) -> Vec<Sample> {
        let cum = cumulative(path);
        let len = cum.last().copied().unwrap_or(0.0);
        let duration = (len / self.speed * 1000.0).max(60.0);
        self.draw_timed(path, &cum, t0, duration, 1.0, rng)
    }

    /// Draws `path` over exactly `duration` ms as part of a longer gesture: the pen slows
    /// toward the ends but does not stop (`ease` 0 is constant speed, 1 is a full stop).
    pub fn draw_for(&self, path: &[DVec2], t0: f64, duration: f64, ease: f64, rng: &mut Rng) -> Vec<Sample> {
        let cum = cumulative(path);
        self.draw_timed(path, &cum, t0, duration, ease, rng)
    }

    fn draw_timed(
        &self,
        path: &[DVec2],
        cum: &[f64],
        t0: f64,
        duration: f64,
        ease: f64,
        rng: &mut Rng,
    ) -> Vec<Sample> {
        let len = cum.last().copied().unwrap_or(0.0);
        let dt = 1000.0 / self.rate_hz;
        let n = ((duration / dt).ceil() as usize).max(2);
        let (ph1, ph2) = (rng.range(0.0, 6.3), rng.range(0.0, 6.3));
        // Short flicks wobble less than long strokes.
        let wobble_amp = self.wobble * (len / 200.0).min(1.0);
        let cycles = rng.range(1.0, 3.0);
        let mut out = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let u = k as f64 / n as f64;
            // Minimum-jerk position profile s(u) = 10u³ − 15u⁴ + 6u⁵, eased toward constant speed.
            let jerk = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
            let s = len * (ease * jerk + (1.0 - ease) * u);
            let p = at_length(path, cum, s);
            let ahead = at_length(path, cum, (s + 1.0).min(len));
            let behind = at_length(path, cum, (s - 1.0).max(0.0));
            let tangent = (ahead - behind).normalize_or_zero();
            let normal = DVec2::new(-tangent.y, tangent.x);
            let wobble = wobble_amp
                * ((u * cycles * std::f64::consts::TAU + ph1).sin() * 0.7 + (u * 5.3 + ph2).sin() * 0.3);
            let tremor = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * self.tremor;
            out.push((p + normal * wobble + tremor, t0 + duration * u));
        }
        out
    }

    /// The pen resting at `p` for `duration` ms: the tablet keeps sampling a trembling pen.
    pub fn hold(&self, p: DVec2, t0: f64, duration: f64, rng: &mut Rng) -> Vec<Sample> {
        let dt = 1000.0 / self.rate_hz;
        let n = (duration / dt).round().max(1.0) as usize;
        (1..=n)
            .map(|k| {
                let jitter = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * self.tremor;
                (p + jitter, t0 + duration * k as f64 / n as f64)
            })
            .collect()
    }
}
