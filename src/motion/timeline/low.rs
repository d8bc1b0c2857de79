//! The lowest ink and joints of a pose, found quickly.

use crate::rig::Extent;
use glam::DVec2;

/// A point blended between two nodes: per node, its weight, the point relative to the node's
/// rest position and its distance from it.
pub(super) type BlendedPoint = [(usize, f64, DVec2, f64); 2];

/// Ink and joints to find the lowest of in a pose, quickly: a node's hull is looked at only
/// when the node is close enough to the ground for its ink to reach below what is already
/// found (no point is further from its node than the node's reach).
#[derive(Clone, Debug)]
pub(super) struct LowPoints {
    joints: Vec<usize>,
    /// Node, reach (ribbon included), hull points relative to the node's rest position, and
    /// their ribbon's half-width.
    hulls: Vec<(usize, f64, Vec<DVec2>, f64)>,
    /// Blended points, with their ribbon's half-width, by the pair of nodes they blend
    /// between: per pair, each node's furthest reach to them and their widest half-width, so
    /// that a pair whose nodes are all high enough is passed over without a look at each.
    blended: Vec<BlendGroup>,
}

/// Blended points between the same two nodes.
#[derive(Clone, Debug)]
struct BlendGroup {
    /// The two nodes, and for each the furthest of the points from its rest position.
    nodes: [(usize, f64); 2],
    /// The widest half-width of their ribbons.
    width: f64,
    points: Vec<(BlendedPoint, f64)>,
}

impl LowPoints {
    pub(super) fn new(sk: &crate::rig::Skeleton, extent: &Extent, joints: Vec<usize>) -> Self {
        let rest = |n: usize| sk.nodes[n].rest;
        let hulls = extent
            .hulls
            .iter()
            .filter(|(_, h, _)| !h.is_empty())
            .map(|(n, h, r)| {
                let rel: Vec<DVec2> = h.iter().map(|p| *p - rest(*n)).collect();
                let reach = rel.iter().map(|d| d.length()).fold(0.0, f64::max) + r;
                (*n, reach, rel, *r)
            })
            .collect();
        let mut blended: Vec<BlendGroup> = Vec::new();
        for (w, p, r) in &extent.blended {
            let point: BlendedPoint = w.map(|(n, x)| (n, x, *p - rest(n), (*p - rest(n)).length()));
            let pair = [w[0].0, w[1].0];
            let group = match blended.iter().position(|g| g.nodes.map(|(n, _)| n) == pair) {
                Some(g) => &mut blended[g],
                None => {
                    blended.push(BlendGroup {
                        nodes: pair.map(|n| (n, 0.0)),
                        width: 0.0,
                        points: Vec::new(),
                    });
                    blended.last_mut().expect("just pushed")
                }
            };
            for (reach, (_, _, _, d)) in group.nodes.iter_mut().zip(&point) {
                reach.1 = reach.1.max(*d);
            }
            group.width = group.width.max(*r);
            group.points.push((point, *r));
        }
        Self { joints, hulls, blended }
    }

    /// The lowest height among them (the ribbons' edges), given every node's world transform.
    pub(super) fn lowest(&self, world: &[glam::DAffine2]) -> f64 {
        let mut low = self.joints.iter().map(|&i| world[i].translation.y).fold(f64::INFINITY, f64::min);
        for (n, reach, pts, r) in &self.hulls {
            let m = &world[*n];
            if m.translation.y - reach < low {
                for p in pts {
                    low = low.min(m.transform_point2(*p).y - r);
                }
            }
        }
        for g in &self.blended {
            // No point of the pair is lower than its nodes less their furthest reach.
            let bound =
                g.nodes.iter().map(|(n, d)| world[*n].translation.y - d).fold(f64::INFINITY, f64::min)
                    - g.width;
            if bound >= low {
                continue;
            }
            for (w, r) in &g.points {
                let bound =
                    w.iter().map(|(n, _, _, d)| world[*n].translation.y - d).fold(f64::INFINITY, f64::min)
                        - r;
                if bound < low {
                    low = low.min(
                        w.iter().map(|(n, x, p, _)| world[*n].transform_point2(*p).y * x).sum::<f64>() - r,
                    );
                }
            }
        }
        low
    }
}
