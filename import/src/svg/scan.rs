//! The first pass over the SVG's XML: find the shape elements, their layers and `data-*`
//! attributes, and give each a unique `id`, so that usvg's paths can be matched back to the
//! elements they came from. usvg drops `data-*` attributes but keeps ids.

use super::geom;
use crate::error::ImportError;
use crate::options::Options;
use crate::sketch::{Layer, Source, MAX_SHAPE_LENGTH};
use roxmltree::{Document, Node};
use std::collections::{HashMap, HashSet};
use std::ops::Range;

/// The SVG namespace.
pub const SVG_NS: &str = "http://www.w3.org/2000/svg";
/// The Inkscape namespace, for `inkscape:label`.
pub const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// The shape elements that become strokes.
pub const SHAPE_TAGS: [&str; 7] = ["path", "polyline", "polygon", "line", "rect", "circle", "ellipse"];

/// Containers whose content is never drawn by itself.
const NON_RENDERING: [&str; 8] =
    ["defs", "clipPath", "mask", "marker", "pattern", "symbol", "linearGradient", "radialGradient"];

/// One shape element of the document.
pub struct Shape<'a, 'i> {
    /// The element.
    pub node: Node<'a, 'i>,
    /// Its tag.
    pub tag: &'static str,
    /// Index among the shape elements in document order.
    pub index: usize,
    /// Drawn as part of the picture (not inside `defs`, `clipPath`, `marker`, …).
    pub drawable: bool,
    /// The layer of its nearest layer-named ancestor `g`.
    pub group_layer: Option<Layer>,
}

impl Shape<'_, '_> {
    /// Where the element is, as strokes name it.
    #[must_use]
    pub fn source(&self) -> Source {
        source(self.tag, self.index, self.node)
    }

    /// The element as a person would find it: `<path id="arm">` or its index.
    #[must_use]
    pub fn describe(&self) -> String {
        self.source().to_string()
    }
}

/// What the first pass found.
pub struct Scan<'a, 'i> {
    /// Every shape element in document order.
    pub shapes: Vec<Shape<'a, 'i>>,
    /// `key` → index in `shapes`.
    pub by_key: HashMap<String, usize>,
    /// The document text with the ids added and `use` elements removed, for usvg.
    pub text: String,
    /// The `use` elements removed (their instances are not strokes).
    pub removed_uses: usize,
    /// The index in `shapes` of the element with `id="ground"`.
    pub ground: Option<usize>,
}

/// Walks the document once, without recursion.
pub fn scan<'a, 'i>(doc: &'a Document<'i>, text: &str, opts: &Options) -> Result<Scan<'a, 'i>, ImportError> {
    let all_ids: HashSet<&str> = doc.descendants().filter_map(|n| n.attribute("id")).collect();
    let mut prefix = String::from("md-shape-");
    while all_ids.iter().any(|id| id.starts_with(prefix.as_str())) {
        prefix.push('x');
    }

    let mut shapes = Vec::new();
    let mut by_key = HashMap::new();
    let mut edits: Vec<(Range<usize>, String)> = Vec::new();
    let mut removed_uses = 0;
    let mut ground = None;
    // Pieces of every shape, each at least one point once flattened.
    let mut pieces = 0usize;

    // (node, depth, inside a non-rendering container, nearest group layer)
    let mut stack = vec![(doc.root_element(), 1u32, false, None::<Layer>)];
    while let Some((node, depth, hidden, layer)) = stack.pop() {
        if depth > opts.max_svg_depth {
            return Err(ImportError::Limit {
                what: "SVG elements nested too deep".into(),
                limit: u64::from(opts.max_svg_depth),
            });
        }
        // As usvg takes them: an element without a namespace is SVG too (a file that forgot
        // its `xmlns` is still drawn, and its shapes must be checked before usvg builds them).
        let is_svg = matches!(node.tag_name().namespace(), None | Some(SVG_NS));
        let name = node.tag_name().name();
        let mut hidden = hidden;
        let mut layer = layer;
        if is_svg {
            if name == "use" {
                edits.push((node.range(), String::new()));
                removed_uses += 1;
                continue;
            }
            if NON_RENDERING.contains(&name) {
                hidden = true;
            }
            if name == "marker" {
                // usvg draws a marker's content again at every vertex of every path that names
                // it: a few hundred KB make gigabytes. Its shapes are never strokes, so usvg
                // does not see it (they are still counted, so that shapes keep their numbers).
                edits.push((node.range(), String::new()));
            }
            if name == "svg" && depth > 1 {
                check_viewport_size(node)?;
            }
            if name == "g" {
                let label = node.attribute((INKSCAPE_NS, "label")).and_then(Layer::from_group_name);
                let by_id = node.attribute("id").and_then(Layer::from_group_name);
                if let Some(l) = label.or(by_id) {
                    layer = Some(l);
                }
            }
            if let Some(&tag) = SHAPE_TAGS.iter().find(|&&t| t == name) {
                let index = shapes.len();
                pieces = pieces.saturating_add(check_geometry_size(node, tag, index, opts)?);
                if pieces > opts.max_points_total {
                    return Err(ImportError::Limit {
                        what: format!(
                            "the shapes up to {} make at least {pieces} points",
                            source(tag, index, node)
                        ),
                        limit: opts.max_points_total as u64,
                    });
                }
                let key = match node.attribute_node("id") {
                    Some(attr) if !by_key.contains_key(attr.value()) => attr.value().to_string(),
                    Some(attr) => {
                        let key = format!("{prefix}{index}");
                        edits.push((attr.range_value(), key.clone()));
                        key
                    }
                    None => {
                        let key = format!("{prefix}{index}");
                        let at = name_end(text, node.range().start);
                        edits.push((at..at, format!(" id=\"{key}\"")));
                        key
                    }
                };
                if node.attribute("id") == Some("ground") && ground.is_none() {
                    ground = Some(index);
                }
                by_key.insert(key, index);
                shapes.push(Shape { node, tag, index, drawable: !hidden, group_layer: layer });
            }
        }
        // Children pushed in reverse so that they pop in document order.
        let children: Vec<_> = node.children().filter(Node::is_element).collect();
        for child in children.into_iter().rev() {
            stack.push((child, depth + 1, hidden, layer));
        }
    }
    Ok(Scan { shapes, by_key, text: apply_edits(text, edits), removed_uses, ground })
}

/// Refuses geometry that must flatten to more points than a stroke may have, or that is so
/// large that building its curves would take unbounded time or memory, before usvg spends
/// time on it: every path segment takes at most 7 numbers and gives at least one point, and an
/// arc as many cubics as the sixth root of its radius. Gives the pieces the shape is built of.
fn check_geometry_size(node: Node, tag: &str, index: usize, opts: &Options) -> Result<usize, ImportError> {
    let too_many = |attr: &str, points: usize| ImportError::Limit {
        what: format!("{}: {attr} has at least {points} points", source(tag, index, node)),
        limit: opts.max_points_per_stroke as u64,
    };
    match tag {
        "path" => {
            let Some(d) = node.attribute("d") else { return Ok(0) };
            let min_points = count_numbers(d) / 7;
            if min_points > opts.max_points_per_stroke {
                return Err(too_many("d", min_points));
            }
            let cost = geom::path_cost(d);
            if cost.widest_arc > MAX_SHAPE_LENGTH || cost.widest_arc.is_nan() {
                return Err(ImportError::Limit {
                    what: format!(
                        "{}: d has an arc {:.3e} px in radius",
                        source(tag, index, node),
                        cost.widest_arc
                    ),
                    limit: MAX_SHAPE_LENGTH as u64,
                });
            }
            if cost.pieces > opts.max_points_per_stroke {
                return Err(too_many("d", cost.pieces));
            }
            return Ok(cost.pieces);
        }
        "polyline" | "polygon" => {
            let Some(points) = node.attribute("points") else { return Ok(0) };
            let min_points = count_numbers(points) / 2;
            if min_points > opts.max_points_per_stroke {
                return Err(too_many("points", min_points));
            }
        }
        "rect" | "circle" | "ellipse" => {
            check_sizes(node, &source(tag, index, node).to_string())?;
            return Ok(shape_pieces(node, tag));
        }
        _ => {}
    }
    Ok(0)
}

/// The pieces usvg builds a `rect`, `circle` or `ellipse` of, at least: its four sides, and
/// its quarter arcs by the radius where that is in px (else as the smallest arc).
fn shape_pieces(node: Node, tag: &str) -> usize {
    let px = |attr: &str| {
        let length = node.attribute(attr)?.trim().parse::<svgtypes::Length>().ok()?;
        matches!(length.unit, svgtypes::LengthUnit::None | svgtypes::LengthUnit::Px)
            .then_some(length.number.abs())
    };
    // A radius left out (or `auto`) is the other one.
    let rx_ry = || match (px("rx"), px("ry")) {
        (Some(x), Some(y)) => Some(x.max(y)),
        (x, y) => x.or(y),
    };
    let radius = match tag {
        "circle" => px("r"),
        "ellipse" => rx_ry(),
        _ if node.has_attribute("rx") || node.has_attribute("ry") => {
            // Corners are cut to half the sides.
            let half = px("width").zip(px("height")).map(|(w, h)| w.min(h) / 2.0);
            rx_ry().zip(half).map(|(r, half)| r.min(half))
        }
        _ => return 4,
    };
    let arcs = if tag == "rect" { 4 } else { 0 };
    arcs + 4 * geom::quarter_arc_cubics(radius.unwrap_or(0.0))
}

/// A nested `svg`'s viewport, which its content's percentages are of.
fn check_viewport_size(node: Node) -> Result<(), ImportError> {
    let place = format!("<svg> nested at line {}", node.document().text_pos_at(node.range().start).row);
    check_sizes(node, &place)?;
    let view_box = node.attribute("viewBox").and_then(|v| v.parse::<svgtypes::ViewBox>().ok());
    if let Some(v) = view_box {
        if [v.x, v.y, v.w, v.h].iter().any(|n| n.abs() > MAX_SHAPE_LENGTH || n.is_nan()) {
            return Err(ImportError::Limit {
                what: format!("{place}: viewBox=\"{}\"", node.attribute("viewBox").unwrap_or_default()),
                limit: MAX_SHAPE_LENGTH as u64,
            });
        }
    }
    Ok(())
}

/// The sizes a shape's arcs are built from (`width`, `height`, `r`, `rx`, `ry`): at most
/// [`MAX_SHAPE_LENGTH`], and not in `em` or `ex`, whose font size can grow without bound
/// down the tree (and from CSS), out of this pass's sight.
fn check_sizes(node: Node, place: &str) -> Result<(), ImportError> {
    for attr in ["width", "height", "r", "rx", "ry"] {
        let Some(value) = node.attribute(attr) else { continue };
        let Ok(length) = value.trim().parse::<svgtypes::Length>() else { continue };
        if length.number.abs() > MAX_SHAPE_LENGTH || length.number.is_nan() {
            return Err(ImportError::Limit {
                what: format!("{place}: {attr}=\"{value}\""),
                limit: MAX_SHAPE_LENGTH as u64,
            });
        }
        if matches!(length.unit, svgtypes::LengthUnit::Em | svgtypes::LengthUnit::Ex) {
            return Err(ImportError::Element {
                element: place.to_string(),
                message: format!(
                    "{attr}=\"{value}\": a size in em or ex is not read; give it in px or user units"
                ),
            });
        }
    }
    Ok(())
}

fn source(tag: &str, index: usize, node: Node) -> Source {
    Source::SvgElement { tag: tag.to_string(), index, id: node.attribute("id").map(str::to_string) }
}

/// Counts runs of digits: a lower bound on the numbers in an SVG number list.
fn count_numbers(text: &str) -> usize {
    let mut count = 0;
    let mut in_number = false;
    for b in text.bytes() {
        let digit = b.is_ascii_digit() || b == b'.';
        if digit && !in_number {
            count += 1;
        }
        in_number = digit;
    }
    count
}

/// The byte offset just after the tag name of the start tag at `lt` (the `<`).
fn name_end(text: &str, lt: usize) -> usize {
    let rest = &text.as_bytes()[lt + 1..];
    let len =
        rest.iter().position(|b| b.is_ascii_whitespace() || *b == b'/' || *b == b'>').unwrap_or(rest.len());
    lt + 1 + len
}

/// Applies non-overlapping edits; an edit that overlaps an earlier one (only possible for
/// elements produced by DTD entities, which share source text) is skipped.
fn apply_edits(text: &str, mut edits: Vec<(Range<usize>, String)>) -> String {
    edits.sort_by_key(|(r, _)| (r.start, r.end));
    let mut out = String::with_capacity(text.len() + edits.len() * 24);
    let mut pos = 0;
    for (range, replacement) in edits {
        if range.start < pos || range.end > text.len() {
            continue;
        }
        out.push_str(&text[pos..range.start]);
        out.push_str(&replacement);
        pos = range.end;
    }
    out.push_str(&text[pos..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan_text(text: &str) -> (Vec<(String, bool, Option<Layer>)>, String) {
        let doc = Document::parse(text).unwrap();
        let s = scan(&doc, text, &Options::default()).unwrap();
        let key_of = |i: usize| s.by_key.iter().find(|(_, &v)| v == i).map(|(k, _)| k.clone()).unwrap();
        let shapes = s.shapes.iter().map(|sh| (key_of(sh.index), sh.drawable, sh.group_layer)).collect();
        (shapes, s.text)
    }

    #[test]
    fn ids_added_and_duplicates_renamed() {
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0L1 1"/><path id="a" d=""/><path id="a"/><use href="#a"/></svg>"##;
        let (shapes, text) = scan_text(svg);
        let keys: Vec<_> = shapes.iter().map(|s| s.0.as_str()).collect();
        assert_eq!(keys, vec!["md-shape-0", "a", "md-shape-2"]);
        assert!(text.contains(r#"<path id="md-shape-0" d="M0 0L1 1"/>"#), "{text}");
        assert!(text.contains(r#"<path id="md-shape-2"/>"#), "{text}");
        assert!(!text.contains("<use"), "{text}");
        Document::parse(&text).unwrap();
    }

    #[test]
    fn layers_from_groups_and_hidden_containers() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape">
          <g inkscape:label="Annotations" id="layer9"><g id="x"><circle r="1"/></g></g>
          <g id="MOTION"><line/></g><defs><rect/></defs></svg>"#;
        let (shapes, _) = scan_text(svg);
        assert_eq!(shapes[0].2, Some(Layer::Annotation));
        assert_eq!(shapes[1].2, Some(Layer::Motion));
        assert!(shapes[0].1 && shapes[1].1 && !shapes[2].1);
    }

    #[test]
    fn prefix_avoids_existing_ids() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg"><g id="md-shape-0"/><path/></svg>"#;
        let (shapes, _) = scan_text(svg);
        assert_eq!(shapes[0].0, "md-shape-x0");
    }
}
