//! Limits and settings for reading untrusted files.

/// How the importer reads files: limits on untrusted input and the SVG synthetic-timing rule.
///
/// Every limit is checked before the work it bounds, so a hostile file costs at most about
/// what a file at the limits costs.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Largest input file in bytes. Default: 64 MiB.
    pub max_file_bytes: u64,
    /// Most strokes in one sketch. Default: 10 000.
    pub max_strokes: usize,
    /// Most points in one stroke, after curve flattening. Default: 250 000 (17 minutes of
    /// 240 Hz ink).
    pub max_points_per_stroke: usize,
    /// Most points in the whole sketch. Default: 2 000 000.
    pub max_points_total: usize,
    /// Deepest SVG element nesting. Default: 256.
    pub max_svg_depth: u32,
    /// Most XML nodes (elements, text, comments) in an SVG. Default: 500 000.
    pub max_svg_nodes: u32,
    /// Largest distance between a curve and its flattened polyline, canvas px. Default: 0.25.
    pub flatten_tolerance: f64,
    /// Pen speed of SVG synthetic timing, px per second. Default: 400.
    pub synthetic_speed: f64,
    /// Pause between strokes in SVG synthetic timing, ms. Default: 250.
    pub synthetic_pause_ms: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            max_file_bytes: 64 * 1024 * 1024,
            max_strokes: 10_000,
            max_points_per_stroke: 250_000,
            max_points_total: 2_000_000,
            max_svg_depth: 256,
            max_svg_nodes: 500_000,
            flatten_tolerance: 0.25,
            synthetic_speed: 400.0,
            synthetic_pause_ms: 250.0,
        }
    }
}
