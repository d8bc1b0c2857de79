//! SVG specifics of `docs/formats.md` §3, one case each.

use doodle_import::{from_bytes, ImportError, Layer, Options, Sketch, Timing};
use glam::DVec2;

fn svg(body: &str) -> String {
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"400\" height=\"300\">{body}</svg>")
}

fn read(body: &str) -> Sketch {
    from_bytes(svg(body).as_bytes(), &Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn error(body: &str) -> String {
    match from_bytes(svg(body).as_bytes(), &Options::default()) {
        Ok(s) => panic!("expected an error, got {} strokes", s.strokes().len()),
        Err(e) => e.to_string(),
    }
}

fn close(a: DVec2, b: DVec2) -> bool {
    a.distance(b) < 1e-3
}

#[test]
fn transforms_are_applied() {
    let s = read(
        r##"<g transform="translate(100 50)"><g transform="rotate(90)">
           <path stroke="#000" transform="scale(2)" d="M0 0 L10 0"/></g></g>"##,
    );
    let p = s.strokes()[0].points();
    assert!(close(p[0].pos, DVec2::new(100.0, 50.0)), "{}", p[0].pos);
    assert!(close(p[1].pos, DVec2::new(100.0, 70.0)), "{}", p[1].pos);
    // Width scales with the transform.
    assert!((s.strokes()[0].width - 2.0).abs() < 1e-6);
}

#[test]
fn every_shape_element_is_a_stroke() {
    let s = read(
        r##"<g stroke="#000" fill="none">
        <path d="M0 0 L1 1"/><polyline points="0,0 5,5 9,0"/><polygon points="0,0 5,5 9,0"/>
        <line x1="0" y1="0" x2="3" y2="4"/><rect x="1" y="1" width="5" height="5"/>
        <circle cx="50" cy="50" r="10"/><ellipse cx="50" cy="50" rx="20" ry="5"/></g>"##,
    );
    assert_eq!(s.strokes().len(), 7);
    assert!(s.strokes()[2].closed && !s.strokes()[1].closed);
    // The polygon closes back to its start.
    assert_eq!(s.strokes()[2].points().len(), 4);
    // A circle flattens within 0.25 px of its radius.
    for p in s.strokes()[5].points() {
        let r = p.pos.distance(DVec2::new(50.0, 50.0));
        assert!((r - 10.0).abs() < 0.26, "{r}");
    }
}

#[test]
fn viewbox_is_the_canvas() {
    let text = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200mm" height="100mm" viewBox="10 20 400 200">
        <path stroke="#000" d="M10 20 L410 220"/></svg>"##;
    let s = from_bytes(text.as_bytes(), &Options::default()).unwrap();
    assert_eq!(s.canvas(), Some(DVec2::new(400.0, 200.0)));
    let p = s.strokes()[0].points();
    assert!(close(p[0].pos, DVec2::new(10.0, 20.0)), "{}", p[0].pos);
    assert!(close(p[1].pos, DVec2::new(410.0, 220.0)), "{}", p[1].pos);
}

#[test]
fn data_t_times_vertices_and_interpolates_curves() {
    let s = read(r##"<path stroke="#000" d="M0 0 L100 0 Q 150 50 200 0" data-t="0, 100 300"/>"##);
    let st = &s.strokes()[0];
    assert_eq!(st.timing, Timing::DataT);
    assert_eq!(st.points()[1].t, 100.0);
    assert_eq!(st.end_ms(), 300.0);
    let inner: Vec<f64> = st.points()[2..st.points().len() - 1].iter().map(|p| p.t).collect();
    assert!(!inner.is_empty() && inner.iter().all(|&t| t > 100.0 && t < 300.0), "{inner:?}");
    assert!(inner.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn data_t_count_mismatch_names_the_element() {
    let e = error(r##"<path id="arm" stroke="#000" d="M0 0 L1 1 L2 2" data-t="0 1"/>"##);
    assert_eq!(e, "<path id=\"arm\">: data-t has 2 times, but the shape has 3 vertices");
    let e = error(r##"<line stroke="#000" x2="9"/><path stroke="#000" d="M0 0 L1 1" data-t="0 1 2"/>"##);
    assert_eq!(
        e,
        "<path> (shape element #1, no id): data-t has more than 2 times, but the shape has 2 vertices"
    );
    let e = error(r##"<path id="p" stroke="#000" d="M0 0 L1 1" data-t="5 4"/>"##);
    assert!(e.contains("time 1 (4 ms) is before time 0 (5 ms)"), "{e}");
    let e = error(r##"<path id="p" stroke="#000" d="M0 0 L1 1" data-t="0 NaN"/>"##);
    assert!(e.contains("is not a number"), "{e}");
}

#[test]
fn start_and_duration() {
    let s = read(r##"<path stroke="#000" d="M0 0 L30 0 L30 10" data-start="1000" data-duration="400"/>"##);
    let st = &s.strokes()[0];
    assert_eq!(st.timing, Timing::StartDuration);
    assert_eq!(st.start_ms(), 1000.0);
    assert_eq!(st.points()[1].t, 1300.0);
    assert_eq!(st.end_ms(), 1400.0);
    let e = error(r##"<path id="q" stroke="#000" d="M0 0 L1 1" data-start="3"/>"##);
    assert_eq!(e, "<path id=\"q\">: has data-start but no data-duration");
}

#[test]
fn layers_from_attributes_and_groups() {
    let s = read(
        r##"<g id="Skeleton"><path stroke="#000" d="M0 0L1 1"/>
            <path data-layer="water" stroke="#000" d="M0 0L1 1"/></g>
            <g id="layer7" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" inkscape:label="Annotations">
            <g><path stroke="#000" d="M0 0L1 1"/></g></g>"##,
    );
    let layers: Vec<Layer> = s.strokes().iter().map(|st| st.layer).collect();
    assert_eq!(layers, vec![Layer::Skeleton, Layer::Water, Layer::Annotation]);
}

#[test]
fn mixed_layers_name_the_first_stroke_without_one() {
    let e = error(
        r##"<g id="motion"><path stroke="#000" d="M0 0L1 1"/></g><path id="loose" stroke="#000" d="M0 0L1 1"/>"##,
    );
    assert_eq!(
        e,
        "<path id=\"loose\"> has no layer, but other strokes do: give every stroke a layer, or none"
    );
    let e = error(r##"<path data-layer="sky" stroke="#000" d="M0 0L1 1"/>"##);
    assert!(e.contains("unknown layer \"sky\""), "{e}");
}

#[test]
fn order_rule_without_layers() {
    let body: String = (0..10).map(|i| format!("<path stroke=\"#000\" d=\"M{i} 0L{i} 9\"/>")).collect();
    let s = read(&body);
    let layers: Vec<Layer> = s.strokes().iter().map(|st| st.layer).collect();
    assert_eq!(&layers[..7], &[Layer::Skeleton; 7]);
    assert_eq!(&layers[7..], &[Layer::Annotation, Layer::Annotation, Layer::Motion]);
}

#[test]
fn ground_element_is_the_ground_not_a_stroke() {
    let s = read(
        r##"<line id="ground" x1="0" y1="250" x2="400" y2="250" stroke="#999"/><path stroke="#000" d="M0 0L1 1"/>"##,
    );
    assert_eq!(s.strokes().len(), 1);
    assert!((s.ground_y().unwrap() - 250.0).abs() < 1e-4);
    let s = read(r##"<line id="ground" x1="0" y1="20" x2="400" y2="20" stroke="none"/>"##);
    assert!((s.ground_y().unwrap() - 20.0).abs() < 1e-4, "an invisible ground line still counts");
    let s = read(r##"<path id="ground" d="M0 100 L100 100 L200 200" stroke="#999"/>"##);
    // Mean y along the length.
    let expected = (100.0 * 100.0 + 141.421356 * 150.0) / (100.0 + 141.421356);
    assert!((s.ground_y().unwrap() - expected).abs() < 1e-3);
}

#[test]
fn hidden_and_non_rendered_shapes_are_not_strokes() {
    let s = read(
        r##"<defs><path id="d" stroke="#000" d="M0 0L1 1"/></defs>
        <marker id="m"><path stroke="#000" d="M0 0L1 1"/></marker>
        <path stroke="#000" marker-end="url(#m)" d="M0 0L50 50"/>
        <clipPath id="c"><rect width="5" height="5"/></clipPath>
        <path data-t="0 1" d="M0 0L1 1" stroke="none" fill="none"/>
        <path stroke="#000" style="display:none" d="M0 0L1 1"/>"##,
    );
    assert_eq!(s.strokes().len(), 1);
    assert!(s.warnings().iter().any(|w| w.contains("not drawn")), "{:?}", s.warnings());
}

#[test]
fn use_elements_are_ignored_with_a_warning() {
    let s = read(r##"<path id="a" stroke="#000" d="M0 0L1 1"/><use href="#a" x="10"/>"##);
    assert_eq!(s.strokes().len(), 1);
    assert!(s.warnings().iter().any(|w| w.contains("<use>")), "{:?}", s.warnings());
}

#[test]
fn colours_and_widths_are_resolved() {
    let s = read(
        r##"<style>.ink { stroke: #336699; stroke-width: 4 }</style>
        <g stroke="red"><path class="ink" d="M0 0L1 1"/><path d="M0 0L1 1"/></g>
        <circle r="3" fill="green"/>"##,
    );
    assert_eq!(s.strokes()[0].color.to_string(), "#336699");
    assert_eq!(s.strokes()[0].width, 4.0);
    assert_eq!(s.strokes()[1].color.to_string(), "#ff0000");
    assert_eq!(s.strokes()[1].width, 1.0);
    assert_eq!(s.strokes()[2].color.to_string(), "#008000");
}

#[test]
fn elements_without_ids_are_matched_in_document_order() {
    // Shapes without ids, some with the same geometry, each keep their own data-t.
    let s = read(
        r##"<path stroke="#000" d="M0 0L1 1" data-t="0 1"/><path stroke="#000" d="M0 0L1 1" data-t="5 6"/>
        <path id="md-shape-1" stroke="#000" d="M0 0L1 1" data-t="10 11"/>"##,
    );
    let starts: Vec<f64> = s.strokes().iter().map(|st| st.start_ms()).collect();
    assert_eq!(starts, vec![0.0, 5.0, 10.0]);
}

#[test]
fn strokes_must_not_go_back_in_time() {
    let e = error(
        r##"<path id="a" stroke="#000" d="M0 0L1 1" data-t="10 20"/><path id="b" stroke="#000" d="M0 0L1 1" data-t="5 6"/>"##,
    );
    assert_eq!(e, "<path id=\"b\">: starts at 5 ms, before the previous stroke ends (20 ms)");
}

#[test]
fn not_an_svg() {
    let e = from_bytes(b"<html><body/></html>", &Options::default()).unwrap_err();
    assert!(matches!(e, ImportError::UnknownFormat(_)));
    assert!(e.to_string().contains("root is <html>"), "{e}");
    let e = from_bytes(b"GIF89a", &Options::default()).unwrap_err();
    assert!(e.to_string().contains("accepted are SVG"), "{e}");
}

#[test]
fn a_paths_subpaths_are_strokes_of_their_own() {
    // Untimed, as an icon set draws a figure: a stroke per subpath, in order, drawn one after
    // another.
    let s = read(r##"<path stroke="#000" fill="none" d="M0 0 L10 0 M20 0 L20 10 L30 10 Z M50 50 L60 60"/>"##);
    assert_eq!(s.strokes().len(), 3);
    assert_eq!(s.strokes().iter().map(|st| st.points().len()).collect::<Vec<_>>(), vec![2, 4, 2]);
    assert_eq!(s.strokes().iter().map(|st| st.closed).collect::<Vec<_>>(), vec![false, true, false]);
    assert!(s.strokes().iter().all(|st| st.subpaths().count() == 1));
    assert_eq!(s.layer_source(), doodle_import::LayerSource::OrderRule);
    for w in s.strokes().windows(2) {
        assert!(w[1].start_ms() > w[0].end_ms(), "a pause between subpaths");
    }
    // Timed per vertex: each subpath keeps its own vertices' times.
    let s = read(r##"<path stroke="#000" fill="none" data-t="0 100 300 400" d="M0 0 L10 0 M20 0 L30 0"/>"##);
    let times: Vec<Vec<f64>> =
        s.strokes().iter().map(|st| st.points().iter().map(|p| p.t).collect()).collect();
    assert_eq!(times, vec![vec![0.0, 100.0], vec![300.0, 400.0]]);
    // Filled, its holes need the whole: one stroke.
    let s = read(r##"<path fill="#000" d="M0 0 L40 0 L40 40 Z M10 10 L30 10 L30 30 Z"/>"##);
    assert_eq!(s.strokes().len(), 1);
    assert_eq!(s.strokes()[0].subpaths().count(), 2);
}

/// A file that forgot its `xmlns` is drawn by browsers and usvg alike: it imports as the same
/// strokes, and its shapes meet the same limits (an arc there once went past them unchecked,
/// to usvg's arc builder, which never finished).
#[test]
fn an_svg_without_its_namespace_imports_the_same_and_is_checked_the_same() {
    let with = svg(
        r##"<g id="skeleton"><path stroke="#000" d="M0 0 L10 0 L10 20"/><circle cx="50" cy="50" r="8" stroke="#000"/></g>"##,
    );
    let without = with.replace(" xmlns=\"http://www.w3.org/2000/svg\"", "");
    let (a, b) = (
        from_bytes(with.as_bytes(), &Options::default()).unwrap(),
        from_bytes(without.as_bytes(), &Options::default()).unwrap(),
    );
    assert_eq!(a.strokes().len(), 2);
    assert_eq!(a.strokes().len(), b.strokes().len());
    for (s, t) in a.strokes().iter().zip(b.strokes()) {
        assert_eq!(s.layer, t.layer);
        assert_eq!(s.points().len(), t.points().len());
    }
    let huge = "<svg width=\"400\" height=\"300\"><path stroke=\"#000\" d=\"M 598.83 178.53 A 5 5 0 1 1 3.4e38 176.49\"/></svg>";
    let e = from_bytes(huge.as_bytes(), &Options::default()).unwrap_err().to_string();
    assert!(e.contains("px in radius"), "{e}");
}
