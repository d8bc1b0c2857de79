//! Preview pictures: a small vector model of labelled marks, written as SVG and rendered to
//! PNG with resvg. The core fills it from the very rig and clip that `convert` exports.

use crate::Error;
use std::fmt::Write as _;
use std::sync::{Arc, OnceLock};

/// One mark.
#[derive(Clone, Debug, PartialEq)]
pub enum Mark {
    /// An open or closed polyline.
    Line {
        /// Points, picture px (y down).
        points: Vec<[f32; 2]>,
        /// CSS colour.
        color: String,
        /// Width, px.
        width: f32,
        /// Closed.
        closed: bool,
        /// Dashed.
        dashed: bool,
    },
    /// A filled dot.
    Dot {
        /// Centre.
        at: [f32; 2],
        /// Radius.
        r: f32,
        /// CSS colour.
        color: String,
    },
    /// A text label.
    Text {
        /// Baseline start.
        at: [f32; 2],
        /// The text.
        text: String,
        /// Size, px.
        size: f32,
        /// CSS colour.
        color: String,
    },
}

/// A picture: a size, a background, marks in drawing order.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Width, px.
    pub width: u32,
    /// Height, px.
    pub height: u32,
    /// CSS background colour.
    pub background: String,
    /// The marks.
    pub marks: Vec<Mark>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

impl Picture {
    /// A blank picture.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height, background: "#ffffff".into(), marks: Vec::new() }
    }

    /// The SVG document.
    #[must_use]
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\
             <rect width=\"{w}\" height=\"{h}\" fill=\"{b}\"/>",
            w = self.width,
            h = self.height,
            b = self.background
        );
        for m in &self.marks {
            match m {
                Mark::Line { points, color, width, closed, dashed } => {
                    if points.is_empty() {
                        continue;
                    }
                    let pts: Vec<String> =
                        points.iter().map(|p| format!("{:.2},{:.2}", p[0], p[1])).collect();
                    let tag = if *closed { "polygon" } else { "polyline" };
                    let dash = if *dashed { " stroke-dasharray=\"6 4\"" } else { "" };
                    let _ = write!(
                        s,
                        "<{tag} points=\"{}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"{width}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"{dash}/>",
                        pts.join(" ")
                    );
                }
                Mark::Dot { at, r, color } => {
                    let _ = write!(
                        s,
                        "<circle cx=\"{:.2}\" cy=\"{:.2}\" r=\"{r}\" fill=\"{color}\"/>",
                        at[0], at[1]
                    );
                }
                Mark::Text { at, text, size, color } => {
                    let _ = write!(
                        s,
                        "<text x=\"{:.2}\" y=\"{:.2}\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"{size}\" fill=\"{color}\">{}</text>",
                        at[0],
                        at[1],
                        esc(text)
                    );
                }
            }
        }
        s.push_str("</svg>");
        s
    }

    /// Renders to PNG bytes. Labels need a system font; without one they are left out.
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        let svg = self.to_svg();
        let opts = usvg::Options { fontdb: fonts(), ..usvg::Options::default() };
        let tree = usvg::Tree::from_str(&svg, &opts).map_err(|e| Error::Picture(e.to_string()))?;
        let mut pixmap = resvg::tiny_skia::Pixmap::new(self.width, self.height).ok_or(Error::NoPixels)?;
        resvg::render(&tree, resvg::tiny_skia::Transform::identity(), &mut pixmap.as_mut());
        pixmap.encode_png().map_err(|e| Error::Picture(e.to_string()))
    }
}

/// The system fonts, loaded once per process.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static DB: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        Arc::new(db)
    })
    .clone()
}

/// Decodes PNG bytes to (width, height, RGBA pixels), for tests and golden comparisons.
pub fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), Error> {
    let p = resvg::tiny_skia::Pixmap::decode_png(bytes).map_err(|e| Error::Picture(e.to_string()))?;
    Ok((p.width(), p.height(), p.data().to_vec()))
}

/// Encodes RGBA pixels as PNG (for diff images).
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, Error> {
    let mut p = resvg::tiny_skia::Pixmap::new(width, height).ok_or(Error::NoPixels)?;
    if rgba.len() != p.data().len() {
        return Err(Error::Picture(format!("{} bytes of pixels for {width} x {height}", rgba.len())));
    }
    p.data_mut().copy_from_slice(rgba);
    p.encode_png().map_err(|e| Error::Picture(e.to_string()))
}
