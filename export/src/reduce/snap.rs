//! Rotations on the grid of normalized 16-bit integers, snapped down each chain.

use super::channel::{between, Channel, Values};
use super::probes::probe_origins;
use crate::scene::{Animation, Scene};
use glam::{Mat4, Quat, Vec3};

/// Snaps a rotation to the grid of normalized 16-bit integers: of the grid points around it,
/// the one of length closest to one among those that turn no more than a step and a half
/// away.
pub(crate) fn snap(q: Quat) -> Quat {
    const S: f32 = 32767.0;
    let q = q.normalize();
    let base = q.to_array().map(|c| grid_round(c * S));
    let mut best = base;
    let mut best_err = f32::INFINITY;
    // The components that are not zero may each move one step either way.
    let live: Vec<usize> = (0..4).filter(|&c| base[c] != 0.0).collect();
    let tries = 3usize.pow(live.len() as u32);
    for t in 0..tries {
        let mut cand = base;
        let mut code = t;
        for &c in &live {
            cand[c] += (code % 3) as f32 - 1.0;
            code /= 3;
        }
        let v: Vec<f32> = cand.iter().map(|c| c / S).collect();
        let len = v.iter().map(|c| c * c).sum::<f32>().sqrt();
        let turn = between(Quat::from_xyzw(v[0], v[1], v[2], v[3]).normalize(), q);
        // Nearest in length among the points within one and a half grid steps of the
        // rotation, so that importers that do not normalize see a unit quaternion.
        let err = if turn <= 1.5 / S { (len - 1.0).abs() } else { 1.0 + turn };
        if err < best_err {
            best_err = err;
            best = cand;
        }
    }
    Quat::from_xyzw(best[0] / S, best[1] / S, best[2] / S, best[3] / S)
}

/// What [`snap_toward`] puts nearest for joint `i` (up to eight, and how many): each of its
/// `children` (its offset, and where the sample's probes put it) and its own probes past
/// its place, given `sample`, the probes of one sample.
pub(super) fn snap_targets(
    scene: &Scene,
    probes: &[Vec<Vec3>],
    origin: &[usize],
    children: &[usize],
    i: usize,
    sample: &[Vec3],
) -> ([(Vec3, Vec3); 8], usize) {
    let mut targets = [(Vec3::ZERO, Vec3::ZERO); 8];
    let mut count = 0;
    let locals = children
        .iter()
        .map(|&d| (scene.joints[d].translation, sample[origin[d]]))
        .chain(probes[i].iter().enumerate().skip(1).map(|(p, local)| (*local, sample[origin[i] + p])));
    for target in locals.take(targets.len()) {
        targets[count] = target;
        count += 1;
    }
    (targets, count)
}

/// Of the grid points of normalized 16-bit integers around `q` (each component rounded, and
/// one step either way) that a reader takes for a unit quaternion (length within 2e-5 of one)
/// and that turn at most a step and a half from it, the one that puts `targets` (offsets rigid
/// with the joint, and where each should end up) nearest, for the joint at `translation` in
/// `parent`; [`snap`]'s choice when there is none.
///
/// A grid step turns by a thirty-thousandth, over which the targets move linearly: an offset
/// `d` of the components turns the joint by `ω = 2 vec(d q*)` (its part along `q` only
/// rescales it), which moves a target at `v` (from the joint) by `ω × v`. Each grid point then
/// costs a few multiplications per target.
pub(super) fn snap_toward(q: Quat, parent: &Mat4, translation: Vec3, targets: &[(Vec3, Vec3)]) -> Quat {
    const S: f32 = 32767.0;
    let q = q.normalize();
    let qa = q.to_array();
    let base = qa.map(|c| grid_round(c * S));
    // Per target: how far it is from where it should be, and where it is from the joint.
    let n = targets.len().min(8);
    let mut off = [Vec3::ZERO; 8];
    let mut arm = [Vec3::ZERO; 8];
    let at = parent.transform_point3(translation);
    for (t, (local, want)) in targets.iter().take(n).enumerate() {
        arm[t] = parent.transform_vector3(q * *local);
        off[t] = at + arm[t] - *want;
    }
    // The turn, in the parent's frame, of a unit offset of each component: `vec(e_c q*)`
    // for the unit quaternion `e_c` of component `c`, twice over a grid step.
    let h = 2.0 / S;
    let [x, y, z, w] = qa;
    let turn = [
        Vec3::new(h * w, h * z, -(h * y)),
        Vec3::new(-(h * z), h * w, h * x),
        Vec3::new(h * y, -(h * x), h * w),
        Vec3::new(-(h * x), -(h * y), -(h * z)),
    ]
    .map(|v| parent.transform_vector3(v));
    // Lengths (squared, in grid steps) a reader takes for one.
    let (lo, hi) = (f64::from(S) * (1.0 - 2e-5), f64::from(S) * (1.0 + 2e-5));
    let (lo, hi) = (lo * lo, hi * hi);
    // A zero component stays zero; the others may move a step either way.
    let range = |c: usize| if base[c] == 0.0 { 0..=0 } else { -1..=1 };
    let mut best = None;
    let mut best_miss = f32::INFINITY;
    for s0 in range(0) {
        for s1 in range(1) {
            for s2 in range(2) {
                for s3 in range(3) {
                    let g =
                        [base[0] + s0 as f32, base[1] + s1 as f32, base[2] + s2 as f32, base[3] + s3 as f32];
                    let len2: f64 = g.iter().map(|&c| f64::from(c) * f64::from(c)).sum();
                    if !(lo..=hi).contains(&len2) {
                        continue;
                    }
                    // The turn from `q`, in steps: the part of the offset across `q`.
                    let d: [f32; 4] = std::array::from_fn(|c| g[c] - qa[c] * S);
                    let along: f32 = (0..4).map(|c| d[c] * qa[c]).sum();
                    if d.iter().map(|x| x * x).sum::<f32>() - along * along > 1.5 * 1.5 {
                        continue;
                    }
                    let omega = turn[0] * d[0] + turn[1] * d[1] + turn[2] * d[2] + turn[3] * d[3];
                    // The sum of lengths only grows: past the best so far, this point loses.
                    let mut miss = 0.0f32;
                    for t in 0..n {
                        miss += (off[t] + omega.cross(arm[t])).length();
                        if miss >= best_miss {
                            break;
                        }
                    }
                    if miss < best_miss {
                        best_miss = miss;
                        best = Some(g);
                    }
                }
            }
        }
    }
    best.map_or_else(|| snap(q), |g| Quat::from_array(g.map(|c| c / S)))
}

/// `x` rounded half away from zero, as [`f32::round`] rounds it, for a finite `x` under 2^23
/// across (a grid coordinate is at most 32,767): the truncation and its remainder are exact
/// there.
/// `f32::round` is a library call on the x86-64 baseline, which has no rounding instruction.
#[inline]
pub(crate) fn grid_round(x: f32) -> f32 {
    let t = x as i32 as f32;
    let rest = x - t;
    let r = if rest >= 0.5 {
        t + 1.0
    } else if rest <= -0.5 {
        t - 1.0
    } else {
        t
    };
    r.copysign(x)
}

/// Snaps the rotation keys to the grid of normalized 16-bit integers, down each chain in
/// time order: at each key, of the grid points around it, the one that puts the joint's
/// children and its own furthest vertex nearest to the unreduced motion, given the grid
/// points already chosen above it. Rounding errors then do not add up along a limb, and a
/// planted foot stays planted.
pub(super) fn snap_chains(
    scene: &Scene,
    anim: &Animation,
    channels: &mut [(Channel, Vec<usize>)],
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
) {
    let joints = &scene.joints;
    let nj = joints.len();
    let n = anim.times.len();
    let origin = probe_origins(probes);
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nj];
    for (i, j) in joints.iter().enumerate() {
        if let Some(p) = j.parent {
            children[p].push(i);
        }
    }
    let mut rot_of = vec![None; nj];
    let mut tr_of = vec![None; nj];
    for (c, (ch, _)) in channels.iter().enumerate() {
        match ch.values {
            Values::Rotation(_) => rot_of[ch.joint] = Some(c),
            Values::Translation(_) => tr_of[ch.joint] = Some(c),
        }
    }
    // The key at or after the current sample, per channel.
    let mut next = vec![0usize; channels.len()];
    let mut world = vec![Mat4::IDENTITY; nj];
    for k in 0..n {
        let t = anim.times[k];
        for c in 0..channels.len() {
            while channels[c].1.get(next[c]).is_some_and(|&s| s < k) {
                next[c] += 1;
            }
        }
        let value = |ch: &Channel, next: usize| -> (usize, usize, f32) {
            let b = next.min(ch.times.len() - 1);
            let a = if ch.times[b] > t && b > 0 { b - 1 } else { b };
            let span = ch.times[b] - ch.times[a];
            (a, b, if span > 0.0 { ((t - ch.times[a]) / span).clamp(0.0, 1.0) } else { 0.0 })
        };
        for i in 0..nj {
            let parent = joints[i].parent.map_or(Mat4::IDENTITY, |p| world[p]);
            let translation = tr_of[i].map_or(joints[i].translation, |c| {
                let (a, b, u) = value(&channels[c].0, next[c]);
                match &channels[c].0.values {
                    Values::Translation(v) => v[a].lerp(v[b], u),
                    Values::Rotation(_) => joints[i].translation,
                }
            });
            let rotation = match rot_of[i] {
                None => joints[i].rotation,
                Some(c) => {
                    let at_key = channels[c].1.get(next[c]) == Some(&k);
                    let (a, b, u) = value(&channels[c].0, next[c]);
                    let Values::Rotation(qs) = &mut channels[c].0.values else { unreachable!() };
                    if at_key {
                        // Where the joint's children and its furthest vertex end up, for a
                        // rotation `q`: parent * (translation + q * local).
                        let (targets, count) =
                            snap_targets(scene, probes, &origin, &children[i], i, &truth[offsets[k]..]);
                        let best = snap_toward(qs[b], &parent, translation, &targets[..count]);
                        qs[b] = best;
                        best.normalize()
                    } else {
                        qs[a].slerp(qs[b], u).normalize()
                    }
                }
            };
            world[i] = parent * Mat4::from_rotation_translation(rotation, translation);
        }
    }
    for (ch, _) in channels.iter_mut() {
        if let Values::Rotation(qs) = &mut ch.values {
            // A key no sample reached (none: every key is at a sample) would still be snapped.
            for q in qs.iter_mut() {
                let g = (*q * 32767.0).to_array().map(f32::round);
                if g.iter().zip(q.to_array()).any(|(g, c)| g / 32767.0 != c) {
                    *q = snap(*q);
                }
            }
            ch.quantized = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_rounding_is_f32_round_over_the_grid() {
        // Every half step of the grid either side of zero, the floats either side of each,
        // and a spread of fractions between.
        for k in -65_536i32..=65_536 {
            let x = k as f32 * 0.5;
            for v in [x, x.next_up(), x.next_down(), x + 0.123, x - 0.377] {
                assert_eq!(grid_round(v).to_bits(), v.round().to_bits(), "{v}");
            }
        }
        for v in [0.0f32, -0.0, 0.49999997, -0.49999997, 1e-30, -1e-30] {
            assert_eq!(grid_round(v).to_bits(), v.round().to_bits(), "{v}");
        }
    }

    #[test]
    fn snapped_rotations_are_near_unit_and_near_the_rotation() {
        for k in 0..2000 {
            let a = k as f32 * 0.0137;
            let q = Quat::from_rotation_x(a) * Quat::from_rotation_y(0.3 * (a * 1.7).sin());
            let s = snap(q);
            assert!((s.length() - 1.0).abs() < 2e-5, "{q} -> {s}: length {}", s.length());
            assert!(
                between(s.normalize(), q) <= 1.5 / 32767.0 + 1e-6,
                "{q} -> {s}: {}",
                between(s.normalize(), q) * 32767.0
            );
            for c in s.to_array() {
                assert_eq!((c * 32767.0).round() / 32767.0, c);
            }
        }
    }

    /// The linear search picks a grid point whose true miss (each grid point normalized and
    /// applied exactly) is as small as the best one's, within a tenth of a micrometre.
    #[test]
    fn the_linear_grid_search_finds_the_exact_best() {
        const S: f32 = 32767.0;
        for k in 0..300 {
            let a = k as f32 * 0.173;
            let q = Quat::from_rotation_z(a) * Quat::from_rotation_x(0.7 * (a * 0.61).sin());
            let parent =
                Mat4::from_rotation_translation(Quat::from_rotation_y(a * 0.3), Vec3::new(0.1, 0.9, -0.2));
            let translation = Vec3::new(0.0, 0.3, 0.05);
            let locals = [Vec3::new(0.0, -0.45, 0.0), Vec3::new(0.04, -0.2, 0.09)];
            // Where the targets should be: a little off the unsnapped rotation, as after the
            // errors of the joints above.
            let nudge = Vec3::new(1e-5, -2e-5, 1.5e-5) * (a.cos() + 0.2);
            let targets: Vec<(Vec3, Vec3)> =
                locals.iter().map(|l| (*l, parent.transform_point3(translation + q * *l) + nudge)).collect();
            let miss = |g: Quat| -> f32 {
                let g = g.normalize();
                targets.iter().map(|(l, w)| parent.transform_point3(translation + g * *l).distance(*w)).sum()
            };
            let base = q.to_array().map(|c| (c * S).round());
            let mut exact = f32::INFINITY;
            for code in 0..81usize {
                let g: [f32; 4] =
                    std::array::from_fn(|c| base[c] + (code / 3usize.pow(c as u32) % 3) as f32 - 1.0);
                // A zero component stays zero (a turn about one axis stays about it).
                let moves_zero = (0..4).any(|c| base[c] == 0.0 && g[c] != 0.0);
                let g = Quat::from_array(g.map(|c| c / S));
                if !moves_zero && (g.length() - 1.0).abs() <= 2e-5 && between(g.normalize(), q) <= 1.5 / S {
                    exact = exact.min(miss(g));
                }
            }
            let chosen = snap_toward(q, &parent, translation, &targets);
            for c in chosen.to_array() {
                assert_eq!((c * S).round() / S, c);
            }
            assert!((chosen.length() - 1.0).abs() <= 2e-5);
            assert!(miss(chosen) <= exact + 1e-7, "{k}: {} against {exact}", miss(chosen));
        }
    }
}
