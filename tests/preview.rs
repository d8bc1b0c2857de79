//! Preview sheets: the pixels are where the rig and clip say, and the examples' sheets match
//! their golden images (regenerate with `UPDATE_GOLDEN=1 cargo test --test preview`; a diff
//! image is written to `target/golden-diff/` on mismatch).

use doodle_export::preview::{decode_png, encode_png};
use glam::DVec2;
use motion_doodles::import::{from_file, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::preview::{sheet, PreviewOptions};
use motion_doodles::rig::Joint;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn pixel(rgba: &[u8], width: u32, at: [f32; 2]) -> [u8; 4] {
    let (x, y) = (at[0].round() as usize, at[1].round() as usize);
    let i = 4 * (y * width as usize + x);
    [rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]]
}

#[test]
fn marks_are_where_the_rig_says() {
    let sketch = from_file(&root().join("examples/walker.json"), &Options::default()).unwrap();
    let done = convert(&sketch, &ConvertOptions::default()).unwrap();
    let opts = PreviewOptions { width: 1200, labels: false, ..PreviewOptions::default() };
    let (pic, layout) = sheet(&sketch, &done, &opts);
    let (w, h, rgba) = decode_png(&pic.to_png().unwrap()).unwrap();
    assert_eq!((w, h), (pic.width, pic.height));
    assert_eq!(w, 1200);
    // Joint markers: red at every joint.
    for (j, p) in done.rig.joints.iter() {
        let px = pixel(&rgba, w, layout.sketch.map(p));
        assert!(px[0] > 180 && px[1] < 90 && px[2] < 90, "{j}: {px:?} is not the joint colour");
    }
    // Ink along a bone (the thigh), between its joints.
    let mid = (done.rig.joints[Joint::Hip] + 3.0 * done.rig.joints[Joint::Knee]) / 4.0;
    let px = pixel(&rgba, w, layout.sketch.map(mid));
    assert!(px[0] > 180 && px[1] > 80 && px[1] < 190 && px[2] < 90, "thigh: {px:?} is not the bone colour");
    // Background far from everything.
    assert_eq!(pixel(&rgba, w, [3.0, 3.0]), [255, 255, 255, 255]);
    let far = layout.sketch.map(DVec2::new(-10_000.0, -10_000.0));
    let corner = [far[0].clamp(0.0, w as f32 - 1.0), 3.0];
    assert_eq!(pixel(&rgba, w, corner), [255, 255, 255, 255]);
    // The ground line of the doodle panel is drawn.
    let g = layout.doodle.map(DVec2::new(done.world.start_x - 40.0, done.world.ground_y));
    let darkest = (-1..=1).map(|dy| pixel(&rgba, w, [g[0], g[1] + dy as f32])[0]).min().unwrap();
    assert!(darkest < 220, "ground line missing: {darkest}");
}

#[test]
fn example_sheets_match_their_golden_images() {
    let update = std::env::var("UPDATE_GOLDEN").is_ok();
    let diff_dir = root().join("target/golden-diff");
    for name in ["walker.json", "leaper.json", "flipper.quickdraw.ndjson", "stick.quickdraw.ndjson"] {
        let sketch = from_file(&root().join("examples").join(name), &Options::default()).unwrap();
        let done = convert(&sketch, &ConvertOptions::default()).unwrap();
        let opts = PreviewOptions { width: 800, labels: false, ..PreviewOptions::default() };
        let png = sheet(&sketch, &done, &opts).0.to_png().unwrap();
        let golden = root().join("tests/golden").join(format!("{name}.png"));
        if update {
            std::fs::write(&golden, &png).unwrap();
            continue;
        }
        assert!(golden.exists(), "{}: no golden image (make it with UPDATE_GOLDEN=1)", golden.display());
        let (w, h, got) = decode_png(&png).unwrap();
        let (gw, gh, want) = decode_png(&std::fs::read(&golden).unwrap()).unwrap();
        assert_eq!((w, h), (gw, gh), "{name}: size");
        // Per-pixel tolerance for anti-aliasing differences; a few pixels may differ more.
        let mut off = 0usize;
        let mut diff = vec![255u8; got.len()];
        for (k, (a, b)) in got.chunks(4).zip(want.chunks(4)).enumerate() {
            let d = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
            if d > 24 {
                off += 1;
                diff[4 * k..4 * k + 4].copy_from_slice(&[255, 0, 0, 255]);
            }
        }
        if off * 1000 > (w * h) as usize {
            std::fs::create_dir_all(&diff_dir).unwrap();
            let p = diff_dir.join(format!("{name}.diff.png"));
            std::fs::write(&p, encode_png(w, h, &diff).unwrap()).unwrap();
            std::fs::write(diff_dir.join(format!("{name}.got.png")), &png).unwrap();
            panic!("{name}: {off} pixels differ from the golden image; see {}", p.display());
        }
    }
}
