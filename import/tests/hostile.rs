//! Hostile and broken input: every case gives an error or a bounded result, quickly, and
//! never panics. The time limit is one second per case (dependencies are optimized in test
//! builds, see the workspace `Cargo.toml`).

use doodle_import::{from_bytes, ImportError, Options};
use std::time::{Duration, Instant};

const LIMIT: Duration = Duration::from_secs(1);

fn samples_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/samples")
}

/// Imports, checks the time, and returns the result.
fn timed(name: &str, bytes: &[u8]) -> Result<doodle_import::Sketch, ImportError> {
    let start = Instant::now();
    let result = from_bytes(bytes, &Options::default());
    let took = start.elapsed();
    assert!(took < LIMIT, "{name}: took {took:?}");
    result
}

fn expect_err(name: &str, bytes: &[u8], needle: &str) {
    match timed(name, bytes) {
        Ok(s) => panic!("{name}: expected an error, got {} strokes", s.strokes().len()),
        Err(e) => assert!(e.to_string().contains(needle), "{name}: error {e:?} lacks {needle:?}"),
    }
}

#[test]
fn xml_entity_bomb() {
    let mut svg = String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE svg [\n<!ENTITY a0 \"lol\">\n");
    for i in 1..10 {
        let prev = format!("&a{};", i - 1);
        svg.push_str(&format!("<!ENTITY a{i} \"{}\">\n", prev.repeat(10)));
    }
    svg.push_str(
        "]>\n<svg xmlns=\"http://www.w3.org/2000/svg\"><text>&a9;</text><path d=\"M0 0L9 9\"/></svg>",
    );
    let r = timed("entity bomb", svg.as_bytes());
    assert!(r.is_err(), "an entity bomb must be refused");
}

#[test]
fn million_deep_nesting() {
    let n = 1_000_000;
    let mut svg = String::with_capacity(n * 7 + 100);
    svg.push_str("<svg xmlns=\"http://www.w3.org/2000/svg\">");
    svg.push_str(&"<g>".repeat(n));
    svg.push_str("<path d=\"M0 0L1 1\"/>");
    svg.push_str(&"</g>".repeat(n));
    svg.push_str("</svg>");
    expect_err("deep nesting", svg.as_bytes(), "over the limit");
}

#[test]
fn deep_but_allowed_nesting_still_reads() {
    let n = 200;
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\">{}<path d=\"M0 0L1 1\" stroke=\"red\"/>{}</svg>",
        "<g>".repeat(n),
        "</g>".repeat(n)
    );
    let s = timed("200 deep", svg.as_bytes()).unwrap();
    assert_eq!(s.strokes().len(), 1);
}

#[test]
fn fifty_megabyte_path() {
    let mut d = String::with_capacity(50_000_000);
    d.push_str("M0 0");
    let mut i = 0u64;
    while d.len() < 50_000_000 {
        d.push_str(&format!(" L{} {}", i % 997, i % 113));
        i += 1;
    }
    let svg = format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" d=\"{d}\"/></svg>");
    expect_err("50 MB path", svg.as_bytes(), "over the limit");
}

#[test]
fn data_t_with_ten_million_numbers() {
    let mut t = String::with_capacity(20_000_000);
    for i in 0..10_000_000u32 {
        t.push_str(&(i % 10).to_string());
        t.push(' ');
    }
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" d=\"M0 0 L5 5 L9 0\" data-t=\"{t}\"/></svg>"
    );
    expect_err("1e7 data-t", svg.as_bytes(), "data-t has more than 3 times");
}

#[test]
fn huge_coordinates_and_curves() {
    let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" d=\"M0 0 C 0 1e30 1e30 1e30 1e30 0\"/></svg>";
    assert!(timed("huge curve", svg.as_bytes()).is_err());
    // usvg's f32 transforms overflow here: the shape is dropped or refused, never non-finite.
    let svg = "<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" transform=\"scale(1e200)\" d=\"M0 0 C 0 1e200 1 1 1e200 0\"/></svg>";
    if let Ok(s) = timed("huge transform", svg.as_bytes()) {
        assert!(s.strokes().iter().flat_map(|s| s.points()).all(|p| p.pos.is_finite()));
    }
}

#[test]
fn arcs_too_wide_to_build() {
    // One number out of place (a fuzzer's find): an arc of radius 5 to a point 3.4e38 px away,
    // which SVG scales up to reach it. usvg would cut it into millions of cubics, handing out
    // each by moving all that are left, for hours.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg"><path stroke="#000" d="M 598.83 178.53 A 5 5 0 1 1 3.4e38 176.49"/></svg>"##;
    expect_err("far arc", svg.as_bytes(), "d has an arc 1.700e38 px in radius: over the limit of 1000000000");
    // Half circles 1e9 px in radius, 35 cubics each: 200,000 of them would take gigabytes to
    // build, and as many in 40 paths of 5,000 as much.
    let arc = |i: usize| if i % 2 == 0 { "A 1 1 0 1 1 1e9 0 " } else { "A 1 1 0 1 1 -1e9 0 " };
    let arcs: String = (0..200_000).map(arc).collect();
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" d=\"M -1e9 0 {arcs}\"/></svg>"
    );
    expect_err("many wide arcs", svg.as_bytes(), "d has at least 7000000 points: over the limit of 250000");
    let path = format!("<path stroke=\"#000\" d=\"M -1e9 0 {}\"/>", (0..5_000).map(arc).collect::<String>());
    let svg = format!("<svg xmlns=\"http://www.w3.org/2000/svg\">{}</svg>", path.repeat(40));
    expect_err("many paths of wide arcs", svg.as_bytes(), "points: over the limit of 2000000");
    // A shape's own sizes are lengths its arcs are built from, too.
    for (tag, attrs, needle) in [
        ("circle", r#"r="3.4e38""#, r#"r="3.4e38""#),
        ("ellipse", r#"rx="1e30mm" ry="1""#, r#"rx="1e30mm""#),
        ("rect", r#"width="3e38" height="3e38" rx="1e38""#, r#"width="3e38""#),
    ] {
        let svg = format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><{tag} stroke=\"#000\" {attrs}/></svg>");
        expect_err(
            tag,
            svg.as_bytes(),
            &format!("<{tag}> (shape element #0, no id): {needle}: over the limit"),
        );
    }
    // Circles 1e9 px in radius, 48 cubics each: 480,000 of them (under the XML node limit)
    // took 4.9 s and 1.5 GB to build, 100,000 1.1 s. The count stops at the 41,667th.
    let svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\">{}</svg>",
        r##"<circle r="1e9" stroke="#000"/>"##.repeat(100_000)
    );
    expect_err(
        "many wide circles",
        svg.as_bytes(),
        "the shapes up to <circle> (shape element #41666, no id) make at least 2000016 points",
    );
    // A size in em is one the font size can scale without bound.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg"><g font-size="1e12"><circle stroke="#000" r="1e8em"/></g></svg>"##;
    expect_err("em", svg.as_bytes(), r#"r="1e8em": a size in em or ex is not read"#);
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg"><svg viewBox="0 0 3e38 3e38"><circle stroke="#000" r="50%"/></svg></svg>"##;
    expect_err(
        "nested viewport",
        svg.as_bytes(),
        r#"<svg> nested at line 1: viewBox="0 0 3e38 3e38": over the limit"#,
    );
    // Arcs of a drawing's size are built as before.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg"><path stroke="#000" d="M 0 0 A 400000 400000 0 1 1 10 0"/></svg>"##;
    let sketch = timed("large arc", svg.as_bytes()).unwrap();
    assert!(sketch.strokes()[0].points().len() > 100);
}

#[test]
fn markers_are_not_drawn_at_every_vertex() {
    // usvg draws a marker's content at every vertex of a path that names it: 100,000
    // vertices and 20 circles took 4.7 s and 835 MB. A marker is never a stroke.
    let d: String = (0..100_000).map(|i| format!("L {} {} ", i % 1000, i / 1000)).collect();
    let marker = format!("<marker id=\"m\">{}</marker>", r##"<circle r="3" stroke="#000"/>"##.repeat(20));
    let with = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><defs>{marker}</defs><path stroke=\"#000\" marker-mid=\"url(#m)\" d=\"M0 0 {d}\"/></svg>"
    );
    let without =
        format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><path stroke=\"#000\" d=\"M0 0 {d}\"/></svg>");
    let (a, b) =
        (timed("markers", with.as_bytes()).unwrap(), timed("no markers", without.as_bytes()).unwrap());
    assert_eq!(a.strokes().len(), 1);
    assert_eq!(a.strokes()[0].points(), b.strokes()[0].points());
}

#[test]
fn json_nesting_and_types() {
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    expect_err("deep json", deep.as_bytes(), "neither XML nor a JSON object");
    let deep_obj = format!(
        "{{\"format\":\"motion-doodles.strokes\",\"version\":1,\"strokes\":{}{}}}",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    expect_err("deep json object", deep_obj.as_bytes(), "recursion limit");
    expect_err(
        "json 1e400",
        br#"{"format":"motion-doodles.strokes","version":1,"strokes":[{"points":[[1e400,0,0]]}]}"#,
        "line 1",
    );
    expect_err(
        "wrong type",
        br#"{"format":"motion-doodles.strokes","version":1,"strokes":[{"points":[[0,0,0],[1,2,"x"]]}]}"#,
        "strokes[0].points[1][2]: expected a number, found a string",
    );
}

#[test]
fn svg_with_a_million_elements_is_refused() {
    let mut svg = String::from("<svg xmlns=\"http://www.w3.org/2000/svg\">");
    svg.push_str(&"<path d=\"M0 0L1 1\"/>".repeat(1_000_000));
    svg.push_str("</svg>");
    expect_err("many elements", svg.as_bytes(), "over the limit");
}

#[test]
fn use_bomb_is_not_expanded() {
    // Each level uses the previous ten times: 10^9 paths if expanded.
    let mut svg = String::from(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\"><defs><path id=\"p0\" d=\"M0 0L1 1\" stroke=\"#000\"/>",
    );
    for level in 1..10 {
        svg.push_str(&format!("<g id=\"p{level}\">"));
        for _ in 0..10 {
            svg.push_str(&format!("<use xlink:href=\"#p{}\"/>", level - 1));
        }
        svg.push_str("</g>");
    }
    svg.push_str("</defs><use xlink:href=\"#p9\"/></svg>");
    let s = timed("use bomb", svg.as_bytes()).unwrap();
    assert_eq!(s.strokes().len(), 0);
}

#[test]
fn external_references_are_not_followed() {
    let svg = "<?xml version=\"1.0\"?><!DOCTYPE svg [<!ENTITY ext SYSTEM \"/etc/passwd\">]>\
        <svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\">\
        <image xlink:href=\"/etc/hostname\" width=\"10\" height=\"10\"/><text>&ext;</text></svg>";
    // An external entity is an error; nothing is read.
    assert!(timed("external entity", svg.as_bytes()).is_err());
}

/// A small deterministic generator, so failures reproduce.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.0 >> 33
    }
}

#[test]
fn truncated_and_garbled_samples_never_panic() {
    let mut rng = Lcg(7);
    for entry in std::fs::read_dir(samples_dir()).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let name = path.display().to_string();
        // Truncated at 200 places.
        for k in 0..200 {
            let cut = bytes.len() * k / 200;
            let _ = timed(&name, &bytes[..cut]);
        }
        // 200 copies with a few bytes replaced by bytes that matter to the parsers.
        const NASTY: &[u8] = b"<>\"'&;{}[],:-.eE0123456789 \n\0\xff";
        for _ in 0..200 {
            let mut b = bytes.clone();
            for _ in 0..1 + rng.next() % 8 {
                let at = (rng.next() as usize) % b.len();
                b[at] = NASTY[(rng.next() as usize) % NASTY.len()];
            }
            let _ = timed(&name, &b);
        }
    }
}

#[test]
fn oversized_file_is_refused_before_reading() {
    let opts = Options { max_file_bytes: 10, ..Options::default() };
    let err = from_bytes(b"<svg xmlns='http://www.w3.org/2000/svg'/>", &opts).unwrap_err();
    assert!(matches!(err, ImportError::TooLarge { .. }), "{err}");
}
