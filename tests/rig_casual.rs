//! Stick figures as people draw them (issue 36): casual figures of every grouping — two arms
//! and two legs, limbs in one bent stroke, both arms as one line, both legs as one inverted V,
//! the torso and a leg in one go, no feet, front and side views — with decorations and a
//! motion doodle, read right from a file without layers and from one with them.
//!
//! A figure is right when the head stroke is the head, no decoration is taken for a link, and
//! the neck, the hip and every drawn ankle lie within 10% of the figure's height of where they
//! are drawn. The two tuning seeds are the ones the reading was tuned on; the evaluation seed
//! is only ever run, its summary read.

use doodle_gen::casual::{casual_sketch, not_figure, CasualTruth, NotFigure, View};
use doodle_gen::hand::Hand;
use doodle_gen::write::{to_sketch, GenSketch};
use doodle_gen::Rng;
use doodle_import::{order_rule, Layer, LayerSource, Sketch};
use glam::DVec2;
use motion_doodles::rig::{self, infer, Joint, LinkRole, RigError, RigOptions};
use std::collections::BTreeMap;

/// The seed the figure reading was tuned on...
const TUNING_SEED: u64 = 36;
/// ...and a second one, for failures of kinds the first has too few of.
const SECOND_TUNING_SEED: u64 = 37;
/// The seed it is only measured on.
const EVALUATION_SEED: u64 = 0x5EED_0036;
/// Figures per seed, each read without layers and with them.
const FIGURES: usize = 300;
/// The share that must be right, as the issue asks. The reading reaches about 0.96 on the
/// tuning seeds and 0.97 on the evaluation seed today.
const RIGHT: f64 = 0.95;

/// The sketch as a file without layers gives it: the order rule's layers, to be read again.
fn unlayered(s: &Sketch) -> Sketch {
    s.with_layers(&order_rule(s.strokes().len()), LayerSource::OrderRule).expect("the same strokes")
}

/// Why a reading is wrong, or none when it is right.
fn judge(sketch: &Sketch, truth: &CasualTruth) -> Option<&'static str> {
    let sketch = rig::sorted(sketch.clone());
    let doodle = sketch.strokes().len() - 1;
    if sketch.strokes()[doodle].layer != Layer::Motion {
        return Some("the doodle not read as the doodle");
    }
    let rig = match infer(&sketch, &RigOptions::default()) {
        Ok(r) => r,
        Err(RigError::NotAFigure { .. }) => return Some("not read as a figure"),
        Err(_) => return Some("another rig error"),
    };
    // Whatever the reading, no ink is lost: every point of every stroke of the figure and
    // its decorations is bound to the skeleton.
    let ch = rig::build(&sketch, &rig, &rig::CharacterOptions::default());
    for (i, s) in sketch.strokes().iter().enumerate().filter(|(_, s)| s.layer != Layer::Motion) {
        let bound: usize = ch
            .strokes
            .iter()
            .filter(|b| b.stroke == i && b.side == rig::Side::Near)
            .map(|b| b.rest.len())
            .sum();
        let far: usize = ch
            .strokes
            .iter()
            .filter(|b| b.stroke == i && b.side == rig::Side::Far)
            .map(|b| b.rest.len())
            .sum();
        assert!(
            bound + far >= s.points().len(),
            "stroke {i} ({:?}): {bound} + {far} of {} points bound",
            s.layer,
            s.points().len()
        );
    }
    if rig.link(LinkRole::Head).stroke != truth.head {
        return Some("the head is another stroke");
    }
    let links = || rig.links.iter().chain(&rig.far).filter(|l| !l.made);
    if links().any(|l| truth.decorations.contains(&l.stroke)) {
        return Some("a decoration taken for a link");
    }
    let near = |a: DVec2, b: DVec2| a.distance(b) <= 0.1 * truth.height;
    if !near(rig.joints[Joint::Neck], truth.neck) {
        return Some("the neck is off");
    }
    if !near(rig.joints[Joint::Hip], truth.hip) {
        return Some("the hip is off");
    }
    let mut ankles = vec![rig.joints[Joint::Ankle]];
    if rig.far_drawn(false) {
        ankles.push(rig.far_joints[Joint::Ankle]);
    }
    let ankles_right = match truth.ankles.as_slice() {
        [a] => ankles.iter().any(|&r| near(r, *a)),
        [a, b] => {
            ankles.len() == 2
                && ((near(ankles[0], *a) && near(ankles[1], *b))
                    || (near(ankles[0], *b) && near(ankles[1], *a)))
        }
        _ => false,
    };
    if !ankles_right {
        return Some("an ankle is off");
    }
    None
}

/// Reads `FIGURES` figures of a seed, without layers and with them: the share right of
/// each, and the failures by reason and by how the figure was drawn.
fn measure(seed: u64) -> (f64, f64, String) {
    let mut rng = Rng::new(seed);
    let (mut right_unlayered, mut right_layered) = (0, 0);
    let mut why: BTreeMap<&str, usize> = BTreeMap::new();
    let mut by_tag: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for figure in 0..FIGURES {
        let (g, truth) = casual_sketch(&mut rng);
        let layered = to_sketch(&g);
        let verdict = judge(&unlayered(&layered), &truth);
        let with_layers = judge(&layered, &truth);
        right_unlayered += usize::from(verdict.is_none());
        right_layered += usize::from(with_layers.is_none());
        if let Some(w) = verdict.or(with_layers) {
            if verdict.is_some() {
                *why.entry(w).or_default() += 1;
            }
            // For a look at what went wrong: CASUAL_FAILURES=DIR writes the tuning seeds'.
            if let (Some(dir), true) = (std::env::var_os("CASUAL_FAILURES"), seed != EVALUATION_SEED) {
                let layers = if verdict.is_none() { "layered-" } else { "" };
                let name = format!("{seed}-{figure:03}-{layers}{}.json", w.replace(' ', "-"));
                let _ = std::fs::create_dir_all(&dir);
                let mut doc: serde_json::Value =
                    serde_json::from_str(&doodle_gen::write::to_json(&g)).expect("generated JSON");
                for s in doc["strokes"].as_array_mut().expect("strokes") {
                    s.as_object_mut().expect("a stroke").remove("layer");
                }
                doc["truth"] = serde_json::json!({
                    "head": truth.head, "decorations": truth.decorations,
                    "neck": [truth.neck.x, truth.neck.y], "hip": [truth.hip.x, truth.hip.y],
                    "ankles": truth.ankles.iter().map(|a| [a.x, a.y]).collect::<Vec<_>>(),
                    "height": truth.height, "grouping": truth.grouping, "pose": truth.pose,
                });
                let _ = std::fs::write(std::path::Path::new(&dir).join(name), doc.to_string());
            }
        }
        let view = if truth.view == View::Front { "front" } else { "side" };
        for tag in truth.grouping.iter().copied().chain([truth.pose, view]) {
            let e = by_tag.entry(tag.to_string()).or_default();
            e.0 += 1;
            e.1 += usize::from(verdict.is_none());
        }
    }
    let mut report = format!("seed {seed:#x}: failures without layers by reason: {why:?}\n");
    for (tag, (n, ok)) in &by_tag {
        report.push_str(&format!("  {tag:<22} {ok:>4}/{n:<4} right\n"));
    }
    (right_unlayered as f64 / FIGURES as f64, right_layered as f64 / FIGURES as f64, report)
}

#[test]
fn casual_figures_of_the_tuning_seed_are_read_right() {
    let (unlayered, layered, report) = measure(TUNING_SEED);
    println!("{report}tuning seed: {unlayered:.3} right without layers, {layered:.3} with them");
    assert!(unlayered >= RIGHT && layered >= RIGHT, "{report}");
}

#[test]
fn casual_figures_of_the_second_tuning_seed_are_read_right() {
    let (unlayered, layered, report) = measure(SECOND_TUNING_SEED);
    println!("{report}second tuning seed: {unlayered:.3} right without layers, {layered:.3} with them");
    assert!(unlayered >= RIGHT && layered >= RIGHT, "{report}");
}

#[test]
fn casual_figures_of_the_evaluation_seed_are_read_right() {
    let (unlayered, layered, _) = measure(EVALUATION_SEED);
    println!("evaluation seed: {unlayered:.3} right without layers, {layered:.3} with them");
    assert!(unlayered >= RIGHT && layered >= RIGHT, "{unlayered:.3} without layers, {layered:.3} with them");
}

/// A decoration rides its own link and those joined to it, vertex by vertex: hair reaching
/// down beside the shoulder rides the head, not the arm that happens to be nearer its tip.
#[test]
fn decorations_ride_their_link_and_its_neighbours_only() {
    use motion_doodles::rig::{NodeId, Part, Side, StrokeKind};
    let mut rng = Rng::new(SECOND_TUNING_SEED);
    let mut on_head = 0;
    for figure in 0..FIGURES {
        let (g, _) = casual_sketch(&mut rng);
        let sketch = rig::sorted(unlayered(&to_sketch(&g)));
        let Ok(rig) = infer(&sketch, &RigOptions::default()) else { continue };
        let ch = rig::build(&sketch, &rig, &rig::CharacterOptions::default());
        let limbs: Vec<usize> = [Part::UpperArm, Part::LowerArm, Part::UpperLeg, Part::LowerLeg, Part::Foot]
            .into_iter()
            .flat_map(|p| [Side::Near, Side::Far].map(|s| ch.skeleton.index(NodeId::limb(p, s))))
            .collect();
        for st in ch.strokes.iter().filter(|s| s.kind == StrokeKind::Annotation(LinkRole::Head)) {
            on_head += 1;
            assert!(
                st.weights.iter().all(|w| w.iter().all(|&(n, x)| x == 0.0 || !limbs.contains(&n))),
                "figure {figure}: stroke {} on the head rides a limb: {:?}",
                st.stroke,
                st.weights
            );
        }
    }
    assert!(on_head >= 100, "only {on_head} decorations on heads");
}

/// Text, a scribble, a box, a face with no body: one error that says what was found and
/// what a figure needs, naming strokes.
#[test]
fn what_is_not_a_figure_is_one_error_naming_its_strokes() {
    let mut rng = Rng::new(TUNING_SEED);
    let hand = Hand::default();
    for kind in [NotFigure::Text, NotFigure::Scribble, NotFigure::Box, NotFigure::FaceOnly] {
        for k in 0..20 {
            let strokes = not_figure(&mut rng, &hand, kind, DVec2::new(300.0, 300.0), 150.0, 0.0);
            let g = GenSketch { canvas: DVec2::new(800.0, 600.0), ground_y: None, strokes };
            let sketch = rig::sorted(unlayered(&to_sketch(&g)));
            let e = match infer(&sketch, &RigOptions::default()) {
                Err(e) => e,
                Ok(_) => panic!("{kind:?} #{k} was read as a figure"),
            };
            let msg = e.to_string();
            assert!(msg.starts_with("the skeleton is not a stick figure: found "), "{kind:?} #{k}: {msg}");
            assert!(msg.contains("; a figure needs "), "{kind:?} #{k}: {msg}");
            assert!(msg.contains("stroke"), "{kind:?} #{k}: {msg}");
            assert!(!msg.contains('\n'), "{kind:?} #{k}: {msg}");
        }
    }
}

/// Random ink of every kind (lines, loops, dots, scribbles, up to 30 strokes without layers)
/// is read as a figure or refused in one line, never a panic, each in a few milliseconds.
#[test]
fn random_ink_is_read_or_refused_in_one_line() {
    use doodle_import::{Color, Format, Point, Source, Stroke, StrokeStyle, Timing};
    let mut rng = Rng::new(TUNING_SEED + 1);
    let mut slowest = std::time::Duration::ZERO;
    for case in 0..300 {
        let n = 1 + rng.below(30);
        let mut t = 0.0;
        let strokes: Vec<Stroke> = (0..n)
            .map(|i| {
                let c = DVec2::new(rng.range(0.0, 400.0), rng.range(0.0, 400.0));
                let r = rng.range(0.0, 120.0);
                let k = 1 + rng.below(80);
                let kind = rng.below(3);
                let points = (0..k)
                    .map(|j| {
                        let a = j as f64 / k as f64 * std::f64::consts::TAU;
                        let p = match kind {
                            0 => c + DVec2::new(a.cos(), a.sin()) * r,
                            1 => c + DVec2::new(j as f64, 0.0) * r / k as f64,
                            _ => DVec2::new(rng.range(0.0, 400.0), rng.range(0.0, 400.0)),
                        };
                        t += 8.0;
                        Point::new(p.x, p.y, t)
                    })
                    .collect();
                t += 200.0;
                let style = StrokeStyle {
                    layer: Layer::Skeleton,
                    color: Color::BLACK,
                    width: 2.0,
                    closed: false,
                    filled: false,
                    timing: Timing::Recorded,
                };
                Stroke::new(points, vec![], style, Source::JsonStroke(i)).expect("valid")
            })
            .collect();
        let sketch = Sketch::new(Format::Json, None, None, strokes, vec![]).expect("valid");
        let start = std::time::Instant::now();
        // As the importer gives it: the order rule's doodle left an annotation where it is a dot.
        let unlayered = sketch
            .with_layers(&order_rule(n), LayerSource::OrderRule)
            .unwrap_or_else(|_| sketch.clone().with_layer_source(LayerSource::OrderRule));
        let sorted = rig::sorted(unlayered);
        match infer(&sorted, &RigOptions::default()) {
            Ok(r) => assert!(r.joints.iter().all(|(_, p)| p.is_finite()), "case {case}"),
            Err(e) => assert!(!e.to_string().contains('\n'), "case {case}: {e}"),
        }
        slowest = slowest.max(start.elapsed());
    }
    println!("slowest random sketch: {slowest:?}");
    assert!(slowest < std::time::Duration::from_secs(2), "{slowest:?}");
}
