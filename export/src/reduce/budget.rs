//! The root-down reduction: each channel spends what the keys above it left of the bound.

use super::band::{band_fit, one_axis};
use super::channel::{chord_of, Channel, Values, MAX_KEY_TURN, RESAMPLE, TIGHT};
use super::keys::{
    fraction, lerp_reproduces, nlerp, resample_keys, rotations_hold, slerp_reproduces, Missed,
};
use super::probes::{probe_origins, Still};
use super::snap::{snap_targets, snap_toward};
use crate::scene::{Animation, Scene};
use glam::{Affine3A, Mat4, Quat, Vec3};

/// For each of `n` samples, the keys either side of it (indices into `kept`, the samples the
/// keys are at): the last at or before it and the one after, or the last key twice.
pub(super) fn between_keys(kept: &[usize], n: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
    let mut key = 0;
    (0..n).map(move |k| {
        while key + 2 < kept.len() && kept[key + 1] <= k {
            key += 1;
        }
        (key, (key + 1).min(kept.len() - 1))
    })
}

/// A point a channel moves, for [`reduce_budgeted`]: its place among a sample's probes, how
/// many channels share its bound, and the joint it is the place of (if it is one's).
pub(super) type Moved = (usize, f32, Option<usize>);

/// How much of the distance bound [`reduce_budgeted`] spends: the rest is for the rounding of
/// rotations to 16-bit integers and for readers that interpolate them component by component.
pub(super) const BUDGET: f32 = 0.86;

/// How much more than an even share of what is left a channel with channels below it takes:
/// what it leaves unspent (where its keys are exact) they take all the same, so the bound
/// holds whatever the shares, and a channel high up the body, whose keys are the most costly to
/// keep exact, takes more.
pub(super) const GREED: f32 = 2.0;

/// The animation's channels, reduced one after the other from the root down, each with bands
/// that spend what its ancestors' keys left of the bound: at each sample and for everything a
/// channel moves (the probes of the joints below it), the bound less how far the keys already
/// chosen above put it from the unreduced motion, shared out between this channel and the
/// channels below it on the way there, over how far the channel's turn moves it. How far they
/// put it is taken from where they put the frame the channel moves and how far they turn it
/// (turns about one axis adding as signed angles): what they did, not what could add up at
/// worst, is what the channels below share, so where a parent's keys are exact its children
/// may stray the more. The errors cannot then add up past the bound (but for rounding, which
/// [`BUDGET`] leaves room for). [`TIGHT`] times the bound holds for a joint that stands still,
/// as in [`reduce_with`](super::keys::reduce_with).
///
/// `None` where a rotation channel does not turn about one axis, or a joint comes before its
/// parent: [`reduce_with`](super::keys::reduce_with)'s shares then apply.
#[allow(clippy::too_many_arguments)]
pub(super) fn reduce_budgeted(
    scene: &Scene,
    anim: &Animation,
    probes: &[Vec<Vec3>],
    (truth, offsets): &(Vec<Vec3>, Vec<usize>),
    still: &Still,
    budget: f32,
    quantize: bool,
    resample: bool,
    protect: &Missed,
) -> Option<Vec<(Channel, Vec<usize>)>> {
    let joints = &scene.joints;
    let nj = joints.len();
    let times = &anim.times;
    let n = times.len();
    if n < 3 || joints.iter().enumerate().any(|(i, j)| j.parent.is_some_and(|p| p >= i)) {
        return None;
    }
    let mut rot_of = vec![None; nj];
    let mut tr_of = vec![None; nj];
    for (c, (j, _)) in anim.rotations.iter().enumerate() {
        *rot_of.get_mut(*j)? = Some(c);
    }
    for (c, (j, _)) in anim.translations.iter().enumerate() {
        *tr_of.get_mut(*j)? = Some(c);
    }
    let turns: Vec<(Vec3, Vec<f64>)> =
        anim.rotations.iter().map(|(_, qs)| one_axis(qs)).collect::<Option<_>>()?;
    // The axis every joint turns about, rest and motion, if they share one: then the frames'
    // turns from where they should be are about it too, and add as signed angles.
    let common = turns.first().map(|(axis, _)| *axis).filter(|axis| {
        turns.iter().all(|(a, _)| a.cross(*axis).length() < 1e-6)
            && joints.iter().all(|j| j.rotation.xyz().cross(*axis).length() < 1e-6)
    });
    let keep: Vec<bool> = (0..n).map(|k| anim.keep.get(k).copied().unwrap_or(false)).collect();
    let origin = probe_origins(probes);
    // Each joint's chain, root first; `below[i]` the joints it carries (itself among them).
    let chain = |mut i: usize| {
        let mut c = vec![i];
        while let Some(p) = joints[i].parent {
            c.push(p);
            i = p;
        }
        c.reverse();
        c
    };
    let chains: Vec<Vec<usize>> = (0..nj).map(chain).collect();
    let below: Vec<Vec<usize>> =
        (0..nj).map(|i| (0..nj).filter(|&d| chains[d].contains(&i)).collect()).collect();
    let children_of: Vec<Vec<usize>> = (0..nj)
        .map(|i| below[i].iter().copied().filter(|&q| joints[q].parent == Some(i)).collect())
        .collect();
    // The channels from joint `i` (its rotation if `rotation`, else its translation first) down
    // to the probe `p` of joint `q`: what still moves that probe once `i`'s channel is chosen.
    let sharing = |i: usize, rotation: bool, q: usize, p: usize| {
        let path = &chains[q][chains[q].iter().position(|&x| x == i).unwrap_or(0)..];
        let mut count = 0usize;
        for (step, &x) in path.iter().enumerate() {
            if tr_of[x].is_some() && (step > 0 || !rotation) {
                count += 1;
            }
            // A joint's turn moves its own probes but its own place.
            if rot_of[x].is_some() && (x != q || p > 0) {
                count += 1;
            }
        }
        count.max(1) as f32
    };
    // Per joint and channel kind (translation, rotation), what its channel moves: each probe's
    // place among a sample's probes, how many channels share it, and the joint it is the place
    // of (whose standing still tightens it).
    let moved: Vec<[Vec<Moved>; 2]> = (0..nj)
        .map(|i| {
            [false, true].map(|rotation| {
                below[i]
                    .iter()
                    .flat_map(|&q| (0..probes[q].len()).map(move |p| (q, p)))
                    .filter(|&(q, p)| !(rotation && q == i && p == 0))
                    .map(|(q, p)| (origin[q] + p, sharing(i, rotation, q, p), (p == 0).then_some(q)))
                    .collect()
            })
        })
        .collect();
    // The same, for the bands: the places of the points that share a bound alike, and apart
    // the joints whose standing still tightens it.
    type Grouped = Vec<(f32, Vec<usize>)>;
    let group = |m: &[Moved]| {
        let mut out: Grouped = Vec::new();
        for &(place, shared, _) in m {
            match out.iter_mut().find(|(s, _)| *s == shared) {
                Some((_, places)) => places.push(place),
                None => out.push((shared, vec![place])),
            }
        }
        out
    };
    let grouped: Vec<[Grouped; 2]> = moved.iter().map(|m| [group(&m[0]), group(&m[1])]).collect();
    let standing: Vec<[Vec<(usize, f32, usize)>; 2]> = moved
        .iter()
        .map(|m| m.clone().map(|m| m.into_iter().filter_map(|(p, s, j)| Some((p, s, j?))).collect()))
        .collect();
    let unreduced = |i: usize, k: usize| {
        let r = rot_of[i].map_or(joints[i].rotation, |c| anim.rotations[c].1[k]);
        let t = tr_of[i].map_or(joints[i].translation, |c| anim.translations[c].1[k]);
        (t, r)
    };
    let mut truth_world = vec![Affine3A::IDENTITY; nj * n];
    for k in 0..n {
        for i in 0..nj {
            let (t, r) = unreduced(i, k);
            let m = Affine3A::from_rotation_translation(r, t);
            truth_world[k * nj + i] = joints[i].parent.map_or(m, |p| truth_world[k * nj + p] * m);
        }
    }
    // Where the keys chosen so far put each joint's frame, for readers that slerp and for those
    // that interpolate rotations component by component.
    let mut fit_world = vec![Affine3A::IDENTITY; nj * n];
    let mut fit_world_nlerp = vec![Affine3A::IDENTITY; nj * n];
    // How far, at most, the keys chosen so far turn each joint's frame from where it should
    // be (the sum of its chain's turns from theirs), for the two kinds of reader.
    let mut turned = vec![[0.0f32; 2]; nj * n];
    let mut out = Vec::new();
    let u = |a: usize, b: usize, k: usize| fraction(times, a, b, k);
    for i in 0..nj {
        let parent =
            |w: &[Affine3A], k: usize| joints[i].parent.map_or(Affine3A::IDENTITY, |p| w[k * nj + p]);
        // The band a channel of joint `i` gets at sample `k`. What the keys above it already
        // cost at a point `x` is at most `off + turn * |x - at|`: `at` is where the frame it
        // moves (its parent's for a translation) puts a point it should put at `at`, `off`
        // how far off that is, and `turn` how far the frame is turned (for the two kinds of
        // reader). A rotation's error moves `x` by its angle times `|x - at|`.
        let band_at =
            |k: usize, at: Vec3, off: [f32; 2], turn: [f32; 2], rotation: bool, loose_floor: f32| {
                let spent = |reach: f32| (off[0] + turn[0].abs() * reach).max(off[1] + turn[1].abs() * reach);
                let lever = |reach: f32| if rotation { reach } else { 1.0 };
                let here = |shared: f32, reach: f32| {
                    ((budget - spent(reach)) / ((shared / GREED).max(1.0) * lever(reach))).max(0.0)
                };
                let sample = &truth[offsets[k]..];
                let mut loose = f32::INFINITY;
                // Of the points that share a bound alike, the furthest spends the most of it:
                // its band is the narrowest, exactly (every step of it is monotone).
                for (shared, places) in &grouped[i][usize::from(rotation)] {
                    let far = places.iter().map(|&p| sample[p].distance_squared(at)).fold(0.0, f32::max);
                    let reach = far.sqrt();
                    if lever(reach) >= 1e-6 {
                        loose = loose.min(here(*shared, reach));
                    }
                }
                let mut tight = loose;
                // What stands still shares its bound evenly (a channel that took more would
                // leave the ones below it less to hold it still with), and its floor: never
                // wider than its loose band.
                for &(place, shared, q) in &standing[i][usize::from(rotation)] {
                    if !still.joint[q][k] {
                        continue;
                    }
                    let reach = sample[place].distance(at);
                    let (spent, lever) = (spent(reach), lever(reach));
                    if lever < 1e-6 {
                        continue;
                    }
                    let even = ((budget - spent) / (shared * lever)).max(0.0);
                    tight =
                        tight.min(((TIGHT * budget - spent) / (shared * lever)).max(loose_floor.min(even)));
                }
                if loose.is_infinite() {
                    return (f32::INFINITY, false);
                }
                (tight, tight < loose)
            };
        let parent_turn = |k: usize| joints[i].parent.map_or([0.0; 2], |p| turned[k * nj + p]);
        let carries = below[i].len() > 1;
        let mut local_t: Vec<Vec3> = (0..n).map(|k| unreduced(i, k).0).collect();
        if let Some(c) = tr_of[i] {
            let vs = &anim.translations[c].1;
            let (bands, pinned): (Vec<f32>, Vec<bool>) = (0..n)
                .map(|k| {
                    // Measured from the parent's place.
                    let at = Vec3::from(parent(&truth_world, k).translation);
                    let off = [&fit_world, &fit_world_nlerp]
                        .map(|w| Vec3::from(parent(w, k).translation).distance(at));
                    band_at(k, at, off, parent_turn(k), false, 1.8 * RESAMPLE)
                })
                .unzip();
            // The components that move share the band; one that does not stays as it is (the
            // hips' travel over a root that carries it is nothing, exactly).
            let moves: [bool; 3] = std::array::from_fn(|c| vs.iter().any(|v| v[c] != vs[0][c]));
            let per = 1.0 / (moves.iter().filter(|&&m| m).count().max(1) as f64).sqrt();
            let per = moves.map(|m| if m { per } else { 0.0 });
            let y: Vec<[f64; 3]> = vs.iter().map(|v| v.to_array().map(f64::from)).collect();
            let (kept, values) = band_fit(
                times,
                &y,
                |k| per.map(|p| 0.999 * p * f64::from(bands[k].min(1.0))),
                &keep,
                &pinned,
                f64::INFINITY,
                |_, _, _, _| true,
            );
            let mut values: Vec<Vec3> =
                values.iter().map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32)).collect();
            let mut kept = kept;
            if resample {
                resample_keys(&mut kept, &mut values, times, &keep, protect, lerp_reproduces);
            }
            for (k, (a, b)) in between_keys(&kept, n).enumerate() {
                local_t[k] = values[a].lerp(values[b], u(kept[a], kept[b], k).clamp(0.0, 1.0));
            }
            let channel = Channel {
                joint: i,
                times: kept.iter().map(|&k| times[k]).collect(),
                values: Values::Translation(values),
                quantized: false,
            };
            out.push((channel, kept));
        }
        let mut local_r: Vec<Quat> = (0..n).map(|k| unreduced(i, k).1).collect();
        let mut local_r_nlerp = local_r.clone();
        if let Some(c) = rot_of[i] {
            let qs = &anim.rotations[c].1;
            let (axis, turn) = &turns[c];
            let (bands, pinned): (Vec<f32>, Vec<bool>) = (0..n)
                .map(|k| {
                    let at = parent(&truth_world, k).transform_point3(unreduced(i, k).0);
                    let off = [&fit_world, &fit_world_nlerp]
                        .map(|w| parent(w, k).transform_point3(local_t[k]).distance(at));
                    band_at(k, at, off, parent_turn(k), true, 2.0 * RESAMPLE)
                })
                .unzip();
            let chord = |k: usize| chord_of(bands[k].min(1.0));
            let rot = |a: f64| Quat::from_axis_angle(*axis, a as f32);
            let reproduces =
                |a: usize, b: usize, qa: Quat, qb: Quat| rotations_hold(qs, times, (a, qa), (b, qb), chord);
            let y: Vec<[f64; 1]> = turn.iter().map(|&a| [a]).collect();
            let (kept, angles) = band_fit(
                times,
                &y,
                |k| [0.98 * f64::from(bands[k].min(1.0))],
                &keep,
                &pinned,
                0.999 * f64::from(MAX_KEY_TURN),
                |a, b, va, vb| {
                    // Over a small turn a slerp is the line in angle the bands hold, and
                    // component-wise interpolation strays from it by `Δ³/250` at most: within
                    // the bands' margin, it needs no check.
                    let turn = (vb[0] - va[0]).abs();
                    let narrowest = (a + 1..b).map(|k| bands[k]).fold(f32::INFINITY, f32::min);
                    (turn <= f64::from(MAX_KEY_TURN) && turn.powi(3) / 250.0 <= 0.01 * f64::from(narrowest))
                        || reproduces(a, b, rot(va[0]), rot(vb[0]))
                },
            );
            let mut values: Vec<Quat> = angles.iter().map(|a| rot(a[0])).collect();
            for k in 1..values.len() {
                if values[k].dot(values[k - 1]) < 0.0 {
                    values[k] = -values[k];
                }
            }
            if quantize {
                // On the integer grid, each key the grid point that puts what the joint moves
                // nearest to where it should be, given the keys chosen above it: the channels
                // below then see the rounding as what it is and make up for it.
                for (j, &k) in kept.iter().enumerate() {
                    let (targets, count) =
                        snap_targets(scene, probes, &origin, &children_of[i], i, &truth[offsets[k]..]);
                    values[j] = snap_toward(
                        values[j],
                        &Mat4::from(parent(&fit_world, k)),
                        local_t[k],
                        &targets[..count],
                    );
                }
            }
            let mut kept = kept;
            if resample {
                // The channels below see what those drops cost.
                resample_keys(&mut kept, &mut values, times, &keep, protect, slerp_reproduces);
            }
            // What the keys do between them matters only to the joints this one carries.
            if carries {
                let unit: Vec<Quat> = values.iter().map(|q| q.normalize()).collect();
                for (k, (a, b)) in between_keys(&kept, n).enumerate() {
                    let (qa, qb) = (unit[a], unit[b]);
                    let t = u(kept[a], kept[b], k).clamp(0.0, 1.0);
                    local_r[k] = qa.slerp(qb, t);
                    local_r_nlerp[k] = nlerp(qa, if qa.dot(qb) < 0.0 { -qb } else { qb }, t);
                }
            }
            let channel = Channel {
                joint: i,
                times: kept.iter().map(|&k| times[k]).collect(),
                values: Values::Rotation(values),
                quantized: quantize,
            };
            out.push((channel, kept));
        }
        // Where the keys put a joint's frame and how far they turn it matter only to the
        // joints it carries.
        if !carries {
            continue;
        }
        for k in 0..n {
            let m = Affine3A::from_rotation_translation(local_r[k], local_t[k]);
            fit_world[k * nj + i] = parent(&fit_world, k) * m;
            let m = Affine3A::from_rotation_translation(local_r_nlerp[k], local_t[k]);
            fit_world_nlerp[k * nj + i] = parent(&fit_world_nlerp, k) * m;
            let should = unreduced(i, k).1;
            let up = joints[i].parent.map_or([0.0; 2], |p| turned[k * nj + p]);
            let turn = |q: Quat, up: f32| {
                let d = q * should.conjugate();
                let d = if d.w < 0.0 { -d } else { d };
                match common {
                    // About one axis the turns add as they are: some make up for others.
                    Some(axis) => up + 2.0 * d.xyz().dot(axis).atan2(d.w),
                    None => up + 2.0 * d.xyz().length().min(1.0).asin(),
                }
            };
            turned[k * nj + i] = [turn(local_r[k], up[0]), turn(local_r_nlerp[k], up[1])];
        }
    }
    // In [`reduce_with`](super::keys::reduce_with)'s order (the rotations', then the translations', each as the
    // animation has them), which the blocks' channels are merged in.
    let rank = |c: &Channel| match c.values {
        Values::Rotation(_) => rot_of[c.joint].unwrap_or(0),
        Values::Translation(_) => anim.rotations.len() + tr_of[c.joint].unwrap_or(0),
    };
    out.sort_by_key(|(c, _)| rank(c));
    Some(out)
}
