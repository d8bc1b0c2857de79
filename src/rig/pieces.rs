//! Strokes cut into pieces: at their corners (an elbow, a knee, the apex of legs drawn as one
//! inverted V), where another stroke's end meets them (an arm drawn into the side of the
//! torso) and where another stroke crosses them (both arms as one line across the body). The
//! pieces' ends that meet, within the drawing's jitter, are one node: the ink as a graph that
//! [`super::topology`] reads the human figure from. Closed loops (a head) are not cut.

use super::fit::segment_distance_squared;
use glam::DVec2;

/// A run of one stroke: its ink from one arc position to another.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// Input index of the stroke.
    pub stroke: usize,
    /// Arc length along the stroke where the piece starts and ends, px.
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// The piece's points: its two cut points with the stroke's own points between them.
    pub points: Vec<DVec2>,
    /// The nodes its first and last points are.
    pub ends: [usize; 2],
}

impl Piece {
    /// Its length, px.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.to - self.from
    }

    /// The end at node `n` (0 or 1), if it has one there.
    #[must_use]
    pub fn end_at(&self, n: usize) -> Option<usize> {
        self.ends.iter().position(|&e| e == n)
    }

    /// The direction the piece leaves end `e` in, over the first `reach` px of it.
    #[must_use]
    pub fn leaving(&self, e: usize, reach: f64) -> DVec2 {
        let pts: Box<dyn Iterator<Item = &DVec2>> =
            if e == 0 { Box::new(self.points.iter()) } else { Box::new(self.points.iter().rev()) };
        let mut it = pts.peekable();
        let Some(&start) = it.next() else { return DVec2::ZERO };
        let mut far = start;
        let mut walked = 0.0;
        let mut prev = start;
        for &p in it {
            walked += p.distance(prev);
            prev = p;
            far = p;
            if walked >= reach {
                break;
            }
        }
        (far - start).normalize_or_zero()
    }
}

/// The skeleton's ink as a graph.
#[derive(Clone, Debug)]
pub struct Graph {
    /// The open strokes' pieces.
    pub pieces: Vec<Piece>,
    /// Where each node is.
    pub nodes: Vec<DVec2>,
    /// Per node, whether it is a soft cut's (the middle of a long straight run, which nothing
    /// else meets).
    pub soft: Vec<bool>,
    /// The input indices of the closed strokes (loops), not cut.
    pub loops: Vec<usize>,
    /// The input indices of the open strokes too short to be pieces (dots, dashes).
    pub dots: Vec<usize>,
    /// The figure's size: the larger side of the ink's bounding box, px.
    pub size: f64,
}

/// Whether a stroke's fitted box is a loop that could be a head: it closes on itself, is
/// roundish, and goes round about once (a doodle that comes back to its start goes round
/// many times its size).
#[must_use]
pub fn is_loop(b: &super::fit::OrientedBox) -> bool {
    let course: f64 = b.samples.windows(2).map(|w| w[0].distance(w[1])).sum();
    if !(b.closes() && b.roundness() > 0.3 && course <= LOOP_COURSE * b.length()) {
        return false;
    }
    // It turns most of the way round, one way (a narrow inverted V closes too, but turns
    // once; a doodle that comes back turns both ways), seen at a few dozen points so that a
    // hand's tremor does not count.
    let coarse = super::fit::resample(&b.samples, course / 32.0);
    let dirs: Vec<DVec2> =
        coarse.windows(2).map(|w| w[1] - w[0]).filter(|d| d.length_squared() > 0.0).collect();
    let turns: Vec<f64> = dirs.windows(2).map(|w| w[0].perp_dot(w[1]).atan2(w[0].dot(w[1]))).collect();
    // Not at the ends, where a pen's hook or the join of the loop turns back.
    let turns = turns.get(2..turns.len().saturating_sub(2)).unwrap_or(&[]);
    let (net, all) = (turns.iter().sum::<f64>(), turns.iter().map(|t| t.abs()).sum::<f64>());
    net.abs() >= LOOP_TURN && net.abs() >= LOOP_ONE_WAY * all
}

/// The share of a loop's turning that is one way at least.
const LOOP_ONE_WAY: f64 = 0.75;

/// How far round a loop turns at least, its ends aside, radians (250°).
const LOOP_TURN: f64 = 4.4;

/// The longest course of a loop, in lengths of its box: a circle's is π, one drawn round
/// twice 2π.
const LOOP_COURSE: f64 = 7.0;

/// The skeleton's strokes (input index and points) as a graph, with the loops that could be a
/// head and their fitted boxes.
#[must_use]
pub fn graph_of(strokes: &[(usize, Vec<DVec2>)]) -> (Graph, Vec<(usize, super::fit::OrientedBox)>) {
    let fits: Vec<super::fit::OrientedBox> = strokes.iter().map(|(_, p)| super::fit::fit(p)).collect();
    let closed: Vec<bool> = fits.iter().map(is_loop).collect();
    let graph = cut(strokes, &closed);
    let heads =
        strokes.iter().zip(fits).zip(&closed).filter(|(_, &c)| c).map(|((s, b), _)| (s.0, b)).collect();
    (graph, heads)
}

/// How far apart ends may be and still meet, as a share of the figure's size.
pub const MEET: f64 = 0.06;

/// How much farther from a line, in `meet`s, another stroke is a way back from its end than
/// at its end when the end is a junction on the line (about 12° at two `meet`s back).
const APPROACH: f64 = 0.4;

/// A corner of one stroke this near another (in `meet`s) is on it.
const CORNER_TOUCH: f64 = 0.35;

/// An end within this many `meet`s of a line touches it...
const TOUCH: f64 = 0.25;

/// ...and is a junction on it when it comes to it by this much (about 5°).
const TOUCH_APPROACH: f64 = 0.15;

/// A run longer than this share of the figure's size is cut at its middle as well.
const SOFT_CUT: f64 = 0.25;

/// How sharp a turn is a corner, radians (40°).
const CORNER: f64 = 0.70;

/// The reach over which a turn is measured either side of a point, as a share of the size
/// (never more than a fifth of the stroke).
const TURN_REACH: f64 = 0.045;

/// The most points a stroke is looked at by (resampled along its length).
const SAMPLES: usize = 240;

/// A stroke resampled along its length: positions and their arc lengths.
struct Line {
    stroke: usize,
    pts: Vec<DVec2>,
    arc: Vec<f64>,
    /// The stroke's own points and their arc lengths.
    own: Vec<DVec2>,
    own_arc: Vec<f64>,
}

impl Line {
    fn new(stroke: usize, own: &[DVec2]) -> Self {
        let own_arc = super::fit::arc_lengths(own);
        let acc = own_arc.last().copied().unwrap_or(0.0);
        let spacing = (acc / SAMPLES as f64).max(1e-6);
        let (mut pts, mut arc) = (Vec::new(), Vec::new());
        let mut next = 0.0;
        for k in 0..own.len() {
            if k == 0 {
                pts.push(own[0]);
                arc.push(0.0);
                next = spacing;
                continue;
            }
            let (a, b) = (own_arc[k - 1], own_arc[k]);
            while next < b && b > a {
                pts.push(own[k - 1].lerp(own[k], (next - a) / (b - a)));
                arc.push(next);
                next += spacing;
            }
        }
        if let Some(&last) = own.last() {
            if pts.len() < 2 || arc[arc.len() - 1] < acc {
                pts.push(last);
                arc.push(acc);
            }
        }
        Self { stroke, pts, arc, own: own.to_vec(), own_arc }
    }

    fn length(&self) -> f64 {
        self.arc.last().copied().unwrap_or(0.0)
    }

    /// The point at arc length `s`.
    fn at(&self, s: f64) -> DVec2 {
        let k = self.own_arc.partition_point(|&a| a < s).clamp(1, self.own.len().max(2) - 1);
        if self.own.len() < 2 {
            return self.own[0];
        }
        let (a, b) = (self.own_arc[k - 1], self.own_arc[k]);
        let f = if b > a { ((s - a) / (b - a)).clamp(0.0, 1.0) } else { 0.0 };
        self.own[k - 1].lerp(self.own[k], f)
    }

    /// The stroke's ink from arc `from` to `to`: the two cut points and its own points
    /// between.
    fn run(&self, from: f64, to: f64) -> Vec<DVec2> {
        let mut out = vec![self.at(from)];
        for (p, &a) in self.own.iter().zip(&self.own_arc) {
            if a > from && a < to {
                out.push(*p);
            }
        }
        out.push(self.at(to));
        out
    }

    /// The nearest point to `p` on the line: its distance and arc length.
    fn nearest(&self, p: DVec2) -> (f64, f64) {
        let mut best = (f64::INFINITY, 0.0);
        for k in 1..self.pts.len() {
            let (a, b) = (self.pts[k - 1], self.pts[k]);
            let d2 = segment_distance_squared(p, a, b);
            if d2 < best.0 {
                let ab = b - a;
                let t = if ab.length_squared() > 0.0 {
                    ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                best = (d2, self.arc[k - 1] + t * (self.arc[k] - self.arc[k - 1]));
            }
        }
        (best.0.sqrt(), best.1)
    }

    /// The turn at each sample, radians, over `reach` px either side (0 near the ends).
    fn turns(&self, reach: f64) -> Vec<f64> {
        let n = self.pts.len();
        (0..n)
            .map(|k| {
                let s = self.arc[k];
                if s < reach || s > self.length() - reach {
                    return 0.0;
                }
                let before = self.pts[self.arc.partition_point(|&a| a < s - reach).min(n - 1)];
                let after = self.pts[self.arc.partition_point(|&a| a < s + reach).min(n - 1)];
                let (u, v) =
                    ((self.pts[k] - before).normalize_or_zero(), (after - self.pts[k]).normalize_or_zero());
                u.perp_dot(v).atan2(u.dot(v)).abs()
            })
            .collect()
    }
}

/// The run of a stroke's points (`own`) from arc length `from` to `to`: its ink (the points
/// at both places, with the stroke's own points between) and the first and last of the
/// stroke's own points it holds (inclusive; the nearer one where it holds none).
#[must_use]
pub fn ink_run(own: &[DVec2], from: f64, to: f64) -> (Vec<DVec2>, [usize; 2]) {
    let line = Line::new(0, own);
    let ink = line.run(from, to);
    let first = line.own_arc.partition_point(|&a| a < from).min(own.len().saturating_sub(1));
    let last = line.own_arc.partition_point(|&a| a <= to).saturating_sub(1).max(first);
    (ink, [first, last.min(own.len().saturating_sub(1))])
}

/// Where segment `a`–`b` crosses `c`–`d`: the fractions along each.
pub(crate) fn crossing(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Option<(f64, f64)> {
    let (r, s) = (b - a, d - c);
    let den = r.perp_dot(s);
    if den.abs() < 1e-12 {
        return None;
    }
    let u = (c - a).perp_dot(s) / den;
    let v = (c - a).perp_dot(r) / den;
    ((0.0..=1.0).contains(&u) && (0.0..=1.0).contains(&v)).then_some((u, v))
}

/// Cuts the strokes (input index and points) into pieces and joins their ends into nodes.
/// `closed` says which strokes are loops, left whole.
#[must_use]
pub fn cut(strokes: &[(usize, Vec<DVec2>)], closed: &[bool]) -> Graph {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in strokes.iter().flat_map(|s| &s.1) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let size = (hi - lo).max_element().max(1e-6);
    let meet = MEET * size;
    // A dot or a dash shorter than ends may be apart (an eye, a mouth) is no piece: its ends
    // would pull the nodes near it together.
    let (lines, dots): (Vec<Line>, Vec<Line>) = strokes
        .iter()
        .zip(closed)
        .filter(|(_, &c)| !c)
        .map(|((i, pts), _)| Line::new(*i, pts))
        .partition(|l| l.own.len() >= 2 && l.length() >= meet);
    let dots = dots.into_iter().map(|l| l.stroke).collect();
    let loops: Vec<usize> = strokes.iter().zip(closed).filter(|(_, &c)| c).map(|(s, _)| s.0).collect();

    // Cut places along each line: (arc, strength) where junctions beat corners.
    let mut cuts: Vec<Vec<(f64, u8)>> = vec![Vec::new(); lines.len()];
    for (k, line) in lines.iter().enumerate() {
        let reach = (TURN_REACH * size).min(line.length() / 5.0);
        let turns = line.turns(reach);
        // Local maxima over the reach.
        for j in 0..turns.len() {
            if turns[j] < CORNER {
                continue;
            }
            let s = line.arc[j];
            let is_max = (0..turns.len())
                .filter(|&i| (line.arc[i] - s).abs() <= reach)
                .all(|i| turns[i] < turns[j] || (turns[i] == turns[j] && i >= j));
            if is_max {
                cuts[k].push((s, 1));
            }
        }
    }
    // Another stroke's end on this one, away from its ends; crossings. Where either falls
    // within `meet` of an end, that end and the other stroke's place are one node however far
    // apart their points are (two arms crossing the torso just under the neck).
    let mut ties: Vec<((usize, f64), (usize, f64))> = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        let len = line.length();
        for (m, other) in lines.iter().enumerate() {
            if m == k {
                continue;
            }
            // A junction is an end the other stroke comes to the line at: a way back along it,
            // it is farther from the line than at its end. An arm hanging beside the torso, or
            // its elbow coming close as it runs down along it, is none; an arm drawn from the
            // shoulder at a shallow angle is one.
            let olen = other.length();
            let back = (2.0 * meet).min(olen / 2.0);
            let last = other.pts.len() - 1;
            for (end, behind) in [(other.pts[0], other.at(back)), (other.pts[last], other.at(olen - back))] {
                let (d, s) = line.nearest(end);
                // An end touching the line needs to come to it less steeply.
                let rise = if d < TOUCH * meet { TOUCH_APPROACH } else { APPROACH };
                let comes = line.nearest(behind).0 > d + rise * meet;
                if d < meet && comes {
                    let place = if end == other.pts[0] { 0.0 } else { olen };
                    if s > meet && s < len - meet {
                        cuts[k].push((s, 2));
                    } else {
                        ties.push(((k, s), (m, place)));
                    }
                }
            }
            if m < k {
                continue;
            }
            for i in 1..line.pts.len() {
                for j in 1..other.pts.len() {
                    if let Some((u, v)) =
                        crossing(line.pts[i - 1], line.pts[i], other.pts[j - 1], other.pts[j])
                    {
                        let s = line.arc[i - 1] + u * (line.arc[i] - line.arc[i - 1]);
                        let t = other.arc[j - 1] + v * (other.arc[j] - other.arc[j - 1]);
                        let (inside_s, inside_t) = (s > meet && s < len - meet, t > meet && t < olen - meet);
                        if inside_s {
                            cuts[k].push((s, 2));
                        }
                        if inside_t {
                            cuts[m].push((t, 2));
                        }
                        if !inside_s || !inside_t {
                            ties.push(((k, s), (m, t)));
                        }
                    }
                }
            }
        }
    }

    // A corner of one stroke on another (both arms drawn as one V whose point touches the
    // torso): a junction of the two.
    for m in 0..lines.len() {
        let corners: Vec<f64> = cuts[m].iter().filter(|c| c.1 == 1).map(|c| c.0).collect();
        for s_m in corners {
            let at = lines[m].at(s_m);
            for (k, line) in lines.iter().enumerate() {
                if k == m {
                    continue;
                }
                let (d, s) = line.nearest(at);
                if d < CORNER_TOUCH * meet {
                    let len = line.length();
                    if s > meet && s < len - meet {
                        cuts[k].push((s, 2));
                    }
                    ties.push(((k, s), (m, s_m)));
                }
            }
        }
    }
    // Nodes: the sum of their points and how many; a soft cut's node (count 0) is its own.
    let mut nodes: Vec<(DVec2, usize)> = Vec::new();
    let node_of = |p: DVec2, nodes: &mut Vec<(DVec2, usize)>| -> usize {
        let near = nodes
            .iter()
            .enumerate()
            .filter(|(_, (_, n))| *n > 0)
            .map(|(i, (c, n))| (i, (*c / *n as f64).distance(p)))
            .filter(|x| x.1 < meet)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match near {
            Some((i, _)) => {
                nodes[i].0 += p;
                nodes[i].1 += 1;
                i
            }
            None => {
                nodes.push((p, 1));
                nodes.len() - 1
            }
        }
    };
    let mut pieces = Vec::new();
    // Per line, its places and their nodes, for the ties.
    let mut places_of: Vec<Vec<(f64, usize)>> = vec![Vec::new(); lines.len()];
    for (k, line) in lines.iter().enumerate() {
        let len = line.length();
        let reach = (TURN_REACH * size).min(len / 5.0);
        let mut c = std::mem::take(&mut cuts[k]);
        // Strongest first, then along: a cut within the reach of a stronger or earlier one
        // is the same place.
        c.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.total_cmp(&b.0)));
        let mut kept: Vec<f64> = Vec::new();
        for (s, _) in c {
            if kept.iter().all(|&q| (q - s).abs() > reach) {
                kept.push(s);
            }
        }
        kept.sort_by(f64::total_cmp);
        let mut places = vec![0.0];
        places.extend(kept);
        places.push(len);
        // A long straight run is cut at its middle too, where a joint may be that nothing marks
        // (the hips of a torso drawn on into a straight leg, the elbow of a straight arm); a
        // link of one stroke runs on across the cut.
        let mut soft = Vec::new();
        for w in places.windows(2) {
            if w[1] - w[0] > SOFT_CUT * size {
                soft.push((w[0] + w[1]) / 2.0);
            }
        }
        places.extend(soft.iter().copied());
        places.sort_by(f64::total_cmp);
        let mut first_node = None;
        for w in places.windows(2) {
            let (from, to) = (w[0], w[1]);
            let points = line.run(from, to);
            let a = match first_node {
                Some(n) => n,
                None => node_of(points[0], &mut nodes),
            };
            let end = points[points.len() - 1];
            let b = if soft.contains(&to) {
                // Nothing else meets a soft cut: it is no junction.
                nodes.push((end, 0));
                nodes.len() - 1
            } else {
                node_of(end, &mut nodes)
            };
            first_node = Some(b);
            if from == 0.0 {
                places_of[k].push((from, a));
            }
            if !soft.contains(&to) {
                places_of[k].push((to, b));
            }
            pieces.push(Piece { stroke: line.stroke, from, to, points, ends: [a, b] });
        }
    }
    // The ties: each place's node (the nearest kept place of its line), joined.
    let mut parent: Vec<usize> = (0..nodes.len()).collect();
    let root = |parent: &[usize], mut n: usize| {
        while parent[n] != n {
            n = parent[n];
        }
        n
    };
    for ((k, s), (m, t)) in ties {
        // The nearest place of the line's that is not a soft cut.
        let node = |k: usize, s: f64| {
            places_of[k]
                .iter()
                .filter(|p| (p.0 - s).abs() <= 2.0 * meet)
                .min_by(|a, b| (a.0 - s).abs().total_cmp(&(b.0 - s).abs()))
                .map(|p| p.1)
        };
        if let (Some(a), Some(b)) = (node(k, s), node(m, t)) {
            let (a, b) = (root(&parent, a), root(&parent, b));
            // Never the two ends of one piece: the tie would fold it into a loop.
            let folds = pieces.iter().any(|p| {
                let (x, y) = (root(&parent, p.ends[0]), root(&parent, p.ends[1]));
                (x == a && y == b) || (x == b && y == a)
            });
            if a != b && !folds {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    // The joined nodes' points together; the nodes renumbered in order.
    let mut index = vec![usize::MAX; nodes.len()];
    let mut joined: Vec<(DVec2, usize)> = Vec::new();
    for (i, &(c, n)) in nodes.iter().enumerate() {
        let r = root(&parent, i);
        if index[r] == usize::MAX {
            index[r] = joined.len();
            joined.push((DVec2::ZERO, 0));
        }
        let j = &mut joined[index[r]];
        j.0 += c;
        j.1 += n;
    }
    for p in &mut pieces {
        p.ends = p.ends.map(|e| index[root(&parent, e)]);
    }
    let soft = joined.iter().map(|j| j.1 == 0).collect();
    let nodes = joined.into_iter().map(|(c, n)| if n == 0 { c } else { c / n as f64 }).collect();
    Graph { pieces, nodes, soft, loops, dots, size }
}

#[cfg(test)]
mod tests {
    use super::super::fit::fit;
    use super::*;

    fn line(a: DVec2, b: DVec2, n: usize) -> Vec<DVec2> {
        (0..=n).map(|k| a.lerp(b, k as f64 / n as f64)).collect()
    }

    /// The nodes pieces meet at, with how many piece ends are there.
    fn meeting(g: &Graph) -> Vec<(DVec2, usize)> {
        let mut count = vec![0; g.nodes.len()];
        for p in &g.pieces {
            for e in p.ends {
                count[e] += 1;
            }
        }
        g.nodes.iter().copied().zip(count).collect()
    }

    #[test]
    fn a_bent_line_is_cut_at_its_corner() {
        let mut pts = line(DVec2::new(0.0, 0.0), DVec2::new(0.0, 100.0), 20);
        pts.extend(line(DVec2::new(0.0, 100.0), DVec2::new(60.0, 160.0), 20).into_iter().skip(1));
        let g = cut(&[(0, pts)], &[false]);
        let corner = meeting(&g).into_iter().find(|(p, _)| p.distance(DVec2::new(0.0, 100.0)) < 3.0);
        assert_eq!(corner.map(|c| c.1), Some(2), "{:?}", g.nodes);
        // Each straight run is cut at its middle too (a soft cut), and nothing else.
        assert_eq!(g.pieces.len(), 4);
        assert!(g.nodes.iter().any(|n| n.distance(DVec2::new(0.0, 50.0)) < 3.0), "{:?}", g.nodes);
    }

    #[test]
    fn a_crossing_cuts_both_and_an_end_on_a_line_cuts_it() {
        let torso = line(DVec2::new(50.0, 0.0), DVec2::new(50.0, 200.0), 40);
        let arms = line(DVec2::new(0.0, 40.0), DVec2::new(100.0, 40.0), 40);
        let leg = line(DVec2::new(50.0, 120.0), DVec2::new(90.0, 200.0), 40);
        let g = cut(&[(0, torso), (1, arms), (2, leg)], &[false; 3]);
        let at = |p: DVec2| meeting(&g).into_iter().find(|(n, _)| n.distance(p) < 3.0).map(|n| n.1);
        // The crossing: two torso pieces and two arm pieces meet there.
        assert_eq!(at(DVec2::new(50.0, 40.0)), Some(4));
        // The leg's end on the torso's side: two torso pieces and the leg.
        assert_eq!(at(DVec2::new(50.0, 120.0)), Some(3));
    }

    #[test]
    fn an_end_near_a_line_end_joins_that_end_however_far_their_points() {
        // Arms drawn across the torso just under the neck: the crossing lies within `meet` of
        // the torso's top (too near it to cut), its point 1.3 `meet` from it.
        let torso = line(DVec2::new(50.0, 0.0), DVec2::new(50.0, 200.0), 40);
        let arms = line(DVec2::new(42.0, 10.0), DVec2::new(150.0, 10.0), 40);
        let g = cut(&[(0, torso), (1, arms)], &[false; 2]);
        let top = g.pieces.iter().find(|p| p.stroke == 0 && p.from == 0.0).map(|p| p.ends[0]);
        let arm = g.pieces.iter().find(|p| p.stroke == 1 && p.from == 0.0).map(|p| p.ends[0]);
        assert!(top.is_some() && top == arm, "{:?}", g.nodes);
        // A piece is never folded into a loop by it.
        assert!(g.pieces.iter().all(|p| p.ends[0] != p.ends[1]));
    }

    #[test]
    fn a_corner_touching_a_line_is_a_junction() {
        // Both arms as one V whose point touches the torso's side without crossing it.
        let torso = line(DVec2::new(50.0, 0.0), DVec2::new(50.0, 200.0), 40);
        let mut arms = line(DVec2::new(0.0, 20.0), DVec2::new(49.5, 60.0), 20);
        arms.extend(line(DVec2::new(49.5, 60.0), DVec2::new(5.0, 110.0), 20).into_iter().skip(1));
        let g = cut(&[(0, torso), (1, arms)], &[false; 2]);
        let at = meeting(&g).into_iter().find(|(n, _)| n.distance(DVec2::new(50.0, 60.0)) < 3.0).map(|n| n.1);
        // Two torso pieces and the two arms meet there.
        assert_eq!(at, Some(4), "{:?}", meeting(&g));
    }

    #[test]
    fn an_end_running_along_a_line_does_not_cut_it() {
        // An arm hanging along the torso, 4 px beside it: its end is no junction.
        let torso = line(DVec2::new(50.0, 0.0), DVec2::new(50.0, 200.0), 40);
        let arm = line(DVec2::new(54.0, 20.0), DVec2::new(54.0, 120.0), 40);
        let g = cut(&[(0, torso), (1, arm)], &[false; 2]);
        assert!(meeting(&g).iter().all(|(n, _)| n.distance(DVec2::new(50.0, 120.0)) > 3.0), "{:?}", g.nodes);
    }

    #[test]
    fn loops_turn_round_once_one_way() {
        let circle: Vec<DVec2> = (0..=40)
            .map(|k| DVec2::new(50.0, 50.0) + 30.0 * DVec2::from_angle(k as f64 / 40.0 * 6.2))
            .collect();
        assert!(is_loop(&fit(&circle)));
        // A narrow inverted V closes on itself as quickly drawn outlines do, but turns once.
        let mut v = line(DVec2::new(40.0, 200.0), DVec2::new(50.0, 80.0), 20);
        v.extend(line(DVec2::new(50.0, 80.0), DVec2::new(75.0, 200.0), 20).into_iter().skip(1));
        assert!(!is_loop(&fit(&v)));
    }
}
