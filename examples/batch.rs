//! Writes a batch of generated sketches — varied characters, random scripted doodles — as JSON
//! stroke logs: `cargo run --example batch -- DIR [N]`. `tests/run.sh` converts and validates
//! them.

use glam::DVec2;
use motion_doodles::gen::doodle::{doodle, random_script, DoodleSpec};
use motion_doodles::gen::figure::{figure, GenStroke, Placement, Pose, Proportions, Style};
use motion_doodles::gen::hand::Hand;
use motion_doodles::gen::write::{to_json, GenSketch};
use motion_doodles::gen::Rng;
use motion_doodles::import::Layer;

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "batch".into()));
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    std::fs::create_dir_all(&dir)?;
    let mut rng = Rng::new(2026);
    let hand = Hand::default();
    for k in 0..n {
        let props = Proportions::random(&mut rng);
        let leg = props.leg();
        let ground = 560.0;
        let at =
            Placement { hip: DVec2::new(700.0, ground - leg - 80.0), rotation: 0.0, mirror: rng.chance(0.3) };
        let style = Style { outline_chance: 0.4, bumps: rng.chance(0.3), shuffle: true, annotations: true };
        let fig = figure(&props, &Pose::random(&mut rng), &at, &style, &hand, &mut rng);
        let mut strokes = fig.strokes;
        let t = strokes.last().and_then(|s| s.samples.last()).map_or(0.0, |p| p.1) + 500.0;
        let script = random_script(3 + rng.below(5), &mut rng);
        let spec = DoodleSpec {
            start_x: 120.0,
            ground_y: ground,
            leg,
            slowness: rng.range(0.7, 1.5),
            overshoot: rng.chance(0.3),
        };
        let d = doodle(&script, &spec, &hand, &mut rng);
        let samples = d.samples.into_iter().map(|(p, dt)| (p, dt + t)).collect();
        strokes.push(GenStroke { samples, layer: Layer::Motion, link: None, color: "#cc0000", width: 1.5 });
        let sketch = GenSketch {
            canvas: DVec2::new(1400.0, 700.0),
            ground_y: rng.chance(0.5).then_some(ground),
            strokes,
        };
        std::fs::write(dir.join(format!("batch-{k:03}.json")), to_json(&sketch))?;
    }
    println!("wrote {n} sketches to {}", dir.display());
    Ok(())
}
