//! W3C InkML: each feature the importer reads, the walker read from InkML as from its stroke
//! log, and hostile or broken InkML refused with one line that names the element.

use doodle_import::{from_bytes, Format, ImportError, Layer, Options, Sketch, Timing};
use std::path::Path;
use std::time::{Duration, Instant};

fn ink(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<ink xmlns=\"http://www.w3.org/2003/InkML\">\n{body}\n</ink>\n")
}

fn read(doc: &str) -> Sketch {
    from_bytes(doc.as_bytes(), &Options::default()).unwrap_or_else(|e| panic!("{e}\n{doc}"))
}

fn error(doc: &str) -> String {
    let start = Instant::now();
    let r = from_bytes(doc.as_bytes(), &Options::default());
    assert!(start.elapsed() < Duration::from_secs(1), "took {:?}", start.elapsed());
    match r {
        Ok(s) => panic!("expected an error, got {} strokes from\n{doc}", s.strokes().len()),
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n'), "one line: {line}");
            line
        }
    }
}

fn xy(s: &Sketch, stroke: usize) -> Vec<[f64; 3]> {
    s.strokes()[stroke].points().iter().map(|p| [p.pos.x, p.pos.y, p.t]).collect()
}

const XYT: &str = r##"<traceFormat><channel name="X" type="decimal"/><channel name="Y" type="decimal"/>
<channel name="T" type="integer" units="ms"/></traceFormat>"##;

#[test]
fn the_walker_reads_from_inkml_as_from_its_stroke_log() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let opts = Options::default();
    let a = doodle_import::from_file(&dir.join("walker.inkml"), &opts).unwrap();
    let b = doodle_import::from_file(&dir.join("walker.json"), &opts).unwrap();
    assert_eq!(a.format(), Format::InkMl);
    assert_eq!(a.canvas(), b.canvas());
    assert_eq!(a.ground_y(), b.ground_y());
    assert_eq!(a.strokes().len(), b.strokes().len());
    // The InkML's times count from a timestamp in epoch milliseconds.
    let epoch = a.strokes()[0].points()[0].t - b.strokes()[0].points()[0].t;
    assert_eq!(epoch, 1_765_000_000_000.0);
    for (i, (sa, sb)) in a.strokes().iter().zip(b.strokes()).enumerate() {
        assert_eq!((sa.layer, sa.color, sa.width), (sb.layer, sb.color, sb.width), "stroke {i}");
        assert_eq!(sa.timing, Timing::Recorded);
        assert_eq!(sa.points().len(), sb.points().len(), "stroke {i}");
        for (k, (p, q)) in sa.points().iter().zip(sb.points()).enumerate() {
            assert!(p.pos.distance(q.pos) < 1e-6, "stroke {i} point {k}: {:?} against {:?}", p.pos, q.pos);
            assert!(
                (p.t - epoch - q.t).abs() < 1e-3,
                "stroke {i} point {k}: {} against {}",
                p.t - epoch,
                q.t
            );
        }
    }
}

#[test]
fn differences_of_first_and_second_order_and_explicit_values() {
    // X: 10, 12 (+2), 15 (+3), then second differences: velocity 3 + 1 = 4 -> 19, +0 -> 23,
    // then explicit 5. Y runs together with X where its sign separates it.
    let s =
        read(&ink(&format!("{XYT}<trace>10 0 0, '2'-1 '10, 3-1 10, \"1\"0 10, 0 0 10, !5 !7 !100</trace>")));
    assert_eq!(
        xy(&s, 0),
        vec![
            [10.0, 0.0, 0.0],
            [12.0, -1.0, 10.0],
            [15.0, -2.0, 20.0],
            [19.0, -3.0, 30.0],
            [23.0, -4.0, 40.0],
            [5.0, 7.0, 100.0]
        ]
    );
}

#[test]
fn units_orientation_and_time_units() {
    let s = read(&ink(
        r##"<traceFormat><channel name="X" units="mm"/><channel name="Y" units="in" orientation="-ve"/>
<channel name="T" units="s"/></traceFormat><trace>25.4 1 0.5, 0 2 0.75</trace>"##,
    ));
    let p = xy(&s, 0);
    assert!((p[0][0] - 96.0).abs() < 1e-9 && (p[0][1] + 96.0).abs() < 1e-9, "{p:?}");
    assert_eq!([p[0][2], p[1][2]], [500.0, 750.0]);
}

#[test]
fn timestamps_time_the_t_channel_and_time_offsets_time_untimed_traces() {
    let s = read(&ink(r##"<definitions><timestamp xml:id="t0" time="1000"/>
<timestamp xml:id="t1" timestampRef="#t0" timeOffset="500"/>
<traceFormat xml:id="f"><channel name="X"/><channel name="Y"/><channel name="T" respectTo="#t1"/></traceFormat>
<context xml:id="c" traceFormatRef="#f"/></definitions>
<trace contextRef="#c">0 0 0, 1 0 20</trace>"##));
    assert_eq!(xy(&s, 0).iter().map(|p| p[2]).collect::<Vec<_>>(), vec![1500.0, 1520.0]);
    // No T channel: each trace's timeOffset and duration, at constant speed.
    let s = read(&ink(r##"<definitions><context xml:id="c"><timestamp time="100"/></context></definitions>
<trace contextRef="#c" timeOffset="0" duration="100">0 0, 10 0, 30 0</trace>
<trace contextRef="#c" timeOffset="300" duration="40">0 9, 0 19</trace>"##));
    assert_eq!(s.strokes()[0].timing, Timing::StartDuration);
    let t: Vec<f64> = xy(&s, 0).iter().map(|p| p[2]).collect();
    assert!(t.iter().zip([100.0, 100.0 + 100.0 / 3.0, 200.0]).all(|(a, b)| (a - b).abs() < 1e-9), "{t:?}");
    assert_eq!(xy(&s, 1).iter().map(|p| p[2]).collect::<Vec<_>>(), vec![400.0, 440.0]);
    assert!(s.warnings().is_empty(), "{:?}", s.warnings());
}

#[test]
fn without_times_the_sketch_gets_synthetic_timing_and_a_warning() {
    let s = read(&ink("<trace>0 0, 400 0</trace><trace>0 10, 0 410</trace>"));
    assert!(s.strokes().iter().all(|st| st.timing == Timing::Synthetic));
    assert_eq!(xy(&s, 0)[1][2], 1000.0, "400 px at the synthetic 400 px/s");
    assert!(xy(&s, 1)[0][2] > xy(&s, 0)[1][2]);
    assert!(s.warnings().iter().any(|w| w.contains("synthetic")), "{:?}", s.warnings());
}

#[test]
fn layers_from_trace_groups_or_the_order_rule() {
    // Traces one after another in time, each one millisecond long.
    let clock = std::cell::Cell::new(0);
    let trace = || {
        let t = clock.get();
        clock.set(t + 2);
        format!("<trace>0 0 {t}, 1 1 {}</trace>", t + 1)
    };
    let group = |label: &str, n: usize| {
        format!("<traceGroup>{label}{}</traceGroup>", (0..n).map(|_| trace()).collect::<String>())
    };
    let skeleton = group("<annotation type=\"layer\">skeleton</annotation>", 7);
    let annotation = group("<annotation type=\"name\">Annotations</annotation>", 1);
    let background = format!("<traceGroup xml:id=\"background\">{}</traceGroup>", trace());
    let motion = group("<annotation type=\"layer\">motion</annotation>", 1);
    let doc = ink(&format!("{XYT}{skeleton}{annotation}{background}{motion}"));
    let s = read(&doc);
    let layers: Vec<Layer> = s.strokes().iter().map(|st| st.layer).collect();
    assert_eq!(&layers[..7], &[Layer::Skeleton; 7]);
    assert_eq!(&layers[7..], &[Layer::Annotation, Layer::Background, Layer::Motion]);
    // Nested groups: the inner group's layer wins; a group naming no layer passes its own on.
    let s = read(&ink(&format!(
        "{XYT}<traceGroup><annotation type=\"layer\">foreground</annotation><trace>0 0 0, 1 1 1</trace>\
         <traceGroup><annotation type=\"name\">hat</annotation><trace>0 0 2, 1 1 3</trace></traceGroup>\
         <traceGroup><annotation type=\"layer\">water</annotation><trace>0 0 4, 1 1 5</trace></traceGroup></traceGroup>"
    )));
    assert_eq!(
        s.strokes().iter().map(|st| st.layer).collect::<Vec<_>>(),
        vec![Layer::Foreground, Layer::Foreground, Layer::Water]
    );
    // No groups: the order rule.
    let s = read(&ink(&format!("{XYT}{}", (0..9).map(|_| trace()).collect::<String>())));
    assert_eq!(s.strokes()[7].layer, Layer::Annotation);
    assert_eq!(s.strokes()[8].layer, Layer::Motion);
    // Some layered, some not.
    let line = error(&ink(&format!(
        "{XYT}{}<trace xml:id=\"loose\">0 0 2, 1 1 3</trace>",
        group("<annotation type=\"layer\">skeleton</annotation>", 1)
    )));
    assert!(line.contains("<trace xml:id=\"loose\"> has no layer"), "{line}");
    let line = error(&ink(&format!("{XYT}{}", group("<annotation type=\"layer\">hats</annotation>", 1))));
    assert!(line.contains("<traceGroup>") && line.contains("layer \"hats\" is none of"), "{line}");
}

#[test]
fn brushes_contexts_force_and_pen_up_traces() {
    let s = read(&ink(r##"<definitions>
<brush xml:id="thin"><brushProperty name="width" value="0.5" units="mm"/><brushProperty name="color" value="#ff0000"/></brush>
<brush xml:id="red" brushRef="#thin"><brushProperty name="width" value="3"/></brush>
<traceFormat xml:id="f"><channel name="X"/><channel name="Y"/><channel name="T"/><channel name="F" max="1024"/>
<intermittentChannels><channel name="S"/></intermittentChannels></traceFormat>
</definitions>
<context traceFormatRef="#f" brushRef="#thin"/>
<trace>0 0 0 512, 1 0 8 1024 7</trace>
<trace type="penUp">5 5 9 0, 6 6 10 0</trace>
<trace brushRef="#red">2 0 20 0, 3 0 28 256</trace>"##));
    assert_eq!(s.strokes().len(), 2, "the pen-up trace is not ink");
    let (a, b) = (&s.strokes()[0], &s.strokes()[1]);
    assert!((a.width - 0.5 * 96.0 / 25.4).abs() < 1e-9, "{}", a.width);
    assert_eq!((a.color.r, a.color.g, a.color.b), (255, 0, 0));
    assert_eq!((b.width, b.color.r), (3.0, 255), "a brush inherits from the brush it refers to");
    let pressure: Vec<Option<f32>> = a.points().iter().chain(b.points()).map(|p| p.pressure).collect();
    assert_eq!(pressure, vec![Some(0.5), Some(1.0), Some(0.0), Some(0.25)]);
}

#[test]
fn a_trace_format_under_ink_is_the_default_and_a_context_in_the_ink_changes_it() {
    let s =
        read(&ink(r##"<traceFormat><channel name="Y"/><channel name="X"/><channel name="T"/></traceFormat>
<trace>1 2 0, 3 4 1</trace>
<context><traceFormat><channel name="T"/><channel name="X"/><channel name="Y"/></traceFormat></context>
<trace>5 6 7, 8 9 10</trace>"##));
    assert_eq!(xy(&s, 0)[0][..2], [2.0, 1.0]);
    assert_eq!(xy(&s, 1)[1], [9.0, 10.0, 8.0]);
}

#[test]
fn broken_inkml_is_refused_with_one_line_naming_the_element() {
    let cases: Vec<(String, &str)> = vec![
        (ink("<trace contextRef=\"#nowhere\">0 0</trace>"), "contextRef=\"#nowhere\" names no element"),
        (ink("<trace xml:id=\"t7\">0 0, 1 x</trace>"), "<trace xml:id=\"t7\">: point 1: \"x\" is not a number"),
        (ink("<trace>0 0, 1</trace>"), "point 1: 1 values, but the trace format has 2 channels"),
        (ink("<trace>0 0 5, 1 1</trace>"), "point 0: more values than the trace format's 2 channels"),
        (ink("<trace>'0 0, 1 1</trace>"), "point 0: channel X is a difference, with no point before it"),
        (ink("<trace>0 0, 1e400 0</trace>"), "\"1e400 0\" is not a number"),
        (ink("<trace></trace>"), "the trace has no points"),
        (ink("<traceFormat><channel name=\"X\"/></traceFormat><trace>0</trace>"), "has no Y channel"),
        (ink("<traceFormat><channel name=\"X\" units=\"furlong\"/><channel name=\"Y\"/></traceFormat>"), "units \"furlong\""),
        (
            ink(&format!("{XYT}<trace xml:id=\"back\">0 0 10, 1 1 5</trace>")),
            "<trace xml:id=\"back\">: point 1: time 5 ms is before the previous point's 10 ms",
        ),
        (
            ink(&format!("{XYT}<trace>0 0 10, 1 1 20</trace><trace>0 0 15, 1 1 30</trace>")),
            "<trace> #1 (no xml:id): starts at 15 ms, before the previous stroke ends",
        ),
        (
            ink("<definitions><context xml:id=\"a\" contextRef=\"#b\"/><context xml:id=\"b\" contextRef=\"#a\"/></definitions><trace contextRef=\"#a\">0 0</trace>"),
            "too deep (a cycle?)",
        ),
        (ink("<definitions><brush xml:id=\"b\"/></definitions><trace contextRef=\"#b\">0 0</trace>"), "is not a <context>"),
        (ink("<annotation type=\"ground_y\">low</annotation><trace>0 0</trace>"), "ground_y \"low\" is not a number"),
        (ink("<trace>0 0, 2e6 0</trace>"), "out of range"),
        (ink("<trace>0 0, -\n.24 1</trace>"), "point 1: \"-\\n.24 1\" is not a number"),
        (ink("<annotation type=\"ground_y\">4\n8\t0</annotation><trace>0 0</trace>"), "ground_y \"4\\n8\\t0\""),
        ("<ink><trace>0 0</ink>".to_string(), "the InkML document:"),
    ];
    for (doc, needle) in cases {
        let line = error(&doc);
        assert!(line.contains(needle), "{line:?} lacks {needle:?}");
    }
}

#[test]
fn hostile_inkml_is_bounded() {
    // An entity bomb: no DTD is read at all.
    let mut doc = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE ink [\n<!ENTITY a0 \"1 1,\">\n");
    for i in 1..10 {
        doc.push_str(&format!("<!ENTITY a{i} \"{}\">\n", format!("&a{};", i - 1).repeat(10)));
    }
    doc.push_str("]>\n<ink xmlns=\"http://www.w3.org/2003/InkML\"><trace>&a9;0 0</trace></ink>");
    error(&doc);
    // Nesting past the depth limit.
    let n = 10_000;
    let deep = ink(&format!("{}<trace>0 0</trace>{}", "<traceGroup>".repeat(n), "</traceGroup>".repeat(n)));
    assert!(error(&deep).contains("over the limit"));
    // A trace of a million points, and a million empty points, over the per-stroke limit.
    let long = ink(&format!("<trace>{}0 0</trace>", "1 1,".repeat(1_000_000)));
    assert!(error(&long).contains("points in one stroke: over the limit"));
    let commas = ink(&format!("<trace>{}</trace>", ",".repeat(1_000_000)));
    error(&commas);
    // A trace format of many channels.
    let wide = ink(&format!(
        "<traceFormat><channel name=\"X\"/><channel name=\"Y\"/>{}</traceFormat><trace>0 0</trace>",
        "<channel name=\"Z\"/>".repeat(10_000)
    ));
    assert!(error(&wide).contains("more channels than the limit"));
    // A million traces.
    let many = ink(&"<trace>0 0</trace>".repeat(1_000_000));
    assert!(error(&many).contains("over the limit"));
    // Not UTF-8.
    let mut bytes = ink("<trace>0 0</trace>").into_bytes();
    bytes[60] = 0xff;
    assert!(from_bytes(&bytes, &Options::default()).is_err());
    // Bytes overwritten here and there: never a panic, and errors in one line.
    let walker_text =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/walker.inkml")).unwrap();
    let mut seed = 0x2545_f491_u64;
    for _ in 0..300 {
        let mut bytes = walker_text.clone();
        for _ in 0..4 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let at = (seed % bytes.len() as u64) as usize;
            bytes[at] = b"<>&\"',!'-.0e9 \n/"[(seed >> 32) as usize % 16];
        }
        if let Err(e) = from_bytes(&bytes, &Options::default()) {
            assert!(!e.to_string().contains('\n'), "{e}");
        }
    }
    // Truncated at every few bytes: never a panic.
    let walker =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/walker.inkml")).unwrap();
    for cut in (0..walker.len()).step_by(997) {
        let _: Result<Sketch, ImportError> = from_bytes(&walker[..cut], &Options::default());
    }
}
