//! Work that splits into independent parts runs on the cores nothing else in the process is
//! using: all of them for one conversion, none more for a batch that already keeps each busy
//! with a file of its own, and those of its workers that have run out of files for the last
//! ones.

use std::sync::atomic::{AtomicUsize, Ordering};

/// How many threads of the process are doing work that [`map`] must leave their cores to.
static BUSY: AtomicUsize = AtomicUsize::new(0);

/// How many cores the process may use at most; 0 for as many as the machine has.
static LIMIT: AtomicUsize = AtomicUsize::new(0);

/// Lets the process use at most `cores` cores (at least one) from now on: a batch run with
/// `--jobs N` keeps to N.
pub fn limit(cores: usize) {
    LIMIT.store(cores.max(1), Ordering::SeqCst);
}

/// Cores held for work: given back when it is dropped.
#[must_use = "the cores are given back when this is dropped"]
pub struct Held(usize);

impl Held {
    /// The core of a thread that works through jobs of its own (a batch's worker), held
    /// whatever else holds cores.
    pub fn worker() -> Self {
        BUSY.fetch_add(1, Ordering::SeqCst);
        Self(1)
    }

    /// How many cores are held.
    fn count(&self) -> usize {
        self.0
    }
}

impl Drop for Held {
    fn drop(&mut self) {
        BUSY.fetch_sub(self.0, Ordering::SeqCst);
    }
}

/// The cores the process may use: the machine's (asked once: the answer reads cgroup files),
/// or the [`limit`].
fn cores() -> usize {
    static MACHINE: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    match LIMIT.load(Ordering::SeqCst) {
        0 => *MACHINE.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from)),
        n => n,
    }
}

/// How many cores a [`map`] called now could lend helpers: those of the machine less the
/// ones at work (the calling thread's among them, whether or not it holds its own). Work
/// that only pays when split can do it the plain way when this is 0.
#[must_use]
pub fn free() -> usize {
    cores().saturating_sub(BUSY.load(Ordering::SeqCst).max(1))
}

/// Up to `want` cores for helper threads, of the [`free`] ones.
fn helpers(want: usize) -> Held {
    let cores = cores();
    let mut got = 0;
    // The closure never declines, so the update always succeeds.
    let _ = BUSY.fetch_update(Ordering::SeqCst, Ordering::SeqCst, |busy| {
        got = want.min(cores.saturating_sub(busy.max(1)));
        Some(busy + got)
    });
    Held(got)
}

/// `f` of each of `0..n`, in order, worked through by this thread and as many helpers as there
/// are free cores (none when `n` is 1). A panic in `f` goes on in the caller.
pub fn map<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let held = helpers(n.saturating_sub(1));
    if held.count() == 0 {
        return (0..n).map(f).collect();
    }
    let next = AtomicUsize::new(0);
    let work = || {
        let mut done = Vec::new();
        loop {
            let k = next.fetch_add(1, Ordering::Relaxed);
            if k >= n {
                break done;
            }
            done.push((k, f(k)));
        }
    };
    let mut all: Vec<(usize, T)> = std::thread::scope(|scope| {
        let threads: Vec<_> = (0..held.count()).map(|_| scope.spawn(work)).collect();
        let mut all = work();
        for t in threads {
            all.extend(t.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        }
        all
    });
    drop(held);
    all.sort_unstable_by_key(|(k, _)| *k);
    all.into_iter().map(|(_, t)| t).collect()
}

/// [`map`] over `0..len` cut into runs of `size` (the last one shorter): `f` of each run's
/// range, in order.
pub fn runs<T: Send>(len: usize, size: usize, f: impl Fn(std::ops::Range<usize>) -> T + Sync) -> Vec<T> {
    let size = size.max(1);
    map(len.div_ceil(size), |r| f(r * size..((r + 1) * size).min(len)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_order() {
        let squares = map(1000, |k| k * k);
        assert_eq!(squares, (0..1000).map(|k| k * k).collect::<Vec<_>>());
        // Nested: the inner maps get what the outer left.
        let sums = map(8, |a| map(50, |b| a * b).iter().sum::<usize>());
        assert_eq!(sums, (0..8).map(|a| a * 1225).collect::<Vec<_>>());
        assert!(map(0, |k| k).is_empty());
    }

    #[test]
    fn runs_cover_the_length_in_order() {
        assert_eq!(runs(10, 4, |r| r), vec![0..4, 4..8, 8..10]);
        assert_eq!(runs(8, 4, |r| r), vec![0..4, 4..8]);
        assert!(runs(0, 4, |r| r).is_empty());
    }

    #[test]
    fn a_panic_reaches_the_caller() {
        let caught = std::panic::catch_unwind(|| map(64, |k| assert!(k != 40, "job {k}")));
        assert!(caught.is_err());
    }
}
