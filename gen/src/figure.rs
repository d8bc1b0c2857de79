//! Hand-drawn characters with known link labels and joint positions.

use super::hand::{Hand, Sample};
use super::Rng;
use doodle_import::Layer;
use glam::{DMat2, DVec2};
use motion_doodles::rig::LinkRole;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Link lengths in canvas px.
#[derive(Clone, Debug)]
pub struct Proportions {
    /// Head radius.
    pub head_radius: f64,
    /// Hip to neck.
    pub torso: f64,
    /// Shoulder to elbow.
    pub upper_arm: f64,
    /// Elbow to wrist.
    pub lower_arm: f64,
    /// Hip to knee.
    pub upper_leg: f64,
    /// Knee to ankle.
    pub lower_leg: f64,
    /// Ankle to toe.
    pub foot: f64,
}

impl Proportions {
    /// An ordinary cartoon figure with a torso of `torso` px.
    #[must_use]
    pub fn typical(torso: f64) -> Self {
        Self {
            head_radius: 0.3 * torso,
            torso,
            upper_arm: 0.55 * torso,
            lower_arm: 0.55 * torso,
            upper_leg: 0.62 * torso,
            lower_leg: 0.6 * torso,
            foot: 0.32 * torso,
        }
    }

    /// Varied proportions: long legs, big heads, short torsos and everything between.
    #[must_use]
    pub fn random(rng: &mut Rng) -> Self {
        let torso = rng.range(60.0, 110.0);
        let legs = rng.range(0.45, 1.1);
        let arms = rng.range(0.4, 0.75);
        Self {
            head_radius: torso * rng.range(0.2, 0.5),
            torso,
            upper_arm: torso * arms * rng.range(0.85, 1.15),
            lower_arm: torso * arms * rng.range(0.85, 1.15),
            upper_leg: torso * legs * rng.range(0.9, 1.1),
            lower_leg: torso * legs * rng.range(0.9, 1.1),
            foot: torso * rng.range(0.22, 0.4),
        }
    }

    /// Upper plus lower leg.
    #[must_use]
    pub fn leg(&self) -> f64 {
        self.upper_leg + self.lower_leg
    }
}

/// Link directions in radians. Limbs: the angle from straight down towards forward; torso and
/// head: the lean from straight up towards forward; foot: from horizontal-forward, toe up.
#[derive(Clone, Debug)]
pub struct Pose {
    /// Torso lean.
    pub torso: f64,
    /// Head lean.
    pub head: f64,
    /// Upper arm.
    pub upper_arm: f64,
    /// Lower arm.
    pub lower_arm: f64,
    /// Upper leg.
    pub upper_leg: f64,
    /// Lower leg.
    pub lower_leg: f64,
    /// Foot.
    pub foot: f64,
}

impl Pose {
    /// How people usually sketch a character: arm forward and bent, leg a little bent.
    #[must_use]
    pub fn sketchy() -> Self {
        Self {
            torso: 0.08,
            head: 0.1,
            upper_arm: 0.9,
            lower_arm: 1.6,
            upper_leg: 0.35,
            lower_leg: -0.1,
            foot: 0.05,
        }
    }

    /// A pose of the kind that breaks closest-link rules: the arm hanging down along the torso,
    /// the hand at the head, the hand at the knee, or the knee raised to the hand.
    #[must_use]
    pub fn hard(rng: &mut Rng) -> Self {
        let base = Self::random(rng);
        match rng.below(4) {
            // Arm hanging straight down beside the torso.
            0 => Self { upper_arm: rng.range(-0.1, 0.15), lower_arm: rng.range(-0.15, 0.25), ..base },
            // Hand to the face: upper arm forward and up, forearm folded back toward the head.
            1 => Self { upper_arm: rng.range(1.9, 2.3), lower_arm: rng.range(3.9, 4.3), ..base },
            // Hand on the knee.
            2 => Self {
                upper_arm: rng.range(0.3, 0.5),
                lower_arm: rng.range(0.6, 0.9),
                upper_leg: rng.range(0.9, 1.2),
                lower_leg: rng.range(0.0, 0.3),
                ..base
            },
            // Knee raised high, foot tucked under.
            _ => Self { upper_leg: rng.range(1.3, 1.7), lower_leg: rng.range(0.2, 0.6), ..base },
        }
    }

    /// The poses the paper's method gives up on (its §4: arms along the torso, hands near the
    /// head, raised knees), wider than [`Pose::hard`]: an arm within 40° of the torso, a
    /// forearm folded back to the head, a knee raised 60° to 100° with the shin hanging, lying
    /// forward or tucked back (seated on a chair or the floor, kneeling), the foot as an
    /// ankle holds it, and mixes of them. The
    /// torso leans a little; the placement turns the whole figure, up to upside down.
    #[must_use]
    pub fn failure(rng: &mut Rng) -> Self {
        let mut pose = Self::random(rng);
        pose.torso = rng.range(-0.35, 0.35);
        let arm = |pose: &mut Self, rng: &mut Rng| match rng.below(2) {
            // Along the torso, in front or behind, the forearm hanging or bent forward.
            0 => {
                pose.upper_arm = rng.range(-0.7, 0.7);
                pose.lower_arm = pose.upper_arm + rng.range(-0.3, 1.6);
            }
            // Up and forward, the forearm folded back towards the head.
            _ => {
                pose.upper_arm = rng.range(1.8, 2.9);
                pose.lower_arm = pose.upper_arm + rng.range(2.2, 2.7);
            }
        };
        let knee = |pose: &mut Self, rng: &mut Rng| {
            pose.upper_leg = rng.range(1.05, 1.75);
            pose.lower_leg = match rng.below(3) {
                // Seated on a chair: the shin hangs.
                0 => rng.range(-0.35, 0.35),
                // Seated on the floor, the leg out: the shin along the thigh, the foot up.
                1 => pose.upper_leg - rng.range(0.0, 0.5),
                // Kneeling or tucked: the shin back under the thigh.
                _ => pose.upper_leg - rng.range(1.9, 2.6),
            };
            // The foot as an ankle holds it: 70° to 130° forward of the shin (a standing
            // figure's is 90°), so that it points up when the shin lies forward.
            pose.foot = pose.lower_leg + rng.range(70f64.to_radians(), 130f64.to_radians()) - FRAC_PI_2;
        };
        match rng.below(3) {
            0 => arm(&mut pose, rng),
            1 => knee(&mut pose, rng),
            _ => {
                arm(&mut pose, rng);
                knee(&mut pose, rng);
            }
        }
        pose
    }

    /// A random pose in which no two connected links are near parallel and the limbs stay
    /// clear of the head and torso.
    #[must_use]
    pub fn random(rng: &mut Rng) -> Self {
        let upper_arm = rng.range(0.6, 1.5);
        let upper_leg = rng.range(0.25, 0.9);
        Self {
            torso: rng.range(-0.15, 0.25),
            head: rng.range(-0.2, 0.3),
            upper_arm,
            lower_arm: upper_arm + rng.range(0.45, 1.1) * if rng.chance(0.8) { 1.0 } else { -1.0 },
            upper_leg,
            lower_leg: upper_leg - rng.range(0.45, 1.0),
            foot: rng.range(-0.15, 0.2),
        }
    }
}

/// Where the figure goes on the canvas.
#[derive(Clone, Debug)]
pub struct Placement {
    /// The hip joint's canvas position.
    pub hip: DVec2,
    /// Rotation of the whole figure about the hip, radians (visually clockwise on screen).
    pub rotation: f64,
    /// Mirrored: the figure faces canvas −x.
    pub mirror: bool,
}

/// The joints of the drawn side, in canvas px.
#[derive(Clone, Debug, Default)]
pub struct Joints {
    /// Top of the torso, bottom of the head.
    pub neck: DVec2,
    /// Where the arm meets the torso.
    pub shoulder: DVec2,
    /// Elbow.
    pub elbow: DVec2,
    /// Free end of the arm.
    pub wrist: DVec2,
    /// Where the leg meets the torso.
    pub hip: DVec2,
    /// Knee.
    pub knee: DVec2,
    /// Ankle.
    pub ankle: DVec2,
    /// Free end of the foot.
    pub toe: DVec2,
    /// Free end of the head.
    pub head_top: DVec2,
}

impl Joints {
    /// Name and position, in the contract's order.
    #[must_use]
    pub fn named(&self) -> [(&'static str, DVec2); 9] {
        [
            ("neck", self.neck),
            ("shoulder", self.shoulder),
            ("elbow", self.elbow),
            ("wrist", self.wrist),
            ("hip", self.hip),
            ("knee", self.knee),
            ("ankle", self.ankle),
            ("toe", self.toe),
            ("head_top", self.head_top),
        ]
    }

    fn map(&self, f: impl Fn(DVec2) -> DVec2) -> Joints {
        Joints {
            neck: f(self.neck),
            shoulder: f(self.shoulder),
            elbow: f(self.elbow),
            wrist: f(self.wrist),
            hip: f(self.hip),
            knee: f(self.knee),
            ankle: f(self.ankle),
            toe: f(self.toe),
            head_top: f(self.head_top),
        }
    }
}

/// How the figure is drawn.
#[derive(Clone, Debug)]
pub struct Style {
    /// Chance that a link is drawn as an outline rather than a single line.
    pub outline_chance: f64,
    /// Draw bumps: a thumb, a belly, a nose.
    pub bumps: bool,
    /// Shuffle the stroke order and reverse some strokes.
    pub shuffle: bool,
    /// Add annotations (eye, mouth, belt, cuff, shoe).
    pub annotations: bool,
}

impl Default for Style {
    fn default() -> Self {
        Self { outline_chance: 0.3, bumps: false, shuffle: true, annotations: false }
    }
}

/// One generated stroke.
#[derive(Clone, Debug)]
pub struct GenStroke {
    /// Pen samples.
    pub samples: Vec<Sample>,
    /// Its layer.
    pub layer: Layer,
    /// For a skeleton stroke, the link it draws; for an annotation, the link it belongs to.
    pub link: Option<LinkRole>,
    /// CSS colour.
    pub color: &'static str,
    /// Width, px.
    pub width: f64,
}

/// A generated character.
#[derive(Clone, Debug)]
pub struct Figure {
    /// Its strokes, in drawing order.
    pub strokes: Vec<GenStroke>,
    /// Where the joints are.
    pub joints: Joints,
    /// Leg length (upper + lower), px.
    pub leg: f64,
    /// The lowest canvas y of the figure.
    pub lowest_y: f64,
}

fn down(a: f64) -> DVec2 {
    DVec2::new(a.sin(), a.cos())
}

fn up(a: f64) -> DVec2 {
    DVec2::new(a.sin(), -a.cos())
}

/// The unposed-figure joints with the hip at the origin, facing +x.
#[must_use]
pub fn local_joints(p: &Proportions, pose: &Pose) -> Joints {
    let hip = DVec2::ZERO;
    let neck = hip + p.torso * up(pose.torso);
    let shoulder = hip + 0.88 * p.torso * up(pose.torso);
    let elbow = shoulder + p.upper_arm * down(pose.upper_arm);
    let wrist = elbow + p.lower_arm * down(pose.lower_arm);
    let knee = hip + p.upper_leg * down(pose.upper_leg);
    let ankle = knee + p.lower_leg * down(pose.lower_leg);
    let toe = ankle + p.foot * DVec2::new(pose.foot.cos(), -pose.foot.sin());
    let head_top = neck + 2.0 * p.head_radius * up(pose.head);
    Joints { neck, shoulder, elbow, wrist, hip, knee, ankle, toe, head_top }
}

/// A slightly bowed line from `a` to `b`, overshooting or falling short at the ends.
/// A mark's path as drawn, and as the main generator first drew it.
type Drawn = (Vec<DVec2>, Option<Vec<DVec2>>);

fn line_path(a: DVec2, b: DVec2, rng: &mut Rng) -> Vec<DVec2> {
    let len = a.distance(b);
    let dir = (b - a) / len;
    let normal = dir.perp();
    let a = a - dir * len * rng.range(-0.04, 0.1);
    let b = b + dir * len * rng.range(-0.04, 0.1);
    let bow = len * rng.range(-0.04, 0.04);
    (0..=40)
        .map(|k| {
            let u = k as f64 / 40.0;
            a.lerp(b, u) + normal * bow * 4.0 * u * (1.0 - u)
        })
        .collect()
}

/// An elongated loop around the segment `a`–`b`, `width` across, about 1.05 turns.
fn outline_path(a: DVec2, b: DVec2, width: f64, belly: f64, rng: &mut Rng) -> Vec<DVec2> {
    let mid = (a + b) / 2.0;
    let len = a.distance(b);
    let dir = (b - a) / len;
    let normal = dir.perp();
    let semi_major = len / 2.0 * rng.range(0.98, 1.08);
    let start = rng.range(0.0, TAU);
    let turns = rng.range(1.0, 1.08);
    let n = 120;
    (0..=n)
        .map(|k| {
            let th = start + turns * TAU * k as f64 / n as f64;
            // Squarer than an ellipse, like a sketched sausage; the belly pushes one side out.
            let (c, s) = (th.cos(), th.sin());
            let x = c.signum() * c.abs().powf(0.7) * semi_major;
            let bulge = if s > 0.0 { 1.0 + belly * (1.0 - (2.0 * x / len).powi(2)).max(0.0) } else { 1.0 };
            let y = s.signum() * s.abs().powf(0.8) * width / 2.0 * bulge;
            mid + dir * x + normal * y
        })
        .collect()
}

/// The head: a loop through the neck and the head top, with an optional nose.
fn head_path(neck: DVec2, top: DVec2, nose: bool, facing: DVec2, rng: &mut Rng) -> Vec<DVec2> {
    let centre = (neck + top) / 2.0;
    let r = neck.distance(top) / 2.0;
    let axis = (top - neck) / (2.0 * r);
    let across = axis.perp();
    // Start near the neck and go round once.
    let start = rng.range(-0.4, 0.4);
    let squash = rng.range(0.85, 1.0);
    let turns = rng.range(1.0, 1.06);
    let n = 100;
    (0..=n)
        .map(|k| {
            let th = start + turns * TAU * k as f64 / n as f64;
            let mut p = centre - axis * r * th.cos() + across * r * squash * th.sin();
            if nose {
                let side = (p - centre).normalize_or_zero();
                let toward = side.dot(facing);
                if toward > 0.9 {
                    p += side * r * 0.35 * (toward - 0.9) / 0.1;
                }
            }
            p
        })
        .collect()
}

fn small_circle(c: DVec2, r: f64) -> Vec<DVec2> {
    (0..=24).map(|k| c + r * DVec2::from_angle(k as f64 * TAU / 24.0)).collect()
}

/// Draws a character.
pub fn figure(
    p: &Proportions,
    pose: &Pose,
    at: &Placement,
    style: &Style,
    hand: &Hand,
    rng: &mut Rng,
) -> Figure {
    let j = local_joints(p, pose);
    let rot = DMat2::from_angle(at.rotation);
    let mirror = if at.mirror { -1.0 } else { 1.0 };
    let place = |q: DVec2| at.hip + rot * DVec2::new(q.x * mirror, q.y);
    let facing = DVec2::X;
    let outline = |rng: &mut Rng| rng.chance(style.outline_chance);

    let mut links: Vec<(LinkRole, Vec<DVec2>)> = Vec::new();
    links.push((LinkRole::Head, head_path(j.neck, j.head_top, style.bumps, facing, rng)));
    let torso = if outline(rng) || style.bumps {
        let belly = if style.bumps { 0.35 } else { 0.0 };
        let mut path = outline_path(j.hip, j.neck, p.torso * 0.38, belly, rng);
        // The outline's belly side must face forward.
        let n = (j.neck - j.hip).perp();
        if n.dot(facing) < 0.0 {
            let mid = (j.hip + j.neck) / 2.0;
            let axis = (j.neck - j.hip).normalize();
            for q in &mut path {
                let d = *q - mid;
                *q = mid + axis * d.dot(axis) * 2.0 - d;
            }
        }
        path
    } else {
        line_path(j.hip, j.neck, rng)
    };
    links.push((LinkRole::Torso, torso));
    for (role, a, b, w) in [
        (LinkRole::UpperArm, j.shoulder, j.elbow, 0.22),
        (LinkRole::LowerArm, j.elbow, j.wrist, 0.2),
        (LinkRole::UpperLeg, j.hip, j.knee, 0.26),
        (LinkRole::LowerLeg, j.knee, j.ankle, 0.22),
        (LinkRole::Foot, j.ankle, j.toe, 0.35),
    ] {
        let mut path =
            if outline(rng) { outline_path(a, b, a.distance(b) * w, 0.0, rng) } else { line_path(a, b, rng) };
        if style.bumps && role == LinkRole::LowerArm {
            // A thumb: a short spur off the end of the hand.
            let dir = (b - a).normalize();
            let thumb = b - dir * 0.15 * a.distance(b) + (dir.perp() * -1.0 + dir) * 0.12 * a.distance(b);
            path.push(thumb);
            path.push(b);
        }
        links.push((role, path));
    }

    let mut strokes: Vec<GenStroke> = links
        .into_iter()
        .map(|(role, path)| GenStroke {
            samples: path.into_iter().map(|q| (q, 0.0)).collect(),
            layer: Layer::Skeleton,
            link: Some(role),
            color: "#222222",
            width: 2.5,
        })
        .collect();
    if style.shuffle {
        rng.shuffle(&mut strokes);
        for s in &mut strokes {
            if rng.chance(0.5) {
                s.samples.reverse();
            }
        }
    }
    // The marks vary as people draw them: where, how big, how square across their link (give
    // or take 25 degrees). That comes from a generator of their own, seeded by the figure; the
    // main one still draws each mark as it was first drawn (its path and its hand, thrown
    // away), so that every sketch drawn after a figure stays as it was.
    let mut jitter = Rng::new(j.hip.x.to_bits() ^ j.neck.y.to_bits().rotate_left(29));
    let mut legacy: Vec<Option<Vec<DVec2>>> = vec![None; strokes.len()];
    if style.annotations {
        let head_c = (j.neck + j.head_top) / 2.0;
        let r = p.head_radius;
        let up_axis = (j.head_top - j.neck).normalize();
        let fwd = -up_axis.perp();
        let fwd = if fwd.x < 0.0 { -fwd } else { fwd };
        let torso_dir = (j.neck - j.hip).normalize();
        let shin = (j.ankle - j.knee).normalize();
        let jr = &mut jitter;
        let tilt = |jr: &mut Rng, v: DVec2| DVec2::from_angle(jr.range(-0.44, 0.44)).rotate(v);
        let belt_c = j.hip + torso_dir * p.torso * jr.range(0.1, 0.3);
        let belt_half = p.torso * jr.range(0.18, 0.28);
        let half = tilt(jr, torso_dir.perp() * belt_half);
        // Laces on the instep: along the top of the foot, the side the shin rises from.
        let foot_dir = (j.toe - j.ankle).normalize();
        let instep = foot_dir.perp() * foot_dir.perp().dot(j.knee - j.ankle).signum();
        let laces = (jr.range(0.0, 0.15), jr.range(0.5, 0.7));
        let cuff = j.wrist + (j.elbow - j.wrist).normalize() * p.lower_arm * jr.range(0.12, 0.3);
        let cuff_len = p.lower_arm * jr.range(0.07, 0.13);
        let cuff_half = tilt(jr, (j.wrist - j.elbow).normalize().perp() * cuff_len);
        let eye = head_c + fwd * r * jr.range(0.3, 0.55) + up_axis * r * jr.range(0.1, 0.3);
        let eye_r = r * jr.range(0.08, 0.16);
        let mouth = (jr.range(-0.1, 0.1), jr.range(-0.08, 0.08));
        // A line mark as drawn, and as the main generator first drew it (same draws).
        let mut line = |(a, b): (DVec2, DVec2), (la, lb): (DVec2, DVec2)| {
            let first = line_path(la, lb, &mut rng.clone());
            (line_path(a, b, rng), Some(first))
        };
        let old_cuff = j.wrist + (j.elbow - j.wrist).normalize() * p.lower_arm * 0.2;
        let old_cuff_half = (j.wrist - j.elbow).normalize().perp() * p.lower_arm * 0.1;
        let old_belt = j.hip + torso_dir * p.torso * 0.15;
        let old_half = torso_dir.perp() * p.torso * 0.22;
        let annotations: [(LinkRole, &str, Drawn); 5] = [
            (
                LinkRole::Head,
                "#2255aa",
                (
                    small_circle(eye, eye_r),
                    Some(small_circle(head_c + fwd * r * 0.45 + up_axis * r * 0.2, r * 0.12)),
                ),
            ),
            (
                LinkRole::Head,
                "#aa2222",
                line(
                    (
                        head_c + fwd * r * (0.2 + mouth.0) - up_axis * r * (0.45 + mouth.1),
                        head_c + fwd * r * (0.6 + mouth.0) - up_axis * r * (0.35 + mouth.1),
                    ),
                    (
                        head_c + fwd * r * 0.2 - up_axis * r * 0.45,
                        head_c + fwd * r * 0.6 - up_axis * r * 0.35,
                    ),
                ),
            ),
            (
                LinkRole::Torso,
                "#2255aa",
                line((belt_c - half, belt_c + half), (old_belt - old_half, old_belt + old_half)),
            ),
            (
                LinkRole::LowerArm,
                "#2255aa",
                line(
                    (cuff - cuff_half, cuff + cuff_half),
                    (old_cuff - old_cuff_half, old_cuff + old_cuff_half),
                ),
            ),
            (
                LinkRole::Foot,
                "#aa2222",
                line(
                    (
                        j.ankle + (j.toe - j.ankle) * laces.0 + instep * p.foot * 0.08,
                        j.ankle + (j.toe - j.ankle) * laces.1 + instep * p.foot * 0.18,
                    ),
                    (
                        j.ankle - shin * p.foot * 0.05,
                        j.ankle + (j.toe - j.ankle) * 0.6 - shin * p.foot * 0.25,
                    ),
                ),
            ),
        ];
        for (role, color, (path, first)) in annotations {
            strokes.push(GenStroke {
                samples: path.into_iter().map(|q| (q, 0.0)).collect(),
                layer: Layer::Annotation,
                link: Some(role),
                color,
                width: 2.0,
            });
            legacy.push(first);
        }
    }
    // Place on the canvas, then time each stroke as a hand draws it, with pauses between.
    let mut t = 0.0;
    for (s, first) in strokes.iter_mut().zip(&legacy) {
        let path: Vec<DVec2> = s.samples.iter().map(|&(q, _)| place(q)).collect();
        let end = if let Some(first) = first {
            let first: Vec<DVec2> = first.iter().map(|&q| place(q)).collect();
            let drawn = hand.draw(&first, t, rng);
            let end = drawn.last().map_or(t, |x| x.1);
            s.samples = hand.draw_for(&path, t, end - t, 1.0, &mut jitter);
            end
        } else {
            s.samples = hand.draw(&path, t, rng);
            s.samples.last().map_or(t, |x| x.1)
        };
        t = end + rng.range(250.0, 700.0);
    }
    let joints = j.map(place);
    let lowest_y = strokes
        .iter()
        .filter(|s| s.layer == Layer::Skeleton)
        .flat_map(|s| s.samples.iter().map(|q| q.0.y))
        .fold(f64::NEG_INFINITY, f64::max);
    Figure { strokes, joints, leg: p.leg(), lowest_y }
}
