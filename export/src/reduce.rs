//! Key reduction, channel by channel. Each joint's rotation and the root's translation keep
//! only the keys that linear interpolation between their neighbours does not reproduce, within
//! a bound on where things end up: no joint, and no joint's furthest skinned vertex, moves
//! more than [`Tolerance::distance`] (0.5 mm) from where the unreduced motion puts it, at any
//! sample, for readers that slerp the keys as they are, that normalize them, or that
//! interpolate their components.
//!
//! First the channels are reduced from the root down, each within what the keys chosen above
//! it left of the bound, measured sample by sample, with key values free
//! within that. Where that cannot be done (a rotation not about one axis) or the rounding
//! took it over, each channel's angle bound is the distance bound over its lever (the longest
//! reach, along the bones, from the joint to anything it moves), shared out between the
//! channels that add up along a limb, with keys on the samples. Either way the whole reduced
//! motion is then measured against the unreduced one, joint by joint and sample by sample,
//! for each kind of reader; where it went over at a few samples it is mended there (keys at
//! those samples), and otherwise reduced again more tightly.

use crate::scene::{Animation, Scene};
use glam::{Affine3A, Mat4, Quat, Vec3, Vec4};

/// How far the reduced motion may stray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest distance, metres, any joint (or its furthest skinned vertex) may move from the
    /// unreduced motion. Default: 0.5 mm.
    pub distance: f32,
    /// Write rotations as normalized 16-bit integers where that keeps the bound. Default: yes.
    pub quantize: bool,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self { distance: 0.0005, quantize: true }
    }
}

/// The most samples one span between kept keys covers. Finding a span costs a few checks of
/// its length (doubling, then halving), so the reduction stays near linear in the samples; the
/// bound only keeps a very long still span from being one key pair.
pub const MAX_SPAN: usize = 4096;

/// Neighbouring rotation keys stay within this angle: importers that interpolate quaternions
/// component by component (Blender's) then stay within a tenth of a milliradian of a true
/// slerp, and the measured error counts what they add.
const MAX_KEY_TURN: f32 = 20.0 * std::f32::consts::PI / 180.0;

/// How many times the bounds are tightened before falling back to the bounds that hold by
/// construction.
const ATTEMPTS: usize = 4;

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

/// A channel's keys.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Rotations, neighbours in one hemisphere.
    Rotation(Vec<Quat>),
    /// Translations.
    Translation(Vec<Vec3>),
}

/// One reduced channel: its own key times and values.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The joint it moves.
    pub joint: usize,
    /// Key times, seconds, strictly increasing, the first and last of the animation's.
    pub times: Vec<f32>,
    /// Key values.
    pub values: Values,
    /// The rotations lie on the grid of normalized 16-bit integers (`round(x * 32767)` is
    /// exact) and are to be written so.
    pub quantized: bool,
}

/// The chord between two unit quaternions, of the nearer sign: a turn of `θ` between them is
/// a chord of `2 sin(θ / 4)`. Unlike the dot product (whose cosine is flat near one, and in
/// `f32` cannot tell turns under a milliradian apart) it is exact for small turns.
fn between(a: Quat, b: Quat) -> f32 {
    (a - b).length().min((a + b).length())
}

/// The chord of a turn of `angle` radians (see [`between`]).
fn chord_of(angle: f32) -> f32 {
    2.0 * (angle / 4.0).sin()
}

/// Snaps a rotation to the grid of normalized 16-bit integers: of the grid points around it,
/// the one of length closest to one among those that turn no more than a step and a half
/// away.
pub(crate) fn snap(q: Quat) -> Quat {
    const S: f32 = 32767.0;
    let q = q.normalize();
    let base = q.to_array().map(|c| (c * S).round());
    let mut best = base;
    let mut best_err = f32::INFINITY;
    // The components that are not zero may each move one step either way.
    let live: Vec<usize> = (0..4).filter(|&c| base[c] != 0.0).collect();
    let tries = 3usize.pow(live.len() as u32);
    for t in 0..tries {
        let mut cand = base;
        let mut code = t;
        for &c in &live {
            cand[c] += (code % 3) as f32 - 1.0;
            code /= 3;
        }
        let v: Vec<f32> = cand.iter().map(|c| c / S).collect();
        let len = v.iter().map(|c| c * c).sum::<f32>().sqrt();
        let turn = between(Quat::from_xyzw(v[0], v[1], v[2], v[3]).normalize(), q);
        // Nearest in length among the points within one and a half grid steps of the
        // rotation, so that importers that do not normalize see a unit quaternion.
        let err = if turn <= 1.5 / S { (len - 1.0).abs() } else { 1.0 + turn };
        if err < best_err {
            best_err = err;
            best = cand;
        }
    }
    Quat::from_xyzw(best[0] / S, best[1] / S, best[2] / S, best[3] / S)
}

/// What glTF-Transform's `resample` (after three.js's `KeyframeTrack.optimize`) would still
/// drop: walking the kept samples in order, one goes when `close(last kept, it, next, u)` says
/// the interpolation between the last kept and the next reproduces it (for that tool: every
/// component within [`RESAMPLE`]). Dropping them here leaves that tool next to nothing to do;
/// the measured error then says whether the bound still holds.
fn resample_like(kept: &mut Vec<usize>, times: &[f32], close: impl Fn(usize, usize, usize, f32) -> bool) {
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
fn resample_snapped(c: &mut Channel, samples: &[usize], protect: &Missed) {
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
fn nlerp(a: Quat, b: Quat, u: f32) -> Quat {
    Quat::from_vec4(Vec4::from(a).lerp(Vec4::from(b), u)).normalize()
}

/// A rotation channel's chord bounds for an angle bound of `angle`: where what it moves is
/// free, and where it moves a joint that stands still (tighter by [`TIGHT`], but never under
/// what glTF-Transform's resample would drop: a key it would drop as redundant is one that
/// another tool would drop anyway).
fn chords(angle: f32) -> (f32, f32) {
    let loose = chord_of(angle);
    (loose, chord_of(angle * TIGHT).max(2.0 * RESAMPLE).min(loose))
}

/// The samples where a try missed the bound: the keys whose dropping by glTF-Transform's rule
/// would span one of them stay on the next try.
struct Missed {
    /// How many samples before each missed.
    before: Vec<u32>,
}

impl Missed {
    fn new(missed: &[bool]) -> Self {
        let mut before = Vec::with_capacity(missed.len() + 1);
        before.push(0);
        for &m in missed {
            before.push(before[before.len() - 1] + u32::from(m));
        }
        Self { before }
    }

    /// Whether a sample in `a..=b` missed.
    fn spans(&self, a: usize, b: usize) -> bool {
        let at = |k: usize| self.before.get(k).or(self.before.last()).copied().unwrap_or(0);
        at(b + 1) > at(a)
    }
}

/// The component tolerance of glTF-Transform's `resample`.
const RESAMPLE: f32 = 1e-4;

/// A joint that moves less than this between samples (metres) stands still there.
const STILL: f32 = 1e-4;

/// How much tighter the bounds are on what moves a joint that stands still: the errors of a
/// planted foot's chain would otherwise wobble it by tenths of a millimetre from frame to
/// frame, which adds up over a long contact to a visible slide.
const TIGHT: f32 = 0.05;

/// Per joint, the skinned vertex bound to it (with any weight) that is furthest from it in the
/// rest pose: its distance and its rest position.
fn furthest_vertices(scene: &Scene, rest: &[Vec3]) -> Vec<Option<(f32, Vec3)>> {
    let n = scene.joints.len();
    let mut far: Vec<Option<(f32, Vec3)>> = vec![None; n];
    for p in scene.skinned.iter().flat_map(|b| &b.primitives) {
        for ((v, j), w) in p.positions.iter().zip(&p.joints).zip(&p.weights) {
            for c in 0..4 {
                let d = usize::from(j[c]);
                if w[c] > 0.0 && d < n {
                    let r = v.distance(rest[d]);
                    if far[d].is_none_or(|(best, _)| r > best) {
                        far[d] = Some((r, *v));
                    }
                }
            }
        }
    }
    far
}

/// Each joint's lever: the furthest, along the bones, that anything it moves (its descendant
/// joints and the skinned vertices they carry) can be from it.
fn levers(scene: &Scene, far: &[Option<(f32, Vec3)>], rest: &[Vec3]) -> Vec<f32> {
    let mut lever: Vec<f32> = far.iter().map(|f| f.map_or(0.0, |(r, _)| r)).collect();
    for d in (0..lever.len()).rev() {
        if let Some(p) = scene.joints[d].parent {
            lever[p] = lever[p].max(rest[d].distance(rest[p]) + lever[d]);
        }
    }
    lever
}

/// What the error is measured at, per joint: the joint itself and, rigid with it, the skinned
/// vertex bound to it that is furthest from it (in the joint's rest frame).
fn probes(scene: &Scene, far: &[Option<(f32, Vec3)>]) -> Vec<Vec<Vec3>> {
    let rest = scene.rest_world_matrices();
    far.iter()
        .zip(&rest)
        .map(|(f, m)| {
            std::iter::once(Vec3::ZERO).chain(f.map(|(_, v)| m.inverse().transform_point3(v))).collect()
        })
        .collect()
}

/// Where the bounds tighten: per joint, at each sample, whether its rotation (or translation)
/// moves a joint that stands still there in the unreduced motion, such as a planted foot.
#[derive(Clone)]
struct Still {
    rotation: Vec<Vec<bool>>,
    translation: Vec<Vec<bool>>,
    /// Per joint, at each sample, whether it stands still itself.
    joint: Vec<Vec<bool>>,
}

impl Still {
    /// Samples `s..=e` of it.
    fn slice(&self, s: usize, e: usize) -> Self {
        let cut = |v: &Vec<Vec<bool>>| v.iter().map(|x| x[s..=e].to_vec()).collect();
        Self { rotation: cut(&self.rotation), translation: cut(&self.translation), joint: cut(&self.joint) }
    }

    /// A joint stands still at a sample where it moves less than [`STILL`] from the samples
    /// either side of it.
    fn find(scene: &Scene, probes: &[Vec<Vec3>], (truth, offsets): &(Vec<Vec3>, Vec<usize>)) -> Self {
        let nj = scene.joints.len();
        let n = offsets.len() - 1;
        let origin = probe_origins(probes);
        let at = |k: usize, i: usize| truth[offsets[k] + origin[i]];
        let mut out = Self {
            rotation: vec![vec![false; n]; nj],
            translation: vec![vec![false; n]; nj],
            joint: vec![vec![false; n]; nj],
        };
        for k in 0..n {
            for d in 0..nj {
                let before = k == 0 || at(k, d).distance(at(k - 1, d)) < STILL;
                let after = k + 1 == n || at(k, d).distance(at(k + 1, d)) < STILL;
                if n < 2 || !(before && after) {
                    continue;
                }
                out.translation[d][k] = true;
                out.joint[d][k] = true;
                let mut a = scene.joints[d].parent;
                while let Some(p) = a {
                    out.rotation[p][k] = true;
                    out.translation[p][k] = true;
                    a = scene.joints[p].parent;
                }
            }
        }
        out
    }
}

/// How many values across the slopes' range [`band_fit`] tries for each key, besides the
/// nearest the sample's.
const LOOKAHEAD: usize = 5;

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
fn band_fit<const D: usize>(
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
    let mut a = 0;
    while a < n - 1 {
        let va = *values.last().expect("not empty");
        cones_from(a, &va, &mut cones);
        // The furthest end whose key holds; the next sample as it is when none does. Of the
        // values the slopes allow there, the one from which the next key reaches furthest
        // (the nearest the sample's of those that reach as far).
        let mut end = (a + 1, y[a + 1]);
        for (i, (lo, hi)) in cones.iter().enumerate().rev() {
            let b = a + 1 + i;
            let dt = t(b) - t(a);
            let mut best: Option<(usize, f64, [f64; D])> = None;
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
                }
            }
            let Some((_, _, vb)) = best else { continue };
            if exact(a, b, &va, &vb) {
                end = (b, vb);
                break;
            }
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
fn one_axis(qs: &[Quat]) -> Option<(Vec3, Vec<f64>)> {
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

/// Whether glTF-Transform's resample takes rotation key `x` for the slerp from `a` to `b` at
/// `u` (every component within [`RESAMPLE`]), and dropping it keeps the neighbour bound.
fn slerp_reproduces(a: Quat, b: Quat, x: Quat, u: f32) -> bool {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    between(a, b) <= chord_of(MAX_KEY_TURN)
        && (Vec4::from(a.slerp(b, u)) - Vec4::from(x)).abs().max_element() <= RESAMPLE
}

/// Whether glTF-Transform's resample takes translation key `x` for the line from `a` to `b`
/// at `u`.
fn lerp_reproduces(a: Vec3, b: Vec3, x: Vec3, u: f32) -> bool {
    (a.lerp(b, u) - x).abs().max_element() <= RESAMPLE
}

/// Drops from a channel's keys (`kept`: the samples they are at, `values`) what
/// glTF-Transform's resample would drop (`reproduces`), a key another tool would drop as
/// redundant anyway: never one that must stay, nor one whose dropping spans a sample
/// `protect` holds (where a try missed the bound).
fn resample_keys<T: Copy>(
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

/// The animation's channels, each reduced on its own with `angle(joint)` and `distance` as
/// its bounds, [`TIGHT`] times those where a joint they move stands still; beside each, the
/// samples its keys are at. Rotations are not snapped to the integer grid yet.
fn reduce_with(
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
    let u = |a: usize, b: usize, k: usize| {
        let span = times[b] - times[a];
        if span > 0.0 {
            (times[k] - times[a]) / span
        } else {
            0.0
        }
    };
    let mut out = Vec::new();
    for (joint, qs) in &anim.rotations {
        let tight = &still.rotation[*joint];
        let (loose, strict) = chords(angle(*joint));
        let bound = |k: usize| if tight[k] { strict } else { loose };
        // Reproduced both by a slerp and by interpolating the components one by one (then
        // normalizing), as Blender's importer does: over a wide span the two part.
        let reproduces = |a: usize, b: usize, qa: Quat, qb: Quat| {
            let qb = if qa.dot(qb) < 0.0 { -qb } else { qb };
            between(qa, qb) <= chord_of(MAX_KEY_TURN)
                && (a + 1..b).all(|k| {
                    let t = u(a, b, k);
                    between(qa.slerp(qb, t), qs[k]) <= bound(k)
                        && between(nlerp(qa, qb, t), qs[k]) <= bound(k)
                })
        };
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

/// For each of `n` samples, the keys either side of it (indices into `kept`, the samples the
/// keys are at): the last at or before it and the one after, or the last key twice.
fn between_keys(kept: &[usize], n: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
    let mut key = 0;
    (0..n).map(move |k| {
        while key + 2 < kept.len() && kept[key + 1] <= k {
            key += 1;
        }
        (key, (key + 1).min(kept.len() - 1))
    })
}

/// A point a channel moves, for [`reduce_budgeted`]: its place among a sample's probes, how
/// many channels share its bound, and the joint it is the place of (if it is one's).
type Moved = (usize, f32, Option<usize>);

/// How much of the distance bound [`reduce_budgeted`] spends: the rest is for the rounding of
/// rotations to 16-bit integers and for readers that interpolate them component by component.
const BUDGET: f32 = 0.86;

/// How much more than an even share of what is left a channel with channels below it takes:
/// what it leaves unspent (where its keys are exact) they take all the same, so the bound
/// holds whatever the shares, and a channel high up the body, whose keys are the most costly to
/// keep exact, takes more.
const GREED: f32 = 2.0;

/// The animation's channels, reduced one after the other from the root down, each with bands
/// that spend what its ancestors' keys left of the bound: at each sample and for everything a
/// channel moves (the probes of the joints below it), the bound less how far the keys already
/// chosen above put it from the unreduced motion, shared out between this channel and the
/// channels below it on the way there, over how far the channel's turn moves it. How far they
/// put it is taken from where they put the frame the channel moves and how far they turn it
/// (turns about one axis adding as signed angles): what they did, not what could add up at
/// worst, is what the channels below share, so where a parent's keys are exact its children
/// may stray the more. The errors cannot then add up past the bound (but for rounding, which
/// [`BUDGET`] leaves room for). [`TIGHT`] times the bound holds for a joint that stands still,
/// as in [`reduce_with`].
///
/// `None` where a rotation channel does not turn about one axis, or a joint comes before its
/// parent: [`reduce_with`]'s shares then apply.
#[allow(clippy::too_many_arguments)]
fn reduce_budgeted(
    scene: &Scene,
    anim: &Animation,
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
    still: &Still,
    budget: f32,
    quantize: bool,
    resample: bool,
    protect: &Missed,
) -> Option<Vec<(Channel, Vec<usize>)>> {
    let joints = &scene.joints;
    let nj = joints.len();
    let times = &anim.times;
    let n = times.len();
    if n < 3 || joints.iter().enumerate().any(|(i, j)| j.parent.is_some_and(|p| p >= i)) {
        return None;
    }
    let mut rot_of = vec![None; nj];
    let mut tr_of = vec![None; nj];
    for (c, (j, _)) in anim.rotations.iter().enumerate() {
        *rot_of.get_mut(*j)? = Some(c);
    }
    for (c, (j, _)) in anim.translations.iter().enumerate() {
        *tr_of.get_mut(*j)? = Some(c);
    }
    let turns: Vec<(Vec3, Vec<f64>)> =
        anim.rotations.iter().map(|(_, qs)| one_axis(qs)).collect::<Option<_>>()?;
    // The axis every joint turns about, rest and motion, if they share one: then the frames'
    // turns from where they should be are about it too, and add as signed angles.
    let common = turns.first().map(|(axis, _)| *axis).filter(|axis| {
        turns.iter().all(|(a, _)| a.cross(*axis).length() < 1e-6)
            && joints.iter().all(|j| j.rotation.xyz().cross(*axis).length() < 1e-6)
    });
    let keep: Vec<bool> = (0..n).map(|k| anim.keep.get(k).copied().unwrap_or(false)).collect();
    let origin = probe_origins(probes);
    // Each joint's chain, root first; `below[i]` the joints it carries (itself among them).
    let chain = |mut i: usize| {
        let mut c = vec![i];
        while let Some(p) = joints[i].parent {
            c.push(p);
            i = p;
        }
        c.reverse();
        c
    };
    let chains: Vec<Vec<usize>> = (0..nj).map(chain).collect();
    let below: Vec<Vec<usize>> =
        (0..nj).map(|i| (0..nj).filter(|&d| chains[d].contains(&i)).collect()).collect();
    let children_of: Vec<Vec<usize>> = (0..nj)
        .map(|i| below[i].iter().copied().filter(|&q| joints[q].parent == Some(i)).collect())
        .collect();
    // The channels from joint `i` (its rotation if `rotation`, else its translation first) down
    // to the probe `p` of joint `q`: what still moves that probe once `i`'s channel is chosen.
    let sharing = |i: usize, rotation: bool, q: usize, p: usize| {
        let path = &chains[q][chains[q].iter().position(|&x| x == i).unwrap_or(0)..];
        let mut count = 0usize;
        for (step, &x) in path.iter().enumerate() {
            if tr_of[x].is_some() && (step > 0 || !rotation) {
                count += 1;
            }
            // A joint's turn moves its own probes but its own place.
            if rot_of[x].is_some() && (x != q || p > 0) {
                count += 1;
            }
        }
        count.max(1) as f32
    };
    // Per joint and channel kind (translation, rotation), what its channel moves: each probe's
    // place among a sample's probes, how many channels share it, and the joint it is the place
    // of (whose standing still tightens it).
    let moved: Vec<[Vec<Moved>; 2]> = (0..nj)
        .map(|i| {
            [false, true].map(|rotation| {
                below[i]
                    .iter()
                    .flat_map(|&q| (0..probes[q].len()).map(move |p| (q, p)))
                    .filter(|&(q, p)| !(rotation && q == i && p == 0))
                    .map(|(q, p)| (origin[q] + p, sharing(i, rotation, q, p), (p == 0).then_some(q)))
                    .collect()
            })
        })
        .collect();
    // The same, for the bands: the places of the points that share a bound alike, and apart
    // the joints whose standing still tightens it.
    type Grouped = Vec<(f32, Vec<usize>)>;
    let group = |m: &[Moved]| {
        let mut out: Grouped = Vec::new();
        for &(place, shared, _) in m {
            match out.iter_mut().find(|(s, _)| *s == shared) {
                Some((_, places)) => places.push(place),
                None => out.push((shared, vec![place])),
            }
        }
        out
    };
    let grouped: Vec<[Grouped; 2]> = moved.iter().map(|m| [group(&m[0]), group(&m[1])]).collect();
    let standing: Vec<[Vec<(usize, f32, usize)>; 2]> = moved
        .iter()
        .map(|m| m.clone().map(|m| m.into_iter().filter_map(|(p, s, j)| Some((p, s, j?))).collect()))
        .collect();
    let unreduced = |i: usize, k: usize| {
        let r = rot_of[i].map_or(joints[i].rotation, |c| anim.rotations[c].1[k]);
        let t = tr_of[i].map_or(joints[i].translation, |c| anim.translations[c].1[k]);
        (t, r)
    };
    let mut truth_world = vec![Affine3A::IDENTITY; nj * n];
    for k in 0..n {
        for i in 0..nj {
            let (t, r) = unreduced(i, k);
            let m = Affine3A::from_rotation_translation(r, t);
            truth_world[k * nj + i] = joints[i].parent.map_or(m, |p| truth_world[k * nj + p] * m);
        }
    }
    // Where the keys chosen so far put each joint's frame, for readers that slerp and for those
    // that interpolate rotations component by component.
    let mut fit_world = vec![Affine3A::IDENTITY; nj * n];
    let mut fit_world_nlerp = vec![Affine3A::IDENTITY; nj * n];
    // How far, at most, the keys chosen so far turn each joint's frame from where it should
    // be (the sum of its chain's turns from theirs), for the two kinds of reader.
    let mut turned = vec![[0.0f32; 2]; nj * n];
    let mut out = Vec::new();
    let u = |a: usize, b: usize, k: usize| {
        let span = times[b] - times[a];
        if span > 0.0 {
            (times[k] - times[a]) / span
        } else {
            0.0
        }
    };
    for i in 0..nj {
        let parent =
            |w: &[Affine3A], k: usize| joints[i].parent.map_or(Affine3A::IDENTITY, |p| w[k * nj + p]);
        // The band a channel of joint `i` gets at sample `k`. What the keys above it already
        // cost at a point `x` is at most `off + turn * |x - at|`: `at` is where the frame it
        // moves (its parent's for a translation) puts a point it should put at `at`, `off`
        // how far off that is, and `turn` how far the frame is turned (for the two kinds of
        // reader). A rotation's error moves `x` by its angle times `|x - at|`.
        let band_at =
            |k: usize, at: Vec3, off: [f32; 2], turn: [f32; 2], rotation: bool, loose_floor: f32| {
                let spent = |reach: f32| (off[0] + turn[0].abs() * reach).max(off[1] + turn[1].abs() * reach);
                let lever = |reach: f32| if rotation { reach } else { 1.0 };
                let here = |shared: f32, reach: f32| {
                    ((budget - spent(reach)) / ((shared / GREED).max(1.0) * lever(reach))).max(0.0)
                };
                let sample = &truth[offsets[k]..];
                let mut loose = f32::INFINITY;
                // Of the points that share a bound alike, the furthest spends the most of it:
                // its band is the narrowest, exactly (every step of it is monotone).
                for (shared, places) in &grouped[i][usize::from(rotation)] {
                    let far = places.iter().map(|&p| sample[p].distance_squared(at)).fold(0.0, f32::max);
                    let reach = far.sqrt();
                    if lever(reach) >= 1e-6 {
                        loose = loose.min(here(*shared, reach));
                    }
                }
                let mut tight = loose;
                // What stands still shares its bound evenly (a channel that took more would
                // leave the ones below it less to hold it still with), and its floor: never
                // wider than its loose band.
                for &(place, shared, q) in &standing[i][usize::from(rotation)] {
                    if !still.joint[q][k] {
                        continue;
                    }
                    let reach = sample[place].distance(at);
                    let (spent, lever) = (spent(reach), lever(reach));
                    if lever < 1e-6 {
                        continue;
                    }
                    let even = ((budget - spent) / (shared * lever)).max(0.0);
                    tight =
                        tight.min(((TIGHT * budget - spent) / (shared * lever)).max(loose_floor.min(even)));
                }
                if loose.is_infinite() {
                    return (f32::INFINITY, false);
                }
                (tight, tight < loose)
            };
        let parent_turn = |k: usize| joints[i].parent.map_or([0.0; 2], |p| turned[k * nj + p]);
        let carries = below[i].len() > 1;
        let mut local_t: Vec<Vec3> = (0..n).map(|k| unreduced(i, k).0).collect();
        if let Some(c) = tr_of[i] {
            let vs = &anim.translations[c].1;
            let (bands, pinned): (Vec<f32>, Vec<bool>) = (0..n)
                .map(|k| {
                    // Measured from the parent's place.
                    let at = Vec3::from(parent(&truth_world, k).translation);
                    let off = [&fit_world, &fit_world_nlerp]
                        .map(|w| Vec3::from(parent(w, k).translation).distance(at));
                    band_at(k, at, off, parent_turn(k), false, 1.8 * RESAMPLE)
                })
                .unzip();
            // The components that move share the band; one that does not stays as it is (the
            // hips' travel over a root that carries it is nothing, exactly).
            let moves: [bool; 3] = std::array::from_fn(|c| vs.iter().any(|v| v[c] != vs[0][c]));
            let per = 1.0 / (moves.iter().filter(|&&m| m).count().max(1) as f64).sqrt();
            let per = moves.map(|m| if m { per } else { 0.0 });
            let y: Vec<[f64; 3]> = vs.iter().map(|v| v.to_array().map(f64::from)).collect();
            let (kept, values) = band_fit(
                times,
                &y,
                |k| per.map(|p| 0.999 * p * f64::from(bands[k].min(1.0))),
                &keep,
                &pinned,
                f64::INFINITY,
                |_, _, _, _| true,
            );
            let mut values: Vec<Vec3> =
                values.iter().map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
            let mut kept = kept;
            if resample {
                resample_keys(&mut kept, &mut values, times, &keep, protect, lerp_reproduces);
            }
            for (k, (a, b)) in between_keys(&kept, n).enumerate() {
                local_t[k] = values[a].lerp(values[b], u(kept[a], kept[b], k).clamp(0.0, 1.0));
            }
            let channel = Channel {
                joint: i,
                times: kept.iter().map(|&k| times[k]).collect(),
                values: Values::Translation(values),
                quantized: false,
            };
            out.push((channel, kept));
        }
        let mut local_r: Vec<Quat> = (0..n).map(|k| unreduced(i, k).1).collect();
        let mut local_r_nlerp = local_r.clone();
        if let Some(c) = rot_of[i] {
            let qs = &anim.rotations[c].1;
            let (axis, turn) = &turns[c];
            let (bands, pinned): (Vec<f32>, Vec<bool>) = (0..n)
                .map(|k| {
                    let at = parent(&truth_world, k).transform_point3(unreduced(i, k).0);
                    let off = [&fit_world, &fit_world_nlerp]
                        .map(|w| parent(w, k).transform_point3(local_t[k]).distance(at));
                    band_at(k, at, off, parent_turn(k), true, 2.0 * RESAMPLE)
                })
                .unzip();
            let chord = |k: usize| chord_of(bands[k].min(1.0));
            let rot = |a: f64| Quat::from_axis_angle(*axis, a as f32);
            let reproduces = |a: usize, b: usize, qa: Quat, qb: Quat| {
                let qb = if qa.dot(qb) < 0.0 { -qb } else { qb };
                between(qa, qb) <= chord_of(MAX_KEY_TURN)
                    && (a + 1..b).all(|k| {
                        let t = u(a, b, k);
                        between(qa.slerp(qb, t), qs[k]) <= chord(k)
                            && between(nlerp(qa, qb, t), qs[k]) <= chord(k)
                    })
            };
            let y: Vec<[f64; 1]> = turn.iter().map(|&a| [a]).collect();
            let (kept, angles) = band_fit(
                times,
                &y,
                |k| [0.98 * f64::from(bands[k].min(1.0))],
                &keep,
                &pinned,
                0.999 * f64::from(MAX_KEY_TURN),
                |a, b, va, vb| {
                    // Over a small turn a slerp is the line in angle the bands hold, and
                    // component-wise interpolation strays from it by `Δ³/250` at most: within
                    // the bands' margin, it needs no check.
                    let turn = (vb[0] - va[0]).abs();
                    let narrowest = (a + 1..b).map(|k| bands[k]).fold(f32::INFINITY, f32::min);
                    (turn <= f64::from(MAX_KEY_TURN) && turn.powi(3) / 250.0 <= 0.01 * f64::from(narrowest))
                        || reproduces(a, b, rot(va[0]), rot(vb[0]))
                },
            );
            let mut values: Vec<Quat> = angles.iter().map(|a| rot(a[0])).collect();
            for k in 1..values.len() {
                if values[k].dot(values[k - 1]) < 0.0 {
                    values[k] = -values[k];
                }
            }
            if quantize {
                // On the integer grid, each key the grid point that puts what the joint moves
                // nearest to where it should be, given the keys chosen above it: the channels
                // below then see the rounding as what it is and make up for it.
                for (j, &k) in kept.iter().enumerate() {
                    let (targets, count) =
                        snap_targets(scene, probes, &origin, &children_of[i], i, &truth[offsets[k]..]);
                    values[j] = snap_toward(
                        values[j],
                        &Mat4::from(parent(&fit_world, k)),
                        local_t[k],
                        &targets[..count],
                    );
                }
            }
            let mut kept = kept;
            if resample {
                // The channels below see what those drops cost.
                resample_keys(&mut kept, &mut values, times, &keep, protect, slerp_reproduces);
            }
            // What the keys do between them matters only to the joints this one carries.
            if carries {
                let unit: Vec<Quat> = values.iter().map(|q| q.normalize()).collect();
                for (k, (a, b)) in between_keys(&kept, n).enumerate() {
                    let (qa, qb) = (unit[a], unit[b]);
                    let t = u(kept[a], kept[b], k).clamp(0.0, 1.0);
                    local_r[k] = qa.slerp(qb, t);
                    local_r_nlerp[k] = nlerp(qa, if qa.dot(qb) < 0.0 { -qb } else { qb }, t);
                }
            }
            let channel = Channel {
                joint: i,
                times: kept.iter().map(|&k| times[k]).collect(),
                values: Values::Rotation(values),
                quantized: quantize,
            };
            out.push((channel, kept));
        }
        // Where the keys put a joint's frame and how far they turn it matter only to the
        // joints it carries.
        if !carries {
            continue;
        }
        for k in 0..n {
            let m = Affine3A::from_rotation_translation(local_r[k], local_t[k]);
            fit_world[k * nj + i] = parent(&fit_world, k) * m;
            let m = Affine3A::from_rotation_translation(local_r_nlerp[k], local_t[k]);
            fit_world_nlerp[k * nj + i] = parent(&fit_world_nlerp, k) * m;
            let should = unreduced(i, k).1;
            let up = joints[i].parent.map_or([0.0; 2], |p| turned[k * nj + p]);
            let turn = |q: Quat, up: f32| {
                let d = q * should.conjugate();
                let d = if d.w < 0.0 { -d } else { d };
                match common {
                    // About one axis the turns add as they are: some make up for others.
                    Some(axis) => up + 2.0 * d.xyz().dot(axis).atan2(d.w),
                    None => up + 2.0 * d.xyz().length().min(1.0).asin(),
                }
            };
            turned[k * nj + i] = [turn(local_r[k], up[0]), turn(local_r_nlerp[k], up[1])];
        }
    }
    // In [`reduce_with`]'s order (the rotations', then the translations', each as the
    // animation has them), which the blocks' channels are merged in.
    let rank = |c: &Channel| match c.values {
        Values::Rotation(_) => rot_of[c.joint].unwrap_or(0),
        Values::Translation(_) => anim.rotations.len() + tr_of[c.joint].unwrap_or(0),
    };
    out.sort_by_key(|(c, _)| rank(c));
    Some(out)
}

/// Where each joint's probes start among a sample's (one more entry: where they end).
fn probe_origins(probes: &[Vec<Vec3>]) -> Vec<usize> {
    let mut origin = vec![0; probes.len() + 1];
    for (i, p) in probes.iter().enumerate() {
        origin[i + 1] = origin[i] + p.len();
    }
    origin
}

/// What [`snap_toward`] puts nearest for joint `i` (up to eight, and how many): each of its
/// `children` (its offset, and where the sample's probes put it) and its own probes past
/// its place, given `sample`, the probes of one sample.
fn snap_targets(
    scene: &Scene,
    probes: &[Vec<Vec3>],
    origin: &[usize],
    children: &[usize],
    i: usize,
    sample: &[Vec3],
) -> ([(Vec3, Vec3); 8], usize) {
    let mut targets = [(Vec3::ZERO, Vec3::ZERO); 8];
    let mut count = 0;
    let locals = children
        .iter()
        .map(|&d| (scene.joints[d].translation, sample[origin[d]]))
        .chain(probes[i].iter().enumerate().skip(1).map(|(p, local)| (*local, sample[origin[i] + p])));
    for target in locals.take(targets.len()) {
        targets[count] = target;
        count += 1;
    }
    (targets, count)
}

/// Of the grid points of normalized 16-bit integers around `q` (each component rounded, and
/// one step either way) that a reader takes for a unit quaternion (length within 2e-5 of one)
/// and that turn at most a step and a half from it, the one that puts `targets` (offsets rigid
/// with the joint, and where each should end up) nearest, for the joint at `translation` in
/// `parent`; [`snap`]'s choice when there is none.
///
/// A grid step turns by a thirty-thousandth, over which the targets move linearly: an offset
/// `d` of the components turns the joint by `ω = 2 vec(d q*)` (its part along `q` only
/// rescales it), which moves a target at `v` (from the joint) by `ω × v`. Each grid point then
/// costs a few multiplications per target.
fn snap_toward(q: Quat, parent: &Mat4, translation: Vec3, targets: &[(Vec3, Vec3)]) -> Quat {
    const S: f32 = 32767.0;
    let q = q.normalize();
    let qa = q.to_array();
    let base = qa.map(|c| (c * S).round());
    // Per target: how far it is from where it should be, and where it is from the joint.
    let n = targets.len().min(8);
    let mut off = [Vec3::ZERO; 8];
    let mut arm = [Vec3::ZERO; 8];
    for (t, (local, want)) in targets.iter().take(n).enumerate() {
        arm[t] = parent.transform_vector3(q * *local);
        off[t] = parent.transform_point3(translation) + arm[t] - *want;
    }
    // The turn, in the parent's frame, of a unit offset of each component.
    let conj = q.conjugate();
    let turn: [Vec3; 4] = std::array::from_fn(|c| {
        let mut e = [0.0; 4];
        e[c] = 2.0 / S;
        parent.transform_vector3((Quat::from_array(e) * conj).xyz())
    });
    // Lengths (squared, in grid steps) a reader takes for one.
    let (lo, hi) = (f64::from(S) * (1.0 - 2e-5), f64::from(S) * (1.0 + 2e-5));
    let (lo, hi) = (lo * lo, hi * hi);
    // A zero component stays zero; the others may move a step either way.
    let range = |c: usize| if base[c] == 0.0 { 0..=0 } else { -1..=1 };
    let mut best = None;
    let mut best_miss = f32::INFINITY;
    for s0 in range(0) {
        for s1 in range(1) {
            for s2 in range(2) {
                for s3 in range(3) {
                    let g =
                        [base[0] + s0 as f32, base[1] + s1 as f32, base[2] + s2 as f32, base[3] + s3 as f32];
                    let len2: f64 = g.iter().map(|&c| f64::from(c) * f64::from(c)).sum();
                    if !(lo..=hi).contains(&len2) {
                        continue;
                    }
                    // The turn from `q`, in steps: the part of the offset across `q`.
                    let d: [f32; 4] = std::array::from_fn(|c| g[c] - qa[c] * S);
                    let along: f32 = (0..4).map(|c| d[c] * qa[c]).sum();
                    if d.iter().map(|x| x * x).sum::<f32>() - along * along > 1.5 * 1.5 {
                        continue;
                    }
                    let omega = turn[0] * d[0] + turn[1] * d[1] + turn[2] * d[2] + turn[3] * d[3];
                    let miss: f32 = (0..n).map(|t| (off[t] + omega.cross(arm[t])).length()).sum();
                    if miss < best_miss {
                        best_miss = miss;
                        best = Some(g);
                    }
                }
            }
        }
    }
    best.map_or_else(|| snap(q), |g| Quat::from_array(g.map(|c| c / S)))
}

/// Snaps the rotation keys to the grid of normalized 16-bit integers, down each chain in
/// time order: at each key, of the grid points around it, the one that puts the joint's
/// children and its own furthest vertex nearest to the unreduced motion, given the grid
/// points already chosen above it. Rounding errors then do not add up along a limb, and a
/// planted foot stays planted.
fn snap_chains(
    scene: &Scene,
    anim: &Animation,
    channels: &mut [(Channel, Vec<usize>)],
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
) {
    let joints = &scene.joints;
    let nj = joints.len();
    let n = anim.times.len();
    let origin = probe_origins(probes);
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nj];
    for (i, j) in joints.iter().enumerate() {
        if let Some(p) = j.parent {
            children[p].push(i);
        }
    }
    let mut rot_of = vec![None; nj];
    let mut tr_of = vec![None; nj];
    for (c, (ch, _)) in channels.iter().enumerate() {
        match ch.values {
            Values::Rotation(_) => rot_of[ch.joint] = Some(c),
            Values::Translation(_) => tr_of[ch.joint] = Some(c),
        }
    }
    // The key at or after the current sample, per channel.
    let mut next = vec![0usize; channels.len()];
    let mut world = vec![Mat4::IDENTITY; nj];
    for k in 0..n {
        let t = anim.times[k];
        for c in 0..channels.len() {
            while channels[c].1.get(next[c]).is_some_and(|&s| s < k) {
                next[c] += 1;
            }
        }
        let value = |ch: &Channel, next: usize| -> (usize, usize, f32) {
            let b = next.min(ch.times.len() - 1);
            let a = if ch.times[b] > t && b > 0 { b - 1 } else { b };
            let span = ch.times[b] - ch.times[a];
            (a, b, if span > 0.0 { ((t - ch.times[a]) / span).clamp(0.0, 1.0) } else { 0.0 })
        };
        for i in 0..nj {
            let parent = joints[i].parent.map_or(Mat4::IDENTITY, |p| world[p]);
            let translation = tr_of[i].map_or(joints[i].translation, |c| {
                let (a, b, u) = value(&channels[c].0, next[c]);
                match &channels[c].0.values {
                    Values::Translation(v) => v[a].lerp(v[b], u),
                    Values::Rotation(_) => joints[i].translation,
                }
            });
            let rotation = match rot_of[i] {
                None => joints[i].rotation,
                Some(c) => {
                    let at_key = channels[c].1.get(next[c]) == Some(&k);
                    let (a, b, u) = value(&channels[c].0, next[c]);
                    let Values::Rotation(qs) = &mut channels[c].0.values else { unreachable!() };
                    if at_key {
                        // Where the joint's children and its furthest vertex end up, for a
                        // rotation `q`: parent * (translation + q * local).
                        let (targets, count) =
                            snap_targets(scene, probes, &origin, &children[i], i, &truth[offsets[k]..]);
                        let best = snap_toward(qs[b], &parent, translation, &targets[..count]);
                        qs[b] = best;
                        best.normalize()
                    } else {
                        qs[a].slerp(qs[b], u).normalize()
                    }
                }
            };
            world[i] = parent * Mat4::from_rotation_translation(rotation, translation);
        }
    }
    for (ch, _) in channels.iter_mut() {
        if let Values::Rotation(qs) = &mut ch.values {
            // A key no sample reached (none: every key is at a sample) would still be snapped.
            for q in qs.iter_mut() {
                let g = (*q * 32767.0).to_array().map(f32::round);
                if g.iter().zip(q.to_array()).any(|(g, c)| g / 32767.0 != c) {
                    *q = snap(*q);
                }
            }
            ch.quantized = true;
        }
    }
}

/// Local transforms of every joint at each of the animation's sample times (those of `only`,
/// if given), by `sample`, folded into world positions of the probes and handed to `visit`
/// sample by sample.
fn world_probes(
    scene: &Scene,
    probes: &[Vec<Vec3>],
    n: usize,
    only: Option<&[bool]>,
    mut local: impl FnMut(usize, usize) -> (Option<Vec3>, Option<Quat>),
    mut visit: impl FnMut(usize, &[Vec3]),
) {
    let joints = &scene.joints;
    let mut world = vec![Affine3A::IDENTITY; joints.len()];
    let mut points = Vec::new();
    for k in 0..n {
        if only.is_some_and(|only| !only[k]) {
            continue;
        }
        points.clear();
        for (i, j) in joints.iter().enumerate() {
            let (t, r) = local(i, k);
            let m = Affine3A::from_rotation_translation(r.unwrap_or(j.rotation), t.unwrap_or(j.translation));
            world[i] = j.parent.map_or(m, |p| world[p] * m);
            points.extend(probes[i].iter().map(|p| world[i].transform_point3(*p)));
        }
        visit(k, &points);
    }
}

/// The largest distance, over every sample and every probe, between the reduced channels'
/// motion and the unreduced animation's (`truth`), for every kind of [`Reader`] the keys
/// differ for.
fn largest_error(
    scene: &Scene,
    anim: &Animation,
    channels: &[Channel],
    probes: &[Vec<Vec3>],
    truth: &(Vec<Vec3>, Vec<usize>),
    bound: f32,
    over: &mut [bool],
) -> f32 {
    // Between neighbouring keys that turn no more than `NARROW` apart, interpolating the
    // components strays from a slerp by under half a micrometre a metre (the turn cubed over
    // 250): the same motion, and not worth measuring again. Only the samples inside a wider
    // turn of some channel are measured for such readers.
    let n = anim.times.len();
    let mut wide_at = vec![false; n];
    for c in channels {
        let Values::Rotation(q) = &c.values else { continue };
        for (w, t) in q.windows(2).zip(c.times.windows(2)) {
            if between(w[0].normalize(), w[1].normalize()) > chord_of(NARROW) {
                let from = anim.times.partition_point(|x| *x <= t[0]);
                let to = anim.times.partition_point(|x| *x < t[1]);
                for m in wide_at.iter_mut().take(to).skip(from) {
                    *m = true;
                }
            }
        }
    }
    let wide = wide_at.contains(&true);
    // Keys on the 16-bit grid are a little off unit length, which a reader that takes them as
    // they are (three.js) turns into a little scaling of everything below the joint.
    let quantized = channels.iter().any(|c| c.quantized && matches!(c.values, Values::Rotation(_)));
    let mut readers = vec![Reader::Slerp];
    if quantized {
        readers.push(Reader::RawSlerp);
    }
    if wide {
        readers.push(Reader::ComponentWise);
    }
    let only = |reader: Reader| (reader == Reader::ComponentWise).then_some(&wide_at[..]);
    if readers.len() == 1 {
        return error_against(scene, anim, channels, probes, truth, readers[0], None, (bound, over, None));
    }
    // The kinds of reader at once, where cores are free.
    let passes = crate::cores::map(readers.len(), |pass| {
        let mut missed = vec![false; over.len()];
        let reader = readers[pass];
        let err = error_against(
            scene,
            anim,
            channels,
            probes,
            truth,
            reader,
            only(reader),
            (bound, &mut missed, None),
        );
        (err, missed)
    });
    let mut worst = 0.0f32;
    for (err, missed) in passes {
        worst = worst.max(err);
        for (o, m) in over.iter_mut().zip(missed) {
            *o |= m;
        }
    }
    worst
}

/// How a reader interpolates rotation keys.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reader {
    /// By slerp, normalized (Godot, Unity, glTF-Transform).
    Slerp,
    /// By slerp of the keys as they are, as three.js does: a key exactly, and between keys
    /// the slerp formula unnormalized (normalized only where it falls back to a lerp).
    RawSlerp,
    /// Each component on its own, then normalized, as Blender's importer does.
    ComponentWise,
}

/// three.js's `Quaternion.slerpFlat`, in its doubles: `a` at 0 and `b` at 1 as they are, and
/// between them the slerp formula, which keeps the keys' lengths off one.
fn raw_slerp(a: Quat, b: Quat, u: f32) -> Quat {
    if u == 0.0 {
        return a;
    }
    if u == 1.0 {
        return b;
    }
    let (a, b) = (a.to_array().map(f64::from), b.to_array().map(f64::from));
    let t = f64::from(u);
    let cos: f64 = (0..4).map(|c| a[c] * b[c]).sum();
    let dir = if cos >= 0.0 { 1.0 } else { -1.0 };
    let sqr_sin = 1.0 - cos * cos;
    let (mut s, mut t2) = (1.0 - t, t);
    if sqr_sin > f64::EPSILON {
        let sin = sqr_sin.sqrt();
        let len = sin.atan2(cos * dir);
        s = (s * len).sin() / sin;
        t2 = (t2 * len).sin() / sin;
    }
    let mut q: [f64; 4] = std::array::from_fn(|c| a[c] * s + b[c] * t2 * dir);
    if sqr_sin <= f64::EPSILON {
        let f = 1.0 / q.iter().map(|x| x * x).sum::<f64>().sqrt();
        q = q.map(|x| x * f);
    }
    Quat::from_array(q.map(|x| x as f32))
}

/// A turn between neighbouring keys under which interpolating quaternion components one by one
/// and slerping agree within 5e-7 rad.
const NARROW: f32 = 0.05;

/// The unreduced motion's probes, sample after sample, and where each sample's start.
fn truth(scene: &Scene, anim: &Animation, probes: &[Vec<Vec3>]) -> (Vec<Vec3>, Vec<usize>) {
    let n = anim.times.len();
    let nj = scene.joints.len();
    let mut rot_of: Vec<Option<&Vec<Quat>>> = vec![None; nj];
    let mut tr_of: Vec<Option<&Vec<Vec3>>> = vec![None; nj];
    for (j, qs) in &anim.rotations {
        rot_of[*j] = Some(qs);
    }
    for (j, vs) in &anim.translations {
        tr_of[*j] = Some(vs);
    }
    // In runs of a block's length, on the cores there are.
    let runs = crate::cores::runs(n, BLOCK, |run| {
        let s = run.start;
        let (mut truth, mut ends) = (Vec::new(), Vec::new());
        world_probes(
            scene,
            probes,
            run.len(),
            None,
            |i, k| (tr_of[i].map(|v| v[s + k]), rot_of[i].map(|q| q[s + k])),
            |_, p| {
                truth.extend_from_slice(p);
                ends.push(truth.len());
            },
        );
        (truth, ends)
    });
    let mut truth: Vec<Vec3> = Vec::with_capacity(runs.iter().map(|(t, _)| t.len()).sum());
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    for (t, ends) in runs {
        let base = truth.len();
        truth.extend_from_slice(&t);
        offsets.extend(ends.iter().map(|e| base + e));
    }
    (truth, offsets)
}

/// Where [`error_against`] tells what strayed: the bound, the samples at which anything
/// strayed past it, and (if wanted) each sample and probe place that did.
type Strays<'a> = (f32, &'a mut [bool], Option<&'a mut Vec<(usize, usize)>>);

/// The largest distance from `truth` of the reduced channels' probes, with rotations
/// interpolated as `reader` does, at every sample or those of `only`.
#[allow(clippy::too_many_arguments)]
fn error_against(
    scene: &Scene,
    anim: &Animation,
    channels: &[Channel],
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
    reader: Reader,
    only: Option<&[bool]>,
    (bound, over, mut hits): Strays,
) -> f32 {
    let n = anim.times.len();
    let nj = scene.joints.len();
    // The reduced channels, each walked with its own cursor through its keys.
    let mut rot_ch: Vec<Option<(&[f32], &[Quat])>> = vec![None; nj];
    let mut tr_ch: Vec<Option<(&[f32], &[Vec3])>> = vec![None; nj];
    for c in channels {
        match &c.values {
            Values::Rotation(q) => rot_ch[c.joint] = Some((&c.times, q)),
            Values::Translation(v) => tr_ch[c.joint] = Some((&c.times, v)),
        }
    }
    let mut rot_cursor = vec![0usize; nj];
    let mut tr_cursor = vec![0usize; nj];
    let at = |times: &[f32], cursor: &mut usize, t: f32| -> (usize, usize, f32) {
        while *cursor + 2 < times.len() && times[*cursor + 1] <= t {
            *cursor += 1;
        }
        let (a, b) = (*cursor, (*cursor + 1).min(times.len() - 1));
        let span = times[b] - times[a];
        let u = if span > 0.0 { ((t - times[a]) / span).clamp(0.0, 1.0) } else { 0.0 };
        (a, b, u)
    };
    let mut worst = 0.0f32;
    world_probes(
        scene,
        probes,
        n,
        only,
        |i, k| {
            let t = anim.times[k];
            let tr = tr_ch[i].map(|(ts, v)| {
                let (a, b, u) = at(ts, &mut tr_cursor[i], t);
                v[a].lerp(v[b], u)
            });
            let rot = rot_ch[i].map(|(ts, q)| {
                let (a, b, u) = at(ts, &mut rot_cursor[i], t);
                match reader {
                    Reader::ComponentWise => {
                        let b = if q[a].dot(q[b]) < 0.0 { -q[b] } else { q[b] };
                        Quat::from_vec4(Vec4::from(q[a]).lerp(Vec4::from(b), u)).normalize()
                    }
                    Reader::Slerp => q[a].slerp(q[b], u).normalize(),
                    Reader::RawSlerp => raw_slerp(q[a], q[b], u),
                }
            });
            (tr, rot)
        },
        |k, p| {
            for (place, (x, y)) in p.iter().zip(&truth[offsets[k]..offsets[k + 1]]).enumerate() {
                let d = x.distance(*y);
                worst = worst.max(d);
                if d > bound {
                    if let Some(o) = over.get_mut(k) {
                        *o = true;
                    }
                    if let Some(hits) = hits.as_deref_mut() {
                        hits.push((k, place));
                    }
                }
            }
        },
    );
    worst
}

/// The animation's channels, reduced so that no joint and no skinned vertex strays more than
/// `tol.distance` from the unreduced motion at any sample; the error it measured is returned
/// beside them.
///
/// A long clip is reduced in blocks of [`BLOCK`] samples that share their end samples, where
/// every channel keeps a key. Each block's keys then depend on its own samples only (a shared
/// key snaps alike in both, from the same samples), so the cost grows with the clip's length
/// and no faster: each block is tried and measured on its own, and a block that misses the
/// bound is reduced again without the rest.
///
/// Under a tight bound (a few tenths of a millimetre) the rounding to 16-bit integers leaves
/// too little of it, and keys of their own times cost more than time tracks shared between
/// channels: where the reduced keys would take more bytes than those of a zero bound (which
/// hold any bound), those are taken instead. Only keys that take most of what every sample
/// would are weighed so.
#[must_use]
pub fn reduce_animation(scene: &Scene, anim: &Animation, tol: Tolerance) -> (Vec<Channel>, f32) {
    let (channels, err) = reduce_within(scene, anim, tol);
    let exact = Tolerance { distance: 0.0, quantize: false };
    if tol != exact && 4 * key_bytes(&channels) > 3 * every_sample_bytes(anim) {
        let (exact_channels, exact_err) = reduce_within(scene, anim, exact);
        if key_bytes(&exact_channels) < key_bytes(&channels) {
            return (exact_channels, exact_err);
        }
    }
    (channels, err)
}

/// The bytes of the channels' keys as written: each distinct time track once, and the values.
fn key_bytes(channels: &[Channel]) -> usize {
    let mut bytes = 0;
    for (i, c) in channels.iter().enumerate() {
        if !channels[..i].iter().any(|d| d.times == c.times) {
            bytes += 4 * c.times.len();
        }
        let value = match c.values {
            Values::Rotation(_) if c.quantized => 8,
            Values::Rotation(_) => 16,
            Values::Translation(_) => 12,
        };
        bytes += value * c.times.len();
    }
    bytes
}

/// The bytes of every sample of every channel as floats, on one shared time track.
fn every_sample_bytes(anim: &Animation) -> usize {
    let n = anim.times.len();
    n * (4 + 16 * anim.rotations.len() + 12 * anim.translations.len())
}

/// [`reduce_animation`] within `tol`, whatever the bytes.
fn reduce_within(scene: &Scene, anim: &Animation, tol: Tolerance) -> (Vec<Channel>, f32) {
    let rest = scene.rest_world();
    let far = furthest_vertices(scene, &rest);
    let lever = levers(scene, &far, &rest);
    let probes = probes(scene, &far);
    let truth = truth(scene, anim, &probes);
    let still = Still::find(scene, &probes, &truth);
    let fit = Fit { scene, tol, lever: &lever, probes: &probes };
    let n = anim.times.len();
    let blocks = blocks(n);
    // The blocks are independent of one another: each starts and ends on its samples.
    let fitted = crate::cores::map(blocks.len(), |b| {
        let (s, e) = blocks[b];
        if (s, e) == (0, n.saturating_sub(1)) {
            return fit.block(anim, &truth, &still);
        }
        let (t, o) = &truth;
        let sub_truth = (t[o[s]..o[e + 1]].to_vec(), o[s..=e + 1].iter().map(|x| x - o[s]).collect());
        fit.block(&slice(anim, s, e), &sub_truth, &still.slice(s, e))
    });
    let mut merged: Vec<Channel> = Vec::new();
    let mut worst = 0.0f32;
    for fitted in fitted {
        let Some((channels, err)) = fitted else {
            // The bounds that hold by construction, in floats, over the whole clip.
            return fit.floats(anim, &truth, &still);
        };
        worst = worst.max(err);
        if merged.is_empty() {
            merged = channels;
            continue;
        }
        // The block's first key is the last one's last, at the same sample.
        for (m, c) in merged.iter_mut().zip(channels) {
            m.quantized &= c.quantized;
            m.times.extend_from_slice(&c.times[1..]);
            match (&mut m.values, c.values) {
                (Values::Rotation(a), Values::Rotation(b)) => a.extend_from_slice(&b[1..]),
                (Values::Translation(a), Values::Translation(b)) => a.extend_from_slice(&b[1..]),
                _ => unreachable!("the blocks' channels come in the same order"),
            }
        }
    }
    (merged, worst)
}

/// How many times a block's keys are mended ([`Fit::mend`]) before it is reduced again.
const MENDS: usize = 5;

/// The most samples of a block that are mended at once: a block that misses at more is
/// reduced again, more tightly.
const MEND_SAMPLES: usize = 8;

/// `value` as the key at time `t`: the one there replaced, or one more in time order.
fn key_at<T>(times: &mut Vec<f32>, values: &mut Vec<T>, t: f32, value: T) {
    let s = times.partition_point(|x| *x < t);
    if times.get(s) == Some(&t) {
        values[s] = value;
    } else {
        times.insert(s, t);
        values.insert(s, value);
    }
}

/// How many samples a block of [`reduce_animation`] spans at most: at 60 fps, 8.5 s.
pub const BLOCK: usize = 512;

/// The blocks of a clip of `n` samples: inclusive sample ranges, each sharing its first
/// sample with the last of the one before; the last block takes in a remainder under half a
/// block.
fn blocks(n: usize) -> Vec<(usize, usize)> {
    let last = n.saturating_sub(1);
    let mut out = Vec::new();
    let mut s = 0;
    while s < last || out.is_empty() {
        let e = if last - s < BLOCK + BLOCK / 2 { last } else { s + BLOCK };
        out.push((s, e));
        s = e;
    }
    out
}

/// Samples `s..=e` of an animation, as an animation of their own.
fn slice(anim: &Animation, s: usize, e: usize) -> Animation {
    Animation {
        name: anim.name.clone(),
        times: anim.times[s..=e].to_vec(),
        keep: (s..=e).map(|k| anim.keep.get(k).copied().unwrap_or(false)).collect(),
        tolerance: anim.tolerance,
        rotations: anim.rotations.iter().map(|(j, q)| (*j, q[s..=e].to_vec())).collect(),
        translations: anim.translations.iter().map(|(j, v)| (*j, v[s..=e].to_vec())).collect(),
        extras: serde_json::Value::Null,
        clips: Vec::new(),
    }
}

/// What the reduction of one block needs of the scene.
struct Fit<'a> {
    scene: &'a Scene,
    tol: Tolerance,
    lever: &'a [f32],
    probes: &'a [Vec<Vec3>],
}

impl Fit<'_> {
    fn bound(&self) -> f32 {
        self.tol.distance.max(0.0)
    }

    /// The most channels any one joint depends on (the root translation among them): with the
    /// bound shared out that many times, the errors cannot add up past it.
    fn most(&self) -> f32 {
        let joints = &self.scene.joints;
        let mut depth = vec![1usize; joints.len()];
        for (i, j) in joints.iter().enumerate() {
            depth[i] = j.parent.map_or(2, |p| depth[p] + 1);
        }
        depth.iter().copied().max().unwrap_or(1) as f32
    }

    /// Joint `j`'s angle bound when the distance bound is shared out `share` times.
    fn angle(&self, share: f32, j: usize) -> f32 {
        self.bound() / (share * self.lever.get(j).copied().unwrap_or(0.0).max(1e-3))
    }

    /// A block's channels, reduced, snapped and measured; `None` when no share held.
    ///
    /// The bound each channel gets is `bound / (share * lever)`. The errors of a limb's joints
    /// seldom peak together, so a share that holds for most blocks on the first try is tried
    /// first (each try measures the whole block twice over), measured, and grown by what it
    /// missed by. Keys whose dropping by glTF-Transform's rule spans a sample that missed also
    /// stay on the next try: on a long lever its tolerance is more than the bound, and what
    /// its drops cost does not shrink with the share.
    fn block(
        &self,
        anim: &Animation,
        truth: &(Vec<Vec3>, Vec<usize>),
        still: &Still,
    ) -> Option<(Vec<Channel>, f32)> {
        let (scene, tol, bound) = (self.scene, self.tol, self.bound());
        let n = anim.times.len();
        let attempt = |share: f32, protect: &Missed, over: &mut [bool]| {
            let mut channels =
                reduce_with(anim, |j| self.angle(share, j), bound / share, still, bound > 0.0, protect);
            if tol.quantize {
                snap_chains(scene, anim, &mut channels, self.probes, truth);
            }
            if tol.quantize && bound > 0.0 {
                for (c, samples) in &mut channels {
                    resample_snapped(c, samples, protect);
                }
            }
            let channels: Vec<Channel> = channels.into_iter().map(|(c, _)| c).collect();
            let err = largest_error(scene, anim, &channels, self.probes, truth, bound, over);
            (channels, err)
        };
        // The budgeted reduction first; if the rounding or glTF-Transform's drops took it
        // over, once more with the budget cut by more than it missed by and those drops kept
        // where it missed.
        let mut budget = BUDGET * bound;
        let mut missed = vec![false; n];
        for _ in 0..2 {
            let Some(channels) = reduce_budgeted(
                scene,
                anim,
                self.probes,
                truth,
                still,
                budget,
                tol.quantize,
                bound > 0.0,
                &Missed::new(&missed),
            ) else {
                break;
            };
            let mut channels: Vec<Channel> = channels.into_iter().map(|(c, _)| c).collect();
            let mut over = vec![false; n];
            let err = largest_error(scene, anim, &channels, self.probes, truth, bound, &mut over);
            if err <= bound {
                return Some((channels, err));
            }
            // A miss at a few samples (the rounding's, mostly) is mended where it is, which
            // costs a key per channel there and a measure, not the whole block again. Where
            // that does not do, the block is reduced again as the first try missed.
            let mut mended_over = over.clone();
            let rounds = if bound > 0.0 { MENDS } else { 0 };
            for _ in 0..rounds {
                if !self.mend(anim, truth, &mut channels, &mended_over) {
                    break;
                }
                mended_over.fill(false);
                let err = largest_error(scene, anim, &channels, self.probes, truth, bound, &mut mended_over);
                if err <= bound {
                    return Some((channels, err));
                }
            }
            // What rounding adds hardly shrinks with the budget: cut by more than the miss.
            budget -= 2.0 * (err - bound) + 0.01 * bound;
            for (m, o) in missed.iter_mut().zip(&over) {
                *m |= *o;
            }
        }
        let most = self.most();
        let mut share = 2.5f32.min(most);
        let mut missed = vec![false; n];
        for _ in 0..ATTEMPTS {
            let mut over = vec![false; n];
            let (channels, err) = attempt(share, &Missed::new(&missed), &mut over);
            if err <= bound {
                return Some((channels, err));
            }
            if share >= most {
                break;
            }
            share = (share * (err / bound) * 1.1).min(most);
            for (m, o) in missed.iter_mut().zip(&over) {
                *m |= *o;
            }
        }
        None
    }

    /// Keys at each sample of `over` (a few, not the block's ends) in every channel that
    /// moves a probe that strayed there, with the unreduced motion's values, snapped root
    /// down as [`reduce_budgeted`] snaps them: there the keys then put every probe where it
    /// should be but for the rounding. `false`, and the channels as they were, where that
    /// cannot be done (too many samples, a key past [`MAX_KEY_TURN`] from its neighbours).
    fn mend(
        &self,
        anim: &Animation,
        sampled: &(Vec<Vec3>, Vec<usize>),
        channels: &mut [Channel],
        over: &[bool],
    ) -> bool {
        let (scene, probes) = (self.scene, self.probes);
        let (truth, offsets) = sampled;
        let joints = &scene.joints;
        let (nj, n) = (joints.len(), anim.times.len());
        let at: Vec<usize> = (0..n).filter(|&k| over[k]).collect();
        if at.is_empty()
            || at.len() > MEND_SAMPLES
            || at.iter().any(|&k| k == 0 || k + 1 >= n)
            || joints.iter().enumerate().any(|(i, j)| j.parent.is_some_and(|p| p >= i))
        {
            return false;
        }
        let origin = probe_origins(probes);
        // Which joints' probes strayed, at which of those samples, for any kind of reader.
        let mut hits = Vec::new();
        for reader in [Reader::Slerp, Reader::RawSlerp, Reader::ComponentWise] {
            let sink = (self.bound(), &mut [][..], Some(&mut hits));
            error_against(scene, anim, channels, probes, sampled, reader, Some(over), sink);
        }
        let mut rot_of = vec![None; nj];
        let mut tr_of = vec![None; nj];
        for (c, ch) in channels.iter().enumerate() {
            match ch.values {
                Values::Rotation(_) => rot_of[ch.joint] = Some(c),
                Values::Translation(_) => tr_of[ch.joint] = Some(c),
            }
        }
        let unreduced_rotation = |i: usize, k: usize| {
            anim.rotations.iter().find(|(j, _)| *j == i).map_or(joints[i].rotation, |(_, q)| q[k])
        };
        let unreduced_translation = |i: usize, k: usize| {
            anim.translations.iter().find(|(j, _)| *j == i).map_or(joints[i].translation, |(_, v)| v[k])
        };
        let children: Vec<Vec<usize>> =
            (0..nj).map(|i| (0..nj).filter(|&d| joints[d].parent == Some(i)).collect()).collect();
        let mut mended = channels.to_vec();
        let mut changed = false;
        for &k in &at {
            // The strayed joints and everything above them.
            let mut on = vec![false; nj];
            for &(_, place) in hits.iter().filter(|(h, _)| *h == k) {
                let mut q = Some(origin.partition_point(|&o| o <= place) - 1);
                while let Some(x) = q {
                    on[x] = true;
                    q = joints[x].parent;
                }
            }
            let t = anim.times[k];
            let mut world = vec![Mat4::IDENTITY; nj];
            for i in (0..nj).filter(|&i| on[i]) {
                let parent = joints[i].parent.map_or(Mat4::IDENTITY, |p| world[p]);
                let translation = unreduced_translation(i, k);
                if let Some(c) = tr_of[i] {
                    let ch = &mut mended[c];
                    let Values::Translation(v) = &mut ch.values else { unreachable!() };
                    key_at(&mut ch.times, v, t, translation);
                }
                let mut rotation = joints[i].rotation;
                if let Some(c) = rot_of[i] {
                    let ch = &mut mended[c];
                    let mut q = unreduced_rotation(i, k);
                    if ch.quantized {
                        let (targets, count) =
                            snap_targets(scene, probes, &origin, &children[i], i, &truth[offsets[k]..]);
                        q = snap_toward(q, &parent, translation, &targets[..count]);
                    }
                    let Values::Rotation(qs) = &mut ch.values else { unreachable!() };
                    let s = ch.times.partition_point(|x| *x < t);
                    // In the hemisphere of the keys around it, and no wider a turn from them.
                    let before = qs[s.saturating_sub(1).min(qs.len() - 1)];
                    if q.dot(before) < 0.0 {
                        q = -q;
                    }
                    let after = qs[if ch.times.get(s) == Some(&t) { s + 1 } else { s }.min(qs.len() - 1)];
                    let turn = |a: Quat| between(a.normalize(), q.normalize()) > chord_of(MAX_KEY_TURN);
                    if q.dot(after) < 0.0 || turn(before) || turn(after) {
                        return false;
                    }
                    key_at(&mut ch.times, qs, t, q);
                    rotation = q.normalize();
                }
                world[i] = parent * Mat4::from_rotation_translation(rotation, translation);
                changed = true;
            }
        }
        channels.clone_from_slice(&mended);
        changed
    }

    /// The bounds that hold by construction, in floats.
    fn floats(
        &self,
        anim: &Animation,
        truth: &(Vec<Vec3>, Vec<usize>),
        still: &Still,
    ) -> (Vec<Channel>, f32) {
        let most = self.most();
        let channels: Vec<Channel> =
            reduce_with(anim, |j| self.angle(most, j), self.bound() / most, still, false, &Missed::new(&[]))
                .into_iter()
                .map(|(c, _)| c)
                .collect();
        let err = largest_error(self.scene, anim, &channels, self.probes, truth, self.bound(), &mut []);
        (channels, err)
    }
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

    #[test]
    fn snapped_rotations_are_near_unit_and_near_the_rotation() {
        for k in 0..2000 {
            let a = k as f32 * 0.0137;
            let q = Quat::from_rotation_x(a) * Quat::from_rotation_y(0.3 * (a * 1.7).sin());
            let s = snap(q);
            assert!((s.length() - 1.0).abs() < 2e-5, "{q} -> {s}: length {}", s.length());
            assert!(
                between(s.normalize(), q) <= 1.5 / 32767.0 + 1e-6,
                "{q} -> {s}: {}",
                between(s.normalize(), q) * 32767.0
            );
            for c in s.to_array() {
                assert_eq!((c * 32767.0).round() / 32767.0, c);
            }
        }
    }

    /// The linear search picks a grid point whose true miss (each grid point normalized and
    /// applied exactly) is as small as the best one's, within a tenth of a micrometre.
    #[test]
    fn the_linear_grid_search_finds_the_exact_best() {
        const S: f32 = 32767.0;
        for k in 0..300 {
            let a = k as f32 * 0.173;
            let q = Quat::from_rotation_z(a) * Quat::from_rotation_x(0.7 * (a * 0.61).sin());
            let parent =
                Mat4::from_rotation_translation(Quat::from_rotation_y(a * 0.3), Vec3::new(0.1, 0.9, -0.2));
            let translation = Vec3::new(0.0, 0.3, 0.05);
            let locals = [Vec3::new(0.0, -0.45, 0.0), Vec3::new(0.04, -0.2, 0.09)];
            // Where the targets should be: a little off the unsnapped rotation, as after the
            // errors of the joints above.
            let nudge = Vec3::new(1e-5, -2e-5, 1.5e-5) * (a.cos() + 0.2);
            let targets: Vec<(Vec3, Vec3)> =
                locals.iter().map(|l| (*l, parent.transform_point3(translation + q * *l) + nudge)).collect();
            let miss = |g: Quat| -> f32 {
                let g = g.normalize();
                targets.iter().map(|(l, w)| parent.transform_point3(translation + g * *l).distance(*w)).sum()
            };
            let base = q.to_array().map(|c| (c * S).round());
            let mut exact = f32::INFINITY;
            for code in 0..81usize {
                let g: [f32; 4] =
                    std::array::from_fn(|c| base[c] + (code / 3usize.pow(c as u32) % 3) as f32 - 1.0);
                // A zero component stays zero (a turn about one axis stays about it).
                let moves_zero = (0..4).any(|c| base[c] == 0.0 && g[c] != 0.0);
                let g = Quat::from_array(g.map(|c| c / S));
                if !moves_zero && (g.length() - 1.0).abs() <= 2e-5 && between(g.normalize(), q) <= 1.5 / S {
                    exact = exact.min(miss(g));
                }
            }
            let chosen = snap_toward(q, &parent, translation, &targets);
            for c in chosen.to_array() {
                assert_eq!((c * S).round() / S, c);
            }
            assert!((chosen.length() - 1.0).abs() <= 2e-5);
            assert!(miss(chosen) <= exact + 1e-7, "{k}: {} against {exact}", miss(chosen));
        }
    }

    /// A root that travels, a chain of two joints on it and a sibling, all turning about Z.
    fn chain_and_sibling(n: usize) -> (Scene, Animation) {
        let joint = |name: &str, parent: Option<usize>, y: f32| crate::scene::Joint {
            name: name.into(),
            parent,
            translation: Vec3::new(0.0, y, 0.0),
            rotation: Quat::IDENTITY,
        };
        let scene = Scene {
            joints: vec![
                joint("hips", None, 1.0),
                joint("upper", Some(0), 0.3),
                joint("lower", Some(1), 0.3),
                joint("other", Some(0), -0.3),
            ],
            skinned: None,
            statics: Vec::new(),
            materials: Vec::new(),
            animation: None,
            camera: None,
        };
        let times: Vec<f32> = (0..n).map(|k| k as f32 / 60.0).collect();
        let turn = |j: usize| {
            (0..n).map(|k| Quat::from_rotation_z((k as f32 / 3.0 + j as f32).sin() * 0.3)).collect::<Vec<_>>()
        };
        let anim = Animation {
            name: "doodle".into(),
            times: times.clone(),
            keep: vec![false; n],
            tolerance: Tolerance::default(),
            rotations: vec![(1, turn(1)), (2, turn(2)), (3, turn(3))],
            translations: vec![(0, times.iter().map(|t| Vec3::new(0.0, 1.0, 0.5 * t)).collect())],
            extras: serde_json::Value::Null,
            clips: Vec::new(),
        };
        (scene, anim)
    }

    #[test]
    fn a_miss_at_a_sample_is_mended_with_keys_there_on_the_chain_that_strayed() {
        let n = 20;
        let (scene, anim) = chain_and_sibling(n);
        // Every sample a key, but for sample 10 of the upper joint's turn and of the
        // sibling's (whose turn moves nothing measured): only the lower joint strays, and
        // only there.
        let keys = |j: usize, skip: Option<usize>| {
            let (_, qs) = anim.rotations.iter().find(|(i, _)| *i == j).unwrap();
            let kept: Vec<usize> = (0..n).filter(|&k| Some(k) != skip).collect();
            Channel {
                joint: j,
                times: kept.iter().map(|&k| anim.times[k]).collect(),
                values: Values::Rotation(kept.iter().map(|&k| qs[k]).collect()),
                quantized: false,
            }
        };
        let mut channels = vec![keys(1, Some(10)), keys(2, Some(10)), keys(3, Some(10))];
        channels.push(Channel {
            joint: 0,
            times: anim.times.clone(),
            values: Values::Translation(anim.translations[0].1.clone()),
            quantized: false,
        });
        let tol = Tolerance { distance: 1e-6, quantize: false };
        let rest = scene.rest_world();
        let far = furthest_vertices(&scene, &rest);
        let (lever, probes) = (levers(&scene, &far, &rest), probes(&scene, &far));
        let truth = truth(&scene, &anim, &probes);
        let fit = Fit { scene: &scene, tol, lever: &lever, probes: &probes };
        let mut over = vec![false; n];
        let before = largest_error(&scene, &anim, &channels, &probes, &truth, tol.distance, &mut over);
        assert!(before > 1e-4, "{before}");
        assert_eq!((0..n).filter(|&k| over[k]).collect::<Vec<_>>(), [10]);
        let sibling = channels[2].clone();
        assert!(fit.mend(&anim, &truth, &mut channels, &over));
        // The chain down to what strayed keyed at the sample, with the unreduced values; the
        // sibling, which did not stray, as it was.
        for c in &channels[..2] {
            assert_eq!(c.times.len(), n);
            let Values::Rotation(qs) = &c.values else { unreachable!() };
            let (_, want) = anim.rotations.iter().find(|(i, _)| *i == c.joint).unwrap();
            assert_eq!(qs[10], want[10]);
        }
        assert_eq!(channels[2], sibling);
        let mut over = vec![false; n];
        let after = largest_error(&scene, &anim, &channels, &probes, &truth, tol.distance, &mut over);
        assert!(after <= tol.distance, "{after}");
        // Too many samples at once are not mended.
        let mut many = vec![true; n];
        many[0] = false;
        assert!(!fit.mend(&anim, &truth, &mut channels.clone(), &many));
    }

    #[test]
    fn a_key_at_a_time_replaces_the_one_there_or_goes_in_order() {
        let mut times = vec![0.0, 0.5, 1.0];
        let mut values = vec![1, 2, 3];
        key_at(&mut times, &mut values, 0.5, 20);
        key_at(&mut times, &mut values, 0.75, 25);
        key_at(&mut times, &mut values, 0.25, 15);
        assert_eq!(times, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(values, [1, 15, 20, 25, 3]);
    }

    /// three.js's reading of 16-bit keys: the keys themselves at their times, the slerp
    /// between unit keys, and between two equal keys off unit length their normalized value.
    #[test]
    fn the_raw_slerp_reads_keys_as_three_js_does() {
        let a = Quat::from_rotation_z(0.3);
        let b = Quat::from_rotation_z(0.9);
        let mid = raw_slerp(a, b, 0.5);
        assert!(mid.abs_diff_eq(Quat::from_rotation_z(0.6), 1e-6), "{mid:?}");
        let long = a * 1.00002;
        assert_eq!(raw_slerp(long, b, 0.0), long);
        assert_eq!(raw_slerp(long, b, 1.0), b);
        // Off unit length between distinct keys off it, not normalized.
        let between = raw_slerp(long, b * 1.00002, 0.5);
        assert!(between.length() > 1.000_005, "{}", between.length());
        // Equal keys: the lerp three.js falls back to, normalized.
        let same = raw_slerp(long, long, 0.5);
        assert!((same.length() - 1.0).abs() < 1e-6, "{}", same.length());
    }
}
