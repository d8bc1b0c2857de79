//! Strokes to triangles: a ribbon of the stroke's width with round joins and caps (lyon's
//! stroke tessellator), and the inside of closed filled shapes, each vertex carrying the skin
//! weights of the stroke points it came from.

use glam::Vec2;
use lyon_tessellation::geometry_builder::{BuffersBuilder, VertexBuffers};
use lyon_tessellation::math::point;
use lyon_tessellation::path::Path;
use lyon_tessellation::{
    FillOptions, FillTessellator, FillVertex, LineCap, LineJoin, StrokeOptions, StrokeTessellator,
    StrokeVertex,
};

/// Up to two influences per point: (joint, weight).
pub type Influences = [(u16, f32); 2];

/// A stroke in its plane.
#[derive(Clone, Debug)]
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
    crate::reduce::spans(pts.len(), &keep, |a, b| (a + 1..b).all(|k| off_line(a, b, k) <= tolerance))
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
    let mut builder = Path::builder_with_attributes(1);
    let pts = &s.points;
    if pts.is_empty() {
        return PlaneMesh::default();
    }
    // Pen input is dense: only the points that the line between their neighbours does not
    // reproduce within the tolerance make vertices. Each keeps its own index, so the
    // influences in between still blend along the stroke.
    let kept = simplified(pts, tolerance);
    builder.begin(point(pts[0].x, pts[0].y), &[0.0]);
    for &i in kept.iter().skip(1) {
        let p = pts[i];
        builder.line_to(point(p.x, p.y), &[i as f32]);
    }
    builder.end(s.closed);
    let path = builder.build();
    let mut buffers: VertexBuffers<V, u32> = VertexBuffers::new();
    if s.width > 0.0 {
        let opts = StrokeOptions::default()
            .with_line_width(s.width)
            .with_line_cap(LineCap::Round)
            .with_line_join(LineJoin::Round)
            .with_tolerance(tolerance);
        let _ = StrokeTessellator::new().tessellate_path(
            &path,
            &opts,
            &mut BuffersBuilder::new(&mut buffers, |mut v: StrokeVertex| {
                vertex(v.position(), v.interpolated_attributes())
            }),
        );
    }
    if s.filled && pts.len() >= 3 {
        let opts = FillOptions::default().with_tolerance(tolerance);
        let _ = FillTessellator::new().tessellate_path(
            &path,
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
