//! Imports every file named on the command line and prints one line per file: the time taken
//! and the result. Used to sweep corpora (`tests/run.sh` runs it over resvg's test suite under
//! strace to prove that no other file is opened).

use std::time::Instant;

fn main() {
    let opts = doodle_import::Options::default();
    let mut slowest = (0.0f64, String::new());
    for arg in std::env::args().skip(1) {
        let start = Instant::now();
        let result = doodle_import::from_file(std::path::Path::new(&arg), &opts);
        let ms = start.elapsed().as_secs_f64() * 1000.0;
        if ms > slowest.0 {
            slowest = (ms, arg.clone());
        }
        match result {
            Ok(s) => println!("ok {ms:.1} ms {} strokes {arg}", s.strokes().len()),
            Err(e) => println!("err {ms:.1} ms {e}"),
        }
    }
    eprintln!("slowest: {:.1} ms {}", slowest.0, slowest.1);
}
