//! Regenerates the example sketches in `examples/`: `cargo run --example generate`.
//! They are built from fixed seeds by `doodle_gen::examples`, so the files only change
//! when the generator does; `tests/examples.rs` checks that they are current.

use std::path::Path;

fn main() -> std::io::Result<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for (name, content) in doodle_gen::examples::files() {
        std::fs::write(dir.join(name), content)?;
        println!("wrote examples/{name}");
    }
    Ok(())
}
