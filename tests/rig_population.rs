//! Rig inference over a few hundred generated sketches with known answers: varied
//! proportions, poses from upright to lying and upside down, any stroke order and direction,
//! outlines and single lines, hand jitter and bumps. Prints the figures.

use doodle_gen::figure::{figure, Placement, Pose, Proportions, Style};
use doodle_gen::hand::Hand;
use doodle_gen::write::{to_sketch, GenSketch};
use doodle_gen::Rng;
use glam::DVec2;
use motion_doodles::rig::{infer, Facing, Joint, LinkRole, RigOptions};

struct Outcome {
    right: usize,
    wrong: usize,
    refused: usize,
    errors: Vec<f64>,
}

fn run(n: usize, seed: u64) -> Outcome {
    let mut rng = Rng::new(seed);
    let mut out = Outcome { right: 0, wrong: 0, refused: 0, errors: Vec::new() };
    for case in 0..n {
        let props = Proportions::random(&mut rng);
        let hard = rng.chance(0.4);
        let pose = if hard { Pose::hard(&mut rng) } else { Pose::random(&mut rng) };
        let at = Placement {
            hip: DVec2::new(rng.range(300.0, 700.0), rng.range(250.0, 450.0)),
            rotation: rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            mirror: rng.chance(0.5),
        };
        let style = Style {
            outline_chance: rng.range(0.0, 0.6),
            bumps: rng.chance(0.3),
            shuffle: true,
            annotations: false,
        };
        let hand = Hand {
            wobble: rng.range(0.3, 1.5),
            tremor: rng.range(0.1, 0.4),
            rate_hz: rng.range(60.0, 240.0),
            ..Hand::default()
        };
        let fig = figure(&props, &pose, &at, &style, &hand, &mut rng);
        let sketch = to_sketch(&GenSketch {
            canvas: DVec2::new(1000.0, 800.0),
            ground_y: None,
            strokes: fig.strokes.clone(),
        });
        match infer(&sketch, &RigOptions::default()) {
            Err(e) => {
                out.refused += 1;
                println!("case {case}: refused: {e}");
            }
            Ok(rig) => {
                let labels_right =
                    LinkRole::ALL.iter().all(|&r| fig.strokes[rig.link(r).stroke].link == Some(r));
                if !labels_right {
                    out.wrong += 1;
                    let got: Vec<String> = LinkRole::ALL
                        .iter()
                        .map(|&r| {
                            format!("{r}={:?}", fig.strokes[rig.link(r).stroke].link.map(|l| l.as_str()))
                        })
                        .collect();
                    println!("case {case}: wrong labels: {}", got.join(" "));
                    continue;
                }
                out.right += 1;
                let torso = fig.joints.hip.distance(fig.joints.neck);
                for (name, want) in fig.joints.named() {
                    let got = rig.joints[Joint::from_name(name).unwrap()];
                    out.errors.push(got.distance(want) / torso);
                }
                let facing = if at.mirror { Facing::Left } else { Facing::Right };
                assert_eq!(rig.facing, facing, "case {case}");
            }
        }
    }
    out
}

#[test]
fn labels_and_joints_on_generated_sketches() {
    let n = 400;
    let mut o = run(n, 2026);
    o.errors.sort_by(f64::total_cmp);
    let median = o.errors[o.errors.len() / 2];
    let p90 = o.errors[o.errors.len() * 9 / 10];
    println!(
        "{n} sketches: {} right, {} wrong, {} refused; joint error median {:.1}%, 90th percentile {:.1}% of the torso",
        o.right,
        o.wrong,
        o.refused,
        100.0 * median,
        100.0 * p90
    );
    assert!(o.right as f64 >= 0.99 * n as f64, "only {} of {n} labelled right", o.right);
    assert!(median < 0.05, "median joint error {:.1}% of the torso", 100.0 * median);
}
