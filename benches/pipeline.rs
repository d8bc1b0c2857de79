//! What a conversion costs against parsing its input: `cargo bench --bench pipeline` (the
//! walker's stages, then doodles from 6 s to 400 s long: `cargo bench --bench pipeline -- "walker x"`
//! runs only those; `-- pen-up` the work behind the drawing page's doodle pen-up).

use criterion::{criterion_group, criterion_main, Criterion};
use motion_doodles::doodle::{pen_path, read};
use motion_doodles::import::{from_bytes, Options};
use motion_doodles::motion::Motion;
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::rig::{build, infer};
use motion_doodles::scene::Keys;
use std::hint::black_box;

/// The allocator the `doodle` binary uses, so that these figures are the binary's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn bench(c: &mut Criterion) {
    // A stick figure drawn as people draw one, in a file without layers: its layers read from
    // its strokes, its pieces read as a figure (what a pen-up on the page waits for).
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/casual.json");
    let casual = from_bytes(&std::fs::read(&path).expect("the example exists"), &Options::default()).unwrap();
    c.bench_function("casual.json: layers read + rig inference", |b| {
        b.iter(|| infer(&motion_doodles::rig::sorted(black_box(&casual).clone()), &Default::default()))
    });
    let sorted = motion_doodles::rig::sorted(casual.clone());
    c.bench_function("casual.json: rig inference", |b| {
        b.iter(|| infer(black_box(&sorted), &Default::default()))
    });
    for name in ["walker.json", "walker.svg"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name);
        let bytes = std::fs::read(&path).expect("the example exists");
        let opts = Options::default();
        c.bench_function(&format!("{name}: parse"), |b| {
            b.iter(|| from_bytes(black_box(&bytes), &opts).unwrap())
        });
        let sketch = from_bytes(&bytes, &opts).unwrap();
        let conv = ConvertOptions::default();
        c.bench_function(&format!("{name}: rig + doodle + motion + scene"), |b| {
            b.iter(|| convert(black_box(&sketch), &conv).unwrap())
        });
        // The stages, one by one.
        let rig = infer(&sketch, &conv.rig).unwrap();
        c.bench_function(&format!("{name}: rig inference"), |b| {
            b.iter(|| infer(black_box(&sketch), &conv.rig))
        });
        c.bench_function(&format!("{name}: character"), |b| {
            b.iter(|| build(black_box(&sketch), &rig, &conv.character))
        });
        let done = convert(&sketch, &conv).unwrap();
        let ch = &done.character;
        let path = pen_path(&sketch);
        let params = conv.thresholds.params(ch.leg_length, done.world.ground_y);
        c.bench_function(&format!("{name}: doodle reading"), |b| {
            b.iter(|| read(black_box(&path), params.clone(), &[]))
        });
        let d = read(&path, params.clone(), &[]);
        c.bench_function(&format!("{name}: motion planning"), |b| {
            b.iter(|| Motion::new(ch, black_box(&d), done.world.start_x, &conv.motion))
        });
        let m = Motion::new(ch, &d, done.world.start_x, &conv.motion);
        c.bench_function(&format!("{name}: motion baking"), |b| {
            b.iter(|| black_box(&m).bake(motion_doodles::pipeline::DEFAULT_FPS))
        });
        let scene = done.scene;
        c.bench_function(&format!("{name}: glb bytes"), |b| {
            b.iter(|| doodle_export::to_glb(black_box(&scene)))
        });
    }
}

/// The walker's sketch with its motion doodle drawn `times` times over, 0.3 s apart.
fn walker_times(times: usize) -> (Vec<u8>, f64) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json");
    doodle_gen::write::doodle_repeated(&std::fs::read(path).unwrap(), times, 300.0).unwrap()
}

/// Parsing against the whole conversion (as `doodle convert` does it: parse, convert, write
/// the `.glb`) over doodles from 6 s to 400 s long: the cost should grow with the doodle, no
/// faster. For the 200 s and 400 s doodles, also with a clip per segment and root motion (as
/// game pipelines convert) and with adaptive keys.
fn lengths(c: &mut Criterion) {
    let opts = Options::default();
    let plain = ConvertOptions::default();
    let mut engine = ConvertOptions::default();
    (engine.scene.clips, engine.scene.root_motion) = (true, true);
    let mut adaptive = ConvertOptions::default();
    adaptive.scene.keys = Keys::Adaptive;
    for times in [1, 6, 30, 60] {
        let (bytes, seconds) = walker_times(times);
        let name = format!("walker x{times} ({seconds:.0} s doodle)");
        c.bench_function(&format!("{name}: parse"), |b| {
            b.iter(|| from_bytes(black_box(&bytes), &opts).unwrap())
        });
        let modes: &[(&str, &ConvertOptions)] = if times >= 30 {
            &[("", &plain), (", --root-motion --clips", &engine), (", --keys adaptive", &adaptive)]
        } else {
            &[("", &plain)]
        };
        for (mode, conv) in modes {
            c.bench_function(&format!("{name}: parse, convert, glb{mode}"), |b| {
                b.iter(|| {
                    let sketch = from_bytes(black_box(&bytes), &opts).unwrap();
                    doodle_export::to_glb(&convert(&sketch, conv).unwrap().scene)
                })
            });
        }
    }
}

/// The work behind the doodle's pen-up on the drawing page: the reading it labels (parse,
/// rig, doodle) and the motion it plays (parse, convert, the frames at 30 fps), on the walker
/// and on a doodle about a minute long.
fn pen_up(c: &mut Criterion) {
    let opts = Options::default();
    let conv = ConvertOptions::default();
    for times in [1, 9] {
        let (bytes, seconds) = walker_times(times);
        let name = format!("pen-up, walker x{times} ({seconds:.0} s doodle)");
        c.bench_function(&format!("{name}: parse, rig, read the doodle"), |b| {
            b.iter(|| {
                let sketch = motion_doodles::rig::sorted(from_bytes(black_box(&bytes), &opts).unwrap());
                let rig = infer(&sketch, &conv.rig).unwrap();
                let ch = build(&sketch, &rig, &conv.character);
                let path = pen_path(&sketch);
                let world = motion_doodles::world::World::new(&sketch, &rig, &path);
                read(&path, conv.thresholds.params(ch.leg_length, world.ground_y), sketch.modes())
            })
        });
        c.bench_function(&format!("{name}: parse, convert, frames to play"), |b| {
            b.iter(|| {
                let sketch = from_bytes(black_box(&bytes), &opts).unwrap();
                let done = convert(&sketch, &conv).unwrap();
                motion_doodles::preview::play_frames(&done, 30.0, 3600)
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench, lengths, pen_up
}
criterion_main!(benches);
