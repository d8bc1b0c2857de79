//! Hostile input past import: sketches that are valid by the importer's rules, edited the way
//! the whole-pipeline harness and hand-made files broke later stages. Each ends in under two
//! seconds with either a file that is finite and passes `doodle check`, or one error line.

use motion_doodles::pipeline::{convert, ConvertOptions};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

const LIMIT: Duration = Duration::from_secs(2);

fn walker() -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json");
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// Imports and converts; `Ok(segments)` for a file that is finite and that `check` accepts,
/// `Err(message)` for a clean one-line error. Panics on anything else or when too slow.
fn run(name: &str, doc: &Value) -> Result<usize, String> {
    run_bytes(name, &serde_json::to_vec(doc).unwrap())
}

fn run_bytes(name: &str, bytes: &[u8]) -> Result<usize, String> {
    let start = Instant::now();
    let result: Result<usize, String> = (|| {
        let sketch = doodle_import::from_bytes(bytes, &doodle_import::Options::default())
            .map_err(|e| e.to_string())?;
        let done = convert(&sketch, &ConvertOptions::default()).map_err(|e| e.to_string())?;
        assert_eq!(done.scene.first_non_finite(), None, "{name}");
        let glb = doodle_export::to_glb(&done.scene);
        let loaded = doodle_export::check::load_bytes(&glb, None).unwrap();
        let report = doodle_export::check::check(&loaded);
        assert!(report.problems.is_empty(), "{name}: check rejects convert's file: {:?}", report.problems);
        Ok(done.doodle.map_or(0, |d| d.segments.len()))
    })();
    let took = start.elapsed();
    assert!(took < LIMIT, "{name}: took {took:?}");
    if let Err(e) = &result {
        assert!(!e.contains('\n') && !e.is_empty(), "{name}: not one line: {e}");
    }
    result
}

fn expect_err(name: &str, doc: &Value, needle: &str) {
    match run(name, doc) {
        Ok(n) => panic!("{name}: expected an error with {needle:?}, got a file with {n} segments"),
        Err(e) => assert!(e.contains(needle), "{name}: {e:?} lacks {needle:?}"),
    }
}

fn points_mut(doc: &mut Value, stroke: usize) -> &mut Vec<Value> {
    doc["strokes"][stroke]["points"].as_array_mut().unwrap()
}

fn motion_index(doc: &Value) -> usize {
    doc["strokes"].as_array().unwrap().iter().position(|s| s["layer"] == "motion").unwrap()
}

/// Every coordinate (and the ground and canvas) times `k`.
fn scaled(k: f64) -> Value {
    let mut d = walker();
    for s in d["strokes"].as_array_mut().unwrap() {
        for p in s["points"].as_array_mut().unwrap() {
            p[0] = json!(p[0].as_f64().unwrap() * k);
            p[1] = json!(p[1].as_f64().unwrap() * k);
        }
    }
    d["ground_y"] = json!(d["ground_y"].as_f64().unwrap() * k);
    d
}

#[test]
fn huge_coordinates_are_refused_at_validation() {
    expect_err("x1e300", &scaled(1e300), "out of range");
    expect_err("x1e150", &scaled(1e150), "out of range");
    let mut d = walker();
    d["ground_y"] = json!(1e300);
    expect_err("ground 1e300", &d, "ground_y");
    d["ground_y"] = json!(-1e300);
    expect_err("ground -1e300", &d, "ground_y");
}

#[test]
fn scaled_sketches_in_range_convert_or_fail_cleanly() {
    for k in [1e-6, 1e-3, 0.05, 20.0, 1000.0] {
        let _ = run(&format!("x{k}"), &scaled(k));
    }
}

#[test]
fn one_far_doodle_point() {
    for (x, y) in [(1e300, None), (1e8, None), (500.0, Some(-1e300))] {
        let mut d = walker();
        let m = motion_index(&d);
        let pts = points_mut(&mut d, m);
        pts[300][0] = json!(x);
        if let Some(y) = y {
            pts[300][1] = json!(y);
        }
        expect_err(&format!("doodle point at {x}"), &d, "out of range");
    }
    // In range, but far: bounded work.
    let mut d = walker();
    let m = motion_index(&d);
    points_mut(&mut d, m)[300][0] = json!(1e6);
    let _ = run("doodle point at 1e6", &d);
}

#[test]
fn a_zigzag_doodle_too_long_for_the_character() {
    let mut d = walker();
    let m = motion_index(&d);
    for (k, p) in points_mut(&mut d, m).iter_mut().enumerate().skip(100).take(40) {
        p[0] = json!(if k % 2 == 0 { 1e6 } else { -1e6 });
    }
    expect_err("40 jumps of 2e6 px", &d, "leg lengths long");
}

#[test]
fn a_huge_annotation() {
    let mut d = walker();
    for p in points_mut(&mut d, 7) {
        p[0] = json!(p[0].as_f64().unwrap() * 1e299);
        p[1] = json!(p[1].as_f64().unwrap() * 1e299);
    }
    expect_err("annotation x1e299", &d, "out of range");
    let mut d = walker();
    for p in points_mut(&mut d, 7) {
        p[0] = json!(p[0].as_f64().unwrap() * 1000.0);
        p[1] = json!(p[1].as_f64().unwrap() * 1000.0);
    }
    let _ = run("annotation x1000", &d);
}

#[test]
fn an_annotation_of_sixty_thousand_points_is_not_quadratic() {
    let mut d = walker();
    let pts = points_mut(&mut d, 7);
    let (x0, y0, t0) =
        (pts[0][0].as_f64().unwrap(), pts[0][1].as_f64().unwrap(), pts[0][2].as_f64().unwrap());
    *pts = (0..60_000)
        .map(|k| {
            let f = f64::from(k);
            json!([x0 + (f * 0.37).sin() * 60.0, y0 + (f * 0.011).sin() * 150.0, t0 + f * 0.001])
        })
        .collect();
    let _ = run("annotation zigzag", &d);
}

/// The doodle with a pause of `ms` before its point 400 (every later time moves on).
fn paused(ms: f64) -> Value {
    let mut d = walker();
    let m = motion_index(&d);
    for p in points_mut(&mut d, m).iter_mut().skip(400) {
        p[2] = json!(p[2].as_f64().unwrap() + ms);
    }
    d
}

#[test]
fn long_pauses_are_refused_and_short_ones_are_linear() {
    for ms in [30.0 * 60e3, 3600e3, 7200e3] {
        expect_err(&format!("pause {ms} ms"), &paused(ms), "at most 600000 ms");
    }
    expect_err("pause 1e15 ms", &paused(1e15), "out of range");
    // Nine minutes of standing still: within the limit, a clean file, fast.
    assert!(run("pause 9 min", &paused(9.0 * 60e3)).is_ok());
}

#[test]
fn a_zero_duration_doodle_is_refused() {
    let mut d = walker();
    let m = motion_index(&d);
    for p in points_mut(&mut d, m) {
        p[2] = json!(100_000.0);
    }
    expect_err("zero duration", &d, "lasts 0 ms");
    // Times far from zero lose their milliseconds in an f64: refused.
    let mut d = walker();
    for s in d["strokes"].as_array_mut().unwrap() {
        for p in s["points"].as_array_mut().unwrap() {
            p[2] = json!(p[2].as_f64().unwrap() + 1e20);
        }
    }
    expect_err("times 1e20", &d, "out of range");
    // Epoch milliseconds are fine.
    let mut d = walker();
    for s in d["strokes"].as_array_mut().unwrap() {
        for p in s["points"].as_array_mut().unwrap() {
            p[2] = json!(p[2].as_f64().unwrap() + 1.7e12);
        }
    }
    assert!(run("epoch ms", &d).is_ok());
}

/// A doodle: a step, a jump whose top holds `loops` loops of radius `r` px (six points each,
/// 0.5 ms apart), a step.
fn looping(loops: usize, r: f64) -> Value {
    let mut d = walker();
    let m = motion_index(&d);
    let ground = 480.0;
    let mut pts: Vec<Value> = Vec::new();
    let mut t = 10_000.0;
    let mut push = |x: f64, y: f64, dt: f64, pts: &mut Vec<Value>| {
        t += dt;
        pts.push(json!([x, y, t]));
    };
    for k in 0..=20 {
        let f = f64::from(k) / 20.0;
        push(100.0 + 40.0 * f, ground - 50.0 * (std::f64::consts::PI * f).sin(), 20.0, &mut pts);
    }
    for k in 0..=20 {
        let f = f64::from(k) / 20.0;
        push(140.0 + 80.0 * f, ground - 250.0 * f, 20.0, &mut pts);
    }
    for _ in 0..loops {
        for j in 1..=6 {
            let a = std::f64::consts::TAU * f64::from(j) / 6.0;
            push(220.0 + r * a.sin(), ground - 250.0 - r + r * a.cos(), 0.5, &mut pts);
        }
    }
    for k in 1..=20 {
        let f = f64::from(k) / 20.0;
        push(220.0 + 80.0 * f, ground - 250.0 * (1.0 - f), 20.0, &mut pts);
    }
    for k in 1..=20 {
        let f = f64::from(k) / 20.0;
        push(300.0 + 40.0 * f, ground - 50.0 * (std::f64::consts::PI * f).sin(), 20.0, &mut pts);
    }
    d["strokes"][m]["points"] = Value::Array(pts);
    d
}

#[test]
fn too_many_loops_in_one_flight_are_refused() {
    assert!(run("2 loops", &looping(2, 30.0)).is_ok());
    expect_err("12 loops", &looping(12, 30.0), "loops 12 times");
    expect_err("40000 small loops", &looping(40_000, 4.0), "loops 40000 times");
    expect_err("40000 loops", &looping(40_000, 30.0), "leg lengths long");
}

/// Findings of the whole-pipeline fuzz target, kept in `tests/data/fuzz`: each converts (or
/// fails cleanly) within the time bound.
#[test]
fn fuzz_findings_stay_fixed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let _ = run_bytes(&p.display().to_string(), &std::fs::read(&p).unwrap());
        n += 1;
    }
    assert!(n >= 1, "no findings in {}", dir.display());
}
