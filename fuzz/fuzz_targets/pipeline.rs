//! Any bytes through the whole pipeline: import, rig, doodle, motion, glTF, reload, check and
//! preview. Every stage either gives an error or a result; a written file is finite and passes
//! `doodle check`; nothing panics, hangs or runs memory away.
#![no_main]

use libfuzzer_sys::fuzz_target;
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::preview::{frame, frame_view, sheet, PreviewOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(sketch) = doodle_import::from_bytes(data, &doodle_import::Options::default()) else { return };
    let Ok(done) = convert(&sketch, &ConvertOptions::default()) else { return };
    assert_eq!(done.scene.first_non_finite(), None);
    let glb = doodle_export::to_glb(&done.scene);
    let loaded = doodle_export::check::load_bytes(&glb, None).expect("convert's own file reloads");
    let report = doodle_export::check::check(&loaded);
    assert!(report.problems.is_empty(), "doodle check rejects convert's file: {:?}", report.problems);
    let opts = PreviewOptions { width: 256, every_ms: 250.0, labels: false };
    let (pic, _) = sheet(&sketch, &done, &opts);
    pic.to_png().expect("the sheet encodes");
    let view = frame_view(&done);
    let end = done.clip.as_ref().map_or(0.0, motion_doodles::motion::Clip::duration);
    frame(&sketch, &done, end / 2.0, 128, view).to_png().expect("a frame encodes");
});
