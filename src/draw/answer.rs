//! What the drawing server answers, apart from how the bytes travel: a request's method, path,
//! `Host`, `Origin` and whole body in, an [`Answer`] out. Each answer is plain work on the
//! core's own calls (the rig, the online reader, `pipeline::convert`, the preview's frames),
//! so the page shows what `doodle convert` would make.

use crate::doodle;
use crate::import;
use crate::pipeline::{convert, ConvertOptions};
use crate::preview::{sheet, PreviewOptions};
use crate::report::round3;
use crate::rig;
use crate::world::World;
use std::path::PathBuf;
use std::sync::Mutex;

/// The page, also usable opened as a file.
pub const PAGE: &str = include_str!("page.html");

/// Frames a second the page plays the motion at.
const PLAY_FPS: f64 = 30.0;

/// The most frames one answer holds (two minutes at `PLAY_FPS`); a longer clip plays its
/// start.
const MAX_PLAY_FRAMES: usize = 3600;

/// An answer: status, content type, body, and extra headers.
#[derive(Debug)]
pub struct Answer {
    /// The HTTP status.
    pub status: u16,
    /// The `Content-Type`.
    pub kind: &'static str,
    /// The body.
    pub body: Vec<u8>,
    /// Headers beyond the type and length.
    pub headers: Vec<(&'static str, String)>,
}

impl Answer {
    fn json(status: u16, doc: &serde_json::Value) -> Self {
        let body = serde_json::to_vec(doc).unwrap_or_default();
        Self { status, kind: "application/json", body, headers: Vec::new() }
    }

    /// An error answer: `{"error": {"code", "message", "strokes": []}}`.
    #[must_use]
    pub fn error(status: u16, code: &str, message: impl Into<String>) -> Self {
        Self::json(
            status,
            &serde_json::json!({ "error": { "code": code, "message": message.into(), "strokes": [] } }),
        )
    }
}

/// A request as the answers need it: the head, and the body read whole.
#[derive(Debug, Default)]
pub struct Request<'a> {
    /// `GET`, `POST`, …
    pub method: &'a str,
    /// The path, without the query.
    pub path: &'a str,
    /// The `Host` header.
    pub host: Option<&'a str>,
    /// The `Origin` header.
    pub origin: Option<&'a str>,
    /// The body.
    pub body: &'a [u8],
}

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

/// What the server knows: its port (for the `Host` check), where outputs go, and the next
/// output number to try.
#[derive(Debug)]
pub struct Site {
    port: u16,
    out: PathBuf,
    next: Mutex<u32>,
    limits: import::Options,
}

impl Site {
    /// The site on `port`, writing into `out`.
    #[must_use]
    pub fn new(port: u16, out: PathBuf) -> Self {
        Self { port, out, next: Mutex::new(1), limits: import::Options::default() }
    }

    /// The largest body a request may carry: the importer's file size limit.
    #[must_use]
    pub fn max_body(&self) -> u64 {
        self.limits.max_file_bytes
    }

    /// Whether the request comes from this server's own page: its `Host` names this server
    /// (a page elsewhere that has a name resolve to 127.0.0.1 sends its own name), and its
    /// `Origin`, when there is one, is this server.
    #[must_use]
    pub fn same_site(&self, host: Option<&str>, origin: Option<&str>) -> bool {
        let ours = [format!("127.0.0.1:{}", self.port), format!("localhost:{}", self.port)];
        let host_ok = host.is_some_and(|h| ours.iter().any(|o| o == h.trim()));
        let origin_ok = origin.is_none_or(|o| ours.iter().any(|ours| o.trim() == format!("http://{ours}")));
        host_ok && origin_ok
    }

    /// The answer to a request from this machine.
    #[must_use]
    pub fn answer(&self, request: &Request<'_>) -> Answer {
        if !self.same_site(request.host, request.origin) {
            return Answer::error(403, "forbidden", "this server answers only its own page");
        }
        let body = request.body;
        match (request.method, request.path) {
            ("GET", "/" | "/index.html") => Answer {
                status: 200,
                kind: "text/html; charset=utf-8",
                body: PAGE.as_bytes().to_vec(),
                headers: vec![("cache-control", "no-store".into())],
            },
            ("POST", "/convert") => self.convert(body),
            ("POST", "/rig") => self.rig(body),
            ("POST", "/motion") => self.motion(body),
            ("POST", "/play") => self.play(body),
            ("GET", p) if p.starts_with("/out/") => self.file(&p["/out/".len()..]),
            (_, "/" | "/index.html" | "/convert" | "/rig" | "/motion" | "/play") => {
                Answer::error(405, "method", "not a method this path takes")
            }
            _ => Answer::error(404, "not_found", "no such page"),
        }
    }

    /// The stroke log of a request, imported, or the answer that says why not.
    fn sketch_of(&self, bytes: &[u8]) -> Result<import::Sketch, Answer> {
        if bytes.len() as u64 > self.limits.max_file_bytes {
            return Err(too_large(bytes.len() as u64, self.limits.max_file_bytes));
        }
        import::from_bytes(bytes, &self.limits)
            .map_err(|e| Answer::error(422, e.code(), format!("the drawing: {e}")))
    }

    /// The figure the strokes drawn so far read as, and the doodle's thresholds for it; or
    /// the answer that says why not (the rig's error, naming its strokes).
    fn figure_of(&self, bytes: &[u8]) -> Result<Figure, Answer> {
        let sketch = rig::sorted(self.sketch_of(bytes)?);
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
    fn rig(&self, body: &[u8]) -> Answer {
        let f = match self.figure_of(body) {
            Ok(f) => f,
            Err(a) => return a,
        };
        let report = crate::report::RigReport::new(&f.rig, &f.character);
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
    fn motion(&self, body: &[u8]) -> Answer {
        let f = match self.figure_of(body) {
            Ok(f) => f,
            Err(a) => return a,
        };
        let (read, committed) = doodle::read_so_far(&f.path, f.params, f.sketch.modes());
        let mut doc = serde_json::to_value(crate::report::MotionReport::new(&read)).unwrap_or_default();
        doc["committed"] = committed.into();
        Answer::json(200, &doc)
    }

    /// The motion to play on the page: the clip converted as `doodle convert` would, sampled
    /// at [`PLAY_FPS`], each frame the character's strokes posed (bound as in the export) in
    /// canvas px. Nothing is written. The answer is `application/octet-stream`: a `u32` (little
    /// endian) byte length, that many bytes of JSON (`fps`, `duration` s, `ground_y`, `frames`
    /// (the count), `strokes` (each one's look and `points`, its count of points), `segments`
    /// (their kinds and times in the clip)), zeros to a multiple of 4 bytes, then every
    /// frame's points as `f32` x, y pairs (little endian), frame by frame, stroke by stroke.
    /// Binary, because the walker's frames as JSON were a megabyte to build and parse at each
    /// pen-up.
    fn play(&self, body: &[u8]) -> Answer {
        let sketch = match self.sketch_of(body) {
            Ok(s) => s,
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
        let frames = crate::preview::play_frames(&done, PLAY_FPS, MAX_PLAY_FRAMES);
        let counts: Vec<usize> = frames.first().map(|f| f.iter().map(Vec::len).collect()).unwrap_or_default();
        let strokes: Vec<serde_json::Value> = done
            .character
            .strokes
            .iter()
            .zip(counts.iter().chain(std::iter::repeat(&0)))
            .map(|(s, n)| {
                serde_json::json!({
                    "stroke": s.stroke, "color": s.color.to_string(), "width": s.width,
                    "far": s.side == rig::Side::Far, "closed": s.closed, "points": n,
                })
            })
            .collect();
        let segments: Vec<serde_json::Value> = clip
            .segments
            .iter()
            .map(|g| serde_json::json!({ "kind": g.kind.as_str(), "start": g.start, "end": g.end }))
            .collect();
        let head = serde_json::to_vec(&serde_json::json!({
            "fps": PLAY_FPS, "duration": duration, "ground_y": done.world.ground_y,
            "frames": frames.len(), "strokes": strokes, "segments": segments,
        }))
        .unwrap_or_default();
        let points: usize = counts.iter().sum();
        let mut out = Vec::with_capacity(8 + head.len() + 8 * points * frames.len());
        out.extend_from_slice(&u32::try_from(head.len()).unwrap_or(u32::MAX).to_le_bytes());
        out.extend_from_slice(&head);
        out.resize(out.len().next_multiple_of(4), 0);
        for frame in &frames {
            for (pts, &n) in frame.iter().zip(&counts) {
                // Every frame holds each stroke's points in the same count.
                for p in pts.iter().take(n) {
                    out.extend_from_slice(&(p.x as f32).to_le_bytes());
                    out.extend_from_slice(&(p.y as f32).to_le_bytes());
                }
                for _ in pts.len()..n {
                    out.extend_from_slice(&[0; 8]);
                }
            }
        }
        Answer { status: 200, kind: "application/octet-stream", body: out, headers: Vec::new() }
    }

    fn convert(&self, bytes: &[u8]) -> Answer {
        let sketch = match self.sketch_of(bytes) {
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
        let name = match self.write_outputs(bytes, &glb, &png) {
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
            vec![("content-disposition", format!("attachment; filename=\"{name}\""))]
        } else {
            Vec::new()
        };
        Answer { status: 200, kind, body, headers }
    }
}

/// The answer to a body over the limit.
#[must_use]
pub fn too_large(length: u64, limit: u64) -> Answer {
    Answer::error(413, "too_large", format!("the drawing is {length} bytes, over the limit of {limit} bytes"))
}

/// A conversion's error as the page shows it: its message and the strokes it names.
fn failed(e: &crate::error::Error) -> Answer {
    let strokes = match e {
        crate::error::Error::Rig(r) => r.strokes(),
        _ => Vec::new(),
    };
    Answer::json(
        422,
        &serde_json::json!({ "error": { "code": e.code(), "message": e.to_string(), "strokes": strokes } }),
    )
}
