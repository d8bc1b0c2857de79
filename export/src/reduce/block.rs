//! One block's reduction: the tries, the mends where a try missed, and the retries.

use super::budget::{reduce_budgeted, BUDGET};
use super::channel::{between, chord_of, Channel, Values, MAX_KEY_TURN};
use super::keys::{reduce_with, resample_snapped, Missed};
use super::measure::{error_against, largest_error, largest_error_at, Reader};
use super::probes::{probe_origins, Still};
use super::snap::{snap_chains, snap_targets, snap_toward};
use crate::scene::{Animation, Scene, Tolerance};
use glam::{Mat4, Quat, Vec3};

/// How many times the bounds are tightened before falling back to the bounds that hold by
/// construction.
pub(super) const ATTEMPTS: usize = 4;

/// How many times a block's keys are mended ([`Fit::mend`]) before it is reduced again.
pub(super) const MENDS: usize = 5;

/// The most samples of a block that are mended at once: a block that misses at more is
/// reduced again, more tightly.
pub(super) const MEND_SAMPLES: usize = 8;

/// `value` as the key at time `t`: the one there replaced, or one more in time order.
pub(super) fn key_at<T>(times: &mut Vec<f32>, values: &mut Vec<T>, t: f32, value: T) {
    let s = times.partition_point(|x| *x < t);
    if times.get(s) == Some(&t) {
        values[s] = value;
    } else {
        times.insert(s, t);
        values.insert(s, value);
    }
}

/// The samples (of `times`) whose interpolation may differ between channels `before` and
/// `after` (the same channels, some keys added or changed): for each key that is not in both
/// alike, those from its neighbour before it (read at its own time as the start of a span that
/// now ends elsewhere, and a slerp there depends, in its last bits, on where it ends) to just
/// short of its neighbour after it, or to the end where that neighbour is the last key.
pub(super) fn changed_between(before: &[Channel], after: &[Channel], times: &[f32]) -> Vec<bool> {
    let mut out = vec![false; times.len()];
    let mut mark = |keys: &[f32], i: usize| {
        let lo = if i == 0 { f32::NEG_INFINITY } else { keys[i - 1] };
        let hi = keys.get(i + 1).copied().unwrap_or(f32::INFINITY);
        // The last key is read at its time as the end of the span before it.
        let to = if i + 2 >= keys.len() { times.len() } else { times.partition_point(|x| *x < hi) };
        let from = times.partition_point(|x| *x < lo);
        for o in out.iter_mut().take(to).skip(from) {
            *o = true;
        }
    };
    for (b, a) in before.iter().zip(after) {
        if b == a {
            continue;
        }
        let same = |x: &Channel, i: usize, y: &Channel| {
            let j = y.times.partition_point(|t| *t < x.times[i]);
            if y.times.get(j) != Some(&x.times[i]) {
                return false;
            }
            match (&x.values, &y.values) {
                (Values::Rotation(p), Values::Rotation(q)) => p[i] == q[j],
                (Values::Translation(p), Values::Translation(q)) => p[i] == q[j],
                _ => false,
            }
        };
        for i in 0..a.times.len() {
            if !same(a, i, b) {
                mark(&a.times, i);
            }
        }
        for i in 0..b.times.len() {
            if !same(b, i, a) {
                mark(&b.times, i);
            }
        }
    }
    out
}

/// What the reduction of one block needs of the scene.
pub(super) struct Fit<'a> {
    pub(super) scene: &'a Scene,
    pub(super) tol: Tolerance,
    pub(super) lever: &'a [f32],
    pub(super) probes: &'a [Vec<Vec3>],
}

impl Fit<'_> {
    pub(super) fn bound(&self) -> f32 {
        self.tol.distance.max(0.0)
    }

    /// The most channels any one joint depends on (the root translation among them): with the
    /// bound shared out that many times, the errors cannot add up past it.
    pub(super) fn most(&self) -> f32 {
        let joints = &self.scene.joints;
        let mut depth = vec![1usize; joints.len()];
        for (i, j) in joints.iter().enumerate() {
            depth[i] = j.parent.map_or(2, |p| depth[p] + 1);
        }
        depth.iter().copied().max().unwrap_or(1) as f32
    }

    /// Joint `j`'s angle bound when the distance bound is shared out `share` times.
    pub(super) fn angle(&self, share: f32, j: usize) -> f32 {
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
    pub(super) fn block(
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
            let mut errs = vec![0.0f32; n];
            let sink = (bound, &mut over[..]);
            let err = largest_error_at(scene, anim, &channels, self.probes, truth, sink, None, &mut errs);
            if err <= bound {
                return Some((channels, err));
            }
            // A miss at a few samples (the rounding's, mostly) is mended where it is, which
            // costs a key per channel there and a measure of the samples between the new keys'
            // neighbours, not the whole block again. Where that does not do, the block is
            // reduced again as the first try missed.
            let mut mended_over = over.clone();
            let rounds = if bound > 0.0 { MENDS } else { 0 };
            for _ in 0..rounds {
                let before = channels.clone();
                if !self.mend(anim, truth, &mut channels, &mended_over) {
                    break;
                }
                let again = changed_between(&before, &channels, &anim.times);
                for ((o, e), a) in mended_over.iter_mut().zip(&mut errs).zip(&again) {
                    if *a {
                        (*o, *e) = (false, 0.0);
                    }
                }
                let sink = (bound, &mut mended_over[..]);
                largest_error_at(scene, anim, &channels, self.probes, truth, sink, Some(&again), &mut errs);
                let err = errs.iter().copied().fold(0.0f32, f32::max);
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
    pub(super) fn mend(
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
            let sink = (self.bound(), &mut [][..], Some(&mut hits), &mut [][..]);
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
    pub(super) fn floats(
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
    use crate::reduce::probes::{furthest_vertices, levers, probes, truth};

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

    /// The unreduced motion's probes, sample after sample, and where each sample's start.
    type Sampled = (Vec<Vec3>, Vec<usize>);

    /// The levers, the probes (the joints only: no mesh) and the unreduced motion's probes.
    fn measured(scene: &Scene, anim: &Animation) -> (Vec<f32>, Vec<Vec<Vec3>>, Sampled) {
        let rest = scene.rest_world();
        let far = furthest_vertices(&[], &rest);
        let (lever, probes) = (levers(scene, &far, &rest), probes(scene, &far));
        let truth = truth(scene, anim, &probes);
        (lever, probes, truth)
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
        let (lever, probes, truth) = measured(&scene, &anim);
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
    fn measuring_again_only_what_a_mend_changed_gives_the_whole_measure() {
        let n = 40;
        let (scene, anim) = chain_and_sibling(n);
        // Keys every fourth sample: the motion strays between them nearly everywhere.
        let every_fourth = |c: &Channel| {
            let kept: Vec<usize> = (0..n).filter(|k| k % 4 == 0 || *k == n - 1).collect();
            let times = kept.iter().map(|&k| anim.times[k]).collect();
            let values = match &c.values {
                Values::Rotation(q) => Values::Rotation(kept.iter().map(|&k| q[k]).collect()),
                Values::Translation(v) => Values::Translation(kept.iter().map(|&k| v[k]).collect()),
            };
            Channel { joint: c.joint, times, values, quantized: false }
        };
        let mut channels: Vec<Channel> = anim
            .rotations
            .iter()
            .map(|(j, q)| Channel {
                joint: *j,
                times: anim.times.clone(),
                values: Values::Rotation(q.clone()),
                quantized: false,
            })
            .chain(anim.translations.iter().map(|(j, v)| Channel {
                joint: *j,
                times: anim.times.clone(),
                values: Values::Translation(v.clone()),
                quantized: false,
            }))
            .map(|c| every_fourth(&c))
            .collect();
        let tol = Tolerance { distance: 1e-6, quantize: false };
        let (lever, probes, truth) = measured(&scene, &anim);
        let fit = Fit { scene: &scene, tol, lever: &lever, probes: &probes };
        let measure = |channels: &[Channel], over: &mut [bool], at: Option<&[bool]>, errs: &mut [f32]| {
            largest_error_at(&scene, &anim, channels, &probes, &truth, (tol.distance, over), at, errs)
        };
        let (mut over, mut errs) = (vec![false; n], vec![0.0f32; n]);
        measure(&channels, &mut over, None, &mut errs);
        assert!(over.iter().filter(|o| **o).count() > 20);
        // Mend two of the samples that missed.
        let at: Vec<bool> = (0..n).map(|k| k == 10 || k == 22).collect();
        let before = channels.clone();
        assert!(fit.mend(&anim, &truth, &mut channels, &at));
        let again = changed_between(&before, &channels, &anim.times);
        let marked: Vec<usize> = (0..n).filter(|&k| again[k]).collect();
        assert_eq!(marked, [8, 9, 10, 11, 20, 21, 22, 23]);
        for k in marked {
            (over[k], errs[k]) = (false, 0.0);
        }
        measure(&channels, &mut over, Some(&again), &mut errs);
        let (mut whole_over, mut whole_errs) = (vec![false; n], vec![0.0f32; n]);
        measure(&channels, &mut whole_over, None, &mut whole_errs);
        assert_eq!(over, whole_over);
        assert_eq!(errs, whole_errs);
        assert!(errs[10] < 1e-6, "{}", errs[10]);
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
}
