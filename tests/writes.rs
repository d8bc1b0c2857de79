//! Writes that cannot lose data, through the real binary: killed mid-write, a symlink at the
//! output, an input among the preview frames, concurrent writers of one `.gltf`, and two
//! inputs to one output. (A full disk is tested by `tests/run.sh` on a small tmpfs.)

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Duration;

fn doodle(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_doodle")).args(args).output().expect("the binary runs")
}

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("doodle-writes-{}-{name}", std::process::id()));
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

fn check_ok(file: &Path) {
    let out = doodle(&["check", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}: {}", file.display(), String::from_utf8_lossy(&out.stdout));
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn kill_9_mid_write_leaves_old_or_new_files_and_the_next_run_no_temporaries() {
    let d = scratch("kill");
    let inputs = d.join("in");
    std::fs::create_dir_all(&inputs).unwrap();
    let mut args = vec!["convert".to_string()];
    for k in 0..24 {
        let p = inputs.join(format!("w{k:02}.json"));
        std::fs::copy(example(if k % 2 == 0 { "walker.json" } else { "leaper.json" }), &p).unwrap();
        args.push(p.to_string_lossy().into_owned());
    }
    let out = d.join("out");
    args.extend(["-o".into(), out.to_string_lossy().into_owned()]);
    for (round, ms) in [3u64, 8, 15, 25, 40, 60, 90, 130].into_iter().enumerate() {
        let mut child = Command::new(env!("CARGO_BIN_EXE_doodle"))
            .args(&args)
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        let pid = child.id();
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        if !out.exists() {
            continue;
        }
        for name in names(&out) {
            // Killed between naming a replacement and renaming it in, the child leaves that
            // one name (the next write into the folder removes it); nothing else.
            if name.starts_with('.') {
                assert!(
                    name.ends_with(".tmp") && name.contains(&format!(".{pid}.")),
                    "round {round}: a file not the killed writer's temporary: {name}"
                );
                continue;
            }
            check_ok(&out.join(&name));
        }
    }
    // A whole run afterwards leaves every output whole and no temporary behind.
    let status = Command::new(env!("CARGO_BIN_EXE_doodle"))
        .args(&args)
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let left = names(&out);
    assert!(left.iter().all(|n| !n.starts_with('.')), "temporaries left after a whole run: {left:?}");
    assert_eq!(left.len(), 24);
    for name in left {
        check_ok(&out.join(&name));
    }
}

#[cfg(unix)]
#[test]
fn a_symlink_at_the_output_is_replaced_and_its_target_kept() {
    let d = scratch("symlink");
    let victim = d.join("victim.json");
    std::fs::copy(example("walker.json"), &victim).unwrap();
    let before = std::fs::read(&victim).unwrap();
    let link = d.join("out.glb");
    std::os::unix::fs::symlink(&victim, &link).unwrap();
    // The symlink names the input itself: refused.
    let out = doodle(&["convert", s(&victim), "-o", s(&link)]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("would overwrite the input"));
    // It names another file: the link is replaced, the file it named is untouched.
    let out = doodle(&["convert", s(&example("leaper.json")), "-o", s(&link)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read(&victim).unwrap(), before);
    assert!(!std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    check_ok(&link);
}

#[test]
fn a_hard_link_to_the_input_is_replaced_not_written_through() {
    let d = scratch("hardlink");
    let input = d.join("w.json");
    std::fs::copy(example("walker.json"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let link = d.join("w.glb");
    std::fs::hard_link(&input, &link).unwrap();
    let out = doodle(&["convert", s(&input), "-o", s(&link)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read(&input).unwrap(), before);
    check_ok(&link);
}

#[test]
fn preview_frames_never_overwrite_an_input() {
    let d = scratch("frames");
    let input = d.join("frame_0001.png");
    std::fs::copy(example("walker.json"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let sheet = d.join("sheet.png");
    let out = doodle(&["preview", s(&input), "-o", s(&sheet), "--frames", s(&d), "--width", "200"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("would overwrite the input") && err.lines().count() == 1, "{err}");
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn two_inputs_to_one_output_are_refused_before_anything_is_written() {
    let d = scratch("collide");
    for sub in ["a", "b"] {
        std::fs::create_dir_all(d.join(sub)).unwrap();
        std::fs::copy(example("walker.json"), d.join(sub).join("walker.json")).unwrap();
    }
    let out = d.join("out");
    let o = doodle(&["convert", s(&d.join("a/walker.json")), s(&d.join("b/walker.json")), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("would both be written to"), "{err}");
    assert!(names(&out).is_empty(), "{:?}", names(&out));
}

#[test]
fn concurrent_writers_of_one_gltf_leave_one_whole_pair() {
    let d = scratch("concurrent");
    let target = d.join("w.gltf");
    for round in 0..6 {
        let kids: Vec<_> = ["walker.json", "leaper.json", "stomper.json"]
            .iter()
            .map(|n| {
                Command::new(env!("CARGO_BIN_EXE_doodle"))
                    .args(["convert", s(&example(n)), "-o", s(&target)])
                    .stdout(std::process::Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut k in kids {
            assert!(k.wait().unwrap().success());
        }
        let all = names(&d);
        let bins: Vec<&String> = all.iter().filter(|n| n.ends_with(".bin")).collect();
        assert_eq!(all.len(), 2, "round {round}: {all:?}");
        assert_eq!(bins.len(), 1, "round {round}: {all:?}");
        let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&target).unwrap()).unwrap();
        assert_eq!(doc["buffers"][0]["uri"].as_str(), Some(bins[0].as_str()), "round {round}");
        check_ok(&target);
    }
}
