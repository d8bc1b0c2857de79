//! For game engines: `--root-motion` (a `root` joint on the ground under `hips` carrying the
//! horizontal travel) moves nothing in the world, and `--clips` cuts one animation per
//! recognized segment, on whole frames, that poses the skeleton as the whole `doodle` does at
//! the same moments. Read back from the `.glb` with the specification's reader.

mod measure;

use doodle_export::check::{check, load_bytes};
use doodle_export::scene::Tolerance;
use glam::Vec3;
use measure::Read;
use motion_doodles::import::{from_file, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::scene::SceneOptions;
use std::path::PathBuf;

fn glb(name: &str, clips: bool, root_motion: bool) -> (Vec<u8>, Vec<serde_json::Value>) {
    glb_at(name, clips, root_motion, Tolerance::default())
}

/// Every key, floats.
const UNREDUCED: Tolerance = Tolerance { distance: 0.0, quantize: false };

fn glb_at(
    name: &str,
    clips: bool,
    root_motion: bool,
    tolerance: Tolerance,
) -> (Vec<u8>, Vec<serde_json::Value>) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name);
    let sketch = from_file(&path, &Options::default()).unwrap();
    let opts = ConvertOptions {
        scene: SceneOptions { clips, root_motion, tolerance, ..SceneOptions::default() },
        ..Default::default()
    };
    let done = convert(&sketch, &opts).unwrap();
    let segments = done.scene.animation.as_ref().unwrap().extras["segments"].as_array().unwrap().clone();
    (doodle_export::to_glb(&done.scene), segments)
}

const ANIMATED: [&str; 4] = ["walker.json", "leaper.json", "stomper.json", "flipper.svg"];

#[test]
fn root_motion_moves_nothing_in_the_world_and_keeps_root_on_the_ground_under_hips() {
    for name in ANIMATED {
        let (plain, _) = glb_at(name, false, false, UNREDUCED);
        let (rooted, _) = glb(name, false, true);
        let (rooted_full, _) = glb_at(name, false, true, UNREDUCED);
        let report = check(&load_bytes(&rooted, None).unwrap());
        assert!(report.problems.is_empty(), "{name}: {:?}", report.problems);
        let a = Read::new(&plain);
        let skin: Vec<String> = Read::new(&rooted).joints().into_iter().map(|(_, n)| n).collect();
        assert_eq!(skin[0], "root", "{name}: root is the skin's first joint");
        let g = gltf::Gltf::from_slice(&rooted).unwrap();
        let hips = g.document.nodes().find(|n| n.name() == Some("hips")).unwrap().index();
        let parent_of_hips = g.document.nodes().find(|n| n.children().any(|c| c.index() == hips)).unwrap();
        assert_eq!(parent_of_hips.name(), Some("root"), "{name}");
        // Unreduced, the same motion to f32 rounding; reduced, within the reduction's bound.
        for (b, bound) in [(Read::new(&rooted_full), 2e-5), (Read::new(&rooted), 0.000_55)] {
            let (root, hips) = (b.named("root").expect("a root joint"), b.named("hips").unwrap());
            let mut worst = 0.0f32;
            let mut travel = 0.0f32;
            for k in 0..=(a.duration * 60.0).ceil() as usize {
                let t = (k as f32 / 60.0).min(a.duration);
                let (wa, wb) = (a.world_at(t), b.world_at(t));
                // `root` itself moves only with root motion.
                for (j, n) in a.joints().into_iter().filter(|(_, n)| n != "root") {
                    let jb = b.named(&n).unwrap();
                    worst = worst.max(wa[j].w_axis.truncate().distance(wb[jb].w_axis.truncate()));
                }
                for (p, q) in a.skinned(&wa).iter().zip(b.skinned(&wb)) {
                    worst = worst.max(p.distance(q));
                }
                let (r, h) = (wb[root].w_axis.truncate(), wb[hips].w_axis.truncate());
                assert!(r.y.abs() < 1e-6, "{name}: root at height {} at {t}", r.y);
                assert!((r.z - h.z).abs() < 1e-5, "{name}: hips not over root at {t}");
                travel = travel.max(r.z.abs());
            }
            println!("{name}: with root motion, within {:.4} mm of the unreduced motion; root travels {travel:.2} m", worst * 1e3);
            assert!(worst < bound, "{name}: {:.4} mm", worst * 1e3);
            assert!(travel > 0.3, "{name}: the root does not travel");
        }
    }
}

#[test]
fn clips_are_cut_per_segment_on_whole_frames_and_pose_as_the_doodle_does() {
    for name in ANIMATED {
        let (bytes, segments) = glb(name, true, true);
        let report = check(&load_bytes(&bytes, None).unwrap());
        assert!(report.problems.is_empty(), "{name}: {:?}", report.problems);
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let anims: Vec<gltf::Animation> = g.document.animations().collect();
        assert_eq!(anims[0].name(), Some("doodle"), "{name}: doodle first");
        assert_eq!(anims.len(), segments.len() + 1, "{name}: one clip per segment");
        let whole = Read::new(&bytes);
        let mut worst = 0.0f32;
        for (k, (anim, seg)) in anims[1..].iter().zip(&segments).enumerate() {
            let clip_name = anim.name().unwrap().to_string();
            let kind = seg["kind"].as_str().unwrap().replace('_', "-");
            assert!(clip_name.starts_with(&format!("{:02}-", k + 1)), "{name}: {clip_name}");
            assert!(clip_name.contains(&kind), "{name}: {clip_name} is not a {kind}");
            let extras: serde_json::Value =
                serde_json::from_str(anim.extras().as_ref().unwrap().get()).unwrap();
            let (start, end) =
                (extras["start"].as_f64().unwrap() as f32, extras["end"].as_f64().unwrap() as f32);
            let on_frame = |t: f32| ((t * 60.0) - (t * 60.0).round()).abs() < 1e-3;
            assert!(on_frame(start) && on_frame(end), "{name}: {clip_name} from {start} to {end}");
            // The segment inside its clip, give or take a frame.
            let (s0, s1) = (seg["start"].as_f64().unwrap() as f32, seg["end"].as_f64().unwrap() as f32);
            assert!(
                start <= s0 + 1e-4 && end >= s1 - 1e-4,
                "{name}: {clip_name} [{start}, {end}] misses [{s0}, {s1}]"
            );
            assert!(
                s0 - start < 1.0 / 60.0 + 1e-4 && end - s1 < 1.0 / 60.0 + 1e-4,
                "{name}: {clip_name} too long"
            );
            let clip = Read::animation(&bytes, k + 1);
            assert!(
                (clip.duration - (end - start)).abs() < 1e-4,
                "{name}: {clip_name} lasts {}",
                clip.duration
            );
            // The clip starts at the origin: the whole animation's travel at its start is
            // `origin`, and the travel carrier (`hips`, or `root`) starts there at Z = 0.
            let origin = glam::Vec3::from_slice(
                &extras["origin"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap() as f32)
                    .collect::<Vec<_>>(),
            );
            let carrier = whole.joints()[0].0;
            assert!(
                clip.world_at(0.0)[carrier].w_axis.z.abs() < 1e-5,
                "{name}: {clip_name} starts {} m down the track",
                clip.world_at(0.0)[carrier].w_axis.z
            );
            for f in 0..=((end - start) * 60.0).round() as usize {
                let t = f as f32 / 60.0;
                let (wc, ww) = (clip.world_at(t), whole.world_at(start + t));
                for (j, _) in whole.joints() {
                    worst = worst.max((wc[j].w_axis.truncate() + origin).distance(ww[j].w_axis.truncate()));
                }
            }
        }
        println!("{name}: {} clips, each within {:.3} mm of doodle", anims.len() - 1, worst * 1e3);
        assert!(worst < 0.0011, "{name}: a clip strays {:.3} mm from doodle", worst * 1e3);
    }
}

/// The bounds engines cull a skinned body by cover it at every frame of every animation, with
/// the defaults: Babylon.js's box of the vertices at rest (the armature, its parent, stands
/// still), and three.js's sphere of the vertices skinned when first drawn (at rest or at any
/// animation's first frame), both of which count the two vertices per primitive no triangle
/// uses. Those two stay bound to `root`, high over the ground.
#[test]
fn the_bounds_engines_cull_by_cover_the_body_all_clip_long() {
    for name in ANIMATED {
        for root_motion in [false, true] {
            let (bytes, _) = glb(name, true, root_motion);
            let g = gltf::Gltf::from_slice(&bytes).unwrap();
            let count = g.document.animations().count();
            let reads: Vec<Read> = (0..count).map(|k| Read::animation(&bytes, k)).collect();
            let first = &reads[0];
            let root = first.named("root").expect("a root joint");
            assert_eq!(
                first.reach.len(),
                2 * g.document.meshes().find(|m| m.name() == Some("body")).unwrap().primitives().count()
            );
            for (_, j, w) in &first.reach {
                let skin_root = first.joints().iter().position(|(n, _)| *n == root).unwrap();
                assert_eq!((j[0], w[0]), (skin_root, 1.0), "{name}: the reach is bound to root alone");
            }
            // Babylon: the box of every vertex at rest (the body's own reach the ground).
            let rest: Vec<Vec3> = [first.reach.iter().map(|v| v.0).collect(), first.rest_vertices()].concat();
            let (lo, hi) = rest
                .iter()
                .fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(a, b), p| {
                    (a.min(*p), b.max(*p))
                });
            // three.js: the sphere round the box of the vertices skinned at its first frame.
            let sphere = |points: &[Vec3]| {
                let (a, b) = points
                    .iter()
                    .fold((Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)), |(a, b), p| {
                        (a.min(*p), b.max(*p))
                    });
                let c = (a + b) / 2.0;
                (c, points.iter().map(|p| p.distance(c)).fold(0.0, f32::max))
            };
            let mut spheres = vec![sphere(&rest)];
            for r in &reads {
                let w = r.world_at(0.0);
                spheres.push(sphere(&[r.skinned(&w), r.skinned_reach(&w)].concat()));
            }
            let (mut worst_box, mut worst_sphere, mut frames) = (0.0f32, 0.0f32, 0);
            for (k, r) in reads.iter().enumerate() {
                for f in 0..=(r.duration * 60.0).ceil() as usize {
                    let w = r.world_at((f as f32 / 60.0).min(r.duration));
                    for p in r.skinned_reach(&w) {
                        assert!(p.y >= 1.0, "{name}: a reach vertex near the ground, animation {k}");
                    }
                    for p in r.skinned(&w) {
                        // Past the box's sides, or under its floor (the sole at rest) by more
                        // than the 5 mm the mesh may sink.
                        let out = (lo - p).max(p - hi).max(Vec3::ZERO);
                        worst_box = worst_box.max(Vec3::new(out.x, (out.y - 0.005).max(0.0), out.z).length());
                        for (c, radius) in &spheres {
                            worst_sphere = worst_sphere.max(p.distance(*c) - radius);
                        }
                    }
                    frames += 1;
                }
            }
            println!(
                "{name} (root motion {root_motion}): {count} animations, {frames} frames; the rest box misses by {:.1} mm at most, the first-frame spheres by {:.1} mm",
                worst_box * 1e3,
                worst_sphere.max(0.0) * 1e3
            );
            assert!(worst_box <= 1e-4, "{name}: the body leaves the rest box by {:.1} mm", worst_box * 1e3);
            assert!(
                worst_sphere <= 1e-4,
                "{name}: the body leaves a first-frame sphere by {:.1} mm",
                worst_sphere * 1e3
            );
        }
    }
}

/// `--loops`: a run of steps that walks gives a two-step walk cycle named `…-loop` whose last
/// pose is its first, in place (the root back where it started) or, with root motion, moved
/// on along the track by its stride; and it poses the body as the doodle does over those
/// steps, but for the little that closing it spreads over the cycle. Generated walks of six
/// steps, normal, tiptoe and stomping, on random characters; the examples' runs of two steps
/// from a stand do not cycle (their last pose is 10–29% of the height from the first) and
/// give none.
#[test]
fn loops_end_as_they_start_in_place_or_moving_on_with_root_motion() {
    use doodle_gen::doodle::{Action, StepStyle, Travel};
    use doodle_gen::examples::{scripted_sketch, Script};
    let mut rng = doodle_gen::Rng::new(38);
    let mut cases = Vec::new();
    for (k, style) in
        [StepStyle::Normal, StepStyle::Tiptoe, StepStyle::Stomp, StepStyle::Normal].into_iter().enumerate()
    {
        let sketch =
            scripted_sketch(&mut rng, Script::Actions(vec![Action::Step(style, Travel::Forward); 6]), 1.0);
        let bytes = doodle_gen::write::to_json(&sketch);
        cases.push((
            format!("six {} steps, case {k}", style.as_str()),
            motion_doodles::import::from_bytes(bytes.as_bytes(), &Options::default()).unwrap(),
            true,
        ));
    }
    let walker = from_file(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json"),
        &Options::default(),
    )
    .unwrap();
    cases.push(("walker.json".into(), walker, false));
    for (name, sketch, cycles) in &cases {
        for root_motion in [false, true] {
            let opts = ConvertOptions {
                scene: SceneOptions { loops: true, root_motion, ..SceneOptions::default() },
                ..Default::default()
            };
            let bytes = doodle_export::to_glb(&convert(sketch, &opts).unwrap().scene);
            let report = check(&load_bytes(&bytes, None).unwrap());
            assert!(report.problems.is_empty(), "{name}: {:?}", report.problems);
            let g = gltf::Gltf::from_slice(&bytes).unwrap();
            let whole = Read::new(&bytes);
            let mut loops = 0;
            for (k, anim) in g.document.animations().enumerate().skip(1) {
                let extras: serde_json::Value =
                    serde_json::from_str(anim.extras().as_ref().unwrap().get()).unwrap();
                let clip_name = anim.name().unwrap().to_string();
                assert_eq!(extras["loop"], true, "{name}: {clip_name} is not a loop");
                assert!(clip_name.ends_with("-loop"), "{name}: {clip_name}");
                loops += 1;
                let clip = Read::animation(&bytes, k);
                let (root, hips) = (clip.named("root").unwrap(), clip.named("hips").unwrap());
                let (w0, w1) = (clip.world_at(0.0), clip.world_at(clip.duration));
                let at = |w: &[glam::Mat4], j: usize| w[j].w_axis.truncate();
                let mut worst_close = 0.0f32;
                for (j, _) in clip.joints() {
                    let (a, b) = (at(&w0, j) - at(&w0, root), at(&w1, j) - at(&w1, root));
                    worst_close = worst_close.max(a.distance(b));
                }
                let moved = at(&w1, root) - at(&w0, root);
                if root_motion {
                    assert!(
                        moved.z > 0.2 && moved.x.abs() < 1e-6 && moved.y.abs() < 1e-6,
                        "{name}: {clip_name} moves the root {moved}"
                    );
                } else {
                    assert!(
                        moved.length() < 1e-5,
                        "{name}: {clip_name} does not loop in place: the root moves {moved}"
                    );
                }
                // Against the doodle over the same steps, both relative to the hips.
                let start = extras["start"].as_f64().unwrap() as f32;
                let mut worst_pose = 0.0f32;
                for f in 0..=(clip.duration * 60.0).round() as usize {
                    let t = (f as f32 / 60.0).min(clip.duration);
                    let (a, b) = (clip.world_at(t), whole.world_at(start + t));
                    for (j, n) in clip.joints() {
                        let jb = whole.named(&n).unwrap();
                        let d = (at(&a, j) - at(&a, hips))
                            .distance(at(&b, jb) - at(&b, whole.named("hips").unwrap()));
                        worst_pose = worst_pose.max(d);
                    }
                }
                println!(
                    "{name} (root motion {root_motion}): {clip_name}, {:.2} s: ends {:.4} mm from its start, within {:.1} mm of the doodle; the root moves {:.3} m",
                    clip.duration,
                    worst_close * 1e3,
                    worst_pose * 1e3,
                    moved.length()
                );
                assert!(
                    worst_close < 1e-5,
                    "{name}: {clip_name} ends {:.3} mm from its first pose",
                    worst_close * 1e3
                );
                assert!(
                    worst_pose < 0.05,
                    "{name}: {clip_name} strays {:.1} mm from the doodle",
                    worst_pose * 1e3
                );
            }
            assert_eq!(loops >= 1, *cycles, "{name}: {loops} walk cycles");
        }
    }
}
