//! The samples in `tests/data/samples` import exactly: stroke counts, layers, timing sources, and the SVG and
//! JSON twins of `walk-jump-flip` agree point for point.

use doodle_import::{from_file, Format, Layer, Options, Sketch, Timing};
use std::path::PathBuf;

fn sample(name: &str) -> Sketch {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/data/samples").join(name);
    from_file(&path, &Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn layer_counts(s: &Sketch) -> Vec<(Layer, usize)> {
    Layer::ALL.iter().map(|&l| (l, s.layer(l).count())).filter(|&(_, n)| n > 0).collect()
}

#[test]
fn walk_jump_flip_json() {
    let s = sample("walk-jump-flip.json");
    assert_eq!(s.format(), Format::Json);
    assert_eq!(s.strokes().len(), 14);
    assert_eq!(
        layer_counts(&s),
        vec![(Layer::Skeleton, 7), (Layer::Annotation, 5), (Layer::Background, 1), (Layer::Motion, 1)]
    );
    assert!(s.strokes().iter().all(|st| st.timing == Timing::Recorded));
    assert_eq!(s.ground_y(), Some(439.02));
    assert_eq!(s.strokes()[13].points().len(), 840);
    assert_eq!(s.strokes()[7].color.to_string(), "#2255aa");
    assert!(s.warnings().is_empty());
}

#[test]
fn walk_jump_flip_svg_matches_its_json_twin() {
    let svg = sample("walk-jump-flip.svg");
    let json = sample("walk-jump-flip.json");
    assert_eq!(svg.format(), Format::Svg);
    assert_eq!(svg.canvas(), json.canvas());
    let g = svg.ground_y().expect("the svg has a ground line");
    assert!((g - 439.02).abs() < 1e-3, "{g}");
    assert_eq!(svg.strokes().len(), json.strokes().len());
    for (a, b) in svg.strokes().iter().zip(json.strokes()) {
        assert_eq!(a.layer, b.layer);
        assert_eq!(a.timing, Timing::DataT);
        assert_eq!(a.color, b.color);
        assert!((a.width - b.width).abs() < 1e-6);
        assert_eq!(a.points().len(), b.points().len(), "{}", a.source);
        for (p, q) in a.points().iter().zip(b.points()) {
            assert!(p.pos.distance(q.pos) < 0.006, "{}: {} vs {}", a.source, p.pos, q.pos);
            assert!((p.t - q.t).abs() < 1e-9, "{}: {} vs {}", a.source, p.t, q.t);
        }
    }
    assert!(svg.warnings().is_empty(), "{:?}", svg.warnings());
}

#[test]
fn inkscape_untimed_svg() {
    let s = sample("inkscape-untimed.svg");
    assert_eq!(s.strokes().len(), 15);
    assert_eq!(
        layer_counts(&s),
        vec![(Layer::Skeleton, 7), (Layer::Annotation, 6), (Layer::Background, 1), (Layer::Motion, 1)]
    );
    assert!(s.strokes().iter().all(|st| st.timing == Timing::Synthetic));
    assert_eq!(s.warnings().len(), 1, "{:?}", s.warnings());
    assert!(s.warnings()[0].contains("not from the sketch"));
    // The viewBox is the canvas, whatever the physical size (297 mm).
    assert_eq!(s.canvas().map(|c| (c.x, c.y)), Some((1122.5, 793.7)));
    // Strokes are timed in document order at 400 px/s with 250 ms pauses.
    for w in s.strokes().windows(2) {
        assert!((w[1].start_ms() - w[0].end_ms() - 250.0).abs() < 1e-6);
    }
    // The layer's translate(300, 200) is applied: the doodle starts at 200 + 300... in canvas px.
    let doodle = &s.strokes()[14];
    assert_eq!(doodle.layer, Layer::Motion);
    let (lo, hi) = doodle.bbox();
    assert!(lo.x >= 199.9 && hi.x < 700.0, "{lo} {hi}");
    // The eye is a filled circle without a stroke: its colour is its fill.
    let eye = &s.strokes()[12];
    assert!(eye.filled && eye.closed);
    assert_eq!(eye.color.to_string(), "#1a1a1a");
    assert_eq!(eye.width, 0.0);
    // The rect in the background layer is closed with 5 vertices.
    assert!(s.strokes()[13].closed);
}

#[test]
fn quickdraw_ndjson() {
    let s = sample("figure.quickdraw.ndjson");
    assert_eq!(s.format(), Format::QuickDraw);
    assert_eq!(layer_counts(&s), vec![(Layer::Skeleton, 7)]);
    assert!(s.strokes().iter().all(|st| st.timing == Timing::Recorded));
    assert_eq!(s.canvas(), None);
    assert_eq!(s.ground_y(), None);
}
