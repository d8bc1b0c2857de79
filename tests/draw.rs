//! `doodle draw`'s server, over raw HTTP: the page, a conversion and its files, and what it
//! refuses (other sites' pages, oversized drawings, names outside its folder); outputs never
//! go over a file already there. The page itself is driven in Chromium by
//! `tests/validator/draw.mjs`, from `tests/run.sh`.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(out: &Path) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_doodle"))
        .args(["draw", "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let port =
        line.split("http://127.0.0.1:").nth(1).and_then(|r| r.split('/').next()).and_then(|p| p.parse().ok());
    Server { child, port: port.unwrap_or_else(|| panic!("no URL in {line:?}")) }
}

/// Sends raw request bytes; returns the status and the body (as long as its
/// `Content-Length` says: the server keeps the connection open for the next request).
fn send(port: u16, request: &[u8]) -> (u16, Vec<u8>) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(std::time::Duration::from_secs(60))).unwrap();
    s.write_all(request).unwrap();
    answer(&mut BufReader::new(s))
}

/// Reads one answer: its status and body.
fn answer(reader: &mut impl BufRead) -> (u16, Vec<u8>) {
    let mut head = Vec::new();
    while !head.ends_with(b"\r\n\r\n") {
        let mut line = Vec::new();
        if reader.read_until(b'\n', &mut line).unwrap_or(0) == 0 {
            panic!("the answer ended in its head: {:?}", String::from_utf8_lossy(&head));
        }
        head.extend(line);
    }
    let head = String::from_utf8_lossy(&head).into_owned();
    let status = head[9..12].parse().unwrap();
    let length: usize = head
        .lines()
        .find_map(|l| {
            l.to_ascii_lowercase().strip_prefix("content-length:").map(|v| v.trim().parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no length in {head}"));
    let mut body = vec![0; length];
    reader.read_exact(&mut body).unwrap();
    (status, body)
}

fn post(port: u16, host: &str, extra: &str, body: &[u8]) -> (u16, serde_json::Value) {
    post_to(port, "/convert", host, extra, body)
}

fn post_to(port: u16, path: &str, host: &str, extra: &str, body: &[u8]) -> (u16, serde_json::Value) {
    let mut req = format!(
        "POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\n{extra}Content-Length: {}\r\n\r\n",
        body.len()
    )
    .into_bytes();
    req.extend_from_slice(body);
    let (status, body) = send(port, &req);
    (status, serde_json::from_slice(&body).unwrap_or(serde_json::Value::Null))
}

fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("doodle-draw-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// At each pen-up the page asks `/rig` what the strokes so far read as: the walker's skeleton
/// is read whole once its seven links are drawn; before that the answer says what is missing,
/// naming the strokes, or reads what there is. While the doodle is drawn, `/motion` reads what
/// there is of it. Nothing is written.
#[test]
fn the_rig_of_the_strokes_so_far_is_read_at_each_pen_up() {
    let out = folder("rig");
    let server = start(&out);
    let port = server.port;
    let host = format!("127.0.0.1:{port}");
    let walker: serde_json::Value = serde_json::from_slice(
        &std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json")).unwrap(),
    )
    .unwrap();
    let strokes = walker["strokes"].as_array().unwrap();
    let skeleton = strokes.iter().filter(|s| s["layer"] == "skeleton").count();
    for n in 1..=skeleton {
        let mut doc = walker.clone();
        doc["strokes"] = serde_json::Value::Array(strokes[..n].to_vec());
        let (status, r) = post_to(
            port,
            "/rig",
            &host,
            &format!("Origin: http://{host}\r\n"),
            &serde_json::to_vec(&doc).unwrap(),
        );
        if n < skeleton {
            // Some links drawn: what is missing, naming the strokes, or a first reading of them.
            if status == 422 {
                let msg = r["error"]["message"].as_str().unwrap();
                assert!(
                    msg.contains("stroke") && !r["error"]["strokes"].as_array().unwrap().is_empty(),
                    "{msg}"
                );
            } else {
                assert_eq!(status, 200, "{n} strokes: {r}");
            }
            if n == 1 {
                assert_eq!(status, 422, "one stroke is no figure: {r}");
            }
        } else {
            assert_eq!(status, 200, "{r}");
            let labels: Vec<&str> =
                r["links"].as_array().unwrap().iter().map(|l| l["label"].as_str().unwrap()).collect();
            for want in ["head", "torso", "upper_arm", "lower_arm", "upper_leg", "lower_leg", "foot"] {
                assert!(labels.contains(&want), "{labels:?}");
            }
            assert!(r["joints"]["hip"].is_array() && r["facing"].is_string(), "{r}");
            assert_eq!(r["layers"].as_array().unwrap().len(), n);
            // The guides: the walk height over the ground, the longest step a leg's length.
            let g = &r["guides"];
            let (ground, walk, step) = (
                g["ground_y"].as_f64().unwrap(),
                g["walk_height_y"].as_f64().unwrap(),
                g["max_step"].as_f64().unwrap(),
            );
            assert!(walk < ground && step > ground - walk, "{g}");
        }
    }
    // The doodle while it is drawn: half its points, then all of them.
    let motion = strokes.iter().position(|s| s["layer"] == "motion").unwrap();
    let mut read = Vec::new();
    for share in [2, 1] {
        let mut doc = walker.clone();
        let pts = strokes[motion]["points"].as_array().unwrap();
        doc["strokes"][motion]["points"] = serde_json::Value::Array(pts[..pts.len() / share].to_vec());
        let (status, m) = post_to(port, "/motion", &host, "", &serde_json::to_vec(&doc).unwrap());
        assert_eq!(status, 200, "{m}");
        let (n, committed) =
            (m["segments"].as_array().unwrap().len(), m["committed"].as_u64().unwrap() as usize);
        assert!(
            committed <= n && m["walk_height_y"].as_f64().unwrap() < m["ground_y"].as_f64().unwrap(),
            "{m}"
        );
        read.push((n, committed));
    }
    // Half the doodle has some of its segments, the first committed; the whole has all eight.
    assert!(read[0].0 >= 2 && read[0].1 >= 1 && read[0].0 < read[1].0 && read[1].0 == 8, "{read:?}");
    // The motion to play: every frame the character's strokes, in canvas px, as the library
    // poses them: a JSON head, then the frames' points as f32 pairs.
    let body = serde_json::to_vec(&walker).unwrap();
    let mut req =
        format!("POST /play HTTP/1.1\r\nHost: {host}\r\nContent-Length: {}\r\n\r\n", body.len()).into_bytes();
    req.extend_from_slice(&body);
    let (status, bin) = send(port, &req);
    assert_eq!(status, 200);
    let n = u32::from_le_bytes(bin[..4].try_into().unwrap()) as usize;
    let play: serde_json::Value = serde_json::from_slice(&bin[4..4 + n]).unwrap();
    let coords: Vec<f32> = bin[(4 + n).next_multiple_of(4)..]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let looks = play["strokes"].as_array().unwrap();
    let counts: Vec<usize> = looks.iter().map(|l| l["points"].as_u64().unwrap() as usize).collect();
    let per: usize = 2 * counts.iter().sum::<usize>();
    let count = play["frames"].as_u64().unwrap() as usize;
    let duration = play["duration"].as_f64().unwrap();
    assert_eq!(count, (duration * play["fps"].as_f64().unwrap()).floor() as usize + 1);
    assert_eq!(coords.len(), count * per, "every frame holds every stroke's points");
    assert_eq!(play["segments"].as_array().unwrap().len(), 8);
    let sketch = motion_doodles::import::from_bytes(&body, &Default::default()).unwrap();
    let done = motion_doodles::pipeline::convert(&sketch, &Default::default()).unwrap();
    let want = motion_doodles::preview::play_frames(&done, 30.0, 3600);
    assert_eq!(want.len(), count);
    for k in [0, count / 2, count - 1] {
        let flat: Vec<f32> = want[k].iter().flatten().flat_map(|p| [p.x as f32, p.y as f32]).collect();
        assert_eq!(&coords[k * per..(k + 1) * per], &flat[..], "frame {k}");
    }
    // The figure moves: its first stroke's first point, at the start and at the end.
    let x = |k: usize| coords[k * per];
    assert!((x(0) - x(count - 1)).abs() > 100.0, "{} {}", x(0), x(count - 1));
    let mut still = walker.clone();
    still["strokes"] =
        serde_json::Value::Array(strokes.iter().filter(|s| s["layer"] != "motion").cloned().collect());
    let (status, e) = post_to(port, "/play", &host, "", &serde_json::to_vec(&still).unwrap());
    assert_eq!((status, e["error"]["code"].as_str()), (422, Some("no_motion")), "{e}");
    assert_eq!(
        std::fs::read_dir(&out).unwrap().count(),
        0,
        "the rig, the reading and the playback write nothing"
    );
    // The same checks as every request.
    let (status, _) = post_to(port, "/rig", &host, "Origin: http://evil.example\r\n", b"{}");
    assert_eq!(status, 403);
    let (status, _) = send(port, format!("GET /rig HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes());
    assert_eq!(status, 405);
}

#[test]
fn the_server_converts_its_pages_drawings_and_refuses_the_rest() {
    let out = folder("serve");
    // A file already there keeps its name and bytes.
    std::fs::write(out.join("drawing-0002.glb"), b"mine").unwrap();
    let server = start(&out);
    let port = server.port;
    let host = format!("127.0.0.1:{port}");
    let (status, page) = send(port, format!("GET / HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes());
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<canvas id=\"canvas\""));

    let walker =
        std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json")).unwrap();
    let (status, a) = post(port, &host, &format!("Origin: http://{host}\r\n"), &walker);
    assert_eq!(status, 200, "{a}");
    assert_eq!(a["glb"], "/out/drawing-0001.glb");
    assert_eq!(a["segments"].as_array().unwrap().len(), 8);
    let (status, b) = post(port, &format!("localhost:{port}"), "", &walker);
    assert_eq!((status, &b["glb"]), (200, &serde_json::json!("/out/drawing-0003.glb")), "{b}");
    assert_eq!(std::fs::read(out.join("drawing-0002.glb")).unwrap(), b"mine");
    for name in ["drawing-0001.glb", "drawing-0001.png", "drawing-0001.json", "drawing-0003.glb"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let (status, glb) =
        send(port, format!("GET /out/drawing-0001.glb HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes());
    assert_eq!((status, &glb[..4]), (200, &b"glTF"[..]));
    assert_eq!(glb, std::fs::read(out.join("drawing-0001.glb")).unwrap());

    // A rig error names its strokes.
    let mut doc: serde_json::Value = serde_json::from_slice(&walker).unwrap();
    doc["strokes"].as_array_mut().unwrap().remove(3);
    let (status, e) = post(port, &host, "", &serde_json::to_vec(&doc).unwrap());
    assert_eq!(status, 422);
    assert!(e["error"]["message"].as_str().unwrap().contains("the skeleton is not a stick figure"), "{e}");
    assert!(!e["error"]["strokes"].as_array().unwrap().is_empty(), "{e}");
    let (status, e) = post(port, &host, "", b"{\"format\": \"motion-doodles.strokes\", \"version\": 1}");
    assert_eq!(status, 422);
    assert!(e["error"]["message"].as_str().unwrap().starts_with("the drawing: strokes: missing"), "{e}");

    // Other sites, through the browser: a name that resolves here, or another origin.
    let (status, _) = post(port, &format!("evil.example:{port}"), "", &walker);
    assert_eq!(status, 403);
    let (status, _) = post(port, &host, "Origin: http://evil.example\r\n", &walker);
    assert_eq!(status, 403);
    let (status, _) = post(port, &host, "Origin: null\r\n", &walker);
    assert_eq!(status, 403);
    // Sizes past the importer's limit, refused before the body is read.
    let req = format!("POST /convert HTTP/1.1\r\nHost: {host}\r\nContent-Length: 99999999999\r\n\r\n");
    assert_eq!(send(port, req.as_bytes()).0, 413);
    let long = format!("GET / HTTP/1.1\r\nHost: {host}\r\nX-Long: {}\r\n\r\n", "a".repeat(20_000));
    assert_eq!(send(port, long.as_bytes()).0, 431);
    // Nothing but its own outputs.
    for path in [
        "/out/../Cargo.toml",
        "/out/drawing-0001.glb/../../x",
        "/out/notes.txt",
        "/out/drawing-.glb",
        "/etc/passwd",
    ] {
        let (status, _) = send(port, format!("GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes());
        assert_eq!(status, 404, "{path}");
    }
    let mut listed: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    listed.sort();
    assert_eq!(
        listed,
        [
            "drawing-0001.glb",
            "drawing-0001.json",
            "drawing-0001.png",
            "drawing-0002.glb",
            "drawing-0003.glb",
            "drawing-0003.json",
            "drawing-0003.png"
        ]
    );
    drop(server);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_page_saves_as_a_file() {
    let out = folder("page");
    let page = out.join("draw.html");
    let status = Command::new(env!("CARGO_BIN_EXE_doodle"))
        .args(["draw", "--save-page", page.to_str().unwrap()])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("motion-doodles.strokes"));
    let _ = std::fs::remove_dir_all(&out);
}

/// No peer holds the page back: with many idle connections open, one sending its head a byte
/// a second and one sending its body a byte a second, the page still loads at once, and a
/// conversion on another connection does not hold up the rig; a kept-alive connection takes
/// a second request; the idle and trickling ones are closed by the head deadline (10 s).
#[test]
fn idle_and_trickling_peers_do_not_hold_the_page_back() {
    use std::time::{Duration, Instant};
    let out = folder("idle");
    let server = start(&out);
    let port = server.port;
    let host = format!("127.0.0.1:{port}");
    let idle: Vec<TcpStream> = (0..40).map(|_| TcpStream::connect(("127.0.0.1", port)).unwrap()).collect();
    let trickle = |prefix: String| {
        std::thread::spawn(move || {
            let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
            s.write_all(prefix.as_bytes()).unwrap();
            let begun = Instant::now();
            // Until the server closes it (a write fails) or a minute passes.
            while begun.elapsed() < Duration::from_secs(60) {
                if s.write_all(b"x").and_then(|()| s.flush()).is_err() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(500));
                let mut byte = [0; 1];
                s.set_read_timeout(Some(Duration::from_millis(10))).unwrap();
                if s.read(&mut byte).is_ok() {
                    break;
                }
            }
            begun.elapsed()
        })
    };
    let head = trickle(format!("GET / HTTP/1.1\r\nHost: {host}\r\nX-Slow: "));
    let body = trickle(format!("POST /rig HTTP/1.1\r\nHost: {host}\r\nContent-Length: 5000\r\n\r\n"));
    std::thread::sleep(Duration::from_millis(300));
    let begun = Instant::now();
    let (status, page) = send(port, format!("GET / HTTP/1.1\r\nHost: {host}\r\n\r\n").as_bytes());
    assert_eq!(status, 200);
    assert!(String::from_utf8_lossy(&page).contains("<canvas id=\"canvas\""));
    assert!(begun.elapsed() < Duration::from_secs(2), "the page took {:?}", begun.elapsed());

    // Two requests on one kept-alive connection.
    let walker =
        std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/walker.json")).unwrap();
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    let mut reader = BufReader::new(s.try_clone().unwrap());
    for _ in 0..2 {
        let req = format!("POST /rig HTTP/1.1\r\nHost: {host}\r\nContent-Length: {}\r\n\r\n", walker.len());
        s.write_all(req.as_bytes()).unwrap();
        s.write_all(&walker).unwrap();
        let (status, body) = answer(&mut reader);
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
    }

    // Conversions at once do not wait on each other's reading: the rig answers while four
    // conversions are under way.
    let converting: Vec<_> = (0..4)
        .map(|_| {
            let (walker, host) = (walker.clone(), host.clone());
            std::thread::spawn(move || post(port, &host, "", &walker).0)
        })
        .collect();
    let begun = Instant::now();
    assert_eq!(post_to(port, "/rig", &host, "", &walker).0, 200);
    let rig_took = begun.elapsed();
    for c in converting {
        assert_eq!(c.join().unwrap(), 200);
    }
    assert!(rig_took < Duration::from_secs(5), "the rig took {rig_took:?}");

    // The slow senders are cut off by the head deadline (the body's own deadline is longer:
    // it gets its answer, 408, when that passes).
    let head_took = head.join().unwrap();
    assert!(head_took >= Duration::from_secs(9) && head_took < Duration::from_secs(20), "{head_took:?}");
    let body_took = body.join().unwrap();
    assert!(body_took >= Duration::from_secs(25) && body_took < Duration::from_secs(45), "{body_took:?}");
    // The idle ones are closed too.
    for mut c in idle {
        c.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut byte = [0; 1];
        assert!(matches!(c.read(&mut byte), Ok(0)), "an idle connection is still open");
    }
    drop(server);
    let _ = std::fs::remove_dir_all(&out);
}
