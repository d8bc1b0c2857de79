//! Which link an annotation stroke rides on: crossed through its middle, on the face, held
//! by an outline, or nearest along it. The inference records each mark's link with it; the
//! character's binding reads that.

use super::fit::polygon_area;
use super::joint::Joints;
use super::link::{bone, Link, LinkRole};
use glam::DVec2;

/// The link (its index in `links`) `points` are nearest on average.
pub(crate) fn closest_link(points: &[DVec2], links: &[Link]) -> usize {
    let n = points.len().max(1) as f64;
    // Links in order of a lower bound on their mean distance (to their boxes, which hold their
    // strokes); the exact mean is needed only while the bound is below the best so far.
    let mut order: Vec<(f64, usize)> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (points.iter().map(|&p| l.fit.distance_to_box(p)).sum::<f64>() / n, i))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut best = (f64::INFINITY, usize::MAX, LinkRole::Torso as usize);
    for (bound, i) in order {
        if bound > best.0 {
            break;
        }
        let link = &links[i];
        let d = points.iter().map(|&p| link.fit.distance_to_stroke(p)).sum::<f64>() / n;
        // Ties go to the earlier link, as a plain scan in link order would have it.
        if d < best.0 || (d == best.0 && i < best.1) {
            best = (d, i, i);
        }
    }
    best.2
}

/// The link an annotation stroke belongs to (its index in `links`), and the other reading when the drawing allows
/// two (a mark on the face that a limb held over the face crosses):
/// - one that the open stroke crosses steeply right through its middle, away from the link's
///   ends, its centre on the link's axis (a belt across the torso, a cuff across the forearm);
///   of several, the one crossed nearest the middle and whose width the stroke spans best;
///   on the face (inside the head's outline) only a forearm crossed square claims it (a cuff
///   on a hand held to the face; a limb over the face crosses a mouth at any angle);
/// - else the head, for a mark on the face;
/// - else the innermost link whose closed outline holds most of the stroke;
/// - else the link nearest along the stroke, a stroke drawn along a link counting nearer it
///   than one it meets at an angle.
pub(crate) fn annotation_link(points: &[DVec2], links: &[Link], joints: &Joints) -> (usize, Option<usize>) {
    if points.len() < 2 {
        return (closest_link(points, links), None);
    }
    // Arc length at each point, to place crossings along the stroke.
    let mut along = vec![0.0];
    for w in points.windows(2) {
        along.push(along[along.len() - 1] + w[0].distance(w[1]));
    }
    let total = along[along.len() - 1].max(1e-9);
    let centre = points.iter().copied().sum::<DVec2>() / points.len() as f64;
    let chord = points[points.len() - 1] - points[0];
    // A ring or a dot (an eye) closes on itself: it has no middle to be crossed at.
    let ring = chord.length() < 0.3 * total;
    let closed = |link: &Link| link.fit.closes();
    // A face mark: mostly inside the head's outline. A limb held over the face crosses such
    // marks by chance, at any angle; one drawn across the limb crosses it square.
    let head_at = links.iter().position(|l| l.role == LinkRole::Head).unwrap_or(0);
    let on_face = links.iter().find(|l| l.role == LinkRole::Head).is_some_and(|head| {
        closed(head)
            && points.iter().filter(|&&p| head.fit.holds(p)).count() as f64
                >= FACE_SHARE * points.len() as f64
    });
    // The best crossing (score, link), and the best of those that may claim a face mark.
    let mut crossed: Option<(f64, usize)> = None;
    let mut square: Option<(f64, usize)> = None;
    for (li, link) in links.iter().enumerate().filter(|(_, l)| l.role != LinkRole::Head && !ring) {
        // The link's axis (a line's own course, an outline's middle) crossed through, not only
        // near an end: the stroke's centre is on it. (A head's axis means little: it is round.)
        let f = &link.fit;
        let t = (centre - f.centre).dot(f.major).clamp(-f.half_length, f.half_length);
        if centre.distance(f.centre + f.major * t) > 0.25 * total + f.half_width {
            continue;
        }
        // An outline's middle is its bone, from joint to joint, where the box's axis may lie off
        // it (a belly drawn on one side).
        let (a, b) = bone(link.role);
        let axis: Vec<DVec2> = if closed(link) { vec![joints[a], joints[b]] } else { f.samples.clone() };
        let mut axis_along = vec![0.0];
        for v in axis.windows(2) {
            axis_along.push(axis_along[axis_along.len() - 1] + v[0].distance(v[1]));
        }
        let axis_total = axis_along[axis_along.len() - 1].max(1e-9);
        // A mark drawn across a link spans about its width: an outline's own, a line's as a
        // limb's usually is. Of two links crossing it (a forearm lying along the torso, both
        // through the belt), the one whose width it spans better claims it.
        let span = if closed(link) { 2.0 * f.half_width } else { SPAN_OF_LENGTH * f.length() };
        let misfit = (total / span.max(1e-9)).ln().abs();
        for (k, w) in points.windows(2).enumerate() {
            for (i, v) in axis.windows(2).enumerate() {
                let across = chord.normalize_or_zero().perp_dot((v[1] - v[0]).normalize_or_zero()).abs();
                if across < ACROSS {
                    continue;
                }
                if let Some(u) = crossing(w[0], w[1], v[0], v[1]) {
                    // Not where the link ends: a mark starting there (laces at the ankle) is
                    // on the next link.
                    let x = w[0] + (w[1] - w[0]) * u;
                    let on_axis = (axis_along[i] + v[0].distance(x)) / axis_total;
                    if (2.0 * on_axis - 1.0).abs() > LINK_END {
                        continue;
                    }
                    let off = ((along[k] + u * w[0].distance(w[1])) / total - 0.5).abs();
                    // A drawn line wavers by about its box's half width: a short mark (a cuff)
                    // is crossed off its middle by that much.
                    let off = if closed(link) { off } else { (off - f.half_width / total).max(0.0) };
                    let score = off + SPAN_WEIGHT * misfit;
                    if off >= CENTRED {
                        continue;
                    }
                    if crossed.is_none_or(|(s, _)| score < s) {
                        crossed = Some((score, li));
                    }
                    // On the face only a forearm claims a mark, at the wrist (a cuff, a
                    // watch); an upper arm over the face crosses the face's marks.
                    if across >= ACROSS_ON_FACE
                        && link.role == LinkRole::LowerArm
                        && square.is_none_or(|(s, _)| score < s)
                    {
                        square = Some((score, li));
                    }
                }
            }
        }
    }
    // Crossed right through its middle: that link's, whatever outline holds it; on the face,
    // crossed square (and then the face is the other reading).
    if let Some((_, role)) = if on_face { square } else { crossed } {
        return (role, on_face.then_some(head_at));
    }
    if on_face {
        return (head_at, crossed.map(|(_, role)| role));
    }
    let mut inside: Option<(f64, usize)> = None;
    for (li, link) in links.iter().enumerate().filter(|(_, l)| closed(l)) {
        let within = points.iter().filter(|&&p| link.fit.holds(p)).count();
        if within * 5 >= points.len() * 4 {
            let area = polygon_area(&link.fit.samples);
            if inside.is_none_or(|(a, _)| area < a) {
                inside = Some((area, li));
            }
        }
    }
    if let Some((_, role)) = inside {
        return (role, None);
    }
    // Else the nearest, where a line drawn along a link (laces along a foot) is nearer that
    // link than one it meets at an angle (the shin above the laces).
    let n = points.len() as f64;
    let long = chord.length() > 0.5 * total;
    let mut best = (f64::INFINITY, LinkRole::Torso as usize);
    for (li, link) in links.iter().enumerate() {
        let mean = points.iter().map(|&p| link.fit.distance_to_stroke(p)).sum::<f64>() / n;
        let across = if long { chord.normalize().perp_dot(link.fit.major).abs() } else { 0.0 };
        let score = mean * (1.0 + ALONG_WEIGHT * across);
        if score < best.0 {
            best = (score, li);
        }
    }
    (best.1, None)
}

/// How near the middle of an annotation stroke, as a fraction of its length, a link must cross
/// it to claim it over an outline that holds it.
const CENTRED: f64 = 0.2;

/// How much nearer a link a mark drawn along it counts than one drawn square to it: the
/// distance times 1 along, 1 + this square.
const ALONG_WEIGHT: f64 = 4.0;

/// How far along a link from its middle (a share of its half length) a crossing counts.
const LINK_END: f64 = 0.85;

/// How steeply (the sine of the angle) a mark must cross a link's axis to be drawn across it:
/// anywhere (49°), and on the face (58°).
const ACROSS: f64 = 0.75;
const ACROSS_ON_FACE: f64 = 0.85;

/// The share of a mark inside the head's outline that makes it a face mark.
const FACE_SHARE: f64 = 0.6;

/// The width a line link is taken to have, as a share of its length, for a mark across it.
const SPAN_OF_LENGTH: f64 = 0.3;

/// How much a mark's length against the width of the link crossing it counts, beside how near
/// its middle the crossing is (per unit of log ratio).
const SPAN_WEIGHT: f64 = 0.2;

/// Where segment `a`–`b` crosses segment `c`–`d`, as a fraction along `a`–`b`.
fn crossing(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> Option<f64> {
    super::pieces::crossing(a, b, c, d).map(|(u, _)| u)
}

/// For each vertex of an annotation: the link (index in `links`) before and after the nearest change of closest
/// link along the stroke, and how far (0..1) it has blended into the second, over `blend` px
/// of arc length either side of the change.
pub(crate) fn blend_roles(
    pts: &[DVec2],
    links: &[Link],
    around: usize,
    blend: f64,
) -> Vec<(usize, usize, f64)> {
    // Only the stroke's own link and those joined to it: a strand of hair that reaches down
    // beside the shoulder rides the head, not the arm.
    let near: Vec<usize> =
        (0..links.len()).filter(|&i| i == around || joined(&links[i], &links[around])).collect();
    let subset: Vec<Link> = near.iter().map(|&i| links[i].clone()).collect();
    let own: Vec<usize> = pts.iter().map(|&p| near[closest_link(&[p], &subset)]).collect();
    let arc = super::fit::arc_lengths(pts);
    let changes: Vec<(f64, usize, usize)> = (1..pts.len())
        .filter(|&k| own[k] != own[k - 1])
        .map(|k| ((arc[k] + arc[k - 1]) / 2.0, own[k - 1], own[k]))
        .collect();
    // The changes are in arc order: the nearest is one of the two around the vertex (the
    // first of equals, as a scan would pick), found by bisection.
    let nearest = |x: f64| {
        let i = changes.partition_point(|c| c.0 < x);
        let below = i.checked_sub(1).map(|j| changes.partition_point(|c| c.0 < changes[j].0));
        match (below, changes.get(i)) {
            (Some(j), Some(above)) if (above.0 - x).abs() < (x - changes[j].0).abs() => Some(above),
            (Some(j), _) => Some(&changes[j]),
            (None, above) => above,
        }
    };
    (0..pts.len())
        .map(|k| match nearest(arc[k]) {
            Some(&(at, a, b)) if (arc[k] - at).abs() < blend && blend > 0.0 => {
                (a, b, (0.5 + 0.5 * (arc[k] - at) / blend).clamp(0.0, 1.0))
            }
            _ => (own[k], own[k], 0.0),
        })
        .collect()
}

/// Whether two links are joined end to end: the head and the torso, the torso and an upper
/// limb, an upper limb and its lower one, a shin and its foot, each limb on its own side.
fn joined(a: &Link, b: &Link) -> bool {
    use LinkRole::{Foot, Head, LowerArm, LowerLeg, Torso, UpperArm, UpperLeg};
    let body = |l: &Link| matches!(l.role, Head | Torso);
    let pair = |x: LinkRole, y: LinkRole| {
        matches!(
            (x, y),
            (Head, Torso)
                | (Torso, UpperArm)
                | (Torso, UpperLeg)
                | (UpperArm, LowerArm)
                | (UpperLeg, LowerLeg)
                | (LowerLeg, Foot)
        )
    };
    (pair(a.role, b.role) || pair(b.role, a.role)) && (body(a) || body(b) || a.side == b.side)
}
