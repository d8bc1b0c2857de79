//! The swings' speed limits: the upper body's joints turn no faster than their reach allows,
//! and together move nothing faster than a limb can.

use super::{in_frame_of, Motion, MAX_LIMB_SPEED};
use crate::rig::Pose;
use glam::DVec2;

/// The fastest an upper-body joint's swing moves the farthest joint it carries, in character
/// heights a second (about 5 m/s at 1.75 m): a hand swung by shoulder, elbow and trunk at once
/// stays well under 15 m/s relative to the hips.
pub const SWING_SPEED: f64 = 3.0;

/// A run of [`Motion::limit_swings`]: its times, its poses as keyed and as limited, and how
/// many frames it went in runs of (each run's first frame limited from its frame before as
/// keyed, not as limited).
#[derive(Clone, Copy)]
pub(super) struct Swung<'a> {
    pub(super) times: &'a [f64],
    pub(super) keyed: &'a [Pose],
    pub(super) limited: &'a [Pose],
    pub(super) run: usize,
}

/// How many frames [`Motion::limit_swings`] guesses at in one run: long, so that few runs
/// start in a lagging swing.
pub(super) const SWING_RUN: usize = 2048;

/// Whether node `d` hangs below node `n` (`n` carries it, however many joints down).
pub(super) fn carries(sk: &crate::rig::Skeleton, n: usize, d: usize) -> bool {
    let mut a = sk.nodes[d].parent;
    while let Some(p) = a {
        if p == n {
            return true;
        }
        a = sk.nodes[p].parent;
    }
    false
}
impl Motion<'_> {
    /// Arm and trunk swings with their own timing and a speed a person has: each keyed
    /// upper-body joint follows its keyed angle but turns no faster than moves the farthest
    /// joint it carries at [`SWING_SPEED`] character heights a second, so a swing the keys
    /// ask for in 70 ms takes longer and overlaps what follows. The legs (placed by the feet)
    /// and the hips (the flips' spin) keep the drawn timing.
    ///
    /// A frame's limited pose depends only on its keyed pose, its time and the frame before
    /// it, limited: where `known` (another run) has all three the same, its limited pose is
    /// taken as it is. Without `known`, a long clip is first limited in runs on the cores
    /// there are, each from its frame before as keyed (where a swing seldom lags), and then
    /// in one pass that keeps the runs' poses wherever they picked up from the pose that
    /// frame has: the same poses as one pass alone (which is what is done when no core is
    /// free for the runs).
    pub(super) fn limit_swings(&self, times: &[f64], poses: &mut [Pose], known: Option<Swung>) {
        if known.is_some() || poses.len() <= SWING_RUN || doodle_export::cores::free() == 0 {
            return self.limit_run(times, poses, known);
        }
        let keyed = poses.to_vec();
        let runs = doodle_export::cores::runs(keyed.len(), SWING_RUN, |run| {
            // From the frame before the run, as keyed.
            let lo = run.start.saturating_sub(1);
            let mut limited = keyed[lo..run.end].to_vec();
            self.limit_run(&times[lo..run.end], &mut limited, None);
            if run.start > 0 {
                limited.remove(0);
            }
            limited
        });
        let guessed: Vec<Pose> = runs.into_iter().flatten().collect();
        let known = Swung { times, keyed: &keyed, limited: &guessed, run: SWING_RUN };
        self.limit_run(times, poses, Some(known));
    }

    /// [`Motion::limit_swings`] in one pass.
    pub(super) fn limit_run(&self, times: &[f64], poses: &mut [Pose], known: Option<Swung>) {
        let sk = &self.ch.skeleton;
        let i = self.idx;
        let swinging = [
            i.spine,
            i.chest,
            i.neck,
            i.head,
            i.upper_arm[0],
            i.upper_arm[1],
            i.lower_arm[0],
            i.lower_arm[1],
        ];
        // Each joint's fastest turn: the farthest joint it carries moves at SWING_SPEED.
        let rates: Vec<(usize, f64)> = swinging
            .iter()
            .filter_map(|&n| {
                let carried = |d: usize| carries(sk, n, d);
                let reach = (n + 1..sk.nodes.len())
                    .filter(|&d| carried(d))
                    .map(|d| sk.nodes[d].rest.distance(sk.nodes[n].rest))
                    .fold(0.0, f64::max);
                (reach > 0.0).then(|| (n, SWING_SPEED * self.ch.height / reach))
            })
            .collect();
        // The joints the upper body carries, relative to the hips in their own frame: how the
        // swings move them, whatever the hips do (a flip's turn is paced on its own, by how far
        // and how fast these reach).
        let upper: Vec<usize> = (0..sk.nodes.len()).filter(|&d| carries(sk, i.spine, d)).collect();
        // Only the hips, the upper body and what holds them up are looked at: the legs' turns
        // are not worked out for it.
        let mut wanted = vec![false; sk.nodes.len()];
        for &d in upper.iter().chain([&i.hips]) {
            let mut a = Some(d);
            while let Some(x) = a {
                wanted[x] = true;
                a = sk.nodes[x].parent;
            }
        }
        let body = |p: &Pose| in_frame_of(&sk.world_of(p, &wanted), i.hips, Some(&upper));
        let step =
            |a: &[DVec2], b: &[DVec2]| a.iter().zip(b).map(|(p, q)| p.distance(*q)).fold(0.0, f64::max);
        // `before` is the body of the frame before, limited (computed when it is wanted).
        let mut before: Option<Vec<DVec2>> = None;
        let mut j = 0;
        for k in 1..poses.len() {
            if let Some(Swung { times: known_times, keyed, limited, run }) = known {
                while j + 1 < known_times.len() && known_times[j + 1] < times[k] {
                    j += 1;
                }
                // What the known frame was limited from.
                let from = || if (j + 1) % run == 0 { &keyed[j] } else { &limited[j] };
                let same = j + 1 < known_times.len()
                    && known_times[j] == times[k - 1]
                    && known_times[j + 1] == times[k]
                    && *from() == poses[k - 1]
                    && keyed[j + 1] == poses[k];
                if same {
                    poses[k].clone_from(&limited[j + 1]);
                    before = None;
                    continue;
                }
            }
            let before = before.get_or_insert_with(|| body(&poses[k - 1]));
            let dt = times[k] - times[k - 1];
            let keyed = poses[k].clone();
            let mut limited = keyed.clone();
            let mut lagging = false;
            for &(n, rate) in &rates {
                let prev = poses[k - 1].angles[n];
                limited.angles[n] = prev + (keyed.angles[n] - prev).clamp(-rate * dt, rate * dt);
                lagging |= limited.angles[n] != keyed.angles[n];
            }
            // Swings at once of several joints add up: where a joint they carry would move
            // faster than MAX_LIMB_SPEED relative to the hips, the upper body moves only as far
            // towards its keys as keeps every such joint under it.
            let max_step = MAX_LIMB_SPEED * self.ch.height * dt;
            let mut now = body(&limited);
            if step(&now, before) > max_step {
                let toward = |s: f64| {
                    let mut p = limited.clone();
                    for &(n, _) in &rates {
                        let prev = poses[k - 1].angles[n];
                        p.angles[n] = prev + (limited.angles[n] - prev) * s;
                    }
                    p
                };
                // The furthest of eight steps towards the keys that keeps under it, else none:
                // the steps are tried from the whole way down, and the first that holds is it.
                let (best, best_body) = (1..=8)
                    .rev()
                    .map(|eighths| f64::from(eighths) / 8.0)
                    .find_map(|s| {
                        let b = body(&toward(s));
                        (step(&b, before) <= max_step).then_some((s, Some(b)))
                    })
                    .unwrap_or((0.0, None));
                limited = toward(best);
                now = best_body.unwrap_or_else(|| body(&limited));
                lagging = true;
            }
            if !lagging {
                *before = now;
                continue;
            }
            // A lagging arm must not reach under the ground the keyed pose keeps clear: where
            // it would, it swings only as far as stays above (held where it was, if that is
            // clear), or else catches up with its keys as far as it must.
            // The floor is never above -1e-6: ink above that needs no look at the keyed pose.
            let low = self.lowest(&limited);
            let floor = if low < -1e-6 { self.lowest(&keyed).min(0.0) - 1e-6 } else { f64::NEG_INFINITY };
            if low < floor {
                let from = |base: &Pose, s: f64| {
                    let mut p = base.clone();
                    for &(n, _) in &rates {
                        p.angles[n] += (limited.angles[n] - base.angles[n]) * s;
                    }
                    p
                };
                let mut held = limited.clone();
                for &(n, _) in &rates {
                    held.angles[n] = poses[k - 1].angles[n];
                }
                let base = if self.lowest(&held) >= floor { held } else { keyed };
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..8 {
                    let mid = (lo + hi) / 2.0;
                    if self.lowest(&from(&base, mid)) < floor {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                limited = from(&base, lo);
                now = body(&limited);
            }
            poses[k] = limited;
            *before = now;
        }
    }
}
