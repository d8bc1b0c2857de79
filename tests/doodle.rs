//! Reading doodles: generated scripts with known answers (jitter, 60–240 Hz, slow and fast
//! drawing, overshooting landings, no explicit ground, several strokes), the paper's
//! Figure 13, the shared sample, and online reading agreeing with batch reading.

use doodle_gen::doodle::{
    doodle, random_script, random_script_turning, Action, Doodle, DoodleSpec, Expected, StepStyle, Travel,
};
use doodle_gen::examples::{scripted_sketch, Script};
use doodle_gen::hand::Hand;
use doodle_gen::write::to_json;
use doodle_gen::Rng;
use glam::DVec2;
use motion_doodles::doodle::{read, Params, Segment, Segmenter, Thresholds};
use std::collections::BTreeMap;

const LEG: f64 = 110.0;
const GROUND: f64 = 500.0;

fn draw(script: &[Action], rng: &mut Rng, hard: bool) -> Doodle {
    let hand = if hard {
        Hand {
            rate_hz: rng.range(60.0, 240.0),
            wobble: rng.range(0.3, 1.5),
            tremor: rng.range(0.1, 0.5),
            ..Hand::default()
        }
    } else {
        Hand::default()
    };
    let spec = DoodleSpec {
        start_x: 600.0,
        ground_y: GROUND,
        leg: LEG,
        slowness: if hard { rng.range(0.4, 2.5) } else { 1.0 },
        overshoot: hard && rng.chance(0.5),
        variety: false,
    };
    doodle(script, &spec, &hand, rng)
}

/// The doodle's points as the reader gets them, optionally split into strokes at footfalls.
fn pen_points(d: &Doodle, split: bool, rng: &mut Rng) -> Vec<(DVec2, f64)> {
    let mut pts: Vec<(DVec2, f64)> = d.samples.clone();
    if split {
        // Lift the pen for a moment at two footfalls: the gap is a short rest, not a stand.
        let cuts: Vec<f64> = d.expected.iter().filter(|e| e.kind != "stand").map(|e| e.span.1).collect();
        for cut in cuts.iter().take(2) {
            let gap = rng.range(40.0, 120.0);
            if let Some(i) = pts.iter().position(|p| p.1 >= *cut) {
                for p in &mut pts[i..] {
                    p.1 += gap;
                }
                let last = pts[i - 1].0;
                pts.insert(i, (last, pts[i].1));
            }
        }
    }
    pts
}

fn params(ground: f64) -> Params {
    Thresholds::default().params(LEG, ground)
}

fn same(got: &Segment, want: &Expected) -> bool {
    got.kind.as_str() == want.kind
        && got.direction.as_str() == want.direction
        && got.rotations == want.rotations
        && (want.kind != "step" || got.style.as_str() == want.style)
}

fn describe(s: &[Segment]) -> String {
    s.iter()
        .map(|x| format!("{}/{}/{}/{}", x.kind.as_str(), x.style.as_str(), x.direction.as_str(), x.rotations))
        .collect::<Vec<_>>()
        .join(" ")
}

fn describe_expected(s: &[Expected]) -> String {
    s.iter()
        .map(|x| format!("{}/{}/{}/{}", x.kind, x.style, x.direction, x.rotations))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn generated_doodles_read_as_scripted() {
    let mut rng = Rng::new(4242);
    let n = 300;
    let (mut exact, mut worst_landing) = (0, 0.0f64);
    let mut landing_errors = Vec::new();
    for case in 0..n {
        let script = random_script(3 + rng.below(6), &mut rng);
        let hard = case % 2 == 1;
        let d = draw(&script, &mut rng, hard);
        let split = hard && rng.chance(0.4);
        let pts = pen_points(&d, split, &mut rng);
        // Half the cases have no explicit ground: the lowest point of the doodle is the ground.
        let ground =
            if rng.chance(0.5) { GROUND } else { pts.iter().map(|p| p.0.y).fold(f64::MIN, f64::max) };
        let got = read(&pts, params(ground), &[]).segments;
        let ok = got.len() == d.expected.len() && got.iter().zip(&d.expected).all(|(g, w)| same(g, w));
        if ok {
            exact += 1;
            for (g, w) in got.iter().zip(&d.expected) {
                if let (Some(a), Some(b)) = (g.landing, w.landing) {
                    let e = a.distance(b) / LEG;
                    if e > 0.05 {
                        println!(
                            "case {case} (hard {hard}): {} landing {a:.1} vs drawn {b:.1}: {:.1}%",
                            w.kind,
                            100.0 * e
                        );
                    }
                    worst_landing = worst_landing.max(e);
                    landing_errors.push(e);
                }
            }
        } else {
            println!(
                "case {case} (hard {hard}, split {split}):\n  want {}\n   got {}",
                describe_expected(&d.expected),
                describe(&got)
            );
        }
    }
    landing_errors.sort_by(f64::total_cmp);
    let median = landing_errors[landing_errors.len() / 2];
    println!(
        "{n} doodles: {exact} read exactly ({:.1}%); landing error median {:.1}%, worst {:.1}% of the leg",
        100.0 * exact as f64 / n as f64,
        100.0 * median,
        100.0 * worst_landing
    );
    assert!(exact as f64 >= 0.98 * n as f64, "only {exact} of {n} read exactly");
    assert!(worst_landing < 0.05, "a landing is {:.1}% of the leg off", 100.0 * worst_landing);
}

#[test]
fn figure_13_of_the_paper() {
    use Action::*;
    use StepStyle::Normal;
    use Travel::*;
    let script = [
        Step(Normal, Forward),
        Step(Normal, Forward),
        Step(Normal, Forward),
        Leap(Forward),
        Step(Normal, Forward),
        Step(Normal, Forward),
        Step(Normal, Forward),
        Leap(Forward),
        Step(Normal, Backward),
        Step(Normal, Backward),
        Step(Normal, Backward),
        Flip { front: true, rotations: 2, travel: Backward },
        Flip { front: true, rotations: 1, travel: Backward },
    ];
    let mut rng = Rng::new(13);
    let d = draw(&script, &mut rng, false);
    let got = read(&d.samples, params(GROUND), &[]).segments;
    let want = [
        "step/normal/forward/0",
        "step/normal/forward/0",
        "step/normal/forward/0",
        "leap/normal/forward/0",
        "step/normal/forward/0",
        "step/normal/forward/0",
        "step/normal/forward/0",
        "leap/normal/forward/0",
        "step/normal/backward/0",
        "step/normal/backward/0",
        "step/normal/backward/0",
        "front_flip/normal/backward/2",
        "front_flip/normal/backward/1",
    ];
    assert_eq!(describe(&got), want.join(" "));
}

#[test]
fn online_and_batch_agree_and_segments_come_out_early() {
    let mut rng = Rng::new(77);
    for _ in 0..60 {
        let script = random_script(4 + rng.below(4), &mut rng);
        let d = draw(&script, &mut rng, true);
        let p = params(GROUND);
        let batch = read(&d.samples, p.clone(), &[]).segments;
        let mut seg = Segmenter::new(p);
        let mut online: Vec<(Segment, f64)> = Vec::new();
        for &(q, t) in &d.samples {
            for s in seg.push(q, t) {
                online.push((s, t));
            }
        }
        let at_end = d.samples.last().unwrap().1;
        for s in seg.finish() {
            online.push((s, at_end));
        }
        let got: Vec<Segment> = online.iter().map(|x| x.0.clone()).collect();
        assert_eq!(got, batch);
        // Every segment but the last two is out before the pen finishes the one after it.
        for w in online.windows(2).take(online.len().saturating_sub(2)) {
            assert!(
                w[0].1 <= w[1].0.end_ms + 1e-9,
                "{} came out at {} ms, after the next ended",
                w[0].0.kind.as_str(),
                w[0].1
            );
        }
    }
}

#[test]
fn airborne_segments_carry_their_parabolas() {
    let mut rng = Rng::new(5);
    let d = draw(&[Action::Jump(Travel::Forward), Action::Stand], &mut rng, false);
    let got = read(&d.samples, params(GROUND), &[]).segments;
    let jump = &got[0];
    let (up, down) = jump.flight.expect("a jump flies");
    let peak_t = jump.peak_ms.unwrap();
    let peak = jump.peak.unwrap();
    // The halves meet at the peak and start and end at take-off and landing.
    assert!((up.at(peak_t) - DVec2::new(peak.x, GROUND - peak.y)).length() < 1e-6);
    assert!((down.at(peak_t) - up.at(peak_t)).length() < 1e-6);
    let t0 = jump.takeoff.unwrap();
    assert!((up.at(jump.start_ms) - DVec2::new(t0.x, GROUND - t0.y)).length() < 1e-6);
    // Halfway up in time is three quarters of the way up in height.
    let mid = up.at((jump.start_ms + peak_t) / 2.0);
    let (h0, hp) = (GROUND - t0.y, GROUND - peak.y);
    assert!((mid.y - (h0 + 0.75 * (hp - h0))).abs() < 1e-6);
}

#[test]
fn long_low_arc_is_a_jump_with_its_peak_raised() {
    // A low arc longer than the longest step.
    let pts: Vec<(DVec2, f64)> = (0..=200)
        .map(|k| {
            let u = k as f64 / 200.0;
            (
                DVec2::new(100.0 + 1.6 * LEG * u, GROUND - 0.3 * LEG * (std::f64::consts::PI * u).sin()),
                10.0 * k as f64,
            )
        })
        .collect();
    let got = read(&pts, params(GROUND), &[]).segments;
    assert_eq!(got.len(), 1);
    assert_eq!(got[0].kind.as_str(), "jump");
    assert!(got[0].raised);
    assert!((GROUND - got[0].peak.unwrap().y - 0.5 * LEG).abs() < 1e-9);
}

#[test]
fn the_shared_sample_reads_as_expected() {
    use motion_doodles::import::{from_file, Options};
    use motion_doodles::rig::{build, infer, CharacterOptions, RigOptions};
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/samples");
    let expected: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("walk-jump-flip.expected.json")).unwrap())
            .unwrap();
    for name in ["walk-jump-flip.json", "walk-jump-flip.svg"] {
        let sketch = from_file(&dir.join(name), &Options::default()).unwrap();
        let rig = infer(&sketch, &RigOptions::default()).unwrap();
        let ch = build(&sketch, &rig, &CharacterOptions::default());
        let path = motion_doodles::doodle::pen_path(&sketch);
        let g = motion_doodles::doodle::ground_y(&sketch, &path, 0.0);
        let mut got = read(&path, Thresholds::default().params(ch.leg_length, g), &[]).segments;
        // Leading and trailing stands aside.
        while got.first().is_some_and(|s| s.kind.as_str() == "stand") {
            got.remove(0);
        }
        while got.last().is_some_and(|s| s.kind.as_str() == "stand") {
            got.pop();
        }
        let want = expected["segments"].as_array().unwrap();
        assert_eq!(got.len(), want.len(), "{name}: {}", describe(&got));
        for (g, w) in got.iter().zip(want) {
            assert_eq!(g.kind.as_str(), w["kind"], "{name}");
            if let Some(s) = w.get("style") {
                assert_eq!(g.style.as_str(), s, "{name}");
            }
            if let Some(d) = w.get("direction") {
                assert_eq!(g.direction.as_str(), d, "{name}");
            }
            if let Some(r) = w.get("rotations") {
                assert_eq!(u64::from(g.rotations), r.as_u64().unwrap(), "{name}");
            }
        }
    }
}

#[test]
fn a_doodle_minutes_long() {
    let mut rng = Rng::new(600);
    let script = random_script(300, &mut rng);
    let d = draw(&script, &mut rng, true);
    let minutes = d.samples.last().unwrap().1 / 60_000.0;
    let got = read(&d.samples, params(GROUND), &[]).segments;
    let right = got.iter().zip(&d.expected).take_while(|(g, w)| same(g, w)).count();
    println!(
        "{:.1} minutes, {} points: {} of {} segments read in order",
        minutes,
        d.samples.len(),
        right,
        d.expected.len()
    );
    assert!(minutes > 3.0);
    assert_eq!(got.len(), d.expected.len(), "{}", describe(&got[right.saturating_sub(2)..]));
    let wrong = got.iter().zip(&d.expected).filter(|(g, w)| !same(g, w)).count();
    assert!(wrong * 50 <= d.expected.len(), "{wrong} of {} segments wrong", d.expected.len());
}

/// Issue 15's first class: tip-toe steps whose arc peaks early (12–25% of the travel) with a
/// broad top that falls slowly, drawn with a small wobble on the top. The peak the reader
/// reports is the one that decides the style (the highest point of the heights averaged over a
/// sixteenth of the arc), so these read as tip-toes, and every step's peak point sits where its
/// `peak_fraction` says. (A weighted centre of the top, pulled towards the broad side, used to
/// decide it and read them as normal steps.)
#[test]
fn early_peaked_broad_topped_steps_are_tiptoes() {
    let mut rng = Rng::new(1515);
    let p = params(GROUND);
    let (mut tiptoes, mut steps) = (0, 0);
    for case in 0..40 {
        let mut pts: Vec<(DVec2, f64)> = Vec::new();
        let (mut x, mut t) = (100.0, 0.0);
        let n_steps = 3;
        for _ in 0..n_steps {
            let (len, h) = (LEG * rng.range(0.45, 0.8), LEG * rng.range(0.15, 0.32));
            let f = rng.range(0.12, 0.25);
            let wobble = rng.range(0.0, 0.002) * h;
            let end = rng.range(0.7, 0.85);
            let dur = rng.range(380.0, 560.0);
            let n = 90;
            for k in 0..=n {
                let u = f64::from(k) / f64::from(n);
                // Up fast to the peak, then a broad top falling slowly (3% of the height by
                // `end`), then down.
                let shape = if u < f {
                    (u / f * std::f64::consts::FRAC_PI_2).sin()
                } else if u < end {
                    1.0 - 0.03 * (u - f) / (end - f)
                } else {
                    0.97 * ((u - end) / (1.0 - end) * std::f64::consts::FRAC_PI_2).cos()
                };
                let top = if shape > 0.9 { wobble * (u * 40.0).sin() } else { 0.0 };
                pts.push((DVec2::new(x + len * u, GROUND - (h * shape + top).max(0.0)), t + dur * u));
            }
            x += len;
            t += dur + 40.0;
        }
        let got = read(&pts, p.clone(), &[]).segments;
        for s in &got {
            let r = s.reading.expect("a step has its reading");
            let frac = r.peak_fraction.expect("a step travels");
            let by_threshold = if frac < p.tiptoe_below {
                "tiptoe"
            } else if frac > p.stomp_above {
                "stomp"
            } else {
                "normal"
            };
            assert_eq!(s.style.as_str(), by_threshold, "case {case}: peak at {frac:.2} of the travel");
            // The reported peak is where the fraction says.
            let (a, b, pk) = (s.takeoff.unwrap(), s.landing.unwrap(), s.peak.unwrap());
            assert!(
                ((pk.x - a.x) / (b.x - a.x) - frac).abs() < 0.05,
                "case {case}: peak point and fraction disagree"
            );
            steps += 1;
            tiptoes += usize::from(s.style.as_str() == "tiptoe");
        }
        assert_eq!(got.len(), n_steps, "case {case}: {}", describe(&got));
    }
    println!("{tiptoes} of {steps} early-peaked, broad-topped steps read as tip-toes");
    assert!(tiptoes * 100 >= steps * 98, "only {tiptoes} of {steps} read as tip-toes");
}

/// How many of `want` a reading `got` has right, matched in order (the longest common
/// subsequence of right segments), and which of `want` those are.
fn matched(got: &[Segment], want: &[Expected]) -> Vec<bool> {
    let (n, m) = (got.len(), want.len());
    let mut best = vec![vec![0usize; m + 1]; n + 1];
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            best[i][j] = if same(&got[i], &want[j]) {
                best[i + 1][j + 1] + 1
            } else {
                best[i + 1][j].max(best[i][j + 1])
            };
        }
    }
    let mut right = vec![false; m];
    let (mut i, mut j) = (0, 0);
    while i < n && j < m {
        if same(&got[i], &want[j]) && best[i][j] == best[i + 1][j + 1] + 1 {
            right[j] = true;
            (i, j) = (i + 1, j + 1);
        } else if best[i + 1][j] >= best[i][j + 1] {
            i += 1;
        } else {
            j += 1;
        }
    }
    right
}

/// What the varied generator's doodles read as, over `n` of them from `seed`.
struct Figures {
    doodles: usize,
    exact: usize,
    segments: usize,
    /// Segments read wrong: the edit distance between the reading and the script, counted
    /// as the segments of either that the best in-order match leaves unmatched.
    wrong: usize,
    /// Per shape (and paused mid-arc): segments, and how many read right.
    per_shape: BTreeMap<String, (usize, usize)>,
    misses: Vec<String>,
}

/// Doodles of the widened generator (issue 15): every hand (60–240 Hz, wobble and tremor),
/// drawn from 3.5 times faster to 3.5 times slower than usual, half with overshooting and
/// hooked landings, a few split into strokes, half with no explicit ground, flips of up to four
/// turns, and the varied shapes of [`DoodleSpec::variety`]. To look at a miss:
/// `DOODLE_ONLY=CASE` reads that case alone, `DOODLE_DETAIL=CASE` prints its segments' points
/// and readings, and `DOODLE_DUMP=DIR` writes every miss as a sketch for `doodle preview`.
fn varied_figures(seed: u64, n: usize) -> Figures {
    let mut rng = Rng::new(seed);
    let mut f = Figures {
        doodles: n,
        exact: 0,
        segments: 0,
        wrong: 0,
        per_shape: BTreeMap::new(),
        misses: Vec::new(),
    };
    for case in 0..n {
        let script = random_script_turning(3 + rng.below(7), 4, &mut rng);
        let hand = Hand {
            rate_hz: rng.range(60.0, 240.0),
            wobble: rng.range(0.3, 1.5),
            tremor: rng.range(0.1, 0.5),
            ..Hand::default()
        };
        let spec = DoodleSpec {
            start_x: 600.0,
            ground_y: GROUND,
            leg: LEG,
            slowness: rng.range(0.3f64.ln(), 3.5f64.ln()).exp(),
            overshoot: rng.chance(0.5),
            variety: true,
        };
        let d = doodle(&script, &spec, &hand, &mut rng);
        let split = rng.chance(0.2);
        let pts = pen_points(&d, split, &mut rng);
        let ground =
            if rng.chance(0.5) { GROUND } else { pts.iter().map(|p| p.0.y).fold(f64::MIN, f64::max) };
        if std::env::var("DOODLE_ONLY").is_ok_and(|c| c != case.to_string()) {
            continue;
        }
        let got = read(&pts, params(ground), &[]).segments;
        let right = matched(&got, &d.expected);
        let hits = right.iter().filter(|&&r| r).count();
        f.segments += d.expected.len();
        f.wrong += (d.expected.len() - hits).max(got.len() - hits);
        for (w, &r) in d.expected.iter().zip(&right) {
            let mut keys = vec![format!("{} {}", w.shape.as_str(), w.kind)];
            if w.kind == "step" && w.style != "normal" {
                keys.push(format!("{} {} step", w.shape.as_str(), w.style));
            }
            if w.paused {
                keys.push("paused mid-arc".into());
            }
            for k in keys {
                let e = f.per_shape.entry(k).or_default();
                e.0 += 1;
                e.1 += usize::from(r);
            }
        }
        if hits == d.expected.len() && got.len() == hits {
            f.exact += 1;
        } else {
            let shapes: Vec<&str> = d.expected.iter().map(|e| e.shape.as_str()).collect();
            if std::env::var("DOODLE_DETAIL").is_ok_and(|c| c == case.to_string()) {
                for w in &d.expected {
                    println!(
                        "  want {} {} {:?} {:?} {:?} {:?}",
                        w.kind, w.direction, w.span, w.takeoff, w.peak, w.landing
                    );
                }
                for g in &got {
                    println!(
                        "   got {} {} {:.0}-{:.0} {:?} {:?} {:?} {:?}",
                        g.kind.as_str(),
                        g.direction.as_str(),
                        g.start_ms,
                        g.end_ms,
                        g.takeoff,
                        g.peak,
                        g.landing,
                        g.reading
                    );
                }
            }
            if let Ok(dir) = std::env::var("DOODLE_DUMP") {
                // The doodle on a character, to look at with `doodle preview`.
                let pen = pts
                    .iter()
                    .map(|&(p, t)| (DVec2::new((p.x - 600.0) / LEG, (ground - p.y) / LEG), t))
                    .collect();
                let sketch = scripted_sketch(&mut Rng::new(seed), Script::Pen(pen), 1.0);
                std::fs::write(
                    std::path::Path::new(&dir).join(format!("{seed}-{case}.json")),
                    to_json(&sketch),
                )
                .unwrap();
            }
            f.misses.push(format!(
                "case {case} (split {split}, ground {}, slowness {:.2}):\n  want {}\n  shapes {shapes:?}\n   got {}",
                ground == GROUND,
                spec.slowness,
                describe_expected(&d.expected),
                describe(&got)
            ));
        }
    }
    f
}

fn report_figures(name: &str, f: &Figures) {
    for m in &f.misses {
        println!("{name}: {m}");
    }
    for (k, (n, r)) in &f.per_shape {
        println!("{name}: {k:32} {r:4} of {n:4} right ({:.1}%)", 100.0 * *r as f64 / *n as f64);
    }
    println!(
        "{name}: {} of {} doodles read exactly ({:.1}%); {} of {} segments wrong ({:.2}%)",
        f.exact,
        f.doodles,
        100.0 * f.exact as f64 / f.doodles as f64,
        f.wrong,
        f.segments,
        100.0 * f.wrong as f64 / f.segments as f64
    );
}

fn assert_figures(name: &str, f: &Figures) {
    assert!(
        f.exact * 100 >= f.doodles * 98,
        "{name}: only {} of {} doodles read exactly",
        f.exact,
        f.doodles
    );
    assert!(f.wrong * 200 <= f.segments, "{name}: {} of {} segments wrong", f.wrong, f.segments);
}

/// The widened generator, on the seed the reader was tuned on.
#[test]
fn varied_doodles_read_as_scripted() {
    // DOODLE_SEED and DOODLE_CASES explore other tuning seeds and more cases.
    let var = |k: &str, or: u64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(or);
    let (seed, cases) = (var("DOODLE_SEED", 1515), var("DOODLE_CASES", 1000));
    let f = varied_figures(seed, cases as usize);
    let name = format!("tuning seed {seed}");
    report_figures(&name, &f);
    assert_figures(&name, &f);
}

/// The widened generator on a seed used only to evaluate the reader, never to tune it: the
/// figure issue 15 asks for.
#[test]
fn varied_doodles_read_as_scripted_on_the_evaluation_seed() {
    let f = varied_figures(707_070, 1000);
    report_figures("evaluation seed 707070", &f);
    assert_figures("evaluation seed 707070", &f);
}

/// The mode key (`modes` in the stroke log): the first arc taking off after a press reads as
/// it says, whatever its height — a low arc a jump with its peak as drawn, a high one a step —
/// a flip stays a flip, arcs it does not name read as drawn, and `convert` follows it. Bad
/// presses are refused with their JSON path.
#[test]
fn the_mode_key_makes_the_next_arc_a_step_or_a_jump() {
    use motion_doodles::import::{from_bytes, Options};
    use motion_doodles::pipeline::{convert, ConvertOptions};
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let plain = std::fs::read(dir.join("examples/walker.json")).unwrap();
    let keyed = std::fs::read(dir.join("tests/data/walker-mode-key.json")).unwrap();
    let kinds = |bytes: &[u8]| -> Vec<(String, Option<&'static str>, bool)> {
        let sketch = from_bytes(bytes, &Options::default()).unwrap();
        let done = convert(&sketch, &ConvertOptions::default()).unwrap();
        done.doodle
            .unwrap()
            .segments
            .iter()
            .map(|s| (s.kind.as_str().to_string(), s.mode.map(|m| m.as_str()), s.raised))
            .collect()
    };
    let (a, b) = (kinds(&plain), kinds(&keyed));
    let names = |v: &[(String, Option<&str>, bool)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), ["step", "step", "step", "stand", "jump", "stand", "front_flip", "step"], "{a:?}");
    assert_eq!(names(&b), ["jump", "step", "step", "stand", "step", "stand", "front_flip", "jump"], "{b:?}");
    // Pressed: the first, fifth, seventh and eighth arcs; a low jump keeps its peak.
    let keyed_ones: Vec<Option<&str>> = b.iter().map(|x| x.1).collect();
    assert_eq!(keyed_ones, [Some("jump"), None, None, None, Some("step"), None, Some("jump"), Some("jump")]);
    assert!(!b[0].2 && !b[7].2, "a jump the key asked for is not raised: {b:?}");
    // The same sketch without the key converts as before.
    let mut doc: serde_json::Value = serde_json::from_slice(&keyed).unwrap();
    doc["modes"] = serde_json::json!([]);
    assert_eq!(kinds(&serde_json::to_vec(&doc).unwrap()), a);
    // A press after the last arc does nothing.
    doc["modes"] = serde_json::json!([{ "t": 1e9, "read": "jump" }]);
    assert_eq!(kinds(&serde_json::to_vec(&doc).unwrap()), a);
    // What is refused, and where.
    for (modes, want) in [
        (
            serde_json::json!([{ "t": 5, "read": "hop" }]),
            "modes[0].read: \"hop\" is not \"step\" or \"jump\"",
        ),
        (serde_json::json!([{ "read": "step" }]), "modes[0].t: missing"),
        (serde_json::json!([{ "t": 5, "read": "step" }, { "t": 1e15, "read": "step" }]), "modes[1].t"),
        (serde_json::json!({ "t": 5 }), "modes: expected an array"),
    ] {
        doc["modes"] = modes;
        let e = from_bytes(&serde_json::to_vec(&doc).unwrap(), &Options::default()).unwrap_err().to_string();
        assert!(e.contains(want), "{e}");
    }
}
