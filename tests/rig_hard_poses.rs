//! Rig inference on the poses the paper gives up on (`Pose::failure`: arms within 40° of the
//! torso, forearms folded back to the head, knees raised 60° to 100°, the figure turned up to
//! upside down) beside ordinary poses, read back from JSON and SVG files as a user's would be,
//! a quarter of them without layers. A rig is fully right when every label is, every joint is
//! within 0.12 torso lengths of where it was drawn, the facing is, and every annotation is bound
//! to its link.
//!
//! Seeds 1818 (hard) and 1819 (ordinary) are for tuning (their misses are printed); seeds
//! 18060 and 18061 are only evaluated. Issue 18 asks for 59 of 60 on both kinds of pose at the
//! evaluation seeds, and the test holds it to that. The tuning runs are ten times as long, for
//! figures that move by less than a sketch in 60; their floors are a little under what the
//! inference reaches now (593 and 599 of 600; 59 and 60 of 60 evaluated), so that it cannot
//! get worse unseen.

use doodle_gen::figure::{figure, Placement, Pose, Proportions, Style};
use doodle_gen::hand::Hand;
use doodle_gen::write::{to_json, to_svg, GenSketch, SvgTiming};
use doodle_gen::Rng;
use glam::DVec2;
use motion_doodles::report::RigReport;
use motion_doodles::rig::{build, infer, CharacterOptions, Facing, Joint, LinkRole, RigOptions};

/// The tolerance on joints, in torso lengths.
const JOINT_TOLERANCE: f64 = 0.12;

/// How many of `n` sketches are fully right, what was wrong with the rest, and how many of
/// the right ones say something is unclear all the same.
fn evaluate(seed: u64, n: usize, hard: bool) -> (usize, Vec<String>, usize) {
    let mut rng = Rng::new(seed);
    let mut right = 0;
    let mut misses = Vec::new();
    let mut doubted = 0;
    for case in 0..n {
        let props = Proportions::random(&mut rng);
        let pose = if hard { Pose::failure(&mut rng) } else { Pose::random(&mut rng) };
        let at = Placement {
            hip: DVec2::new(rng.range(350.0, 650.0), rng.range(300.0, 500.0)),
            rotation: rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            mirror: rng.chance(0.5),
        };
        // A quarter without layers (the order rule: the skeleton first, nothing after it).
        let layered = case % 4 != 3;
        let style = Style {
            outline_chance: rng.range(0.0, 0.6),
            bumps: rng.chance(0.3),
            shuffle: true,
            annotations: layered,
        };
        let hand = Hand {
            wobble: rng.range(0.3, 1.2),
            tremor: rng.range(0.1, 0.35),
            rate_hz: rng.range(60.0, 240.0),
            ..Hand::default()
        };
        let fig = figure(&props, &pose, &at, &style, &hand, &mut rng);
        let gen =
            GenSketch { canvas: DVec2::new(1000.0, 800.0), ground_y: None, strokes: fig.strokes.clone() };
        let svg = case % 2 == 1 && layered;
        let bytes = if svg {
            to_svg(&gen, SvgTiming::DataT)
        } else if layered {
            to_json(&gen)
        } else {
            let mut doc: serde_json::Value = serde_json::from_str(&to_json(&gen)).unwrap();
            for s in doc["strokes"].as_array_mut().unwrap() {
                s.as_object_mut().unwrap().remove("layer");
            }
            doc.to_string()
        };
        let format = if svg {
            "svg"
        } else if layered {
            "json"
        } else {
            "json, no layers"
        };
        let what = format!(
            "case {case} ({format}, turned {:.0}°{})",
            at.rotation.to_degrees(),
            if at.mirror { ", mirrored" } else { "" }
        );
        let sketch = match motion_doodles::import::from_bytes(bytes.as_bytes(), &Default::default()) {
            Ok(s) => s,
            Err(e) => panic!("{what}: the file does not import: {e}"),
        };
        let rig = match infer(&sketch, &RigOptions::default()) {
            Ok(r) => r,
            Err(e) => {
                misses.push(format!("{what}: refused: {e}"));
                continue;
            }
        };
        let wrong: Vec<String> = LinkRole::ALL
            .iter()
            .filter(|&&r| fig.strokes[rig.link(r).stroke].link != Some(r))
            .map(|r| format!("{r} on the {:?}", fig.strokes[rig.link(*r).stroke].link.map(|l| l.as_str())))
            .collect();
        if !wrong.is_empty() {
            misses.push(format!("{what}: labels: {}", wrong.join(", ")));
            continue;
        }
        let torso = fig.joints.hip.distance(fig.joints.neck);
        let far: Vec<String> = fig
            .joints
            .named()
            .iter()
            .filter_map(|(name, want)| {
                let off = rig.joints[Joint::from_name(name).unwrap()].distance(*want) / torso;
                (off > JOINT_TOLERANCE).then(|| format!("{name} {off:.2}"))
            })
            .collect();
        if !far.is_empty() {
            misses.push(format!("{what}: joints off (torso lengths): {}", far.join(", ")));
            continue;
        }
        let facing = if at.mirror { Facing::Left } else { Facing::Right };
        if rig.facing != facing {
            misses.push(format!("{what}: faces {:?}, drawn {facing:?}", rig.facing));
            continue;
        }
        let character = build(&sketch, &rig, &CharacterOptions::default());
        let report = RigReport::new(&rig, &character);
        // A mark bound to the wrong link may have had the other reading named.
        let named = |stroke: usize| rig.doubts.iter().any(|d| d.starts_with(&format!("stroke {stroke} ")));
        let unbound: Vec<String> = report
            .annotations
            .iter()
            .filter(|a| fig.strokes[a.stroke].link.map(|l| l.as_str()) != Some(a.link))
            .map(|a| {
                let doubt = if named(a.stroke) { " (named as unclear)" } else { "" };
                format!("stroke {} on the {}{doubt}", a.stroke, a.link)
            })
            .collect();
        let annotations =
            fig.strokes.iter().filter(|s| s.layer == motion_doodles::import::Layer::Annotation).count();
        if !unbound.is_empty() || report.annotations.len() != annotations {
            misses.push(format!(
                "{what}: annotations: {} of {annotations} bound; {}",
                report.annotations.len(),
                unbound.join(", ")
            ));
            continue;
        }
        right += 1;
        doubted += usize::from(!rig.doubts.is_empty());
    }
    (right, misses, doubted)
}

fn report(name: &str, (right, misses, doubted): &(usize, Vec<String>, usize), n: usize) {
    println!("{name}: {right} of {n} fully right ({doubted} of them with something named as unclear)");
    for m in misses {
        println!("  {m}");
    }
}

#[test]
fn hard_poses_on_the_tuning_seed() {
    let hard = evaluate(1818, 600, true);
    report("hard poses, tuning seed 1818", &hard, 600);
    assert!(hard.0 >= 588, "{} of 600", hard.0);
}

#[test]
fn ordinary_poses_on_the_tuning_seed() {
    let ordinary = evaluate(1819, 600, false);
    report("ordinary poses, tuning seed 1819", &ordinary, 600);
    assert!(ordinary.0 >= 594, "{} of 600", ordinary.0);
}

#[test]
fn hard_and_ordinary_poses_on_the_evaluation_seed() {
    let hard = evaluate(18060, 60, true);
    let ordinary = evaluate(18060 + 1, 60, false);
    report("hard poses, evaluation seed 18060", &hard, 60);
    report("ordinary poses, evaluation seed 18061", &ordinary, 60);
    assert!(hard.0 >= 59, "hard poses: {} of 60", hard.0);
    assert!(ordinary.0 >= 59, "ordinary poses: {} of 60", ordinary.0);
}

/// A figure whose leg is straight, whose foot points up along the shin and whose arm is
/// straight shows no way it faces: the rig says so, names the strokes, and says what to
/// redraw, in its report as in `doodle rig --json`.
#[test]
fn an_unclear_facing_is_named() {
    let mut rng = Rng::new(7);
    let props = Proportions::typical(120.0);
    let pose = Pose {
        torso: 0.0,
        head: 0.0,
        upper_arm: 0.4,
        lower_arm: 0.4,
        upper_leg: 0.3,
        lower_leg: 0.3,
        foot: std::f64::consts::FRAC_PI_2,
    };
    let at = Placement { hip: DVec2::new(500.0, 400.0), rotation: 0.0, mirror: false };
    let style = Style { outline_chance: 0.0, bumps: false, shuffle: false, annotations: false };
    let fig = figure(&props, &pose, &at, &style, &Hand::default(), &mut rng);
    let gen = GenSketch { canvas: DVec2::new(1000.0, 800.0), ground_y: None, strokes: fig.strokes.clone() };
    let sketch = motion_doodles::import::from_bytes(to_json(&gen).as_bytes(), &Default::default()).unwrap();
    let rig = infer(&sketch, &RigOptions::default()).unwrap();
    let foot = rig.link(LinkRole::Foot).stroke;
    assert_eq!(rig.doubts.len(), 1, "{:?}", rig.doubts);
    let d = &rig.doubts[0];
    assert!(d.starts_with("the facing is unclear") && d.contains(&format!("foot (stroke {foot})")), "{d}");
    assert!(d.contains("draw the foot pointing forward"), "{d}");
    let report = RigReport::new(&rig, &build(&sketch, &rig, &CharacterOptions::default()));
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["doubts"][0], serde_json::json!(d));
    assert!(report.to_text("x.json").contains("unclear: the facing is unclear"));
}
