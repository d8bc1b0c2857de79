//! The human figure read from the ink's graph ([`super::pieces`]): a loop for the head, a run of
//! pieces from the head's node to the hips for the torso, and chains of pieces hanging from the
//! torso for the arms (from its upper part) and the legs (from its bottom). Every way of
//! choosing the head, the neck's node and the torso's run is tried; the cheapest explains the
//! most ink with the head touching the torso, the arms high on it and the legs going away from
//! the head.

use super::fit::OrientedBox;
use super::pieces::Graph;
use glam::DVec2;

/// A piece of the graph, and which of its ends (0 or 1) is nearer the torso.
pub type Oriented = (usize, usize);

/// A figure read from the graph.
#[derive(Clone, Debug)]
pub struct Assembly {
    /// Input index of the head's loop.
    pub head: usize,
    /// The node where the torso meets the head.
    pub neck: usize,
    /// The torso's pieces from the neck down, each oriented with its end nearer the neck.
    pub torso: Vec<Oriented>,
    /// The arms, drawn order: each a chain of pieces from the torso out.
    pub arms: Vec<Vec<Oriented>>,
    /// The legs, the same way.
    pub legs: Vec<Vec<Oriented>>,
    /// Per piece: part of the figure.
    pub used: Vec<bool>,
    /// Per piece: inside the head (a face's mark).
    pub on_face: Vec<bool>,
    /// What the reading cost; lower is better.
    pub cost: f64,
    /// Strokes another reading almost as cheap takes for other parts: the stroke, the part
    /// here and the part there (`head`, `torso`, `arm`, `leg`, or `nothing`).
    pub rivals: Vec<(usize, &'static str, &'static str)>,
}

impl Assembly {
    /// Per stroke with a piece in the figure, the parts its pieces are, in stroke order.
    fn parts(&self, g: &Graph) -> Vec<(usize, Vec<&'static str>)> {
        let mut out: Vec<(usize, Vec<&'static str>)> = vec![(self.head, vec!["head"])];
        let mut add = |p: usize, part: &'static str| {
            let stroke = g.pieces[p].stroke;
            match out.iter_mut().find(|o| o.0 == stroke) {
                Some(o) if !o.1.contains(&part) => o.1.push(part),
                Some(_) => {}
                None => out.push((stroke, vec![part])),
            }
        };
        for &(p, _) in &self.torso {
            add(p, "torso");
        }
        for &(p, _) in self.arms.iter().flatten() {
            add(p, "arm");
        }
        for &(p, _) in self.legs.iter().flatten() {
            add(p, "leg");
        }
        for o in &mut out {
            o.1.sort_unstable();
        }
        out.sort_by_key(|o| o.0);
        out
    }
}

/// A reading within this much of the best (in figure sizes of ink, the cost's unit) that
/// takes a stroke for another part makes the figure read two ways.
const RIVAL_MARGIN: f64 = 0.05;

/// What the graph holds when it is not a figure, for the error that says so.
#[derive(Clone, Debug, PartialEq)]
pub struct Found {
    /// The loops the size of a head.
    pub heads: Vec<usize>,
    /// The other loops: too small (an eye) or too large (a box round everything) for one.
    pub loops: Vec<usize>,
    /// The strokes of the open lines.
    pub lines: Vec<usize>,
    /// The best reading's parts, when there was a head: a torso, arms, legs.
    pub torso: bool,
    /// Arms found.
    pub arms: usize,
    /// Legs found.
    pub legs: usize,
    /// A whole figure was read, but too poorly to be one: most of its ink left out, or its
    /// parts many times their share.
    pub poor: bool,
}

/// The cost of a leg per torso length it falls short of half the torso.
const LEG_SHORT: f64 = 4.0;

/// How much ink a set of limbs breaks off the strokes it takes pieces of counts against what
/// it holds.
const BROKEN: f64 = 0.5;

/// The cost of the poorest reading that is a figure (the casual figures' readings cost up to
/// about 0.9, the clear ones people drew up to 0.8).
pub const MAX_COST: f64 = 1.25;

/// The longest arm and leg, in torso lengths, before they cost...
const ARM_LONG: f64 = 2.2;
const LEG_LONG: f64 = 3.0;

/// ...this much per torso length they run on.
const LIMB_LONG: f64 = 0.5;

/// A piece with this share of its length inside the head is a mark on the face.
const FACE_SHARE: f64 = 0.6;

/// What a pair of limbs' difference in length counts against what they hold.
const UNEVEN: f64 = 0.25;

/// The most times a limb's chains from one piece branch in two.
const MAX_BRANCHES: usize = 4;

/// The most chains (and their beginnings) from one node that are paired up for the limbs.
const MAX_CHAIN_OPTIONS: usize = 16;

/// The most readings a figure's search tries.
const MAX_READINGS: usize = 1000;

/// The most pieces a limb is read from.
const MAX_CHAIN_PIECES: usize = 6;

/// The most pieces a torso is read from: arms crossing it and limbs drawn into its side cut it.
const MAX_TORSO_PIECES: usize = 6;

/// How sharp a turn a limb's chain may go on through, radians (135°).
const CHAIN_TURN: f64 = 2.36;

/// The smallest and the largest head, as shares of the figure's size (its loop's length).
const HEAD_MIN: f64 = 0.06;
const HEAD_MAX: f64 = 0.6;

/// Reads the figure. `heads` are the loops with their fitted boxes and points; a reading
/// that costs more than `most` is none ([`MAX_COST`] for a figure's skeleton; sorting strokes,
/// with decorations still among them, takes any).
pub fn assemble(g: &Graph, heads: &[(usize, OrientedBox)], most: f64) -> Result<Assembly, Found> {
    let size = g.size;
    let meet = super::pieces::MEET * size;
    let big: Vec<&(usize, OrientedBox)> =
        heads.iter().filter(|h| (HEAD_MIN * size..=HEAD_MAX * size).contains(&h.1.length())).collect();
    let mut found = Found {
        heads: big.iter().map(|h| h.0).collect(),
        loops: heads.iter().map(|h| h.0).filter(|h| big.iter().all(|b| b.0 != *h)).collect(),
        lines: {
            let mut l: Vec<usize> = g.pieces.iter().map(|p| p.stroke).collect();
            l.dedup();
            l
        },
        torso: false,
        arms: 0,
        legs: 0,
        poor: false,
    };
    let mut best: Vec<Assembly> = Vec::new();
    let mut best_partial = (0usize, f64::INFINITY);
    // A bound on the readings tried: a figure needs a few dozen; random ink with loops and
    // lines everywhere would need millions.
    let mut budget = MAX_READINGS;
    for (head, hb) in big.iter().map(|h| (h.0, &h.1)) {
        let radius = hb.length() / 2.0;
        let on_face: Vec<bool> = g
            .pieces
            .iter()
            .map(|p| {
                // By length, not by points: a pen dwells at a stroke's end.
                let inside: f64 = p
                    .points
                    .windows(2)
                    .filter(|w| hb.holds(w[0].lerp(w[1], 0.5)))
                    .map(|w| w[0].distance(w[1]))
                    .sum();
                inside >= FACE_SHARE * p.length().max(1e-9)
            })
            .collect();
        let gap_of = |at: DVec2| if hb.holds(at) { 0.0 } else { hb.distance_to_stroke(at) };
        for n in 0..g.nodes.len() {
            // From the node or the nearest ink end it joins: a node joins ends drawn some way
            // apart.
            let mut gap = gap_of(g.nodes[n]);
            for p in &g.pieces {
                for (e, at) in [(0, p.points[0]), (1, p.points[p.points.len() - 1])] {
                    if p.ends[e] == n {
                        gap = gap.min(gap_of(at));
                    }
                }
            }
            if gap > meet.max(0.5 * radius) {
                continue;
            }
            for (first, p) in g.pieces.iter().enumerate() {
                let Some(e) = p.end_at(n) else { continue };
                if on_face[first] || !link_like(g, first) {
                    continue;
                }
                // The torso: this piece, and the stroke's next ones the same way on.
                let mut torso = vec![(first, e)];
                loop {
                    let &(last, le) = torso.last().expect("one at least");
                    if torso.len() >= MAX_TORSO_PIECES {
                        break;
                    }
                    let lp = &g.pieces[last];
                    let next = g.pieces.iter().position(|q| {
                        q.stroke == lp.stroke && if le == 0 { q.from == lp.to } else { q.to == lp.from }
                    });
                    let Some(q) = next else { break };
                    if budget == 0 {
                        break;
                    }
                    budget -= 1;
                    let reading = read(g, head, hb, n, gap, &torso, &on_face);
                    consider(reading, &mut best, &mut found, &mut best_partial);
                    torso.push((q, le));
                }
                if budget == 0 {
                    continue;
                }
                budget -= 1;
                let reading = read(g, head, hb, n, gap, &torso, &on_face);
                consider(reading, &mut best, &mut found, &mut best_partial);
            }
        }
    }
    // The cheapest (the first of equals, in the order tried), and the strokes the cheapest
    // reading of other parts within the margin takes otherwise.
    let Some(k) = (0..best.len()).min_by(|&i, &j| best[i].cost.total_cmp(&best[j].cost).then(i.cmp(&j)))
    else {
        return Err(found);
    };
    let mut chosen = best.swap_remove(k);
    if chosen.cost > most {
        found.torso = true;
        found.arms = chosen.arms.len();
        found.legs = chosen.legs.len();
        found.poor = true;
        return Err(found);
    }

    let mine = chosen.parts(g);
    let rival = best
        .iter()
        .filter(|r| r.cost - chosen.cost < RIVAL_MARGIN)
        .map(|r| (r.cost, r.parts(g)))
        .filter(|(_, p)| *p != mine)
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((_, theirs)) = rival {
        let part = |ps: &[(usize, Vec<&'static str>)], s: usize| {
            ps.iter().find(|o| o.0 == s).map_or("nothing", |o| o.1.last().copied().unwrap_or("nothing"))
        };
        let mut strokes: Vec<usize> = mine.iter().chain(&theirs).map(|o| o.0).collect();
        strokes.sort_unstable();
        strokes.dedup();
        for s in strokes {
            let (a, b) = (part(&mine, s), part(&theirs, s));
            if a != b {
                chosen.rivals.push((s, a, b));
            }
        }
    }
    Ok(chosen)
}

fn consider(
    reading: (Assembly, bool),
    best: &mut Vec<Assembly>,
    found: &mut Found,
    partial: &mut (usize, f64),
) {
    let (a, whole) = reading;
    if whole {
        best.push(a);
    } else {
        // The fullest reading that falls short, for the error.
        let parts = 1 + a.arms.len().min(1) + a.legs.len().min(1);
        if parts > partial.0 || (parts == partial.0 && a.cost < partial.1) {
            *partial = (parts, a.cost);
            found.torso = true;
            found.arms = a.arms.len();
            found.legs = a.legs.len();
        }
    }
}

/// The figure with this head, neck node and torso run: its limbs, its cost, and whether it
/// is whole (an arm and a leg at least).
fn read(
    g: &Graph,
    head: usize,
    hb: &OrientedBox,
    neck: usize,
    gap: f64,
    torso: &[Oriented],
    on_face: &[bool],
) -> (Assembly, bool) {
    let size = g.size;
    let mut used = on_face.to_vec();
    for &(p, _) in torso {
        used[p] = true;
    }
    let end_node = |(p, e): Oriented| g.pieces[p].ends[1 - e];
    let hip = end_node(*torso.last().expect("a torso has a piece"));
    let torso_len: f64 = torso.iter().map(|&(p, _)| g.pieces[p].length()).sum();
    // The nodes along the torso with their height on it (0 at the hip, 1 at the neck).
    let mut along = vec![(neck, 1.0)];
    let mut acc = 0.0;
    for &(p, e) in torso {
        acc += g.pieces[p].length();
        along.push((end_node((p, e)), 1.0 - acc / torso_len.max(1e-9)));
    }
    // The arms from the torso's upper part: the two longest, each claimed in turn, and what
    // their places on the torso cost.
    let arms_of = |used: &mut Vec<bool>| {
        let mut arms = Vec::new();
        for &(n, h) in along.iter().filter(|(n, _)| *n != hip) {
            if h < 0.35 {
                continue;
            }
            for c in chains(g, n, &mut used.clone(), 2, &[hip, neck]) {
                arms.push((c, h));
            }
        }
        arms.sort_by(|a, b| chain_len(g, &b.0).total_cmp(&chain_len(g, &a.0)));
        let (mut kept, mut cost): (Vec<Vec<Oriented>>, f64) = (Vec::new(), 0.0);
        for (c, h) in arms {
            if kept.len() == 2 || c.iter().any(|&(p, _)| used[p]) {
                continue;
            }
            for &(p, _) in &c {
                used[p] = true;
            }
            cost += 2.0 * (0.6 - h).max(0.0);
            kept.push(c);
        }
        (kept, cost)
    };
    // The legs first (an arm hanging to the hip cannot run on down a leg), or the arms first
    // (a leg cannot take an arm hanging past the hip): the cheaper.
    let mut legs_first = used.clone();
    let legs_a = chains(g, hip, &mut legs_first, 2, &[]);
    let (arms_a, cost_a) = arms_of(&mut legs_first);
    let mut arms_first = used.clone();
    let (arms_b, cost_b) = arms_of(&mut arms_first);
    let legs_b = chains(g, hip, &mut arms_first, 2, &[]);
    // What a reading with these limbs costs.
    let centre = hb.centre;
    let hip_at = g.nodes[hip];
    let cost_of = |legs: &[Vec<Oriented>], arms: &[Vec<Oriented>], arm_cost: f64, used: &[bool]| {
        let mut cost = 2.0 * gap / size + arm_cost;
        // Ink the reading leaves out.
        let unused: f64 = g.pieces.iter().zip(used).filter(|(_, &u)| !u).map(|(p, _)| p.length()).sum();
        cost += unused / size;
        // A leg goes away from the head.
        for leg in legs {
            let tip = g.nodes[end_node(*leg.last().expect("a chain has a piece"))];
            if tip.distance(centre) < hip_at.distance(centre) {
                cost += 1.0;
            }
        }
        // A leg is not much shorter than the torso (a foot at the end of a torso drawn on into
        // a leg is no leg).
        for leg in legs {
            cost += LEG_SHORT * (0.5 - chain_len(g, leg) / torso_len.max(1e-9)).max(0.0);
        }
        // No limb is many times the torso's length (an arm running on down a leg, a torso cut
        // short at a soft cut).
        for (limb, most) in arms.iter().map(|a| (a, ARM_LONG)).chain(legs.iter().map(|l| (l, LEG_LONG))) {
            cost += LIMB_LONG * (chain_len(g, limb) / torso_len.max(1e-9) - most).max(0.0);
        }
        // A torso much shorter than the head is a neck or a mark.
        if torso_len < 0.5 * hb.length() {
            cost += 1.0;
        }
        cost
    };
    let a_whole = !legs_a.is_empty() && !arms_a.is_empty();
    let b_whole = !legs_b.is_empty() && !arms_b.is_empty();
    let a_total = cost_of(&legs_a, &arms_a, cost_a, &legs_first);
    let b_total = cost_of(&legs_b, &arms_b, cost_b, &arms_first);
    let (legs, kept, cost, used) = if b_whole && (!a_whole || b_total < a_total) {
        (legs_b, arms_b, b_total, arms_first)
    } else {
        (legs_a, arms_a, a_total, legs_first)
    };
    let whole = !legs.is_empty() && !kept.is_empty();
    let on_face = on_face.to_vec();
    (
        Assembly {
            head,
            neck,
            torso: torso.to_vec(),
            arms: kept,
            legs,
            used,
            on_face,
            cost,
            rivals: Vec::new(),
        },
        whole,
    )
}

/// Whether piece `p` can be a link: not a dot, not a loop of its own.
fn link_like(g: &Graph, p: usize) -> bool {
    let piece = &g.pieces[p];
    piece.ends[0] != piece.ends[1] && piece.length() >= MIN_LINK * g.size
}

/// The shortest link, as a share of the figure's size.
const MIN_LINK: f64 = 0.03;

fn chain_len(g: &Graph, c: &[Oriented]) -> f64 {
    c.iter().map(|&(p, _)| g.pieces[p].length()).sum()
}

/// The chains of unused pieces from node `from`, longest first, at most `most`; each grows
/// on through the straightest unused piece at its far node, never through `stops`. Their
/// pieces are marked used.
fn chains(g: &Graph, from: usize, used: &mut [bool], most: usize, stops: &[usize]) -> Vec<Vec<Oriented>> {
    let reach = 0.08 * g.size;
    let mut all: Vec<Vec<Oriented>> = Vec::new();
    for (p, piece) in g.pieces.iter().enumerate() {
        if used[p] {
            continue;
        }
        let Some(e) = piece.end_at(from) else { continue };
        if !link_like(g, p) {
            continue;
        }
        // The straightest way on at each node, and at a node where two ways are about as
        // good (two knees drawn side by side meet at one), the second one too, a few times.
        let mut stack: Vec<(Vec<Oriented>, Vec<usize>)> = vec![(vec![(p, e)], vec![from])];
        let mut branches = 0;
        while let Some((chain, mut seen)) = stack.pop() {
            let &(last, le) = chain.last().expect("one at least");
            let lp = &g.pieces[last];
            let at = lp.ends[1 - le];
            if seen.contains(&at) || chain.len() >= MAX_CHAIN_PIECES {
                all.push(chain);
                continue;
            }
            // Through the hips only along its own stroke (an arm hanging past them), never on
            // down a leg.
            let stop = stops.contains(&at);
            seen.push(at);
            let incoming = -lp.leaving(1 - le, reach);
            let mut next: Vec<(bool, f64, usize, usize)> = g
                .pieces
                .iter()
                .enumerate()
                .filter(|(q, _)| !used[*q] && chain.iter().all(|c| c.0 != *q) && link_like(g, *q))
                .filter_map(|(q, qp)| {
                    let qe = qp.end_at(at)?;
                    let out = qp.leaving(qe, reach);
                    let turn = incoming.perp_dot(out).atan2(incoming.dot(out)).abs();
                    // The stroke's own next piece first: a limb drawn in one stroke goes on in
                    // it, whatever else meets there.
                    let own = qp.stroke == lp.stroke && (qp.from == lp.to || qp.to == lp.from);
                    (turn < CHAIN_TURN && (own || !stop)).then_some((!own, turn, q, qe))
                })
                .collect();
            next.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
            if next.is_empty() {
                all.push(chain);
                continue;
            }
            let ways = if !next[0].0 || next.len() < 2 || branches >= MAX_BRANCHES { 1 } else { 2 };
            branches += ways - 1;
            for &(_, _, q, qe) in next[..ways].iter().rev() {
                let mut c = chain.clone();
                c.push((q, qe));
                stack.push((c, seen.clone()));
            }
        }
    }
    // Every chain and each of its beginnings (a leg whose foot touches the other foot runs on
    // up the other leg): the set of at most `most` that share no piece and hold the most ink.
    let mut options: Vec<Vec<Oriented>> = Vec::new();
    for c in all {
        for k in 1..=c.len() {
            if !options.iter().any(|o| o[..] == c[..k]) {
                options.push(c[..k].to_vec());
            }
        }
    }
    let len = |c: &[Oriented]| chain_len(g, c);
    // The longest few only: a scribble meets itself at one node in dozens of pieces, and the
    // pairs of every chain there would take minutes.
    options.sort_by(|a, b| len(b).total_cmp(&len(a)));
    options.truncate(MAX_CHAIN_OPTIONS);
    let apart = |a: &[Oriented], b: &[Oriented]| a.iter().all(|x| b.iter().all(|y| x.0 != y.0));
    // What a set of chains holds, less what it breaks off the strokes it takes pieces of (a
    // leg that runs on into the other foot leaves the other leg in two).
    let score = |set: &[&[Oriented]]| {
        let held: f64 = set.iter().map(|c| len(c)).sum();
        let taken = |p: usize| set.iter().any(|c| c.iter().any(|x| x.0 == p));
        let strokes: Vec<usize> = set.iter().flat_map(|c| c.iter().map(|x| g.pieces[x.0].stroke)).collect();
        let broken: f64 = g
            .pieces
            .iter()
            .enumerate()
            .filter(|(q, p)| strokes.contains(&p.stroke) && !used[*q] && !taken(*q))
            .map(|(_, p)| p.length())
            .sum();
        held - BROKEN * broken
    };
    let mut best: (f64, Vec<usize>) = (0.0, Vec::new());
    for i in 0..options.len() {
        let one = score(&[&options[i]]);
        if one > best.0 + 1e-9 {
            best = (one, vec![i]);
        }
        if most < 2 {
            continue;
        }
        for j in i + 1..options.len() {
            if apart(&options[i], &options[j]) {
                // Two limbs of one figure are about as long: of equal sets, the even one (not a
                // leg running on through its foot into the other's).
                let uneven = (len(&options[i]) - len(&options[j])).abs();
                let two = score(&[&options[i], &options[j]]) - UNEVEN * uneven;
                if two > best.0 + 1e-9 {
                    best = (two, vec![i, j]);
                }
            }
        }
    }
    let mut out: Vec<Vec<Oriented>> = best.1.into_iter().map(|i| options[i].clone()).collect();
    out.sort_by(|a, b| len(b).total_cmp(&len(a)));
    for c in &out {
        for &(p, _) in c {
            used[p] = true;
        }
    }
    out
}
