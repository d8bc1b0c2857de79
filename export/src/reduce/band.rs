//! Keys whose values are free within bands, for channels that turn about one axis.

use super::channel::MAX_SPAN;
use glam::{Quat, Vec3};

/// How many values across the slopes' range [`band_fit`] tries for each key, besides the
/// nearest the sample's.
pub(super) const LOOKAHEAD: usize = 5;

/// Keys for a channel of `D` components in which sample `k` may stray `band(k)` (per
/// component), their values free within the bands: the interpolation between two keys needs
/// only to pass within every band between them, not through the samples at its ends.
///
/// Greedy and linear in the samples: from the last key's value, the slopes that keep every
/// band so far form an interval per component that narrows sample by sample; the key goes at
/// the last sample before it closes (nor past a sample that must stay, nor [`MAX_SPAN`]
/// samples, nor `max_delta` from the last key). Its value is the one of [`LOOKAHEAD`] across
/// the slopes' range from which the next key reaches furthest; at a sample that must stay, the
/// one nearest the sample's. A key at a pinned sample (where something stands still: keys off
/// the samples would wobble it from key to key) is the sample's own value, or goes sooner. `exact(a, b, va, vb)` says whether keys `va` at sample
/// `a` and `vb` at `b` hold as readers interpolate them; where they do not (a wide turn,
/// which some readers do not interpolate linearly), the key comes a sample sooner. A last pass
/// drops each key that its neighbours' line holds after all.
pub(super) fn band_fit<const D: usize>(
    times: &[f32],
    y: &[[f64; D]],
    band: impl Fn(usize) -> [f64; D],
    keep: &[bool],
    pin: &[bool],
    max_delta: f64,
    exact: impl Fn(usize, usize, &[f64; D], &[f64; D]) -> bool,
) -> (Vec<usize>, Vec<[f64; D]>) {
    let n = y.len();
    if n <= 2 {
        return ((0..n).collect(), y.to_vec());
    }
    let mut next_keep = vec![n - 1; n];
    for k in (0..n - 1).rev() {
        next_keep[k] = if k + 1 < n - 1 && keep[k + 1] { k + 1 } else { next_keep[k + 1] };
    }
    let t = |k: usize| f64::from(times[k]);
    // Whether the line from `va` at `a` to `vb` at `b` passes within every band between.
    let holds = |a: usize, b: usize, va: &[f64; D], vb: &[f64; D]| {
        let span = t(b) - t(a);
        (0..D).all(|c| (vb[c] - va[c]).abs() <= max_delta)
            && (a + 1..b).all(|k| {
                let u = (t(k) - t(a)) / span;
                let e = band(k);
                (0..D).all(|c| (va[c] + (vb[c] - va[c]) * u - y[k][c]).abs() <= e[c])
            })
            && exact(a, b, va, vb)
    };
    let mut at = vec![0];
    let mut values = vec![y[0]];
    // The slopes from `va` at `a` that keep every band from `a + 1` to each sample in turn, up
    // to the last sample they can (one per sample reached).
    let cones_from = |a: usize, va: &[f64; D], out: &mut Vec<([f64; D], [f64; D])>| {
        out.clear();
        let limit = next_keep[a].min(a + MAX_SPAN).min(n - 1);
        let (mut lo, mut hi) = ([f64::NEG_INFINITY; D], [f64::INFINITY; D]);
        for (b, yb) in y.iter().enumerate().take(limit + 1).skip(a + 1) {
            let dt = t(b) - t(a);
            let e = band(b);
            let reach = max_delta / dt;
            let (mut nlo, mut nhi) = (lo, hi);
            for c in 0..D {
                nlo[c] = nlo[c].max((yb[c] - e[c] - va[c]) / dt).max(-reach);
                nhi[c] = nhi[c].min((yb[c] + e[c] - va[c]) / dt).min(reach);
            }
            // Closed, or not a number (which no band holds).
            if (0..D).any(|c| nlo[c].partial_cmp(&nhi[c]).is_none_or(|o| o == std::cmp::Ordering::Greater)) {
                break;
            }
            (lo, hi) = (nlo, nhi);
            out.push((lo, hi));
        }
    };
    let mut cones: Vec<([f64; D], [f64; D])> = Vec::new();
    let mut ahead: Vec<([f64; D], [f64; D])> = Vec::new();
    // The cones from the best value tried at the end chosen: the next key's own, when it is
    // chosen there (they are what `cones_from` would give again, from the same key).
    let mut best_ahead: Vec<([f64; D], [f64; D])> = Vec::new();
    let mut known = false;
    let mut a = 0;
    while a < n - 1 {
        let va = *values.last().expect("not empty");
        if !known {
            cones_from(a, &va, &mut cones);
        }
        known = false;
        // The furthest end whose key holds; the next sample as it is when none does. Of the
        // values the slopes allow there, the one from which the next key reaches furthest
        // (the nearest the sample's of those that reach as far).
        let mut end = (a + 1, y[a + 1]);
        for (i, (lo, hi)) in cones.iter().enumerate().rev() {
            let b = a + 1 + i;
            let dt = t(b) - t(a);
            let mut best: Option<(usize, f64, [f64; D])> = None;
            known = false;
            for pick in 0..=LOOKAHEAD {
                let mut vb = [0.0; D];
                for c in 0..D {
                    let s = if pick == LOOKAHEAD {
                        ((y[b][c] - va[c]) / dt).clamp(lo[c], hi[c])
                    } else {
                        lo[c] + (hi[c] - lo[c]) * pick as f64 / (LOOKAHEAD - 1) as f64
                    };
                    vb[c] = va[c] + s * dt;
                }
                if b == n - 1 || keep[b] || pin[b] {
                    if pick < LOOKAHEAD {
                        continue;
                    }
                    // A pinned key on its sample or not here at all; the last on its sample
                    // too, where the next block of a long clip starts from the sample.
                    if (pin[b] || b == n - 1)
                        && (0..D).any(|c| (vb[c] - y[b][c]).abs() > 1e-12 * (1.0 + y[b][c].abs()))
                    {
                        break;
                    }
                    best = Some((0, 0.0, vb));
                    break;
                }
                cones_from(b, &vb, &mut ahead);
                let off = (0..D).map(|c| (vb[c] - y[b][c]).abs()).fold(0.0, f64::max);
                if best.is_none_or(|(r, o, _)| ahead.len() > r || (ahead.len() == r && off < o)) {
                    best = Some((ahead.len(), off, vb));
                    std::mem::swap(&mut ahead, &mut best_ahead);
                    known = true;
                }
            }
            let Some((_, _, vb)) = best else { continue };
            if exact(a, b, &va, &vb) {
                end = (b, vb);
                break;
            }
            known = false;
        }
        if known {
            std::mem::swap(&mut cones, &mut best_ahead);
        }
        at.push(end.0);
        values.push(end.1);
        a = end.0;
    }
    let (mut lean_at, mut lean_values) = (vec![at[0]], vec![values[0]]);
    for k in 1..at.len() - 1 {
        let (a, va) = (*lean_at.last().expect("not empty"), *lean_values.last().expect("not empty"));
        if keep[at[k]] || at[k + 1] - a > 2 * MAX_SPAN || !holds(a, at[k + 1], &va, &values[k + 1]) {
            lean_at.push(at[k]);
            lean_values.push(values[k]);
        }
    }
    lean_at.push(at[at.len() - 1]);
    lean_values.push(values[values.len() - 1]);
    (lean_at, lean_values)
}

/// The axis every rotation of a channel turns about, when they share one (a character drawn
/// in a plane turns every joint about the same axis), and each rotation's angle about it,
/// continuous from sample to sample.
pub(super) fn one_axis(qs: &[Quat]) -> Option<(Vec3, Vec<f64>)> {
    let widest =
        qs.iter().map(|q| q.xyz()).max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?;
    let axis = if widest.length() > 1e-6 { widest.normalize() } else { Vec3::X };
    if qs.iter().any(|q| q.xyz().cross(axis).length() > 1e-6 || !q.is_finite()) {
        return None;
    }
    let mut angles = Vec::with_capacity(qs.len());
    let mut last = 0.0f64;
    for (k, q) in qs.iter().enumerate() {
        let raw = 2.0 * f64::from(q.xyz().dot(axis)).atan2(f64::from(q.w));
        // A turn and the same turn plus a whole one are the quaternion and its negative.
        let period = 4.0 * std::f64::consts::PI;
        let a = if k == 0 { raw } else { raw + ((last - raw) / period).round() * period };
        angles.push(a);
        last = a;
    }
    Some((axis, angles))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reduce::spans;

    /// Free key values hold every sample within its band, with fewer keys than keys on the
    /// samples need at the same bound; pinned keys take their samples' values, and a key that
    /// must stay, stays.
    #[test]
    fn band_fit_holds_every_band_with_fewer_keys() {
        let n = 600;
        let times: Vec<f32> = (0..n).map(|k| k as f32 / 60.0).collect();
        let v: Vec<f64> = (0..n).map(|k| (k as f64 * 0.05).sin() + 0.3 * (k as f64 * 0.013).cos()).collect();
        let y: Vec<[f64; 1]> = v.iter().map(|&x| [x]).collect();
        let e = 1e-3;
        let keep: Vec<bool> = (0..n).map(|k| k == 250).collect();
        let pin: Vec<bool> = (0..n).map(|k| (400..450).contains(&k)).collect();
        let (at, values) = band_fit(&times, &y, |_| [e], &keep, &pin, 1.0, |_, _, _, _| true);
        assert_eq!((at[0], *at.last().unwrap()), (0, n - 1));
        assert!(at.contains(&250));
        for w in at.windows(2).zip(values.windows(2)) {
            let ((a, b), (va, vb)) = ((w.0[0], w.0[1]), (w.1[0][0], w.1[1][0]));
            for (k, &x) in v.iter().enumerate().take(b + 1).skip(a) {
                let u =
                    (f64::from(times[k]) - f64::from(times[a])) / (f64::from(times[b]) - f64::from(times[a]));
                assert!((va + (vb - va) * u - x).abs() <= e * (1.0 + 1e-9), "sample {k} strays");
            }
        }
        // Pinned keys on their samples where the slopes allow it (most of them: each comes
        // from the one before on its own sample).
        let pinned: Vec<f64> =
            at.iter().zip(&values).filter(|(k, _)| pin[**k]).map(|(&k, x)| (x[0] - v[k]).abs()).collect();
        let on = pinned.iter().filter(|&&d| d < 1e-12).count();
        assert!(on * 4 >= pinned.len() * 3, "{on} of {} pinned keys on their samples", pinned.len());
        let on_samples = spans(n, &keep, |a, b| {
            (a + 1..b).all(|k| {
                let u = (k - a) as f64 / (b - a) as f64;
                (v[a] + (v[b] - v[a]) * u - v[k]).abs() <= e
            })
        });
        assert!(at.len() < on_samples.len(), "{} keys against {} on the samples", at.len(), on_samples.len());
    }
}
