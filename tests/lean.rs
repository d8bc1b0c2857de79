//! Lean files: each animation channel keeps its own keys, reduced to within 0.5 mm of the
//! unreduced motion at every joint and every skinned vertex (read back from the `.glb` by the
//! specification's reader, at every frame and between frames); rotations as normalized 16-bit
//! integers; 16-bit indices; no unused vertex; and nothing left that glTF-Transform's
//! `resample` would drop.

mod measure;

use doodle_export::scene::Tolerance;
use measure::Read;
use motion_doodles::import::{from_file, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::scene::SceneOptions;
use std::path::PathBuf;

const EXAMPLES: [&str; 8] = [
    "walker.json",
    "walker.svg",
    "leaper.json",
    "leaper.svg",
    "stomper.json",
    "flipper.svg",
    "flipper.quickdraw.ndjson",
    "stick.quickdraw.ndjson",
];

fn glb(name: &str, tolerance: Tolerance) -> Vec<u8> {
    glb_with(name, SceneOptions { tolerance, ..SceneOptions::default() })
}

fn glb_with(name: &str, scene: SceneOptions) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name);
    let sketch = from_file(&path, &Options::default()).unwrap();
    let done = convert(&sketch, &ConvertOptions { scene, ..Default::default() }).unwrap();
    doodle_export::to_glb(&done.scene)
}

/// Every key, floats: the motion as synthesized.
const UNREDUCED: Tolerance = Tolerance { distance: 0.0, quantize: false };

fn document(glb: &[u8]) -> gltf::Gltf {
    gltf::Gltf::from_slice(glb).unwrap()
}

fn keys(glb: &[u8]) -> usize {
    let g = document(glb);
    g.document
        .animations()
        .flat_map(|a| a.channels().map(|c| c.sampler().input().count()).collect::<Vec<_>>())
        .sum()
}

/// The largest distance of any skin joint and of any skinned vertex between two files'
/// motions, read at 120 Hz over the second's length: every frame of 60 fps and halfway between.
fn worst_offsets(a: &Read, b: &Read) -> (f32, f32) {
    worst_offsets_from(a, b, 0.0, glam::Vec3::ZERO)
}

/// [`worst_offsets`] of `a` from `b` read `start` seconds later, over as much of `a` as `b`
/// covers (a clip against the stretch of the whole motion it was cut from).
fn worst_offsets_from(a: &Read, b: &Read, start: f32, origin: glam::Vec3) -> (f32, f32) {
    let length = a.duration.min(b.duration - start);
    let steps = (length * 120.0).ceil() as usize;
    let (mut joint, mut vertex) = (0.0f32, 0.0f32);
    for k in 0..=steps {
        let t = (k as f32 / 120.0).min(length);
        let (wa, wb) = (a.world_at(t), b.world_at(start + t));
        for (j, _) in b.joints() {
            joint = joint.max((wa[j].w_axis.truncate() + origin).distance(wb[j].w_axis.truncate()));
        }
        for (p, q) in a.skinned(&wa).iter().zip(b.skinned(&wb)) {
            vertex = vertex.max((*p + origin).distance(q));
        }
    }
    (joint, vertex)
}

/// The distance bound, read at every frame of 60 fps and halfway between frames, over every
/// joint of the skin and every vertex of the skinned body.
#[test]
fn reduced_keys_keep_every_joint_and_vertex_within_half_a_millimetre() {
    for name in EXAMPLES {
        let (lean, full) = (glb(name, Tolerance::default()), glb(name, UNREDUCED));
        let (a, b) = (Read::new(&lean), Read::new(&full));
        assert!((a.duration - b.duration).abs() < 1e-6, "{name}: durations");
        let (joint, vertex) = worst_offsets(&a, &b);
        let (kl, kf) = (keys(&lean), keys(&full));
        println!(
            "{name}: {kl} of {kf} keys, {} of {} bytes; worst joint {:.3} mm, vertex {:.3} mm",
            lean.len(),
            full.len(),
            joint * 1e3,
            vertex * 1e3
        );
        // The bound, and what f32 arithmetic over a chain of a few bones adds to it.
        assert!(joint <= 0.000_51, "{name}: a joint strays {:.3} mm", joint * 1e3);
        // Vertices are measured at the furthest of each joint's own: others may stray a little more.
        assert!(vertex <= 0.000_55, "{name}: a vertex strays {:.3} mm", vertex * 1e3);
        assert!(kf == 0 || kl < kf, "{name}: no key dropped");
    }
}

/// Generated sketches: varied characters, doodles of random actions and of flips of up to
/// four loops drawn by varied hands, a third of them with root motion. Read by a reader that
/// takes the 16-bit keys as they are (as three.js does) and by one that normalizes them (as
/// Blender does), every joint keeps within the bound at every frame and halfway between.
#[test]
fn generated_sketches_keep_the_bound_for_either_kind_of_reader() {
    use doodle_gen::examples::{scripted_sketch, Script};
    use doodle_gen::Rng;
    use motion_doodles::import::from_bytes;
    let mut rng = Rng::new(12);
    let (mut worst_joint, mut worst_vertex) = (0.0f32, 0.0f32);
    for k in 0..24 {
        let script = if k % 2 == 0 { Script::Varied } else { Script::Random { extra_actions: 5 } };
        let slowness = rng.range(0.7, 1.5);
        let sketch = scripted_sketch(&mut rng, script, slowness);
        let bytes = doodle_gen::write::to_json(&sketch);
        let sketch = from_bytes(bytes.as_bytes(), &Options::default()).unwrap();
        let glb = |tolerance| {
            let scene = SceneOptions { tolerance, ..SceneOptions::default() };
            let done = convert(&sketch, &ConvertOptions { scene, ..Default::default() }).unwrap();
            doodle_export::to_glb(&done.scene)
        };
        let (lean, full) = (glb(Tolerance::default()), glb(UNREDUCED));
        for normalizing in [false, true] {
            let read = |b: &[u8]| if normalizing { Read::new(b).normalizing() } else { Read::new(b) };
            let (joint, vertex) = worst_offsets(&read(&lean), &read(&full));
            assert!(
                joint <= 0.000_5,
                "sketch {k} (normalizing: {normalizing}): a joint strays {:.4} mm",
                joint * 1e3
            );
            worst_joint = worst_joint.max(joint);
            worst_vertex = worst_vertex.max(vertex);
        }
    }
    println!("worst joint {:.3} mm, vertex {:.3} mm", worst_joint * 1e3, worst_vertex * 1e3);
    assert!(worst_vertex <= 0.000_55, "a vertex strays {:.3} mm", worst_vertex * 1e3);
}

/// With `--clips`: each clip, played from its start, keeps every joint within
/// the bound of the unreduced motion at the same moment of `doodle`, for either kind of reader.
#[test]
fn clips_keep_the_bound_against_the_unreduced_motion() {
    for name in ["walker.json", "flipper.svg", "leaper.json", "stomper.json"] {
        let glb =
            |tolerance| glb_with(name, SceneOptions { tolerance, clips: true, ..SceneOptions::default() });
        let (lean, full) = (glb(Tolerance::default()), glb(UNREDUCED));
        let doc = document(&lean);
        let mut clips = 0;
        for (i, a) in doc.document.animations().enumerate().skip(1) {
            let extras: serde_json::Value = serde_json::from_str(a.extras().as_ref().unwrap().get()).unwrap();
            let start = extras["start"].as_f64().unwrap() as f32;
            // A clip starts at the origin; `origin` is where that is on the whole track.
            let origin: Vec<f32> =
                extras["origin"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap() as f32).collect();
            let origin = glam::Vec3::from_slice(&origin);
            for normalizing in [false, true] {
                let read = |b: &[u8], i| {
                    let r = Read::animation(b, i);
                    if normalizing {
                        r.normalizing()
                    } else {
                        r
                    }
                };
                let (worst, _) = worst_offsets_from(&read(&lean, i), &read(&full, 0), start, origin);
                assert!(
                    worst <= 0.000_5,
                    "{name} {:?} (normalizing: {normalizing}): a joint strays {:.3} mm",
                    a.name(),
                    worst * 1e3
                );
            }
            clips += 1;
        }
        assert!(clips > 0, "{name}: no clips");
    }
}

/// `doodle convert --tolerance MM` on `name`.
fn converted_with_tolerance(name: &str, mm: &str) -> Vec<u8> {
    let input = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name);
    let dir = std::env::temp_dir().join(format!("doodle-lean-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(format!("{name}-{mm}.glb"));
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_doodle"))
        .args(["convert", "--tolerance", mm, "-o"])
        .arg(&out)
        .arg(&input)
        .output()
        .expect("the binary runs");
    assert!(run.status.success(), "{name} --tolerance {mm}: {}", String::from_utf8_lossy(&run.stderr));
    std::fs::read(&out).unwrap()
}

/// `--tolerance` sets the bound: 0 is the motion as synthesized, the default 0.5 mm, and a
/// looser one gives fewer keys and bytes with every joint and vertex still within it. A bound
/// too tight for the rounding never gives a file larger than the zero bound's.
#[test]
fn the_tolerance_option_sets_the_bound() {
    for name in ["walker.json", "flipper.svg"] {
        let full = glb(name, UNREDUCED);
        assert!(
            converted_with_tolerance(name, "0") == full,
            "{name}: --tolerance 0 is not the unreduced motion"
        );
        assert!(
            converted_with_tolerance(name, "0.5") == glb(name, Tolerance::default()),
            "{name}: --tolerance 0.5 is not the default"
        );
        let truth = Read::new(&full);
        let tight = converted_with_tolerance(name, "0.1");
        assert!(tight.len() <= full.len(), "{name}: 0.1 mm takes {} bytes, 0 mm {}", tight.len(), full.len());
        let mut before = (usize::MAX, usize::MAX);
        for (mm, bound) in [("0.1", 0.0001f32), ("0.5", 0.0005), ("2", 0.002), ("10", 0.01)] {
            let bytes = converted_with_tolerance(name, mm);
            let (joint, vertex) = worst_offsets(&Read::new(&bytes), &truth);
            let now = (bytes.len(), keys(&bytes));
            println!(
                "{name} --tolerance {mm}: {} bytes, {} keys; worst joint {:.3} mm, vertex {:.3} mm",
                now.0,
                now.1,
                joint * 1e3,
                vertex * 1e3
            );
            assert!(joint <= bound + 0.000_01, "{name} at {mm} mm: a joint strays {:.3} mm", joint * 1e3);
            assert!(vertex <= bound + 0.000_05, "{name} at {mm} mm: a vertex strays {:.3} mm", vertex * 1e3);
            if mm != "0.1" {
                assert!(
                    now.0 < before.0 && now.1 < before.1,
                    "{name} at {mm} mm: {now:?}, tighter {before:?}"
                );
            }
            before = now;
        }
    }
}

/// What a file holds: core glTF only, per-channel key times (shared where equal), rotations
/// as normalized 16-bit integers, 16-bit indices, every vertex used. The walker is at most
/// 90 KB, as the export's issue asks.
#[test]
fn files_are_lean_and_core_gltf_only() {
    for name in EXAMPLES {
        let bytes = glb(name, Tolerance::default());
        let g = document(&bytes);
        let doc = &g.document;
        if name == "walker.json" {
            println!("walker.json: {} bytes", bytes.len());
            assert!(bytes.len() <= 90_000, "walker.json: {} bytes", bytes.len());
        }
        assert!(doc.extensions_required().next().is_none(), "{name}: an extension is required");
        for anim in doc.animations().take(1) {
            let inputs: std::collections::BTreeSet<usize> =
                anim.samplers().map(|s| s.input().index()).collect();
            assert!(inputs.len() > 1, "{name}: one time base for all channels");
            for c in anim.channels() {
                let out = c.sampler().output();
                if c.target().property() == gltf::animation::Property::Rotation {
                    assert_eq!(
                        out.data_type(),
                        gltf::accessor::DataType::I16,
                        "{name}: rotation of {}",
                        c.target().node().index()
                    );
                    assert!(out.normalized());
                }
                if c.target().property() == gltf::animation::Property::Rotation {
                    // Neighbouring keys within 20°, unless they are neighbouring frames:
                    // Blender interpolates quaternion components one by one, which stays
                    // with a true slerp only over small turns.
                    let r = c.reader(|_| g.blob.as_deref());
                    let Some(gltf::animation::util::ReadOutputs::Rotations(q)) = r.read_outputs() else {
                        panic!("{name}: rotations")
                    };
                    let t: Vec<f32> = r.read_inputs().unwrap().collect();
                    let q: Vec<glam::Quat> = q.into_f32().map(glam::Quat::from_array).collect();
                    for (k, w) in q.windows(2).enumerate() {
                        let turn = w[0].normalize().angle_between(w[1].normalize()).to_degrees();
                        let frames = (t[k + 1] - t[k]) * 60.0;
                        assert!(
                            turn <= 20.01 || frames < 1.01,
                            "{name}: node {}: keys {turn:.1}° and {frames:.1} frames apart",
                            c.target().node().index()
                        );
                    }
                }
                let times = c.sampler().input();
                assert_eq!(times.min().unwrap()[0].as_f64(), Some(0.0), "{name}");
            }
        }
        for m in doc.meshes() {
            for p in m.primitives() {
                let idx = p.indices().unwrap();
                let count = p.get(&gltf::Semantic::Positions).unwrap().count();
                if count <= 65535 {
                    assert_eq!(
                        idx.data_type(),
                        gltf::accessor::DataType::U16,
                        "{name}: {:?} indices",
                        m.name()
                    );
                }
                let reader = p.reader(|_| Some(g.blob.as_deref().unwrap()));
                let mut used = vec![false; count];
                for i in reader.read_indices().unwrap().into_u32() {
                    used[i as usize] = true;
                }
                // None but the body's two that mark its reach, at the end (formats.md §6).
                let reach = if m.name() == Some("body") && doc.animations().count() > 0 { 2 } else { 0 };
                let unused = used.iter().filter(|u| !**u).count();
                assert_eq!(unused, reach, "{name}: {:?} has {unused} unused vertices", m.name());
                assert!(used[..count - reach].iter().all(|u| *u), "{name}: unused vertices before the end");
            }
        }
    }
}

/// How many of a file's first animation's keys glTF-Transform's `resample` would drop, and
/// how many of those are kept so that no rotation span passes 20° (see
/// [`resample_finds_almost_nothing_to_drop`]): (keys, dropped, kept for Blender).
fn resample_drops(bytes: &[u8]) -> (usize, usize, usize) {
    use glam::DQuat;
    let g = document(bytes);
    let blob = g.blob.as_deref().unwrap();
    let Some(anim) = g.document.animations().next() else { return (0, 0, 0) };
    let (mut total, mut dropped, mut for_blender) = (0, 0, 0);
    for c in anim.channels() {
        let r = c.reader(|_| Some(blob));
        let times: Vec<f32> = r.read_inputs().unwrap().collect();
        let values: Vec<Vec<f64>> = match r.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Rotations(q) => {
                q.into_f32().map(|v| v.iter().map(|&x| f64::from(x)).collect()).collect()
            }
            gltf::animation::util::ReadOutputs::Translations(t) => {
                t.map(|v| v.iter().map(|&x| f64::from(x)).collect()).collect()
            }
            _ => continue,
        };
        let rotation = values[0].len() == 4;
        let mut last = 0;
        for i in 1..times.len() - 1 {
            let u = f64::from(times[i] - times[last]) / f64::from(times[i + 1] - times[last]);
            let (a, b) = (&values[last], &values[i + 1]);
            let s: Vec<f64> = if rotation {
                let qa = DQuat::from_slice(a);
                let mut qb = DQuat::from_slice(b);
                if qa.dot(qb) < 0.0 {
                    qb = -qb;
                }
                qa.slerp(qb, u).to_array().to_vec()
            } else {
                a.iter().zip(b).map(|(x, y)| x + (y - x) * u).collect()
            };
            if s.iter().zip(&values[i]).all(|(x, y)| (x - y).abs() <= 1e-4) {
                dropped += 1;
                let wide = rotation && {
                    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
                    2.0 * dot.abs().min(1.0).acos() > 20f64.to_radians()
                };
                for_blender += usize::from(wide);
            } else {
                last = i;
            }
        }
        total += times.len();
    }
    (total, dropped, for_blender)
}

/// glTF-Transform's `resample`, written out from its source (keyframe-resample's
/// `resampleDebug`): walking a channel's keys in order, a key goes when every component is
/// within 1e-4 of the interpolation between the last key kept and the key after it. Fewer than
/// 2% of the walker's keys go. Resample assumes a reader that slerps; Blender interpolates
/// quaternion components one by one, for which the file keeps neighbouring rotations within
/// 20° on a turn of steady speed, as in a flip. Apart from those, fewer than 0.5% of any
/// example's keys go.
#[test]
fn resample_finds_almost_nothing_to_drop() {
    for name in EXAMPLES {
        let bytes = glb(name, Tolerance::default());
        let (total, dropped, for_blender) = resample_drops(&bytes);
        if total == 0 {
            continue;
        }
        println!(
            "{name}: resample would drop {dropped} of {total} keys, {for_blender} of them kept for Blender"
        );
        if name.starts_with("walker") {
            assert!(dropped * 50 < total, "{name}: resample drops {dropped} of {total} keys");
        }
        assert!((dropped - for_blender) * 200 < total, "{name}: resample drops {dropped} of {total} keys");
    }
}

/// The walker's sketch with its motion doodle drawn `times` times over, 0.3 s apart.
fn walker_times(times: usize) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json");
    doodle_gen::write::doodle_repeated(&std::fs::read(path).unwrap(), times, 300.0).unwrap().0
}

/// A long doodle (40 s, reduced in blocks that share their end keys) keeps the bound at
/// every joint and vertex over its whole length, its keys in strictly increasing time, and
/// leaves resample as little to drop as a short one.
#[test]
fn long_doodles_keep_the_bound_across_blocks() {
    let bytes = walker_times(6);
    let sketch = motion_doodles::import::from_bytes(&bytes, &Options::default()).unwrap();
    let at = |tolerance| {
        let opts = ConvertOptions {
            scene: SceneOptions { tolerance, ..SceneOptions::default() },
            ..Default::default()
        };
        doodle_export::to_glb(&convert(&sketch, &opts).unwrap().scene)
    };
    let (lean, full) = (at(Tolerance::default()), at(UNREDUCED));
    let (a, b) = (Read::new(&lean), Read::new(&full));
    assert!(b.duration > 39.0, "{} s", b.duration);
    let (joint, vertex) = worst_offsets(&a, &b);
    let g = document(&lean);
    let anim = g.document.animations().next().unwrap();
    for c in anim.channels() {
        let t: Vec<f32> = c.reader(|_| g.blob.as_deref()).read_inputs().unwrap().collect();
        assert!(t.windows(2).all(|w| w[0] < w[1]), "node {}: key times", c.target().node().index());
    }
    let (total, dropped, for_blender) = resample_drops(&lean);
    println!(
        "walker x6: {} of {} bytes, {total} keys; worst joint {:.3} mm, vertex {:.3} mm; resample drops {dropped} ({for_blender} kept for Blender)",
        lean.len(),
        full.len(),
        joint * 1e3,
        vertex * 1e3
    );
    assert!(joint <= 0.000_51, "a joint strays {:.3} mm", joint * 1e3);
    assert!(vertex <= 0.000_55, "a vertex strays {:.3} mm", vertex * 1e3);
    assert!(dropped * 50 < total, "resample drops {dropped} of {total} keys");
    assert!((dropped - for_blender) * 200 < total, "resample drops {dropped} of {total} keys");
    // Quantized all through: no block fell back to floats.
    for c in anim.channels() {
        if c.target().property() == gltf::animation::Property::Rotation {
            assert_eq!(c.sampler().output().data_type(), gltf::accessor::DataType::I16);
        }
    }
}

/// Each block of a long clip keeps its rotation keys in one hemisphere from its own start,
/// and that can be the other one than where the block before it came to: a knee folded past
/// a half turn (a fuzzed sketch, at a 5 mm bound) reaches a block's end as the negative of
/// the next block's start. The blocks meet with no sign flip between neighbouring keys (a
/// reader that interpolates components would swing the limb round through nothing there),
/// and the motion stays within the bound.
#[test]
fn blocks_meet_in_one_hemisphere() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/reduce-sign-flip-at-block-seam.json");
    let sketch = from_file(&path, &Options::default()).unwrap();
    let at = |tolerance| {
        let opts = ConvertOptions {
            scene: SceneOptions { tolerance, ..SceneOptions::default() },
            ..Default::default()
        };
        doodle_export::to_glb(&convert(&sketch, &opts).unwrap().scene)
    };
    let loose = Tolerance { distance: 0.005, quantize: true };
    let (lean, full) = (at(loose), at(UNREDUCED));
    let g = document(&lean);
    let anim = g.document.animations().next().unwrap();
    let mut rotations = 0;
    for c in anim.channels() {
        if c.target().property() != gltf::animation::Property::Rotation {
            continue;
        }
        let r = c.reader(|_| g.blob.as_deref());
        let Some(gltf::animation::util::ReadOutputs::Rotations(q)) = r.read_outputs() else {
            panic!("rotations")
        };
        let q: Vec<glam::Quat> = q.into_f32().map(glam::Quat::from_array).collect();
        if let Some(k) = q.windows(2).position(|w| w[0].dot(w[1]) < 0.0) {
            panic!(
                "node {}: keys {k} and {} of {} in opposite hemispheres",
                c.target().node().index(),
                k + 1,
                q.len()
            );
        }
        rotations += 1;
    }
    assert!(rotations > 0);
    let (joint, vertex) = worst_offsets(&Read::new(&lean), &Read::new(&full));
    assert!(joint <= 0.005_01, "a joint strays {:.3} mm", joint * 1e3);
    assert!(vertex <= 0.005_05, "a vertex strays {:.3} mm", vertex * 1e3);
}
