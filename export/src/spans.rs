//! The greedy spans that key reduction and stroke simplification share: of a run of samples,
//! the fewest to keep so that each span between kept ones holds.

/// The most samples one span between kept keys covers. Finding a span costs a few checks of
/// its length (doubling, then halving), so the reduction stays near linear in the samples; the
/// bound only keeps a very long still span from being one key pair.
pub const MAX_SPAN: usize = 4096;

/// Indices of the samples to keep, of `n`. Greedy: from the last kept key, the furthest end
/// for which `fits(a, b)` (every sample between is reproduced), found by doubling the span
/// and then halving between the last span that fitted and the first that did not. A span
/// never passes a sample that must stay (`keep`), nor [`MAX_SPAN`] samples. A last pass drops
/// each kept key that its kept neighbours reproduce after all, so that no tool finds a key it
/// could drop at the same bound.
#[must_use]
pub fn spans(n: usize, keep: &[bool], fits: impl Fn(usize, usize) -> bool) -> Vec<usize> {
    if n <= 2 {
        return (0..n).collect();
    }
    // The next sample that must stay after each one, found in one pass from the end: looked
    // for from each kept key, it would make the reduction quadratic in a long clip.
    let mut next_keep = vec![n - 1; n];
    for k in (0..n - 1).rev() {
        next_keep[k] = if k + 1 < n - 1 && keep[k + 1] { k + 1 } else { next_keep[k + 1] };
    }
    let mut out = vec![0];
    let mut a = 0;
    while a < n - 1 {
        let limit = next_keep[a].min(a + MAX_SPAN).min(n - 1);
        let mut good = a + 1;
        let mut bad = None;
        let mut step = 1;
        while good < limit {
            let probe = (a + 1 + step).min(limit);
            if fits(a, probe) {
                good = probe;
                step *= 2;
            } else {
                bad = Some(probe);
                break;
            }
        }
        if let Some(mut bad) = bad {
            while bad - good > 1 {
                let mid = (good + bad) / 2;
                if fits(a, mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
        }
        out.push(good);
        a = good;
    }
    let mut lean = vec![0];
    for w in out.windows(3) {
        let (a, k, b) = (*lean.last().expect("not empty"), w[1], w[2]);
        if keep[k] || b - a > 2 * MAX_SPAN || !fits(a, b) {
            lean.push(k);
        }
    }
    lean.push(n - 1);
    lean
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_fits(v: &[f32]) -> impl Fn(usize, usize) -> bool + '_ {
        move |a, b| {
            (a + 1..b).all(|k| {
                let u = (k - a) as f32 / (b - a) as f32;
                (v[a] + (v[b] - v[a]) * u - v[k]).abs() < 1e-6
            })
        }
    }

    #[test]
    fn straight_lines_collapse_and_corners_stay() {
        let v: Vec<f32> = (0..11).map(|t| if t <= 5 { t as f32 } else { 10.0 - t as f32 }).collect();
        assert_eq!(spans(11, &[false; 11], line_fits(&v)), vec![0, 5, 10]);
    }

    #[test]
    fn a_long_still_span_is_cut_every_max_span_samples_at_most_twice_over() {
        let n = 5 * MAX_SPAN;
        let still = vec![0.0; n];
        let kept = spans(n, &vec![false; n], line_fits(&still));
        assert!(kept.windows(2).all(|w| w[1] - w[0] <= 2 * MAX_SPAN), "{kept:?}");
        assert!(kept.len() <= 5, "{kept:?}");
    }

    /// Every sample marked to stay stays, wherever it falls, and the spans between kept keys
    /// never pass one.
    #[test]
    fn samples_that_must_stay_stay() {
        let n = 700;
        let still = vec![0.0; n];
        let keep: Vec<bool> = (0..n).map(|k| k % 97 == 13 || k == 1 || k == n - 2).collect();
        let kept = spans(n, &keep, line_fits(&still));
        for (k, _) in keep.iter().enumerate().filter(|(_, &m)| m) {
            assert!(kept.contains(&k), "{k} dropped: {kept:?}");
        }
        assert_eq!((kept[0], *kept.last().unwrap()), (0, n - 1));
    }

    /// No kept key lies on the line between its kept neighbours.
    #[test]
    fn no_kept_key_is_reproduced_by_its_neighbours() {
        // A curve with flat stretches, which the greedy pass alone cuts at odd places.
        let v: Vec<f32> = (0..400).map(|k| ((k / 40) as f32 * 0.7).sin().round() * (k % 40) as f32).collect();
        let fits = line_fits(&v);
        let kept = spans(v.len(), &vec![false; v.len()], &fits);
        for w in kept.windows(3) {
            assert!(!fits(w[0], w[2]), "{} is reproduced by {} and {}", w[1], w[0], w[2]);
        }
        for w in kept.windows(2) {
            assert!(fits(w[0], w[1]));
        }
    }
}
