//! Motion quality over generated doodles on generated characters, in metres at a 1.75 m
//! character, with the figures printed.

use doodle_gen::doodle::{doodle, random_script, DoodleSpec};
use doodle_gen::figure::{figure, Placement, Pose as GenPose, Proportions, Style};
use doodle_gen::hand::Hand;
use doodle_gen::write::{to_sketch, GenSketch};
use doodle_gen::Rng;
use glam::DVec2;
use motion_doodles::doodle::{read, Direction, Doodle, Kind, Style as DoodleStyle, Thresholds};
use motion_doodles::motion::{Motion, MotionOptions, Phase};
use motion_doodles::rig::{build, infer, Character, CharacterOptions, NodeId, Part, RigOptions, Side};

const GROUND: f64 = 560.0;

#[derive(Default)]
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
    com_jump: f64,
    flight_speed: f64,
    heel_strikes: usize,
    strike_pitch_min: f64,
    strike_heel_cm: f64,
    toe_strikes: usize,
    toe_pitch_min: f64,
    toe_off_cm: f64,
    strikes_not_flat: usize,
    start_cm: f64,
    pop: f64,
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

/// The kinds of the segments going on at `t` ms, for the figures' debugging lines.
fn kinds_at(read: &motion_doodles::doodle::Doodle, t: f64) -> Vec<&'static str> {
    read.segments
        .iter()
        .filter(|s| s.start_ms <= t + 1.0 && s.end_ms >= t - 1.0)
        .map(|s| s.kind.as_str())
        .collect()
}

fn dir(seg: &motion_doodles::doodle::Segment) -> f64 {
    if seg.direction == Direction::Backward {
        -1.0
    } else {
        1.0
    }
}

/// The back of a foot's heel on the ground, in the reference pose: what it turns about when
/// the toes are raised.
fn heel_rest(ch: &Character, foot: usize) -> DVec2 {
    let ankle = ch.skeleton.nodes[foot].rest;
    let back = ch
        .extent
        .hulls
        .iter()
        .filter(|(n, _, _)| *n == foot)
        .flat_map(|(_, h, _)| h.iter().map(|p| p.x))
        .fold(ankle.x, f64::min);
    DVec2::new(back, 0.0)
}

/// The most the point a planted foot stands on moves along the ground in one contact, cm: the
/// ball while the heel is up or the foot flat, the back of the heel while the toes are up or
/// the foot flat.
fn contact_slide(m: &Motion, metres: f64) -> f64 {
    let ch = m.character();
    let sk = &ch.skeleton;
    let foot = [Side::Near, Side::Far].map(|s| sk.index(NodeId::limb(Part::Foot, s)));
    let ball = [Side::Near, Side::Far].map(|s| sk.index(NodeId::limb(Part::Toes, s)));
    let mut worst = 0.0f64;
    for ph in &m.phases {
        let Phase::Ground { t0, t1, .. } = ph else { continue };
        for s in 0..2 {
            let mut ball_x = (f64::INFINITY, f64::NEG_INFINITY);
            let mut heel_x = (f64::INFINITY, f64::NEG_INFINITY);
            let mut t = *t0 + 1.0;
            while t < *t1 - 1.0 {
                if m.planted(t)[s] {
                    let pose = m.pose_at(t);
                    let w = sk.world(&pose);
                    let pitch = w[foot[s]].matrix2.x_axis.to_angle().to_degrees();
                    let b = w[ball[s]].translation.x;
                    let h = sk.skinning(&pose)[foot[s]].transform_point2(heel_rest(ch, foot[s])).x;
                    if pitch < 0.5 {
                        ball_x = (ball_x.0.min(b), ball_x.1.max(b));
                    }
                    if pitch > -0.5 {
                        heel_x = (heel_x.0.min(h), heel_x.1.max(h));
                    }
                }
                t += 10.0;
            }
            for (lo, hi) in [ball_x, heel_x] {
                if lo.is_finite() {
                    worst = worst.max((hi - lo) * metres * 100.0);
                }
            }
        }
    }
    worst
}

/// Heel strikes: a stomp step forward arrives toes up on its heel, which is on the ground, and
/// the foot then rolls down flat; stepping backward it arrives on its ball, heel up.
fn strikes(m: &Motion, read: &motion_doodles::doodle::Doodle, metres: f64, f: &mut Figures) {
    let ch = m.character();
    let sk = &ch.skeleton;
    let foot = [Side::Near, Side::Far].map(|s| sk.index(NodeId::limb(Part::Foot, s)));
    let ball = [Side::Near, Side::Far].map(|s| sk.index(NodeId::limb(Part::Toes, s)));
    for seg in read.segments.iter().filter(|x| x.kind == Kind::Step && x.style == DoodleStyle::Stomp) {
        let t = seg.end_ms - 0.5;
        if t <= m.span.0 {
            continue;
        }
        let back = seg.direction == Direction::Backward;
        let pose = m.pose_at(t);
        let w = sk.world(&pose);
        // The foot that arrives is the one furthest along the step.
        let s = if w[foot[0]].translation.x * dir(seg) > w[foot[1]].translation.x * dir(seg) { 0 } else { 1 };
        let pitch = w[foot[s]].matrix2.x_axis.to_angle().to_degrees();
        // The point it comes down on.
        let strike = if back {
            w[ball[s]].translation.y - sk.nodes[ball[s]].rest.y
        } else {
            sk.skinning(&pose)[foot[s]].transform_point2(heel_rest(ch, foot[s])).y
        } * metres
            * 100.0;
        if std::env::var("DEBUG_HEEL").is_ok() && (pitch.abs() < 10.0 || strike.abs() > 1.0) {
            println!(
                "strike at {t:.0}: foot {s} pitch {pitch:.1} strike point {strike:.2} cm, {:?}",
                seg.direction
            );
        }
        let (strikes, pitch_min, off) = if back {
            (&mut f.toe_strikes, &mut f.toe_pitch_min, &mut f.toe_off_cm)
        } else {
            (&mut f.heel_strikes, &mut f.strike_pitch_min, &mut f.strike_heel_cm)
        };
        *strikes += 1;
        *pitch_min = pitch_min.min(if back { -pitch } else { pitch });
        *off = off.max(strike.abs());
        // Flat again before it next leaves the ground (or the clip ends), unless after a step
        // back it stays on its ball to walk on tip-toe or to spring off again.
        let next = read.segments.iter().find(|x| x.start_ms >= seg.end_ms - 1.0);
        let on_ball = |x: &motion_doodles::doodle::Segment| {
            (x.kind == Kind::Step && x.style == DoodleStyle::Tiptoe)
                || !matches!(x.kind, Kind::Step | Kind::Stand)
        };
        if back && next.is_some_and(on_ball) {
            continue;
        }
        let mut t = seg.end_ms;
        let mut flat = false;
        while t < m.span.1 && m.planted(t)[s] {
            let w = sk.world(&m.pose_at(t));
            let p = w[foot[s]].matrix2.x_axis.to_angle().to_degrees();
            if (!back && p < 1.0) || (back && p > -1.0) {
                flat = true;
                break;
            }
            t += 1.0;
        }
        if !flat && t < m.span.1 {
            if std::env::var("DEBUG_HEEL").is_ok() {
                let next: Vec<String> = read
                    .segments
                    .iter()
                    .filter(|x| x.start_ms >= seg.end_ms - 1.0)
                    .take(2)
                    .map(|x| {
                        format!(
                            "{} {} {:?} {:.0}",
                            x.kind.as_str(),
                            x.style.as_str(),
                            x.direction,
                            x.start_ms
                        )
                    })
                    .collect();
                println!(
                    "not flat: {:?} stomp ending {:.0}, lifted at {t:.0}, then {next:?}",
                    seg.direction, seg.end_ms
                );
            }
            f.strikes_not_flat += 1;
        }
    }
}

fn measure(ch: &Character, rng: &mut Rng, f: &mut Figures) {
    let script = random_script(3 + rng.below(5), rng);
    let spec = DoodleSpec {
        start_x: 150.0,
        ground_y: GROUND,
        leg: ch.leg_length,
        slowness: 1.0,
        overshoot: false,
        variety: false,
    };
    let d = doodle(&script, &spec, &Hand::default(), rng);
    let drawn = read(&d.samples, Thresholds::default().params(ch.leg_length, GROUND), &[]);
    let m = Motion::new(ch, &drawn, d.samples[0].0.x, &MotionOptions::default());
    // The segments at the times the motion gives them (later than drawn after a flip drawn
    // quicker than a body turns).
    let read = Doodle { params: drawn.params.clone(), segments: m.segments().cloned().collect() };
    let metres = 1.75 / ch.height;
    let leg = ch.leg_length;
    let sk = &ch.skeleton;
    let fps = 30.0;
    let frame_ms = 1000.0 / fps;
    let foot = [Side::Near, Side::Far].map(|s| sk.index(NodeId::limb(Part::Foot, s)));
    // The clip starts in the reference pose at the doodle's first point.
    let first = sk.world(&m.pose_at(m.span.0));
    let mut rest_pose = sk.rest_pose();
    rest_pose.root.x -= sk.nodes[foot[0]].rest.x;
    let start_off = first
        .iter()
        .zip(sk.world(&rest_pose))
        .map(|(a, b)| a.translation.distance(b.translation))
        .fold(0.0, f64::max);
    f.start_cm = f.start_cm.max(start_off * metres * 100.0);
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
        let below = -m.lowest(&pose) * metres * 100.0;
        if below > f.below_cm && std::env::var("DEBUG_BELOW").is_ok() {
            let kinds = kinds_at(&read, t);
            let lowest_joint = sk
                .world(&pose)
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.translation.y.total_cmp(&b.1.translation.y))
                .map(|(i, w)| format!("{} at {:.2}", sk.nodes[i].id, w.translation.y))
                .unwrap();
            let posed = ch.posed_strokes(&pose);
            let (si, vi, y) = posed
                .iter()
                .enumerate()
                .flat_map(|(si, st)| st.iter().enumerate().map(move |(vi, p)| (si, vi, p.y)))
                .min_by(|a, b| a.2.total_cmp(&b.2))
                .unwrap();
            let st = &ch.strokes[si];
            let names: Vec<String> =
                st.weights[vi].iter().map(|(n, w)| format!("{}:{w:.2}", sk.nodes[*n].id)).collect();
            println!("below {below:.2} cm at {t:.0} ms in {kinds:?}; lowest joint {lowest_joint}; vertex {vi} of stroke {si} ({:?}) at {y:.2} rest {:.2} {names:?}", st.kind, st.rest[vi]);
        }
        f.below_cm = f.below_cm.max(below);
        t += 10.0;
    }
    // Planted feet: the point a foot stands on stays put.
    f.slide_cm = f.slide_cm.max(contact_slide(&m, metres));
    strikes(&m, &read, metres, f);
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
        if let Phase::Air { spin: Some(spin), flight, .. } = ph {
            let (s0, s1, total) = (&spin.t0, &spin.t1, &spin.total);
            let t1 = &flight.times[2];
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
    // Joint speeds across stage boundaries, take-offs and touch-downs included, and the
    // centre of mass's velocity through take-offs and touch-downs.
    let clip = m.bake(fps);
    let flight_ends: Vec<f64> = m
        .phases
        .iter()
        .filter_map(|p| {
            if let Phase::Air { flight, .. } = p {
                Some([flight.times[0], flight.times[2]])
            } else {
                None
            }
        })
        .flatten()
        .collect();
    let boundaries: Vec<f64> =
        clip.stage_times.iter().map(|tb| m.span.0 + tb * 1000.0).chain(flight_ends.iter().copied()).collect();
    // m/s from px/ms.
    let ms = metres * 1000.0;
    let h = 0.5;
    for t in boundaries {
        if t <= m.span.0 + 2.0 || t >= m.span.1 - 2.0 {
            continue;
        }
        let at_flight_end = flight_ends.iter().any(|e| (e - t).abs() < 1e-6);
        let poses = [t - h, t, t + h].map(|t| m.pose_at(t));
        if at_flight_end {
            let c = poses.each_ref().map(|p| ch.centre_of_mass(p));
            let jump = ((c[2] - c[1]) - (c[1] - c[0])).length() / h * ms;
            if jump > f.com_jump && std::env::var("DEBUG_COM").is_ok() {
                println!(
                    "centre of mass velocity change {jump:.2} m/s at {t:.1} ms in {:?}",
                    kinds_at(&read, t)
                );
            }
            f.com_jump = f.com_jump.max(jump);
            let v = (c[1] - c[0]).length() / h * ms;
            f.flight_speed = f.flight_speed.max(v);
        }
        let [a, b, c] = poses.each_ref().map(|p| sk.world(p));
        for i in 0..sk.nodes.len() {
            let v0 = (b[i].translation - a[i].translation) / h;
            let v1 = (c[i].translation - b[i].translation) / h;
            let jump = (v1 - v0).length() * ms;
            if jump > f.speed_jump && std::env::var("DEBUG_SPEED").is_ok() {
                let kinds = kinds_at(&read, t);
                println!(
                    "speed jump {jump:.1} m/s at {t:.1} ms (flight end: {at_flight_end}) node {} in {kinds:?}; v {:.2} -> {:.2}",
                    sk.nodes[i].id,
                    v0 * ms,
                    v1 * ms
                );
            }
            f.speed_jump = f.speed_jump.max(jump);
        }
    }
    // Pops anywhere, not only at stage boundaries: every 3 ms on every fifth case, how much a
    // joint's velocity changes across 0.5 ms more than it does just before and after (a kink
    // stands out; steady acceleration, however hard, does not).
    if f.cases % 5 == 0 {
        let h = 0.5;
        let mut t = m.span.0 + 2.0 * h;
        while t < m.span.1 - 2.0 * h {
            let w = [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| sk.world(&m.pose_at(t + k * h)));
            for (i, node) in sk.nodes.iter().enumerate() {
                let v: Vec<DVec2> =
                    w.windows(2).map(|p| (p[1][i].translation - p[0][i].translation) / h).collect();
                let (before, here, after) = (v[1] - v[0], v[2] - v[1], v[3] - v[2]);
                let kink = (here - (before + after) / 2.0).length() * metres * 1000.0;
                if kink > f.pop && std::env::var("DEBUG_POP").is_ok() {
                    println!("kink {kink:.2} m/s at {t:.1} ms, node {}", node.id);
                }
                f.pop = f.pop.max(kink);
            }
            t += 3.0;
        }
    }
    f.cases += 1;
}

#[test]
fn motion_quality_on_generated_cases() {
    let seed = std::env::var("MOTION_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(31);
    let mut rng = Rng::new(seed);
    let mut f =
        Figures { strike_pitch_min: f64::INFINITY, toe_pitch_min: f64::INFINITY, ..Figures::default() };
    let shapes = [
        ("typical", Proportions::typical(80.0)),
        ("long legs", Proportions { upper_leg: 85.0, lower_leg: 80.0, ..Proportions::typical(70.0) }),
        ("big head", Proportions { head_radius: 45.0, ..Proportions::typical(70.0) }),
        ("short legs", Proportions { upper_leg: 30.0, lower_leg: 28.0, ..Proportions::typical(80.0) }),
    ];
    // Three characters of each shape, 25 doodles on each: 300 cases.
    for (name, props) in shapes {
        for _ in 0..3 {
            let ch = character(&mut rng, props.clone());
            for _ in 0..25 {
                measure(&ch, &mut rng, &mut f);
            }
        }
        println!("after {name}: {} cases", f.cases);
    }
    println!(
        "stance foot slide {:.2} cm; lowest {:.2} cm below the ground; jump apex {:.2}% of the leg, {:.2} frames; \
         flip turn error {:.2}°, landing {:.2}° off upright; landings {:.2}% of the leg; bone length error {:.1e} m; \
         largest joint speed change at a stage boundary, take-off or touch-down {:.2} m/s; centre of mass \
         velocity change through a take-off or touch-down {:.2} m/s at speeds up to {:.2} m/s; stomps forward: {} heel \
         strikes, toes up at least {:.1}°, heel within {:.2} cm of the ground; stomps backward: {} toe strikes, heel up \
         at least {:.1}°, ball within {:.2} cm of the ground; {} not rolled flat; first frame {:.2} cm from the \
         reference pose",
        f.slide_cm,
        f.below_cm,
        100.0 * f.apex_err,
        f.apex_frames,
        f.flip_turn_deg,
        f.flip_upright_deg,
        100.0 * f.landing_err,
        f.bone_err,
        f.speed_jump,
        f.com_jump,
        f.flight_speed,
        f.heel_strikes,
        f.strike_pitch_min,
        f.strike_heel_cm,
        f.toe_strikes,
        f.toe_pitch_min,
        f.toe_off_cm,
        f.strikes_not_flat,
        f.start_cm,
    );
    println!("largest kink in a joint's velocity anywhere {:.2} m/s", f.pop);
    assert!(f.pop <= 2.5, "a joint's velocity kinks by {:.2} m/s", f.pop);
    assert!(f.cases >= 300);
    assert!(f.start_cm < 0.1, "the clip starts {:.2} cm from the reference pose", f.start_cm);
    assert!(f.slide_cm < 1.0, "stance foot slides {:.2} cm", f.slide_cm);
    assert!(f.below_cm <= 1.0, "{:.2} cm below the ground", f.below_cm);
    assert!(f.apex_err <= 0.02, "apex {:.2}% of the leg off", 100.0 * f.apex_err);
    assert!(f.apex_frames <= 1.0, "apex {:.2} frames off", f.apex_frames);
    assert!(f.flip_turn_deg <= 5.0);
    assert!(f.flip_upright_deg <= 15.0);
    assert!(f.landing_err <= 0.05, "landing {:.2}% of the leg off", 100.0 * f.landing_err);
    assert!(f.bone_err <= 1e-5);
    // Stated bound: no joint's velocity changes by more than 2.5 m/s across a stage boundary,
    // a take-off or a touch-down (measured over 0.5 ms either side, so the sharpest pushes
    // count a little, as does a toe coming to rest), while the flights themselves run at up
    // to the speed printed.
    assert!(f.speed_jump <= 2.5, "{:.2} m/s at a stage boundary", f.speed_jump);
    // No pop: the centre of mass keeps its velocity into and out of the air.
    assert!(f.com_jump <= 1.0, "centre of mass velocity changes {:.2} m/s", f.com_jump);
    assert!(f.heel_strikes >= 20, "only {} stomp steps", f.heel_strikes);
    assert!(f.strike_pitch_min >= 10.0, "a stomp lands only {:.1}° toes up", f.strike_pitch_min);
    assert!(f.strike_heel_cm <= 1.0, "a heel strikes {:.2} cm off the ground", f.strike_heel_cm);
    assert!(f.toe_strikes >= 10, "only {} stomp steps backward", f.toe_strikes);
    assert!(f.toe_pitch_min >= 10.0, "a backward stomp lands only {:.1}° heel up", f.toe_pitch_min);
    assert!(f.toe_off_cm <= 1.0, "a toe strikes {:.2} cm off the ground", f.toe_off_cm);
    assert_eq!(f.strikes_not_flat, 0, "feet that stay on their heels or toes");
}

#[test]
fn motion_quality_on_every_example() {
    use motion_doodles::doodle::{ground_y, pen_path};
    use motion_doodles::import::{from_file, Options};
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut f =
        Figures { strike_pitch_min: f64::INFINITY, toe_pitch_min: f64::INFINITY, ..Figures::default() };
    for name in [
        "walker.json",
        "walker.svg",
        "leaper.json",
        "leaper.svg",
        "flipper.svg",
        "flipper.quickdraw.ndjson",
        "stomper.json",
        // The walker with the mode key pressed: a low jump, a high step, a flip kept, a
        // stomp made a low leap.
        "../tests/data/walker-mode-key.json",
    ] {
        let sketch = from_file(&dir.join(name), &Options::default()).unwrap();
        let rig = infer(&sketch, &RigOptions::default()).unwrap();
        let ch = build(&sketch, &rig, &CharacterOptions::default());
        let path = pen_path(&sketch);
        let g = ground_y(&sketch, &path, 0.0);
        let drawn = read(&path, Thresholds::default().params(ch.leg_length, g), sketch.modes());
        let m = Motion::new(&ch, &drawn, path[0].0.x, &MotionOptions::default());
        let read = Doodle { params: drawn.params.clone(), segments: m.segments().cloned().collect() };
        let metres = 1.75 / ch.height;
        let slide = contact_slide(&m, metres);
        let mut below = 0.0f64;
        let mut t = m.span.0;
        while t <= m.span.1 {
            let pose = m.pose_at(t);
            let low = m.lowest(&pose);
            // The quick lowest point is the lowest of every joint and every posed vertex's
            // ribbon edge (half the pen width below it).
            let joints =
                ch.skeleton.world(&pose).iter().map(|w| w.translation.y).fold(f64::INFINITY, f64::min);
            let ink = ch
                .posed_strokes(&pose)
                .iter()
                .zip(&ch.strokes)
                .flat_map(|(pts, s)| pts.iter().map(move |p| p.y - s.width / 2.0))
                .fold(f64::INFINITY, f64::min);
            assert!(
                (low - joints.min(ink)).abs() < 1e-9,
                "{name} at {t} ms: lowest {low}, every point {}",
                joints.min(ink)
            );
            below = below.max(-low * metres * 100.0);
            t += 10.0;
        }
        // The clip starts standing in the reference pose, the feet at the doodle's first point.
        let sk = &ch.skeleton;
        let first = sk.world(&m.pose_at(m.span.0));
        let mut rest_pose = sk.rest_pose();
        rest_pose.root.x -= sk.nodes[sk.index(NodeId::limb(Part::Foot, Side::Near))].rest.x;
        let rest = sk.world(&rest_pose);
        let off =
            first.iter().zip(&rest).map(|(a, b)| a.translation.distance(b.translation)).fold(0.0, f64::max);
        println!("{name}: first frame {:.2} cm from the reference pose", off * metres * 100.0);
        assert!(off * metres * 100.0 < 0.1, "{name}: the clip does not start in the reference pose");
        let before = (f.heel_strikes, f.toe_strikes);
        strikes(&m, &read, metres, &mut f);
        println!(
            "{name}: stance slide {slide:.2} cm, lowest {below:.2} cm below the ground, {} heel and {} toe strikes",
            f.heel_strikes - before.0,
            f.toe_strikes - before.1
        );
        assert!(slide < 1.0, "{name}: stance foot slides {slide:.2} cm");
        assert!(below <= 1.0, "{name}: {below:.2} cm below the ground");
    }
    println!(
        "strikes: toes up at least {:.1}°, heel within {:.2} cm of the ground; heel up at least {:.1}°, \
         ball within {:.2} cm; {} not rolled flat",
        f.strike_pitch_min, f.strike_heel_cm, f.toe_pitch_min, f.toe_off_cm, f.strikes_not_flat
    );
    // The stomper stamps forward three times and back twice, the walker back once.
    assert!(
        f.heel_strikes >= 3 && f.toe_strikes >= 2,
        "{} heel, {} toe strikes",
        f.heel_strikes,
        f.toe_strikes
    );
    assert!(f.strike_pitch_min >= 10.0 && f.toe_pitch_min >= 10.0);
    assert!(f.strike_heel_cm <= 1.0 && f.toe_off_cm <= 1.0);
    assert_eq!(f.strikes_not_flat, 0);
}
