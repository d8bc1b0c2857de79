//! From seven sketched links to a labelled, jointed character (the paper's Figure 4, made
//! robust by [`super::label`]).

use super::fit::{area_and_centre, fit, OrientedBox};
use super::joint::{Joint, Joints};
use super::label::{label, Labelling, Placed, Weights};
use super::link::{Link, LinkRole};
use super::marks::annotation_link;
use doodle_import::{Layer, Sketch, SKELETON_STROKES};
use glam::{DMat2, DVec2};

/// Settings of rig inference.
#[derive(Clone, Debug)]
pub struct RigOptions {
    /// Costs of the template match.
    pub weights: Weights,
    /// A runner-up labelling closer than this (in median link lengths) makes the sketch
    /// ambiguous. Default: 0.05.
    pub ambiguity_margin: f64,
    /// Links whose ends are farther apart than this (in median link lengths) do not meet.
    /// Default: 0.75.
    pub max_joint_gap: f64,
    /// How strongly a joint is held to the midpoint of the ends that meet, against the point
    /// nearest both links' axes (as a weight beside each axis's 1). Default: 0.3.
    pub joint_prior: f64,
    /// Waist position along the torso from the hip. Default: 0.3.
    pub waist_fraction: f64,
    /// Upper-back position along the torso from the hip. Default: 0.7.
    pub upper_back_fraction: f64,
    /// Ball of the foot along the foot from the ankle. Default: 0.65.
    pub ball_fraction: f64,
}

impl Default for RigOptions {
    fn default() -> Self {
        Self {
            weights: Weights::default(),
            ambiguity_margin: 0.05,
            max_joint_gap: 0.75,
            joint_prior: 0.3,
            waist_fraction: 0.3,
            upper_back_fraction: 0.7,
            ball_fraction: 0.65,
        }
    }
}

/// Which way the sketched character faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Facing {
    /// Toe toward canvas +x once the torso is upright.
    Right,
    /// Toe toward canvas −x: mirrored to face forward.
    Left,
}

impl Facing {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Facing::Right => "right",
            Facing::Left => "left",
        }
    }
}

/// The character as the sketch shows it.
#[derive(Clone, Debug)]
pub struct SketchRig {
    /// The seven links in [`LinkRole::ALL`] order.
    pub links: Vec<Link>,
    /// Joint positions in input canvas px.
    pub joints: Joints,
    /// Which way it faces.
    pub facing: Facing,
    /// How the labelling scored.
    pub labelling: Labelling,
    /// What the sketch leaves unclear (the facing, when the foot, knee and elbow disagree; a
    /// mark on the face that a limb crosses), with what to redraw.
    pub doubts: Vec<String>,
    /// Each annotation stroke (input index) and the link it rides on.
    pub marks: Vec<(usize, LinkRole)>,
}

impl SketchRig {
    /// The link annotation stroke `stroke` (input index) rides on, if it was one of the
    /// sketch's marks.
    #[must_use]
    pub fn mark(&self, stroke: usize) -> Option<LinkRole> {
        self.marks.iter().find(|m| m.0 == stroke).map(|m| m.1)
    }

    /// The link of a role.
    #[must_use]
    pub fn link(&self, role: LinkRole) -> &Link {
        &self.links[role as usize]
    }
}

/// Why a skeleton could not be understood.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RigError {
    /// Not seven skeleton strokes.
    #[error("the skeleton needs exactly {SKELETON_STROKES} strokes, one per link (head, torso, upper arm, lower arm, upper leg, lower leg, foot); found {0}")]
    StrokeCount(usize),
    /// A skeleton stroke is a dot.
    #[error(
        "skeleton stroke {stroke} is a dot ({length:.1} px long); draw each link as a line or an outline"
    )]
    Degenerate {
        /// Input index.
        stroke: usize,
        /// Its length.
        length: f64,
    },
    /// Two links that must meet do not.
    #[error(
        "the {child} (stroke {child_stroke}) and the {parent} (stroke {parent_stroke}) do not meet: \
         their ends are {gap:.0} px apart; draw the links so that each touches the next"
    )]
    Disconnected {
        /// The child role.
        child: LinkRole,
        /// Its stroke.
        child_stroke: usize,
        /// The parent role.
        parent: LinkRole,
        /// Its stroke.
        parent_stroke: usize,
        /// The gap in px.
        gap: f64,
    },
    /// Two labellings explain the sketch almost equally well.
    #[error(
        "the skeleton is ambiguous: {choices}; redraw so that each link touches only its \
         neighbours (head and arm at the torso's top, leg at its bottom)"
    )]
    Ambiguous {
        /// The strokes whose labels differ and the two labels of each, as prose.
        choices: String,
    },
}

/// Where two links meet: the point nearest both axes, held towards the midpoint of the ends
/// that meet by `prior`. Axes at a wide angle fix the point; near parallel ones say little
/// along themselves, and there the ends decide. An intersection far from the ends (a fit
/// gone astray) gives way to their midpoint.
fn meet_point(a: &OrientedBox, pa: DVec2, b: &OrientedBox, pb: DVec2, prior: f64) -> DVec2 {
    let mid = (pa + pb) / 2.0;
    // Minimise the squared distances to both axes plus prior times that to the midpoint.
    let (na, nb) = (a.major.perp(), b.major.perp());
    let m = DMat2::from_cols(na * na.x + nb * nb.x, na * na.y + nb * nb.y)
        + DMat2::from_diagonal(DVec2::splat(prior));
    let r = na * na.dot(a.centre) + nb * nb.dot(b.centre) + mid * prior;
    let x = if m.determinant().abs() > 1e-12 { m.inverse() * r } else { mid };
    let reach = 0.35 * a.length().min(b.length()) + pa.distance(pb);
    if x.is_finite() && x.distance(mid) <= reach {
        x
    } else {
        mid
    }
}

/// Infers the sketched character: fits, labels, joints and facing, the link each mark rides on,
/// and the doubts to tell the user (the facing unclear, a mark that reads two ways).
pub fn infer(sketch: &Sketch, opts: &RigOptions) -> Result<SketchRig, RigError> {
    let (links, labelling) = labelled_links(sketch, opts)?;
    let joints = joints_of(&links, opts);
    let (facing, facing_doubt) = facing_of(sketch, &links, &joints);
    let (marks, mark_doubts) = marks_of(sketch, &links, &joints);
    let doubts = facing_doubt.into_iter().chain(mark_doubts).collect();
    Ok(SketchRig { links, joints, facing, labelling, doubts, marks })
}

/// The seven skeleton strokes as links, each with the role the labelling gives it and its
/// ends the way round it runs: refused when there are not seven, when one is too short to
/// read, when two that should meet do not, or when another labelling is nearly as good.
fn labelled_links(sketch: &Sketch, opts: &RigOptions) -> Result<(Vec<Link>, Labelling), RigError> {
    let strokes: Vec<(usize, Vec<DVec2>)> =
        sketch.layer(Layer::Skeleton).map(|(i, s)| (i, s.points().iter().map(|p| p.pos).collect())).collect();
    if strokes.len() != SKELETON_STROKES {
        return Err(RigError::StrokeCount(strokes.len()));
    }
    let boxes: Vec<OrientedBox> = strokes.iter().map(|(_, pts)| fit(pts)).collect();
    let median = {
        let mut l: Vec<f64> = boxes.iter().map(OrientedBox::length).collect();
        l.sort_by(f64::total_cmp);
        l[3]
    };
    for (b, (i, _)) in boxes.iter().zip(&strokes) {
        if b.length() < 0.05 * median.max(1e-9) || b.length() < 1.0 {
            return Err(RigError::Degenerate { stroke: *i, length: b.length() });
        }
    }
    let labelling = label(&boxes, &opts.weights);
    let input = |k: usize| strokes[k].0;
    let (gap, child, parent) = labelling.worst_joint;
    if gap > opts.max_joint_gap {
        let stroke_of = |r: LinkRole| input(labelling.links[r as usize].stroke);
        return Err(RigError::Disconnected {
            child,
            child_stroke: stroke_of(child),
            parent,
            parent_stroke: stroke_of(parent),
            gap: gap * median,
        });
    }
    if let Some((other, cost)) = &labelling.runner_up {
        if cost - labelling.cost < opts.ambiguity_margin {
            let role_of =
                |l: &[Placed; 7], k: usize| LinkRole::ALL[l.iter().position(|p| p.stroke == k).unwrap_or(0)];
            let choices: Vec<String> = (0..7)
                .filter_map(|k| {
                    let (a, b) = (role_of(&labelling.links, k), role_of(other, k));
                    (a != b).then(|| format!("stroke {} could be the {a} or the {b}", input(k)))
                })
                .collect();
            return Err(RigError::Ambiguous { choices: choices.join(", ") });
        }
    }

    let links: Vec<Link> = LinkRole::ALL
        .iter()
        .zip(labelling.links)
        .map(|(&role, placed)| {
            let fit = boxes[placed.stroke].clone();
            let ends = fit.ends();
            Link {
                role,
                stroke: input(placed.stroke),
                proximal: ends[placed.proximal],
                distal: ends[1 - placed.proximal],
                fit,
            }
        })
        .collect();
    Ok((links, labelling))
}

/// The joints where the links meet (each between the ends that meet and the links' axes),
/// the ends of the limbs and the head, and the points along the torso and foot.
fn joints_of(links: &[Link], opts: &RigOptions) -> Joints {
    let l = |r: LinkRole| &links[r as usize];
    let prior = opts.joint_prior;
    let mut j = Joints::default();
    let torso = l(LinkRole::Torso);
    let torso_bottom = torso.proximal;
    j[Joint::Neck] = neck(&l(LinkRole::Head).fit, torso, prior);
    let ua = l(LinkRole::UpperArm);
    j[Joint::Shoulder] =
        meet_point(&ua.fit, ua.proximal, &torso.fit, nearest_on_axis(&torso.fit, ua.proximal), prior);
    let la = l(LinkRole::LowerArm);
    j[Joint::Elbow] = meet_point(&ua.fit, ua.distal, &la.fit, la.proximal, prior);
    j[Joint::Wrist] = la.distal;
    let ul = l(LinkRole::UpperLeg);
    j[Joint::Hip] = meet_point(&ul.fit, ul.proximal, &torso.fit, torso_bottom, prior);
    let ll = l(LinkRole::LowerLeg);
    j[Joint::Knee] = meet_point(&ul.fit, ul.distal, &ll.fit, ll.proximal, prior);
    let foot = l(LinkRole::Foot);
    j[Joint::Ankle] = meet_point(&ll.fit, ll.distal, &foot.fit, foot.proximal, prior);
    j[Joint::Toe] = foot.distal;
    // The head top is across the head from the neck, through the middle of what the outline
    // holds (a nose or an ear moves that little, the outline's box much more).
    let head = &l(LinkRole::Head).fit;
    let middle = area_and_centre(head, 0.0).1;
    let across = middle - j[Joint::Neck];
    j[Joint::HeadTop] = middle + across.normalize_or(head.major) * extent_from(head, middle, across);
    j[Joint::Waist] = j[Joint::Hip].lerp(j[Joint::Neck], opts.waist_fraction);
    j[Joint::UpperBack] = j[Joint::Hip].lerp(j[Joint::Neck], opts.upper_back_fraction);
    j[Joint::Ball] = j[Joint::Ankle].lerp(j[Joint::Toe], opts.ball_fraction);
    j
}

/// Which way the character faces, and a doubt to tell the user when the sketch hardly
/// shows it.
fn facing_of(sketch: &Sketch, links: &[Link], j: &Joints) -> (Facing, Option<String>) {
    let l = |r: LinkRole| &links[r as usize];
    // Facing, by the evidence of the leg, the arm and the face once the torso is turned
    // upright: the toe points forward, a knee bends backwards, an elbow forwards, the eyes
    // and mouth sit on the front of the head. Each counts by how clearly it shows (the sine
    // of its angle, the marks' offset), the foot and the face most.
    let up = (j[Joint::Neck] - j[Joint::Hip]).normalize_or(DVec2::NEG_Y);
    let dir = |a: Joint, b: Joint| (j[b] - j[a]).normalize_or(DVec2::ZERO);
    // The toe forward of the torso's line and of the shin's, alike: seated or kneeling, the
    // shin lies any way and the foot keeps its angle to it; on tiptoe, in line with the shin,
    // only the torso shows it.
    let toe = dir(Joint::Ankle, Joint::Toe);
    let foot = 0.5 * (up.perp_dot(toe) + dir(Joint::Ankle, Joint::Knee).perp_dot(toe));
    let knee = dir(Joint::Hip, Joint::Knee).perp_dot(dir(Joint::Knee, Joint::Ankle));
    let elbow = -dir(Joint::Shoulder, Joint::Elbow).perp_dot(dir(Joint::Elbow, Joint::Wrist));
    // The face: what is drawn inside the head (eyes, a mouth) sits on the side it faces.
    let head_fit = &l(LinkRole::Head).fit;
    let radius = (head_fit.length() / 2.0).max(1e-9);
    let head_axis = (j[Joint::HeadTop] - j[Joint::Neck]).normalize_or(up);
    let mut offsets = Vec::new();
    for (_, s) in sketch.layer(Layer::Annotation) {
        let n = s.points().len().max(1) as f64;
        let c = s.points().iter().map(|p| p.pos).sum::<DVec2>() / n;
        if c.distance(head_fit.centre) < radius {
            let off = c - head_fit.centre;
            offsets.push((off - head_axis * off.dot(head_axis)) / radius);
        }
    }
    let face = if offsets.is_empty() {
        0.0
    } else {
        let mean = offsets.iter().copied().sum::<DVec2>() / offsets.len() as f64;
        up.perp_dot(mean).clamp(-1.0, 1.0)
    };
    let evidence = FOOT_WEIGHT * foot + KNEE_WEIGHT * knee + ELBOW_WEIGHT * elbow + FACE_WEIGHT * face;
    let facing = if evidence >= 0.0 { Facing::Right } else { Facing::Left };
    let side = |x: f64, right: &str, left: &str| {
        if x.abs() < 0.2 {
            "neither way".to_string()
        } else if x > 0.0 {
            right.to_string()
        } else {
            left.to_string()
        }
    };
    let unclear = || {
        format!(
            "the facing is unclear: the foot (stroke {}) points {}, the knee (strokes {} and {}) bends {}; \
             read as facing {}: draw the foot pointing forward from the ankle, or the knee bent",
            l(LinkRole::Foot).stroke,
            side(foot, "right", "left"),
            l(LinkRole::UpperLeg).stroke,
            l(LinkRole::LowerLeg).stroke,
            side(knee, "as facing right", "as facing left"),
            facing.as_str()
        )
    };
    (facing, (evidence.abs() < FACING_DOUBT).then(unclear))
}

/// Each mark's link; a doubt for each mark on the face that a limb held over the face
/// crosses, which reads two ways.
fn marks_of(sketch: &Sketch, links: &[Link], joints: &Joints) -> (Vec<(usize, LinkRole)>, Vec<String>) {
    let (mut marks, mut doubts) = (Vec::new(), Vec::new());
    for (i, s) in sketch.layer(Layer::Annotation) {
        let pts: Vec<DVec2> = s.points().iter().map(|p| p.pos).collect();
        let (on, rival) = annotation_link(&pts, links, joints);
        marks.push((i, on));
        if let Some(other) = rival {
            let (limb, redraw) = if other == LinkRole::Head {
                (on, format!("on the face clear of the {on}"))
            } else if other == LinkRole::LowerArm {
                (other, format!("square across the {other}, through its middle"))
            } else {
                (other, format!("across the {other} where it is off the face"))
            };
            doubts.push(format!(
                "stroke {i} is on the face and the {limb} crosses it: it rides on the {on}; \
                 to have it ride on the {other}, draw it {redraw}"
            ));
        }
    }
    (marks, doubts)
}

/// How much the foot's direction, the knee's bend and the elbow's bend count towards the
/// facing.
const FOOT_WEIGHT: f64 = 1.0;
const KNEE_WEIGHT: f64 = 0.6;
const ELBOW_WEIGHT: f64 = 0.2;
/// How much the side of the head that its marks (eyes, a mouth) sit on counts, per head radius
/// of their mean offset.
const FACE_WEIGHT: f64 = 1.5;

/// Evidence for the facing under which the rig says the facing is unclear.
const FACING_DOUBT: f64 = 0.25;

/// The point of the torso axis nearest `p`, clamped to the torso's box.
fn nearest_on_axis(b: &OrientedBox, p: DVec2) -> DVec2 {
    let s = (p - b.centre).dot(b.major).clamp(-b.half_length, b.half_length);
    b.centre + b.major * s
}

/// Half the extent of the box's samples along `dir` from its centre (the far side).
fn extent_from(b: &OrientedBox, from: DVec2, dir: DVec2) -> f64 {
    let d = dir.normalize_or(b.major);
    b.samples.iter().map(|p| (*p - from).dot(d)).fold(0.0, f64::max)
}

/// The neck: where head and torso meet. A round head has no reliable axis, so the neck is
/// between the torso's top and the nearest point of the head.
fn neck(head: &OrientedBox, torso: &Link, prior: f64) -> DVec2 {
    let top = torso.distal;
    let nearest = head
        .samples
        .iter()
        .copied()
        .min_by(|a, b| a.distance_squared(top).total_cmp(&b.distance_squared(top)))
        .unwrap_or(head.centre);
    if head.roundness() > 0.6 {
        return (top + nearest) / 2.0;
    }
    let [e0, e1] = head.ends();
    let he = if e0.distance(top) < e1.distance(top) { e0 } else { e1 };
    meet_point(head, he, &torso.fit, top, prior)
}
