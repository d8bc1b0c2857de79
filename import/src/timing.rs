//! Times for untimed or partly timed ink: constant speed along the arc, or by arc length
//! between timed vertices.

use crate::options::Options;
use crate::sketch::Point;

/// Cumulative drawn length at each point; the jump to a new subpath adds nothing (pen up).
#[must_use]
pub fn arc_lengths(points: &[Point], subpath_starts: &[usize]) -> Vec<f64> {
    let mut out = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    let mut starts = subpath_starts.iter().peekable();
    for (i, p) in points.iter().enumerate() {
        let new_subpath = starts.peek() == Some(&&i);
        if new_subpath {
            starts.next();
        } else if i > 0 {
            acc += p.pos.distance(points[i - 1].pos);
        }
        out.push(acc);
    }
    out
}

/// Times the points as drawn at `opts.synthetic_speed` from `start` ms; returns the end time.
pub fn constant_speed(points: &mut [Point], subpath_starts: &[usize], start: f64, opts: &Options) -> f64 {
    let s = arc_lengths(points, subpath_starts);
    let ms_per_px = 1000.0 / opts.synthetic_speed;
    for (p, s) in points.iter_mut().zip(&s) {
        p.t = start + s * ms_per_px;
    }
    points.last().map_or(start, |p| p.t)
}

/// Times the points at constant speed so that they span `start .. start + duration`.
pub fn over_duration(points: &mut [Point], subpath_starts: &[usize], start: f64, duration: f64) {
    let s = arc_lengths(points, subpath_starts);
    let total = s.last().copied().unwrap_or(0.0);
    for (p, s) in points.iter_mut().zip(&s) {
        let f = if total > 0.0 { s / total } else { 0.0 };
        p.t = start + duration * f;
    }
}

/// Gives every point a time from the times of the vertices (`vertex_points[k]` is the index of
/// vertex `k` in `points`), by arc length between neighbouring vertices.
pub fn between_vertices(points: &mut [Point], vertex_points: &[usize], times: &[f64]) {
    debug_assert_eq!(vertex_points.len(), times.len());
    for (k, &vi) in vertex_points.iter().enumerate() {
        points[vi].t = times[k];
        let Some(&next) = vertex_points.get(k + 1) else {
            continue;
        };
        if next <= vi + 1 {
            continue;
        }
        let mut lens = Vec::with_capacity(next - vi);
        let mut acc = 0.0;
        for j in vi + 1..=next {
            acc += points[j].pos.distance(points[j - 1].pos);
            lens.push(acc);
        }
        let (t0, t1) = (times[k], times[k + 1]);
        for (j, len) in (vi + 1..next).zip(&lens) {
            let f = if acc > 0.0 { len / acc } else { 0.0 };
            points[j].t = t0 + (t1 - t0) * f;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_speed_times_by_length() {
        let mut pts =
            vec![Point::new(0.0, 0.0, 0.0), Point::new(400.0, 0.0, 0.0), Point::new(400.0, 200.0, 0.0)];
        let end = constant_speed(&mut pts, &[], 100.0, &Options::default());
        assert_eq!(end, 1600.0);
        assert_eq!(pts[1].t, 1100.0);
    }

    #[test]
    fn pen_up_between_subpaths_takes_no_time() {
        let mut pts = vec![
            Point::new(0.0, 0.0, 0.0),
            Point::new(10.0, 0.0, 0.0),
            Point::new(500.0, 0.0, 0.0),
            Point::new(510.0, 0.0, 0.0),
        ];
        over_duration(&mut pts, &[2], 0.0, 20.0);
        assert_eq!([pts[1].t, pts[2].t, pts[3].t], [10.0, 10.0, 20.0]);
    }

    #[test]
    fn interior_points_by_arc_length() {
        let mut pts: Vec<Point> = (0..5).map(|i| Point::new(i as f64, 0.0, 0.0)).collect();
        between_vertices(&mut pts, &[0, 4], &[0.0, 40.0]);
        let ts: Vec<f64> = pts.iter().map(|p| p.t).collect();
        assert_eq!(ts, vec![0.0, 10.0, 20.0, 30.0, 40.0]);
    }
}
