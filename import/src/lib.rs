//! `doodle-import`: untrusted sketch files in, a validated [`Sketch`] out.
//!
//! Reads the input formats of `docs/formats.md` — SVG (through usvg, with the `data-*` timing
//! attributes), the `motion-doodles.strokes` JSON log, Quick, Draw! raw drawings and W3C
//! InkML —
//! choosing by content, not by file name. Every limit on untrusted input is in [`Options`];
//! nothing here panics on bad bytes, and no file other than the input is ever read.
//!
//! Conventions: canvas px with y down, times in ms, as in the input.

mod budget;
mod error;
mod inkml;
mod jpath;
mod json;
mod layers;
mod options;
mod sketch;
mod svg;
mod timing;

pub use budget::Budget;
pub use error::{FileError, ImportError};
pub use layers::{order_rule, SKELETON_STROKES};
pub use options::Options;
pub use sketch::{
    ArcMode, Color, Format, InvalidSketch, InvalidStroke, Layer, LayerSource, ModeKey, Point, Sketch, Source,
    Stroke, StrokeStyle, Timing, MAX_COORDINATE_PX, MAX_DOODLE_MS, MAX_MODE_KEYS, MAX_SHAPE_LENGTH,
    MAX_TIME_MS,
};

use std::io::Read;
use std::path::Path;

/// Reads a sketch from bytes, choosing the format by content.
pub fn from_bytes(bytes: &[u8], opts: &Options) -> Result<Sketch, ImportError> {
    check_size(bytes, opts)?;
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = body.iter().position(|b| !b.is_ascii_whitespace());
    match start.map(|i| body[i]) {
        Some(b'<') if xml_root_is(&body[start.unwrap_or(0)..], "ink") => inkml::parse(body, opts),
        Some(b'<') => svg::parse(body, opts),
        Some(b'{') => json::parse(body, opts),
        Some(_) if body.starts_with(&[0x1f, 0x8b]) => {
            Err(ImportError::UnknownFormat("a gzip file (compressed SVG is not read)".into()))
        }
        Some(_) => Err(ImportError::UnknownFormat("the content is neither XML nor a JSON object".into())),
        None => Err(ImportError::UnknownFormat("the file is empty".into())),
    }
}

/// Reads bytes as InkML, whatever they look like (for fuzzing and callers that know the format).
pub fn inkml_from_bytes(bytes: &[u8], opts: &Options) -> Result<Sketch, ImportError> {
    check_size(bytes, opts)?;
    inkml::parse(bytes, opts)
}

/// Whether the first element of an XML text (after its declaration, comments, processing
/// instructions and doctype) has the local name `name`, in any namespace prefix.
fn xml_root_is(text: &[u8], name: &str) -> bool {
    let mut rest = text;
    loop {
        let Some(lt) = rest.iter().position(|&b| b == b'<') else { return false };
        rest = &rest[lt..];
        let skip_to = |end: &[u8]| rest.windows(end.len()).position(|w| w == end).map(|i| i + end.len());
        let next = if rest.starts_with(b"<?") {
            skip_to(b"?>")
        } else if rest.starts_with(b"<!--") {
            skip_to(b"-->")
        } else if rest.starts_with(b"<!") {
            // A doctype, with an internal subset or not.
            match rest.iter().position(|&b| b == b'[' || b == b'>') {
                Some(i) if rest[i] == b'[' => skip_to(b"]>").or_else(|| skip_to(b"] >")),
                Some(i) => Some(i + 1),
                None => None,
            }
        } else {
            let tag: Vec<u8> = rest[1..]
                .iter()
                .copied()
                .take_while(|b| !b.is_ascii_whitespace() && *b != b'>' && *b != b'/')
                .collect();
            let local = tag.rsplit(|&b| b == b':').next().unwrap_or(&[]);
            return local == name.as_bytes();
        };
        let Some(n) = next else { return false };
        rest = &rest[n..];
    }
}

/// Reads bytes as SVG, whatever they look like (for fuzzing and callers that know the format).
pub fn svg_from_bytes(bytes: &[u8], opts: &Options) -> Result<Sketch, ImportError> {
    check_size(bytes, opts)?;
    svg::parse(bytes, opts)
}

/// Reads bytes as a JSON stroke log or Quick, Draw! drawing, whatever they look like.
pub fn json_from_bytes(bytes: &[u8], opts: &Options) -> Result<Sketch, ImportError> {
    check_size(bytes, opts)?;
    json::parse(bytes, opts)
}

fn check_size(bytes: &[u8], opts: &Options) -> Result<(), ImportError> {
    if bytes.len() as u64 > opts.max_file_bytes {
        return Err(ImportError::TooLarge { size: bytes.len() as u64, limit: opts.max_file_bytes });
    }
    Ok(())
}

/// Reads a sketch file, refusing files over the size limit before reading them.
pub fn from_file(path: &Path, opts: &Options) -> Result<Sketch, FileError> {
    let wrap = |error| FileError { path: path.to_path_buf(), error };
    let bytes = read_limited(path, opts.max_file_bytes).map_err(wrap)?;
    from_bytes(&bytes, opts).map_err(wrap)
}

fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ImportError> {
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if meta.is_dir() {
        return Err(ImportError::Io(std::io::Error::other("it is a directory")));
    }
    if meta.len() > limit {
        return Err(ImportError::TooLarge { size: meta.len(), limit });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // `take` guards against a file that grows while it is read.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ImportError::TooLarge { size: bytes.len() as u64, limit });
    }
    Ok(bytes)
}
