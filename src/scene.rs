//! From the rigged character, its clip and the world layers to the neutral export scene, in
//! glTF conventions: metres, +Y up, the character facing +Z. This is the one place the
//! character frame (x forward, y up, canvas px) becomes glTF's (X across, Y up, Z forward).

use crate::motion::Clip;
use crate::rig::{Character, Pose, Side, StrokeKind};
use crate::world::World;
use doodle_export::ribbon::PlaneStroke;
use doodle_export::scene::Tolerance;
use doodle_export::{Animation, Cut, Joint, Material, MeshNode, OrthoCamera, Ribbon, Scene};
use doodle_import::{Color, Layer};
use glam::{DVec2, Quat, Vec2, Vec3};

/// Where the animation's keys may fall.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Keys {
    /// On the whole frames of the clip's frame rate only, the clip a whole number of frames
    /// long: an application that samples at whole frames (Blender, game engines) loses
    /// nothing.
    #[default]
    Frames,
    /// Also on every stage boundary and between frames where the body turns fast.
    Adaptive,
}

/// Export settings.
#[derive(Clone, Debug)]
pub struct SceneOptions {
    /// The character's reference-pose height, sole to head top, metres. Default: 1.75.
    pub height: f64,
    /// How far reduced keys may move any joint or skinned vertex. Default: 0.5 mm, rotations
    /// as 16-bit integers where that holds.
    pub tolerance: Tolerance,
    /// Where the keys fall. Default: on whole frames.
    pub keys: Keys,
    /// Also one animation per recognized segment, cut on whole frames. Default: no.
    pub clips: bool,
    /// Also, for each run of two steps or more, one two-step walk cycle named `…-loop` that
    /// ends exactly as it starts and loops in place (with root motion: moving on by its
    /// stride each time round). Default: no.
    pub loops: bool,
    /// The `root` joint (there always) goes on the ground under `hips` and carries only the
    /// horizontal travel, for engines that extract root motion; else it carries the hips'
    /// whole translation, at the hip joint. Default: no.
    pub root_motion: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            height: 1.75,
            tolerance: Tolerance::default(),
            keys: Keys::default(),
            clips: false,
            loops: false,
            root_motion: false,
        }
    }
}

/// The character frame (px) to glTF metres, at depth `x_depth`.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Metres per canvas px.
    pub scale: f64,
}

impl Frame {
    /// A character-frame point (x forward, y up, px) at glTF depth `depth` (m).
    #[must_use]
    pub fn point(&self, p: DVec2, depth: f32) -> Vec3 {
        Vec3::new(depth, (p.y * self.scale) as f32, (p.x * self.scale) as f32)
    }

    /// A rotation by `angle` (counterclockwise in the character frame) as a glTF rotation
    /// about X: turning +Z (forward) toward +Y (up) is a negative turn about +X.
    #[must_use]
    pub fn rotation(angle: f64) -> Quat {
        Quat::from_rotation_x(-angle as f32)
    }
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

struct Materials(Vec<(Color, bool, Material)>);

impl Materials {
    fn get(&mut self, c: Color, far: bool) -> usize {
        if let Some(i) = self.0.iter().position(|m| m.0 == c && m.1 == far) {
            return i;
        }
        let k = if far { 0.65 } else { 1.0 };
        let color = [srgb_to_linear(c.r) * k, srgb_to_linear(c.g) * k, srgb_to_linear(c.b) * k, 1.0];
        let name = if far { format!("{c} far") } else { c.to_string() };
        self.0.push((c, far, Material { name, color }));
        self.0.len() - 1
    }
}

/// Builds the scene. `clip` is none for a sketch without a doodle: the character stands in its
/// reference pose. `world` holds the world layers, and places them.
#[must_use]
pub fn build(ch: &Character, clip: Option<&Clip>, world: &World, opts: &SceneOptions) -> Scene {
    let frame = Frame { scale: opts.height / ch.height.max(1e-9) };
    let sk = &ch.skeleton;
    // Near limbs toward −X, far limbs toward +X, the trunk between (formats.md §6).
    let side_depth = (0.06 * opts.height) as f32;
    let depth_of = |side: Option<Side>| match side {
        Some(Side::Near) => -side_depth,
        Some(Side::Far) => side_depth,
        None => 0.0,
    };
    let aim = rest_aims(ch);
    let joints: Vec<Joint> = sk
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let here = frame.point(n.rest, depth_of(n.id.side));
            let parent = n.parent.map(|p| {
                let pn = &sk.nodes[p];
                frame.point(pn.rest, depth_of(pn.id.side))
            });
            // In the parent's frame, which its rest rotation turned.
            let turned = Frame::rotation(n.parent.map_or(0.0, |p| aim[p])).inverse();
            Joint {
                name: n.id.to_string(),
                parent: n.parent,
                translation: turned * (here - parent.unwrap_or(Vec3::ZERO)),
                rotation: Frame::rotation(aim[i] - n.parent.map_or(0.0, |p| aim[p])),
            }
        })
        .collect();

    let mut materials = Materials(Vec::new());
    let tolerance = (0.2 * frame.scale) as f32;
    let mut ribbons = Vec::new();
    for s in &ch.strokes {
        // The stroke's depth: its main bone's side, annotations a little in front.
        let main = s.weights.first().map_or(0, |w| if w[0].1 >= w[1].1 { w[0].0 } else { w[1].0 });
        let mut depth = depth_of(sk.nodes[main].id.side);
        if let StrokeKind::Annotation(_) = s.kind {
            depth -= 0.002 * opts.height as f32;
        }
        if s.side == Side::Far {
            depth = depth.max(side_depth);
        }
        let stroke = PlaneStroke {
            points: s
                .rest
                .iter()
                .map(|p| Vec2::new((p.x * frame.scale) as f32, (p.y * frame.scale) as f32))
                .collect(),
            weights: s.weights.iter().map(|w| w.map(|(n, x)| (n as u16, x as f32))).collect(),
            width: (s.width * frame.scale) as f32,
            closed: s.closed,
            filled: s.filled,
        };
        ribbons.push(Ribbon { material: materials.get(s.color, s.side == Side::Far), depth, stroke });
    }
    let skinned = Some(MeshNode { name: doodle_export::names::BODY.to_string(), ribbons, tolerance });

    // World layers: static meshes in the canvas plane.
    let mut statics = Vec::new();
    for (layer, name, depth) in [
        (Layer::Background, "background", (0.5 * opts.height) as f32),
        (Layer::Water, "water", side_depth * 1.5),
        (Layer::Foreground, "foreground", -(0.5 * opts.height) as f32),
    ] {
        let mut ribbons = Vec::new();
        for s in world.strokes.iter().filter(|s| s.layer == layer) {
            let stroke = PlaneStroke {
                points: s
                    .points
                    .iter()
                    .map(|w| Vec2::new((w.x * frame.scale) as f32, (w.y * frame.scale) as f32))
                    .collect(),
                weights: Vec::new(),
                width: (s.width * frame.scale) as f32,
                closed: s.closed,
                filled: s.filled,
            };
            ribbons.push(Ribbon { material: materials.get(s.color, false), depth, stroke });
        }
        if !ribbons.is_empty() {
            statics.push(MeshNode { name: name.to_string(), ribbons, tolerance });
        }
    }

    let animation = clip.map(|c| {
        let mut a = animation(ch, &on_keys(c, opts.keys), &frame, &joints, opts.tolerance);
        if opts.clips || opts.loops {
            if opts.clips {
                a.clips = cuts(c, &a);
            }
            if opts.loops {
                a.clips.extend(cycles(ch, c, &a, opts.root_motion));
            }
            // Every channel keys the frames the clips are cut at: each clip then plays the
            // doodle's own keys, which the reduction measured, and nothing in between.
            // (By bisection: a long doodle has hundreds of cuts and thousands of samples.)
            for cut in &a.clips {
                for t in [cut.start, cut.end] {
                    let k = a.times.partition_point(|&x| x < t);
                    if a.times.get(k) == Some(&t) {
                        a.keep[k] = true;
                    }
                }
            }
        }
        a
    });
    let mut scene = Scene {
        joints,
        skinned,
        statics,
        materials: materials.0.into_iter().map(|m| m.2).collect(),
        animation,
        camera: None,
    };
    scene.camera = Some(camera(&scene, ch, clip, &frame));
    // A `root` joint over the skeleton, which carries the travel and the body's culling
    // bounds with it (formats.md §6).
    scene.with_root(opts.root_motion);
    scene
}

/// One clip per recognized segment, named by its number and what it is (`03-jump-forward`,
/// `01-tiptoe-step-forward`, `05-stand`), from the last sample at or before its start to the
/// first at or after its end: with keys on frames, whole frames.
fn cuts(clip: &Clip, anim: &Animation) -> Vec<Cut> {
    let times = &anim.times;
    if times.is_empty() {
        return Vec::new();
    }
    clip.segments
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let (start, end) = samples_around(times, s.start, s.end);
            let kind = s.kind.as_str().replace('_', "-");
            let mut name = format!("{:02}-", i + 1);
            if s.kind == crate::doodle::Kind::Step && s.style != crate::doodle::Style::Normal {
                name += &format!("{}-", s.style.as_str());
            }
            name += &kind;
            if s.kind != crate::doodle::Kind::Stand && s.kind != crate::doodle::Kind::StompInPlace {
                name += &format!("-{}", s.direction.as_str().replace('_', "-"));
            }
            let extras = serde_json::json!({
                "segment": i,
                "kind": s.kind.as_str(),
                "style": s.style.as_str(),
                "direction": s.direction.as_str(),
                "rotations": s.rotations,
                "start": start,
                "end": end,
                "fps": clip.fps,
            });
            Cut { name, start, end, extras, cycle: None }
        })
        .collect()
}

/// How far a walk cycle's last pose may be from its first, any joint relative to the hips,
/// as a share of the character's height: closing it spreads that over the cycle.
const CYCLE_MISMATCH: f64 = 0.04;

/// For each run of two steps or more of one style and direction, a walk cycle to loop: the
/// two neighbouring steps of the run (one with each foot) whose last pose is nearest their
/// first, when within [`CYCLE_MISMATCH`], closed so that the last pose is the first
/// (`Cycle`). A run that starts from a stand has no such pair until it is walking. Named by
/// the first step's number (`03-step-forward-loop`, Godot's loop suffix), after the
/// segments' clips.
fn cycles(ch: &Character, clip: &Clip, anim: &Animation, root_motion: bool) -> Vec<Cut> {
    use crate::doodle::Kind;
    let times = &anim.times;
    if times.is_empty() {
        return Vec::new();
    }
    let segs = &clip.segments;
    let same = |a: usize, b: usize| {
        segs[a].kind == Kind::Step
            && segs[b].kind == Kind::Step
            && segs[a].style == segs[b].style
            && segs[a].direction == segs[b].direction
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < segs.len() {
        let mut j = i;
        while j + 1 < segs.len() && same(j, j + 1) {
            j += 1;
        }
        let best = (i..j)
            .map(|a| (a, mismatch(ch, clip, segs[a].start, segs[a + 1].end)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .filter(|&(_, m)| segs[i].kind == Kind::Step && m <= CYCLE_MISMATCH * ch.height);
        if let Some((a, _)) = best {
            let (s0, s1) = (&segs[a], &segs[a + 1]);
            let (start, end) = samples_around(times, s0.start, s1.end);
            let mut name = format!("{:02}-", a + 1);
            if s0.style != crate::doodle::Style::Normal {
                name += &format!("{}-", s0.style.as_str());
            }
            name += &format!("step-{}-loop", s0.direction.as_str().replace('_', "-"));
            let extras = serde_json::json!({
                "segments": [a, a + 1],
                "kind": "step",
                "style": s0.style.as_str(),
                "direction": s0.direction.as_str(),
                "loop": true,
                "start": start,
                "end": end,
                "fps": clip.fps,
            });
            out.push(Cut {
                name,
                start,
                end,
                extras,
                cycle: Some(doodle_export::Cycle { travel: root_motion }),
            });
        }
        i = j + 1;
    }
    out
}

/// The last sample at or before `start` (s) and the first at or after `end`, at least one
/// sample later: a clip's ends (with keys on frames, whole frames). `times` is not empty.
fn samples_around(times: &[f32], start: f64, end: f64) -> (f32, f32) {
    let a = times.partition_point(|&t| f64::from(t) <= start + 1e-6).saturating_sub(1);
    let b = times.partition_point(|&t| f64::from(t) < end - 1e-6).min(times.len() - 1).max(a + 1);
    (times[a], times.get(b).copied().unwrap_or(times[times.len() - 1]))
}

/// The farthest any joint is, relative to the hips, between the poses at `t0` and `t1` (s).
fn mismatch(ch: &Character, clip: &Clip, t0: f64, t1: f64) -> f64 {
    let pose = |t: f64| {
        let k = clip.times.partition_point(|&x| x < t).min(clip.times.len().saturating_sub(1));
        clip.poses.get(k).map(|p| ch.skeleton.world(p))
    };
    let (Some(a), Some(b)) = (pose(t0), pose(t1)) else { return f64::INFINITY };
    let rel = |w: &[glam::DAffine2], i: usize| w[i].translation - w[0].translation;
    (0..a.len().min(b.len())).map(|i| rel(&a, i).distance(rel(&b, i))).fold(0.0, f64::max)
}

/// The clip's samples where `keys` lets keys fall: for [`Keys::Frames`], those on whole frames
/// (at their exact times), and a last one on the first whole frame at or after the clip's end,
/// holding its last pose.
fn on_keys(clip: &Clip, keys: Keys) -> std::borrow::Cow<'_, Clip> {
    if keys == Keys::Adaptive || !(clip.fps.is_finite() && clip.fps > 0.0) || clip.times.is_empty() {
        return std::borrow::Cow::Borrowed(clip);
    }
    let fps = clip.fps;
    let mut times = Vec::new();
    let mut poses = Vec::new();
    for (t, p) in clip.times.iter().zip(&clip.poses) {
        // Within the microsecond in which baking merges a stage boundary with a frame.
        let f = (t * fps).round();
        let on_frame = (t - f / fps).abs() < 2e-6 && times.last().is_none_or(|&l: &f64| f / fps > l + 1e-9);
        if on_frame {
            times.push(f / fps);
            poses.push(p.clone());
        }
    }
    let end = (clip.duration() * fps - 1e-6).ceil() / fps;
    if times.last().is_none_or(|&l| end > l + 1e-9) {
        times.push(end);
        poses.push(clip.poses.last().expect("not empty").clone());
    }
    std::borrow::Cow::Owned(Clip {
        times,
        poses,
        segments: clip.segments.clone(),
        stage_times: Vec::new(),
        fps,
    })
}

/// Each joint's rest orientation in the character frame (counterclockwise from up): the
/// direction to its child on the same side of the body (the spine for the hips, the neck for
/// the chest), so that its +Y points along its bone; a joint without a child keeps its
/// parent's.
fn rest_aims(ch: &Character) -> Vec<f64> {
    let sk = &ch.skeleton;
    let mut aim = vec![0.0; sk.nodes.len()];
    for (i, n) in sk.nodes.iter().enumerate() {
        let children: Vec<usize> = (0..sk.nodes.len()).filter(|&c| sk.nodes[c].parent == Some(i)).collect();
        let child = children.iter().find(|&&c| sk.nodes[c].id.side == n.id.side).or(children.first());
        let d = child.map(|&c| sk.nodes[c].rest - n.rest);
        aim[i] = match (d, n.parent) {
            (Some(d), _) if d.length() > 1e-9 => f64::atan2(-d.x, d.y),
            (_, Some(p)) => aim[p],
            _ => 0.0,
        };
    }
    aim
}

fn animation(ch: &Character, clip: &Clip, frame: &Frame, joints: &[Joint], tol: Tolerance) -> Animation {
    let sk = &ch.skeleton;
    let times: Vec<f32> = clip.times.iter().map(|&t| t as f32).collect();
    let n = sk.nodes.len();
    let animated: Vec<usize> =
        (0..n).filter(|&i| clip.poses.iter().any(|p: &Pose| p.angles[i].abs() > 1e-9)).collect();
    // Against the rest rotations: each joint's angle from its rest, plus its rest turn from
    // its parent's.
    let aim = rest_aims(ch);
    let rest = |i: usize| aim[i] - sk.nodes[i].parent.map_or(0.0, |p| aim[p]);
    let mut rotations: Vec<Vec<Quat>> = animated
        .iter()
        .map(|&i| clip.poses.iter().map(|p| Frame::rotation(p.angles[i] + rest(i))).collect())
        .collect();
    // Neighbouring quaternions in one hemisphere, so interpolation takes the short way.
    for ch in &mut rotations {
        for k in 1..ch.len() {
            if ch[k].dot(ch[k - 1]) < 0.0 {
                ch[k] = -ch[k];
            }
        }
    }
    let root_rest = joints[0].translation;
    let translations: Vec<Vec3> = clip
        .poses
        .iter()
        .map(|p| Vec3::new(root_rest.x, (p.root.y * frame.scale) as f32, (p.root.x * frame.scale) as f32))
        .collect();
    // Each time looked up among the stage times in order, not against every one of them: a
    // long clip has thousands of each.
    let mut stages = clip.stage_times.clone();
    stages.sort_by(f64::total_cmp);
    let keep: Vec<bool> = clip
        .times
        .iter()
        .map(|t| {
            let from = stages.partition_point(|s| *s < t - 2e-6);
            stages[from..].iter().take_while(|s| **s <= t + 2e-6).any(|s| (s - t).abs() < 1e-6)
        })
        .collect();
    // glTF key times are f32: two keys a few microseconds apart late in a long clip become one
    // time, and key times must increase strictly. Of such keys the first stays.
    let distinct: Vec<usize> = (0..times.len()).filter(|&k| k == 0 || times[k] > times[k - 1]).collect();
    let (times, keep): (Vec<f32>, Vec<bool>) = distinct.iter().map(|&k| (times[k], keep[k])).unzip();
    let rotations: Vec<Vec<Quat>> =
        rotations.iter().map(|ch| distinct.iter().map(|&k| ch[k]).collect()).collect();
    let translations: Vec<Vec3> = distinct.iter().map(|&k| translations[k]).collect();
    let segments: Vec<serde_json::Value> = clip
        .segments
        .iter()
        .map(|s| {
            serde_json::json!({
                "kind": s.kind.as_str(),
                "style": s.style.as_str(),
                "direction": s.direction.as_str(),
                "rotations": s.rotations,
                "start": (s.start * 1e6).round() / 1e6,
                "end": (s.end * 1e6).round() / 1e6,
            })
        })
        .collect();
    Animation {
        name: doodle_export::names::ANIMATION.to_string(),
        times,
        keep,
        tolerance: tol,
        rotations: animated.iter().copied().zip(rotations).collect(),
        translations: vec![(0, translations)],
        extras: serde_json::json!({ "segments": segments, "fps": clip.fps }),
        clips: Vec::new(),
    }
}

/// A side view from −X (the drawn side) that frames everything the animation shows.
fn camera(scene: &Scene, ch: &Character, clip: Option<&Clip>, frame: &Frame) -> OrthoCamera {
    let mut lo = Vec2::splat(f32::INFINITY);
    let mut hi = Vec2::splat(f32::NEG_INFINITY);
    let mut grow = |p: DVec2| {
        let q = Vec2::new((p.x * frame.scale) as f32, (p.y * frame.scale) as f32);
        lo = lo.min(q);
        hi = hi.max(q);
    };
    let rest = ch.skeleton.rest_pose();
    let poses: Vec<&Pose> = clip.map_or_else(|| vec![&rest], |c| c.poses.iter().step_by(3).collect());
    // The extremes, run by run on the cores there are: they are the same in any order, and
    // scaling and rounding keep their order, so a run's own are what its poses' give.
    const RUN: usize = 1024;
    let runs = doodle_export::cores::runs(poses.len(), RUN, |run| {
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for p in &poses[run] {
            ch.extent.grow(&ch.skeleton.skinning(p), &mut lo, &mut hi);
        }
        [lo, hi]
    });
    runs.into_iter().flatten().for_each(&mut grow);
    for m in &scene.statics {
        for p in m.primitives().iter().flat_map(|p| &p.positions) {
            lo = lo.min(Vec2::new(p.z, p.y));
            hi = hi.max(Vec2::new(p.z, p.y));
        }
    }
    let centre = (lo + hi) / 2.0;
    let half = ((hi - lo) / 2.0 * 1.1).max(Vec2::splat(0.1));
    // At least 16:9 wide: Blender's glTF import fits the larger magnification to the render's
    // width and keeps its 1920×1080, so a taller view (a flip in place) would lose its top and
    // bottom there. A wider one shows the same motion with room at the sides.
    let half = Vec2::new(half.x.max(half.y * 16.0 / 9.0), half.y);
    let distance = 10.0 + half.x.max(half.y);
    OrthoCamera {
        translation: Vec3::new(-distance, centre.y, centre.x),
        // Looking down local −Z: turn −Z to +X (about +Y by −90°); local +X becomes +Z.
        rotation: Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2),
        xmag: half.x,
        ymag: half.y,
        znear: 0.01,
        zfar: 2.0 * distance + 10.0,
    }
}
