//! The incremental segmenter: pen points go in one at a time, finished segments come out in
//! order as soon as they are certain — when the pen has risen again after a footfall, or has
//! rested for a stand. Batch reading is a loop over it. Every step is amortized O(1).

use super::segment::{Direction, HalfParabola, Kind, Reading, Segment, Style};
use super::Params;
use doodle_import::{ArcMode, ModeKey};
use glam::DVec2;
use std::f64::consts::TAU;

/// A resampled point in the doodle frame: x canvas px, h height above the ground px.
#[derive(Clone, Copy, Debug)]
struct Sample {
    pos: DVec2,
    t: f64,
}

/// Reads a doodle incrementally.
#[derive(Clone, Debug)]
pub struct Segmenter {
    p: Params,
    spacing: f64,
    /// Every resampled point so far (doodle frame).
    samples: Vec<Sample>,
    /// Smoothed heights, one per sample whose window is complete.
    smooth: Vec<f64>,
    /// Arc-length resampling state: the last raw point and the distance still to go.
    last_raw: Option<Sample>,
    to_next: f64,
    /// Where the current stand's still run started.
    anchor: Option<Sample>,
    /// While standing, the sum and count of the resting points: a resting pen is measured
    /// against where it rests on average, so a slow drift does not end the stand.
    rest_sum: (DVec2, f64),
    /// The raw points of the last two stand durations.
    recent: std::collections::VecDeque<Sample>,
    standing: bool,
    /// Last raw point seen while standing.
    last_still: Option<Sample>,
    /// The current arc: first sample index and its takeoff sample.
    arc_start: usize,
    takeoff: Option<Sample>,
    peak: Option<(usize, f64)>,
    valley: Option<(usize, f64)>,
    /// The current arc's horizontal extent (least and greatest x) up to its latest sample,
    /// and the sample the arc started at when it was begun; and the extent up to the valley.
    extent: Option<(usize, f64, f64)>,
    valley_extent: (f64, f64),
    feet_together: bool,
    /// The last segment given out is a stand.
    after_stand: bool,
    /// End time of the last segment given out, so a stand never overlaps it.
    last_end: f64,
    /// Floors of the latest footfalls, for the typical contact height.
    floors: std::collections::VecDeque<f64>,
    /// The mode key's presses in time order, and how many arcs have taken up.
    modes: Vec<ModeKey>,
    modes_used: usize,
    out: Vec<Segment>,
}

const SMOOTH_HALF: usize = 2;

/// A low point further than this (leg lengths) inside its arc's horizontal extent is a loop's
/// bottom…
const LOOP_INSIDE: f64 = 0.1;

/// …unless it comes within this (leg lengths) of where the feet touch.
const LOOP_TOUCH: f64 = 0.06;

/// The share of a plain arc's travel that lies between half its height on the way up and
/// half on the way down.
const MID_TRAVEL_SHARE: f64 = 2.0 / 3.0;

/// The most an up-and-down turns (turns) between half its height on the way up and on the way
/// down: half a turn, with some to spare.
const MAX_UP_DOWN_TURN: f64 = 0.62;

/// A landing's hook back up, before the pen rests or ends, rises less than this (leg lengths)
/// above where the feet touch…
const HOOK_HEIGHT: f64 = 0.1;

/// …and travels less than this (leg lengths).
const HOOK_TRAVEL: f64 = 0.2;

/// The pen's heading is measured between points this far apart (leg lengths) when counting
/// its turns.
const TURN_STEP: f64 = 0.04;

impl Segmenter {
    /// A segmenter with thresholds and the ground already known.
    #[must_use]
    pub fn new(p: Params) -> Self {
        let spacing = (0.02 * p.leg).max(0.5);
        Self {
            p,
            spacing,
            samples: Vec::new(),
            smooth: Vec::new(),
            last_raw: None,
            to_next: 0.0,
            anchor: None,
            rest_sum: (DVec2::ZERO, 0.0),
            recent: std::collections::VecDeque::new(),
            standing: false,
            last_still: None,
            arc_start: 0,
            takeoff: None,
            peak: None,
            valley: None,
            extent: None,
            valley_extent: (0.0, 0.0),
            feet_together: true,
            after_stand: false,
            last_end: f64::NEG_INFINITY,
            floors: std::collections::VecDeque::new(),
            modes: Vec::new(),
            modes_used: 0,
            out: Vec::new(),
        }
    }

    /// The same segmenter with the mode key's presses (`docs/formats.md` §2): the first arc
    /// that takes off at or after a press reads as the press says (the latest press before
    /// it, if several), whatever its height and length.
    #[must_use]
    pub fn with_modes(mut self, modes: &[ModeKey]) -> Self {
        self.modes = modes.to_vec();
        self.modes.sort_by(|a, b| a.t.total_cmp(&b.t));
        self.modes_used = 0;
        self
    }

    /// The mode key's word for an arc taking off at `t`: the latest press not taken up before.
    fn mode_at(&mut self, t: f64) -> Option<ArcMode> {
        let mut mode = None;
        while let Some(m) = self.modes.get(self.modes_used).filter(|m| m.t <= t) {
            mode = Some(m.read);
            self.modes_used += 1;
        }
        mode
    }

    fn to_frame(&self, canvas: DVec2) -> DVec2 {
        DVec2::new(canvas.x, self.p.ground_y - canvas.y)
    }

    fn to_canvas(&self, f: DVec2) -> DVec2 {
        DVec2::new(f.x, self.p.ground_y - f.y)
    }

    /// Feeds one pen point (canvas px, ms); returns the segments it finished.
    pub fn push(&mut self, canvas: DVec2, t: f64) -> Vec<Segment> {
        let raw = Sample { pos: self.to_frame(canvas), t };
        self.still(raw);
        self.resample(raw);
        std::mem::take(&mut self.out)
    }

    /// Ends the doodle; returns the segments still open.
    pub fn finish(mut self) -> Vec<Segment> {
        // Complete the smoothing windows with the last sample repeated.
        let n = self.samples.len();
        while self.smooth.len() < n {
            let k = self.smooth.len();
            let h = self.window_mean(k);
            self.smooth.push(h);
            if !self.standing {
                self.detect(k);
            }
        }
        if self.standing {
            self.end_stand();
        } else if let Some(end) = n.checked_sub(1) {
            let landing = self.valley.map_or(end, |v| v.0);
            self.close_arc(landing, true);
        }
        self.out
    }

    fn window_mean(&self, k: usize) -> f64 {
        let n = self.samples.len();
        let lo = k.saturating_sub(SMOOTH_HALF).max(self.arc_start.min(k));
        let hi = (k + SMOOTH_HALF).min(n - 1);
        let sum: f64 = self.samples[lo..=hi].iter().map(|s| s.pos.y).sum();
        sum / (hi - lo + 1) as f64
    }

    fn still(&mut self, raw: Sample) {
        if self.standing {
            let centre = self.rest_sum.0 / self.rest_sum.1.max(1.0);
            if raw.pos.distance(centre) > self.p.stand_radius {
                self.end_stand();
                self.recent.clear();
                self.recent.push_back(raw);
            } else {
                self.last_still = Some(raw);
                self.rest_sum = (self.rest_sum.0 + raw.pos, self.rest_sum.1 + 1.0);
            }
            return;
        }
        // Keep just over one stand's worth of recent points.
        self.recent.push_back(raw);
        // Bounded in count too, for pens that report many points with one time stamp.
        while self.recent.front().is_some_and(|f| raw.t - f.t > 2.0 * self.p.stand_ms)
            || self.recent.len() > 4096
        {
            self.recent.pop_front();
        }
        // The still run: the latest points all within the radius of the newest one.
        let r = self.p.stand_radius;
        let run_start = self.recent.iter().rev().take_while(|q| q.pos.distance(raw.pos) <= r).last().copied();
        let Some(first) = run_start else { return };
        if raw.t - first.t >= self.p.stand_ms && raw.pos.y < 0.25 * self.p.leg {
            // The pen rests on the ground: whatever arc was open lands here.
            self.flush_smoothing();
            if let Some(end) = self.samples.len().checked_sub(1) {
                self.close_arc(end, true);
            }
            self.standing = true;
            self.anchor = Some(first);
            self.last_still = Some(raw);
            self.rest_sum = (raw.pos, 1.0);
        }
    }

    fn end_stand(&mut self) {
        let (Some(a), Some(last)) = (self.anchor, self.last_still) else { return };
        let start_ms = a.t.max(self.last_end).min(last.t);
        self.last_end = last.t;
        self.out.push(Segment {
            kind: Kind::Stand,
            style: Style::Normal,
            direction: Direction::InPlace,
            rotations: 0,
            start_ms,
            end_ms: last.t,
            takeoff: None,
            peak: None,
            peak_ms: None,
            landing: None,
            flight: None,
            raised: false,
            mode: None,
            reading: None,
        });
        self.standing = false;
        self.feet_together = true;
        self.after_stand = true;
        // The next arc starts where the pen rested.
        self.arc_start = self.samples.len();
        // It takes off from where the pen rested, not from where it left the rest.
        let rest = Sample { pos: self.rest_sum.0 / self.rest_sum.1.max(1.0), t: last.t };
        self.samples.push(rest);
        self.smooth.push(rest.pos.y);
        self.takeoff = Some(rest);
        self.peak = None;
        self.valley = None;
        self.last_raw = Some(last);
        self.to_next = self.spacing;
    }

    fn flush_smoothing(&mut self) {
        while self.smooth.len() < self.samples.len() {
            let k = self.smooth.len();
            let h = self.window_mean(k);
            self.smooth.push(h);
        }
    }

    fn resample(&mut self, raw: Sample) {
        let Some(prev) = self.last_raw else {
            self.last_raw = Some(raw);
            self.samples.push(raw);
            self.takeoff = Some(raw);
            self.to_next = self.spacing;
            return;
        };
        let d = prev.pos.distance(raw.pos);
        self.last_raw = Some(raw);
        if self.standing || d == 0.0 {
            return;
        }
        let mut s = self.to_next;
        while s <= d {
            let f = s / d;
            let sample = Sample { pos: prev.pos.lerp(raw.pos, f), t: prev.t + (raw.t - prev.t) * f };
            self.samples.push(sample);
            // The window of sample n − SMOOTH_HALF is now complete.
            while self.smooth.len() + SMOOTH_HALF < self.samples.len() {
                let k = self.smooth.len();
                let h = self.window_mean(k);
                self.smooth.push(h);
                self.detect(k);
            }
            s += self.spacing;
        }
        self.to_next = s - d;
    }

    /// Valley tracking on the smoothed height at sample `k`.
    fn detect(&mut self, k: usize) {
        if k < self.arc_start {
            return;
        }
        let h = self.smooth[k];
        let extent = self.extend(k);
        match self.peak {
            Some((_, ph)) if h <= ph => {}
            _ => {
                self.peak = Some((k, h));
                self.valley = None;
                return;
            }
        }
        if self.valley.is_none_or(|(_, vh)| h < vh) {
            self.valley = Some((k, h));
            self.valley_extent = extent;
            return;
        }
        let (Some((_, ph)), Some((vk, vh))) = (self.peak, self.valley) else { return };
        let leg = self.p.leg;
        let rise = 0.05 * leg;
        if h - vh <= rise {
            return;
        }
        let start_h = self.smooth.get(self.arc_start).copied().unwrap_or(0.0);
        let descended = ph - vh > (0.5 * (ph - start_h)).max(0.04 * leg);
        // A low point well inside the arc's own horizontal extent is a loop's bottom, not a
        // footfall (which is as far as the arc has travelled), unless it comes down to where
        // the feet touch.
        let vx = self.samples[vk].pos.x;
        let (lo, hi) = self.valley_extent;
        let inside = (vx - lo).min(hi - vx) > LOOP_INSIDE * leg;
        let floor = self.floor_near(vk);
        // Where the feet touch: as the latest footfalls did, or before any, as this arc took
        // off (a doodle whose ground is only its deepest dip has nothing else to go by).
        let contact =
            if self.floors.is_empty() { self.takeoff.map_or(0.0, |s| s.pos.y) } else { self.contact_level() };
        let touches = floor <= contact + LOOP_TOUCH * leg;
        if vh < 0.25 * leg && descended && (touches || !inside) {
            self.close_arc(vk, false);
            // The new arc's peak is the highest point since the valley.
            let (mut pk, mut pmax) = (vk, self.smooth[vk]);
            for j in vk..=k {
                if self.smooth[j] > pmax {
                    (pk, pmax) = (j, self.smooth[j]);
                }
            }
            self.peak = Some((pk, pmax));
            self.valley = None;
        } else if vh < 0.25 * leg && descended {
            // A low loop's bottom: the next valley is one after the pen has risen from here
            // and come down again, never a point on the way up.
            self.peak = Some((k, h));
            self.valley = None;
        } else {
            // A loop's bottom, not a footfall: look for the next valley.
            self.valley = None;
        }
    }

    /// The current arc's horizontal extent up to sample `k`, kept up to date one sample at a
    /// time (computed afresh once when an arc begins).
    fn extend(&mut self, k: usize) -> (f64, f64) {
        let x = self.samples[k].pos.x;
        let (lo, hi) = match self.extent {
            Some((from, lo, hi)) if from == self.arc_start => (lo.min(x), hi.max(x)),
            _ => self.samples[self.arc_start..=k]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| (lo.min(s.pos.x), hi.max(s.pos.x))),
        };
        self.extent = Some((self.arc_start, lo, hi));
        (lo, hi)
    }

    /// The lowest unsmoothed sample within two smoothing windows of sample `k`: smoothing
    /// rounds a sharp footfall up.
    fn floor_near(&self, k: usize) -> f64 {
        let around = k.saturating_sub(2 * SMOOTH_HALF)..(k + 2 * SMOOTH_HALF + 1).min(self.samples.len());
        around.map(|j| self.samples[j].pos.y).fold(f64::INFINITY, f64::min)
    }

    /// Where footfalls usually touch: the ground, or the median of the latest floors when the
    /// ground is only the doodle's deepest dip (at most a twentieth of the leg above it).
    fn contact_level(&self) -> f64 {
        let mut recent: Vec<f64> = self.floors.iter().copied().collect();
        if recent.is_empty() {
            return 0.0;
        }
        recent.sort_by(f64::total_cmp);
        recent[recent.len() / 2].min(0.05 * self.p.leg).max(0.0)
    }

    /// Closes the arc from `arc_start` to the valley at sample `end`; the next arc starts there.
    /// A `trailing` arc, which the pen ends in the air or comes to rest after, is only a landing's
    /// hook if it rises less than [`HOOK_HEIGHT`] above where the feet touch.
    fn close_arc(&mut self, end: usize, trailing: bool) {
        let start = self.arc_start;
        if end <= start || self.takeoff.is_none() {
            self.arc_start = end.max(start);
            return;
        }
        // The footfall's floor from the unsmoothed samples: smoothing rounds a sharp valley up.
        let floor = self.floor_near(end);
        // Contact level: where footfalls usually touch (the ground, or the median of the latest
        // floors when the ground is only the doodle's deepest dip), so a dip below it is an
        // overshoot; an arc that does not quite touch lands at its own lowest point.
        self.floors.push_back(floor);
        if self.floors.len() > 7 {
            self.floors.pop_front();
        }
        let level = floor.max(self.contact_level()) + 0.005 * self.p.leg;
        let (peak_k, peak) = self.peak_index(start, end);
        let last = self.samples.len().min(end + 2 * SMOOTH_HALF + 1);
        let landing_k = (peak_k..last).find(|&j| self.samples[j].pos.y <= level).unwrap_or(end);
        let landing = self.crossing(landing_k, level, -1);
        let takeoff = self.takeoff.unwrap_or(self.samples[start]);
        let height = peak.pos.y - takeoff.pos.y.max(landing.pos.y).max(0.0).min(peak.pos.y);
        let real = peak.pos.y - takeoff.pos.y.min(landing.pos.y) > 0.03 * self.p.leg
            && !(trailing && self.is_hook(takeoff, peak, landing, level));
        if real {
            let turning = self.turning(start, end, peak.pos.y);
            let arc_in_place = self.arc_in_place(start, peak_k, end, (peak.pos.y - height, peak.pos.y));
            let seg = self.classify(takeoff, peak, landing, (height, arc_in_place), turning);
            self.last_end = seg.end_ms;
            self.after_stand = false;
            self.out.push(seg);
        }
        // The next arc takes off where the rise leaves the valley.
        let next_takeoff = (landing_k..self.samples.len())
            .take_while(|&j| self.samples[j].pos.y <= level)
            .last()
            .unwrap_or(end);
        self.arc_start = end;
        self.takeoff = Some(self.crossing(next_takeoff.min(self.samples.len() - 1), level, 1));
        self.peak = None;
        self.valley = None;
    }

    /// Whether the arc from `start` over its peak at `peak_k` to `end`, rising from `base` to
    /// `peak_h`, goes up and comes down in place by its own rise and fall
    /// ([`Self::mid_travel`]), turning there no more than from up to down: a loop on the way
    /// turns a whole turn more.
    fn arc_in_place(&self, start: usize, peak_k: usize, end: usize, (base, peak_h): (f64, f64)) -> bool {
        let limit = self.p.in_place_ratio * (peak_h - base).max(1e-9);
        self.mid_travel(start, peak_k, end, (base, peak_h)).is_some_and(|(m, up, down)| {
            MID_TRAVEL_SHARE.recip() * m.abs() < limit
                && self.turning_between(up, down, start, end).abs() < MAX_UP_DOWN_TURN * TAU
        })
    }

    /// How far the pen travels (px, signed) between half the peak's height over the arc's
    /// `base` on the way up and half on the way down: the arc's own travel, whatever the pen does on the ground at
    /// either end (a landing's hook carried into the next take-off). None for an arc that is
    /// not one rise and one fall there. With it, the samples where it passes that height.
    fn mid_travel(
        &self,
        start: usize,
        peak_k: usize,
        end: usize,
        (base, peak_h): (f64, f64),
    ) -> Option<(f64, usize, usize)> {
        let half = 0.5 * (base + peak_h);
        let up = (start..=peak_k).rev().find(|&j| self.smooth[j] <= half)?;
        let down = (peak_k..=end).find(|&j| self.smooth[j] <= half)?;
        let x = |j: usize| self.smooth_x_near(self.samples[j]);
        Some((x(down) - x(up), up, down))
    }

    /// Whether an arc the pen ends in the air or comes to rest after is only the hook of the
    /// landing before it: lower than [`HOOK_HEIGHT`] over the contact `level` and shorter than
    /// [`HOOK_TRAVEL`]. The first arc of a doodle, or the first after a stand, never is.
    fn is_hook(&self, takeoff: Sample, peak: Sample, landing: Sample, level: f64) -> bool {
        let leg = self.p.leg;
        self.last_end > f64::NEG_INFINITY
            && !self.after_stand
            && peak.pos.y - level < HOOK_HEIGHT * leg
            && (landing.pos.x - takeoff.pos.x).abs() < HOOK_TRAVEL * leg
    }

    /// The point between sample `k` and its neighbour (`dir` −1 before, +1 after) where the
    /// pen passes height `level`, interpolated; sample `k` itself when there is none.
    fn crossing(&self, k: usize, level: f64, dir: isize) -> Sample {
        let here = self.samples[k];
        let Some(other) = k.checked_add_signed(dir).and_then(|j| self.samples.get(j)).copied() else {
            return here;
        };
        let (a, b) = (here.pos.y, other.pos.y);
        if (a - level) * (b - level) > 0.0 || (a - b).abs() < 1e-12 {
            return here;
        }
        let f = ((level - a) / (b - a)).clamp(0.0, 1.0);
        Sample { pos: here.pos.lerp(other.pos, f), t: here.t + (other.t - here.t) * f }
    }

    /// How far the pen turns (radians, clockwise positive) over the airborne part of the arc
    /// (above 30% of its height), so hooks and wiggles at the footfalls do not count. The
    /// heading is taken between points a twenty-fifth of the leg apart, so a pen resting or
    /// trembling in the air adds no turns.
    fn turning(&self, start: usize, end: usize, peak_h: f64) -> f64 {
        let level = 0.3 * peak_h;
        let first = (start..=end).find(|&j| self.smooth[j] > level);
        let last = (start..=end).rev().find(|&j| self.smooth[j] > level);
        let (Some(a), Some(b)) = (first, last) else { return 0.0 };
        self.turning_between(a, b, start, end)
    }

    /// How far the pen turns (radians, clockwise positive) from sample `a` to sample `b` of the
    /// arc from `start` to `end`.
    fn turning_between(&self, a: usize, b: usize, start: usize, end: usize) -> f64 {
        let pos = |j: usize| {
            let lo = j.saturating_sub(SMOOTH_HALF).max(start);
            let hi = (j + SMOOTH_HALF).min(end);
            self.samples[lo..=hi].iter().map(|s| s.pos).sum::<DVec2>() / (hi - lo + 1) as f64
        };
        let step = TURN_STEP * self.p.leg;
        let (mut anchor, mut heading, mut turned) = (pos(a), None::<DVec2>, 0.0);
        for j in a + 1..=b {
            let p = pos(j);
            let d = p - anchor;
            if d.length() < step {
                continue;
            }
            if let Some(h) = heading {
                // Clockwise positive: the frame has height up, as the screen shows it.
                turned -= h.angle_to(d);
            }
            heading = Some(d);
            anchor = p;
        }
        turned
    }

    /// The mean x of the samples within two spacings of `s`.
    fn smooth_x_near(&self, s: Sample) -> f64 {
        let k = self.samples.iter().rposition(|q| q.t <= s.t).unwrap_or(0);
        let lo = k.saturating_sub(SMOOTH_HALF);
        let hi = (k + SMOOTH_HALF).min(self.samples.len() - 1);
        self.samples[lo..=hi].iter().map(|q| q.pos.x).sum::<f64>() / (hi - lo + 1) as f64
    }

    /// The arc's peak: where its heights, smoothed by a local quadratic fit over a sixteenth
    /// of the arc (at least five samples, at most 65), are highest, placed between samples by
    /// a parabola through the three smoothed heights around it. A quadratic fit keeps a skewed top where
    /// it is (a moving average moves it towards the broad side), and the width keeps a flat or
    /// wobbling top peaking where the hand's arc does, not at one tremor. Returns the sample
    /// index and the point.
    fn peak_index(&self, start: usize, end: usize) -> (usize, Sample) {
        // At most 32 samples each side (0.64 leg lengths of pen path): wider than any wobble,
        // and the work stays linear in the arc.
        let m = SMOOTH_HALF.max((end - start) / 32).min(32);
        let n = end - start + 1;
        let y = |j: usize| self.samples[j].pos.y;
        // Savitzky–Golay weights for a quadratic over 2m + 1 samples.
        let mf = m as f64;
        let norm = (2.0 * mf - 1.0) * (2.0 * mf + 1.0) * (2.0 * mf + 3.0);
        let weight = |i: usize| 3.0 * (3.0 * mf * mf + 3.0 * mf - 1.0 - 5.0 * (i * i) as f64) / norm;
        let fitted = |k: usize| {
            if k < start + m || k + m > end {
                // Too near an end for the whole window: the plain height, which the fitted
                // tops of any real arc exceed.
                return y(k);
            }
            (1..=m).fold(weight(0) * y(k), |acc, i| acc + weight(i) * (y(k - i) + y(k + i)))
        };
        let smoothed: Vec<f64> = (start..=end).map(fitted).collect();
        let best = (0..n).max_by(|&a, &b| smoothed[a].total_cmp(&smoothed[b]).then(b.cmp(&a))).unwrap_or(0);
        let k = start + best;
        let here = self.samples[k];
        if best == 0 || best + 1 == n {
            return (k, here);
        }
        let (a, b, c) = (smoothed[best - 1], smoothed[best], smoothed[best + 1]);
        let curve = a - 2.0 * b + c;
        let offset = if curve < -1e-12 { (0.5 * (a - c) / curve).clamp(-0.5, 0.5) } else { 0.0 };
        let other = if offset >= 0.0 { self.samples[k + 1] } else { self.samples[k - 1] };
        let f = offset.abs();
        (k, Sample { pos: here.pos.lerp(other.pos, f), t: here.t + (other.t - here.t) * f })
    }

    fn classify(
        &mut self,
        takeoff: Sample,
        peak: Sample,
        landing: Sample,
        (height, arc_in_place): (f64, bool),
        turning: f64,
    ) -> Segment {
        let mode = self.mode_at(takeoff.t);
        let p = &self.p;
        // Travel from the smoothed ends, so a trembling hand does not make an up-and-down move;
        // an up-and-down without loops is in place too if its own rise and fall are, whatever
        // the pen did on the ground before and after.
        let dx = self.smooth_x_near(landing) - self.smooth_x_near(takeoff);
        let in_place = p.in_place_ratio * height.max(1e-9);
        let direction = if dx.abs() < in_place || arc_in_place {
            Direction::InPlace
        } else if dx > 0.0 {
            Direction::Forward
        } else {
            Direction::Backward
        };
        // Loops beyond the turn of a plain arc (a quarter to half a turn clockwise forward,
        // anticlockwise backward, half a turn either way in place: up, then back down),
        // clockwise positive, to the nearest whole turn.
        let turns = turning / TAU;
        let extra = match direction {
            Direction::Forward => (turns - 0.25).round() as i32,
            Direction::Backward => (turns + 0.25).round() as i32,
            Direction::InPlace => (turns.signum() * (turns.abs() - 0.5).max(0.0)).round() as i32,
        };
        let peak_h = peak.pos.y;
        // The peak's place along the travel, from where the pen leaves the ground to where it
        // comes down: what decides a step's style.
        let travel = landing.pos.x - takeoff.pos.x;
        let peak_fraction = (direction != Direction::InPlace && travel.abs() > 1e-9)
            .then(|| ((peak.pos.x - takeoff.pos.x) / travel).clamp(-1.0, 2.0));
        let reading = Reading { peak_fraction, peak_height: peak_h, travel: dx, loop_turns: turns };
        // Loops below the walk height are a hand's hairpin, not a somersault.
        let extra = if peak.pos.y < p.h_walk { 0 } else { extra };
        let step_style = |f: Option<f64>| {
            let f = f.unwrap_or(0.5);
            if f < p.tiptoe_below {
                Style::Tiptoe
            } else if f > p.stomp_above {
                Style::Stomp
            } else {
                Style::Normal
            }
        };
        let (kind, style) = if mode == Some(ArcMode::Step) {
            // High steps: a step whatever its height, length or loops.
            if direction == Direction::InPlace {
                (Kind::StompInPlace, Style::Normal)
            } else {
                (Kind::Step, step_style(peak_fraction))
            }
        } else if mode == Some(ArcMode::Jump) && extra == 0 {
            // Low jumps: a jump whatever its height and length (a flip stays a flip).
            if direction == Direction::InPlace || self.feet_together {
                (Kind::Jump, Style::Normal)
            } else {
                (Kind::Leap, Style::Normal)
            }
        } else if extra != 0 {
            (if extra > 0 { Kind::FrontFlip } else { Kind::BackFlip }, Style::Normal)
        } else if direction == Direction::InPlace {
            (if peak_h < p.h_walk { Kind::StompInPlace } else { Kind::Jump }, Style::Normal)
        } else if peak_h < p.h_walk && dx.abs() <= p.max_step {
            (Kind::Step, step_style(peak_fraction))
        } else if self.feet_together {
            (Kind::Jump, Style::Normal)
        } else {
            (Kind::Leap, Style::Normal)
        };
        self.feet_together = !matches!(kind, Kind::Step | Kind::Leap);
        let mut peak_f = peak.pos;
        let mut raised = false;
        // A jump the mode key asked for keeps its low peak.
        if kind.is_airborne() && kind != Kind::StompInPlace && peak_f.y < p.h_walk && mode.is_none() {
            peak_f.y = p.h_walk;
            raised = true;
        }
        let flight = kind.is_airborne().then_some({
            (
                HalfParabola {
                    from: (takeoff.t, takeoff.pos.x, takeoff.pos.y),
                    to: (peak.t, peak_f.x, peak_f.y),
                    vertex_at_end: true,
                },
                HalfParabola {
                    from: (peak.t, peak_f.x, peak_f.y),
                    to: (landing.t, landing.pos.x, landing.pos.y),
                    vertex_at_end: false,
                },
            )
        });
        Segment {
            kind,
            style,
            direction,
            rotations: if matches!(kind, Kind::FrontFlip | Kind::BackFlip) {
                extra.unsigned_abs()
            } else {
                0
            },
            start_ms: takeoff.t,
            end_ms: landing.t,
            takeoff: Some(self.to_canvas(takeoff.pos)),
            peak: Some(self.to_canvas(peak_f)),
            peak_ms: Some(peak.t),
            landing: Some(self.to_canvas(landing.pos)),
            flight,
            raised,
            mode,
            reading: Some(reading),
        }
    }
}
