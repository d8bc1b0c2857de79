//! The layers of a sketch whose file names none, read from the strokes themselves: which form
//! the figure, which decorate it, which one is the motion doodle (`docs/formats.md` §1).
//!
//! The order rule is tried first and kept where it reads: seven strokes that the paper's
//! seven-link labelling accepts, then decorations, and a last stroke that is a doodle. Any
//! other sketch is read from its shapes: the last stroke drawn is the doodle when it is long,
//! reaches the figure's lower half and lies mostly outside the figure; of the rest, the strokes
//! that the figure read from their pieces ([`super::topology`]) uses are the skeleton, the
//! others decorate it.

use super::infer::{reads_as_seven, MAX_FIGURE_STROKES};
use super::{pieces, topology};
use doodle_import::{Layer, LayerSource, Sketch, SKELETON_STROKES};
use glam::DVec2;

/// The sketch with its layers read from its strokes when its file gave none (and the order
/// rule does not read it); any other sketch as it is.
#[must_use]
pub fn sorted(sketch: Sketch) -> Sketch {
    if sketch.layer_source() != LayerSource::OrderRule {
        return sketch;
    }
    let read = layers_of(&sketch);
    match read {
        Some(layers) => sketch.with_layers(&layers, LayerSource::Read).unwrap_or(sketch),
        None => sketch,
    }
}

/// The layers read from the strokes, or none where the order rule's stand.
fn layers_of(sketch: &Sketch) -> Option<Vec<Layer>> {
    let pts: Vec<Vec<DVec2>> =
        sketch.strokes().iter().map(|s| s.points().iter().map(|p| p.pos).collect()).collect();
    let n = pts.len();
    if n == 0 {
        return None;
    }
    // The last stroke is part of the figure when the figure of all the strokes holds most of
    // it in links without leaving more of the others out than the figure without it does (a
    // doodle drawn across the figure is taken for its legs only at the cost of the real ones).
    // Where no figure can be read without it, it is not taken for a doodle: the error then
    // names every stroke.
    let all = figure_use(&pts, n);
    let without = if n >= 2 { figure_use(&pts, n - 1) } else { None };
    let part = all.as_ref().is_some_and(|all| {
        all.share >= FIGURE_SHARE
            && without.as_ref().is_none_or(|w| all.left_out <= w.left_out + LEFT_OUT_SLACK * all.size)
    });
    let doodle = without.is_some() && !part && is_doodle(&pts);
    // The order rule, where it reads: the first seven as the paper's links, the last a doodle
    // when there are more, and the figure read from the shapes none, or one of those seven.
    if n >= SKELETON_STROKES {
        let seven: Vec<(usize, Vec<DVec2>)> = (0..SKELETON_STROKES).map(|i| (i, pts[i].clone())).collect();
        let doodle_last = n > SKELETON_STROKES && is_doodle(&pts);
        let fits = if n == SKELETON_STROKES { !doodle } else { doodle_last };
        if fits && reads_as_seven(&seven) {
            let rest = if doodle_last { without.as_ref() } else { all.as_ref() };
            // The strokes show no more of a figure than the seven: none of the others in it.
            let within = rest.is_none_or(|f| f.in_figure.iter().skip(SKELETON_STROKES).all(|&f| !f));
            if within {
                return None;
            }
        }
    }
    let figure_n = if doodle { n - 1 } else { n };
    let mut layers = vec![Layer::Skeleton; n];
    if doodle {
        layers[n - 1] = Layer::Motion;
    }
    let figure = if doodle { without } else { all };
    if let Some(f) = figure {
        for (layer, used) in layers.iter_mut().zip(f.in_figure).take(figure_n) {
            if !used {
                *layer = Layer::Annotation;
            }
        }
    }
    Some(layers)
}

/// The figure read from some strokes.
struct FigureUse {
    /// Per stroke, whether it is in the figure (the head, or a piece of it in a link).
    in_figure: Vec<bool>,
    /// The share of the last stroke's length in links.
    share: f64,
    /// The length of the other strokes' ink left out of the links, px.
    left_out: f64,
    /// The figure's size, px.
    size: f64,
}

/// The figure read from the first `n` strokes.
fn figure_use(pts: &[Vec<DVec2>], n: usize) -> Option<FigureUse> {
    if n == 0 || n > MAX_FIGURE_STROKES {
        return None;
    }
    let strokes: Vec<(usize, Vec<DVec2>)> = (0..n).map(|i| (i, pts[i].clone())).collect();
    let (graph, heads) = pieces::graph_of(&strokes);
    if graph.pieces.len() > super::infer::MAX_PIECES {
        return None;
    }
    let a = topology::assemble(&graph, &heads, f64::INFINITY).ok()?;
    let linked = |k: usize| a.used[k] && !a.on_face[k];
    let in_figure: Vec<bool> = (0..n)
        .map(|i| i == a.head || graph.pieces.iter().enumerate().any(|(k, p)| p.stroke == i && linked(k)))
        .collect();
    let last = n - 1;
    let (mut used, mut all, mut left_out) = (0.0, 0.0, 0.0);
    for (k, p) in graph.pieces.iter().enumerate() {
        if p.stroke == last {
            all += p.length();
            if linked(k) {
                used += p.length();
            }
        } else if !a.used[k] {
            left_out += p.length();
        }
    }
    let share = if last == a.head {
        1.0
    } else if all > 0.0 {
        used / all
    } else {
        0.0
    };
    Some(FigureUse { in_figure, share, left_out, size: graph.size })
}

/// Whether the last of `pts` has a doodle's shape beside the figure the others draw: long,
/// reaching the figure's feet (the ground is near them).
fn is_doodle(pts: &[Vec<DVec2>]) -> bool {
    let (stroke, rest) = pts.split_last().expect("two strokes at least");
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for p in rest.iter().flatten() {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    if !lo.is_finite() || stroke.len() < 2 {
        return false;
    }
    let size = (hi - lo).max_element().max(1e-6);
    let length: f64 = stroke.windows(2).map(|w| w[0].distance(w[1])).sum();
    let lowest = stroke.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max);
    length >= DOODLE_LENGTH * size && lowest >= lo.y + DOODLE_LOW * (hi.y - lo.y)
}

/// A last stroke the figure holds this share of in its links is part of it...
const FIGURE_SHARE: f64 = 0.8;

/// ...unless the figure then leaves out more of the other strokes, by this share of its size,
/// than without it.
const LEFT_OUT_SLACK: f64 = 0.1;

/// A doodle is at least this long, in figure sizes.
const DOODLE_LENGTH: f64 = 0.4;

/// A doodle reaches this far down the figure's box (its feet, near the ground).
const DOODLE_LOW: f64 = 0.75;
