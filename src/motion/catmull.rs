//! Catmull-Rom interpolation of keyframed channels with uneven key times: Hermite pieces whose
//! tangents are the centred finite differences of the neighbouring keys, so a channel is
//! continuous in value and in slope through every key.

/// A channel of values at increasing times.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    times: Vec<f64>,
    values: Vec<f64>,
    monotone: bool,
}

impl Channel {
    /// A channel from keys; times must increase (equal times keep the later key).
    #[must_use]
    pub fn new(keys: &[(f64, f64)]) -> Self {
        let mut times: Vec<f64> = Vec::with_capacity(keys.len());
        let mut values: Vec<f64> = Vec::with_capacity(keys.len());
        for &(t, v) in keys {
            if let Some(&last) = times.last() {
                if t <= last {
                    if let Some(x) = values.last_mut() {
                        *x = v;
                    }
                    continue;
                }
            }
            times.push(t);
            values.push(v);
        }
        Self { times, values, monotone: false }
    }

    /// A channel that never overshoots its keys: where the keys turn or rest, the slope there
    /// is zero, and elsewhere the Catmull-Rom slope is limited (Fritsch–Carlson), so a run of
    /// equal keys holds its value exactly. For quantities whose sign matters, such as which
    /// end of a foot it stands on.
    #[must_use]
    pub fn monotone(keys: &[(f64, f64)]) -> Self {
        Self { monotone: true, ..Self::new(keys) }
    }

    /// The tangent at key `i`: centred difference, one-sided at the ends.
    fn tangent(&self, i: usize) -> f64 {
        let n = self.times.len();
        if n < 2 {
            return 0.0;
        }
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let centred = (self.values[b] - self.values[a]) / (self.times[b] - self.times[a]);
        if !self.monotone {
            return centred;
        }
        let slope = |j: usize| (self.values[j + 1] - self.values[j]) / (self.times[j + 1] - self.times[j]);
        let (before, after) = (slope(a), slope(b - 1));
        if i == 0 || i == n - 1 || before * after <= 0.0 {
            return 0.0;
        }
        let limit = 3.0 * before.abs().min(after.abs());
        centred.clamp(-limit, limit)
    }

    /// The value at `t`, held constant outside the keys.
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        let n = self.times.len();
        if n == 0 {
            return 0.0;
        }
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let i = self.times.partition_point(|&k| k <= t) - 1;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let h = t1 - t0;
        let s = (t - t0) / h;
        let (p0, p1) = (self.values[i], self.values[i + 1]);
        let (m0, m1) = (self.tangent(i) * h, self.tangent(i + 1) * h);
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * p0
            + (s3 - 2.0 * s2 + s) * m0
            + (-2.0 * s3 + 3.0 * s2) * p1
            + (s3 - s2) * m1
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
    fn reproduces_a_straight_line() {
        let c = Channel::new(&[(0.0, 0.0), (1.0, 2.0), (3.0, 6.0)]);
        for k in 0..30 {
            let t = k as f64 * 0.1;
            assert_approx_eq!(c.at(t), 2.0 * t, 1e-12);
        }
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
