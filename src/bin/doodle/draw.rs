//! `doodle draw`: the drawing page, served on loopback, and the conversion behind its Convert
//! button.
//!
//! A small HTTP/1.1 server over `std::net`, one request per connection: `GET /` is the page,
//! `POST /convert` takes a stroke log (at most the importer's file size limit), converts it as
//! `doodle convert` does and answers with the names of the `.glb`, the preview sheet and the
//! log it wrote into the output folder, or with the error and the strokes it names;
//! `POST /rig` takes the strokes drawn so far and answers with the rig they read as (the
//! report of `doodle rig --json`, with the layers as read and the doodle's guides for this
//! character) or the error naming its strokes, for the page to show at each pen-up;
//! `POST /motion` answers with the doodle drawn so far as the online reader has it, for the
//! page to label while the pen moves; `POST /play` with the motion's frames, the character's
//! own strokes posed in canvas px, for the page to play once the doodle is drawn; `GET /out/NAME` serves the files. It listens on 127.0.0.1 only, answers only peers on
//! loopback whose `Host` (and `Origin`, when sent) is this server, so that a web page elsewhere
//! cannot reach it through the browser, and writes only into its output folder, under names it
//! chooses (`drawing-0001.glb`, …), never over a file that is there.

use crate::out::Failure;
use doodle_import as import;
use motion_doodles::doodle;
use motion_doodles::pipeline::{convert, ConvertOptions};
use motion_doodles::preview::{sheet, PreviewOptions};
use motion_doodles::report::round3;
use motion_doodles::rig;
use motion_doodles::world::World;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The page, also usable opened as a file.
pub const PAGE: &str = include_str!("draw/page.html");

/// Frames a second the page plays the motion at.
const PLAY_FPS: f64 = 30.0;

/// The most frames one answer holds (two minutes at `PLAY_FPS`); a longer clip plays its
/// start.
const MAX_PLAY_FRAMES: usize = 3600;

/// The longest request head (request line and headers), bytes.
const MAX_HEAD: usize = 16 * 1024;

/// Connections handled at once; more wait for the listener.
const MAX_CONNECTIONS: usize = 8;

/// How long a peer may take to send its request, or to read the answer.
const TIMEOUT: Duration = Duration::from_secs(30);

/// The figure the strokes drawn so far read as, for the live answers.
struct Figure {
    sketch: import::Sketch,
    rig: rig::SketchRig,
    character: rig::Character,
    /// The doodle's pen path (empty before one is drawn).
    path: Vec<(glam::DVec2, f64)>,
    /// Where the doodle starts (the hips before one is drawn), canvas x.
    start_x: f64,
    /// The doodle's thresholds for this character and ground.
    params: doodle::Params,
}

/// The server's state: where outputs go and the next number to try.
struct Server {
    port: u16,
    out: PathBuf,
    next: Mutex<u32>,
    limits: import::Options,
}

/// Serves the page until the process is stopped. `ready` gets the URL once the port is bound.
pub fn serve(port: u16, out: &Path, ready: impl FnOnce(&str)) -> std::io::Result<()> {
    std::fs::create_dir_all(out)?;
    let listener = TcpListener::bind(("127.0.0.1", port))?;
    let port = listener.local_addr()?.port();
    let server = Arc::new(Server {
        port,
        out: out.to_path_buf(),
        next: Mutex::new(1),
        limits: import::Options::default(),
    });
    ready(&format!("http://127.0.0.1:{port}/"));
    let busy = Arc::new(AtomicUsize::new(0));
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        while busy.load(Ordering::SeqCst) >= MAX_CONNECTIONS {
            std::thread::sleep(Duration::from_millis(5));
        }
        busy.fetch_add(1, Ordering::SeqCst);
        let (server, busy) = (Arc::clone(&server), Arc::clone(&busy));
        std::thread::spawn(move || {
            let _ = server.handle(stream);
            busy.fetch_sub(1, Ordering::SeqCst);
        });
    }
    Ok(())
}

/// An answer: status, content type, body, and extra headers.
struct Answer {
    status: u16,
    kind: &'static str,
    body: Vec<u8>,
    headers: Vec<(String, String)>,
}

impl Answer {
    fn json(status: u16, doc: &serde_json::Value) -> Self {
        let body = serde_json::to_vec(doc).expect("answers serialize");
        Self { status, kind: "application/json", body, headers: Vec::new() }
    }

    fn error(status: u16, code: &str, message: impl Into<String>) -> Self {
        Self::json(
            status,
            &serde_json::json!({ "error": { "code": code, "message": message.into(), "strokes": [] } }),
        )
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        411 => "Length Required",
        413 => "Content Too Large",
        422 => "Unprocessable Content",
        431 => "Request Header Fields Too Large",
        _ => "Internal Server Error",
    }
}

/// A request's head.
struct Request {
    method: String,
    path: String,
    headers: Vec<(String, String)>,
}

impl Request {
    fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }
}

impl Server {
    fn handle(&self, stream: TcpStream) -> std::io::Result<()> {
        stream.set_read_timeout(Some(TIMEOUT))?;
        stream.set_write_timeout(Some(TIMEOUT))?;
        let loopback = stream.peer_addr().is_ok_and(|a| a.ip().is_loopback());
        let mut reader = BufReader::new(stream.try_clone()?);
        let answer = if loopback {
            match read_head(&mut reader) {
                Ok(request) => self.answer(&request, &mut reader),
                Err(a) => a,
            }
        } else {
            Answer::error(403, "forbidden", "only this machine may use the drawing server")
        };
        write_answer(stream, &answer)
    }

    /// Whether the request comes from this server's own page: its `Host` names this server
    /// (a page elsewhere that has a name resolve to 127.0.0.1 sends its own name), and its
    /// `Origin`, when there is one, is this server.
    fn same_site(&self, request: &Request) -> bool {
        let ours = [format!("127.0.0.1:{}", self.port), format!("localhost:{}", self.port)];
        let host_ok = request.header("host").is_some_and(|h| ours.iter().any(|o| o == h.trim()));
        let origin_ok = request
            .header("origin")
            .is_none_or(|o| ours.iter().any(|ours| o.trim() == format!("http://{ours}")));
        host_ok && origin_ok
    }

    fn answer(&self, request: &Request, body: &mut impl Read) -> Answer {
        if !self.same_site(request) {
            return Answer::error(403, "forbidden", "this server answers only its own page");
        }
        let path = request.path.split('?').next().unwrap_or("");
        match (request.method.as_str(), path) {
            ("GET", "/" | "/index.html") => Answer {
                status: 200,
                kind: "text/html; charset=utf-8",
                body: PAGE.as_bytes().to_vec(),
                headers: vec![("Cache-Control".into(), "no-store".into())],
            },
            ("POST", "/convert") => self.convert(request, body),
            ("POST", "/rig") => self.rig(request, body),
            ("POST", "/motion") => self.motion(request, body),
            ("POST", "/play") => self.play(request, body),
            ("GET", p) if p.starts_with("/out/") => self.file(&p["/out/".len()..]),
            (_, "/" | "/convert" | "/rig" | "/motion" | "/play") => {
                Answer::error(405, "method", "not a method this path takes")
            }
            _ => Answer::error(404, "not_found", "no such page"),
        }
    }

    /// The stroke log of a request, read whole and imported, or the answer that says why not.
    fn sketch_of(
        &self,
        request: &Request,
        body: &mut impl Read,
    ) -> Result<(Vec<u8>, import::Sketch), Answer> {
        let Some(length) = request.header("content-length") else {
            return Err(Answer::error(411, "length", "the request has no Content-Length"));
        };
        let Ok(length) = length.trim().parse::<u64>() else {
            return Err(Answer::error(400, "length", "Content-Length is not a number"));
        };
        if length > self.limits.max_file_bytes {
            return Err(Answer::error(
                413,
                "too_large",
                format!(
                    "the drawing is {length} bytes, over the limit of {} bytes",
                    self.limits.max_file_bytes
                ),
            ));
        }
        let mut bytes = Vec::with_capacity(length as usize);
        if body.take(length).read_to_end(&mut bytes).is_err() || bytes.len() as u64 != length {
            return Err(Answer::error(400, "truncated", "the drawing did not arrive whole"));
        }
        match import::from_bytes(&bytes, &self.limits) {
            Ok(s) => Ok((bytes, s)),
            Err(e) => Err(Answer::error(422, e.code(), format!("the drawing: {e}"))),
        }
    }

    /// The figure the strokes drawn so far read as, and the doodle's thresholds for it; or
    /// the answer that says why not (the rig's error, naming its strokes).
    fn figure_of(&self, request: &Request, body: &mut impl Read) -> Result<Figure, Answer> {
        let (_, sketch) = self.sketch_of(request, body)?;
        let sketch = rig::sorted(sketch);
        let r = rig::infer(&sketch, &rig::RigOptions::default()).map_err(|e| {
            Answer::json(
                422,
                &serde_json::json!({ "error": { "code": "rig", "message": e.to_string(), "strokes": e.strokes() } }),
            )
        })?;
        let character = rig::build(&sketch, &r, &rig::CharacterOptions::default());
        let path = doodle::pen_path(&sketch);
        let world = World::new(&sketch, &r, &path);
        let params = doodle::Thresholds::default().params(character.leg_length, world.ground_y);
        Ok(Figure { sketch, rig: r, character, path, start_x: world.start_x, params })
    }

    /// The rig the strokes drawn so far read as (`doodle rig --json`'s report), or the error
    /// that says what is missing, naming its strokes: what the page shows at each pen-up.
    fn rig(&self, request: &Request, body: &mut impl Read) -> Answer {
        let f = match self.figure_of(request, body) {
            Ok(f) => f,
            Err(a) => return a,
        };
        let report = motion_doodles::report::RigReport::new(&f.rig, &f.character);
        let mut doc = serde_json::to_value(&report).unwrap_or_default();
        // The layers as read (a log without them is sorted from its strokes).
        doc["layers"] = f.sketch.strokes().iter().map(|s| s.layer.as_str()).collect();
        // The doodle's guides for this character: the ground, the walk height (lower arcs are
        // steps, higher ones jumps) and the longest step, in canvas px.
        let p = &f.params;
        doc["guides"] = serde_json::json!({
            "ground_y": round3(p.ground_y),
            "walk_height_y": round3(p.ground_y - p.h_walk),
            "max_step": round3(p.max_step),
            "start_x": round3(f.start_x),
        });
        Answer::json(200, &doc)
    }

    /// The doodle drawn so far, read by the online segmenter as the pen moves: the segments
    /// it has committed, then what the rest reads as were the pen lifted now (`committed` says
    /// how many are final), as `doodle motion --json` reports them.
    fn motion(&self, request: &Request, body: &mut impl Read) -> Answer {
        let f = match self.figure_of(request, body) {
            Ok(f) => f,
            Err(a) => return a,
        };
        let (read, committed) = doodle::read_so_far(&f.path, f.params);
        let mut doc =
            serde_json::to_value(motion_doodles::report::MotionReport::new(&read)).unwrap_or_default();
        doc["committed"] = committed.into();
        Answer::json(200, &doc)
    }

    /// The motion to play on the page: the clip converted as `doodle convert` would, sampled
    /// at [`PLAY_FPS`], each frame the character's strokes posed (bound as in the export) in
    /// canvas px, a tenth of a px; the strokes' look; the segments' times in the clip. Nothing
    /// is written.
    fn play(&self, request: &Request, body: &mut impl Read) -> Answer {
        let sketch = match self.sketch_of(request, body) {
            Ok((_, s)) => s,
            Err(a) => return a,
        };
        let done = match convert(&sketch, &ConvertOptions::default()) {
            Ok(d) => d,
            Err(e) => return failed(&e),
        };
        let Some(clip) = done.clip.as_ref().filter(|c| !c.times.is_empty()) else {
            return Answer::error(422, "no_motion", "there is no motion doodle to play");
        };
        let duration = clip.times[clip.times.len() - 1];
        let tenth = |x: f64| (x * 10.0).round() / 10.0;
        let frames: Vec<Vec<Vec<f64>>> =
            motion_doodles::preview::play_frames(&done, PLAY_FPS, MAX_PLAY_FRAMES)
                .into_iter()
                .map(|f| {
                    f.into_iter()
                        .map(|pts| pts.into_iter().flat_map(|c| [tenth(c.x), tenth(c.y)]).collect())
                        .collect()
                })
                .collect();
        let strokes: Vec<serde_json::Value> = done
            .character
            .strokes
            .iter()
            .map(|s| {
                serde_json::json!({
                    "stroke": s.stroke, "color": s.color.to_string(), "width": s.width,
                    "far": s.side == rig::Side::Far, "closed": s.closed,
                })
            })
            .collect();
        let segments: Vec<serde_json::Value> = clip
            .segments
            .iter()
            .map(|g| serde_json::json!({ "kind": g.kind.as_str(), "start": g.start, "end": g.end }))
            .collect();
        Answer::json(
            200,
            &serde_json::json!({
                "fps": PLAY_FPS, "duration": duration, "ground_y": done.world.ground_y,
                "strokes": strokes, "frames": frames, "segments": segments,
            }),
        )
    }

    fn convert(&self, request: &Request, body: &mut impl Read) -> Answer {
        let (bytes, sketch) = match self.sketch_of(request, body) {
            Ok(x) => x,
            Err(a) => return a,
        };
        let done = match convert(&sketch, &ConvertOptions::default()) {
            Ok(d) => d,
            Err(e) => return failed(&e),
        };
        let glb = doodle_export::to_glb(&done.scene);
        let (pic, _) = sheet(&sketch, &done, &PreviewOptions { width: 1600, every_ms: 250.0, labels: true });
        let Ok(png) = pic.to_png() else {
            return Answer::error(500, "preview", "the preview sheet could not be drawn");
        };
        let name = match self.write_outputs(&bytes, &glb, &png) {
            Ok(n) => n,
            Err(e) => return Answer::error(500, "io", format!("{}: cannot write: {e}", self.out.display())),
        };
        let segments: Vec<&str> = done
            .doodle
            .as_ref()
            .map(|d| d.segments.iter().map(|s| s.kind.as_str()).collect())
            .unwrap_or_default();
        let warnings: Vec<&String> = sketch.warnings().iter().chain(&done.warnings).collect();
        Answer::json(
            200,
            &serde_json::json!({
                "glb": format!("/out/{name}.glb"),
                "preview": format!("/out/{name}.png"),
                "log": format!("/out/{name}.json"),
                "folder": self.out.display().to_string(),
                "segments": segments,
                "warnings": warnings,
            }),
        )
    }

    /// Writes the log, the `.glb` and the sheet under the first free `drawing-NNNN` name.
    fn write_outputs(&self, log: &[u8], glb: &[u8], png: &[u8]) -> std::io::Result<String> {
        let mut next = self.next.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        loop {
            let name = format!("drawing-{:04}", *next);
            *next += 1;
            let taken = ["json", "glb", "png"].iter().any(|e| self.out.join(format!("{name}.{e}")).exists());
            if taken {
                continue;
            }
            doodle_export::write_atomic(&self.out.join(format!("{name}.json")), log)?;
            doodle_export::write_atomic(&self.out.join(format!("{name}.png")), png)?;
            doodle_export::write_atomic(&self.out.join(format!("{name}.glb")), glb)?;
            return Ok(name);
        }
    }

    /// One of the files this server wrote: `drawing-NNNN.{glb,png,json}`, nothing else.
    fn file(&self, name: &str) -> Answer {
        let ours = name.strip_prefix("drawing-").and_then(|r| r.split_once('.')).is_some_and(|(n, ext)| {
            !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()) && ["glb", "png", "json"].contains(&ext)
        });
        if !ours {
            return Answer::error(404, "not_found", "no such output");
        }
        let Ok(body) = std::fs::read(self.out.join(name)) else {
            return Answer::error(404, "not_found", "no such output");
        };
        let kind = match name.rsplit('.').next() {
            Some("glb") => "model/gltf-binary",
            Some("png") => "image/png",
            _ => "application/json",
        };
        let headers = if kind == "model/gltf-binary" {
            vec![("Content-Disposition".into(), format!("attachment; filename=\"{name}\""))]
        } else {
            Vec::new()
        };
        Answer { status: 200, kind, body, headers }
    }
}

/// The strokes (input indices) a conversion error names, for the page to mark.
/// A conversion's error as the page shows it: its message and the strokes it names.
fn failed(e: &motion_doodles::error::Error) -> Answer {
    Answer::json(
        422,
        &serde_json::json!({ "error": { "code": e.code(), "message": e.to_string(), "strokes": named_strokes(e) } }),
    )
}

fn named_strokes(e: &motion_doodles::error::Error) -> Vec<usize> {
    match e {
        motion_doodles::error::Error::Rig(r) => r.strokes(),
        _ => Vec::new(),
    }
}

/// Reads the request line and headers, at most [`MAX_HEAD`] bytes.
fn read_head(reader: &mut impl BufRead) -> Result<Request, Answer> {
    let mut lines = Vec::new();
    let mut total = 0;
    loop {
        let mut line = Vec::new();
        let n = reader
            .take((MAX_HEAD - total + 1) as u64)
            .read_until(b'\n', &mut line)
            .map_err(|_| Answer::error(400, "request", "the request did not arrive"))?;
        total += n;
        if total > MAX_HEAD {
            return Err(Answer::error(431, "request", "the request head is too long"));
        }
        if n == 0 {
            return Err(Answer::error(400, "request", "the request ended early"));
        }
        let text =
            String::from_utf8(line).map_err(|_| Answer::error(400, "request", "the request is not text"))?;
        let text = text.trim_end_matches(['\r', '\n']).to_string();
        if text.is_empty() {
            break;
        }
        lines.push(text);
    }
    let mut first =
        lines.first().map(|l| l.split(' ')).ok_or_else(|| Answer::error(400, "request", "empty"))?;
    let (Some(method), Some(path)) = (first.next(), first.next()) else {
        return Err(Answer::error(400, "request", "not an HTTP request"));
    };
    let headers = lines[1..]
        .iter()
        .filter_map(|l| l.split_once(':').map(|(k, v)| (k.trim().to_string(), v.trim().to_string())))
        .collect();
    Ok(Request { method: method.to_string(), path: path.to_string(), headers })
}

fn write_answer(mut stream: TcpStream, a: &Answer) -> std::io::Result<()> {
    let mut head = format!(
        "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nConnection: close\r\nX-Content-Type-Options: nosniff\r\n",
        a.status,
        reason(a.status),
        a.kind,
        a.body.len()
    );
    for (k, v) in &a.headers {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    head.push_str("\r\n");
    stream.write_all(head.as_bytes())?;
    stream.write_all(&a.body)?;
    stream.flush()
}

/// `doodle draw`: the page saved, or served until Ctrl-C.
pub(super) fn draw_command(
    port: u16,
    out: &std::path::Path,
    save_page: Option<&std::path::Path>,
) -> Result<(), Failure> {
    if let Some(page) = save_page {
        doodle_export::write_atomic(page, PAGE.as_bytes())
            .map_err(|e| Failure::new("io", format!("{}: cannot write: {e}", page.display())))?;
        say!("the drawing page -> {}", page.display());
        return Ok(());
    }
    serve(port, out, |url| {
        say!("doodle draw: open {url} in a browser (Ctrl-C stops); conversions go to {}", out.display());
    })
    .map_err(|e| Failure::new("io", format!("doodle draw: {e}")))
}
