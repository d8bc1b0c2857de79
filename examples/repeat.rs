//! Writes a sketch with its motion doodle drawn `N` times over, each copy 0.3 s after the one
//! before (the long doodles of the cost check in `tests/run.sh` and of the benchmarks), and
//! prints the doodle's length in seconds:
//! `cargo run --release --example repeat -- examples/walker.json 60 walker-x60.json`.

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, times, output] = args.as_slice() else {
        return Err("usage: repeat SKETCH.json N OUT.json".into());
    };
    let times: usize = times.parse().map_err(|e| format!("N ({times}): {e}"))?;
    let log = std::fs::read(input).map_err(|e| format!("{input}: {e}"))?;
    let (bytes, seconds) = doodle_gen::write::doodle_repeated(&log, times, 300.0)
        .ok_or_else(|| format!("{input}: no motion stroke of [x, y, t] points"))?;
    std::fs::write(output, bytes).map_err(|e| format!("{output}: {e}"))?;
    println!("{seconds}");
    Ok(())
}
