//! From seven sketched links to a labelled, jointed character (the paper's Figure 4, made
//! robust by [`super::label`]).

use super::fit::{area_and_centre, fit, OrientedBox};
use super::joint::{Joint, Joints};
use super::label::{label, Labelling, Placed, Weights};
use super::limbs::{made_foot, Loose};
use super::link::{Link, LinkRole};
use super::marks::annotation_link;
use super::skeleton::Side;
use super::{limbs, pieces, topology};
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

/// How the figure is drawn: from the side (the paper's sketches), or from the front (arms and
/// legs spread either side of the torso), which moves in the drawing's plane as a paper
/// cut-out seen from its side does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// Seen from the side.
    Side,
    /// Seen from the front.
    Front,
}

impl View {
    /// The contract's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            View::Side => "side",
            View::Front => "front",
        }
    }
}

/// The character as the sketch shows it.
#[derive(Clone, Debug)]
pub struct SketchRig {
    /// The near side's seven links in [`LinkRole::ALL`] order (a foot the sketch leaves out
    /// is made).
    pub links: Vec<Link>,
    /// The far side's drawn limb links, where a second arm or leg is drawn; a limb drawn once
    /// is copied to the far side.
    pub far: Vec<Link>,
    /// Joint positions in input canvas px.
    pub joints: Joints,
    /// The far side's joints: its drawn limbs' own, the near side's elsewhere.
    pub far_joints: Joints,
    /// Ink of the figure's strokes that no link holds, bound where it lies.
    pub loose: Vec<Loose>,
    /// Which way it faces.
    pub facing: Facing,
    /// Side or front view.
    pub view: View,
    /// How the seven-stroke labelling scored, when the sketch is the paper's seven links.
    pub labelling: Option<Labelling>,
    /// What the sketch leaves unclear (the facing, when the foot, knee and elbow disagree; a
    /// mark on the face that a limb crosses), with what to redraw.
    pub doubts: Vec<String>,
    /// Each annotation stroke (input index) and the link it rides on (an index into
    /// [`SketchRig::all_links`]).
    pub marks: Vec<(usize, usize)>,
}

impl SketchRig {
    /// The link annotation stroke `stroke` (input index) rides on, if it was one of the
    /// sketch's marks: an index into [`SketchRig::all_links`].
    #[must_use]
    pub fn mark(&self, stroke: usize) -> Option<usize> {
        self.marks.iter().find(|m| m.0 == stroke).map(|m| m.1)
    }

    /// The near side's link of a role.
    #[must_use]
    pub fn link(&self, role: LinkRole) -> &Link {
        &self.links[role as usize]
    }

    /// Every link, the near side's seven first, then the far side's drawn ones.
    #[must_use]
    pub fn all_links(&self) -> Vec<Link> {
        self.links.iter().chain(&self.far).cloned().collect()
    }

    /// Whether the far side's arm (`arm`) or leg (else) is drawn.
    #[must_use]
    pub fn far_drawn(&self, arm: bool) -> bool {
        self.far.iter().any(|l| matches!(l.role, LinkRole::UpperArm | LinkRole::LowerArm) == arm)
    }

    /// The joints of a side.
    #[must_use]
    pub fn joints_of(&self, side: Side) -> &Joints {
        match side {
            Side::Near => &self.joints,
            Side::Far => &self.far_joints,
        }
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
    /// The strokes are not a figure: what was found, and what a figure needs.
    #[error("the skeleton is not a stick figure: found {found}; a figure needs {needs}")]
    NotAFigure {
        /// What the strokes were read as, naming them.
        found: String,
        /// What is missing.
        needs: String,
        /// The strokes it names.
        strokes: Vec<usize>,
        /// Whether a head and a torso touching it were found.
        torso: bool,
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

impl RigError {
    /// The strokes the error names (input indices), for a front end to mark.
    #[must_use]
    pub fn strokes(&self) -> Vec<usize> {
        match self {
            RigError::Degenerate { stroke, .. } => vec![*stroke],
            RigError::Disconnected { child_stroke, parent_stroke, .. } => vec![*child_stroke, *parent_stroke],
            RigError::NotAFigure { strokes, .. } => strokes.clone(),
            RigError::StrokeCount(_) | RigError::Ambiguous { .. } => Vec::new(),
        }
    }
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
///
/// Seven skeleton strokes that read as the paper's seven links (one stroke a link) are read
/// that way; any other figure is cut into pieces and read from their graph
/// ([`super::pieces`], [`super::topology`]).
pub fn infer(sketch: &Sketch, opts: &RigOptions) -> Result<SketchRig, RigError> {
    let strokes: Vec<(usize, Vec<DVec2>)> =
        sketch.layer(Layer::Skeleton).map(|(i, s)| (i, s.points().iter().map(|p| p.pos).collect())).collect();
    let seven = (strokes.len() == SKELETON_STROKES).then(|| labelled_links(&strokes, opts));
    let mut rivals = Vec::new();
    let (links, far, loose, unused, labelling) = match seven {
        // Seven strokes the paper's way reads only unclearly (seven strokes drawn any way: a
        // torso run on into a leg, two arms, the feet apart) that the pieces read cheaply with
        // every stroke in the figure: as pieces.
        Some(Ok((links, labelling))) => {
            let pieces = (!clear(&labelling))
                .then(|| pieced(&strokes).ok())
                .flatten()
                .filter(|l| l.unused.is_empty() && l.cost <= PIECES_CLEAR_COST);
            match pieces {
                Some(l) => {
                    rivals = l.rivals;
                    (l.near, l.far, l.loose, l.unused, None)
                }
                None => (links, Vec::new(), Vec::new(), Vec::new(), Some(labelling)),
            }
        }
        // Seven strokes that do not read the paper's way: as pieces, where those use them all,
        // settle what the paper's way found ambiguous, or find a figure with two sides (no
        // figure of the paper's seven links, whose error then says which do not meet).
        Some(Err(e)) => match pieced(&strokes) {
            Ok(l) if l.unused.is_empty() || matches!(e, RigError::Ambiguous { .. }) || !l.far.is_empty() => {
                rivals = l.rivals;
                (l.near, l.far, l.loose, l.unused, None)
            }
            Ok(_) => return Err(e),
            // What has no head and torso is better told so than that two of its links do not
            // meet (a face of seven strokes).
            Err(p @ RigError::NotAFigure { torso: false, .. }) => return Err(p),
            Err(_) => return Err(e),
        },
        None => {
            let l = pieced(&strokes)?;
            rivals = l.rivals;
            (l.near, l.far, l.loose, l.unused, None)
        }
    };
    let mut rig = finish(sketch, links, far, loose, labelling, opts)?;
    if !rivals.is_empty() {
        let what = |p: &str| if p == "nothing" { "no part".to_string() } else { format!("the {p}") };
        let each: Vec<String> = rivals
            .iter()
            .map(|(s, a, b)| format!("stroke {s} as {} rather than {}", what(a), what(b)))
            .collect();
        rig.doubts.push(format!(
            "the figure reads two ways: it was read with {}; draw the limbs apart from each other and \
             each touching the torso where it joins it",
            each.join(", ")
        ));
    }
    for i in unused {
        rig.doubts.push(format!(
            "skeleton stroke {i} is not part of the figure (it meets none of its links): it is bound \
             where it lies, as a decoration; draw it touching the figure, or on the annotation layer"
        ));
    }
    Ok(rig)
}

/// Whether seven strokes read clearly as the paper's seven links, one stroke each.
pub(crate) fn reads_as_seven(strokes: &[(usize, Vec<DVec2>)]) -> bool {
    labelled_links(strokes, &RigOptions::default()).is_ok_and(|(_, l)| clear(&l))
}

/// Whether a labelling of seven strokes is clear: cheap and well ahead of any other.
fn clear(l: &Labelling) -> bool {
    let margin = l.runner_up.as_ref().map_or(f64::INFINITY, |r| r.1 - l.cost);
    l.cost <= SEVEN_CLEAR_COST && margin >= SEVEN_CLEAR_MARGIN
}

/// A reading of pieces this cheap (in figure sizes of ink) is taken over an unclear labelling
/// of seven strokes.
const PIECES_CLEAR_COST: f64 = 0.3;

/// A labelling of seven strokes this cheap (in median link lengths: the paper's sketches cost
/// 0.1 to 0.3), ahead of any other by this much (theirs by 0.8 to 1.1), reads them clearly as
/// the paper's links; a casual figure forced into seven links costs 1 to 2, its runner-up
/// close behind.
const SEVEN_CLEAR_COST: f64 = 0.6;
const SEVEN_CLEAR_MARGIN: f64 = 0.4;

/// The most skeleton strokes the pieces are read from: the 3 to 12 with room to spare;
/// the search grows with their number.
pub const MAX_FIGURE_STROKES: usize = 24;

/// The most pieces a figure's strokes may be cut into: a stick figure has about twenty; more
/// is a scribble.
pub(crate) const MAX_PIECES: usize = 64;

/// The figure read from its strokes cut into pieces: its links (the feet where drawn; made
/// ones come later, once the facing is known), or what was found instead.
fn pieced(strokes: &[(usize, Vec<DVec2>)]) -> Result<limbs::Limbs, RigError> {
    let needs_all = "a head (a closed loop), a torso touching it, and one arm and one leg at least";
    if strokes.is_empty() {
        return Err(RigError::NotAFigure {
            found: "no skeleton strokes".into(),
            needs: needs_all.into(),
            strokes: Vec::new(),
            torso: false,
        });
    }
    if strokes.len() > MAX_FIGURE_STROKES {
        return Err(RigError::NotAFigure {
            found: format!("{} strokes", strokes.len()),
            needs: format!("{needs_all}, in at most {MAX_FIGURE_STROKES} strokes"),
            strokes: Vec::new(),
            torso: false,
        });
    }
    let (graph, heads) = pieces::graph_of(strokes);
    let lines = |found: &topology::Found| {
        let n = found.lines.len();
        let named = found.lines.iter().map(usize::to_string).collect::<Vec<_>>().join(", ");
        match n {
            0 => "no lines".to_string(),
            1 => format!("1 line (stroke {named})"),
            _ => format!("{n} lines (strokes {named})"),
        }
    };
    if graph.pieces.len() > MAX_PIECES {
        let found = topology::Found {
            heads: heads.iter().map(|h| h.0).collect(),
            loops: Vec::new(),
            lines: strokes.iter().map(|s| s.0).filter(|s| heads.iter().all(|h| h.0 != *s)).collect(),
            torso: false,
            arms: 0,
            legs: 0,
            poor: false,
        };
        return Err(RigError::NotAFigure {
            found: format!(
                "{} cut into {} pieces at their corners and crossings",
                lines(&found),
                graph.pieces.len()
            ),
            needs: format!("{needs_all}, drawn as lines (a scribble is not read)"),
            strokes: found.lines.clone(),
            torso: false,
        });
    }
    let assembly = topology::assemble(&graph, &heads, topology::MAX_COST).map_err(|found| {
        let others = match found.loops.as_slice() {
            [] => String::new(),
            [l] => format!(", a loop too small or too large for a head (stroke {l})"),
            ls => format!(
                ", {} loops too small or too large for a head (strokes {})",
                ls.len(),
                ls.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
            ),
        };
        let head = match found.heads.as_slice() {
            [] => "no closed loop for a head".to_string(),
            [h] => format!("a head (stroke {h})"),
            hs => format!(
                "{} loops (strokes {})",
                hs.len(),
                hs.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
            ),
        };
        let needs = if found.heads.is_empty() {
            needs_all.to_string()
        } else if found.poor {
            "its lines joined end to end as one: a torso from the head, the arms from its upper \
             half, the legs from its bottom end, none of them many times the torso's length"
                .to_string()
        } else if !found.torso {
            "a torso touching the head, and one arm and one leg at least".to_string()
        } else {
            let mut missing = Vec::new();
            if found.arms == 0 {
                missing.push("an arm from the torso's upper half");
            }
            if found.legs == 0 {
                missing.push("a leg from the torso's bottom end");
            }
            format!("{} as well as the torso it found", missing.join(" and "))
        };
        let mut named: Vec<usize> =
            found.heads.iter().chain(&found.loops).chain(&found.lines).copied().collect();
        named.sort_unstable();
        RigError::NotAFigure {
            found: format!(
                "{head}{others} and {}{}",
                lines(&found),
                if found.poor { " that join as a figure only poorly" } else { "" }
            ),
            needs,
            strokes: named,
            torso: found.torso,
        }
    })?;
    let points_of = |stroke: usize| -> &[DVec2] {
        strokes.iter().find(|s| s.0 == stroke).map_or(&[][..], |s| s.1.as_slice())
    };
    Ok(limbs::links(&graph, &assembly, points_of))
}

/// The rig of labelled links: made feet, the joints, the facing and the view, and the marks.
fn finish(
    sketch: &Sketch,
    mut links: Vec<Link>,
    mut far: Vec<Link>,
    loose: Vec<Loose>,
    labelling: Option<Labelling>,
    opts: &RigOptions,
) -> Result<SketchRig, RigError> {
    // Feet left out are made pointing right until the facing is known, which they do not
    // count towards; a front view faces right.
    let near_foot = links.len() == 7;
    let far_leg = far.iter().any(|l| l.role == LinkRole::UpperLeg);
    let far_foot = far.iter().any(|l| l.role == LinkRole::Foot);
    let forward = {
        let t = &links[LinkRole::Torso as usize];
        (t.distal - t.proximal).normalize_or(DVec2::NEG_Y).perp()
    };
    if !near_foot {
        let leg = links[4].fit.length() + links[5].fit.length();
        links.push(made_foot(&links[5], forward, leg));
    }
    if far_leg && !far_foot {
        let ul = far.iter().position(|l| l.role == LinkRole::UpperLeg).expect("a far leg");
        let leg = far[ul].fit.length() + far[ul + 1].fit.length();
        far.push(made_foot(&far[ul + 1], forward, leg));
    }
    let mut joints = joints_of(&links, opts);
    let mut far_joints = far_joints_of(&links, &far, opts);
    let view = view_of(&links, &far, &joints, &far_joints);
    let (mut facing, facing_doubt) = facing_of(sketch, &links, &joints, &far, &far_joints);
    if view == View::Front {
        facing = Facing::Right;
    }
    if facing == Facing::Left && links.iter().chain(&far).any(|l| l.made) {
        for l in links.iter_mut().chain(far.iter_mut()).filter(|l| l.made) {
            // Turned to point the other way from its ankle.
            *l = l.running_to(l.proximal - (l.distal - l.proximal));
        }
        joints = joints_of(&links, opts);
        far_joints = far_joints_of(&links, &far, opts);
    }
    let facing_doubt = if view == View::Front { None } else { facing_doubt };
    let all: Vec<Link> = links.iter().chain(&far).cloned().collect();
    let (marks, mark_doubts) = marks_of(sketch, &all, &joints);
    let doubts = facing_doubt.into_iter().chain(mark_doubts).collect();
    Ok(SketchRig { links, far, joints, far_joints, loose, facing, view, labelling, doubts, marks })
}

/// The far side's joints: the near side's, with those of the far side's drawn limbs.
fn far_joints_of(links: &[Link], far: &[Link], opts: &RigOptions) -> Joints {
    if far.is_empty() {
        return joints_of(links, opts);
    }
    let mut mixed = links.to_vec();
    for l in far {
        mixed[l.role as usize] = l.clone();
    }
    joints_of(&mixed, opts)
}

/// A front view: both arms and both legs drawn, each pair spread either side of the torso,
/// and the legs not agreeing on a facing (feet turned out, or no feet and straight legs).
fn view_of(links: &[Link], far: &[Link], j: &Joints, fj: &Joints) -> View {
    let has = |r: LinkRole| far.iter().any(|l| l.role == r);
    if !(has(LinkRole::UpperArm) && has(LinkRole::UpperLeg)) {
        return View::Side;
    }
    let up = (j[Joint::Neck] - j[Joint::Hip]).normalize_or(DVec2::NEG_Y);
    let side = |p: DVec2, from: DVec2| up.perp_dot(p - from);
    let spread = |a: f64, b: f64| a * b < 0.0;
    let arms = spread(side(j[Joint::Wrist], j[Joint::Shoulder]), side(fj[Joint::Wrist], fj[Joint::Shoulder]));
    let legs = spread(side(j[Joint::Ankle], j[Joint::Hip]), side(fj[Joint::Ankle], fj[Joint::Hip]));
    let lean = |jj: &Joints, made: bool| {
        let (foot, knee, _) = limb_evidence(jj, up);
        let foot = if made { 0.0 } else { foot };
        FOOT_WEIGHT * foot + KNEE_WEIGHT * knee
    };
    let made = |side: &[Link]| side.iter().any(|l| l.role == LinkRole::Foot && l.made);
    let (a, b) = (lean(j, made(links)), lean(fj, made(far)));
    let agree = a * b > 0.0 && a.abs().min(b.abs()) > 0.2;
    if arms && legs && !agree {
        View::Front
    } else {
        View::Side
    }
}

/// The seven skeleton strokes as links, each with the role the labelling gives it and its
/// ends the way round it runs: refused when there are not seven, when one is too short to
/// read, when two that should meet do not, or when another labelling is nearly as good.
fn labelled_links(
    strokes: &[(usize, Vec<DVec2>)],
    opts: &RigOptions,
) -> Result<(Vec<Link>, Labelling), RigError> {
    if strokes.len() != SKELETON_STROKES {
        return Err(RigError::StrokeCount(strokes.len()));
    }
    let boxes: Vec<OrientedBox> = strokes.iter().map(|(_, pts)| fit(pts)).collect();
    let median = {
        let mut l: Vec<f64> = boxes.iter().map(OrientedBox::length).collect();
        l.sort_by(f64::total_cmp);
        l[3]
    };
    for (b, (i, _)) in boxes.iter().zip(strokes) {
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
            let ink = strokes[placed.stroke].1.clone();
            Link {
                role,
                side: Side::Near,
                stroke: input(placed.stroke),
                points: [0, ink.len().saturating_sub(1)],
                ink,
                made: false,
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

/// What a side's leg and arm say of the facing once the torso (`up`) is upright: the toe
/// forward, the knee bent backwards, the elbow forwards, each by the sine of its angle.
fn limb_evidence(j: &Joints, up: DVec2) -> (f64, f64, f64) {
    let dir = |a: Joint, b: Joint| (j[b] - j[a]).normalize_or(DVec2::ZERO);
    // The toe forward of the torso's line and of the shin's, alike: seated or kneeling, the
    // shin lies any way and the foot keeps its angle to it; on tiptoe, in line with the shin,
    // only the torso shows it.
    let toe = dir(Joint::Ankle, Joint::Toe);
    let foot = 0.5 * (up.perp_dot(toe) + dir(Joint::Ankle, Joint::Knee).perp_dot(toe));
    let knee = dir(Joint::Hip, Joint::Knee).perp_dot(dir(Joint::Knee, Joint::Ankle));
    let elbow = -dir(Joint::Shoulder, Joint::Elbow).perp_dot(dir(Joint::Elbow, Joint::Wrist));
    (foot, knee, elbow)
}

/// Which way the character faces, and a doubt to tell the user when the sketch hardly
/// shows it. A far side that is drawn counts as much as the near one; a made foot not at all.
fn facing_of(
    sketch: &Sketch,
    links: &[Link],
    j: &Joints,
    far: &[Link],
    fj: &Joints,
) -> (Facing, Option<String>) {
    let l = |r: LinkRole| &links[r as usize];
    // Facing, by the evidence of the leg, the arm and the face once the torso is turned
    // upright: the toe points forward, a knee bends backwards, an elbow forwards, the eyes
    // and mouth sit on the front of the head. Each counts by how clearly it shows (the sine
    // of its angle, the marks' offset), the foot and the face most.
    let up = (j[Joint::Neck] - j[Joint::Hip]).normalize_or(DVec2::NEG_Y);
    let (foot, knee, elbow) = limb_evidence(j, up);
    let foot = if l(LinkRole::Foot).made { 0.0 } else { foot };
    let mut limbs = FOOT_WEIGHT * foot + KNEE_WEIGHT * knee + ELBOW_WEIGHT * elbow;
    if !far.is_empty() {
        let has = |r: LinkRole| far.iter().find(|x| x.role == r);
        let (ffoot, fknee, felbow) = limb_evidence(fj, up);
        let mut other = 0.0;
        if has(LinkRole::UpperLeg).is_some() {
            let drawn_foot = has(LinkRole::Foot).is_some_and(|f| !f.made);
            other += FOOT_WEIGHT * if drawn_foot { ffoot } else { 0.0 } + KNEE_WEIGHT * fknee;
        } else {
            other += FOOT_WEIGHT * foot + KNEE_WEIGHT * knee;
        }
        other += ELBOW_WEIGHT * if has(LinkRole::UpperArm).is_some() { felbow } else { elbow };
        limbs = (limbs + other) / 2.0;
    }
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
    let evidence = limbs + FACE_WEIGHT * face;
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
        let foot_says = if l(LinkRole::Foot).made {
            "no foot is drawn".to_string()
        } else {
            format!("the foot (stroke {}) points {}", l(LinkRole::Foot).stroke, side(foot, "right", "left"))
        };
        let knee_strokes = if l(LinkRole::UpperLeg).stroke == l(LinkRole::LowerLeg).stroke {
            format!("stroke {}", l(LinkRole::UpperLeg).stroke)
        } else {
            format!("strokes {} and {}", l(LinkRole::UpperLeg).stroke, l(LinkRole::LowerLeg).stroke)
        };
        format!(
            "the facing is unclear: {foot_says}, the knee ({knee_strokes}) bends {}; \
             read as facing {}: draw the foot pointing forward from the ankle, or the knee bent",
            side(knee, "as facing right", "as facing left"),
            facing.as_str()
        )
    };
    (facing, (evidence.abs() < FACING_DOUBT).then(unclear))
}

/// Each mark's link; a doubt for each mark on the face that a limb held over the face
/// crosses, which reads two ways.
fn marks_of(sketch: &Sketch, links: &[Link], joints: &Joints) -> (Vec<(usize, usize)>, Vec<String>) {
    let (mut marks, mut doubts) = (Vec::new(), Vec::new());
    for (i, s) in sketch.layer(Layer::Annotation) {
        let pts: Vec<DVec2> = s.points().iter().map(|p| p.pos).collect();
        let (at, rival) = annotation_link(&pts, links, joints);
        marks.push((i, at));
        let on = links[at].role;
        if let Some(other) = rival.map(|k| links[k].role) {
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
