//! What the extremes of a posed character are made of: per node, the convex hull of the ink
//! that rides on it alone, and the ink blended between nodes. The camera's framing, the
//! ground under the feet and the swings' limits look for a pose's extremes through it.

use super::skeleton::Influences;
use glam::{DAffine2, DVec2};
use std::collections::BTreeMap;

/// What the extremes of a posed character are made of. The ink is a ribbon: each vertex
/// stands for a disk of half the pen width, so every extreme reaches that radius past the
/// vertices' own.
#[derive(Clone, Debug, Default)]
pub struct Extent {
    /// Per node and pen width: the convex hull of the rest vertices riding on that node
    /// alone, and their ribbon's half-width.
    pub hulls: Vec<(usize, Vec<DVec2>, f64)>,
    /// Vertices blended between two nodes, with their ribbon's half-width.
    pub blended: Vec<(Influences, DVec2, f64)>,
}

impl Extent {
    /// The extremes of ink given as (influences, rest point, ribbon half-width): one hull per
    /// node and half-width for the points that ride on one node alone, so that every extreme
    /// is exact; the blended points as they are.
    #[must_use]
    pub fn of(ink: impl IntoIterator<Item = (Influences, DVec2, f64)>) -> Extent {
        let mut per: BTreeMap<(usize, u64), Vec<DVec2>> = BTreeMap::new();
        let mut blended = Vec::new();
        for (w, p, r) in ink {
            let main = if w[0].1 >= w[1].1 { w[0] } else { w[1] };
            if main.1 >= 1.0 - 1e-12 {
                per.entry((main.0, r.to_bits())).or_default().push(p);
            } else {
                blended.push((w, p, r));
            }
        }
        let hulls = per.into_iter().map(|((i, r), v)| (i, hull(v), f64::from_bits(r))).collect();
        Extent { hulls, blended }
    }

    /// The lowest and highest corners under the skinning matrices `skin`.
    #[must_use]
    pub fn bounds(&self, skin: &[DAffine2]) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for (n, h, r) in &self.hulls {
            for p in h {
                let q = skin[*n].transform_point2(*p);
                lo = lo.min(q - *r);
                hi = hi.max(q + *r);
            }
        }
        for (w, p, r) in &self.blended {
            let q: DVec2 = w.iter().map(|&(n, x)| skin[n].transform_point2(*p) * x).sum();
            lo = lo.min(q - *r);
            hi = hi.max(q + *r);
        }
        (lo, hi)
    }

    /// The ink that rides mostly on other nodes than `nodes` (blended ink with at most half
    /// its weight on them).
    #[must_use]
    pub fn without(&self, nodes: &[usize]) -> Extent {
        Extent {
            hulls: self.hulls.iter().filter(|(n, _, _)| !nodes.contains(n)).cloned().collect(),
            blended: self
                .blended
                .iter()
                .filter(|(w, _, _)| {
                    w.iter().filter(|(n, _)| nodes.contains(n)).map(|(_, x)| *x).sum::<f64>() <= 0.5
                })
                .cloned()
                .collect(),
        }
    }
}

/// Convex hull (monotone chain), counterclockwise.
fn hull(mut pts: Vec<DVec2>) -> Vec<DVec2> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    let mut lower: Vec<DVec2> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<DVec2> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}
