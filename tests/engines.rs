//! For game engines: `--root-motion` (a `root` joint on the ground under `hips` carrying the
//! horizontal travel) moves nothing in the world, and `--clips` cuts one animation per
//! recognized segment, on whole frames, that poses the skeleton as the whole `doodle` does at
//! the same moments. Read back from the `.glb` with the specification's reader.

mod measure;

use doodle_export::check::{check, load_bytes};
use doodle_export::scene::Tolerance;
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
                for (j, n) in a.joints() {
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
