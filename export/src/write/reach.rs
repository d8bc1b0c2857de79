//! Where the body reaches over every animation a file holds, so that engines culling a skinned
//! mesh by bounds they take once still draw it at the far end of its walk.
//!
//! three.js culls each primitive of a skinned mesh by a sphere it computes once, from the
//! skinned vertices when first drawn, and moves only with the mesh's node; Babylon.js culls
//! by the box of the vertices at rest, moved with the skeleton root's parent. The Khronos
//! validator warns of any transform on a skinned mesh's node (a parent, its own, or an
//! animated one), and the travel cannot move the armature without leaving three.js behind, so
//! the bounds have to come from the vertices themselves: each primitive gets two vertices no
//! triangle uses, at opposite corners of the box the body fills over the whole motion, bound
//! to `root` alone. `root` never turns: it carries the travel, so these vertices ride along
//! high over the body, and they never come near the ground.

use crate::scene::{Primitive, Scene};
use glam::{Mat4, Vec3};

/// The two corners: over the highest point the body reaches, at the back end and at the
/// front end of where it goes along the track; at the middle of its depth. `origins` are where each
/// clip starts on the track (what cutting it took off the travel), in the order of
/// [`crate::Animation::clips`]. None without an animation (the body at rest is its own
/// bound), without a `root` joint, or when nothing is finite.
pub(super) fn reach(scene: &Scene, prims: &[Primitive], origins: &[f32]) -> Option<[Vec3; 2]> {
    let a = scene.animation.as_ref()?;
    if scene.joints.first()?.name != crate::names::ROOT || a.times.is_empty() {
        return None;
    }
    let rest = scene.rest_world_matrices();
    let n = scene.joints.len();
    // Per joint, a sphere in its own frame around every vertex it moves: a vertex skinned by
    // several joints lies in the hull of where each of them alone would put it, so in the
    // box of their spheres.
    let mut lo = vec![Vec3::splat(f32::INFINITY); n];
    let mut hi = vec![Vec3::splat(f32::NEG_INFINITY); n];
    let (mut rest_lo, mut rest_hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    let inverse: Vec<Mat4> = rest.iter().map(|m| m.inverse()).collect();
    let mut local: Vec<Vec<Vec3>> = vec![Vec::new(); n];
    for p in prims {
        for (k, v) in p.positions.iter().enumerate() {
            rest_lo = rest_lo.min(*v);
            rest_hi = rest_hi.max(*v);
            for c in 0..4 {
                let j = usize::from(p.joints[k][c]);
                if p.weights[k][c] > 0.0 && j < n {
                    let q = inverse[j].transform_point3(*v);
                    lo[j] = lo[j].min(q);
                    hi[j] = hi[j].max(q);
                    local[j].push(q);
                }
            }
        }
    }
    let spheres: Vec<(usize, Vec3, f32)> = (0..n)
        .filter(|&j| !local[j].is_empty())
        .map(|j| {
            let c = (lo[j] + hi[j]) / 2.0;
            (j, c, local[j].iter().map(|q| q.distance(c)).fold(0.0, f32::max))
        })
        .collect();
    // Each sample's span along the track, and the highest any sphere reaches.
    let mut top = rest_hi.y;
    let mut spans = Vec::with_capacity(a.times.len());
    let mut root = Vec::with_capacity(a.times.len());
    let mut world = vec![Mat4::IDENTITY; n];
    for i in 0..a.times.len() {
        let mut t: Vec<Vec3> = scene.joints.iter().map(|j| j.translation).collect();
        let mut r: Vec<glam::Quat> = scene.joints.iter().map(|j| j.rotation).collect();
        for (j, vs) in &a.translations {
            if let (Some(v), true) = (vs.get(i), *j < n) {
                t[*j] = *v;
            }
        }
        for (j, qs) in &a.rotations {
            if let (Some(q), true) = (qs.get(i), *j < n) {
                r[*j] = q.normalize();
            }
        }
        for (j, joint) in scene.joints.iter().enumerate() {
            let m = Mat4::from_rotation_translation(r[j], t[j]);
            world[j] = joint.parent.filter(|&p| p < j).map_or(m, |p| world[p] * m);
        }
        let (mut z0, mut z1) = (f32::INFINITY, f32::NEG_INFINITY);
        for &(j, c, radius) in &spheres {
            let p = world[j].transform_point3(c);
            z0 = z0.min(p.z - radius);
            z1 = z1.max(p.z + radius);
            top = top.max(p.y + radius);
        }
        spans.push((z0, z1));
        root.push(t[0]);
    }
    let span = |from: usize, to: usize| {
        spans[from..=to].iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), s| (a.min(s.0), b.max(s.1)))
    };
    let last = a.times.len() - 1;
    let (mut z0, mut z1) = span(0, last);
    // Where each animation starts the root, from its rest: an engine may take its bounds at
    // rest or at any animation's first frame, and the root takes these corners with it.
    let rest_root = scene.joints[0].translation;
    let mut starts = vec![Vec3::ZERO, root[0] - rest_root];
    let sample = |t: f32| a.times.partition_point(|&x| x < t - 1e-6).min(last);
    for (cut, origin) in a.clips.iter().zip(origins) {
        let (from, to) = (sample(cut.start), sample(cut.end));
        let (c0, c1) = span(from, to.max(from));
        z0 = z0.min(c0 - origin);
        z1 = z1.max(c1 - origin);
        starts.push(root[from] - Vec3::Z * *origin - rest_root);
    }
    let (d0, d1) = starts.iter().fold((Vec3::ZERO, Vec3::ZERO), |(a, b), d| (a.min(*d), b.max(*d)));
    // Both corners over the highest point, however low an animation starts the root: under
    // them the body's own vertices reach down to the ground.
    let (y, x) = (top - d0.y, (rest_lo.x + rest_hi.x) / 2.0);
    let corners = [Vec3::new(x, y, (z0 - d1.z).min(rest_lo.z)), Vec3::new(x, y, (z1 - d0.z).max(rest_hi.z))];
    corners.iter().all(|c| c.is_finite()).then_some(corners)
}
