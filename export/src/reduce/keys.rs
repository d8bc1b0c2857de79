//! Keys on the samples: the spans between kept keys, the bounds shared out along a limb,
//! and what glTF-Transform's resample would drop.

use super::channel::{between, chord_of, Channel, Values, MAX_KEY_TURN, RESAMPLE, TIGHT};
use super::probes::Still;
use crate::scene::Animation;
use crate::spans::spans;
use glam::{Quat, Vec3, Vec4};

/// What glTF-Transform's `resample` (after three.js's `KeyframeTrack.optimize`) would still
/// drop: walking the kept samples in order, one goes when `close(last kept, it, next, u)` says
/// the interpolation between the last kept and the next reproduces it (for that tool: every
/// component within [`RESAMPLE`]). Dropping them here leaves that tool next to nothing to do;
/// the measured error then says whether the bound still holds.
pub(super) fn resample_like(
    kept: &mut Vec<usize>,
    times: &[f32],
    close: impl Fn(usize, usize, usize, f32) -> bool,
) {
    let n = kept.len();
    if n <= 2 {
        return;
    }
    let mut w = 1;
    for i in 1..n - 1 {
        let (a, x, b) = (kept[w - 1], kept[i], kept[i + 1]);
        let (t0, t, t1) = (times[a], times[x], times[b]);
        let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        if !close(a, x, b, u) {
            kept[w] = x;
            w += 1;
        }
    }
    kept[w] = kept[n - 1];
    kept.truncate(w + 1);
}

/// [`resample_like`] again on a channel's rotations once they are on the integer grid, as
/// that tool will read them: the rounding moves components by up to a step and a half, which
/// is not small beside its tolerance. `samples` are where the keys are; a key stays whose
/// dropping would span a sample that `protect` holds.
pub(super) fn resample_snapped(c: &mut Channel, samples: &[usize], protect: &Missed) {
    let Values::Rotation(qs) = &c.values else { return };
    let mut kept: Vec<usize> = (0..qs.len()).collect();
    resample_like(&mut kept, &c.times, |a, x, b, u| {
        !protect.spans(samples[a], samples[b]) && slerp_reproduces(qs[a], qs[b], qs[x], u)
    });
    if kept.len() < qs.len() {
        let values = kept.iter().map(|&k| qs[k]).collect();
        c.times = kept.iter().map(|&k| c.times[k]).collect();
        c.values = Values::Rotation(values);
    }
}

/// Interpolation of each component on its own, then normalized, as Blender's importer does
/// between rotation keys; `b` in `a`'s hemisphere.
pub(super) fn nlerp(a: Quat, b: Quat, u: f32) -> Quat {
    Quat::from_vec4(Vec4::from(a).lerp(Vec4::from(b), u)).normalize()
}

/// A rotation channel's chord bounds for an angle bound of `angle`: where what it moves is
/// free, and where it moves a joint that stands still (tighter by [`TIGHT`], but never under
/// what glTF-Transform's resample would drop: a key it would drop as redundant is one that
/// another tool would drop anyway).
pub(super) fn chords(angle: f32) -> (f32, f32) {
    let loose = chord_of(angle);
    (loose, chord_of(angle * TIGHT).max(2.0 * RESAMPLE).min(loose))
}

/// The samples where a try missed the bound: the keys whose dropping by glTF-Transform's rule
/// would span one of them stay on the next try.
pub(super) struct Missed {
    /// How many samples before each missed.
    pub(super) before: Vec<u32>,
}

impl Missed {
    pub(super) fn new(missed: &[bool]) -> Self {
        let mut before = Vec::with_capacity(missed.len() + 1);
        before.push(0);
        for &m in missed {
            before.push(before[before.len() - 1] + u32::from(m));
        }
        Self { before }
    }

    /// Whether a sample in `a..=b` missed.
    pub(super) fn spans(&self, a: usize, b: usize) -> bool {
        let at = |k: usize| self.before.get(k).or(self.before.last()).copied().unwrap_or(0);
        at(b + 1) > at(a)
    }
}

/// Whether glTF-Transform's resample takes rotation key `x` for the slerp from `a` to `b` at
/// `u` (every component within [`RESAMPLE`]), and dropping it keeps the neighbour bound.
pub(super) fn slerp_reproduces(a: Quat, b: Quat, x: Quat, u: f32) -> bool {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    between(a, b) <= chord_of(MAX_KEY_TURN)
        && (Vec4::from(a.slerp(b, u)) - Vec4::from(x)).abs().max_element() <= RESAMPLE
}

/// Whether glTF-Transform's resample takes translation key `x` for the line from `a` to `b`
/// at `u`.
pub(super) fn lerp_reproduces(a: Vec3, b: Vec3, x: Vec3, u: f32) -> bool {
    (a.lerp(b, u) - x).abs().max_element() <= RESAMPLE
}

/// Drops from a channel's keys (`kept`: the samples they are at, `values`) what
/// glTF-Transform's resample would drop (`reproduces`), a key another tool would drop as
/// redundant anyway: never one that must stay, nor one whose dropping spans a sample
/// `protect` holds (where a try missed the bound).
pub(super) fn resample_keys<T: Copy>(
    kept: &mut Vec<usize>,
    values: &mut Vec<T>,
    times: &[f32],
    keep: &[bool],
    protect: &Missed,
    reproduces: impl Fn(T, T, T, f32) -> bool,
) {
    let key_times: Vec<f32> = kept.iter().map(|&k| times[k]).collect();
    let mut at: Vec<usize> = (0..kept.len()).collect();
    resample_like(&mut at, &key_times, |a, x, b, u| {
        !keep[kept[x]] && !protect.spans(kept[a], kept[b]) && reproduces(values[a], values[b], values[x], u)
    });
    *values = at.iter().map(|&i| values[i]).collect();
    *kept = at.iter().map(|&i| kept[i]).collect();
}

/// Where sample `k` falls between samples `a` and `b`, from 0 at `a` to 1 at `b`.
pub(super) fn fraction(times: &[f32], a: usize, b: usize, k: usize) -> f32 {
    let span = times[b] - times[a];
    if span > 0.0 {
        (times[k] - times[a]) / span
    } else {
        0.0
    }
}

/// Whether rotation keys `qa` at sample `a` and `qb` at `b` (turning at most
/// [`MAX_KEY_TURN`] apart) reproduce each sample between, `qs[k]`, within the chord
/// `bound(k)`, both by a slerp and by interpolating the components one by one (then
/// normalizing), as Blender's importer does: over a wide span the two part.
pub(super) fn rotations_hold(
    qs: &[Quat],
    times: &[f32],
    (a, qa): (usize, Quat),
    (b, qb): (usize, Quat),
    bound: impl Fn(usize) -> f32,
) -> bool {
    let qb = if qa.dot(qb) < 0.0 { -qb } else { qb };
    between(qa, qb) <= chord_of(MAX_KEY_TURN)
        && (a + 1..b).all(|k| {
            let t = fraction(times, a, b, k);
            between(qa.slerp(qb, t), qs[k]) <= bound(k) && between(nlerp(qa, qb, t), qs[k]) <= bound(k)
        })
}

/// The animation's channels, each reduced on its own with `angle(joint)` and `distance` as
/// its bounds, [`TIGHT`] times those where a joint they move stands still; beside each, the
/// samples its keys are at. Rotations are not snapped to the integer grid yet.
pub(super) fn reduce_with(
    anim: &Animation,
    angle: impl Fn(usize) -> f32,
    distance: f32,
    still: &Still,
    resample: bool,
    protect: &Missed,
) -> Vec<(Channel, Vec<usize>)> {
    let times = &anim.times;
    let n = times.len();
    let keep = |k: usize| anim.keep.get(k).copied().unwrap_or(false);
    let keep: Vec<bool> = (0..n).map(keep).collect();
    let u = |a: usize, b: usize, k: usize| fraction(times, a, b, k);
    let mut out = Vec::new();
    for (joint, qs) in &anim.rotations {
        let tight = &still.rotation[*joint];
        let (loose, strict) = chords(angle(*joint));
        let bound = |k: usize| if tight[k] { strict } else { loose };
        let reproduces =
            |a: usize, b: usize, qa: Quat, qb: Quat| rotations_hold(qs, times, (a, qa), (b, qb), bound);
        let mut kept = spans(n, &keep, |a, b| reproduces(a, b, qs[a], qs[b]));
        let mut values: Vec<Quat> = kept.iter().map(|&k| qs[k].normalize()).collect();
        if resample {
            resample_keys(&mut kept, &mut values, times, &keep, protect, slerp_reproduces);
        }
        let channel = Channel {
            joint: *joint,
            times: kept.iter().map(|&k| times[k]).collect(),
            values: Values::Rotation(values),
            quantized: false,
        };
        out.push((channel, kept));
    }
    for (joint, vs) in &anim.translations {
        let tight = &still.translation[*joint];
        let fits = |a: usize, b: usize| {
            (a + 1..b).all(|k| {
                let bound =
                    if tight[k] { (distance * TIGHT).max(1.8 * RESAMPLE).min(distance) } else { distance };
                vs[a].lerp(vs[b], u(a, b, k)).distance(vs[k]) <= bound
            })
        };
        let mut kept = spans(n, &keep, fits);
        if resample {
            resample_like(&mut kept, times, |a, x, b, u| {
                !keep[x] && !protect.spans(a, b) && lerp_reproduces(vs[a], vs[b], vs[x], u)
            });
        }
        let channel = Channel {
            joint: *joint,
            times: kept.iter().map(|&k| times[k]).collect(),
            values: Values::Translation(kept.iter().map(|&k| vs[k]).collect()),
            quantized: false,
        };
        out.push((channel, kept));
    }
    out
}
