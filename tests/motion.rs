//! Motion quality over generated doodles on generated characters, in metres at a 1.75 m
//! character, with the figures printed.

use glam::DVec2;
use motion_doodles::doodle::{read, Kind, Thresholds};
use motion_doodles::gen::doodle::{doodle, random_script, DoodleSpec};
use motion_doodles::gen::figure::{figure, Placement, Pose as GenPose, Proportions, Style};
use motion_doodles::gen::hand::Hand;
use motion_doodles::gen::write::{to_sketch, GenSketch};
use motion_doodles::gen::Rng;
use motion_doodles::motion::{Motion, MotionOptions, Phase};
use motion_doodles::rig::{build, infer, Character, CharacterOptions, NodeId, Part, RigOptions, Side};

const GROUND: f64 = 560.0;

struct Figures {
    slide_cm: f64,
    below_cm: f64,
    apex_err: f64,
    apex_frames: f64,
    flip_turn_deg: f64,
    flip_upright_deg: f64,
    landing_err: f64,
    bone_err: f64,
    speed_jump: f64,
    speed_jump_flight: f64,
    cases: usize,
}

fn character(rng: &mut Rng, props: Proportions) -> Character {
    let fig = figure(
        &props,
        &GenPose::sketchy(),
        &Placement { hip: DVec2::new(500.0, 250.0), rotation: 0.0, mirror: false },
        &Style { outline_chance: 0.3, bumps: false, shuffle: true, annotations: true },
        &Hand::default(),
        rng,
    );
    let sketch =
        to_sketch(&GenSketch { canvas: DVec2::new(1000.0, 800.0), ground_y: None, strokes: fig.strokes });
    let rig = infer(&sketch, &RigOptions::default()).expect("generated characters rig");
    build(&sketch, &rig, &CharacterOptions::default())
}

fn measure(ch: &Character, rng: &mut Rng, f: &mut Figures) {
    let script = random_script(3 + rng.below(5), rng);
    let spec =
        DoodleSpec { start_x: 150.0, ground_y: GROUND, leg: ch.leg_length, slowness: 1.0, overshoot: false };
    let d = doodle(&script, &spec, &Hand::default(), rng);
    let read = read(&d.samples, Thresholds::default().params(ch.leg_length, GROUND));
    let m = Motion::new(ch, &read, d.samples[0].0.x, &MotionOptions::default());
    let metres = 1.75 / ch.height;
    let leg = ch.leg_length;
    let sk = &ch.skeleton;
    let fps = 30.0;
    let frame_ms = 1000.0 / fps;
    let foot =
        [sk.index(NodeId::limb(Part::Foot, Side::Near)), sk.index(NodeId::limb(Part::Foot, Side::Far))];
    // The ball of the foot: what stays put on the ground, flat or on tip-toe.
    let ball =
        [sk.index(NodeId::limb(Part::Toes, Side::Near)), sk.index(NodeId::limb(Part::Toes, Side::Far))];
    // Bone lengths and ground, every 10 ms.
    let rest = sk.world(&sk.rest_pose());
    let mut t = m.span.0;
    while t <= m.span.1 {
        let pose = m.pose_at(t);
        let w = sk.world(&pose);
        for (i, n) in sk.nodes.iter().enumerate() {
            if let Some(p) = n.parent {
                let a = rest[i].translation.distance(rest[p].translation);
                let b = w[i].translation.distance(w[p].translation);
                f.bone_err = f.bone_err.max((a - b).abs() * metres);
            }
        }
        f.below_cm = f.below_cm.max(-m.lowest(&pose) * metres * 100.0);
        t += 10.0;
    }
    // Planted feet: the ankle of a foot that stays put.
    for ph in &m.phases {
        if let Phase::Ground { t0, t1, .. } = ph {
            for (s, &b) in ball.iter().enumerate() {
                let at = |t: f64| sk.world(&m.pose_at(t))[b].translation;
                let (a, b) = (at(*t0 + 1.0), at(*t1 - 1.0));
                // Only feet that do not travel in this phase.
                if (a.x - b.x).abs() > 0.02 * leg {
                    continue;
                }
                let mut lo = DVec2::splat(f64::INFINITY);
                let mut hi = DVec2::splat(f64::NEG_INFINITY);
                let mut t = *t0 + 1.0;
                while t < *t1 - 1.0 {
                    let p = at(t);
                    if m.planted(t)[s] {
                        lo = lo.min(p);
                        hi = hi.max(p);
                    }
                    t += 10.0;
                }
                if lo.x.is_finite() {
                    let cm = (hi.x - lo.x) * metres * 100.0;
                    if cm > f.slide_cm && std::env::var("DEBUG_SLIDE").is_ok() {
                        let kinds: Vec<&str> = read
                            .segments
                            .iter()
                            .filter(|x| x.start_ms <= *t1 && x.end_ms >= *t0)
                            .map(|x| x.kind.as_str())
                            .collect();
                        println!("slide {cm:.2} cm side {s} in {t0:.0}..{t1:.0} {kinds:?} lo {lo:.2} hi {hi:.2} leg {leg:.1}");
                    }
                    f.slide_cm = f.slide_cm.max(cm);
                }
            }
        }
    }
    // Jumps: the centre-of-mass apex against the drawn peak lifted by the standing COM.
    let com_rest = ch.centre_of_mass(&sk.rest_pose()).y;
    for s in &read.segments {
        if !matches!(s.kind, Kind::Jump | Kind::Leap) {
            continue;
        }
        let peak_t = s.peak_ms.unwrap();
        let want = GROUND - s.peak.unwrap().y + com_rest;
        let (mut best_t, mut best_y) = (0.0, f64::NEG_INFINITY);
        let mut t = s.start_ms;
        while t <= s.end_ms {
            let y = ch.centre_of_mass(&m.pose_at(t)).y;
            if y > best_y {
                (best_t, best_y) = (t, y);
            }
            t += 1.0;
        }
        f.apex_err = f.apex_err.max((best_y - want).abs() / leg);
        f.apex_frames = f.apex_frames.max((best_t - peak_t).abs() / frame_ms);
    }
    // Flips: total turn and uprightness at the end.
    let hips = sk.index(NodeId::trunk(Part::Hips));
    for ph in &m.phases {
        if let Phase::Air { spin: Some((s0, s1, total)), t1, .. } = ph {
            let a0 = m.pose_at(*s0).angles[hips];
            let a1 = m.pose_at(*s1 - 0.01).angles[hips];
            let n = (total.abs() / std::f64::consts::TAU).round();
            f.flip_turn_deg =
                f.flip_turn_deg.max(((a1 - a0).abs() - n * 360f64.to_radians()).abs().to_degrees());
            // Just before touch-down the body is a whole number of turns round, so upright.
            let end = m.pose_at(*t1 - 0.01).angles[hips];
            let turns = end / std::f64::consts::TAU;
            let upright = ((turns - turns.round()) * 360.0).abs();
            f.flip_upright_deg = f.flip_upright_deg.max(upright);
        }
    }
    // Landings: feet at the drawn landing spot.
    for s in read.segments.iter().filter(|s| s.landing.is_some()) {
        let want = s.landing.unwrap().x - d.samples[0].0.x;
        let w = sk.world(&m.pose_at(s.end_ms));
        let near = w[foot[0]].translation.x;
        let far = w[foot[1]].translation.x;
        let e = (near - want).abs().min((far - want).abs()) / leg;
        f.landing_err = f.landing_err.max(e);
    }
    // Joint speeds across stage boundaries.
    let clip = m.bake(fps);
    let flight_ends: Vec<f64> = m
        .phases
        .iter()
        .filter_map(|p| if let Phase::Air { t0, t1, .. } = p { Some([*t0, *t1]) } else { None })
        .flatten()
        .collect();
    let boundaries: Vec<f64> =
        clip.stage_times.iter().map(|tb| m.span.0 + tb * 1000.0).chain(flight_ends.iter().copied()).collect();
    for t in boundaries {
        let at_flight_end = flight_ends.iter().any(|e| (e - t).abs() < 1e-6);
        if t <= m.span.0 + 2.0 || t >= m.span.1 - 2.0 {
            continue;
        }
        let h = 2.0;
        let p = |t: f64| sk.world(&m.pose_at(t));
        let (a, b, c) = (p(t - h), p(t), p(t + h));
        for i in 0..sk.nodes.len() {
            let v0 = (b[i].translation - a[i].translation) / h;
            let v1 = (c[i].translation - b[i].translation) / h;
            // m/s: px/ms × metres/px × 1000.
            let jump = (v1 - v0).length() * metres * 1000.0;
            if jump > f.speed_jump && std::env::var("DEBUG_SPEED").is_ok() {
                let kinds: Vec<&str> = read
                    .segments
                    .iter()
                    .filter(|s| s.start_ms <= t + 1.0 && s.end_ms >= t - 1.0)
                    .map(|s| s.kind.as_str())
                    .collect();
                println!("speed jump {jump:.1} m/s at {t:.1} ms node {} in {kinds:?}", sk.nodes[i].id);
                for dt in [-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 6.0] {
                    let q = m.pose_at(t + dt);
                    println!("   {dt}: {:?} root {:.2}", sk.world(&q)[i].translation, q.root);
                }
            }
            if at_flight_end {
                f.speed_jump_flight = f.speed_jump_flight.max(jump);
            } else {
                f.speed_jump = f.speed_jump.max(jump);
            }
        }
    }
    f.cases += 1;
}

#[test]
fn motion_quality_on_generated_cases() {
    let mut rng = Rng::new(31);
    let mut f = Figures {
        slide_cm: 0.0,
        below_cm: 0.0,
        apex_err: 0.0,
        apex_frames: 0.0,
        flip_turn_deg: 0.0,
        flip_upright_deg: 0.0,
        landing_err: 0.0,
        bone_err: 0.0,
        speed_jump: 0.0,
        speed_jump_flight: 0.0,
        cases: 0,
    };
    let shapes = [
        ("typical", Proportions::typical(80.0)),
        ("long legs", Proportions { upper_leg: 85.0, lower_leg: 80.0, ..Proportions::typical(70.0) }),
        ("big head", Proportions { head_radius: 45.0, ..Proportions::typical(70.0) }),
        ("short legs", Proportions { upper_leg: 30.0, lower_leg: 28.0, ..Proportions::typical(80.0) }),
    ];
    for (name, props) in shapes {
        let ch = character(&mut rng, props);
        for _ in 0..25 {
            measure(&ch, &mut rng, &mut f);
        }
        println!("after {name}: {} cases", f.cases);
    }
    println!(
        "stance foot slide {:.2} cm; lowest {:.2} cm below the ground; jump apex {:.2}% of the leg, {:.2} frames; \
         flip turn error {:.2}°, landing {:.2}° off upright; landings {:.2}% of the leg; bone length error {:.1e} m; \
         largest joint speed change at a stage boundary {:.2} m/s, at a take-off or touch-down {:.2} m/s",
        f.slide_cm,
        f.below_cm,
        100.0 * f.apex_err,
        f.apex_frames,
        f.flip_turn_deg,
        f.flip_upright_deg,
        100.0 * f.landing_err,
        f.bone_err,
        f.speed_jump,
        f.speed_jump_flight
    );
    assert!(f.slide_cm < 1.0, "stance foot slides {:.2} cm", f.slide_cm);
    assert!(f.below_cm <= 1.0, "{:.2} cm below the ground", f.below_cm);
    assert!(f.apex_err <= 0.02, "apex {:.2}% of the leg off", 100.0 * f.apex_err);
    assert!(f.apex_frames <= 1.0, "apex {:.2} frames off", f.apex_frames);
    assert!(f.flip_turn_deg <= 5.0);
    assert!(f.flip_upright_deg <= 15.0);
    assert!(f.landing_err <= 0.05, "landing {:.2}% of the leg off", 100.0 * f.landing_err);
    assert!(f.bone_err <= 1e-5);
    // Stated bounds: within a phase of contact or of flight, joint speeds change smoothly; the
    // launch into a drawn flight and the touch-down out of it are impulses (the doodle asks for
    // the flight's speed at once), bounded separately.
    assert!(f.speed_jump <= 5.0, "{:.2} m/s at a stage boundary", f.speed_jump);
    assert!(f.speed_jump_flight <= 20.0, "{:.2} m/s at a take-off or touch-down", f.speed_jump_flight);
}

#[test]
fn motion_quality_on_every_example() {
    use motion_doodles::doodle::{ground_y, pen_path};
    use motion_doodles::import::{from_file, Options};
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in
        ["walker.json", "walker.svg", "leaper.json", "leaper.svg", "flipper.svg", "flipper.quickdraw.ndjson"]
    {
        let sketch = from_file(&dir.join(name), &Options::default()).unwrap();
        let rig = infer(&sketch, &RigOptions::default()).unwrap();
        let ch = build(&sketch, &rig, &CharacterOptions::default());
        let path = pen_path(&sketch);
        let g = ground_y(&sketch, &path, 0.0);
        let read = read(&path, Thresholds::default().params(ch.leg_length, g));
        let m = Motion::new(&ch, &read, path[0].0.x, &MotionOptions::default());
        let metres = 1.75 / ch.height;
        let sk = &ch.skeleton;
        let ball =
            [sk.index(NodeId::limb(Part::Toes, Side::Near)), sk.index(NodeId::limb(Part::Toes, Side::Far))];
        let (mut below, mut slide) = (0.0f64, 0.0f64);
        for ph in &m.phases {
            if let Phase::Ground { t0, t1, .. } = ph {
                for (s, &b) in ball.iter().enumerate() {
                    let mut lo = f64::INFINITY;
                    let mut hi = f64::NEG_INFINITY;
                    let mut t = *t0 + 1.0;
                    while t < *t1 - 1.0 {
                        if m.planted(t)[s] {
                            let x = sk.world(&m.pose_at(t))[b].translation.x;
                            lo = lo.min(x);
                            hi = hi.max(x);
                        }
                        t += 10.0;
                    }
                    if lo.is_finite() {
                        slide = slide.max((hi - lo) * metres * 100.0);
                    }
                }
            }
        }
        let mut t = m.span.0;
        while t <= m.span.1 {
            below = below.max(-m.lowest(&m.pose_at(t)) * metres * 100.0);
            t += 10.0;
        }
        println!("{name}: stance slide {slide:.2} cm, lowest {below:.2} cm below the ground");
        assert!(slide < 1.0, "{name}: stance foot slides {slide:.2} cm");
        assert!(below <= 1.0, "{name}: {below:.2} cm below the ground");
    }
}
