//! A long doodle's work split over the cores (the motion's frames in runs, the swing limits
//! guessed run by run, the key reduction's blocks, the framing) gives the very bytes one core
//! does. In a file of its own: limiting the process to one core is for the whole process.

use motion_doodles::import::{from_bytes, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use std::path::PathBuf;

#[test]
fn split_work_gives_the_bytes_one_core_does() {
    // 12 times over: 80 s, 4,800 frames (19 runs of frames, three of swings, nine blocks of
    // keys), flips in each, and the frames after each flip baked again.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json");
    let bytes = doodle_gen::write::doodle_repeated(&std::fs::read(path).unwrap(), 12, 300.0).unwrap().0;
    let sketch = from_bytes(&bytes, &Options::default()).unwrap();
    let opts = ConvertOptions::default();
    let machine = std::thread::available_parallelism().map_or(1, usize::from);
    assert!(machine == 1 || doodle_export::cores::free() > 0, "no core free to split over");
    let split = doodle_export::to_glb(&convert(&sketch, &opts).unwrap().scene);
    doodle_export::cores::limit(1);
    assert_eq!(doodle_export::cores::free(), 0);
    let one = doodle_export::to_glb(&convert(&sketch, &opts).unwrap().scene);
    assert!(split.len() > 100_000, "{} bytes", split.len());
    assert!(split == one, "split: {} bytes, one core: {} bytes, not the same", split.len(), one.len());
}
