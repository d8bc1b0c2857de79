//! The reduced motion against the unreduced one, for each kind of reader.

use super::channel::{between, chord_of, Channel, Values};
use super::probes::world_probes;
use crate::scene::{Animation, Scene};
use glam::{Quat, Vec3, Vec4};

/// The largest distance, over every sample and every probe, between the reduced channels'
/// motion and the unreduced animation's (`truth`), for every kind of [`Reader`] the keys
/// differ for.
pub(super) fn largest_error(
    scene: &Scene,
    anim: &Animation,
    channels: &[Channel],
    probes: &[Vec<Vec3>],
    truth: &(Vec<Vec3>, Vec<usize>),
    bound: f32,
    over: &mut [bool],
) -> f32 {
    largest_error_at(scene, anim, channels, probes, truth, (bound, over), None, &mut [])
}

/// [`largest_error`] at the samples of `at` only (every sample without), each measured
/// sample's largest error, over every probe and kind of reader, into `errs` (where it has
/// room). Each sample's error depends only on the keys either side of it in each channel, so
/// after keys change in a few places only the samples between their neighbours need
/// measuring again.
#[allow(clippy::too_many_arguments)]
pub(super) fn largest_error_at(
    scene: &Scene,
    anim: &Animation,
    channels: &[Channel],
    probes: &[Vec<Vec3>],
    truth: &(Vec<Vec3>, Vec<usize>),
    (bound, over): (f32, &mut [bool]),
    at: Option<&[bool]>,
    errs: &mut [f32],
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
    if let Some(at) = at {
        for (w, a) in wide_at.iter_mut().zip(at) {
            *w &= *a;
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
    let only = |reader: Reader| if reader == Reader::ComponentWise { Some(&wide_at[..]) } else { at };
    if readers.len() == 1 {
        let sink = (bound, over, None, errs);
        return error_against(scene, anim, channels, probes, truth, readers[0], only(readers[0]), sink);
    }
    // The kinds of reader at once, where cores are free.
    let room = errs.len();
    let passes = crate::cores::map(readers.len(), |pass| {
        let (mut missed, mut pass_errs) = (vec![false; over.len()], vec![0.0f32; room]);
        let reader = readers[pass];
        let sink = (bound, &mut missed[..], None, &mut pass_errs[..]);
        let err = error_against(scene, anim, channels, probes, truth, reader, only(reader), sink);
        (err, missed, pass_errs)
    });
    let mut worst = 0.0f32;
    for (err, missed, pass_errs) in passes {
        worst = worst.max(err);
        for (o, m) in over.iter_mut().zip(missed) {
            *o |= m;
        }
        for (e, p) in errs.iter_mut().zip(pass_errs) {
            *e = e.max(p);
        }
    }
    worst
}

/// How a reader interpolates rotation keys.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Reader {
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
pub(super) fn raw_slerp(a: Quat, b: Quat, u: f32) -> Quat {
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
pub(super) const NARROW: f32 = 0.05;

/// Where [`error_against`] tells what strayed: the bound, the samples at which anything
/// strayed past it, (if wanted) each sample and probe place that did, and each measured
/// sample's largest error (where the slice has room).
pub(super) type Strays<'a> = (f32, &'a mut [bool], Option<&'a mut Vec<(usize, usize)>>, &'a mut [f32]);

/// The largest distance from `truth` of the reduced channels' probes, with rotations
/// interpolated as `reader` does, at every sample or those of `only`.
#[allow(clippy::too_many_arguments)]
pub(super) fn error_against(
    scene: &Scene,
    anim: &Animation,
    channels: &[Channel],
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
    reader: Reader,
    only: Option<&[bool]>,
    (bound, over, mut hits, errs): Strays,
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
                if let Some(e) = errs.get_mut(k) {
                    *e = e.max(d);
                }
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

#[cfg(test)]
mod tests {
    use super::*;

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
