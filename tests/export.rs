//! Export round trips: convert, reload with the `gltf` crate, check, and compare the file's own
//! animation with the synthesized clip at every frame.

use doodle_export::check::{check, load_bytes, sample, world_matrices};
use glam::Vec3;
use motion_doodles::import::{from_file, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::scene::Frame;
use std::collections::BTreeMap;
use std::path::PathBuf;

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

/// Every key on a whole frame (the default), or also where the clip has samples between them
/// (`--keys adaptive`): the file's joints match the clip's at every frame, and at every sample
/// of the clip in the adaptive file.
#[test]
fn round_trip_matches_the_clip_at_every_frame() {
    use motion_doodles::scene::{Keys, SceneOptions};
    for name in ["walker.json", "leaper.json", "flipper.quickdraw.ndjson"] {
        for keys in [Keys::Frames, Keys::Adaptive] {
            let sketch = from_file(&example(name), &Options::default()).unwrap();
            let opts = ConvertOptions {
                scene: SceneOptions { keys, ..SceneOptions::default() },
                ..Default::default()
            };
            let done = convert(&sketch, &opts).unwrap();
            let glb = doodle_export::to_glb(&done.scene);
            let loaded = load_bytes(&glb, None).unwrap();
            let report = check(&loaded);
            assert!(report.problems.is_empty(), "{name}: {:?}", report.problems);
            assert_eq!(report.joints, 23, "root and the 22 joints of the body");
            let clip = done.clip.as_ref().unwrap();
            let fps = clip.fps;
            let on_frame = |t: f64| (t * fps - (t * fps).round()).abs() < 1e-4;
            let anim = done.scene.animation.as_ref().unwrap();
            if keys == Keys::Frames {
                // A whole number of frames long, every key on a frame.
                let frames = (clip.duration() * fps - 1e-6).ceil();
                assert!(
                    (report.duration - frames / fps).abs() < 1e-4,
                    "{name}: duration {}",
                    report.duration
                );
                let off: Vec<f32> = anim.times.iter().copied().filter(|&t| !on_frame(f64::from(t))).collect();
                assert!(off.is_empty(), "{name}: keys between frames at {off:?}");
            } else {
                assert!((report.duration - clip.duration()).abs() < 1e-4, "{name}: duration");
            }
            assert_eq!(report.segments, clip.segments.len());
            // Our own forward kinematics in glTF coordinates, against the reloaded file's.
            let frame = Frame { scale: 1.75 / done.character.height };
            let rest = done.scene.rest_world();
            let sk = &done.character.skeleton;
            let names: BTreeMap<String, usize> =
                loaded.doc.nodes().filter_map(|n| n.name().map(|s| (s.to_string(), n.index()))).collect();
            let mut worst = 0.0f32;
            let mut compared = 0;
            for (t, pose) in clip.times.iter().zip(&clip.poses) {
                if keys == Keys::Frames && !on_frame(*t) {
                    continue;
                }
                compared += 1;
                let ours = sk.world(pose);
                let theirs = world_matrices(&loaded.doc, &sample(&loaded, *t as f32));
                for (i, n) in sk.nodes.iter().enumerate() {
                    // The scene's joints start with `root`, over the skeleton's.
                    let name = n.id.to_string();
                    let k = done.scene.joints.iter().position(|j| j.name == name).unwrap();
                    let p = frame.point(ours[i].translation, rest[k].x);
                    let q = theirs[names[&n.id.to_string()]].transform_point3(Vec3::ZERO);
                    worst = worst.max(p.distance(q));
                }
            }
            println!("{name}, {keys:?}: worst joint {:.3} mm over {compared} samples", worst * 1000.0);
            assert!(compared as f64 >= clip.duration() * fps, "{name}: {compared} samples compared");
            // Key reduction keeps every joint within 0.5 mm of the clip (and f32 arithmetic
            // adds a little over a chain of bones).
            assert!(worst < 0.000_55, "{name}: {:.3} mm", worst * 1000.0);
        }
    }
}

#[test]
fn same_input_same_bytes() {
    let sketch = from_file(&example("walker.svg"), &Options::default()).unwrap();
    let a = doodle_export::to_glb(&convert(&sketch, &ConvertOptions::default()).unwrap().scene);
    let b = doodle_export::to_glb(&convert(&sketch, &ConvertOptions::default()).unwrap().scene);
    assert!(a == b, "output is not deterministic");
}

#[test]
fn a_sketch_without_a_doodle_is_the_rigged_character_standing() {
    let sketch = from_file(&example("stick.quickdraw.ndjson"), &Options::default()).unwrap();
    let done = convert(&sketch, &ConvertOptions::default()).unwrap();
    assert!(done.scene.animation.is_none());
    let loaded = load_bytes(&doodle_export::to_glb(&done.scene), None).unwrap();
    let report = check(&loaded);
    assert!(report.problems.is_empty(), "{:?}", report.problems);
    assert!(report.animation.is_none());
    // The reference pose is 1.75 m tall, sole to head top.
    let world = world_matrices(&loaded.doc, &BTreeMap::new());
    let head_end = loaded.doc.nodes().find(|n| n.name() == Some("head_end")).unwrap().index();
    let top = world[head_end].transform_point3(Vec3::ZERO).y;
    assert!(top > 1.5 && top <= 1.7501, "head top at {top} m");
}

/// The side camera is at least 16:9 wide, and frames every joint at every frame as Blender's
/// own glTF import shows it: the larger magnification across a 1920×1080 render's width, so a
/// view any taller would lose its top and bottom there. A flip in place is taller than wide;
/// a walk is wider than tall.
#[test]
fn the_camera_frames_the_motion_in_a_16_by_9_render() {
    for name in ["flipper.svg", "flipper.quickdraw.ndjson", "leaper.svg", "walker.json"] {
        let sketch = from_file(&example(name), &Options::default()).unwrap();
        let done = convert(&sketch, &ConvertOptions::default()).unwrap();
        let glb = doodle_export::to_glb(&done.scene);
        let loaded = load_bytes(&glb, None).unwrap();
        let camera = loaded.doc.cameras().next().expect("a camera");
        let gltf::camera::Projection::Orthographic(o) = camera.projection() else {
            panic!("{name}: the camera is not orthographic")
        };
        assert!(o.xmag() >= o.ymag() * 16.0 / 9.0 * (1.0 - 1e-6), "{name}: {} by {}", o.xmag(), o.ymag());
        let node = loaded.doc.nodes().find(|n| n.camera().is_some()).expect("a camera node");
        let at = Vec3::from(node.transform().decomposed().0);
        // Blender's fit: the larger magnification across the width, 9/16 of it up and down.
        let (across, up) = (o.xmag().max(o.ymag()), o.xmag().max(o.ymag()) * 9.0 / 16.0);
        let clip = done.clip.as_ref().unwrap();
        let fps = clip.fps;
        let joints: Vec<usize> = loaded
            .doc
            .nodes()
            .filter(|n| n.camera().is_none() && n.mesh().is_none())
            .map(|n| n.index())
            .collect();
        let mut widest = (0.0f32, 0.0f32);
        for f in 0..=(clip.duration() * fps).floor() as usize {
            let world = world_matrices(&loaded.doc, &sample(&loaded, f as f32 / fps as f32));
            for &j in &joints {
                let p = world[j].transform_point3(Vec3::ZERO);
                widest = (widest.0.max((p.z - at.z).abs() / across), widest.1.max((p.y - at.y).abs() / up));
            }
        }
        println!("{name}: joints reach {:.2} of the width and {:.2} of the height", widest.0, widest.1);
        assert!(widest.0 <= 1.0 && widest.1 <= 1.0, "{name}: a joint leaves the view: {widest:?}");
    }
}

/// The world layers become static meshes of their own, in the sketch's order within each,
/// placed from where the character starts and the ground: a foreground stroke drawn 100 px
/// ahead of the doodle's first point and 50 px over the ground stands 100 px ahead (+Z) and
/// 50 px up (+Y), in metres, in front of the character (−X); water behind it.
#[test]
fn world_layers_are_static_meshes_placed_from_the_start_and_the_ground() {
    let mut doc: serde_json::Value =
        serde_json::from_slice(&std::fs::read(example("walker.json")).unwrap()).unwrap();
    let sketch =
        motion_doodles::import::from_bytes(&serde_json::to_vec(&doc).unwrap(), &Options::default()).unwrap();
    let plain = convert(&sketch, &ConvertOptions::default()).unwrap();
    let (x0, g) = (plain.world.start_x, plain.world.ground_y);
    let strokes = doc["strokes"].as_array_mut().unwrap();
    // Drawn after the rest, as pen strokes are, in time order.
    let last = strokes.iter().flat_map(|s| s["points"].as_array().unwrap()).map(|p| p[2].as_f64().unwrap());
    let t = last.fold(0.0, f64::max) + 100.0;
    let line = |layer: &str, dx: f64, dy: f64, t: f64| {
        serde_json::json!({ "layer": layer, "width": 2.0, "points": [
            [x0 + dx, g - dy, t], [x0 + dx + 40.0, g - dy, t + 50.0]
        ] })
    };
    strokes.push(line("foreground", 100.0, 50.0, t));
    strokes.push(line("water", -60.0, 10.0, t + 100.0));
    let sketch =
        motion_doodles::import::from_bytes(&serde_json::to_vec(&doc).unwrap(), &Options::default()).unwrap();
    let done = convert(&sketch, &ConvertOptions::default()).unwrap();
    assert_eq!((done.world.start_x, done.world.ground_y), (x0, g));
    let names: Vec<&str> = done.scene.statics.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["background", "water", "foreground"]);
    let metres = 1.75 / done.character.height;
    let extent = |name: &str| {
        let m = done.scene.statics.iter().find(|m| m.name == name).unwrap();
        let pts: Vec<Vec3> = m.primitives().iter().flat_map(|p| p.positions.clone()).collect();
        let lo = pts.iter().fold(Vec3::splat(f32::INFINITY), |a, p| a.min(*p));
        let hi = pts.iter().fold(Vec3::splat(f32::NEG_INFINITY), |a, p| a.max(*p));
        (lo, hi)
    };
    let half = (1.0 * metres) as f32;
    let (lo, hi) = extent("foreground");
    assert!(lo.x == hi.x && lo.x < 0.0, "{lo} {hi}");
    let near = |a: f32, b: f64| (a - b as f32).abs() <= 1e-4;
    assert!(near(lo.z + half, 100.0 * metres) && near(hi.z - half, 140.0 * metres), "{lo} {hi}");
    assert!(near(lo.y + half, 50.0 * metres) && near(hi.y - half, 50.0 * metres), "{lo} {hi}");
    let (lo, hi) = extent("water");
    assert!(lo.x == hi.x && lo.x > 0.0, "{lo} {hi}");
    assert!(near(lo.z + half, -60.0 * metres) && near(lo.y + half, 10.0 * metres), "{lo} {hi}");
}
