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

use crate::reduce::probes::{probe_origins, world_probes};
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
    // Each sample's span along the track, and the highest any sphere reaches: the spheres'
    // centres (and the root itself) carried through every sample as the key reduction
    // carries its probes.
    let mut centres: Vec<Vec<Vec3>> = vec![Vec::new(); n];
    centres[0].push(Vec3::ZERO);
    for &(j, c, _) in &spheres {
        centres[j].push(c);
    }
    let origin = probe_origins(&centres);
    let mut rot_of: Vec<Option<&Vec<glam::Quat>>> = vec![None; n];
    let mut tr_of: Vec<Option<&Vec<Vec3>>> = vec![None; n];
    for (j, qs) in a.rotations.iter().filter(|(j, _)| *j < n) {
        rot_of[*j] = Some(qs);
    }
    for (j, vs) in a.translations.iter().filter(|(j, _)| *j < n) {
        tr_of[*j] = Some(vs);
    }
    let mut top = rest_hi.y;
    let mut spans = Vec::with_capacity(a.times.len());
    let mut root = Vec::with_capacity(a.times.len());
    world_probes(
        scene,
        &centres,
        a.times.len(),
        None,
        |i, k| (tr_of[i].and_then(|v| v.get(k).copied()), rot_of[i].and_then(|q| q.get(k).copied())),
        |_, points| {
            let (mut z0, mut z1) = (f32::INFINITY, f32::NEG_INFINITY);
            for &(j, _, radius) in &spheres {
                let p = points[origin[j + 1] - 1];
                z0 = z0.min(p.z - radius);
                z1 = z1.max(p.z + radius);
                top = top.max(p.y + radius);
            }
            spans.push((z0, z1));
            root.push(points[origin[0]]);
        },
    );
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
