//! Batches: the inputs a command is given (files and folders), its progress bar, and the
//! workers that convert them in parallel.

use crate::out::Failure;
use std::path::PathBuf;

/// The sketch files of a folder input, sorted by name (not its subfolders); a file input as
/// it is.
pub(super) fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    const SKETCHES: [&str; 4] = ["json", "svg", "ndjson", "inkml"];
    let mut out = Vec::new();
    for input in inputs {
        if !input.is_dir() {
            out.push(input.clone());
            continue;
        }
        let entries = std::fs::read_dir(input)
            .map_err(|e| Failure::new("io", format!("{}: cannot read the folder: {e}", input.display())))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.is_file()
                    && p.extension()
                        .and_then(|e| e.to_str())
                        .is_some_and(|e| SKETCHES.contains(&e.to_ascii_lowercase().as_str()))
            })
            .collect();
        if found.is_empty() {
            return Err(Failure::new(
                "io",
                format!("{}: no sketch files (.json, .svg, .ndjson, .inkml) in the folder", input.display()),
            ));
        }
        found.sort();
        out.extend(found);
    }
    Ok(out)
}

/// A progress bar on stderr, drawn only when stderr is a terminal; the lines printed meanwhile
/// go above it.
pub(super) struct Progress {
    pub(super) total: usize,
    pub(super) done: usize,
    pub(super) failed: usize,
    pub(super) tty: bool,
}

impl Progress {
    pub(super) fn new(total: usize) -> Self {
        use std::io::IsTerminal;
        Self { total, done: 0, failed: 0, tty: total > 1 && std::io::stderr().is_terminal() }
    }

    pub(super) fn clear(&self) {
        if self.tty {
            eprint!("\r\x1b[K");
        }
    }

    pub(super) fn draw(&self) {
        if self.tty {
            let width = 30;
            let filled = self.done * width / self.total.max(1);
            let failed = if self.failed > 0 { format!(", {} failed", self.failed) } else { String::new() };
            eprint!(
                "\r[{}{}] {}/{}{failed}",
                "#".repeat(filled),
                ".".repeat(width - filled),
                self.done,
                self.total
            );
        }
    }
}

/// Runs `work` on each of `0..n` on `jobs` threads, and hands each result to `done` on this
/// thread as it comes in; returns the results in order.
pub(super) fn run_jobs<T: Send>(
    n: usize,
    jobs: usize,
    work: impl Fn(usize) -> T + Sync,
    mut done: impl FnMut(usize, &T),
) -> Vec<T> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    std::thread::scope(|scope| {
        let (send, receive) = std::sync::mpsc::channel();
        for _ in 0..jobs.clamp(1, n.max(1)) {
            let send = send.clone();
            let (next, work) = (&next, &work);
            scope.spawn(move || {
                // A conversion splits its work over the cores no worker holds: once the
                // workers outnumber the inputs left, the last ones get the others' cores.
                let _core = doodle_export::cores::Held::worker();
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if k >= n || send.send((k, work(k))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(send);
        for (k, result) in receive {
            done(k, &result);
            out[k] = Some(result);
        }
    });
    out.into_iter().map(|r| r.expect("every job ran")).collect()
}

/// The inputs of a command, resolved once, so that every output can be refused when it is
/// one of them (the same file through any symlink; a hard link is replaced, never written
/// through) without resolving every input again for every output.
pub(super) struct Inputs(std::collections::BTreeMap<PathBuf, PathBuf>);

impl Inputs {
    pub(super) fn new(inputs: &[PathBuf]) -> Self {
        Self(inputs.iter().filter_map(|i| Some((std::fs::canonicalize(i).ok()?, i.clone()))).collect())
    }

    pub(super) fn refuse(&self, output: &std::path::Path) -> Result<(), Failure> {
        match std::fs::canonicalize(output).ok().and_then(|o| self.0.get(&o)) {
            Some(i) => Err(Failure::new(
                "io",
                format!("{}: the output would overwrite the input {}", output.display(), i.display()),
            )),
            None => Ok(()),
        }
    }
}
