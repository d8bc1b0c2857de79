//! The JSON stroke log and Quick, Draw! shapes of `docs/formats.md` §2, one case each.

use doodle_import::{from_bytes, Format, Layer, Options, Sketch, Timing};

fn read(text: &str) -> Sketch {
    from_bytes(text.as_bytes(), &Options::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> String {
    match from_bytes(text.as_bytes(), &Options::default()) {
        Ok(s) => panic!("expected an error, got {} strokes", s.strokes().len()),
        Err(e) => e.to_string(),
    }
}

fn log(strokes: &str) -> String {
    format!(r#"{{"format": "motion-doodles.strokes", "version": 1, "strokes": [{strokes}]}}"#)
}

#[test]
fn defaults_pressure_and_unknown_fields() {
    let s = read(&log(r#"{"points": [[1, 2, 0, 0.5], [3, 4, 8]], "future_field": {"x": 1}}"#));
    let st = &s.strokes()[0];
    assert_eq!(st.layer, Layer::Skeleton);
    assert_eq!(st.color.to_string(), "#000000");
    assert_eq!(st.width, 2.0);
    assert_eq!(st.timing, Timing::Recorded);
    assert_eq!(st.points()[0].pressure, Some(0.5));
    assert_eq!(st.points()[1].pressure, None);
    assert_eq!(s.canvas(), None);
    assert_eq!(s.ground_y(), None);
}

#[test]
fn errors_carry_json_paths() {
    let cases = [
        (log(r#"{"points": [[0, 0, 0], [1, 2, "x"]]}"#), "strokes[0].points[1][2]: expected a number, found a string"),
        (log(r#"{"points": [[0, 0]]}"#), "strokes[0].points[0]: expected [x, y, t] or [x, y, t, pressure], found 2 numbers"),
        (log(r#"{"points": []}"#), "strokes[0].points: the stroke has no points"),
        (log(r#"{"points": [[0, 0, 5], [0, 0, 4]]}"#), "strokes[0].points[1][2]: time 4 ms is before the previous point's 5 ms"),
        (log(r#"{"points": [[0, 0, 0, 1.5]]}"#), "strokes[0].points[0][3]: pressure 1.5 is outside 0..1"),
        (log(r#"{"points": [[0, 0, 0]], "layer": "sky"}"#), "strokes[0].layer: unknown layer \"sky\""),
        (log(r##"{"points": [[0, 0, 0]], "color": "#12"}"##), "strokes[0].color: \"#12\" is not a CSS colour"),
        (log(r#"{"points": [[0, 0, 0]], "width": -1}"#), "strokes[0].width: width -1 is negative"),
        (log(r#"{"points": [[0, 0, 0]]}, 7"#), "strokes[1]: expected an object, found a number"),
        (log(r#"{"points": [[0, 0, 9]]}, {"points": [[0, 0, 3]]}"#), "strokes[1]: starts at 3 ms, before the previous stroke ends (9 ms)"),
        (log(r#"{"points": [[0, 0, 0]], "layer": "motion"}, {"points": [[0, 0, 0]]}"#), "strokes[1] has no layer, but other strokes do"),
        (r#"{"format": "motion-doodles.strokes", "version": 2, "strokes": []}"#.into(), "version: version 2 is not supported (this tool reads version 1)"),
        (r#"{"format": "motion-doodles.strokes", "strokes": []}"#.into(), "version: missing"),
        (r#"{"format": "other", "version": 1, "strokes": []}"#.into(), "format: expected \"motion-doodles.strokes\", found \"other\""),
        (r#"{"format": "motion-doodles.strokes", "version": 1, "canvas": {"width": 0, "height": 5}, "strokes": []}"#.into(), "canvas.width: 0 is not a positive size"),
        (r#"{"format": "motion-doodles.strokes", "version": 1, "strokes": [], "ground_y": "low"}"#.into(), "ground_y: expected a number, found a string"),
        (r#"{"format": "motion-doodles.strokes", "version": 1, "strokes": [}"#.into(), "line 1 column"),
        (format!("{} trailing", log("")), "unexpected data after the JSON document"),
        (r#"{"name": "x"}"#.into(), "neither \"format\" nor \"drawing\""),
    ];
    for (text, needle) in cases {
        let e = error(&text);
        assert!(e.contains(needle), "for {text}\n got: {e}\nwant: {needle}");
    }
}

#[test]
fn canvas_ground_and_layers() {
    let s = read(
        r##"{"format": "motion-doodles.strokes", "version": 1, "canvas": {"width": 640, "height": 480},
        "ground_y": 400.5, "strokes": [{"layer": "water", "color": "navy", "width": 3, "points": [[0, 0, 0]]}]}"##,
    );
    assert_eq!(s.canvas().map(|c| (c.x, c.y)), Some((640.0, 480.0)));
    assert_eq!(s.ground_y(), Some(400.5));
    assert_eq!(s.strokes()[0].layer, Layer::Water);
    assert_eq!(s.strokes()[0].color.to_string(), "#000080");
}

#[test]
fn quick_draw_object_ndjson_and_simplified() {
    let obj =
        r#"{"word": "cat", "drawing": [[[0, 10], [0, 5], [0, 16]], [[3, 4, 5], [1, 1, 1], [20, 30, 40]]]}"#;
    let s = read(obj);
    assert_eq!(s.format(), Format::QuickDraw);
    assert_eq!(s.strokes().len(), 2);
    assert_eq!(s.strokes()[1].end_ms(), 40.0);
    let nd = format!("{obj}\n{obj}\n");
    let s = read(&nd);
    assert!(s.warnings()[0].contains("only the first"), "{:?}", s.warnings());
    let simplified = r#"{"drawing": [[[0, 40], [0, 0]], [[0, 0], [0, 80]]]}"#;
    let s = read(simplified);
    assert!(s.strokes().iter().all(|st| st.timing == Timing::Synthetic));
    assert_eq!(s.strokes()[0].end_ms(), 100.0);
    assert_eq!(s.strokes()[1].start_ms(), 350.0);
}

#[test]
fn quick_draw_errors() {
    let e = error(r#"{"drawing": [[[0, 10], [0], [0, 16]]]}"#);
    assert_eq!(e, "drawing[0]: 2 x values but 1 y values");
    let e = error(r#"{"drawing": [[[0, 10], [0, 1], [5, 4]]]}"#);
    assert_eq!(e, "drawing[0][2][1]: time 4 ms is before the previous point's 5 ms");
    let e = error(r#"{"drawing": [[[0, 10]]]}"#);
    assert!(e.starts_with("drawing[0]: expected [xs, ys, ts]"), "{e}");
    let e = error(r#"{"drawing": 5}"#);
    assert_eq!(e, "drawing: expected an array, found a number");
}
