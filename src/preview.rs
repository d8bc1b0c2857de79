//! Preview sheets: the inferred rig on the sketch, the reference pose, the read doodle and a
//! filmstrip of the motion — the paper's Figures 3, 5, 7, 8 and 13 — drawn from the very rig
//! and clip that `convert` exports.

use crate::doodle::Kind;
use crate::pipeline::Converted;
use crate::rig::{Joint, LinkRole, Pose, Side};
use doodle_export::preview::{Mark, Picture};
use doodle_import::{Layer, Sketch};
use glam::DVec2;

/// The most poses a filmstrip shows; a long clip spaces them wider than `every_ms`.
pub const MAX_FILMSTRIP_POSES: usize = 400;

/// Preview settings.
#[derive(Clone, Debug)]
pub struct PreviewOptions {
    /// Sheet width, px. Default: 1600.
    pub width: u32,
    /// Time between filmstrip poses, ms. Default: 250.
    pub every_ms: f64,
    /// Draw text labels (needs a system font). Default: true.
    pub labels: bool,
}

impl Default for PreviewOptions {
    fn default() -> Self {
        Self { width: 1600, every_ms: 250.0, labels: true }
    }
}

/// A uniform fit of a box of the source plane into a panel, optionally flipping y.
#[derive(Clone, Copy, Debug)]
pub struct Fit {
    /// Scale, panel px per source unit.
    pub scale: f64,
    /// Source point that lands on `at`.
    pub origin: DVec2,
    /// Panel point for `origin`.
    pub at: DVec2,
    /// Source y grows up (character frame) rather than down (canvas).
    pub y_up: bool,
}

impl Fit {
    /// Fits `lo..hi` into a panel at `pos` of `size` with a margin.
    #[must_use]
    pub fn new(lo: DVec2, hi: DVec2, pos: DVec2, size: DVec2, margin: f64, y_up: bool) -> Self {
        let span = (hi - lo).max(DVec2::splat(1e-6));
        let room = (size - DVec2::splat(2.0 * margin)).max(DVec2::splat(1.0));
        let scale = (room.x / span.x).min(room.y / span.y);
        let used = span * scale;
        let corner = pos + (size - used) / 2.0;
        if y_up {
            Self { scale, origin: DVec2::new(lo.x, hi.y), at: corner, y_up }
        } else {
            Self { scale, origin: lo, at: corner, y_up }
        }
    }

    /// A source point in panel px.
    #[must_use]
    pub fn map(&self, p: DVec2) -> [f32; 2] {
        let d = p - self.origin;
        let y = if self.y_up { -d.y } else { d.y };
        [(self.at.x + d.x * self.scale) as f32, (self.at.y + y * self.scale) as f32]
    }
}

/// Where each panel's fit is, for tests that look for marks.
#[derive(Clone, Debug)]
pub struct Layout {
    /// The sketch panel (canvas px).
    pub sketch: Fit,
    /// The reference-pose panel (character frame).
    pub reference: Fit,
    /// The doodle panel (canvas px).
    pub doodle: Fit,
    /// The filmstrip panel (canvas px).
    pub film: Fit,
}

/// The joint marker colour.
pub const JOINT_COLOR: &str = "#e02020";
/// The bone colour.
pub const BONE_COLOR: &str = "#f08000";

/// The near side's link boxes and labels.
const LINK_COLOR: &str = "#3070d0";

/// The far side's drawn links: boxes, labels and bones.
const FAR_LINK_COLOR: &str = "#a03090";
const FAR_BONE_COLOR: &str = "#f0b060";

fn line(points: Vec<[f32; 2]>, color: &str, width: f32) -> Mark {
    Mark::Line { points, color: color.to_string(), width, closed: false, dashed: false }
}

fn bbox(points: impl Iterator<Item = DVec2>) -> (DVec2, DVec2) {
    points.fold((DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)), |(a, b), p| {
        (a.min(p), b.max(p))
    })
}

/// The pose of the baked clip nearest `t` seconds.
fn pose_at(conv: &Converted, t: f64) -> Pose {
    match &conv.clip {
        Some(c) if !c.times.is_empty() => {
            let k = c.times.partition_point(|&x| x < t).min(c.times.len() - 1);
            let k = if k > 0 && (c.times[k] - t).abs() > (t - c.times[k - 1]).abs() { k - 1 } else { k };
            c.poses[k].clone()
        }
        _ => conv.character.skeleton.rest_pose(),
    }
}

/// Draws the character posed, in canvas px of the doodle.
fn posed_marks(conv: &Converted, pose: &Pose, fit: &Fit, color: &str, far: &str, out: &mut Vec<Mark>) {
    let to_canvas = |p: DVec2| conv.world.to_canvas(p);
    let posed = conv.character.posed_strokes(pose);
    // Far side first, so the drawn side is on top.
    for pass in [Side::Far, Side::Near] {
        for (s, pts) in conv.character.strokes.iter().zip(&posed) {
            if s.side != pass {
                continue;
            }
            let c = if s.side == Side::Far { far } else { color };
            out.push(line(pts.iter().map(|&p| fit.map(to_canvas(p))).collect(), c, 1.2));
        }
    }
}

/// The whole sheet.
#[must_use]
pub fn sheet(sketch: &Sketch, conv: &Converted, opts: &PreviewOptions) -> (Picture, Layout) {
    let w = f64::from(opts.width.max(200));
    let (h1, h2, h3) = (0.36 * w, 0.26 * w, 0.34 * w);
    let mut pic = Picture::new(w as u32, (h1 + h2 + h3) as u32);
    let mut marks = Vec::new();
    let label = |marks: &mut Vec<Mark>, at: [f32; 2], text: String, size: f32, color: &str| {
        if opts.labels {
            marks.push(Mark::Text { at, text, size, color: color.to_string() });
        }
    };
    let title_size = (w / 80.0) as f32;

    // 1. The sketch with its boxes, bones, joints and labels.
    let char_layers = [Layer::Skeleton, Layer::Annotation];
    let (lo, hi) = bbox(
        sketch
            .strokes()
            .iter()
            .filter(|s| char_layers.contains(&s.layer))
            .flat_map(|s| s.points().iter().map(|p| p.pos)),
    );
    label(&mut marks, [10.0, title_size + 6.0], "inferred rig".into(), title_size, "#333");
    // What the sketch leaves unclear, under the title, in the colour of a warning, wrapped to
    // the panel's width; the sketch goes below it.
    let per_line = ((w / 2.0 - 20.0) / f64::from(title_size * 0.85 * 0.55)).max(20.0) as usize;
    let mut lines = Vec::new();
    for d in &conv.rig.doubts {
        let mut line = String::new();
        for word in d.split(' ') {
            if !line.is_empty() && line.len() + 1 + word.len() > per_line {
                lines.push(std::mem::take(&mut line));
            }
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
        lines.push(line);
    }
    for (row, text) in lines.iter().enumerate() {
        let y = title_size * (2.4 + 1.2 * row as f32) + 6.0;
        label(&mut marks, [10.0, y], text.clone(), title_size * 0.85, "#c03000");
    }
    let top = if lines.is_empty() { 0.0 } else { f64::from(title_size) * (1.6 + 1.2 * lines.len() as f64) };
    let top = top.min(0.5 * h1);
    let sk_fit = Fit::new(lo, hi, DVec2::new(0.0, top), DVec2::new(w / 2.0, h1 - top), 30.0, false);
    for s in sketch.strokes().iter().filter(|s| char_layers.contains(&s.layer)) {
        marks.push(line(s.points().iter().map(|p| sk_fit.map(p.pos)).collect(), "#9a9a9a", 1.5));
    }
    let rig = &conv.rig;
    let (far_arm, far_leg) = (rig.far_drawn(true), rig.far_drawn(false));
    for l in rig.links.iter().chain(&rig.far) {
        let b = &l.fit;
        let c = [
            b.centre + b.major * b.half_length + b.minor * b.half_width,
            b.centre + b.major * b.half_length - b.minor * b.half_width,
            b.centre - b.major * b.half_length - b.minor * b.half_width,
            b.centre - b.major * b.half_length + b.minor * b.half_width,
        ];
        let color = if l.side == Side::Far { FAR_LINK_COLOR } else { LINK_COLOR };
        // A link that is a piece of its stroke is drawn over it in the link's colour, so the
        // pieces show; a made one (a foot left out) is dashed.
        if !l.made && l.ink.len() != sketch.strokes()[l.stroke].points().len() {
            marks.push(line(l.ink.iter().map(|&p| sk_fit.map(p)).collect(), color, 2.0));
            for end in [l.ink[0], l.ink[l.ink.len() - 1]] {
                marks.push(Mark::Dot { at: sk_fit.map(end), r: 2.0, color: color.into() });
            }
        }
        marks.push(Mark::Line {
            points: c.iter().map(|&p| sk_fit.map(p)).collect(),
            color: color.into(),
            width: 1.0,
            closed: true,
            dashed: l.made,
        });
        let arm = matches!(l.role, LinkRole::UpperArm | LinkRole::LowerArm);
        let leg = matches!(l.role, LinkRole::UpperLeg | LinkRole::LowerLeg | LinkRole::Foot);
        let mut text = l.role.as_str().to_string();
        if (arm && far_arm) || (leg && far_leg) {
            text.push_str(l.side.suffix());
        }
        if l.made {
            text.push_str(" (made)");
        }
        let at = sk_fit.map(b.centre + b.minor * (b.half_width + 4.0));
        label(&mut marks, at, text, title_size * 0.8, color);
    }
    let j = &conv.rig.joints;
    let bones = [
        (Joint::Neck, Joint::HeadTop),
        (Joint::Hip, Joint::Waist),
        (Joint::Waist, Joint::UpperBack),
        (Joint::UpperBack, Joint::Neck),
        (Joint::Shoulder, Joint::Elbow),
        (Joint::Elbow, Joint::Wrist),
        (Joint::Hip, Joint::Knee),
        (Joint::Knee, Joint::Ankle),
        (Joint::Ankle, Joint::Ball),
        (Joint::Ball, Joint::Toe),
    ];
    // The far side's drawn limbs first, under the near side's.
    let fj = &rig.far_joints;
    for (a, b) in bones[4..6].iter().filter(|_| far_arm).chain(bones[6..].iter().filter(|_| far_leg)) {
        marks.push(line(vec![sk_fit.map(fj[*a]), sk_fit.map(fj[*b])], FAR_BONE_COLOR, 2.5));
        marks.push(Mark::Dot { at: sk_fit.map(fj[*b]), r: 3.5, color: JOINT_COLOR.into() });
    }
    for (a, b) in bones {
        marks.push(line(vec![sk_fit.map(j[a]), sk_fit.map(j[b])], BONE_COLOR, 2.5));
    }
    for (_, p) in j.iter() {
        marks.push(Mark::Dot { at: sk_fit.map(p), r: 3.5, color: JOINT_COLOR.into() });
    }

    // 2. The reference pose.
    let ch = &conv.character;
    let rest = ch.skeleton.rest_pose();
    let posed = ch.posed_strokes(&rest);
    let (lo, hi) = bbox(posed.iter().flatten().copied().chain([DVec2::ZERO]));
    let ref_fit = Fit::new(lo, hi, DVec2::new(w / 2.0, 0.0), DVec2::new(w / 2.0, h1), 30.0, true);
    label(
        &mut marks,
        [(w / 2.0 + 10.0) as f32, title_size + 6.0],
        format!("reference pose (faces {})", conv.rig.facing.as_str()),
        title_size,
        "#333",
    );
    marks.push(line(
        vec![ref_fit.map(DVec2::new(lo.x - 20.0, 0.0)), ref_fit.map(DVec2::new(hi.x + 20.0, 0.0))],
        "#aaaaaa",
        1.0,
    ));
    for pass in [Side::Far, Side::Near] {
        for (s, pts) in ch.strokes.iter().zip(&posed) {
            if s.side == pass {
                let c = if s.side == Side::Far { "#b8b8b8".to_string() } else { s.color.to_string() };
                marks.push(line(pts.iter().map(|&p| ref_fit.map(p)).collect(), &c, 1.5));
            }
        }
    }
    for m in ch.skeleton.world(&rest) {
        marks.push(Mark::Dot { at: ref_fit.map(m.translation), r: 2.5, color: JOINT_COLOR.into() });
    }

    // 3. The doodle, its ground and walk-height lines, and its segments.
    let path = &conv.pen_path;
    let world: Vec<DVec2> = sketch
        .strokes()
        .iter()
        .filter(|s| matches!(s.layer, Layer::Background | Layer::Foreground | Layer::Water))
        .flat_map(|s| s.points().iter().map(|p| p.pos))
        .collect();
    let mut span_pts: Vec<DVec2> = path.iter().map(|p| p.0).collect();
    span_pts.extend(world.iter().copied());
    span_pts.push(DVec2::new(conv.world.start_x, conv.world.ground_y));
    if let Some(d) = &conv.doodle {
        span_pts.push(DVec2::new(conv.world.start_x, d.params.ground_y - d.params.h_walk));
    }
    let (lo, hi) = bbox(span_pts.iter().copied());
    let top = h1;
    let dd_fit = Fit::new(lo, hi, DVec2::new(0.0, top), DVec2::new(w, h2), 30.0, false);
    label(
        &mut marks,
        [10.0, (top + f64::from(title_size) + 6.0) as f32],
        "motion doodle".into(),
        title_size,
        "#333",
    );
    let across =
        |y: f64| vec![dd_fit.map(DVec2::new(lo.x - 1000.0, y)), dd_fit.map(DVec2::new(hi.x + 1000.0, y))];
    marks.push(line(across(conv.world.ground_y), "#888888", 1.0));
    if let Some(d) = &conv.doodle {
        marks.push(Mark::Line {
            points: across(d.params.ground_y - d.params.h_walk),
            color: "#40a040".into(),
            width: 1.0,
            closed: false,
            dashed: true,
        });
    }
    marks.push(line(path.iter().map(|p| dd_fit.map(p.0)).collect(), "#cc2222", 1.5));
    if let Some(d) = &conv.doodle {
        let mut last_x = conv.world.start_x;
        for s in &d.segments {
            let text = match s.kind {
                Kind::Step => format!("{} step {}", s.style.as_str(), s.direction.as_str()),
                Kind::FrontFlip | Kind::BackFlip => {
                    format!("{} ×{} {}", s.kind.as_str(), s.rotations, s.direction.as_str())
                }
                Kind::Stand => "stand".into(),
                _ => format!("{} {}", s.kind.as_str(), s.direction.as_str()),
            };
            if let (Some(a), Some(p), Some(b)) = (s.takeoff, s.peak, s.landing) {
                for q in [a, b] {
                    marks.push(Mark::Dot { at: dd_fit.map(q), r: 3.0, color: "#2050c0".into() });
                }
                marks.push(Mark::Dot { at: dd_fit.map(p), r: 3.0, color: "#20a040".into() });
                let at = dd_fit.map(p);
                label(&mut marks, [at[0] - 20.0, at[1] - 6.0], text, title_size * 0.75, "#222");
                last_x = b.x;
            } else {
                let at = dd_fit.map(DVec2::new(last_x, conv.world.ground_y));
                label(&mut marks, [at[0], at[1] + title_size + 4.0], text, title_size * 0.75, "#555");
            }
        }
    }

    // 4. The filmstrip: the clip's pose every `every_ms` along the doodle.
    let top = h1 + h2;
    let mut film_pts = span_pts.clone();
    // At most MAX_FILMSTRIP_POSES poses: more would only pile up on the strip (and cost time
    // without bound), so a long clip spaces them wider and the title says by how much.
    let step = match &conv.clip {
        Some(c) => (opts.every_ms / 1000.0).max(1e-3).max(c.duration() / MAX_FILMSTRIP_POSES as f64),
        None => opts.every_ms / 1000.0,
    };
    let times: Vec<f64> = match &conv.clip {
        Some(c) => {
            let n = ((c.duration() / step).floor() as usize).min(MAX_FILMSTRIP_POSES);
            (0..=n).map(|k| k as f64 * step).collect()
        }
        None => vec![0.0],
    };
    let poses: Vec<Pose> = times.iter().map(|&t| pose_at(conv, t)).collect();
    for p in &poses {
        for s in ch.posed_strokes(p) {
            film_pts.extend(s.iter().map(|&q| conv.world.to_canvas(q)));
        }
    }
    let (lo, hi) = bbox(film_pts.iter().copied());
    let film_fit = Fit::new(lo, hi, DVec2::new(0.0, top), DVec2::new(w, h3), 30.0, false);
    label(
        &mut marks,
        [10.0, (top + f64::from(title_size) + 6.0) as f32],
        format!("filmstrip, every {} ms", (step * 1e6).round() / 1e3),
        title_size,
        "#333",
    );
    for s in sketch.strokes().iter().filter(|s| matches!(s.layer, Layer::Background | Layer::Water)) {
        marks.push(line(s.points().iter().map(|p| film_fit.map(p.pos)).collect(), &s.color.to_string(), 1.0));
    }
    marks.push(line(
        vec![
            film_fit.map(DVec2::new(lo.x - 1000.0, conv.world.ground_y)),
            film_fit.map(DVec2::new(hi.x + 1000.0, conv.world.ground_y)),
        ],
        "#888888",
        1.0,
    ));
    marks.push(line(path.iter().map(|p| film_fit.map(p.0)).collect(), "#f0b0b0", 1.0));
    let n = poses.len().max(1);
    for (k, p) in poses.iter().enumerate() {
        let hue = 360.0 * k as f64 / n as f64;
        posed_marks(
            conv,
            p,
            &film_fit,
            &format!("hsl({hue:.0},70%,35%)"),
            &format!("hsl({hue:.0},35%,75%)"),
            &mut marks,
        );
    }
    pic.marks = marks;
    (pic, Layout { sketch: sk_fit, reference: ref_fit, doodle: dd_fit, film: film_fit })
}

/// One frame of the motion at `t` seconds: the world layers, the doodle, the posed character.
#[must_use]
pub fn frame(sketch: &Sketch, conv: &Converted, t: f64, width: u32, view: (DVec2, DVec2)) -> Picture {
    let w = f64::from(width.max(64));
    let (lo, hi) = view;
    let h = (w * (hi.y - lo.y) / (hi.x - lo.x).max(1e-6)).clamp(64.0, 4.0 * w);
    let fit = Fit::new(lo, hi, DVec2::ZERO, DVec2::new(w, h), 10.0, false);
    let mut pic = Picture::new(w as u32, h as u32);
    for s in sketch.strokes().iter().filter(|s| matches!(s.layer, Layer::Background | Layer::Water)) {
        pic.marks.push(line(s.points().iter().map(|p| fit.map(p.pos)).collect(), &s.color.to_string(), 1.5));
    }
    pic.marks.push(line(
        vec![
            fit.map(DVec2::new(lo.x - 1000.0, conv.world.ground_y)),
            fit.map(DVec2::new(hi.x + 1000.0, conv.world.ground_y)),
        ],
        "#888888",
        1.0,
    ));
    posed_marks(conv, &pose_at(conv, t), &fit, "#222222", "#aaaaaa", &mut pic.marks);
    for s in sketch.strokes().iter().filter(|s| s.layer == Layer::Foreground) {
        pic.marks.push(line(s.points().iter().map(|p| fit.map(p.pos)).collect(), &s.color.to_string(), 1.5));
    }
    pic
}

/// The clip played at `fps` for a page: each frame the character's strokes posed (bound as the
/// export binds them) in canvas px of the drawing, the nearest baked pose to each frame's time;
/// at most `most` frames (a longer clip gives its start).
#[must_use]
pub fn play_frames(conv: &Converted, fps: f64, most: usize) -> Vec<Vec<Vec<DVec2>>> {
    let Some(clip) = conv.clip.as_ref().filter(|c| !c.times.is_empty() && fps > 0.0) else {
        return Vec::new();
    };
    let duration = clip.times[clip.times.len() - 1];
    let count = ((duration * fps).floor() as usize + 1).min(most);
    (0..count)
        .map(|k| {
            conv.character
                .posed_strokes(&pose_at(conv, k as f64 / fps))
                .into_iter()
                .map(|pts| pts.into_iter().map(|p| conv.world.to_canvas(p)).collect())
                .collect()
        })
        .collect()
}

/// The view that frames every frame of the clip (canvas px).
#[must_use]
pub fn frame_view(conv: &Converted) -> (DVec2, DVec2) {
    let mut pts: Vec<DVec2> = conv.pen_path.iter().map(|p| p.0).collect();
    if let Some(c) = &conv.clip {
        for p in c.poses.iter().step_by(3) {
            for s in conv.character.posed_strokes(p) {
                pts.extend(s.iter().map(|&q| conv.world.to_canvas(q)));
            }
        }
    } else {
        for s in conv.character.posed_strokes(&conv.character.skeleton.rest_pose()) {
            pts.extend(s.iter().map(|&q| conv.world.to_canvas(q)));
        }
    }
    pts.push(DVec2::new(conv.world.start_x, conv.world.ground_y));
    let (lo, hi) = bbox(pts.into_iter());
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}
