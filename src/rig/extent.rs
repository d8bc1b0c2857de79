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
    /// For each hull, a disk that holds it (centre, radius), in its node's rest frame.
    discs: Vec<(DVec2, f64)>,
    /// The blended vertices by the two nodes they ride on: the nodes, a disk that holds the
    /// group's rest places, and the vertices' places in `blended`.
    groups: Vec<Group>,
}

/// Blended vertices between the same two nodes, for [`Extent::grow`].
#[derive(Clone, Debug, Default)]
struct Group {
    nodes: [usize; 2],
    centre: DVec2,
    radius: f64,
    members: Vec<usize>,
}

/// The blended vertices grouped by the two nodes they ride on (a vertex whose second weight
/// is nothing rides on its first twice).
fn groups(blended: &[(Influences, DVec2, f64)]) -> Vec<Group> {
    let mut by: BTreeMap<[usize; 2], Vec<usize>> = BTreeMap::new();
    for (k, (w, _, _)) in blended.iter().enumerate() {
        by.entry([w[0].0, w[1].0]).or_default().push(k);
    }
    by.into_iter()
        .map(|(nodes, members)| {
            let (centre, radius) = disc(&members.iter().map(|&k| blended[k].1).collect::<Vec<_>>());
            let widest = members.iter().map(|&k| blended[k].2).fold(0.0, f64::max);
            Group { nodes, centre, radius: radius + widest, members }
        })
        .collect()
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
        let hulls: Vec<(usize, Vec<DVec2>, f64)> =
            per.into_iter().map(|((i, r), v)| (i, hull(v), f64::from_bits(r))).collect();
        let discs = hulls.iter().map(|(_, h, _)| disc(h)).collect();
        let groups = groups(&blended);
        Extent { hulls, blended, discs, groups }
    }

    /// The lowest and highest corners under the skinning matrices `skin`.
    #[must_use]
    pub fn bounds(&self, skin: &[DAffine2]) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        self.grow(skin, &mut lo, &mut hi);
        (lo, hi)
    }

    /// `lo` and `hi` grown to take in the ink under the skinning matrices `skin` (rigid, as
    /// the skeleton's are): the corners of [`Extent::bounds`] and of theirs together, exactly.
    /// A hull whose disk lies inside them already cannot grow them and is passed over.
    pub fn grow(&self, skin: &[DAffine2], lo: &mut DVec2, hi: &mut DVec2) {
        for ((n, h, r), (centre, radius)) in self.hulls.iter().zip(&self.discs) {
            let c = skin[*n].transform_point2(*centre);
            // Past the disk by more than the transform's rounding can move a point.
            let reach = radius + r + 1e-6 * (1.0 + c.abs().max_element());
            if c.x - reach > lo.x && c.x + reach < hi.x && c.y - reach > lo.y && c.y + reach < hi.y {
                continue;
            }
            for p in h {
                let q = skin[*n].transform_point2(*p);
                *lo = lo.min(q - *r);
                *hi = hi.max(q + *r);
            }
        }
        // A blended vertex is a weighted mean of two rigid images of its rest place, so it
        // lies within the group's radius of the segment between the images of its centre.
        for g in &self.groups {
            let (a, b) =
                (skin[g.nodes[0]].transform_point2(g.centre), skin[g.nodes[1]].transform_point2(g.centre));
            let reach = g.radius + 1e-6 * (1.0 + a.abs().max(b.abs()).max_element());
            let (low, high) = (a.min(b) - reach, a.max(b) + reach);
            if low.x > lo.x && high.x < hi.x && low.y > lo.y && high.y < hi.y {
                continue;
            }
            for &k in &g.members {
                let (w, p, r) = &self.blended[k];
                let q: DVec2 = w.iter().map(|&(n, x)| skin[n].transform_point2(*p) * x).sum();
                *lo = lo.min(q - *r);
                *hi = hi.max(q + *r);
            }
        }
    }

    /// The ink that rides mostly on other nodes than `nodes` (blended ink with at most half
    /// its weight on them).
    #[must_use]
    pub fn without(&self, nodes: &[usize]) -> Extent {
        let kept = |(n, _, _): &&(usize, Vec<DVec2>, f64)| !nodes.contains(n);
        let blended: Vec<(Influences, DVec2, f64)> = self
            .blended
            .iter()
            .filter(|(w, _, _)| {
                w.iter().filter(|(n, _)| nodes.contains(n)).map(|(_, x)| *x).sum::<f64>() <= 0.5
            })
            .cloned()
            .collect();
        Extent {
            hulls: self.hulls.iter().filter(kept).cloned().collect(),
            blended: blended.clone(),
            discs: self.hulls.iter().zip(&self.discs).filter(|(h, _)| kept(h)).map(|(_, d)| *d).collect(),
            groups: groups(&blended),
        }
    }
}

/// A disk that holds `points`: about the middle of their box, out to the furthest.
fn disc(points: &[DVec2]) -> (DVec2, f64) {
    let lo = points.iter().fold(DVec2::splat(f64::INFINITY), |a, p| a.min(*p));
    let hi = points.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, p| a.max(*p));
    let centre = if points.is_empty() { DVec2::ZERO } else { (lo + hi) / 2.0 };
    (centre, points.iter().map(|p| p.distance(centre)).fold(0.0, f64::max))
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
