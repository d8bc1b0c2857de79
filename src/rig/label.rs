//! Labels by topology: which stroke is which link of the human template, found as the
//! cheapest explanation of the sketch rather than by trusting each end's closest link.
//!
//! The template is a tree: the head and the arm hang off the torso's top, the leg off its
//! bottom; the arm is a chain of two links, the leg of three. Every way of laying the seven
//! strokes on it (which stroke, which end first) is scored by how far apart the ends are that
//! should meet; the search over all of them is small (at most 7 × 2 × 6 × 20 × 6 layouts, each
//! with its best end orientations), and the gap to the runner-up says whether the drawing is
//! ambiguous.

use super::fit::OrientedBox;
use super::link::LinkRole;

/// One link's place in a labelling: the stroke (index among the seven skeleton strokes) and
/// which of its box ends is proximal (nearer the torso; for the torso, its bottom, the hip).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placed {
    /// Index among the skeleton strokes.
    pub stroke: usize,
    /// Which end (0 or 1) of the box is proximal.
    pub proximal: usize,
}

/// The best labelling and how sure it is.
#[derive(Clone, Debug)]
pub struct Labelling {
    /// Per role, in [`LinkRole::ALL`] order.
    pub links: [Placed; 7],
    /// Total cost, in units of the median link length.
    pub cost: f64,
    /// The best labelling that gives some stroke another label, and its cost.
    pub runner_up: Option<([Placed; 7], f64)>,
    /// The largest single joint gap of the best labelling, in units of the median link length,
    /// with the roles it joins.
    pub worst_joint: (f64, LinkRole, LinkRole),
}

/// Tuning of the costs.
#[derive(Clone, Debug)]
pub struct Weights {
    /// Per unit of roundness missing from the head (circles cost nothing).
    pub head_round: f64,
    /// Per torso length that the shoulder sits below 60% of the torso.
    pub shoulder_low: f64,
    /// Per torso length that the shoulder sits past the torso's top, towards the head (where
    /// a hand folded back to the face is, not a shoulder).
    pub shoulder_high: f64,
    /// Per torso length that the hip sits above 25% of the torso.
    pub hip_high: f64,
    /// Per unit that the foot is longer than the lower leg.
    pub long_foot: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Self { head_round: 0.6, shoulder_low: 2.0, shoulder_high: 1.0, hip_high: 2.0, long_foot: 0.3 }
    }
}

struct Tables<'a> {
    boxes: &'a [OrientedBox],
    scale: f64,
    /// `end_stroke[i][e][j]`: from end `e` of box `i` to stroke `j`, scaled.
    end_stroke: Vec<[[f64; 7]; 2]>,
    /// [`meet`] for every pair of box ends, filled once.
    meets: Vec<f64>,
    /// [`shoulder`] and [`hip`] for every torso, orientation and box end, filled once.
    shoulders: Vec<f64>,
    hips: Vec<f64>,
}

fn end_index(i: usize, e: usize) -> usize {
    2 * i + e
}

fn torso_index(t: usize, bottom: usize, j: usize, e: usize) -> usize {
    ((t * 2 + bottom) * 7 + j) * 2 + e
}

impl Tables<'_> {
    fn end(&self, i: usize, e: usize) -> glam::DVec2 {
        self.boxes[i].ends()[e]
    }

    fn end_end(&self, i: usize, e: usize, j: usize, f: usize) -> f64 {
        self.end(i, e).distance(self.end(j, f)) / self.scale
    }

    /// Where end `e` of box `j` projects along the torso `t` laid with `bottom` first: 0 at
    /// the hip end, 1 at the neck end.
    fn along_torso(&self, t: usize, bottom: usize, j: usize, e: usize) -> f64 {
        let [a, b] = self.boxes[t].ends();
        let (lo, hi) = if bottom == 0 { (a, b) } else { (b, a) };
        let axis = hi - lo;
        let len2 = axis.length_squared().max(1e-12);
        (self.end(j, e) - lo).dot(axis) / len2
    }

    fn torso_len(&self, t: usize) -> f64 {
        self.boxes[t].length() / self.scale
    }
}

/// Cost of a joint between two box ends that should meet: their distance, forgiven down to
/// the distance from one end to the other stroke (people draw one link into the side of the
/// next).
fn meet(tb: &Tables, child: usize, ce: usize, parent: usize, pe: usize) -> f64 {
    tb.meets[end_index(child, ce) * 14 + end_index(parent, pe)]
}

fn meet_raw(tb: &Tables, child: usize, ce: usize, parent: usize, pe: usize) -> f64 {
    let ends = tb.end_end(child, ce, parent, pe);
    let side = tb.end_stroke[child][ce][parent].min(tb.end_stroke[parent][pe][child]);
    0.5 * ends + 0.5 * side
}

/// Finds the cheapest labelling of seven fitted boxes.
#[must_use]
pub fn label(boxes: &[OrientedBox], w: &Weights) -> Labelling {
    assert_eq!(boxes.len(), 7, "the template has seven links");
    let mut lengths: Vec<f64> = boxes.iter().map(OrientedBox::length).collect();
    lengths.sort_by(f64::total_cmp);
    let scale = lengths[3].max(1e-9);
    let end_stroke = (0..7)
        .map(|i| {
            let mut t = [[0.0; 7]; 2];
            for (e, row) in t.iter_mut().enumerate() {
                let p = boxes[i].ends()[e];
                for (j, cell) in row.iter_mut().enumerate() {
                    // An end inside a closed outline touches it (an arm drawn from inside the
                    // torso's outline).
                    *cell = if i == j || boxes[j].holds(p) {
                        0.0
                    } else {
                        boxes[j].distance_to_stroke(p) / scale
                    };
                }
            }
            t
        })
        .collect();
    let mut tb =
        Tables { boxes, scale, end_stroke, meets: Vec::new(), shoulders: Vec::new(), hips: Vec::new() };
    let mut meets = vec![0.0; 14 * 14];
    for c in 0..7 {
        for ce in 0..2 {
            for p in 0..7 {
                for pe in 0..2 {
                    meets[end_index(c, ce) * 14 + end_index(p, pe)] = meet_raw(&tb, c, ce, p, pe);
                }
            }
        }
    }
    let mut shoulders = vec![0.0; 7 * 2 * 7 * 2];
    let mut hips = vec![0.0; 7 * 2 * 7 * 2];
    for t in 0..7 {
        for bottom in 0..2 {
            for j in 0..7 {
                for e in 0..2 {
                    shoulders[torso_index(t, bottom, j, e)] = shoulder_raw(&tb, w, t, bottom, j, e);
                    hips[torso_index(t, bottom, j, e)] = hip_raw(&tb, w, t, bottom, j, e);
                }
            }
        }
    }
    tb.meets = meets;
    tb.shoulders = shoulders;
    tb.hips = hips;

    // The three cheapest layouts: each labelling appears twice (the torso either way up), so
    // the third is sure to hold a runner-up with other labels when there is one.
    let mut cheapest: Vec<([Placed; 7], f64)> = Vec::with_capacity(4);
    for t in 0..7 {
        for bottom in 0..2 {
            let top = 1 - bottom;
            // The best way round for every arm pair and leg triple on this torso, worked out
            // once: they do not depend on which stroke is the head.
            let mut arms = [[(f64::INFINITY, (0, 0)); 7]; 7];
            let mut legs = [[[(f64::INFINITY, (0, 0, 0)); 7]; 7]; 7];
            for a in (0..7).filter(|&a| a != t) {
                for b in (0..7).filter(|&b| b != t && b != a) {
                    arms[a][b] = best_arm(&tb, w, t, bottom, a, b);
                    for c in (0..7).filter(|&c| c != t && c != a && c != b) {
                        legs[a][b][c] = best_leg(&tb, w, t, bottom, a, b, c);
                    }
                }
            }
            for h in (0..7).filter(|&h| h != t) {
                // The head hangs off the torso's top; its own axis is unreliable (circles).
                let head = tb.end_stroke[t][top][h] + w.head_round * (1.0 - boxes[h].roundness());
                let mut rest = [0usize; 5];
                for (slot, i) in rest.iter_mut().zip((0..7).filter(|&i| i != t && i != h)) {
                    *slot = i;
                }
                for ua in rest {
                    for la in rest.into_iter().filter(|&i| i != ua) {
                        let mut legs3 = [0usize; 3];
                        for (slot, i) in
                            legs3.iter_mut().zip(rest.into_iter().filter(|&i| i != ua && i != la))
                        {
                            *slot = i;
                        }
                        let (arm_cost, arm_o) = arms[ua][la];
                        for perm in PERMS3 {
                            let (ul, ll, f) = (legs3[perm[0]], legs3[perm[1]], legs3[perm[2]]);
                            let (leg_cost, leg_o) = legs[ul][ll][f];
                            let cost = head + arm_cost + leg_cost;
                            if cheapest.len() < 3 || cost < cheapest[2].1 {
                                let links = [
                                    Placed { stroke: h, proximal: 0 },
                                    Placed { stroke: t, proximal: bottom },
                                    Placed { stroke: ua, proximal: arm_o.0 },
                                    Placed { stroke: la, proximal: arm_o.1 },
                                    Placed { stroke: ul, proximal: leg_o.0 },
                                    Placed { stroke: ll, proximal: leg_o.1 },
                                    Placed { stroke: f, proximal: leg_o.2 },
                                ];
                                let at = cheapest.partition_point(|x| x.1 <= cost);
                                cheapest.insert(at, (links, cost));
                                cheapest.truncate(3);
                            }
                        }
                    }
                }
            }
        }
    }
    let (links, cost) = cheapest[0];
    let same_labels = |a: &[Placed; 7], b: &[Placed; 7]| a.iter().zip(b).all(|(x, y)| x.stroke == y.stroke);
    let runner_up = cheapest.into_iter().find(|(l, _)| !same_labels(l, &links));
    let worst_joint = worst(&tb, &links);
    Labelling { links, cost, runner_up, worst_joint }
}

const PERMS3: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];

fn shoulder(tb: &Tables, _w: &Weights, t: usize, bottom: usize, ua: usize, e: usize) -> f64 {
    tb.shoulders[torso_index(t, bottom, ua, e)]
}

fn hip(tb: &Tables, _w: &Weights, t: usize, bottom: usize, ul: usize, e: usize) -> f64 {
    tb.hips[torso_index(t, bottom, ul, e)]
}

/// Shoulder cost: the upper arm's proximal end on the torso's upper part.
fn shoulder_raw(tb: &Tables, w: &Weights, t: usize, bottom: usize, ua: usize, e: usize) -> f64 {
    let s = tb.along_torso(t, bottom, ua, e);
    let top = 1 - bottom;
    let touch = tb.end_stroke[ua][e][t].min(tb.end_end(ua, e, t, top));
    touch + (w.shoulder_low * (0.6 - s).max(0.0) + w.shoulder_high * (s - 1.0).max(0.0)) * tb.torso_len(t)
}

/// Hip cost: the upper leg's proximal end at the torso's bottom.
fn hip_raw(tb: &Tables, w: &Weights, t: usize, bottom: usize, ul: usize, e: usize) -> f64 {
    let s = tb.along_torso(t, bottom, ul, e);
    let touch = tb.end_stroke[ul][e][t].min(tb.end_end(ul, e, t, bottom));
    touch + w.hip_high * (s - 0.25).max(0.0) * tb.torso_len(t)
}

fn best_arm(
    tb: &Tables,
    w: &Weights,
    t: usize,
    bottom: usize,
    ua: usize,
    la: usize,
) -> (f64, (usize, usize)) {
    let mut best = (f64::INFINITY, (0, 0));
    for oua in 0..2 {
        let sh = shoulder(tb, w, t, bottom, ua, oua);
        for ola in 0..2 {
            let c = sh + meet(tb, la, ola, ua, 1 - oua);
            if c < best.0 {
                best = (c, (oua, ola));
            }
        }
    }
    best
}

#[allow(clippy::too_many_arguments)]
fn best_leg(
    tb: &Tables,
    w: &Weights,
    t: usize,
    bottom: usize,
    ul: usize,
    ll: usize,
    f: usize,
) -> (f64, (usize, usize, usize)) {
    let mut best = (f64::INFINITY, (0, 0, 0));
    let foot_len = tb.boxes[f].length();
    let shin_len = tb.boxes[ll].length().max(1e-9);
    let long_foot = w.long_foot * (foot_len / shin_len - 1.0).max(0.0);
    for oul in 0..2 {
        let hp = hip(tb, w, t, bottom, ul, oul);
        for oll in 0..2 {
            let knee = meet(tb, ll, oll, ul, 1 - oul);
            for of in 0..2 {
                let c = hp + knee + meet(tb, f, of, ll, 1 - oll) + long_foot;
                if c < best.0 {
                    best = (c, (oul, oll, of));
                }
            }
        }
    }
    best
}

fn worst(tb: &Tables, l: &[Placed; 7]) -> (f64, LinkRole, LinkRole) {
    let [h, t, ua, la, ul, ll, f] = *l;
    let top = 1 - t.proximal;
    let gaps = [
        (tb.end_stroke[t.stroke][top][h.stroke], LinkRole::Head, LinkRole::Torso),
        (tb.end_stroke[ua.stroke][ua.proximal][t.stroke], LinkRole::UpperArm, LinkRole::Torso),
        (
            meet(tb, la.stroke, la.proximal, ua.stroke, 1 - ua.proximal),
            LinkRole::LowerArm,
            LinkRole::UpperArm,
        ),
        (tb.end_stroke[ul.stroke][ul.proximal][t.stroke], LinkRole::UpperLeg, LinkRole::Torso),
        (
            meet(tb, ll.stroke, ll.proximal, ul.stroke, 1 - ul.proximal),
            LinkRole::LowerLeg,
            LinkRole::UpperLeg,
        ),
        (meet(tb, f.stroke, f.proximal, ll.stroke, 1 - ll.proximal), LinkRole::Foot, LinkRole::LowerLeg),
    ];
    gaps.into_iter()
        .fold((f64::NEG_INFINITY, LinkRole::Head, LinkRole::Torso), |a, b| if b.0 > a.0 { b } else { a })
}
