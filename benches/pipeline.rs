//! What a conversion costs against parsing its input: `cargo bench --bench pipeline`.

use criterion::{criterion_group, criterion_main, Criterion};
use motion_doodles::import::{from_bytes, Options};
use motion_doodles::pipeline::{convert, ConvertOptions};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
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
        let scene = convert(&sketch, &conv).unwrap().scene;
        c.bench_function(&format!("{name}: glb bytes"), |b| {
            b.iter(|| doodle_export::to_glb(black_box(&scene)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
