//! Import errors: each names the place in the file and what is wrong.

use crate::sketch::{InvalidSketch, InvalidStroke, Source};
use std::path::PathBuf;

/// Why a file could not be read as a sketch.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(#[from] std::io::Error),
    /// The file is over [`crate::Options::max_file_bytes`].
    #[error("the file is {size} bytes, over the limit of {limit} bytes")]
    TooLarge {
        /// File size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The content is none of the accepted formats.
    #[error(
        "{0}; accepted are SVG, W3C InkML, a motion-doodles.strokes JSON log, and a Quick, Draw! raw \
         drawing (.json object or first line of .ndjson)"
    )]
    UnknownFormat(String),
    /// A JSON document that does not follow the format, with the JSON path of the problem.
    #[error("{path}: {message}")]
    Json {
        /// JSON path (`strokes[3].points[17][2]`) or `line L column C` for syntax errors.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// An SVG that cannot be parsed at all.
    #[error("invalid SVG: {0}")]
    Svg(String),
    /// One SVG element is wrong.
    #[error("{element}: {message}")]
    Element {
        /// The element (tag and id, else index).
        element: String,
        /// What is wrong.
        message: String,
    },
    /// One InkML element is wrong (or the document as a whole).
    #[error("{element}: {message}")]
    InkMl {
        /// The element (tag and `xml:id`, else its place), or the document.
        element: String,
        /// What is wrong.
        message: String,
    },
    /// One stroke is invalid.
    #[error("{stroke}: {error}")]
    Stroke {
        /// The stroke.
        stroke: Source,
        /// What is wrong.
        error: InvalidStroke,
    },
    /// A limit on untrusted input was reached.
    #[error("{what}: over the limit of {limit}")]
    Limit {
        /// What was counted, and where.
        what: String,
        /// The limit.
        limit: u64,
    },
    /// Layers are given for some strokes but not all.
    #[error("{0} has no layer, but other strokes do: give every stroke a layer, or none")]
    MixedLayers(Source),
    /// A rule across strokes is broken.
    #[error(transparent)]
    Sketch(#[from] InvalidSketch),
}

impl ImportError {
    /// A short stable code for `--json` error output.
    #[must_use]
    pub fn code(&self) -> &'static str {
        match self {
            ImportError::Io(_) => "io",
            ImportError::TooLarge { .. } => "too_large",
            ImportError::UnknownFormat(_) => "unknown_format",
            ImportError::Json { .. } => "json",
            ImportError::Svg(_) => "svg",
            ImportError::Element { .. } => "svg_element",
            ImportError::InkMl { .. } => "inkml",
            ImportError::Stroke { error: InvalidStroke::OutOfRange { .. }, .. }
            | ImportError::Sketch(
                InvalidSketch::DoodleDuration { .. }
                | InvalidSketch::Stroke { error: InvalidStroke::OutOfRange { .. }, .. },
            )
            | ImportError::Limit { .. } => "limit",
            ImportError::Stroke { .. } | ImportError::Sketch(_) => "invalid_stroke",
            ImportError::MixedLayers(_) => "mixed_layers",
        }
    }
}

/// An [`ImportError`] with the file it happened in.
#[derive(Debug, thiserror::Error)]
#[error("{}: {error}", path.display())]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    #[source]
    pub error: ImportError,
}
