//! The motion measures of issue 13, on an exported `.glb`, by a reader written from the glTF
//! 2.0 specification (§3.11 animations, §3.7.3 skins) with none of the project's own code:
//! the file is sampled at 60 fps with its own interpolation and skinned as glTF skins it.
//!
//! - *Contact*: a run of frames in which the ball (`toes.*`) or the tip (`toes_end.*`) of a
//!   foot is within 5 mm of its resting height (the 10th percentile of its height over the
//!   clip); *slide*: the horizontal path it travels inside one contact.
//! - *Limb speed*: how fast each joint's position relative to `hips` moves between frames.
//! - *Ground*: the lowest vertex of the skinned mesh `body`, at frame 0 and over the clip.
//!
//! `MEASURE_TRACE=JOINT` prints that joint's world position at every frame, to look at one
//! contact closely.

#![allow(dead_code)]

use glam::{Mat4, Quat, Vec3};

/// The measures of one file.
#[derive(Clone, Debug, Default)]
pub struct Measures {
    /// Longest horizontal travel of a toe joint inside one ground contact, metres, and the
    /// joint and time (s) where that contact starts.
    pub slide: (f64, String, f64),
    /// Fastest joint relative to the hips, m/s, with the joint and time (s).
    pub limb_speed: (f64, String, f64),
    /// Lowest skinned vertex of `body` at frame 0, metres (ground is 0).
    pub lowest_at_rest: f64,
    /// Lowest skinned vertex of `body` over the clip, metres, and the time (s).
    pub lowest: (f64, f64),
    /// Frames sampled.
    pub frames: usize,
}

/// How one channel's keys are read.
enum Interp {
    Step,
    Linear,
    Cubic,
}

struct Channel {
    node: usize,
    path: gltf::animation::Property,
    interp: Interp,
    times: Vec<f32>,
    /// Flattened outputs, 3 or 4 floats each (CUBICSPLINE: in-tangent, value, out-tangent).
    values: Vec<f32>,
}

impl Channel {
    fn width(&self) -> usize {
        if self.path == gltf::animation::Property::Rotation {
            4
        } else {
            3
        }
    }

    /// Value at `t`, as 3 or 4 floats, per the specification's interpolation rules.
    fn at(&self, t: f32) -> Vec<f32> {
        let w = self.width();
        let n = self.times.len();
        let cubic = matches!(self.interp, Interp::Cubic);
        let value = |k: usize| -> Vec<f32> {
            let base = if cubic { (3 * k + 1) * w } else { k * w };
            self.values[base..base + w].to_vec()
        };
        if t <= self.times[0] {
            return value(0);
        }
        if t >= self.times[n - 1] {
            return value(n - 1);
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let u = (t - t0) / dt;
        match self.interp {
            Interp::Step => value(k),
            Interp::Linear => {
                let (a, b) = (value(k), value(k + 1));
                if w == 4 {
                    let qa = Quat::from_xyzw(a[0], a[1], a[2], a[3]);
                    let qb = Quat::from_xyzw(b[0], b[1], b[2], b[3]);
                    let q = slerp(qa, qb, u);
                    vec![q.x, q.y, q.z, q.w]
                } else {
                    a.iter().zip(&b).map(|(x, y)| x + (y - x) * u).collect()
                }
            }
            Interp::Cubic => {
                let get = |k: usize, part: usize| -> Vec<f32> {
                    let base = (3 * k + part) * w;
                    self.values[base..base + w].to_vec()
                };
                let (p0, m0) = (get(k, 1), get(k, 2));
                let (p1, m1) = (get(k + 1, 1), get(k + 1, 0));
                let (u2, u3) = (u * u, u * u * u);
                let out: Vec<f32> = (0..w)
                    .map(|i| {
                        (2.0 * u3 - 3.0 * u2 + 1.0) * p0[i]
                            + (u3 - 2.0 * u2 + u) * dt * m0[i]
                            + (-2.0 * u3 + 3.0 * u2) * p1[i]
                            + (u3 - u2) * dt * m1[i]
                    })
                    .collect();
                if w == 4 {
                    let q = Quat::from_xyzw(out[0], out[1], out[2], out[3]).normalize();
                    vec![q.x, q.y, q.z, q.w]
                } else {
                    out
                }
            }
        }
    }
}

/// Spherical linear interpolation along the shorter arc, written out as the specification's
/// appendix gives it (not glam's).
fn slerp(a: Quat, b: Quat, u: f32) -> Quat {
    let mut d = a.dot(b);
    let b = if d < 0.0 {
        d = -d;
        -b
    } else {
        b
    };
    if d > 0.9995 {
        return (a + (b - a) * u).normalize();
    }
    let theta = d.acos();
    let s = theta.sin();
    a * ((1.0 - u) * theta).sin() / s + b * (u * theta).sin() / s
}

/// An accessor's elements as floats, read from the spec: floats as they are, normalized
/// integers as `max(c / (2^(n-1) - 1), -1)` (signed) or `c / (2^n - 1)` (unsigned).
fn floats(acc: &gltf::Accessor, bin: &[u8]) -> Vec<f32> {
    use gltf::accessor::DataType;
    let view = acc.view().expect("accessors have views");
    let w = acc.dimensions().multiplicity();
    let size = acc.data_type().size();
    let stride = view.stride().unwrap_or(size * w);
    let start = view.offset() + acc.offset();
    let mut out = Vec::with_capacity(acc.count() * w);
    for k in 0..acc.count() {
        for c in 0..w {
            let at = start + k * stride + size * c;
            let b = &bin[at..at + size];
            let x = match (acc.data_type(), acc.normalized()) {
                (DataType::F32, _) => f32::from_le_bytes(b.try_into().unwrap()),
                (DataType::I16, true) => (f32::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0),
                (DataType::U16, true) => f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
                (DataType::I8, true) => (f32::from(b[0] as i8) / 127.0).max(-1.0),
                (DataType::U8, true) => f32::from(b[0]) / 255.0,
                (other, normalized) => panic!("floats of {other:?} (normalized: {normalized})"),
            };
            out.push(x);
        }
    }
    out
}

/// An index accessor's indices.
fn indices(acc: &gltf::Accessor, bin: &[u8]) -> Vec<usize> {
    let view = acc.view().unwrap();
    let size = match acc.data_type() {
        gltf::accessor::DataType::U8 => 1,
        gltf::accessor::DataType::U16 => 2,
        gltf::accessor::DataType::U32 => 4,
        other => panic!("indices of {other:?}"),
    };
    let start = view.offset() + acc.offset();
    (0..acc.count())
        .map(|k| {
            let b = &bin[start + k * size..start + (k + 1) * size];
            b.iter().rev().fold(0usize, |v, &x| (v << 8) | usize::from(x))
        })
        .collect()
}

fn joints_u16(acc: &gltf::Accessor, bin: &[u8]) -> Vec<[usize; 4]> {
    let view = acc.view().unwrap();
    let size = match acc.data_type() {
        gltf::accessor::DataType::U8 => 1,
        gltf::accessor::DataType::U16 => 2,
        other => panic!("JOINTS_0 of {other:?}"),
    };
    let stride = view.stride().unwrap_or(4 * size);
    let start = view.offset() + acc.offset();
    (0..acc.count())
        .map(|k| {
            let mut j = [0usize; 4];
            for (c, slot) in j.iter_mut().enumerate() {
                let at = start + k * stride + size * c;
                *slot = if size == 1 {
                    usize::from(bin[at])
                } else {
                    usize::from(u16::from_le_bytes([bin[at], bin[at + 1]]))
                };
            }
            j
        })
        .collect()
}

/// A `.glb` read from the specification: its nodes, the first animation's channels and the
/// skinned body, ready to be posed at any time.
pub struct Read {
    names: Vec<Option<String>>,
    rest: Vec<(Vec3, Quat, Vec3)>,
    parent: Vec<Option<usize>>,
    channels: Vec<Channel>,
    /// Duration of the first animation, seconds.
    pub duration: f32,
    skin_joints: Vec<usize>,
    ibm: Vec<Mat4>,
    verts: Vec<(Vec3, [usize; 4], [f32; 4])>,
    /// The vertices no triangle uses, with their skin joints and weights.
    pub reach: Vec<(Vec3, [usize; 4], [f32; 4])>,
    /// Whether rotations are normalized once interpolated, as Blender's and Godot's importers
    /// do; else taken as they are (16-bit keys are a little off unit length).
    normalize: bool,
}

impl Read {
    /// Reads a `.glb` (its first animation).
    pub fn new(glb: &[u8]) -> Self {
        Self::animation(glb, 0)
    }

    /// Reads a `.glb`, its animation `index`.
    pub fn animation(glb: &[u8], index: usize) -> Self {
        let g = gltf::Gltf::from_slice(glb).expect("a glTF");
        let bin = g.blob.clone().expect("a .glb holds its buffer");
        let doc = &g.document;
        let nodes: Vec<gltf::Node> = doc.nodes().collect();
        let rest: Vec<(Vec3, Quat, Vec3)> = nodes
            .iter()
            .map(|n| {
                let (t, r, s) = n.transform().decomposed();
                (Vec3::from(t), Quat::from_array(r), Vec3::from(s))
            })
            .collect();
        let mut parent = vec![None; nodes.len()];
        for n in &nodes {
            for c in n.children() {
                parent[c.index()] = Some(n.index());
            }
        }
        let channels: Vec<Channel> = doc
            .animations()
            .nth(index)
            .map(|a| {
                a.channels()
                    .map(|c| {
                        let s = c.sampler();
                        Channel {
                            node: c.target().node().index(),
                            path: c.target().property(),
                            interp: match s.interpolation() {
                                gltf::animation::Interpolation::Step => Interp::Step,
                                gltf::animation::Interpolation::Linear => Interp::Linear,
                                gltf::animation::Interpolation::CubicSpline => Interp::Cubic,
                            },
                            times: floats(&s.input(), &bin),
                            values: floats(&s.output(), &bin),
                        }
                    })
                    .collect()
            })
            .unwrap_or_default();
        let duration = channels.iter().filter_map(|c| c.times.last().copied()).fold(0.0f32, f32::max);
        // The skinned body: positions, joints, weights, and the skin's joints and inverse binds.
        let body = nodes.iter().find(|n| n.name() == Some("body")).expect("a body node");
        let skin = body.skin().expect("body is skinned");
        let skin_joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        let ibm: Vec<Mat4> = floats(&skin.inverse_bind_matrices().expect("inverse binds"), &bin)
            .chunks(16)
            .map(Mat4::from_cols_slice)
            .collect();
        let mut verts: Vec<(Vec3, [usize; 4], [f32; 4])> = Vec::new();
        let mut reach: Vec<(Vec3, [usize; 4], [f32; 4])> = Vec::new();
        for p in body.mesh().expect("body has a mesh").primitives() {
            let pos = floats(&p.get(&gltf::Semantic::Positions).unwrap(), &bin);
            let js = joints_u16(&p.get(&gltf::Semantic::Joints(0)).unwrap(), &bin);
            let ws = floats(&p.get(&gltf::Semantic::Weights(0)).unwrap(), &bin);
            // The body is the vertices its triangles use: the two each primitive carries that
            // none uses mark how far it reaches, for engines' culling (formats.md §6).
            let mut used = vec![false; js.len()];
            for i in indices(&p.indices().expect("indexed triangles"), &bin) {
                used[i] = true;
            }
            for k in 0..js.len() {
                let into = if used[k] { &mut verts } else { &mut reach };
                into.push((
                    Vec3::new(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]),
                    js[k],
                    [ws[4 * k], ws[4 * k + 1], ws[4 * k + 2], ws[4 * k + 3]],
                ));
            }
        }
        Self {
            names: nodes.iter().map(|n| n.name().map(str::to_string)).collect(),
            rest,
            parent,
            channels,
            duration,
            skin_joints,
            ibm,
            verts,
            reach,
            normalize: false,
        }
    }

    /// The same, for a reader that normalizes each rotation once interpolated.
    #[allow(dead_code)]
    pub fn normalizing(mut self) -> Self {
        self.normalize = true;
        self
    }

    /// The node named `name`.
    pub fn named(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.as_deref() == Some(name))
    }

    /// The skin's joints: node index and name.
    pub fn joints(&self) -> Vec<(usize, String)> {
        self.skin_joints.iter().map(|&j| (j, self.names[j].clone().unwrap_or_else(|| "?".into()))).collect()
    }

    /// World transform of every node at `t` seconds.
    pub fn world_at(&self, t: f32) -> Vec<Mat4> {
        let mut trs = self.rest.clone();
        for c in &self.channels {
            let v = c.at(t);
            match c.path {
                gltf::animation::Property::Translation => trs[c.node].0 = Vec3::new(v[0], v[1], v[2]),
                gltf::animation::Property::Rotation => {
                    let q = Quat::from_xyzw(v[0], v[1], v[2], v[3]);
                    trs[c.node].1 = if self.normalize { q.normalize() } else { q };
                }
                gltf::animation::Property::Scale => trs[c.node].2 = Vec3::new(v[0], v[1], v[2]),
                gltf::animation::Property::MorphTargetWeights => {}
            }
        }
        let mut world: Vec<Option<Mat4>> = vec![None; trs.len()];
        fn resolve(
            i: usize,
            trs: &[(Vec3, Quat, Vec3)],
            parent: &[Option<usize>],
            w: &mut [Option<Mat4>],
        ) -> Mat4 {
            if let Some(m) = w[i] {
                return m;
            }
            let (t, r, s) = trs[i];
            let local = Mat4::from_scale_rotation_translation(s, r, t);
            let m = match parent[i] {
                Some(p) => resolve(p, trs, parent, w) * local,
                None => local,
            };
            w[i] = Some(m);
            m
        }
        (0..trs.len()).map(|i| resolve(i, &trs, &self.parent, &mut world)).collect()
    }

    /// Every vertex of the skinned body, skinned as glTF skins it, for the nodes' `world`
    /// transforms.
    pub fn skinned(&self, world: &[Mat4]) -> Vec<Vec3> {
        self.skin(&self.verts, world)
    }

    /// The body's vertices as the file holds them (at rest).
    pub fn rest_vertices(&self) -> Vec<Vec3> {
        self.verts.iter().map(|v| v.0).collect()
    }

    /// The vertices no triangle uses (how far the body reaches), skinned as glTF skins them.
    pub fn skinned_reach(&self, world: &[Mat4]) -> Vec<Vec3> {
        self.skin(&self.reach, world)
    }

    fn skin(&self, verts: &[(Vec3, [usize; 4], [f32; 4])], world: &[Mat4]) -> Vec<Vec3> {
        let joint_m: Vec<Mat4> =
            self.skin_joints.iter().zip(&self.ibm).map(|(&j, b)| world[j] * *b).collect();
        verts
            .iter()
            .map(|(v, j, w)| {
                let mut s = Mat4::ZERO;
                for c in 0..4 {
                    s += joint_m[j[c]] * w[c];
                }
                s.transform_point3(*v)
            })
            .collect()
    }
}

/// Reads a `.glb` and measures it.
pub fn measure_glb(glb: &[u8]) -> Measures {
    let read = Read::new(glb);
    let named = |name: &str| read.named(name);
    let duration = read.duration;
    let frames = (f64::from(duration) * 60.0).floor() as usize + 1;
    let world_at = |t: f32| read.world_at(t);
    let toes = ["toes_R", "toes_L", "toes_end_R", "toes_end_L"];
    let toe_nodes: Vec<usize> = toes.iter().map(|n| named(n).expect("toe joints")).collect();
    let hips = named("hips").expect("hips");
    let joint_names = read.joints();
    let mut toe_paths: Vec<Vec<Vec3>> = vec![Vec::with_capacity(frames); toes.len()];
    let mut m = Measures { frames, lowest: (f64::INFINITY, 0.0), ..Measures::default() };
    let mut prev_rel: Option<Vec<Vec3>> = None;
    let dt = 1.0 / 60.0;
    for f in 0..frames {
        let t = (f as f32 * dt as f32).min(duration);
        let world = world_at(t);
        for (k, &n) in toe_nodes.iter().enumerate() {
            toe_paths[k].push(world[n].w_axis.truncate());
        }
        if let Ok(j) = std::env::var("MEASURE_TRACE") {
            let p = world[named(&j).unwrap()].w_axis.truncate();
            let r = p - world[hips].w_axis.truncate();
            println!("trace {t:.3} {:.4} {:.4} {:.4}  rel {:.4} {:.4} {:.4}", p.x, p.y, p.z, r.x, r.y, r.z);
        }
        let hip = world[hips].w_axis.truncate();
        let rel: Vec<Vec3> = joint_names.iter().map(|(j, _)| world[*j].w_axis.truncate() - hip).collect();
        if let Some(p) = &prev_rel {
            for (k, (a, b)) in rel.iter().zip(p).enumerate() {
                let v = f64::from(a.distance(*b)) / dt;
                if v > m.limb_speed.0 {
                    m.limb_speed = (v, joint_names[k].1.clone(), f64::from(t));
                }
            }
        }
        prev_rel = Some(rel);
        let low = read.skinned(&world).iter().map(|v| f64::from(v.y)).fold(f64::INFINITY, f64::min);
        if f == 0 {
            m.lowest_at_rest = low;
        }
        if low < m.lowest.0 {
            m.lowest = (low, f64::from(t));
        }
    }
    for (k, path) in toe_paths.iter().enumerate() {
        let mut heights: Vec<f32> = path.iter().map(|p| p.y).collect();
        heights.sort_by(f32::total_cmp);
        let rest_h = heights[heights.len() / 10];
        let mut run_start: Option<usize> = None;
        let mut travel = 0.0f64;
        for f in 0..=path.len() {
            let in_contact = f < path.len() && path[f].y <= rest_h + 0.005;
            match (in_contact, run_start) {
                (true, None) => {
                    run_start = Some(f);
                    travel = 0.0;
                }
                (true, Some(_)) => {
                    let (a, b) = (path[f - 1], path[f]);
                    travel += f64::from(glam::Vec2::new(a.x - b.x, a.z - b.z).length());
                }
                (false, Some(s)) => {
                    if travel > m.slide.0 {
                        m.slide = (travel, toes[k].to_string(), s as f64 * dt);
                    }
                    run_start = None;
                }
                (false, None) => {}
            }
        }
    }
    m
}
