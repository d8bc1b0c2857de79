//! The shipped examples: current with their generator, and importing with the layers and
//! timing each was made with.

use motion_doodles::import::{from_file, Format, Layer, Options, Timing};
use std::path::PathBuf;

fn examples_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples")
}

#[test]
fn examples_are_current_with_the_generator() {
    for (name, content) in doodle_gen::examples::files() {
        let on_disk = std::fs::read_to_string(examples_dir().join(name)).unwrap_or_default();
        assert!(on_disk == content, "examples/{name} is stale: run `cargo run --example generate`");
    }
}

#[test]
fn examples_import_with_their_layers_and_timing() {
    let cases: [(&str, Format, usize, Timing, Option<Layer>); 9] = [
        ("walker.json", Format::Json, 14, Timing::Recorded, Some(Layer::Background)),
        ("walker.svg", Format::Svg, 14, Timing::DataT, Some(Layer::Background)),
        ("leaper.json", Format::Json, 14, Timing::Recorded, Some(Layer::Water)),
        ("leaper.svg", Format::Svg, 14, Timing::StartDuration, Some(Layer::Water)),
        ("flipper.svg", Format::Svg, 8, Timing::Synthetic, None),
        ("flipper.quickdraw.ndjson", Format::QuickDraw, 8, Timing::Recorded, None),
        ("stick.quickdraw.ndjson", Format::QuickDraw, 7, Timing::Recorded, None),
        ("stomper.json", Format::Json, 14, Timing::Recorded, Some(Layer::Background)),
        ("walker.inkml", Format::InkMl, 14, Timing::Recorded, Some(Layer::Background)),
    ];
    for (name, format, n, timing, world) in cases {
        let s = from_file(&examples_dir().join(name), &Options::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.format(), format, "{name}");
        assert_eq!(s.strokes().len(), n, "{name}");
        assert_eq!(s.layer(Layer::Skeleton).count(), 7, "{name}");
        assert!(s.strokes().iter().all(|st| st.timing == timing), "{name}");
        if let Some(w) = world {
            assert_eq!(s.layer(w).count(), 1, "{name}");
        }
        assert_eq!(s.layer(Layer::Motion).count(), usize::from(n > 7), "{name}");
    }
}

#[test]
fn twins_agree() {
    let opts = Options::default();
    let a = from_file(&examples_dir().join("walker.json"), &opts).unwrap();
    let b = from_file(&examples_dir().join("walker.svg"), &opts).unwrap();
    for (x, y) in a.strokes().iter().zip(b.strokes()) {
        assert_eq!(x.points().len(), y.points().len());
        assert!(x
            .points()
            .iter()
            .zip(y.points())
            .all(|(p, q)| p.pos.distance(q.pos) < 0.01 && (p.t - q.t).abs() < 0.01));
    }
}

#[test]
fn example_doodles_read_as_they_were_scripted() {
    use motion_doodles::doodle::{ground_y, pen_path, read, Thresholds};
    use motion_doodles::rig::{build, infer, CharacterOptions, RigOptions};
    let cases: [(&str, &str); 4] = [
        ("walker.json", "step step step stand jump stand front_flip step"),
        ("leaper.json", "step step leap step stand"),
        ("flipper.quickdraw.ndjson", "stomp_in_place jump stand back_flip stand step"),
        ("stomper.json", "step step step step stand stomp_in_place step step"),
    ];
    for (name, want) in cases {
        let s = from_file(&examples_dir().join(name), &Options::default()).unwrap();
        let rig = infer(&s, &RigOptions::default()).unwrap();
        let ch = build(&s, &rig, &CharacterOptions::default());
        let path = pen_path(&s);
        let got =
            read(&path, Thresholds::default().params(ch.leg_length, ground_y(&s, &path, 0.0)), s.modes())
                .segments;
        let kinds: Vec<&str> = got.iter().map(|x| x.kind.as_str()).collect();
        assert_eq!(kinds.join(" "), want, "{name}");
    }
}
