//! Animations: each reduced channel's keys, their time tracks shared where they are the
//! same, and the clips cut from them.

use super::doc::{f32_bytes, min_max, Doc};
use super::text::shortest_floats;
use crate::reduce::{Channel, Values};
use glam::Quat;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::Index;

impl Doc {
    /// One animation of reduced channels: each channel's key times its own accessor, shared
    /// by the channels whose times are the same; all of them in one buffer view.
    pub(super) fn animation(&mut self, name: &str, channels: &[Channel], extras: &serde_json::Value) {
        use json::accessor::{ComponentType, Type};
        struct Data {
            bytes: Vec<u8>,
            count: usize,
            component: ComponentType,
            type_: Type,
            normalized: bool,
            bounds: Option<(serde_json::Value, serde_json::Value)>,
        }
        let mut data: Vec<Data> = Vec::new();
        let mut inputs: Vec<(&[f32], usize)> = Vec::new();
        let mut plan = Vec::new();
        for c in channels {
            let input = match inputs.iter().find(|(t, _)| *t == &c.times[..]) {
                Some((_, i)) => *i,
                None => {
                    data.push(Data {
                        bytes: f32_bytes(&c.times),
                        count: c.times.len(),
                        component: ComponentType::F32,
                        type_: Type::Scalar,
                        normalized: false,
                        bounds: Some(min_max(&c.times, 1)),
                    });
                    inputs.push((&c.times, data.len() - 1));
                    data.len() - 1
                }
            };
            let (output, path) = match &c.values {
                Values::Rotation(qs) => {
                    let v: Vec<f32> = qs.iter().flat_map(|q| q.to_array()).collect();
                    let bytes = if c.quantized {
                        v.iter()
                            .flat_map(|x| (crate::reduce::grid_round(x * 32767.0) as i16).to_le_bytes())
                            .collect()
                    } else {
                        f32_bytes(&v)
                    };
                    let component = if c.quantized { ComponentType::I16 } else { ComponentType::F32 };
                    (
                        Data {
                            bytes,
                            count: qs.len(),
                            component,
                            type_: Type::Vec4,
                            normalized: c.quantized,
                            bounds: None,
                        },
                        json::animation::Property::Rotation,
                    )
                }
                Values::Translation(ts) => {
                    let v: Vec<f32> = ts.iter().flat_map(|t| t.to_array()).collect();
                    (
                        Data {
                            bytes: f32_bytes(&v),
                            count: ts.len(),
                            component: ComponentType::F32,
                            type_: Type::Vec3,
                            normalized: false,
                            bounds: None,
                        },
                        json::animation::Property::Translation,
                    )
                }
            };
            data.push(output);
            plan.push((c.joint, input, data.len() - 1, path));
        }
        // One view, every accessor at a 4-byte aligned offset inside it.
        let mut bytes = Vec::new();
        let mut offsets = Vec::new();
        for d in &data {
            while bytes.len() % 4 != 0 {
                bytes.push(0);
            }
            offsets.push(bytes.len());
            bytes.extend_from_slice(&d.bytes);
        }
        let view = self.bin.push(&bytes, None);
        let first = self.root.accessors.len() as u32;
        for (d, offset) in data.into_iter().zip(offsets) {
            let (min, max) = d.bounds.map_or((None, None), |(a, b)| (Some(a), Some(b)));
            self.root.push(json::Accessor {
                buffer_view: Some(view),
                byte_offset: Some(USize64(offset as u64)),
                count: USize64(d.count as u64),
                component_type: Valid(json::accessor::GenericComponentType(d.component)),
                extensions: None,
                extras: None,
                type_: Valid(d.type_),
                min,
                max,
                name: None,
                normalized: d.normalized,
                sparse: None,
            });
        }
        let mut samplers = Vec::new();
        let mut out_channels = Vec::new();
        for (joint, input, output, path) in plan {
            samplers.push(json::animation::Sampler {
                extensions: None,
                extras: None,
                input: Index::new(first + input as u32),
                interpolation: Valid(json::animation::Interpolation::Linear),
                output: Index::new(first + output as u32),
            });
            out_channels.push(json::animation::Channel {
                sampler: Index::new(samplers.len() as u32 - 1),
                target: json::animation::Target {
                    extensions: None,
                    extras: None,
                    node: Index::new(joint as u32),
                    path: Valid(path),
                },
                extensions: None,
                extras: None,
            });
        }
        self.root.push(json::Animation {
            extensions: None,
            // Its numbers as the rest of the document's, for the text is written as it is.
            extras: {
                let mut extras = extras.clone();
                shortest_floats(&mut extras);
                serde_json::value::to_raw_value(&extras).ok()
            },
            channels: out_channels,
            name: Some(name.to_string()),
            samplers,
        });
    }
}

/// A cut's channels: each channel's keys from the cut's start to its end, times shifted so
/// that the cut starts at 0. Every channel keys the frames the clips are cut at (the scene
/// marks them to stay), so a clip plays the doodle's own keys, as measured; at an end that a
/// channel does not key, its value is the doodle's there, interpolated between its keys (and
/// put on the 16-bit grid where the channel is).
///
/// The clip starts at the origin: the travel (the translation along Z of the first joint that
/// has one, `hips`, or `root` with root motion) is taken from where the cut starts, so a clip looped or placed
/// alone does not snap back down the track. Returns the channels and that start, metres.
pub(super) fn cut_channels(
    anim: &crate::Animation,
    channels: &[Channel],
    cut: &crate::Cut,
) -> (Vec<Channel>, f32) {
    let sample =
        |t: f32| anim.times.partition_point(|&x| x < t - 1e-6).min(anim.times.len().saturating_sub(1));
    let (a, b) = (sample(cut.start), sample(cut.end));
    let (t0, t1) = (anim.times[a], anim.times[b]);
    let mut out = Vec::new();
    for c in channels.iter().filter(|c| !c.times.is_empty()) {
        // The keys within the cut, found by bisection: a long doodle has hundreds of cuts, and
        // each channel thousands of keys.
        let from = c.times.partition_point(|&x| x < t0);
        let inside = from..c.times.partition_point(|&x| x <= t1).max(from);
        let keyed_start = c.times.get(from) == Some(&t0);
        let keyed_end = !inside.is_empty() && c.times[inside.end - 1] == t1;
        // Where the doodle's keys put the channel at `t`: the span's ends and how far along.
        let span = |t: f32| {
            let k = c.times.partition_point(|&x| x <= t).clamp(1, c.times.len().max(2) - 1);
            let (ta, tb) = (c.times[k - 1], c.times.get(k).copied().unwrap_or(c.times[k - 1]));
            let u = if tb > ta { ((t - ta) / (tb - ta)).clamp(0.0, 1.0) } else { 0.0 };
            (k - 1, k.min(c.times.len() - 1), u)
        };
        let times = with_ends(
            (!keyed_start).then_some(0.0),
            c.times[inside.clone()].iter().map(|t| t - t0),
            (!keyed_end).then_some(t1 - t0),
        );
        let values = match &c.values {
            Values::Rotation(qs) => {
                let end = |t: f32| {
                    let (i, j, u) = span(t);
                    let q = qs[i].normalize().slerp(qs[j].normalize(), u);
                    if c.quantized {
                        crate::reduce::snap(q)
                    } else {
                        q.normalize()
                    }
                };
                let mut v = with_ends(
                    (!keyed_start).then(|| end(t0)),
                    qs[inside].iter().copied(),
                    (!keyed_end).then(|| end(t1)),
                );
                // Neighbours in one hemisphere.
                for k in 1..v.len() {
                    if v[k].dot(v[k - 1]) < 0.0 {
                        v[k] = -v[k];
                    }
                }
                Values::Rotation(v)
            }
            Values::Translation(vs) => {
                let end = |t: f32| {
                    let (i, j, u) = span(t);
                    vs[i].lerp(vs[j], u)
                };
                Values::Translation(with_ends(
                    (!keyed_start).then(|| end(t0)),
                    vs[inside].iter().copied(),
                    (!keyed_end).then(|| end(t1)),
                ))
            }
        };
        out.push(Channel { joint: c.joint, times, values, quantized: c.quantized });
    }
    let mut origin = 0.0;
    let travel = out.iter().filter(|c| matches!(c.values, Values::Translation(_))).map(|c| c.joint).min();
    for c in out.iter_mut().filter(|c| Some(c.joint) == travel) {
        if let Values::Translation(vs) = &mut c.values {
            origin = vs.first().map_or(0.0, |v| v.z);
            for v in vs {
                v.z -= origin;
            }
        }
    }
    if let Some(cycle) = cut.cycle {
        for c in &mut out {
            close_cycle(c, cycle.travel && Some(c.joint) == travel);
        }
    }
    (out, origin)
}

/// Bends a channel so that it ends as it starts: each key moved by its share of the way
/// through the clip of what separates the last key from the first (a translation by that
/// share of the difference, a rotation by that share of the turn), the last key made the
/// first exactly. With `keep_travel` the translation along Z (the root's travel) is left as
/// it is, for an engine to carry on by each time round.
fn close_cycle(c: &mut Channel, keep_travel: bool) {
    let (Some(&t0), Some(&t1)) = (c.times.first(), c.times.last()) else { return };
    let span = t1 - t0;
    if span <= 0.0 {
        return;
    }
    let share: Vec<f32> = c.times.iter().map(|t| (t - t0) / span).collect();
    match &mut c.values {
        Values::Translation(vs) => {
            let (Some(&first), Some(&last)) = (vs.first(), vs.last()) else { return };
            let mut gap = first - last;
            if keep_travel {
                gap.z = 0.0;
            }
            for (v, u) in vs.iter_mut().zip(&share) {
                *v += gap * *u;
            }
            if let Some(v) = vs.last_mut() {
                *v = if keep_travel { glam::Vec3::new(first.x, first.y, v.z) } else { first };
            }
        }
        Values::Rotation(qs) => {
            let (Some(&first), Some(&last)) = (qs.first(), qs.last()) else { return };
            let (first, last) = (first.normalize(), last.normalize());
            // The shorter way round.
            let mut turn = (first * last.inverse()).normalize();
            if turn.w < 0.0 {
                turn = -turn;
            }
            let n = qs.len();
            for (k, (q, u)) in qs.iter_mut().zip(&share).enumerate() {
                let bent = if k + 1 == n {
                    first
                } else {
                    (Quat::IDENTITY.slerp(turn, *u) * q.normalize()).normalize()
                };
                *q = if c.quantized { crate::reduce::snap(bent) } else { bent };
            }
            // Neighbours in one hemisphere, the first as it was.
            for k in 1..n {
                if qs[k].dot(qs[k - 1]) < 0.0 {
                    qs[k] = -qs[k];
                }
            }
        }
    }
}

/// `inside`, after `start` and before `end` where they are given.
pub(super) fn with_ends<T>(start: Option<T>, inside: impl Iterator<Item = T>, end: Option<T>) -> Vec<T> {
    start.into_iter().chain(inside).chain(end).collect()
}
