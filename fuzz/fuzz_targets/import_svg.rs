//! Any bytes through the SVG importer: an error or a sketch, never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let opts = doodle_import::Options::default();
    if let Ok(sketch) = doodle_import::svg_from_bytes(data, &opts) {
        check(&sketch);
    }
});

fn check(sketch: &doodle_import::Sketch) {
    for s in sketch.strokes() {
        assert!(!s.points().is_empty());
        assert!(s.points().iter().all(|p| p.pos.is_finite() && p.t.is_finite()));
        assert!(s.points().windows(2).all(|w| w[0].t <= w[1].t));
    }
}
