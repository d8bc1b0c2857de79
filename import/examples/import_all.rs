//! Imports every file named on the command line, or on the lines of standard input when there
//! are no arguments, and prints one line per file: the time taken and the result. Used to sweep
//! corpora: `scripts/no-other-files.sh` runs it over resvg's test suite under strace to prove
//! that no other file is opened.

use std::time::Instant;

fn main() {
    let opts = doodle_import::Options::default();
    let mut slowest = (0.0f64, String::new());
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        args = std::io::stdin().lines().map_while(Result::ok).collect();
    }
    for arg in args {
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
