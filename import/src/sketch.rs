//! The validated sketch model: what every importer produces and everything downstream trusts.

use glam::DVec2;
use std::fmt;

/// The largest coordinate, in absolute value, of any point, canvas size or ground line: 10⁶ px,
/// thirty times a 32,768 px canvas. Every stage after import computes in px and px², so this
/// keeps their sums and products far from overflow.
pub const MAX_COORDINATE_PX: f64 = 1e6;

/// The largest time, in absolute value: 10¹³ ms (over 300 years), so that epoch-millisecond
/// clocks work while a millisecond still has room in an `f64`.
pub const MAX_TIME_MS: f64 = 1e13;

/// The longest motion doodle, first point to last, pauses included: 10 minutes.
pub const MAX_DOODLE_MS: f64 = 600_000.0;

/// The largest length an SVG shape may be built from, in its own units: an arc's radius (once
/// scaled up to reach its end), a `rect`'s, `circle`'s or `ellipse`'s sizes: a thousand times
/// the largest coordinate. The cubics of an arc grow with the sixth root of its radius, and
/// building them costs their square; at 10⁹ a whole circle is 48 cubics.
pub const MAX_SHAPE_LENGTH: f64 = 1e9;

/// One sampled pen position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Position in canvas px (x right, y down).
    pub pos: DVec2,
    /// Time in ms.
    pub t: f64,
    /// Pen pressure in 0..=1, when the input recorded it.
    pub pressure: Option<f32>,
}

impl Point {
    /// A point without pressure.
    #[must_use]
    pub fn new(x: f64, y: f64, t: f64) -> Self {
        Self { pos: DVec2::new(x, y), t, pressure: None }
    }
}

/// The layer a stroke belongs to (`docs/formats.md` §1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Layer {
    /// One of the seven links of the character.
    Skeleton,
    /// A decoration bound to the character.
    Annotation,
    /// Bound to the world, drawn in front of the character.
    Foreground,
    /// Bound to the world, drawn behind the character.
    Background,
    /// A world prop where a landing foot splashes.
    Water,
    /// The motion doodle.
    Motion,
}

impl Layer {
    /// Every layer, in the order of the contract.
    pub const ALL: [Layer; 6] = [
        Layer::Skeleton,
        Layer::Annotation,
        Layer::Foreground,
        Layer::Background,
        Layer::Water,
        Layer::Motion,
    ];

    /// The contract's name of the layer.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Layer::Skeleton => "skeleton",
            Layer::Annotation => "annotation",
            Layer::Foreground => "foreground",
            Layer::Background => "background",
            Layer::Water => "water",
            Layer::Motion => "motion",
        }
    }

    /// Parses a layer name exactly as the JSON format spells it.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.as_str() == name)
    }

    /// Parses an SVG group name: case-insensitive, `annotations` allowed.
    #[must_use]
    pub fn from_group_name(name: &str) -> Option<Self> {
        let lower = name.trim().to_ascii_lowercase();
        if lower == "annotations" {
            return Some(Layer::Annotation);
        }
        Self::from_name(&lower)
    }
}

impl fmt::Display for Layer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Where a stroke's times come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timing {
    /// Recorded with the ink (JSON stroke log, Quick, Draw!).
    Recorded,
    /// One SVG `data-t` time per vertex.
    DataT,
    /// SVG `data-start` + `data-duration`, constant speed.
    StartDuration,
    /// Made up by the importer: the sketch carried no timing.
    Synthetic,
}

impl Timing {
    /// The contract's name (`doodle inspect --json`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Timing::Recorded => "recorded",
            Timing::DataT => "data-t",
            Timing::StartDuration => "start-duration",
            Timing::Synthetic => "synthetic",
        }
    }
}

/// The input format a sketch was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// `motion-doodles.strokes` JSON.
    Json,
    /// A Quick, Draw! raw drawing.
    QuickDraw,
    /// SVG.
    Svg,
    /// W3C InkML.
    InkMl,
}

impl Format {
    /// The contract's name (`doodle inspect --json`).
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Format::Json => "json",
            Format::QuickDraw => "quickdraw",
            Format::Svg => "svg",
            Format::InkMl => "inkml",
        }
    }
}

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Color {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
}

impl Color {
    /// Black, the default stroke colour.
    pub const BLACK: Color = Color { r: 0, g: 0, b: 0 };

    /// Parses a CSS colour: `#rgb`, `#rrggbb` or a CSS colour name.
    #[must_use]
    pub fn from_css(text: &str) -> Option<Self> {
        let text = text.trim();
        let named = !text.starts_with('#');
        let hex_ok = text.len() == 4 || text.len() == 7;
        if !named && !hex_ok {
            return None;
        }
        if named && !text.chars().all(|c| c.is_ascii_alphabetic()) {
            return None;
        }
        let c: svgtypes::Color = text.parse().ok()?;
        Some(Color { r: c.red, g: c.green, b: c.blue })
    }
}

impl fmt::Display for Color {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// Where a stroke came from in its file, for messages a person can act on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// `strokes[index]` of a JSON stroke log.
    JsonStroke(usize),
    /// `drawing[index]` of a Quick, Draw! drawing.
    QuickDrawStroke(usize),
    /// An SVG shape element: its tag, its index among the shape elements in document order, and
    /// its `id` if it has one.
    SvgElement {
        /// Element name (`path`, `circle`, …).
        tag: String,
        /// Index among the shape elements in document order.
        index: usize,
        /// The element's `id`.
        id: Option<String>,
    },
    /// An InkML `<trace>`: its index among the traces in document order, and its `xml:id`.
    InkTrace {
        /// Index among the traces (pen-up traces not counted).
        index: usize,
        /// The trace's `xml:id`.
        id: Option<String>,
    },
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Source::JsonStroke(i) => write!(f, "strokes[{i}]"),
            Source::QuickDrawStroke(i) => write!(f, "drawing[{i}]"),
            Source::SvgElement { tag, id: Some(id), .. } => write!(f, "<{tag} id=\"{id}\">"),
            Source::SvgElement { tag, index, id: None } => {
                write!(f, "<{tag}> (shape element #{index}, no id)")
            }
            Source::InkTrace { id: Some(id), .. } => write!(f, "<trace xml:id=\"{id}\">"),
            Source::InkTrace { index, id: None } => write!(f, "<trace> #{index} (no xml:id)"),
        }
    }
}

/// Why a stroke or sketch was refused by its constructor.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InvalidStroke {
    /// No points at all.
    #[error("the stroke has no points")]
    Empty,
    /// A coordinate or time is NaN or infinite.
    #[error("point {index}: {what} is not a finite number")]
    NonFinite {
        /// Point index.
        index: usize,
        /// `x`, `y`, `t` or `pressure`.
        what: &'static str,
    },
    /// Pressure outside 0..=1.
    #[error("point {index}: pressure {value} is outside 0..1")]
    Pressure {
        /// Point index.
        index: usize,
        /// The value.
        value: f32,
    },
    /// Time goes backwards inside the stroke.
    #[error("point {index}: time {t} ms is before the previous point's {prev} ms")]
    TimeBackwards {
        /// Point index.
        index: usize,
        /// Its time.
        t: f64,
        /// The previous time.
        prev: f64,
    },
    /// Time goes backwards from one stroke to the next.
    #[error("starts at {t} ms, before the previous stroke ends ({prev} ms)")]
    StrokeBeforePrevious {
        /// The stroke's first time.
        t: f64,
        /// The previous stroke's last time.
        prev: f64,
    },
    /// A width that is negative or not finite.
    #[error("width {0} is not a non-negative finite number")]
    Width(f64),
    /// A coordinate or time past [`MAX_COORDINATE_PX`] or [`MAX_TIME_MS`].
    #[error(
        "point {index}: {what} = {value:e} is out of range (at most {:e} in absolute value)",
        if *what == 't' { MAX_TIME_MS } else { MAX_COORDINATE_PX }
    )]
    OutOfRange {
        /// Point index.
        index: usize,
        /// `x`, `y` or `t`.
        what: char,
        /// The value.
        value: f64,
    },
}

/// One validated stroke.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    points: Vec<Point>,
    subpath_starts: Vec<usize>,
    /// The layer, explicit or by the order rule.
    pub layer: Layer,
    /// Ink colour.
    pub color: Color,
    /// Pen width in canvas px.
    pub width: f64,
    /// The last subpath is closed (a polygon, a circle, a `Z`).
    pub closed: bool,
    /// The shape is filled (SVG with a fill paint), so its interior is ink too.
    pub filled: bool,
    /// Where the times come from.
    pub timing: Timing,
    /// Where the stroke came from.
    pub source: Source,
}

/// The parts of a stroke that are not its points, to build one with [`Stroke::new`].
#[derive(Clone, Debug)]
pub struct StrokeStyle {
    /// Layer.
    pub layer: Layer,
    /// Colour.
    pub color: Color,
    /// Width in canvas px.
    pub width: f64,
    /// Closed.
    pub closed: bool,
    /// Filled.
    pub filled: bool,
    /// Timing source.
    pub timing: Timing,
}

impl Stroke {
    /// Checks and builds a stroke. `subpath_starts` are the indices where a new subpath begins
    /// (0 is implied; out-of-range or unsorted entries are refused by being dropped).
    pub fn new(
        points: Vec<Point>,
        mut subpath_starts: Vec<usize>,
        style: StrokeStyle,
        source: Source,
    ) -> Result<Self, InvalidStroke> {
        if points.is_empty() {
            return Err(InvalidStroke::Empty);
        }
        if !(style.width.is_finite() && (0.0..=MAX_COORDINATE_PX).contains(&style.width)) {
            return Err(InvalidStroke::Width(style.width));
        }
        let mut prev = f64::NEG_INFINITY;
        for (index, p) in points.iter().enumerate() {
            for (what, v, limit) in [
                ("x", p.pos.x, MAX_COORDINATE_PX),
                ("y", p.pos.y, MAX_COORDINATE_PX),
                ("t", p.t, MAX_TIME_MS),
            ] {
                if !v.is_finite() {
                    return Err(InvalidStroke::NonFinite { index, what });
                }
                if v.abs() > limit {
                    let what = what.chars().next().unwrap_or('?');
                    return Err(InvalidStroke::OutOfRange { index, what, value: v });
                }
            }
            if let Some(value) = p.pressure {
                if !value.is_finite() {
                    return Err(InvalidStroke::NonFinite { index, what: "pressure" });
                }
                if !(0.0..=1.0).contains(&value) {
                    return Err(InvalidStroke::Pressure { index, value });
                }
            }
            if p.t < prev {
                return Err(InvalidStroke::TimeBackwards { index, t: p.t, prev });
            }
            prev = p.t;
        }
        subpath_starts.retain(|&i| i > 0 && i < points.len());
        subpath_starts.sort_unstable();
        subpath_starts.dedup();
        Ok(Self {
            points,
            subpath_starts,
            layer: style.layer,
            color: style.color,
            width: style.width,
            closed: style.closed,
            filled: style.filled,
            timing: style.timing,
            source,
        })
    }

    /// Everything but the points, to build a changed copy with [`Stroke::new`].
    #[must_use]
    pub fn style(&self) -> StrokeStyle {
        StrokeStyle {
            layer: self.layer,
            color: self.color,
            width: self.width,
            closed: self.closed,
            filled: self.filled,
            timing: self.timing,
        }
    }

    /// The points, never empty, times non-decreasing.
    #[must_use]
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// Index ranges of the subpaths (one for most strokes).
    pub fn subpaths(&self) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let starts = std::iter::once(0).chain(self.subpath_starts.iter().copied());
        let ends = self.subpath_starts.iter().copied().chain(std::iter::once(self.points.len()));
        starts.zip(ends).map(|(a, b)| a..b)
    }

    /// Time of the first point.
    #[must_use]
    pub fn start_ms(&self) -> f64 {
        self.points[0].t
    }

    /// Time of the last point.
    #[must_use]
    pub fn end_ms(&self) -> f64 {
        self.points[self.points.len() - 1].t
    }

    /// `end_ms - start_ms`.
    #[must_use]
    pub fn duration_ms(&self) -> f64 {
        self.end_ms() - self.start_ms()
    }

    /// `[min, max]` corners of the points.
    #[must_use]
    pub fn bbox(&self) -> (DVec2, DVec2) {
        self.points
            .iter()
            .fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(lo, hi), p| {
                (lo.min(p.pos), hi.max(p.pos))
            })
    }
}

/// Where a sketch's layers come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerSource {
    /// The file names every stroke's layer.
    File,
    /// The file names none, and the order rule gave them (`docs/formats.md` §1).
    OrderRule,
    /// The file names none, and they were read from the strokes themselves (which form the
    /// figure, which decorate it, which is the doodle).
    Read,
}

/// A whole validated sketch.
#[derive(Clone, Debug, PartialEq)]
pub struct Sketch {
    format: Format,
    canvas: Option<DVec2>,
    ground_y: Option<f64>,
    strokes: Vec<Stroke>,
    warnings: Vec<String>,
    layers: LayerSource,
    modes: Vec<ModeKey>,
}

/// The most mode key presses a sketch may hold.
pub const MAX_MODE_KEYS: usize = 10_000;

/// How the mode key says the next arc of the doodle reads, whatever its height and length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcMode {
    /// A walking step, however high or long the arc (high steps).
    Step,
    /// A jump (or a leap, from a walk), however low the arc (low jumps).
    Jump,
}

impl ArcMode {
    /// `"step"` or `"jump"`, as the stroke log writes it.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            ArcMode::Step => "step",
            ArcMode::Jump => "jump",
        }
    }
}

/// One press of the mode key: from time `t` (ms, on the strokes' clock) the next arc that
/// takes off reads as `read`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeKey {
    /// When the key was pressed, ms.
    pub t: f64,
    /// What the next arc reads as.
    pub read: ArcMode,
}

/// Why a sketch was refused by [`Sketch::new`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum InvalidSketch {
    /// One stroke breaks the rules that span strokes.
    #[error("{stroke}: {error}")]
    Stroke {
        /// The stroke.
        stroke: Source,
        /// What is wrong.
        error: InvalidStroke,
    },
    /// The canvas size is not positive and finite.
    #[error("canvas size {0} x {1} is not positive and at most {MAX_COORDINATE_PX} px")]
    Canvas(f64, f64),
    /// The ground is not finite.
    #[error("ground_y {0:e} is not a number of px within {MAX_COORDINATE_PX:e} of the origin")]
    Ground(f64),
    /// A mode key press is out of range.
    #[error("modes[{index}]: t {t:e} is not a time in ms within {MAX_TIME_MS:e} of the origin")]
    ModeTime {
        /// Its place in the list.
        index: usize,
        /// Its time.
        t: f64,
    },
    /// More mode key presses than [`MAX_MODE_KEYS`].
    #[error("{0} mode key presses, over the limit of {MAX_MODE_KEYS}")]
    ModeCount(usize),
    /// The motion doodle's time span is out of range.
    #[error(
        "the motion doodle ({first}) lasts {ms:.0} ms from its first point to its last; a doodle \
         takes more than 0 and at most {MAX_DOODLE_MS} ms (10 minutes), pauses included"
    )]
    DoodleDuration {
        /// Its first stroke.
        first: Source,
        /// Its span.
        ms: f64,
    },
}

impl Sketch {
    /// Checks the rules across strokes (times non-decreasing through the file) and builds the
    /// sketch.
    pub fn new(
        format: Format,
        canvas: Option<DVec2>,
        ground_y: Option<f64>,
        strokes: Vec<Stroke>,
        warnings: Vec<String>,
    ) -> Result<Self, InvalidSketch> {
        if let Some(c) = canvas {
            let size = 0.0..=MAX_COORDINATE_PX;
            if !(size.contains(&c.x) && size.contains(&c.y) && c.x > 0.0 && c.y > 0.0) {
                return Err(InvalidSketch::Canvas(c.x, c.y));
            }
        }
        if let Some(g) = ground_y {
            if !(g.is_finite() && g.abs() <= MAX_COORDINATE_PX) {
                return Err(InvalidSketch::Ground(g));
            }
        }
        let mut doodle = strokes.iter().filter(|s| s.layer == Layer::Motion);
        if let Some(first) = doodle.next() {
            let last = doodle.next_back().unwrap_or(first);
            let ms = last.end_ms() - first.start_ms();
            if !(ms > 0.0 && ms <= MAX_DOODLE_MS) {
                return Err(InvalidSketch::DoodleDuration { first: first.source.clone(), ms });
            }
        }
        for pair in strokes.windows(2) {
            if pair[1].start_ms() < pair[0].end_ms() {
                return Err(InvalidSketch::Stroke {
                    stroke: pair[1].source.clone(),
                    error: InvalidStroke::StrokeBeforePrevious {
                        t: pair[1].start_ms(),
                        prev: pair[0].end_ms(),
                    },
                });
            }
        }
        Ok(Self { format, canvas, ground_y, strokes, warnings, layers: LayerSource::File, modes: Vec::new() })
    }

    /// [`Sketch::new`] for layers that came from `source`. Where the order rule gave them, a
    /// last stroke it made the doodle that is no doodle (drawn in no time: a dot) does not
    /// refuse the file: the layers are read from the strokes afterwards, so it is left an
    /// annotation.
    pub fn with_source(
        format: Format,
        canvas: Option<DVec2>,
        ground_y: Option<f64>,
        mut strokes: Vec<Stroke>,
        warnings: Vec<String>,
        source: LayerSource,
    ) -> Result<Self, InvalidSketch> {
        if source == LayerSource::OrderRule {
            let motion = strokes.iter().filter(|s| s.layer == Layer::Motion);
            let ms = motion.clone().map(Stroke::end_ms).fold(f64::NEG_INFINITY, f64::max)
                - motion.map(Stroke::start_ms).fold(f64::INFINITY, f64::min);
            if !(ms > 0.0 && ms <= MAX_DOODLE_MS) {
                for s in strokes.iter_mut().filter(|s| s.layer == Layer::Motion) {
                    s.layer = Layer::Annotation;
                }
            }
        }
        Ok(Self::new(format, canvas, ground_y, strokes, warnings)?.with_layer_source(source))
    }

    /// The same sketch with the mode key's presses (in time order after this), checked: each
    /// time finite and within [`MAX_TIME_MS`], at most [`MAX_MODE_KEYS`] of them.
    pub fn with_modes(mut self, mut modes: Vec<ModeKey>) -> Result<Self, InvalidSketch> {
        if modes.len() > MAX_MODE_KEYS {
            return Err(InvalidSketch::ModeCount(modes.len()));
        }
        if let Some((index, m)) =
            modes.iter().enumerate().find(|(_, m)| !(m.t.is_finite() && m.t.abs() <= MAX_TIME_MS))
        {
            return Err(InvalidSketch::ModeTime { index, t: m.t });
        }
        modes.sort_by(|a, b| a.t.total_cmp(&b.t));
        self.modes = modes;
        Ok(self)
    }

    /// The mode key's presses, in time order.
    #[must_use]
    pub fn modes(&self) -> &[ModeKey] {
        &self.modes
    }

    /// The same sketch, its layers said to come from `source`.
    #[must_use]
    pub fn with_layer_source(mut self, source: LayerSource) -> Self {
        self.layers = source;
        self
    }

    /// Where the layers come from.
    #[must_use]
    pub fn layer_source(&self) -> LayerSource {
        self.layers
    }

    /// The same strokes with other layers (one per stroke, in input order), checked as
    /// [`Sketch::new`] checks a sketch, their source `source`.
    pub fn with_layers(&self, layers: &[Layer], source: LayerSource) -> Result<Sketch, InvalidSketch> {
        let strokes = self
            .strokes
            .iter()
            .zip(layers.iter().chain(std::iter::repeat(&Layer::Annotation)))
            .map(|(s, &layer)| Stroke { layer, ..s.clone() })
            .collect();
        Sketch::new(self.format, self.canvas, self.ground_y, strokes, self.warnings.clone())?
            .with_layer_source(source)
            .with_modes(self.modes.clone())
    }

    /// The input format.
    #[must_use]
    pub fn format(&self) -> Format {
        self.format
    }

    /// Canvas size in px, when the input gave one.
    #[must_use]
    pub fn canvas(&self) -> Option<DVec2> {
        self.canvas
    }

    /// The explicit ground line's y, if the input had one.
    #[must_use]
    pub fn ground_y(&self) -> Option<f64> {
        self.ground_y
    }

    /// Strokes in input order.
    #[must_use]
    pub fn strokes(&self) -> &[Stroke] {
        &self.strokes
    }

    /// The strokes of one layer, with their input indices.
    pub fn layer(&self, layer: Layer) -> impl Iterator<Item = (usize, &Stroke)> {
        self.strokes.iter().enumerate().filter(move |(_, s)| s.layer == layer)
    }

    /// Things the user should know that did not stop the import.
    #[must_use]
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn style() -> StrokeStyle {
        StrokeStyle {
            layer: Layer::Skeleton,
            color: Color::BLACK,
            width: 2.0,
            closed: false,
            filled: false,
            timing: Timing::Recorded,
        }
    }

    #[test]
    fn stroke_refuses_bad_points() {
        let src = Source::JsonStroke(0);
        assert_eq!(Stroke::new(vec![], vec![], style(), src.clone()), Err(InvalidStroke::Empty));
        let nan = vec![Point::new(0.0, f64::NAN, 0.0)];
        assert_eq!(
            Stroke::new(nan, vec![], style(), src.clone()),
            Err(InvalidStroke::NonFinite { index: 0, what: "y" })
        );
        let back = vec![Point::new(0.0, 0.0, 5.0), Point::new(1.0, 0.0, 4.0)];
        assert!(matches!(
            Stroke::new(back, vec![], style(), src),
            Err(InvalidStroke::TimeBackwards { index: 1, .. })
        ));
    }

    #[test]
    fn css_colours() {
        assert_eq!(Color::from_css("#fff"), Some(Color { r: 255, g: 255, b: 255 }));
        assert_eq!(Color::from_css("#2255aa"), Some(Color { r: 0x22, g: 0x55, b: 0xaa }));
        assert_eq!(Color::from_css("CornflowerBlue"), Some(Color { r: 100, g: 149, b: 237 }));
        assert_eq!(Color::from_css("#12345"), None);
        assert_eq!(Color::from_css("nocolour"), None);
        assert_eq!(Color::from_css("rgb(1,2,3)"), None);
    }

    #[test]
    fn subpath_ranges() {
        let pts = (0..5).map(|i| Point::new(i as f64, 0.0, i as f64)).collect();
        let s = Stroke::new(pts, vec![3, 9, 0], style(), Source::JsonStroke(0)).unwrap();
        assert_eq!(s.subpaths().collect::<Vec<_>>(), vec![0..3, 3..5]);
    }
}
