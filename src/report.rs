//! Reports the CLI prints: plain data with a stable JSON shape (`docs/formats.md` §5).

use doodle_import::{Layer, Sketch};
use serde::Serialize;

/// Rounds for output: sub-micrometre noise in canvas px or ms helps nobody and makes output
/// harder to diff.
#[must_use]
pub fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// `doodle inspect --json`.
#[derive(Debug, Serialize)]
pub struct InspectReport {
    /// One entry per input file, in argument order.
    pub files: Vec<FileReport>,
}

/// What one file holds.
#[derive(Debug, Serialize)]
pub struct FileReport {
    /// The path as given.
    pub path: String,
    /// `svg`, `json` or `quickdraw`.
    pub format: &'static str,
    /// `[width, height]` in px, if known.
    pub canvas: Option<[f64; 2]>,
    /// The explicit ground line, if any.
    pub ground_y: Option<f64>,
    /// Every stroke in input order.
    pub strokes: Vec<StrokeReport>,
    /// Warnings from the import.
    pub warnings: Vec<String>,
}

/// One stroke's summary.
#[derive(Debug, Serialize)]
pub struct StrokeReport {
    /// Index in input order.
    pub index: usize,
    /// Layer name.
    pub layer: &'static str,
    /// Number of points.
    pub points: usize,
    /// Last time minus first time, ms.
    pub duration_ms: f64,
    /// `recorded`, `data-t`, `start-duration` or `synthetic`.
    pub timing: &'static str,
    /// `[min_x, min_y, max_x, max_y]`.
    pub bbox: [f64; 4],
}

impl FileReport {
    /// Summarizes an imported sketch.
    #[must_use]
    pub fn new(path: &str, sketch: &Sketch) -> Self {
        let strokes = sketch
            .strokes()
            .iter()
            .enumerate()
            .map(|(index, s)| {
                let (lo, hi) = s.bbox();
                StrokeReport {
                    index,
                    layer: s.layer.as_str(),
                    points: s.points().len(),
                    duration_ms: round3(s.duration_ms()),
                    timing: s.timing.as_str(),
                    bbox: [lo.x, lo.y, hi.x, hi.y].map(round3),
                }
            })
            .collect();
        Self {
            path: path.to_string(),
            format: sketch.format().as_str(),
            canvas: sketch.canvas().map(|c| [round3(c.x), round3(c.y)]),
            ground_y: sketch.ground_y().map(round3),
            strokes,
            warnings: sketch.warnings().to_vec(),
        }
    }

    /// The human-readable form.
    #[must_use]
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let canvas =
            self.canvas.map_or("no canvas size".to_string(), |c| format!("canvas {} x {}", c[0], c[1]));
        let ground = self.ground_y.map_or("no ground line".to_string(), |g| format!("ground y {g}"));
        let _ = writeln!(out, "{}: {}, {canvas}, {ground}", self.path, self.format);
        let counts: Vec<String> = Layer::ALL
            .iter()
            .filter_map(|l| {
                let n = self.strokes.iter().filter(|s| s.layer == l.as_str()).count();
                (n > 0).then(|| format!("{l} {n}"))
            })
            .collect();
        let _ = writeln!(out, "  {} strokes: {}", self.strokes.len(), counts.join(", "));
        let _ = writeln!(
            out,
            "  {:>5}  {:<10} {:>7} {:>11}  {:<14} bbox",
            "index", "layer", "points", "duration", "timing"
        );
        for s in &self.strokes {
            let _ = writeln!(
                out,
                "  {:>5}  {:<10} {:>7} {:>8.1} ms  {:<14} [{:.1}, {:.1}, {:.1}, {:.1}]",
                s.index,
                s.layer,
                s.points,
                s.duration_ms,
                s.timing,
                s.bbox[0],
                s.bbox[1],
                s.bbox[2],
                s.bbox[3]
            );
        }
        for w in &self.warnings {
            let _ = writeln!(out, "  warning: {w}");
        }
        out
    }
}

/// `doodle rig --json` (`docs/formats.md` §5).
#[derive(Debug, Serialize)]
pub struct RigReport {
    /// `right` or `left`.
    pub facing: &'static str,
    /// `side` or `front`.
    pub view: &'static str,
    /// The drawn links: stroke index (input order), the run of its points, label and side.
    pub links: Vec<LinkReport>,
    /// The links the sketch leaves out and the rig made (a foot), by joint-style name.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub made: Vec<String>,
    /// Runs of the figure's strokes that are no link, bound as decorations.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loose: Vec<LooseReport>,
    /// Every joint in input canvas px, in the contract's order.
    pub joints: serde_json::Map<String, serde_json::Value>,
    /// Each annotation stroke and the link it is bound to.
    pub annotations: Vec<AnnotationReport>,
    /// What the sketch leaves unclear, with what to redraw (absent when nothing is).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub doubts: Vec<String>,
}

/// One labelled link.
#[derive(Debug, Serialize)]
pub struct LinkReport {
    /// Stroke index in input order.
    pub stroke: usize,
    /// The first and last of the stroke's points it is drawn by.
    pub points: [usize; 2],
    /// Its label.
    pub label: &'static str,
    /// `R` (the near side) or `L` (the far side) for an arm's or leg's link.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub side: Option<&'static str>,
}

/// A run of a figure's stroke that is no link.
#[derive(Debug, Serialize)]
pub struct LooseReport {
    /// Stroke index in input order.
    pub stroke: usize,
    /// The first and last of its points.
    pub points: [usize; 2],
}

/// One bound annotation.
#[derive(Debug, Serialize)]
pub struct AnnotationReport {
    /// Stroke index in input order.
    pub stroke: usize,
    /// The link it is closest to.
    pub link: &'static str,
}

impl RigReport {
    /// Summarizes a rig and its character.
    #[must_use]
    pub fn new(rig: &crate::rig::SketchRig, character: &crate::rig::Character) -> Self {
        use crate::rig::{Joint, LinkRole, Side, StrokeKind};
        let is_limb = |r: LinkRole| !matches!(r, LinkRole::Head | LinkRole::Torso);
        let side_name = |s: Side| if s == Side::Near { "R" } else { "L" };
        let mut links: Vec<LinkReport> = rig
            .links
            .iter()
            .chain(&rig.far)
            .filter(|l| !l.made)
            .map(|l| LinkReport {
                stroke: l.stroke,
                points: l.points,
                label: l.role.as_str(),
                side: is_limb(l.role).then(|| side_name(l.side)),
            })
            .collect();
        links.sort_by_key(|l| (l.stroke, l.points[0]));
        let (far_arm, far_leg) = (rig.far_drawn(true), rig.far_drawn(false));
        let two = |j: Joint| match j {
            Joint::Shoulder | Joint::Elbow | Joint::Wrist => far_arm,
            Joint::Knee | Joint::Ankle | Joint::Toe | Joint::Ball => far_leg,
            _ => false,
        };
        let at = |p: glam::DVec2| serde_json::json!([round3(p.x), round3(p.y)]);
        let mut joints = serde_json::Map::new();
        for (j, p) in rig.joints.iter() {
            if two(j) {
                joints.insert(doodle_export::names::sided(j.as_str(), true), at(p));
                joints.insert(doodle_export::names::sided(j.as_str(), false), at(rig.far_joints[j]));
            } else {
                joints.insert(j.as_str().to_string(), at(p));
            }
        }
        let made = rig
            .links
            .iter()
            .chain(&rig.far)
            .filter(|l| l.made)
            .map(|l| if far_leg { format!("{}_{}", l.role, side_name(l.side)) } else { l.role.to_string() })
            .collect();
        let loose = rig.loose.iter().map(|l| LooseReport { stroke: l.stroke, points: l.points }).collect();
        let mut annotations: Vec<AnnotationReport> = Vec::new();
        for s in &character.strokes {
            if let StrokeKind::Annotation(link) = s.kind {
                if rig.mark(s.stroke).is_some() && annotations.iter().all(|a| a.stroke != s.stroke) {
                    annotations.push(AnnotationReport { stroke: s.stroke, link: link.as_str() });
                }
            }
        }
        Self {
            facing: rig.facing.as_str(),
            view: rig.view.as_str(),
            links,
            made,
            loose,
            joints,
            annotations,
            doubts: rig.doubts.clone(),
        }
    }

    /// The human-readable form.
    #[must_use]
    pub fn to_text(&self, path: &str) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(out, "{path}: facing {} ({} view)", self.facing, self.view);
        for l in &self.links {
            let side = l.side.map_or(String::new(), |s| format!(".{s}"));
            let _ = writeln!(
                out,
                "  stroke {:>3} points {}-{}: {}{side}",
                l.stroke, l.points[0], l.points[1], l.label
            );
        }
        for m in &self.made {
            let _ = writeln!(out, "  made: {m} (not drawn)");
        }
        for l in &self.loose {
            let _ = writeln!(
                out,
                "  stroke {:>3} points {}-{}: no link, bound as a decoration",
                l.stroke, l.points[0], l.points[1]
            );
        }
        for (name, v) in &self.joints {
            let _ = writeln!(out, "  {name:<10} {}, {}", v[0], v[1]);
        }
        for a in &self.annotations {
            let _ = writeln!(out, "  annotation stroke {:>3} -> {}", a.stroke, a.link);
        }
        for d in &self.doubts {
            let _ = writeln!(out, "  unclear: {d}");
        }
        out
    }
}

/// `doodle motion --json` (`docs/formats.md` §5).
#[derive(Debug, Serialize)]
pub struct MotionReport {
    /// The ground's canvas y.
    pub ground_y: f64,
    /// Canvas y of the walk-height line.
    pub walk_height_y: f64,
    /// Longest step, px.
    pub max_step: f64,
    /// The segments in time order.
    pub segments: Vec<SegmentReport>,
}

/// One segment.
#[derive(Debug, Serialize)]
pub struct SegmentReport {
    /// Kind.
    pub kind: &'static str,
    /// Style.
    pub style: &'static str,
    /// Direction.
    pub direction: &'static str,
    /// Loops of a flip.
    pub rotations: u32,
    /// Start, ms.
    pub start_ms: f64,
    /// End, ms.
    pub end_ms: f64,
    /// Take-off point (absent for stands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub takeoff: Option<[f64; 2]>,
    /// Peak point (absent for stands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak: Option<[f64; 2]>,
    /// Landing point (absent for stands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<[f64; 2]>,
    /// Present and true when the drawn peak was too low for an airborne motion and was raised.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub raised: bool,
    /// `step` or `jump` when the mode key said what the arc reads as (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_key: Option<&'static str>,
    /// Why it was labelled so (absent for stands).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub why: Option<WhyReport>,
}

/// What a segment's label was decided from: its peak's place along the travel against the
/// tip-toe and stomp thresholds, its height against the walk height, its travel against the
/// longest step and the in-place ratio, and the loops drawn in the air.
#[derive(Debug, Serialize)]
pub struct WhyReport {
    /// The peak's place along the travel, 0 at take-off, 1 at landing (absent in place).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_fraction: Option<f64>,
    /// The peak's height above the ground, px, as drawn.
    pub peak_height: f64,
    /// Horizontal travel, px (negative backward).
    pub travel: f64,
    /// Turns drawn in the air, clockwise positive (a plain arc forward turns about a quarter).
    pub loop_turns: f64,
}

impl MotionReport {
    /// Summarizes a read doodle.
    #[must_use]
    pub fn new(d: &crate::doodle::Doodle) -> Self {
        let pt = |p: Option<glam::DVec2>| p.map(|p| [round3(p.x), round3(p.y)]);
        Self {
            ground_y: round3(d.params.ground_y),
            walk_height_y: round3(d.params.ground_y - d.params.h_walk),
            max_step: round3(d.params.max_step),
            segments: d
                .segments
                .iter()
                .map(|s| SegmentReport {
                    kind: s.kind.as_str(),
                    style: s.style.as_str(),
                    direction: s.direction.as_str(),
                    rotations: s.rotations,
                    start_ms: round3(s.start_ms),
                    end_ms: round3(s.end_ms),
                    takeoff: pt(s.takeoff),
                    peak: pt(s.peak),
                    landing: pt(s.landing),
                    raised: s.raised,
                    mode_key: s.mode.map(doodle_import::ArcMode::as_str),
                    why: s.reading.map(|r| WhyReport {
                        peak_fraction: r.peak_fraction.map(round3),
                        peak_height: round3(r.peak_height),
                        travel: round3(r.travel),
                        loop_turns: round3(r.loop_turns),
                    }),
                })
                .collect(),
        }
    }

    /// The human-readable form.
    #[must_use]
    pub fn to_text(&self, path: &str) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{path}: ground y {}, walk height y {}, longest step {} px",
            self.ground_y, self.walk_height_y, self.max_step
        );
        for s in &self.segments {
            let what = match s.kind {
                "step" => format!("{} {} {}", s.style, s.kind, s.direction),
                "front_flip" | "back_flip" => format!("{} x{} {}", s.kind, s.rotations, s.direction),
                "stand" => "stand".to_string(),
                _ => format!("{} {}", s.kind, s.direction),
            };
            let _ = write!(out, "  {:>9.1} – {:>9.1} ms  {what}", s.start_ms, s.end_ms);
            if let (Some(a), Some(b)) = (s.takeoff, s.landing) {
                let _ = write!(out, "  ({:.0}, {:.0}) → ({:.0}, {:.0})", a[0], a[1], b[0], b[1]);
            }
            if let Some(w) = &s.why {
                if let Some(f) = w.peak_fraction {
                    let _ = write!(out, "  peak at {:.0}% of the travel", 100.0 * f);
                }
                let _ = write!(out, ", {:.0} px high", w.peak_height);
                if w.loop_turns.abs() >= 0.75 {
                    let _ = write!(out, ", {:.2} turns in the air", w.loop_turns);
                }
            }
            if s.raised {
                out.push_str("  (peak raised to clear the ground)");
            }
            if let Some(m) = s.mode_key {
                let _ = write!(out, "  (a {m} by the mode key)");
            }
            out.push('\n');
        }
        out
    }
}
