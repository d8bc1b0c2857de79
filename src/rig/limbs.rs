//! From a figure read off the ink's graph ([`super::topology`]) to links: the torso's run, each
//! arm split at its elbow and each leg at its knee (a corner where there is one, else the
//! middle), a foot where the leg's last piece turns off it short, and the sides: the longer arm
//! and the longer leg are the near side (`_R`), the other of each the far side (`_L`).

use super::fit::{fit, OrientedBox};
use super::link::{Link, LinkRole};
use super::pieces::{ink_run, Graph};
use super::skeleton::Side;
use super::topology::{Assembly, Oriented};
use glam::DVec2;

/// A run of one stroke, by arc length, and its end nearer the torso.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Run {
    stroke: usize,
    from: f64,
    to: f64,
    /// The proximal end is at `to` (the run goes out from the torso against the stroke).
    reversed: bool,
}

/// Ink of the skeleton that is no link: a piece the figure leaves out, bound where it lies.
#[derive(Clone, Debug)]
pub struct Loose {
    /// Input index of its stroke.
    pub stroke: usize,
    /// The first and last of the stroke's points it holds.
    pub points: [usize; 2],
    /// Its ink, canvas px.
    pub ink: Vec<DVec2>,
}

/// The links of a figure: the near side's seven (a made foot where none is drawn), the far
/// side's drawn limbs, and the ink left out.
#[derive(Clone, Debug)]
pub struct Limbs {
    /// Head, torso, and the near arm and leg, in [`LinkRole::ALL`] order.
    pub near: Vec<Link>,
    /// The far side's drawn arm and leg links.
    pub far: Vec<Link>,
    /// Ink of the skeleton's strokes that no link holds.
    pub loose: Vec<Loose>,
    /// The skeleton's strokes no link uses at all (input indices).
    pub unused: Vec<usize>,
    /// Strokes the figure reads two ways: the stroke, the part it was read as, the other.
    pub rivals: Vec<(usize, &'static str, &'static str)>,
    /// What the reading cost ([`Assembly::cost`]).
    pub cost: f64,
}

/// Turns an assembly into links. `points(stroke)` gives a stroke's canvas points.
pub fn links<'a>(g: &Graph, a: &Assembly, points: impl Fn(usize) -> &'a [DVec2]) -> Limbs {
    let run_of = |(p, e): Oriented| {
        let piece = &g.pieces[p];
        Run { stroke: piece.stroke, from: piece.from, to: piece.to, reversed: e == 1 }
    };
    let mut loose = Vec::new();
    let make = |role: LinkRole, side: Side, r: Run| -> Link {
        let (ink, range) = ink_run(points(r.stroke), r.from, r.to);
        let box_ = fit(&ink);
        let near_end = if r.reversed { ink[ink.len() - 1] } else { ink[0] };
        let ends = box_.ends();
        let k = usize::from(ends[1].distance(near_end) < ends[0].distance(near_end));
        Link {
            role,
            side,
            stroke: r.stroke,
            points: range,
            ink,
            made: false,
            proximal: ends[k],
            distal: ends[1 - k],
            fit: box_,
        }
    };

    // The head: its whole loop.
    let head_pts = points(a.head);
    let head_fit = fit(head_pts);
    let head_link = {
        let ends = head_fit.ends();
        Link {
            role: LinkRole::Head,
            side: Side::Near,
            stroke: a.head,
            points: [0, head_pts.len().saturating_sub(1)],
            ink: head_pts.to_vec(),
            made: false,
            proximal: ends[0],
            distal: ends[1],
            fit: head_fit,
        }
    };
    // The torso: its pieces of one stroke, merged; proximal at the hip.
    let runs: Vec<Run> = a.torso.iter().map(|&o| run_of(o)).collect();
    let torso_run = Run {
        stroke: runs[0].stroke,
        from: runs.iter().map(|r| r.from).fold(f64::INFINITY, f64::min),
        to: runs.iter().map(|r| r.to).fold(f64::NEG_INFINITY, f64::max),
        // Oriented from the neck down: the hip is at the far end.
        reversed: !runs[0].reversed,
    };
    let mut torso_run = torso_run;
    // The near leg's runs, its foot apart; where the torso runs on into it through a soft cut
    // (nothing marks the hips), the hips are placed by the body's proportions.
    let mut leg_runs: Vec<(Vec<Run>, Option<Run>)> = a
        .legs
        .iter()
        .map(|chain| {
            let runs: Vec<Run> = chain.iter().map(|&o| run_of(o)).collect();
            let (body, foot) = foot_of(g, chain, &runs);
            let mut body = body.to_vec();
            let foot = foot.or_else(|| bent_foot(&mut body, &points));
            (body, foot)
        })
        .collect();
    let (last, e) = a.torso[a.torso.len() - 1];
    if g.soft[g.pieces[last].ends[1 - e]] {
        if let Some((body, _)) = leg_runs.iter_mut().find(|(b, _)| b[0].stroke == torso_run.stroke) {
            place_soft_hip(&mut torso_run, g.pieces[last].length(), body);
        }
    }
    let torso = make(LinkRole::Torso, Side::Near, torso_run);

    let mut near = vec![head_link, torso];
    let mut far = Vec::new();
    let sides = [Side::Near, Side::Far];
    let mut arm_links: Vec<Vec<Link>> = Vec::new();
    for (chain, &side) in a.arms.iter().zip(&sides) {
        let runs: Vec<Run> = chain.iter().map(|&o| run_of(o)).collect();
        let (upper, lower, rest) = split_two(&runs);
        arm_links.push(vec![make(LinkRole::UpperArm, side, upper), make(LinkRole::LowerArm, side, lower)]);
        loose.extend(rest);
    }
    let mut leg_links: Vec<Vec<Link>> = Vec::new();
    for ((body, foot), &side) in leg_runs.into_iter().zip(&sides) {
        let (upper, lower, rest) = split_two(&body);
        let mut l = vec![make(LinkRole::UpperLeg, side, upper), make(LinkRole::LowerLeg, side, lower)];
        if let Some(f) = foot {
            l.push(make(LinkRole::Foot, side, f));
        }
        leg_links.push(l);
        loose.extend(rest);
    }
    // Pieces the figure leaves out (a face's marks among them), and loops other than the
    // head: bound where they lie, so that no ink is lost.
    let in_figure = |k: usize| a.used[k] && !a.on_face[k];
    for (k, p) in g.pieces.iter().enumerate() {
        if !in_figure(k) {
            loose.push(Run { stroke: p.stroke, from: p.from, to: p.to, reversed: false });
        }
    }
    let mut unused: Vec<usize> = g.loops.iter().copied().filter(|&l| l != a.head).collect();
    for p in &g.pieces {
        let uses = g.pieces.iter().enumerate().any(|(k, q)| q.stroke == p.stroke && in_figure(k));
        if !uses && !unused.contains(&p.stroke) {
            unused.push(p.stroke);
        }
    }
    unused.sort_unstable();
    unused.extend(&g.dots);
    unused.sort_unstable();
    for &l in g.loops.iter().filter(|&&l| l != a.head).chain(&g.dots) {
        let pts = points(l);
        let length: f64 = pts.windows(2).map(|w| w[0].distance(w[1])).sum();
        loose.push(Run { stroke: l, from: 0.0, to: length, reversed: false });
    }
    let mut arms = arm_links.into_iter();
    let mut legs = leg_links.into_iter();
    near.extend(arms.next().unwrap_or_default());
    near.extend(legs.next().unwrap_or_default());
    far.extend(arms.flatten());
    far.extend(legs.flatten());
    let loose = loose
        .into_iter()
        .map(|r| {
            let (ink, range) = ink_run(points(r.stroke), r.from, r.to);
            Loose { stroke: r.stroke, points: range, ink }
        })
        .collect();
    Limbs { near, far, loose, unused, rivals: a.rivals.clone(), cost: a.cost }
}

/// A made foot for a leg whose lower leg is `shin`: from its distal end along `forward`, a
/// quarter of `leg` long.
#[must_use]
pub fn made_foot(shin: &Link, forward: DVec2, leg: f64) -> Link {
    let ankle = shin.distal;
    let toe = ankle + forward.normalize_or(DVec2::X) * 0.25 * leg;
    let foot = Link {
        role: LinkRole::Foot,
        side: shin.side,
        stroke: shin.stroke,
        points: [shin.points[1], shin.points[1]],
        ink: Vec::new(),
        made: true,
        proximal: ankle,
        distal: toe,
        fit: fit(&[ankle, toe]),
    };
    foot.running_to(toe)
}

impl Link {
    /// A made link from its proximal end to `to`, its box fitted anew.
    #[must_use]
    pub fn running_to(&self, to: DVec2) -> Link {
        let from = self.proximal;
        let box_: OrientedBox = fit(&[from, to]);
        let ends = box_.ends();
        let k = usize::from(ends[1].distance(from) < ends[0].distance(from));
        Link { proximal: ends[k], distal: ends[1 - k], fit: box_, ..self.clone() }
    }
}

/// A limb's chain split in two links at its middle: at the node nearest it where one is
/// near (an elbow's corner, the end of one stroke and the start of the next), else inside the
/// piece that holds it (a straight arm; a hand's hook is no elbow). Each side's pieces of one
/// stroke are merged; pieces that cannot merge are loose.
fn split_two(runs: &[Run]) -> (Run, Run, Vec<Run>) {
    let len = |r: &Run| r.to - r.from;
    let total: f64 = runs.iter().map(len).sum();
    let mut acc = 0.0;
    let mut best = (f64::INFINITY, 0);
    for (j, r) in runs.iter().enumerate().take(runs.len() - 1) {
        acc += len(r);
        let off = (acc - total / 2.0).abs();
        if off < best.0 {
            best = (off, j + 1);
        }
    }
    if best.0 <= ELBOW_OFF_MIDDLE * total {
        let (first, second) = runs.split_at(best.1);
        let (a, mut rest) = merged(first);
        let (b, more) = merged(second);
        rest.extend(more);
        return (a, b, rest);
    }
    // The piece that holds the middle, cut there.
    let mut acc = 0.0;
    let mut k = runs.len() - 1;
    for (j, r) in runs.iter().enumerate() {
        if acc + len(r) >= total / 2.0 {
            k = j;
            break;
        }
        acc += len(r);
    }
    let r = runs[k];
    let into = (total / 2.0 - acc).clamp(0.0, len(&r));
    let mid = if r.reversed { r.to - into } else { r.from + into };
    let (lo, hi) = (Run { to: mid, ..r }, Run { from: mid, ..r });
    let (near_half, far_half) = if r.reversed { (hi, lo) } else { (lo, hi) };
    let mut first: Vec<Run> = runs[..k].to_vec();
    first.push(near_half);
    let mut second = vec![far_half];
    second.extend_from_slice(&runs[k + 1..]);
    let (a, mut rest) = merged(&first);
    let (b, more) = merged(&second);
    rest.extend(more);
    (a, b, rest)
}

/// How far from a limb's middle (a share of its length) a node may be and still be its elbow
/// or knee.
const ELBOW_OFF_MIDDLE: f64 = 0.2;

/// Runs of one stroke that follow each other, as one; else the longest, and the rest loose.
fn merged(runs: &[Run]) -> (Run, Vec<Run>) {
    let mut sorted = runs.to_vec();
    sorted.sort_by(|a, b| a.from.total_cmp(&b.from));
    let joined = sorted.windows(2).all(|w| w[0].stroke == w[1].stroke && w[0].to == w[1].from);
    if joined {
        let r = Run {
            stroke: sorted[0].stroke,
            from: sorted[0].from,
            to: sorted[sorted.len() - 1].to,
            reversed: runs[0].reversed,
        };
        return (r, Vec::new());
    }
    let k = (0..runs.len())
        .max_by(|&i, &j| (runs[i].to - runs[i].from).total_cmp(&(runs[j].to - runs[j].from)))
        .unwrap_or(0);
    let rest = runs.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, r)| *r).collect();
    (runs[k], rest)
}

/// The foot: the leg chain's last piece when it is short beside the rest and turns off it.
fn foot_of<'r>(g: &Graph, chain: &[Oriented], runs: &'r [Run]) -> (&'r [Run], Option<Run>) {
    if runs.len() < 2 {
        return (runs, None);
    }
    let last = runs[runs.len() - 1];
    let len = last.to - last.from;
    let rest: f64 = runs[..runs.len() - 1].iter().map(|r| r.to - r.from).sum();
    let reach = 0.08 * g.size;
    let (p, e) = chain[chain.len() - 1];
    let (q, qe) = chain[chain.len() - 2];
    let out = g.pieces[p].leaving(e, reach);
    let incoming = -g.pieces[q].leaving(1 - qe, reach);
    let turn = incoming.perp_dot(out).atan2(incoming.dot(out)).abs();
    if len < FOOT_SHARE * rest && turn > FOOT_TURN {
        (&runs[..runs.len() - 1], Some(last))
    } else {
        (runs, None)
    }
}

/// Moves the hips between a torso and the leg it runs on into through a soft cut to where
/// the body's proportions put them: the torso `HIP_SHARE` of the torso and leg together,
/// within the two pieces either side of the cut (a tenth of them kept each side).
fn place_soft_hip(torso: &mut Run, last_piece: f64, leg: &mut [Run]) {
    let torso_len = torso.to - torso.from;
    let leg_len: f64 = leg.iter().map(|r| r.to - r.from).sum();
    // Along the stroke from the neck, the hips are at `torso_len`, between the torso's last
    // piece and the leg's first.
    let lo = torso_len - 0.9 * last_piece.min(torso_len);
    let hi = torso_len + 0.9 * (leg[0].to - leg[0].from);
    let at = (HIP_SHARE * (torso_len + leg_len)).clamp(lo, hi);
    let shift = at - torso_len;
    // The torso's proximal end, at the hips, is `to` when it is reversed; the leg's, also at
    // the hips, likewise.
    if torso.reversed {
        torso.to += shift;
    } else {
        torso.from -= shift;
    }
    let leg0 = &mut leg[0];
    if leg0.reversed {
        leg0.to -= shift;
    } else {
        leg0.from += shift;
    }
}

/// The torso's share of the length from the neck to the ankle (a leg about one and a half
/// torsos long, as bodies and stick figures have it).
const HIP_SHARE: f64 = 0.4;

/// A foot drawn on in the leg's last stroke with a bend gentler than a corner (feet turned down
/// and out in a front view): the leg's last run is cut where it bends most, by over
/// `FOOT_BEND`, between `FOOT_NEAR` and `FOOT_FAR` of the leg's length from its end. Returns
/// the foot, the leg's last run shortened to the bend.
fn bent_foot<'a>(body: &mut [Run], points: &impl Fn(usize) -> &'a [DVec2]) -> Option<Run> {
    let leg: f64 = body.iter().map(|r| r.to - r.from).sum();
    let last = body.last_mut()?;
    let (ink, _) = ink_run(points(last.stroke), last.from, last.to);
    if ink.len() < 3 || leg <= 0.0 {
        return None;
    }
    // Arc lengths from the run's distal end (the toe's).
    let mut pts = ink;
    if !last.reversed {
        pts.reverse();
    }
    let mut arc = vec![0.0];
    for w in pts.windows(2) {
        arc.push(arc[arc.len() - 1] + w[0].distance(w[1]));
    }
    let at = |s: f64| {
        let k = arc.partition_point(|&a| a < s).clamp(1, arc.len() - 1);
        let f = ((s - arc[k - 1]) / (arc[k] - arc[k - 1]).max(1e-9)).clamp(0.0, 1.0);
        pts[k - 1].lerp(pts[k], f)
    };
    let run_len = arc[arc.len() - 1];
    let reach = FOOT_REACH * leg;
    let mut best: Option<(f64, f64)> = None;
    let steps = 24;
    for i in 0..=steps {
        let s = leg * (FOOT_NEAR + (FOOT_FAR - FOOT_NEAR) * i as f64 / steps as f64);
        if s + reach > run_len {
            break;
        }
        let (toe_side, hip_side) = (at((s - reach).max(0.0)), at(s + reach));
        let p = at(s);
        let (a, b) = (p - hip_side, toe_side - p);
        let turn = a.perp_dot(b).atan2(a.dot(b)).abs();
        if turn > FOOT_BEND && best.is_none_or(|x| turn > x.1) {
            best = Some((s, turn));
        }
    }
    let (s, _) = best?;
    // The cut in the stroke's arc: `s` from the distal end.
    let foot = if last.reversed {
        let cut = last.from + s;
        let foot = Run { from: last.from, to: cut, ..*last };
        last.from = cut;
        foot
    } else {
        let cut = last.to - s;
        let foot = Run { from: cut, to: last.to, ..*last };
        last.to = cut;
        foot
    };
    Some(foot)
}

/// A bent foot turns off the shin by more than this, radians (18°)...
const FOOT_BEND: f64 = 0.31;
/// ...measured this share of the leg's length either side of the bend...
const FOOT_REACH: f64 = 0.05;
/// ...between these shares of the leg's length from its end.
const FOOT_NEAR: f64 = 0.07;
const FOOT_FAR: f64 = 0.3;

/// A foot is shorter than this share of the rest of its leg.
const FOOT_SHARE: f64 = 0.55;

/// A foot turns off the shin by more than this, radians (40°).
const FOOT_TURN: f64 = 0.7;
