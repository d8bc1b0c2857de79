//! The character in its reference pose: all bones vertical (head and torso up, arms and legs
//! down), feet flat and pointing forward, standing on the ground; every sketched link and
//! annotation re-expressed in its bone's frame and skinned to the skeleton; and the mass of
//! each link, so that the centre of mass of any pose is known.

use super::extent::Extent;
use super::fit::area_and_centre;
use super::infer::{Facing, SketchRig};
use super::joint::Joint;
use super::link::bone;
use super::marks::{annotation_link, blend_roles};
use super::skeleton::{Influences, Node, NodeId, Part, Pose, Side, Skeleton};
use super::LinkRole;
use doodle_import::{Color, Layer, Sketch};
use glam::{DAffine2, DVec2};

/// How annotations follow the skeleton.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Binding {
    /// Each annotation moves rigidly with its closest link.
    Rigid,
    /// Each vertex follows its closest bone, blended across joints, so a sleeve that crosses
    /// the elbow bends with it.
    PerVertex,
}

/// Settings for building the character.
#[derive(Clone, Debug)]
pub struct CharacterOptions {
    /// Annotation binding. Default: per-vertex.
    pub binding: Binding,
    /// Half-width of the blend across a joint, as a fraction of the torso length.
    /// Default: 0.08.
    pub blend: f64,
    /// Thinnest a link drawn as a single line counts for its mass, as a fraction of its
    /// length. Default: 0.12.
    pub min_thickness: f64,
    /// Where the head pivots, as a fraction of the head from the neck. Default: 0.1.
    pub head_pivot: f64,
}

impl Default for CharacterOptions {
    fn default() -> Self {
        Self { binding: Binding::PerVertex, blend: 0.08, min_thickness: 0.12, head_pivot: 0.1 }
    }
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

/// A piece of mass riding on one node.
#[derive(Clone, Debug, PartialEq)]
pub struct MassPiece {
    /// The link it belongs to.
    pub role: LinkRole,
    /// Its side.
    pub side: Side,
    /// Node index.
    pub node: usize,
    /// Its centre in the reference pose.
    pub rest: DVec2,
    /// Its mass (area, px²).
    pub mass: f64,
}

/// The rigged character.
#[derive(Clone, Debug)]
pub struct Character {
    /// The skeleton in the reference pose.
    pub skeleton: Skeleton,
    /// Links and annotations, near side first, then the far copies of the limbs.
    pub strokes: Vec<SkinnedStroke>,
    /// Mass pieces of every link, both sides.
    pub masses: Vec<MassPiece>,
    /// How it was sketched.
    pub facing: Facing,
    /// Upper plus lower leg, px.
    pub leg_length: f64,
    /// Hip to neck, px.
    pub torso_length: f64,
    /// Sole to head top in the reference pose, px.
    pub height: f64,
    /// Outline of the ink riding on each node (convex hulls of its vertices), and the
    /// vertices that blend between nodes: enough to find the extremes of any pose quickly.
    pub extent: Extent,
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

/// A bone frame: origin, unit axis, unit normal (the axis turned counterclockwise).
#[derive(Clone, Copy, Debug)]
struct Frame {
    origin: DVec2,
    axis: DVec2,
}

impl Frame {
    fn new(from: DVec2, to: DVec2, fallback: DVec2) -> Self {
        Self { origin: from, axis: (to - from).normalize_or(fallback) }
    }
    fn local(&self, p: DVec2) -> DVec2 {
        let d = p - self.origin;
        DVec2::new(d.dot(self.axis), d.dot(self.axis.perp()))
    }
    fn global(&self, l: DVec2) -> DVec2 {
        self.origin + self.axis * l.x + self.axis.perp() * l.y
    }
}

/// Canvas px (y down) to the sketch's character frame (y up), mirrored for a left-facing
/// sketch. This is the one place the canvas convention is turned into the character's.
#[must_use]
pub fn canvas_to_character(facing: Facing) -> DAffine2 {
    let mx = if facing == Facing::Left { -1.0 } else { 1.0 };
    DAffine2::from_cols_array(&[mx, 0.0, 0.0, -1.0, 0.0, 0.0])
}

/// Builds the character from the inferred rig.
#[must_use]
pub fn build(sketch: &Sketch, rig: &SketchRig, opts: &CharacterOptions) -> Character {
    let to_c = canvas_to_character(rig.facing);
    let jw = rig.joints.map(|p| to_c.transform_point2(p));
    let j = |x: Joint| jw[x];
    let torso_len = j(Joint::Hip).distance(j(Joint::Neck)).max(1e-6);
    let head_len = j(Joint::Neck).distance(j(Joint::HeadTop));
    let ua = j(Joint::Shoulder).distance(j(Joint::Elbow));
    let la = j(Joint::Elbow).distance(j(Joint::Wrist));
    let ul = j(Joint::Hip).distance(j(Joint::Knee));
    let ll = j(Joint::Knee).distance(j(Joint::Ankle));
    let foot = j(Joint::Ankle).distance(j(Joint::Toe));
    let waist_f = j(Joint::Hip).distance(j(Joint::Waist)) / torso_len;
    let back_f = j(Joint::Hip).distance(j(Joint::UpperBack)) / torso_len;
    let ball_f = if foot > 0.0 { j(Joint::Ankle).distance(j(Joint::Ball)) / foot } else { 0.65 };

    // Sketch frames and reference frames per link (hip at the origin for now).
    let sketch_frame = |role: LinkRole| -> Frame {
        let (a, b) = bone(role);
        let fallback = match role {
            LinkRole::Head | LinkRole::Torso => DVec2::Y,
            LinkRole::Foot => DVec2::X,
            _ => DVec2::NEG_Y,
        };
        Frame::new(j(a), j(b), fallback)
    };
    let torso_frame = sketch_frame(LinkRole::Torso);
    let shoulder_local = torso_frame.local(j(Joint::Shoulder));
    let up = DVec2::Y;
    let down = DVec2::NEG_Y;
    let ref_torso = Frame { origin: DVec2::ZERO, axis: up };
    let shoulder = ref_torso.global(shoulder_local);
    let neck = up * torso_len;
    let elbow = shoulder + down * ua;
    let wrist = elbow + down * la;
    let knee = down * ul;
    let ankle = knee + down * ll;
    let toe = ankle + DVec2::X * foot;
    let ref_frame = |role: LinkRole| -> Frame {
        match role {
            LinkRole::Head => Frame { origin: neck, axis: up },
            LinkRole::Torso => ref_torso,
            LinkRole::UpperArm => Frame { origin: shoulder, axis: down },
            LinkRole::LowerArm => Frame { origin: elbow, axis: down },
            LinkRole::UpperLeg => Frame { origin: DVec2::ZERO, axis: down },
            LinkRole::LowerLeg => Frame { origin: knee, axis: down },
            LinkRole::Foot => Frame { origin: ankle, axis: DVec2::X },
        }
    };
    let to_ref = |role: LinkRole, p: DVec2| ref_frame(role).global(sketch_frame(role).local(p));

    // Skeleton nodes, hip at the origin; lifted onto the ground below.
    let mut nodes: Vec<Node> = Vec::with_capacity(22);
    let add = |id: NodeId, parent: Option<NodeId>, rest: DVec2, nodes: &mut Vec<Node>| {
        let parent = parent.map(|p| nodes.iter().position(|n| n.id == p).expect("parents come first"));
        nodes.push(Node { id, parent, rest });
    };
    use Part::*;
    let t = NodeId::trunk;
    add(t(Hips), None, DVec2::ZERO, &mut nodes);
    add(t(Spine), Some(t(Hips)), up * waist_f * torso_len, &mut nodes);
    add(t(Chest), Some(t(Spine)), up * back_f * torso_len, &mut nodes);
    add(t(Neck), Some(t(Chest)), neck, &mut nodes);
    add(t(Head), Some(t(Neck)), neck + up * opts.head_pivot * head_len, &mut nodes);
    add(t(HeadEnd), Some(t(Head)), neck + up * head_len, &mut nodes);
    for side in [Side::Near, Side::Far] {
        let l = |p| NodeId::limb(p, side);
        add(l(UpperArm), Some(t(Chest)), shoulder, &mut nodes);
        add(l(LowerArm), Some(l(UpperArm)), elbow, &mut nodes);
        add(l(Hand), Some(l(LowerArm)), wrist, &mut nodes);
        add(l(UpperLeg), Some(t(Hips)), DVec2::ZERO, &mut nodes);
        add(l(LowerLeg), Some(l(UpperLeg)), knee, &mut nodes);
        add(l(Foot), Some(l(LowerLeg)), ankle, &mut nodes);
        add(l(Toes), Some(l(Foot)), ankle + DVec2::X * ball_f * foot, &mut nodes);
        add(l(ToesEnd), Some(l(Toes)), toe, &mut nodes);
    }
    let mut skeleton = Skeleton { nodes };
    let idx = |s: &Skeleton, id: NodeId| s.index(id);
    let blend = opts.blend * torso_len;

    // Which nodes a link's vertices ride on, by their reference position.
    let link_weights = |s: &Skeleton, role: LinkRole, side: Side, p: DVec2| -> Influences {
        let n = |part| idx(s, NodeId::limb(part, side));
        let between = |lo: usize, hi: usize, split: f64, x: f64| -> Influences {
            let w = ((x - split) / (2.0 * blend) + 0.5).clamp(0.0, 1.0);
            [(lo, 1.0 - w), (hi, w)]
        };
        match role {
            LinkRole::Head => [(idx(s, t(Head)), 1.0), (0, 0.0)],
            LinkRole::Torso => {
                let (h, sp, c) = (idx(s, t(Hips)), idx(s, t(Spine)), idx(s, t(Chest)));
                let (yw, yb) = (waist_f * torso_len, back_f * torso_len);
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
                let [(shin, a), (foot, b)] = between(n(LowerLeg), n(Foot), ankle.y + 0.5 * blend, p.y);
                [(shin, b), (foot, a)]
            }
            LinkRole::Foot => between(n(Foot), n(Toes), ankle.x + ball_f * foot, p.x),
        }
    };

    let mut strokes = Vec::new();
    let limb = |r: LinkRole| {
        matches!(
            r,
            LinkRole::UpperArm
                | LinkRole::LowerArm
                | LinkRole::UpperLeg
                | LinkRole::LowerLeg
                | LinkRole::Foot
        )
    };
    for link in &rig.links {
        let s = &sketch.strokes()[link.stroke];
        let rest: Vec<DVec2> =
            s.points().iter().map(|p| to_ref(link.role, to_c.transform_point2(p.pos))).collect();
        let weights = rest.iter().map(|&p| link_weights(&skeleton, link.role, Side::Near, p)).collect();
        strokes.push(SkinnedStroke {
            stroke: link.stroke,
            kind: StrokeKind::Link(link.role),
            side: Side::Near,
            rest,
            weights,
            color: s.color,
            width: s.width,
            closed: s.closed,
            filled: s.filled,
        });
    }
    // Annotations: rigid ones ride on their closest link; per-vertex ones follow the link
    // each vertex is closest to, blended over `blend` px of the stroke where that changes.
    for (i, s) in sketch.layer(Layer::Annotation) {
        let pts: Vec<DVec2> = s.points().iter().map(|p| p.pos).collect();
        let closest = rig.mark(i).unwrap_or_else(|| annotation_link(&pts, &rig.links, &rig.joints).0);
        let roles: Vec<(LinkRole, LinkRole, f64)> = match opts.binding {
            Binding::Rigid => vec![(closest, closest, 0.0); pts.len()],
            Binding::PerVertex => blend_roles(&pts, &rig.links, blend),
        };
        let (rest, mut weights): (Vec<DVec2>, Vec<Influences>) = pts
            .iter()
            .zip(&roles)
            .map(|(&p, &(a, b, wb))| {
                let pc = to_c.transform_point2(p);
                let (ra, rb) = (to_ref(a, pc), to_ref(b, pc));
                let r = ra.lerp(rb, wb);
                // Ride as the link ink there does (the bottom of a shin blends into the foot),
                // blended between the two links where the stroke passes from one to the other.
                let wa = link_weights(&skeleton, a, Side::Near, r);
                let wbs = link_weights(&skeleton, b, Side::Near, r);
                (
                    r,
                    strongest_two(
                        wa.iter()
                            .map(|&(n, x)| (n, x * (1.0 - wb)))
                            .chain(wbs.iter().map(|&(n, x)| (n, x * wb))),
                    ),
                )
            })
            .unzip();
        if opts.binding == Binding::Rigid {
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
        strokes.push(SkinnedStroke {
            stroke: i,
            kind: StrokeKind::Annotation(closest),
            side: Side::Near,
            rest,
            weights,
            color: s.color,
            width: s.width,
            closed: s.closed,
            filled: s.filled,
        });
    }

    // Stand on the ground: the lowest rest ink at y = 0, the ribbon's edge, not its centre.
    let lowest = strokes
        .iter()
        .flat_map(|s| s.rest.iter().map(|p| p.y - s.width / 2.0))
        .fold(ankle.y, f64::min)
        .min(toe.y);
    let lift = DVec2::new(0.0, -lowest);
    for n in &mut skeleton.nodes {
        n.rest += lift;
    }
    for s in &mut strokes {
        for p in &mut s.rest {
            *p += lift;
        }
    }

    // The far side: copies of the limbs and of what rides only on them.
    let far_of = |s: &Skeleton, n: usize| -> usize {
        let id = s.nodes[n].id;
        match id.side {
            Some(Side::Near) => idx(s, NodeId::limb(id.part, Side::Far)),
            _ => n,
        }
    };
    let far: Vec<SkinnedStroke> = strokes
        .iter()
        .filter(|s| {
            let on_limb = s
                .weights
                .iter()
                .all(|w| w.iter().all(|&(n, x)| x == 0.0 || skeleton.nodes[n].id.side.is_some()));
            match s.kind {
                StrokeKind::Link(r) => limb(r),
                StrokeKind::Annotation(_) => on_limb,
            }
        })
        .map(|s| SkinnedStroke {
            side: Side::Far,
            weights: s.weights.iter().map(|w| w.map(|(n, x)| (far_of(&skeleton, n), x))).collect(),
            ..s.clone()
        })
        .collect();
    strokes.extend(far);

    // Masses: per link from its outline's area, split over the nodes it rides on.
    let mut masses = Vec::new();
    for link in &rig.links {
        // Area and centroid of the box the rig already fitted, in canvas px; the mirror to the
        // character frame keeps the area and moves the centroid with it.
        let (area, centre) = area_and_centre(&link.fit, opts.min_thickness);
        let centre = to_c.transform_point2(centre);
        let c = to_ref(link.role, centre) + lift;
        let sides: &[Side] = if limb(link.role) { &[Side::Near, Side::Far] } else { &[Side::Near] };
        for &side in sides {
            let pieces: Vec<(usize, DVec2, f64)> = match link.role {
                LinkRole::Torso => {
                    // Along the torso in three pieces by length, keeping the centroid's offset.
                    let off = c.x;
                    let cuts = [0.0, waist_f, back_f, 1.0];
                    let nodes = [t(Hips), t(Spine), t(Chest)];
                    (0..3)
                        .map(|k| {
                            let mid = (cuts[k] + cuts[k + 1]) / 2.0 * torso_len;
                            (idx(&skeleton, nodes[k]), DVec2::new(off, mid) + lift, cuts[k + 1] - cuts[k])
                        })
                        .collect()
                }
                _ => {
                    let w = link_weights(&skeleton, link.role, side, c - lift);
                    w.iter().filter(|x| x.1 > 0.0).map(|&(n, x)| (n, c, x)).collect()
                }
            };
            for (node, rest, share) in pieces {
                masses.push(MassPiece { role: link.role, side, node, rest, mass: area * share });
            }
        }
    }
    let head_top = skeleton.nodes[idx(&skeleton, t(HeadEnd))].rest.y;
    let highest = strokes.iter().flat_map(|s| s.rest.iter().map(|p| p.y)).fold(head_top, f64::max);
    let extent = Extent::of(
        strokes.iter().flat_map(|s| s.rest.iter().zip(&s.weights).map(move |(p, w)| (*w, *p, s.width / 2.0))),
    );
    Character {
        skeleton,
        strokes,
        masses,
        facing: rig.facing,
        leg_length: ul + ll,
        torso_length: torso_len,
        height: highest,
        extent,
    }
}

impl Character {
    /// Total mass.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.masses.iter().map(|m| m.mass).sum()
    }

    /// The centre of mass in a pose.
    #[must_use]
    pub fn centre_of_mass(&self, pose: &Pose) -> DVec2 {
        self.centre_of_mass_in(&self.skeleton.world(pose))
    }

    /// The centre of mass with every node's world transform `world` (from
    /// [`Skeleton::world`]) already at hand.
    #[must_use]
    pub fn centre_of_mass_in(&self, world: &[DAffine2]) -> DVec2 {
        let total = self.mass().max(1e-12);
        let rest = |n: usize| self.skeleton.nodes[n].rest;
        self.masses
            .iter()
            .map(|m| world[m.node].transform_point2(m.rest - rest(m.node)) * m.mass)
            .sum::<DVec2>()
            / total
    }

    /// The lowest and highest corners of the posed ink, exact (extremes of an affine image of
    /// a point set lie on its hull), without skinning every vertex.
    #[must_use]
    pub fn bounds(&self, pose: &Pose) -> (DVec2, DVec2) {
        self.extent.bounds(&self.skeleton.skinning(pose))
    }

    /// Every stroke's vertices in a pose (linear blend skinning).
    #[must_use]
    pub fn posed_strokes(&self, pose: &Pose) -> Vec<Vec<DVec2>> {
        let skin = self.skeleton.skinning(pose);
        self.strokes
            .iter()
            .map(|s| {
                s.rest
                    .iter()
                    .zip(&s.weights)
                    .map(|(&p, w)| w.iter().map(|&(n, x)| skin[n].transform_point2(p) * x).sum())
                    .collect()
            })
            .collect()
    }
}
