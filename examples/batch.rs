//! Writes a batch of generated sketches — varied characters, random scripted doodles — as JSON
//! stroke logs: `cargo run --example batch -- DIR [N]`. `tests/run.sh` converts and validates
//! them.

use doodle_gen::examples::random_sketch;
use doodle_gen::write::to_json;
use doodle_gen::Rng;

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let dir = std::path::PathBuf::from(args.next().unwrap_or_else(|| "batch".into()));
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    std::fs::create_dir_all(&dir)?;
    let mut rng = Rng::new(2026);
    for k in 0..n {
        let slowness = rng.range(0.7, 1.5);
        let sketch = random_sketch(&mut rng, 5, slowness);
        std::fs::write(dir.join(format!("batch-{k:03}.json")), to_json(&sketch))?;
    }
    println!("wrote {n} sketches to {}", dir.display());
    Ok(())
}
