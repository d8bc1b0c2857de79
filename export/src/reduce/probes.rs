//! What the error is measured at (each joint and its furthest vertex), and where the
//! unreduced motion puts it.

use super::channel::BLOCK;
use crate::scene::{Animation, Primitive, Scene};
use glam::{Affine3A, Quat, Vec3};

/// A joint that moves less than this between samples (metres) stands still there.
pub(super) const STILL: f32 = 1e-4;

/// Per joint, of the skinned mesh's triangles `body`, the vertex bound to it (with any
/// weight) that is furthest from it in the rest pose (`rest`, every joint's place): its
/// distance and its rest position.
pub(super) fn furthest_vertices(body: &[Primitive], rest: &[Vec3]) -> Vec<Option<(f32, Vec3)>> {
    let n = rest.len();
    let mut far: Vec<Option<(f32, Vec3)>> = vec![None; n];
    for p in body {
        for ((v, j), w) in p.positions.iter().zip(&p.joints).zip(&p.weights) {
            for c in 0..4 {
                let d = usize::from(j[c]);
                if w[c] > 0.0 && d < n {
                    let r = v.distance(rest[d]);
                    if far[d].is_none_or(|(best, _)| r > best) {
                        far[d] = Some((r, *v));
                    }
                }
            }
        }
    }
    far
}

/// Each joint's lever: the furthest, along the bones, that anything it moves (its descendant
/// joints and the skinned vertices they carry) can be from it.
pub(super) fn levers(scene: &Scene, far: &[Option<(f32, Vec3)>], rest: &[Vec3]) -> Vec<f32> {
    let mut lever: Vec<f32> = far.iter().map(|f| f.map_or(0.0, |(r, _)| r)).collect();
    for d in (0..lever.len()).rev() {
        if let Some(p) = scene.joints[d].parent {
            lever[p] = lever[p].max(rest[d].distance(rest[p]) + lever[d]);
        }
    }
    lever
}

/// What the error is measured at, per joint: the joint itself and, rigid with it, the skinned
/// vertex bound to it that is furthest from it (in the joint's rest frame).
pub(super) fn probes(scene: &Scene, far: &[Option<(f32, Vec3)>]) -> Vec<Vec<Vec3>> {
    let rest = scene.rest_world_matrices();
    far.iter()
        .zip(&rest)
        .map(|(f, m)| {
            std::iter::once(Vec3::ZERO).chain(f.map(|(_, v)| m.inverse().transform_point3(v))).collect()
        })
        .collect()
}

/// Where the bounds tighten: per joint, at each sample, whether its rotation (or translation)
/// moves a joint that stands still there in the unreduced motion, such as a planted foot.
#[derive(Clone)]
pub(super) struct Still {
    pub(super) rotation: Vec<Vec<bool>>,
    pub(super) translation: Vec<Vec<bool>>,
    /// Per joint, at each sample, whether it stands still itself.
    pub(super) joint: Vec<Vec<bool>>,
}

impl Still {
    /// Samples `s..=e` of it.
    pub(super) fn slice(&self, s: usize, e: usize) -> Self {
        let cut = |v: &Vec<Vec<bool>>| v.iter().map(|x| x[s..=e].to_vec()).collect();
        Self { rotation: cut(&self.rotation), translation: cut(&self.translation), joint: cut(&self.joint) }
    }

    /// A joint stands still at a sample where it moves less than [`STILL`] from the samples
    /// either side of it.
    pub(super) fn find(
        scene: &Scene,
        probes: &[Vec<Vec3>],
        (truth, offsets): &(Vec<Vec3>, Vec<usize>),
    ) -> Self {
        let nj = scene.joints.len();
        let n = offsets.len() - 1;
        let origin = probe_origins(probes);
        let at = |k: usize, i: usize| truth[offsets[k] + origin[i]];
        let mut out = Self {
            rotation: vec![vec![false; n]; nj],
            translation: vec![vec![false; n]; nj],
            joint: vec![vec![false; n]; nj],
        };
        for k in 0..n {
            for d in 0..nj {
                let before = k == 0 || at(k, d).distance(at(k - 1, d)) < STILL;
                let after = k + 1 == n || at(k, d).distance(at(k + 1, d)) < STILL;
                if n < 2 || !(before && after) {
                    continue;
                }
                out.translation[d][k] = true;
                out.joint[d][k] = true;
                let mut a = scene.joints[d].parent;
                while let Some(p) = a {
                    out.rotation[p][k] = true;
                    out.translation[p][k] = true;
                    a = scene.joints[p].parent;
                }
            }
        }
        out
    }
}

/// Where each joint's probes start among a sample's (one more entry: where they end).
pub(crate) fn probe_origins(probes: &[Vec<Vec3>]) -> Vec<usize> {
    let mut origin = vec![0; probes.len() + 1];
    for (i, p) in probes.iter().enumerate() {
        origin[i + 1] = origin[i] + p.len();
    }
    origin
}

/// Local transforms of every joint at each of the animation's sample times (those of `only`,
/// if given), by `sample`, folded into world positions of the probes and handed to `visit`
/// sample by sample.
pub(crate) fn world_probes(
    scene: &Scene,
    probes: &[Vec<Vec3>],
    n: usize,
    only: Option<&[bool]>,
    mut local: impl FnMut(usize, usize) -> (Option<Vec3>, Option<Quat>),
    mut visit: impl FnMut(usize, &[Vec3]),
) {
    let joints = &scene.joints;
    let mut world = vec![Affine3A::IDENTITY; joints.len()];
    let mut points = Vec::new();
    for k in 0..n {
        if only.is_some_and(|only| !only[k]) {
            continue;
        }
        points.clear();
        for (i, j) in joints.iter().enumerate() {
            let (t, r) = local(i, k);
            let m = Affine3A::from_rotation_translation(r.unwrap_or(j.rotation), t.unwrap_or(j.translation));
            world[i] = j.parent.map_or(m, |p| world[p] * m);
            points.extend(probes[i].iter().map(|p| world[i].transform_point3(*p)));
        }
        visit(k, &points);
    }
}

/// The unreduced motion's probes, sample after sample, and where each sample's start.
pub(super) fn truth(scene: &Scene, anim: &Animation, probes: &[Vec<Vec3>]) -> (Vec<Vec3>, Vec<usize>) {
    let n = anim.times.len();
    let nj = scene.joints.len();
    let mut rot_of: Vec<Option<&Vec<Quat>>> = vec![None; nj];
    let mut tr_of: Vec<Option<&Vec<Vec3>>> = vec![None; nj];
    for (j, qs) in &anim.rotations {
        rot_of[*j] = Some(qs);
    }
    for (j, vs) in &anim.translations {
        tr_of[*j] = Some(vs);
    }
    // In runs of a block's length, on the cores there are.
    let runs = crate::cores::runs(n, BLOCK, |run| {
        let s = run.start;
        let (mut truth, mut ends) = (Vec::new(), Vec::new());
        world_probes(
            scene,
            probes,
            run.len(),
            None,
            |i, k| (tr_of[i].map(|v| v[s + k]), rot_of[i].map(|q| q[s + k])),
            |_, p| {
                truth.extend_from_slice(p);
                ends.push(truth.len());
            },
        );
        (truth, ends)
    });
    let mut truth: Vec<Vec3> = Vec::with_capacity(runs.iter().map(|(t, _)| t.len()).sum());
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    for (t, ends) in runs {
        let base = truth.len();
        truth.extend_from_slice(&t);
        offsets.extend(ends.iter().map(|e| base + e));
    }
    (truth, offsets)
}
