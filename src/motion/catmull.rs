//! Catmull-Rom interpolation of keyframed channels with uneven key times: Hermite pieces whose
//! tangents are the centred finite differences of the neighbouring keys, so a channel is
//! continuous in value and in slope through every key.

/// Channels keyed at the same increasing times, evaluated together: one search for the key
/// and one set of Hermite weights serve them all.
#[derive(Clone, Debug, PartialEq)]
pub struct Channels {
    times: Vec<f64>,
    /// Per key, one value per channel.
    values: Vec<Vec<f64>>,
    /// The slope of each channel at each key, worked out once.
    slopes: Vec<Vec<f64>>,
}

impl Channels {
    /// Channels from keys, each a time and one value per channel; times must increase (equal
    /// times keep the later key). A channel marked `monotone` never overshoots its keys:
    /// where they turn or rest its slope is zero, elsewhere the Catmull-Rom slope is limited
    /// (Fritsch–Carlson), so a run of equal keys holds its value exactly — for quantities whose
    /// sign matters, such as which end of a foot it stands on.
    #[must_use]
    pub fn new(keys: &[(f64, Vec<f64>)], monotone: &[bool]) -> Self {
        let mut times: Vec<f64> = Vec::with_capacity(keys.len());
        let mut values: Vec<Vec<f64>> = Vec::with_capacity(keys.len());
        for (t, v) in keys {
            match times.last() {
                Some(&last) if *t <= last => *values.last_mut().expect("a value per time") = v.clone(),
                _ => {
                    times.push(*t);
                    values.push(v.clone());
                }
            }
        }
        let width = values.first().map_or(0, Vec::len);
        let mut c = Self { times, values, slopes: Vec::new() };
        c.slopes = (0..c.times.len())
            .map(|i| (0..width).map(|k| c.tangent(i, k, monotone.get(k).copied().unwrap_or(false))).collect())
            .collect();
        c
    }

    /// The tangent of channel `k` at key `i`: centred difference; zero at the ends, so the
    /// channels start and end at rest.
    fn tangent(&self, i: usize, k: usize, monotone: bool) -> f64 {
        let n = self.times.len();
        if n < 2 || i == 0 || i == n - 1 {
            return 0.0;
        }
        let v = |j: usize| self.values[j][k];
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let centred = (v(b) - v(a)) / (self.times[b] - self.times[a]);
        if !monotone {
            return centred;
        }
        let slope = |j: usize| (v(j + 1) - v(j)) / (self.times[j + 1] - self.times[j]);
        let (before, after) = (slope(a), slope(b - 1));
        if i == 0 || i == n - 1 || before * after <= 0.0 {
            return 0.0;
        }
        let limit = 3.0 * before.abs().min(after.abs());
        centred.clamp(-limit, limit)
    }

    /// Where `t` falls: a key and the Hermite weights of its value and slope and the next
    /// key's, or just a key when `t` is outside them (held constant there).
    fn locate(&self, t: f64) -> Option<(usize, [f64; 5])> {
        let n = self.times.len();
        if n == 0 {
            return None;
        }
        if t <= self.times[0] {
            return Some((0, [1.0, 0.0, 0.0, 0.0, 0.0]));
        }
        if t >= self.times[n - 1] {
            return Some((n - 1, [1.0, 0.0, 0.0, 0.0, 0.0]));
        }
        let i = self.times.partition_point(|&k| k <= t) - 1;
        let h = self.times[i + 1] - self.times[i];
        let [a, b, c, d] = super::ease::hermite_weights((t - self.times[i]) / h);
        Some((i, [a, b, c, d, h]))
    }

    /// Channel `k` at key `i` with the weights and interval length `w` from [`Self::locate`].
    #[inline]
    fn blend(&self, i: usize, w: [f64; 5], k: usize) -> f64 {
        if w[4] == 0.0 {
            return self.values[i][k];
        }
        let (p0, p1) = (self.values[i][k], self.values[i + 1][k]);
        let (m0, m1) = (self.slopes[i][k] * w[4], self.slopes[i + 1][k] * w[4]);
        w[0] * p0 + w[1] * m0 + w[2] * p1 + w[3] * m1
    }

    /// Every channel's value at `t` into `out` (0 with no keys).
    pub fn all_at(&self, t: f64, out: &mut [f64]) {
        match self.locate(t) {
            None => out.fill(0.0),
            Some((i, w)) if w[4] == 0.0 => {
                for (x, v) in out.iter_mut().zip(&self.values[i]) {
                    *x = *v;
                }
            }
            Some((i, w)) => {
                let (v0, v1) = (&self.values[i], &self.values[i + 1]);
                let (s0, s1) = (&self.slopes[i], &self.slopes[i + 1]);
                for (k, x) in out.iter_mut().enumerate().take(v0.len()) {
                    *x = w[0] * v0[k] + w[1] * (s0[k] * w[4]) + w[2] * v1[k] + w[3] * (s1[k] * w[4]);
                }
            }
        }
    }

    /// Channel `k`'s value at `t` (0 with no keys).
    #[must_use]
    pub fn at(&self, t: f64, k: usize) -> f64 {
        self.locate(t).map_or(0.0, |(i, w)| self.blend(i, w, k))
    }
}

/// One channel of values at increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel(Channels);

impl Channel {
    /// A channel from keys; times must increase (equal times keep the later key).
    #[must_use]
    pub fn new(keys: &[(f64, f64)]) -> Self {
        Self::with(keys, false)
    }

    /// A channel that never overshoots its keys (see [`Channels::new`]).
    #[must_use]
    pub fn monotone(keys: &[(f64, f64)]) -> Self {
        Self::with(keys, true)
    }

    fn with(keys: &[(f64, f64)], monotone: bool) -> Self {
        let rows: Vec<(f64, Vec<f64>)> = keys.iter().map(|&(t, v)| (t, vec![v])).collect();
        Self(Channels::new(&rows, &[monotone]))
    }

    /// The value at `t`, held constant outside the keys.
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        self.0.at(t, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assert_approx_eq;

    #[test]
    fn passes_through_keys() {
        let c = Channel::new(&[(0.0, 1.0), (1.0, 3.0), (2.5, -2.0), (4.0, 0.0)]);
        assert_approx_eq!(c.at(0.0), 1.0, 1e-12);
        assert_approx_eq!(c.at(1.0), 3.0, 1e-12);
        assert_approx_eq!(c.at(2.5), -2.0, 1e-12);
        assert_approx_eq!(c.at(4.0), 0.0, 1e-12);
    }

    #[test]
    fn slope_at_keys_matches_centred_differences() {
        let keys = [(0.0, 1.0), (1.0, 3.0), (2.5, -2.0), (4.0, 0.0)];
        let c = Channel::new(&keys);
        let h = 1e-6;
        for i in 1..3 {
            let (t, _) = keys[i];
            let numeric = (c.at(t + h) - c.at(t - h)) / (2.0 * h);
            let expected = (keys[i + 1].1 - keys[i - 1].1) / (keys[i + 1].0 - keys[i - 1].0);
            assert_approx_eq!(numeric, expected, 1e-5);
            // And the slope is continuous: the same from both sides.
            let left = (c.at(t) - c.at(t - h)) / h;
            let right = (c.at(t + h) - c.at(t)) / h;
            assert_approx_eq!(left, right, 1e-4);
        }
    }

    #[test]
    fn channels_together_match_channels_alone() {
        let rows: Vec<(f64, Vec<f64>)> =
            [(0.0, 1.0, 0.0), (1.0, 3.0, 2.0), (2.5, -2.0, 2.0), (4.0, 0.0, -1.0), (4.0, 0.5, -3.0)]
                .iter()
                .map(|&(t, a, b)| (t, vec![a, b]))
                .collect();
        let both = Channels::new(&rows, &[false, true]);
        let a = Channel::new(&rows.iter().map(|(t, v)| (*t, v[0])).collect::<Vec<_>>());
        let b = Channel::monotone(&rows.iter().map(|(t, v)| (*t, v[1])).collect::<Vec<_>>());
        let mut out = [0.0; 2];
        for k in -10..60 {
            let t = k as f64 * 0.1;
            both.all_at(t, &mut out);
            assert_eq!(out, [a.at(t), b.at(t)], "at {t}");
            assert_eq!(both.at(t, 1), b.at(t));
        }
        // The later of two keys at one time wins.
        assert_eq!(a.at(4.0), 0.5);
    }

    #[test]
    fn reproduces_a_straight_line_between_its_ends() {
        // The first and last keys start and end at rest; between the inner keys a line stays
        // a line.
        let c = Channel::new(&[(0.0, 0.0), (1.0, 2.0), (3.0, 6.0), (4.0, 8.0)]);
        for k in 10..=30 {
            let t = k as f64 * 0.1;
            assert_approx_eq!(c.at(t), 2.0 * t, 1e-12);
        }
        let h = 1e-6;
        assert_approx_eq!((c.at(h) - c.at(0.0)) / h, 0.0, 1e-4);
        assert_approx_eq!((c.at(4.0) - c.at(4.0 - h)) / h, 0.0, 1e-4);
    }

    #[test]
    fn monotone_never_overshoots_and_holds_runs() {
        let keys =
            [(0.0, 15.0), (1.0, 20.0), (2.0, 0.0), (3.5, 0.0), (4.0, -10.0), (5.0, -10.0), (6.0, 25.0)];
        let c = Channel::monotone(&keys);
        for w in keys.windows(2) {
            let (lo, hi) = (w[0].1.min(w[1].1), w[0].1.max(w[1].1));
            let mut t = w[0].0;
            while t <= w[1].0 {
                let v = c.at(t);
                assert!(v >= lo - 1e-9 && v <= hi + 1e-9, "{v} outside {lo}..{hi} at {t}");
                t += 0.01;
            }
        }
        // A run of equal keys is held exactly, with no slope at either end.
        assert_eq!(c.at(2.7), 0.0);
        let h = 1e-6;
        assert_approx_eq!((c.at(2.0 + h) - c.at(2.0 - h)) / (2.0 * h), 0.0, 1e-4);
        // Through a monotone run the slope stays continuous.
        let m = Channel::monotone(&[(0.0, 0.0), (1.0, 1.0), (2.0, 3.0), (3.0, 4.0)]);
        let left = (m.at(1.0) - m.at(1.0 - h)) / h;
        let right = (m.at(1.0 + h) - m.at(1.0)) / h;
        assert_approx_eq!(left, right, 1e-4);
        // The ordinary channel does overshoot there, which is why this one exists.
        let plain = Channel::new(&keys);
        assert!((0..100).any(|k| plain.at(2.0 + k as f64 * 0.015) > 1e-3));
    }
}
