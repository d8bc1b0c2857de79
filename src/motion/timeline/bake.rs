//! A baked clip: poses at every frame and stage boundary, more where the body turns fast,
//! and the flips paced again by the poses as baked.

use super::swing::Swung;
use super::Motion;
use crate::motion::clip::{Clip, SegmentSpan};
use crate::motion::phase::Phase;
use crate::rig::Pose;

/// How many of the frame times [`Motion::sample`] hands to one thread at a time: a few
/// hundred poses cost far more than starting a thread.
pub(super) const SAMPLE_RUN: usize = 256;
impl Motion<'_> {
    /// Bakes the clip at `fps` frames a second plus every stage boundary. A flip's turn is
    /// paced once more by the poses as baked (where the swings' limits hold the arms out
    /// longer than the keys would) and the clip baked again.
    #[must_use]
    pub fn bake(&self, fps: f64) -> Clip {
        let (times, raw) = self.sample(fps, None);
        let spins: Vec<(f64, f64)> = self.spins();
        if spins.is_empty() {
            return self.finish(times, raw, fps, None);
        }
        let clip = self.finish(times.clone(), raw.clone(), fps, None);
        let mut again = self.clone();
        let ms: Vec<f64> = clip.times.iter().map(|t| self.span.0 + t * 1000.0).collect();
        again.pace_spins(Some((&ms, &clip.poses)));
        // Nothing outside a flip's turn depends on how it turns: those samples stay, and so
        // do their swings wherever they pick up from the same pose.
        let known = Swung { times: &times, keyed: &raw, limited: &clip.poses, run: usize::MAX };
        let (times2, raw2) = again.sample(fps, Some((&times, &raw)));
        again.finish(times2, raw2, fps, Some(known))
    }

    /// Each flip's turn, from its start to its end (ms).
    pub(super) fn spins(&self) -> Vec<(f64, f64)> {
        self.phases
            .iter()
            .filter_map(|p| match p {
                Phase::Air { spin: Some(s), .. } => Some((s.t0, s.t1)),
                _ => None,
            })
            .collect()
    }

    /// Every frame of `fps` and every stage boundary (seconds of the clip) with its pose, and
    /// more samples where the body turns fast; the poses of `reuse` at the same times are
    /// taken as they are, outside the flips' turns (the only part of the motion that pacing
    /// the turns changes).
    pub(super) fn sample(&self, fps: f64, reuse: Option<(&[f64], &[Pose])>) -> (Vec<f64>, Vec<Pose>) {
        let (a, b) = self.span;
        let dur = (b - a) / 1000.0;
        let mut times: Vec<f64> = (0..=((dur * fps).floor() as usize)).map(|k| k as f64 / fps).collect();
        times.extend(self.stage_times.iter().map(|&t| (t - a) / 1000.0).filter(|&t| t >= 0.0 && t <= dur));
        times.push(dur);
        times.sort_by(f64::total_cmp);
        times.dedup_by(|x, y| (*x - *y).abs() < 1e-6);
        // Fast turns (a flip's spin) get extra samples, so no joint turns more than 10° between
        // neighbours and every importer's interpolation agrees with the motion. Each interval
        // is halved until it turns slowly enough, in one pass that appends (linear in the keys).
        let max_step = 10f64.to_radians();
        let turn = |p: &Pose, q: &Pose| {
            p.angles.iter().zip(&q.angles).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
        };
        let spins = self.spins();
        // Whether `ms` is in a turn. The turns come in time order, their ends too, so of those
        // that start by `ms` the last ends latest: a look at it alone, not at every turn,
        // keeps a long clip of many flips linear.
        let ordered = spins.windows(2).all(|w| w[0].0 <= w[1].0 && w[0].1 <= w[1].1);
        let in_turn = |ms: f64| {
            if !ordered {
                return spins.iter().any(|&(s, e)| ms >= s - 1e-6 && ms <= e + 1e-6);
            }
            let started = spins.partition_point(|&(s, _)| ms >= s - 1e-6);
            started > 0 && ms <= spins[started - 1].1 + 1e-6
        };
        let pose = |t: f64| {
            let ms = a + t * 1000.0;
            if let Some((old_times, old)) = reuse {
                if !in_turn(ms) {
                    let i = old_times.partition_point(|x| *x < t);
                    if old_times.get(i) == Some(&t) {
                        return old[i].clone();
                    }
                }
            }
            self.pose_at(ms)
        };
        // The times in runs of their own, each after the pose of the time before it (as it
        // would be without the runs): the poses depend on their times only.
        let run = |run: std::ops::Range<usize>| {
            let (lo, hi) = (run.start, run.end);
            let mut keys: Vec<(f64, Pose)> = Vec::with_capacity(hi - lo + 1);
            if lo > 0 {
                keys.push((times[lo - 1], pose(times[lo - 1])));
            }
            let mut pending: Vec<(f64, Pose)> = Vec::new();
            for &t in &times[lo..hi] {
                pending.push((t, pose(t)));
                while let Some((t1, p1)) = pending.pop() {
                    match keys.last() {
                        Some((t0, p0)) if turn(p0, &p1) > max_step && t1 - t0 > 1e-3 => {
                            let mid = (t0 + t1) / 2.0;
                            let p_mid = pose(mid);
                            pending.push((t1, p1));
                            pending.push((mid, p_mid));
                        }
                        _ => keys.push((t1, p1)),
                    }
                }
            }
            if lo > 0 {
                keys.remove(0);
            }
            keys
        };
        doodle_export::cores::runs(times.len(), SAMPLE_RUN, run).into_iter().flatten().unzip()
    }

    /// The clip of sampled `times` and `poses`: the swings limited (as in `known`'s, where it
    /// was limited from the same pose), the segments' times in the clip's.
    pub(super) fn finish(
        &self,
        times: Vec<f64>,
        mut poses: Vec<Pose>,
        fps: f64,
        known: Option<Swung>,
    ) -> Clip {
        let a = self.span.0;
        let dur = (self.span.1 - a) / 1000.0;
        let stage_times: Vec<f64> =
            self.stage_times.iter().map(|&t| (t - a) / 1000.0).filter(|&t| t >= 0.0 && t <= dur).collect();
        self.limit_swings(&times, &mut poses, known);
        let segments = self
            .segments
            .iter()
            .map(|(s, t0, t1)| SegmentSpan {
                kind: s.kind,
                style: s.style,
                direction: s.direction,
                rotations: s.rotations,
                start: (t0 - a) / 1000.0,
                end: (t1 - a) / 1000.0,
            })
            .collect();
        Clip { times, poses, segments, stage_times, fps }
    }
}
