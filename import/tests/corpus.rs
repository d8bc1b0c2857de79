//! resvg's own test suite (1,801 real-world SVG files in `tests/corpus/resvg/`): each gives
//! a result or a clean error, in under a second, without panicking. That no other file is read
//! is checked under strace by `tests/run.sh`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn svg_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            svg_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "svg") {
            out.push(path);
        }
    }
}

#[test]
fn resvg_corpus_imports_or_fails_cleanly() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/corpus/resvg");
    let mut files = Vec::new();
    svg_files(&root, &mut files);
    files.sort();
    assert_eq!(files.len(), 1801, "the corpus in {} is incomplete", root.display());
    let opts = doodle_import::Options::default();
    let (mut ok, mut err) = (0, 0);
    let mut slowest = (Duration::ZERO, PathBuf::new());
    for f in &files {
        let start = Instant::now();
        let result = std::panic::catch_unwind(|| doodle_import::from_file(f, &opts));
        let took = start.elapsed();
        match result {
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                let msg = e.to_string();
                assert!(msg.starts_with(&f.display().to_string()), "error does not name the file: {msg}");
                assert!(!msg.contains('\n'), "error is not one line: {msg}");
                err += 1;
            }
            Err(_) => panic!("{} panicked", f.display()),
        }
        assert!(took < Duration::from_secs(1), "{} took {took:?}", f.display());
        if took > slowest.0 {
            slowest = (took, f.clone());
        }
    }
    println!("{ok} imported, {err} clean errors, slowest {:?} ({})", slowest.0, slowest.1.display());
}
