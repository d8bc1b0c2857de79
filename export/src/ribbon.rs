//! Strokes to triangles: a ribbon of the stroke's width with round caps and corners, mitred
//! where it turns gently, and the inside of closed filled shapes (lyon's fill tessellator), each vertex carrying the skin
//! weights of the stroke points it came from.

use glam::Vec2;
use lyon_tessellation::geometry_builder::{BuffersBuilder, VertexBuffers};
use lyon_tessellation::math::point;
use lyon_tessellation::path::Path;
use lyon_tessellation::{FillOptions, FillTessellator, FillVertex};

/// Up to two influences per point: (joint, weight).
pub type Influences = [(u16, f32); 2];

/// A stroke in its plane.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneStroke {
    /// Points (plane coordinates, metres).
    pub points: Vec<Vec2>,
    /// Influences per point.
    pub weights: Vec<Influences>,
    /// Pen width, metres.
    pub width: f32,
    /// Closed outline.
    pub closed: bool,
    /// Filled inside.
    pub filled: bool,
}

/// The indices of the points that keep the polyline within `tolerance` of itself: the first,
/// the last, and those the straight line between kept neighbours would miss by more.
fn simplified(pts: &[Vec2], tolerance: f32) -> Vec<usize> {
    let off_line = |a: usize, b: usize, k: usize| {
        let (p, q, x) = (pts[a], pts[b], pts[k]);
        let d = q - p;
        let len2 = d.length_squared();
        let u = if len2 > 0.0 { ((x - p).dot(d) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (p + d * u).distance(x)
    };
    let keep = vec![false; pts.len()];
    crate::spans::spans(pts.len(), &keep, |a, b| (a + 1..b).all(|k| off_line(a, b, k) <= tolerance))
}

/// The most a ribbon's mitre stands out of the round pen's outline, as a share of its half
/// width: a sole stands on the ground as drawn.
const POKE: f32 = 0.03;

/// A stroke's ribbon, as a round pen draws it: `half` either side of the kept points, round
/// at its ends and at each corner that turns so sharply that a mitre would stand out of the
/// pen's round corner by more than [`POKE`] of the half width (or `tolerance`); mitred at the
/// gentler turns, two vertices a point. Round parts are polygons inscribed in the pen's circle,
/// their sides within `tolerance` of it, so nothing stands out of the ink but the small
/// mitres. Each vertex carries the index of its point in the stroke.
fn ribbon(
    pts: &[Vec2],
    kept: &[usize],
    closed: bool,
    half: f32,
    tolerance: f32,
    out: &mut VertexBuffers<V, u32>,
) {
    // Without points in one place twice, which have no direction between them.
    let mut at: Vec<usize> = Vec::with_capacity(kept.len());
    for &k in kept {
        if at.last().is_none_or(|&l| pts[l].distance(pts[k]) > 1e-6 * half.max(1e-9)) {
            at.push(k);
        }
    }
    if closed && at.len() > 2 && pts[at[0]].distance(pts[at[at.len() - 1]]) <= 1e-6 * half.max(1e-9) {
        at.pop();
    }
    let closed = closed && at.len() > 2;
    let m = at.len();
    let poke = tolerance.min(POKE * half);
    // A mitre over a turn `φ` stands out of the round join by `h (1/cos(φ/2) - 1)`.
    let widest = 2.0 * (half / (half + poke)).acos();
    // The pen's circle as a polygon whose sides stay within `tolerance` of it.
    let step = (2.0 * (1.0 - (tolerance / half).min(1.0)).acos()).clamp(0.05, std::f32::consts::FRAC_PI_2);
    let vertex = |out: &mut VertexBuffers<V, u32>, p: Vec2, index: usize| {
        out.vertices.push(V { p, at: index as f32 });
        (out.vertices.len() - 1) as u32
    };
    // The arc of the pen's circle about `c` from direction `from` turning by `turn`, its
    // ends included.
    let arc = |out: &mut VertexBuffers<V, u32>, c: Vec2, from: Vec2, turn: f32, index: usize| -> Vec<u32> {
        let pieces = (turn.abs() / step).ceil().max(1.0) as usize;
        (0..=pieces)
            .map(|j| {
                vertex(out, c + Vec2::from_angle(turn * j as f32 / pieces as f32).rotate(from) * half, index)
            })
            .collect()
    };
    if m == 1 {
        // A dot: the pen's circle.
        let c = pts[at[0]];
        let centre = vertex(out, c, at[0]);
        let ring = arc(out, c, Vec2::X, std::f32::consts::TAU, at[0]);
        for w in ring.windows(2) {
            out.indices.extend([centre, w[0], w[1]]);
        }
        return;
    }
    let p = |k: usize| pts[at[k % m]];
    let dir = |k: usize| (p(k + 1) - p(k)).normalize();
    // Per point, the vertices its segments leave from on the left and the right side, and
    // those they arrive at.
    let mut leave: Vec<(u32, u32)> = Vec::with_capacity(m);
    let mut arrive: Vec<(u32, u32)> = Vec::with_capacity(m);
    for (k, &index) in at.iter().enumerate() {
        let c = p(k);
        let first_or_last = !closed && (k == 0 || k + 1 == m);
        if first_or_last {
            // A round cap: half the pen's circle behind the end.
            let d = if k == 0 { dir(0) } else { dir(k - 1) };
            let left = d.perp();
            let centre = vertex(out, c, index);
            let (from, turn) =
                if k == 0 { (-left, -std::f32::consts::PI) } else { (left, -std::f32::consts::PI) };
            // Even pieces, so that the cap reaches the pen's full reach straight behind the end.
            let pieces = ((std::f32::consts::PI / step).ceil() as usize).max(2).next_multiple_of(2);
            let ring: Vec<u32> = (0..=pieces)
                .map(|j| {
                    vertex(
                        out,
                        c + Vec2::from_angle(turn * j as f32 / pieces as f32).rotate(from) * half,
                        index,
                    )
                })
                .collect();
            for w in ring.windows(2) {
                out.indices.extend([centre, w[0], w[1]]);
            }
            let (a, b) = (ring[0], ring[ring.len() - 1]);
            // Start: the ring runs from the right side round the back to the left.
            if k == 0 {
                leave.push((b, a));
                arrive.push((b, a));
            } else {
                leave.push((a, b));
                arrive.push((a, b));
            }
            continue;
        }
        let (din, dout) = (dir(k + m - 1), dir(k));
        let turn = din.angle_to(dout);
        let bisector = (din.perp() + dout.perp()).normalize_or_zero();
        let cos_half = (0.5 * turn).cos().max(1e-3);
        if turn.abs() <= widest {
            let offset = bisector * (half / cos_half);
            let (l, r) = (vertex(out, c + offset, index), vertex(out, c - offset, index));
            leave.push((l, r));
            arrive.push((l, r));
            continue;
        }
        // A round join: the arc on the outer side, one vertex on the inner side where the two
        // edges meet (no further along than the shorter segment, on a short one).
        let reach = (half / cos_half).min(p(k).distance(p(k + m - 1)).min(p(k).distance(p(k + 1))).max(half));
        let (outer_from, sign) = if turn > 0.0 { (-din.perp(), 1.0) } else { (din.perp(), -1.0) };
        let inner = vertex(out, c + bisector * (reach * sign), index);
        let ring = arc(out, c, outer_from, turn, index);
        for w in ring.windows(2) {
            out.indices.extend([inner, w[0], w[1]]);
        }
        let (first, last) = (ring[0], ring[ring.len() - 1]);
        if turn > 0.0 {
            // Turning left: the right side is outer.
            arrive.push((inner, first));
            leave.push((inner, last));
        } else {
            arrive.push((first, inner));
            leave.push((last, inner));
        }
    }
    let segments = if closed { m } else { m - 1 };
    for k in 0..segments {
        let ((l0, r0), (l1, r1)) = (leave[k], arrive[(k + 1) % m]);
        out.indices.extend([l0, r0, r1, l0, r1, l1]);
    }
}

/// Triangles in the plane with per-vertex influences.
#[derive(Clone, Debug, Default)]
pub struct PlaneMesh {
    /// Vertices.
    pub positions: Vec<Vec2>,
    /// Influences per vertex.
    pub weights: Vec<Influences>,
    /// Triangle list.
    pub indices: Vec<u32>,
}

#[derive(Clone, Copy)]
struct V {
    p: Vec2,
    at: f32,
}

/// A tessellated vertex: its position and where along the stroke it came from.
fn vertex(p: lyon_tessellation::math::Point, attributes: &[f32]) -> V {
    V { p: Vec2::new(p.x, p.y), at: attributes.first().copied().unwrap_or(0.0) }
}

fn blend(w: &[Influences], at: f32) -> Influences {
    let n = w.len();
    if n == 0 {
        return [(0, 1.0), (0, 0.0)];
    }
    let at = at.clamp(0.0, (n - 1) as f32);
    let i = at.floor() as usize;
    let j = (i + 1).min(n - 1);
    let f = at - i as f32;
    // Merge the two points' influences, keep the two heaviest, renormalize.
    let mut acc: Vec<(u16, f32)> = Vec::with_capacity(4);
    for (src, k) in [(w[i], 1.0 - f), (w[j], f)] {
        for (joint, x) in src {
            if x * k <= 0.0 {
                continue;
            }
            match acc.iter_mut().find(|a| a.0 == joint) {
                Some(a) => a.1 += x * k,
                None => acc.push((joint, x * k)),
            }
        }
    }
    acc.sort_by(|a, b| b.1.total_cmp(&a.1));
    let total: f32 = acc.iter().take(2).map(|a| a.1).sum();
    match acc.as_slice() {
        [] => [(0, 1.0), (0, 0.0)],
        [a] => [(a.0, 1.0), (0, 0.0)],
        [a, b, ..] => [(a.0, a.1 / total), (b.0, 1.0 - a.1 / total)],
    }
}

/// Tessellates one stroke: its ribbon, plus its inside when it is filled and closed. A stroke
/// of one point or zero length becomes a round dot.
#[must_use]
pub fn tessellate(s: &PlaneStroke, tolerance: f32) -> PlaneMesh {
    let pts = &s.points;
    if pts.is_empty() {
        return PlaneMesh::default();
    }
    // Pen input is dense: only the points that the line between their neighbours does not
    // reproduce within the tolerance make vertices. Each keeps its own index, so the
    // influences in between still blend along the stroke.
    let kept = simplified(pts, tolerance);
    let mut buffers: VertexBuffers<V, u32> = VertexBuffers::new();
    if s.width > 0.0 {
        ribbon(pts, &kept, s.closed, 0.5 * s.width, tolerance, &mut buffers);
    }
    if s.filled && pts.len() >= 3 {
        let mut builder = Path::builder_with_attributes(1);
        builder.begin(point(pts[0].x, pts[0].y), &[0.0]);
        for &i in kept.iter().skip(1) {
            builder.line_to(point(pts[i].x, pts[i].y), &[i as f32]);
        }
        builder.end(true);
        let opts = FillOptions::default().with_tolerance(tolerance);
        let _ = FillTessellator::new().tessellate_path(
            &builder.build(),
            &opts,
            &mut BuffersBuilder::new(&mut buffers, |mut v: FillVertex| {
                vertex(v.position(), v.interpolated_attributes())
            }),
        );
    }
    PlaneMesh {
        positions: buffers.vertices.iter().map(|v| v.p).collect(),
        weights: buffers.vertices.iter().map(|v| blend(&s.weights, v.at)).collect(),
        indices: buffers.indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ribbon_has_the_width_and_weights_sum_to_one() {
        let s = PlaneStroke {
            points: vec![Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0)],
            weights: vec![[(1, 1.0), (0, 0.0)], [(1, 0.5), (2, 0.5)], [(2, 1.0), (0, 0.0)]],
            width: 0.2,
            closed: false,
            filled: false,
        };
        let m = tessellate(&s, 0.001);
        assert!(!m.indices.is_empty() && m.indices.len() % 3 == 0);
        let (lo, hi) = m
            .positions
            .iter()
            .fold((Vec2::splat(f32::MAX), Vec2::splat(f32::MIN)), |(a, b), p| (a.min(*p), b.max(*p)));
        assert!((hi.y - lo.y - 0.2).abs() < 1e-3, "{lo} {hi}");
        assert!((lo.x + 0.1).abs() < 1e-3 && (hi.x - 2.1).abs() < 1e-3, "round caps: {lo} {hi}");
        for w in &m.weights {
            assert!((w[0].1 + w[1].1 - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn filled_circle_has_an_inside() {
        let pts: Vec<Vec2> =
            (0..32).map(|k| Vec2::from_angle(k as f32 / 32.0 * std::f32::consts::TAU)).collect();
        let n = pts.len();
        let s = PlaneStroke {
            points: pts,
            weights: vec![[(0, 1.0), (0, 0.0)]; n],
            width: 0.0,
            closed: true,
            filled: true,
        };
        let m = tessellate(&s, 0.001);
        assert!(m.indices.len() >= 3 * 30);
    }
}
