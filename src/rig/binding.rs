//! How the sketch's ink rides on the skeleton: each link's stroke on its bones, each
//! annotation on the link it was read to ride on (or, vertex by vertex, on the links it passes
//! over, blended across the joints), and the far side's copies of the limbs.

use super::infer::SketchRig;
use super::link::LinkRole;
use super::marks::{annotation_link, blend_roles};
use super::reference::Reference;
use super::skeleton::{Influences, NodeId, Part, Side, Skeleton};
use doodle_import::{Color, Layer, Sketch, Stroke};
use glam::DVec2;

/// How annotations follow the skeleton.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    /// Each annotation moves rigidly with its closest link.
    Rigid,
    /// Each vertex follows its closest bone, blended across joints, so a sleeve that crosses
    /// the elbow bends with it.
    PerVertex,
}

/// What a skinned stroke is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrokeKind {
    /// A sketched link.
    Link(LinkRole),
    /// An annotation, with the link it is closest to.
    Annotation(LinkRole),
}

/// A stroke bound to the skeleton.
#[derive(Clone, Debug)]
pub struct SkinnedStroke {
    /// Input index in the sketch.
    pub stroke: usize,
    /// Link or annotation.
    pub kind: StrokeKind,
    /// Near (drawn) or far (duplicated) side.
    pub side: Side,
    /// Vertex positions in the reference pose, character frame.
    pub rest: Vec<DVec2>,
    /// Per vertex skinning influences.
    pub weights: Vec<Influences>,
    /// Ink colour.
    pub color: Color,
    /// Pen width, px.
    pub width: f64,
    /// Closed outline.
    pub closed: bool,
    /// Filled shape.
    pub filled: bool,
}

/// Whether a link is one of a limb's, which the far side copies.
pub(super) fn limb(r: LinkRole) -> bool {
    matches!(
        r,
        LinkRole::UpperArm | LinkRole::LowerArm | LinkRole::UpperLeg | LinkRole::LowerLeg | LinkRole::Foot
    )
}

/// Which nodes a point of link `role` on `side` rides on, by its place `p` in the reference
/// pose (hips at the origin), blended over `blend` px either side of a joint.
pub(super) fn link_weights(
    r: &Reference,
    s: &Skeleton,
    blend: f64,
    role: LinkRole,
    side: Side,
    p: DVec2,
) -> Influences {
    use Part::*;
    let idx = |id: NodeId| s.index(id);
    let t = NodeId::trunk;
    let n = |part| idx(NodeId::limb(part, side));
    let between = |lo: usize, hi: usize, split: f64, x: f64| -> Influences {
        let w = ((x - split) / (2.0 * blend) + 0.5).clamp(0.0, 1.0);
        [(lo, 1.0 - w), (hi, w)]
    };
    match role {
        LinkRole::Head => [(idx(t(Head)), 1.0), (0, 0.0)],
        LinkRole::Torso => {
            let (h, sp, c) = (idx(t(Hips)), idx(t(Spine)), idx(t(Chest)));
            let (yw, yb) = (r.waist_f * r.torso_len, r.back_f * r.torso_len);
            if p.y < (yw + yb) / 2.0 {
                between(h, sp, yw, p.y)
            } else {
                between(sp, c, yb, p.y)
            }
        }
        LinkRole::UpperArm => [(n(UpperArm), 1.0), (0, 0.0)],
        LinkRole::LowerArm => [(n(LowerArm), 1.0), (0, 0.0)],
        LinkRole::UpperLeg => [(n(UpperLeg), 1.0), (0, 0.0)],
        // The bottom of the shin, drawn over the foot, bends with the ankle like skin
        // instead of cutting into the ground when the shin leans over a planted foot.
        LinkRole::LowerLeg => {
            let [(shin, a), (foot, b)] = between(n(LowerLeg), n(Foot), r.ankle.y + 0.5 * blend, p.y);
            [(shin, b), (foot, a)]
        }
        LinkRole::Foot => between(n(Foot), n(Toes), r.ankle.x + r.ball_f * r.foot, p.x),
    }
}

/// The two nodes with the most weight among `pairs` (a node may come more than once),
/// normalized to sum to one.
fn strongest_two(pairs: impl Iterator<Item = (usize, f64)>) -> Influences {
    let mut sums: Vec<(usize, f64)> = Vec::with_capacity(4);
    for (n, x) in pairs.filter(|p| p.1 > 0.0) {
        match sums.iter_mut().find(|s| s.0 == n) {
            Some(s) => s.1 += x,
            None => sums.push((n, x)),
        }
    }
    sums.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    match sums.as_slice() {
        [] => [(0, 1.0), (0, 0.0)],
        [(n, _)] => [(*n, 1.0), (0, 0.0)],
        [(a, x), (b, y), ..] => [(*a, x / (x + y)), (*b, y / (x + y))],
    }
}

/// The drawn ink, bound: the links' strokes in the rig's link order (the near side's, then
/// the far side's drawn limbs), then the annotations in the sketch's order, then the figure's
/// ink that no link holds. Rigid annotations ride on their closest link; per-vertex ones
/// follow the link each vertex is closest to, blended over `blend` px of the stroke where that
/// changes.
pub(super) fn bind(
    sketch: &Sketch,
    rig: &SketchRig,
    r: &Reference,
    skeleton: &Skeleton,
    binding: Binding,
    blend: f64,
) -> Vec<SkinnedStroke> {
    let weights_of = |role: LinkRole, side: Side, p: DVec2| link_weights(r, skeleton, blend, role, side, p);
    let mut strokes = Vec::new();
    for link in rig.links.iter().chain(&rig.far).filter(|l| !l.made) {
        let s = &sketch.strokes()[link.stroke];
        let rest: Vec<DVec2> =
            link.ink.iter().map(|&p| r.to_ref(link.role, link.side, r.to_c.transform_point2(p))).collect();
        let weights = rest.iter().map(|&p| weights_of(link.role, link.side, p)).collect();
        let mut bound = near(link.stroke, s, StrokeKind::Link(link.role), rest, weights);
        bound.side = link.side;
        if link.ink.len() != s.points().len() {
            // A piece of a stroke is an open line, whatever the whole was.
            (bound.closed, bound.filled) = (false, false);
        }
        strokes.push(bound);
    }
    let all = rig.all_links();
    let marks =
        sketch.layer(Layer::Annotation).map(|(i, s)| (i, s, s.points().iter().map(|p| p.pos).collect()));
    let loose = rig.loose.iter().map(|l| (l.stroke, &sketch.strokes()[l.stroke], l.ink.clone()));
    for (i, s, pts) in marks.chain(loose) {
        let pts: Vec<DVec2> = pts;
        let closest = rig.mark(i).unwrap_or_else(|| annotation_link(&pts, &all, &rig.joints).0);
        let roles: Vec<(usize, usize, f64)> = match binding {
            Binding::Rigid => vec![(closest, closest, 0.0); pts.len()],
            Binding::PerVertex => blend_roles(&pts, &all, closest, blend),
        };
        let (rest, mut weights): (Vec<DVec2>, Vec<Influences>) = pts
            .iter()
            .zip(&roles)
            .map(|(&p, &(a, b, wb))| {
                let (la, lb) = (&all[a], &all[b]);
                let pc = r.to_c.transform_point2(p);
                let (ra, rb) = (r.to_ref(la.role, la.side, pc), r.to_ref(lb.role, lb.side, pc));
                let at = ra.lerp(rb, wb);
                // Ride as the link ink there does (the bottom of a shin blends into the foot),
                // blended between the two links where the stroke passes from one to the other.
                let (wa, wbs) = (weights_of(la.role, la.side, at), weights_of(lb.role, lb.side, at));
                (
                    at,
                    strongest_two(
                        wa.iter()
                            .map(|&(n, x)| (n, x * (1.0 - wb)))
                            .chain(wbs.iter().map(|&(n, x)| (n, x * wb))),
                    ),
                )
            })
            .unzip();
        if binding == Binding::Rigid {
            // One node for the whole stroke: the one most of its vertices ride on.
            let mut counts = vec![0.0; skeleton.nodes.len()];
            for w in &weights {
                for &(n, x) in w {
                    counts[n] += x;
                }
            }
            let top = (0..counts.len()).max_by(|&a, &b| counts[a].total_cmp(&counts[b])).unwrap_or(0);
            weights = vec![[(top, 1.0), (0, 0.0)]; rest.len()];
        }
        let whole = pts.len() == s.points().len();
        let mut bound = near(i, s, StrokeKind::Annotation(all[closest].role), rest, weights);
        bound.side = all[closest].side;
        if !whole {
            (bound.closed, bound.filled) = (false, false);
        }
        strokes.push(bound);
    }
    strokes
}

/// Sketch stroke `index` (`s`) bound on the near side, with its ink's look.
fn near(
    index: usize,
    s: &Stroke,
    kind: StrokeKind,
    rest: Vec<DVec2>,
    weights: Vec<Influences>,
) -> SkinnedStroke {
    SkinnedStroke {
        stroke: index,
        kind,
        side: Side::Near,
        rest,
        weights,
        color: s.color,
        width: s.width,
        closed: s.closed,
        filled: s.filled,
    }
}

/// The far side: copies of the limbs' strokes and of the annotations that ride only on limbs,
/// on the far side's nodes; a limb whose far side is drawn (`far_arm`, `far_leg`) has its own
/// ink there and is not copied.
pub(super) fn far_side(
    skeleton: &Skeleton,
    strokes: &[SkinnedStroke],
    far_arm: bool,
    far_leg: bool,
) -> Vec<SkinnedStroke> {
    let far_of = |n: usize| -> usize {
        let id = skeleton.nodes[n].id;
        match id.side {
            Some(Side::Near) => skeleton.index(NodeId::limb(id.part, Side::Far)),
            _ => n,
        }
    };
    let is_arm = |p: Part| matches!(p, Part::UpperArm | Part::LowerArm | Part::Hand);
    let copied = |n: usize| {
        let id = skeleton.nodes[n].id;
        let drawn_far = if is_arm(id.part) { far_arm } else { far_leg };
        id.side == Some(Side::Near) && !drawn_far
    };
    strokes
        .iter()
        .filter(|s| {
            let on_limb = s.weights.iter().all(|w| w.iter().all(|&(n, x)| x == 0.0 || copied(n)));
            match s.kind {
                StrokeKind::Link(r) => {
                    let arm = matches!(r, LinkRole::UpperArm | LinkRole::LowerArm);
                    limb(r) && s.side == Side::Near && !(if arm { far_arm } else { far_leg })
                }
                StrokeKind::Annotation(_) => on_limb,
            }
        })
        .map(|s| SkinnedStroke {
            side: Side::Far,
            weights: s.weights.iter().map(|w| w.map(|(n, x)| (far_of(n), x))).collect(),
            ..s.clone()
        })
        .collect()
}
