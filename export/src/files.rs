//! Writing outputs so that nothing is lost: a reader sees the old file or the new one, never
//! half of one; a failure, a full disk or a `kill -9` leaves the old output as it was; no name
//! planted in the folder (a symlink at a temporary name) is ever followed.
//!
//! On Linux the bytes go to an anonymous file (`O_TMPFILE`) that is linked into the folder only
//! when whole and synced: killed before that, nothing is left behind. Elsewhere, or where the
//! filesystem has no anonymous files, a temporary name with a random part is created
//! exclusively (`O_EXCL`) and removed on every error path.
//!
//! Replacing a file takes a name for a moment (linked, then renamed over the old one), and a
//! process killed in that moment leaves it: `.NAME.PID.RANDOM.tmp`. The next write into that
//! folder removes the temporaries of processes that are gone.

use std::fs::{File, OpenOptions};
use std::hash::{BuildHasher, Hasher};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically, replacing the file (or symlink) there by a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let (dir, name) = split(path)?;
    remove_stale_temporaries(dir);
    #[cfg(target_os = "linux")]
    if let Some(done) = linux::write_anonymous(dir, name, path, bytes) {
        return done;
    }
    write_named(dir, name, path, bytes)
}

/// The folder (`.` for a bare name) and the file name of an output path.
fn split(path: &Path) -> io::Result<(&Path, &str)> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the output has no file name"))?;
    Ok((dir, name))
}

/// A temporary name beside the output nobody can guess, with the writer's process id:
/// `.NAME.PID.RANDOM.tmp`.
fn temp_name(dir: &Path, name: &str) -> PathBuf {
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u32(std::process::id());
    if let Ok(t) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        h.write_u128(t.as_nanos());
    }
    dir.join(format!(".{name}.{}.{:016x}.tmp", std::process::id(), h.finish()))
}

/// The process id in a temporary name made by [`temp_name`], if it is one.
fn temp_owner(file_name: &str) -> Option<u32> {
    let rest = file_name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let (before, random) = rest.rsplit_once('.')?;
    if random.len() != 16 || !random.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let (_, pid) = before.rsplit_once('.')?;
    pid.parse().ok()
}

/// Whether a process with this id runs (unknown counts as running).
fn alive(pid: u32) -> bool {
    #[cfg(target_os = "linux")]
    {
        if Path::new("/proc/self").exists() {
            Path::new(&format!("/proc/{pid}")).exists()
        } else {
            true
        }
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = pid;
        true
    }
}

/// Removes, once per folder and process, the temporaries that processes now gone left in
/// `dir` (killed between naming a replacement and renaming it in).
fn remove_stale_temporaries(dir: &Path) {
    use std::sync::{Mutex, OnceLock};
    static DONE: OnceLock<Mutex<Vec<PathBuf>>> = OnceLock::new();
    let key = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    {
        let mut done = DONE.get_or_init(|| Mutex::new(Vec::new())).lock().unwrap_or_else(|e| e.into_inner());
        if done.contains(&key) {
            return;
        }
        done.push(key);
    }
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(owner) = name.to_str().and_then(temp_owner) else { continue };
        let is_file = e.file_type().is_ok_and(|t| t.is_file());
        if is_file && owner != std::process::id() && !alive(owner) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Moves a complete temporary file over `path`; removes it if that fails.
fn commit(tmp: &Path, path: &Path) -> io::Result<()> {
    std::fs::rename(tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(tmp);
    })
}

/// The portable way: an exclusively created temporary name, written, synced and renamed.
fn write_named(dir: &Path, name: &str, path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut tries = 0;
    let (tmp, mut file) = loop {
        let tmp = temp_name(dir, name);
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => break (tmp, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && tries < 8 => tries += 1,
            Err(e) => return Err(e),
        }
    };
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    commit(&tmp, path)
}

#[cfg(target_os = "linux")]
mod linux {
    use super::{commit, temp_name};
    use rustix::fs::{AtFlags, Mode, OFlags, CWD};
    use rustix::io::Errno;
    use std::fs::File;
    use std::io::{self, Write};
    use std::os::fd::AsRawFd;
    use std::path::Path;

    /// Writes through an anonymous file; `None` when the filesystem or the system cannot make
    /// or link one (then the caller writes under a temporary name instead).
    pub(super) fn write_anonymous(
        dir: &Path,
        name: &str,
        path: &Path,
        bytes: &[u8],
    ) -> Option<io::Result<()>> {
        let flags = OFlags::TMPFILE | OFlags::WRONLY | OFlags::CLOEXEC;
        let fd = match rustix::fs::openat(CWD, dir, flags, Mode::from_raw_mode(0o644)) {
            Ok(fd) => fd,
            // No O_TMPFILE on this filesystem or kernel.
            Err(Errno::OPNOTSUPP | Errno::ISDIR | Errno::INVAL | Errno::NOSYS) => return None,
            Err(e) => return Some(Err(e.into())),
        };
        let mut file = File::from(fd);
        if let Err(e) = file.write_all(bytes).and_then(|()| file.sync_all()) {
            return Some(Err(e));
        }
        // A new name takes the file in one step; an existing one is replaced by a rename.
        match link(&file, path) {
            Ok(()) => return Some(Ok(())),
            Err(Errno::EXIST) => {}
            Err(_) => return None,
        }
        let tmp = temp_name(dir, name);
        match link(&file, &tmp) {
            Ok(()) => Some(commit(&tmp, path)),
            Err(_) => None,
        }
    }

    /// Gives the anonymous file a name: through `/proc/self/fd`, else `AT_EMPTY_PATH`.
    fn link(file: &File, to: &Path) -> Result<(), Errno> {
        let proc = format!("/proc/self/fd/{}", file.as_raw_fd());
        match rustix::fs::linkat(CWD, proc.as_str(), CWD, to, AtFlags::SYMLINK_FOLLOW) {
            Err(Errno::NOENT) if !Path::new("/proc/self/fd").exists() => {
                rustix::fs::linkat(file, "", CWD, to, AtFlags::EMPTY_PATH)
            }
            done => done,
        }
    }
}

/// A `.gltf` and its `.bin`, committed so that a reader sees the old pair or the new pair:
/// the buffer goes first under a name made from its content (`STEM.HASH.bin`), the document
/// that names it is renamed in last, and only then is the buffer the old document named
/// removed. Writers of one folder take turns (an advisory lock on the folder, on Linux), so two
/// conversions to one `.gltf` never remove each other's buffer. `document` makes the JSON for
/// the buffer's file name. Returns the buffer's path.
pub fn write_gltf(path: &Path, bin: &[u8], document: impl FnOnce(&str) -> Vec<u8>) -> io::Result<PathBuf> {
    let (dir, name) = split(path)?;
    let stem = Path::new(name).file_stem().and_then(|s| s.to_str()).unwrap_or(name);
    let bin_name = format!("{stem}.{:016x}.bin", fnv1a(bin));
    let bin_path = dir.join(&bin_name);
    let _turn = lock_folder(dir)?;
    let old_bins = buffers_named_by(path);
    write_atomic(&bin_path, bin)?;
    if let Err(e) = write_atomic(path, &document(&bin_name)) {
        // The old document still names its old buffer, which is untouched.
        if !old_bins.iter().any(|b| b == &bin_name) {
            let _ = std::fs::remove_file(&bin_path);
        }
        return Err(e);
    }
    for old in old_bins.iter().filter(|b| **b != bin_name) {
        let _ = std::fs::remove_file(dir.join(old));
    }
    Ok(bin_path)
}

/// Holds an exclusive advisory lock on a folder until dropped (Linux; elsewhere, nothing).
fn lock_folder(dir: &Path) -> io::Result<File> {
    let folder = File::open(dir)?;
    #[cfg(target_os = "linux")]
    rustix::fs::flock(&folder, rustix::fs::FlockOperation::LockExclusive)?;
    Ok(folder)
}

/// The `.bin` files beside it that an existing `.gltf` names (plain relative names only: a
/// buffer elsewhere, or a `data:` URI, is never removed).
fn buffers_named_by(gltf: &Path) -> Vec<String> {
    let Ok(text) = std::fs::read(gltf) else { return Vec::new() };
    let Ok(doc) = serde_json::from_slice::<serde_json::Value>(&text) else { return Vec::new() };
    let Some(buffers) = doc["buffers"].as_array() else { return Vec::new() };
    buffers
        .iter()
        .filter_map(|b| b["uri"].as_str())
        .filter(|u| u.ends_with(".bin") && !u.contains(['/', '\\', ':']) && !u.starts_with('.'))
        .map(str::to_string)
        .collect()
}

/// FNV-1a, 64 bits: a stable content name (the same bytes give the same name in every build).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Whether writing to `output` would replace the file at `input`: both name one existing
/// path once symlinks are resolved. A hard link is another name: replacing it by a rename
/// leaves the input whole, so it does not count.
#[must_use]
pub fn same_file(output: &Path, input: &Path) -> bool {
    matches!((std::fs::canonicalize(output), std::fs::canonicalize(input)), (Ok(a), Ok(b)) if a == b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("doodle-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_new_and_replaces_old_with_nothing_left_beside() {
        let d = scratch("replace");
        let p = d.join("out.glb");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(names(&d), ["out.glb"]);
        // The portable path too.
        write_named(&d, "out.glb", &p, b"three").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"three");
        assert_eq!(names(&d), ["out.glb"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_at_the_output_is_replaced_never_followed() {
        let d = scratch("symlink");
        let victim = d.join("victim.json");
        std::fs::write(&victim, b"the input").unwrap();
        let p = d.join("out.glb");
        std::os::unix::fs::symlink(&victim, &p).unwrap();
        write_atomic(&p, b"output").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"the input");
        assert!(!std::fs::symlink_metadata(&p).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(&p).unwrap(), b"output");
    }

    #[test]
    fn temporary_names_are_not_predictable() {
        let d = Path::new("/x");
        assert_ne!(temp_name(d, "a.glb"), temp_name(d, "a.glb"));
    }

    #[test]
    fn temporary_names_carry_their_writer() {
        let t = temp_name(Path::new("/x"), "a.b.glb");
        let name = t.file_name().unwrap().to_str().unwrap();
        assert_eq!(temp_owner(name), Some(std::process::id()));
        assert_eq!(temp_owner(".a.glb.tmp"), None);
        assert_eq!(temp_owner("a.glb"), None);
        assert_eq!(temp_owner(".a.glb.123.nothex!nothex!.tmp"), None);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_dead_writers_temporary_goes_at_the_next_write() {
        let d = scratch("stale");
        // A process id no process has (the kernel's maximum is below 2^22).
        let stale = d.join(".w.glb.4194399.0123456789abcdef.tmp");
        std::fs::write(&stale, b"half").unwrap();
        let other = d.join(".notes.tmp");
        std::fs::write(&other, b"not ours").unwrap();
        write_atomic(&d.join("w.glb"), b"new").unwrap();
        assert!(!stale.exists(), "the dead writer's temporary stays");
        assert!(other.exists(), "a file that is not a temporary of ours went");
    }

    #[test]
    fn a_gltf_pair_replaces_its_old_buffer() {
        let d = scratch("pair");
        let p = d.join("w.gltf");
        let doc = |bin: &str| format!("{{\"buffers\": [{{\"uri\": \"{bin}\"}}]}}").into_bytes();
        let first = write_gltf(&p, b"first buffer", doc).unwrap();
        let second = write_gltf(&p, b"second buffer", doc).unwrap();
        assert_ne!(first, second);
        assert!(!first.exists() && second.exists());
        let want = ["w.gltf".to_string(), second.file_name().unwrap().to_string_lossy().into_owned()];
        let mut want = want.to_vec();
        want.sort();
        assert_eq!(names(&d), want);
        // The same content again keeps its buffer.
        assert_eq!(write_gltf(&p, b"second buffer", doc).unwrap(), second);
        assert!(second.exists());
    }

    #[test]
    fn a_failed_document_write_keeps_the_old_pair() {
        let d = scratch("pairfail");
        let p = d.join("w.gltf");
        let doc = |bin: &str| format!("{{\"buffers\": [{{\"uri\": \"{bin}\"}}]}}").into_bytes();
        let old_bin = write_gltf(&p, b"old buffer", doc).unwrap();
        let old_doc = std::fs::read(&p).unwrap();
        // The document cannot be written (a folder stands at its name, so the rename fails).
        std::fs::remove_file(&p).unwrap();
        std::fs::create_dir(&p).unwrap();
        std::fs::write(p.join("keep"), b"x").unwrap();
        assert!(write_gltf(&p, b"new buffer", doc).is_err());
        assert!(old_bin.exists(), "the old buffer must stay");
        assert_eq!(names(&d).len(), 2, "no new buffer or temporary left: {:?}", names(&d));
        std::fs::remove_dir_all(&p).unwrap();
        std::fs::write(&p, &old_doc).unwrap();
    }

    #[test]
    fn same_file_sees_through_symlinks_not_hard_links() {
        let d = scratch("same");
        let a = d.join("a");
        std::fs::write(&a, b"x").unwrap();
        assert!(same_file(&d.join(".").join("a"), &a));
        assert!(!same_file(&d.join("missing"), &a));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&a, d.join("s")).unwrap();
            assert!(same_file(&d.join("s"), &a));
        }
        // Replacing a hard link keeps the input.
        let h = d.join("h");
        std::fs::hard_link(&a, &h).unwrap();
        assert!(!same_file(&h, &a));
        write_atomic(&h, b"new").unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"x");
    }
}
