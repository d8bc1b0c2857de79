//! Key reduction: drop the samples that linear interpolation of their neighbours reproduces
//! within a tolerance, over every channel at once, so all channels share one time base.

use glam::{Quat, Vec3};

/// Tolerances for dropping keys.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Largest rotation error, radians. Default: 0.05°.
    pub angle: f32,
    /// Largest translation error, metres. Default: 0.5 mm.
    pub distance: f32,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self { angle: 0.05f32.to_radians(), distance: 0.0005 }
    }
}

/// The most samples one span between kept keys covers: checking a span costs its length, so
/// this bound keeps reduction linear in the samples (a ten-minute stand would be quadratic).
pub const MAX_SPAN: usize = 256;

/// Indices of the samples to keep. Greedy: from the last kept key, extend the span while every
/// sample inside it is within tolerance of the line between the span's ends, for at most
/// [`MAX_SPAN`] samples. `keep` marks samples that must stay (stage boundaries).
#[must_use]
pub fn reduce(
    times: &[f32],
    rotations: &[Vec<Quat>],
    translations: &[Vec<Vec3>],
    keep: &[bool],
    tol: Tolerance,
) -> Vec<usize> {
    let n = times.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let fits = |a: usize, b: usize| -> bool {
        let span = times[b] - times[a];
        // Keep neighbouring keys within 10° of each other: importers that interpolate
        // quaternions component-wise then agree with a true slerp.
        if rotations.iter().any(|ch| ch[a].angle_between(ch[b]) > 10f32.to_radians()) {
            return false;
        }
        (a + 1..b).all(|k| {
            let u = if span > 0.0 { (times[k] - times[a]) / span } else { 0.0 };
            rotations.iter().all(|ch| {
                let q = ch[a].slerp(ch[b], u);
                q.angle_between(ch[k]) <= tol.angle
            }) && translations.iter().all(|ch| ch[a].lerp(ch[b], u).distance(ch[k]) <= tol.distance)
        })
    };
    // From each kept key, the furthest end that fits: found by doubling the span, then
    // halving between the last span that fitted and the first that did not, so a kept key
    // costs a few checks of its span rather than one per sample. A span never passes a
    // sample that must stay, nor MAX_SPAN samples.
    // The next sample that must stay after each one, found in one pass from the end: looked
    // for from each kept key, it would make the reduction quadratic in a long clip.
    let mut next_keep = vec![n - 1; n];
    for k in (0..n - 1).rev() {
        next_keep[k] = if k + 1 < n - 1 && keep[k + 1] { k + 1 } else { next_keep[k + 1] };
    }
    let mut out = vec![0];
    let mut a = 0;
    while a < n - 1 {
        let next_keep = next_keep[a];
        let limit = next_keep.min(a + MAX_SPAN).min(n - 1);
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
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_lines_collapse_and_corners_stay() {
        let times: Vec<f32> = (0..11).map(|k| k as f32).collect();
        let tr: Vec<Vec3> =
            times.iter().map(|&t| Vec3::new(if t <= 5.0 { t } else { 10.0 - t }, 0.0, 0.0)).collect();
        let keep = vec![false; 11];
        let kept = reduce(&times, &[], &[tr], &keep, Tolerance::default());
        assert_eq!(kept, vec![0, 5, 10]);
    }

    #[test]
    fn a_long_still_span_is_cut_every_max_span_samples() {
        let n = 3 * MAX_SPAN;
        let times: Vec<f32> = (0..n).map(|k| k as f32).collect();
        let still = vec![Vec3::ZERO; n];
        let kept = reduce(&times, &[], &[still], &vec![false; n], Tolerance::default());
        assert!(kept.windows(2).all(|w| w[1] - w[0] <= MAX_SPAN), "{kept:?}");
        assert!(kept.len() <= 5, "{kept:?}");
    }
}

#[cfg(test)]
mod keep_tests {
    use super::*;

    /// Every sample marked to stay stays, wherever it falls, and the spans between kept keys
    /// never pass one.
    #[test]
    fn samples_that_must_stay_stay() {
        let n = 700;
        let times: Vec<f32> = (0..n).map(|k| k as f32).collect();
        let still = vec![Vec3::ZERO; n];
        let keep: Vec<bool> = (0..n).map(|k| k % 97 == 13 || k == 1 || k == n - 2).collect();
        let kept = reduce(&times, &[], &[still], &keep, Tolerance::default());
        for (k, _) in keep.iter().enumerate().filter(|(_, &m)| m) {
            assert!(kept.contains(&k), "{k} dropped: {kept:?}");
        }
        assert_eq!((kept[0], *kept.last().unwrap()), (0, n - 1));
    }
}
