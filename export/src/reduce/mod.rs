//! Key reduction, channel by channel. Each joint's rotation and the root's translation keep
//! only the keys that linear interpolation between their neighbours does not reproduce, within
//! a bound on where things end up: no joint, and no joint's furthest skinned vertex, moves
//! more than [`Tolerance::distance`] (0.5 mm) from where the unreduced motion puts it, at any
//! sample, for readers that slerp the keys as they are, that normalize them, or that
//! interpolate their components.
//!
//! First the channels are reduced from the root down, each within what the keys chosen above
//! it left of the bound, measured sample by sample, with key values free
//! within that. Where that cannot be done (a rotation not about one axis) or the rounding
//! took it over, each channel's angle bound is the distance bound over its lever (the longest
//! reach, along the bones, from the joint to anything it moves), shared out between the
//! channels that add up along a limb, with keys on the samples. Either way the whole reduced
//! motion is then measured against the unreduced one, joint by joint and sample by sample,
//! for each kind of reader; where it went over at a few samples it is mended there (keys at
//! those samples), and otherwise reduced again more tightly.
//!
//! The modules, in the order the reduction runs: `probes` (what the error is measured at,
//! and where the unreduced motion puts it), `band` and `budget` (the root-down reduction,
//! key values free within bands), `keys` (keys on the samples, within bounds shared out
//! along a limb, and what glTF-Transform's resample would drop), `snap` (the 16-bit grid),
//! `measure` (the reduced motion against the unreduced one, per kind of reader) and
//! `block` (one block's tries, mends and retries), all on `channel` (a reduced channel, and
//! the limits every part keeps).

mod band;
mod block;
mod budget;
mod channel;
mod keys;
mod measure;
pub(crate) mod probes;
mod snap;

pub use crate::scene::Tolerance;
pub use crate::spans::spans;
pub use channel::{Channel, Values, BLOCK, MAX_SPAN};
pub(crate) use snap::{grid_round, snap};

use crate::scene::{Animation, Primitive, Scene};
use block::Fit;
use glam::Vec3;
use probes::{furthest_vertices, levers, probes, truth, Still};

/// The animation's channels, reduced so that no joint and no skinned vertex strays more than
/// `tol.distance` from the unreduced motion at any sample; the error it measured is returned
/// beside them.
///
/// A long clip is reduced in blocks of [`BLOCK`] samples that share their end samples, where
/// every channel keeps a key. Each block's keys then depend on its own samples only (a shared
/// key snaps alike in both, from the same samples), so the cost grows with the clip's length
/// and no faster: each block is tried and measured on its own, and a block that misses the
/// bound is reduced again without the rest.
///
/// Under a tight bound (a few tenths of a millimetre) the rounding to 16-bit integers leaves
/// too little of it, and keys of their own times cost more than time tracks shared between
/// channels: where the reduced keys would take more bytes than those of a zero bound (which
/// hold any bound), those are taken instead. Only keys that take most of what every sample
/// would are weighed so.
///
/// `body` is the skinned mesh's triangles, as [`MeshNode::primitives`](crate::MeshNode::primitives)
/// makes them (the writer has them already): the error is measured at each joint's furthest
/// vertex.
#[must_use]
pub fn reduce_animation(
    scene: &Scene,
    body: &[Primitive],
    anim: &Animation,
    tol: Tolerance,
) -> (Vec<Channel>, f32) {
    let rest = scene.rest_world();
    let far = furthest_vertices(body, &rest);
    let (channels, err) = reduce_within(scene, &rest, &far, anim, tol);
    let exact = Tolerance { distance: 0.0, quantize: false };
    if tol != exact && 4 * key_bytes(&channels) > 3 * every_sample_bytes(anim) {
        let (exact_channels, exact_err) = reduce_within(scene, &rest, &far, anim, exact);
        if key_bytes(&exact_channels) < key_bytes(&channels) {
            return (exact_channels, exact_err);
        }
    }
    (channels, err)
}

/// The bytes of the channels' keys as written: each distinct time track once, and the values.
fn key_bytes(channels: &[Channel]) -> usize {
    let mut bytes = 0;
    for (i, c) in channels.iter().enumerate() {
        if !channels[..i].iter().any(|d| d.times == c.times) {
            bytes += 4 * c.times.len();
        }
        let value = match c.values {
            Values::Rotation(_) if c.quantized => 8,
            Values::Rotation(_) => 16,
            Values::Translation(_) => 12,
        };
        bytes += value * c.times.len();
    }
    bytes
}

/// The bytes of every sample of every channel as floats, on one shared time track.
fn every_sample_bytes(anim: &Animation) -> usize {
    let n = anim.times.len();
    n * (4 + 16 * anim.rotations.len() + 12 * anim.translations.len())
}

/// [`reduce_animation`] within `tol`, whatever the bytes, given the joints' rest places and
/// their furthest vertices.
fn reduce_within(
    scene: &Scene,
    rest: &[Vec3],
    far: &[Option<(f32, Vec3)>],
    anim: &Animation,
    tol: Tolerance,
) -> (Vec<Channel>, f32) {
    let lever = levers(scene, far, rest);
    let probes = probes(scene, far);
    let truth = truth(scene, anim, &probes);
    let still = Still::find(scene, &probes, &truth);
    let fit = Fit { scene, tol, lever: &lever, probes: &probes };
    if fit.bound() == 0.0 {
        // No bound leaves nothing to spend: what float arithmetic is off by already misses
        // it, so every try would miss and end in the bounds that hold by construction (keys
        // but where the samples repeat exactly). Those, at once.
        return fit.floats(anim, &truth, &still);
    }
    let n = anim.times.len();
    let blocks = blocks(n);
    // The blocks are independent of one another: each starts and ends on its samples.
    let fitted = crate::cores::map(blocks.len(), |b| {
        let (s, e) = blocks[b];
        if (s, e) == (0, n.saturating_sub(1)) {
            return fit.block(anim, &truth, &still);
        }
        let (t, o) = &truth;
        let sub_truth = (t[o[s]..o[e + 1]].to_vec(), o[s..=e + 1].iter().map(|x| x - o[s]).collect());
        fit.block(&slice(anim, s, e), &sub_truth, &still.slice(s, e))
    });
    let mut merged: Vec<Channel> = Vec::new();
    let mut worst = 0.0f32;
    for fitted in fitted {
        let Some((channels, err)) = fitted else {
            // The bounds that hold by construction, in floats, over the whole clip.
            return fit.floats(anim, &truth, &still);
        };
        worst = worst.max(err);
        if merged.is_empty() {
            merged = channels;
            continue;
        }
        // The block's first key is the last one's last, at the same sample.
        for (m, c) in merged.iter_mut().zip(channels) {
            m.quantized &= c.quantized;
            m.times.extend_from_slice(&c.times[1..]);
            match (&mut m.values, c.values) {
                (Values::Rotation(a), Values::Rotation(mut b)) => {
                    // Each block keeps its keys in one hemisphere from its own start, which can
                    // be the other one than where the last block's keys came to (the same
                    // turns, negated): then the whole block is negated, exactly the same
                    // turns, so that no reader interpolating components sees a sign flip.
                    if a.last().zip(b.first()).is_some_and(|(l, f)| l.dot(*f) < 0.0) {
                        b.iter_mut().for_each(|q| *q = -*q);
                    }
                    a.extend_from_slice(&b[1..]);
                }
                (Values::Translation(a), Values::Translation(b)) => a.extend_from_slice(&b[1..]),
                _ => unreachable!("the blocks' channels come in the same order"),
            }
        }
    }
    (merged, worst)
}

/// The blocks of a clip of `n` samples: inclusive sample ranges, each sharing its first
/// sample with the last of the one before; the last block takes in a remainder under half a
/// block.
fn blocks(n: usize) -> Vec<(usize, usize)> {
    let last = n.saturating_sub(1);
    let mut out = Vec::new();
    let mut s = 0;
    while s < last || out.is_empty() {
        let e = if last - s < BLOCK + BLOCK / 2 { last } else { s + BLOCK };
        out.push((s, e));
        s = e;
    }
    out
}

/// Samples `s..=e` of an animation, as an animation of their own.
fn slice(anim: &Animation, s: usize, e: usize) -> Animation {
    Animation {
        name: anim.name.clone(),
        times: anim.times[s..=e].to_vec(),
        keep: (s..=e).map(|k| anim.keep.get(k).copied().unwrap_or(false)).collect(),
        tolerance: anim.tolerance,
        rotations: anim.rotations.iter().map(|(j, q)| (*j, q[s..=e].to_vec())).collect(),
        translations: anim.translations.iter().map(|(j, v)| (*j, v[s..=e].to_vec())).collect(),
        extras: serde_json::Value::Null,
        clips: Vec::new(),
    }
}
