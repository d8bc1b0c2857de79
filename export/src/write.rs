//! A [`Scene`] to glTF 2.0: the JSON document through `gltf-json`, the binary buffer laid out
//! with every view 4-byte aligned, and the `.glb` container.

use crate::reduce::{reduce_animation, Channel, Values};
use crate::scene::{MeshNode, Scene};
use glam::Quat;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::Index;
use serde::Serialize;
use std::collections::BTreeMap;

/// The name of the node that holds the character: the skeleton and the skinned mesh.
pub const ARMATURE: &str = "armature";

/// The generator string written into every file.
pub const GENERATOR: &str = concat!("motion-doodles ", env!("CARGO_PKG_VERSION"));

struct Bin {
    data: Vec<u8>,
    views: Vec<json::buffer::View>,
}

impl Bin {
    fn push(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> Index<json::buffer::View> {
        while self.data.len() % 4 != 0 {
            self.data.push(0);
        }
        let offset = self.data.len();
        self.data.extend_from_slice(bytes);
        self.views.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: None,
        });
        Index::new(self.views.len() as u32 - 1)
    }
}

fn f32_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn min_max(values: &[f32], width: usize) -> (serde_json::Value, serde_json::Value) {
    let mut lo = vec![f32::INFINITY; width];
    let mut hi = vec![f32::NEG_INFINITY; width];
    for chunk in values.chunks(width) {
        for (k, &x) in chunk.iter().enumerate() {
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    (serde_json::json!(lo), serde_json::json!(hi))
}

struct Doc {
    root: json::Root,
    bin: Bin,
}

impl Doc {
    #[allow(clippy::too_many_arguments)]
    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        target: Option<json::buffer::Target>,
        bounds: Option<(serde_json::Value, serde_json::Value)>,
    ) -> Index<json::Accessor> {
        let view = self.bin.push(bytes, target);
        let (min, max) = bounds.map_or((None, None), |(a, b)| (Some(a), Some(b)));
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: None,
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn floats(
        &mut self,
        v: &[f32],
        width: usize,
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> Index<json::Accessor> {
        use json::accessor::Type;
        let type_ = match width {
            1 => Type::Scalar,
            3 => Type::Vec3,
            4 => Type::Vec4,
            _ => Type::Mat4,
        };
        let b = bounds.then(|| min_max(v, width));
        self.accessor(&f32_bytes(v), v.len() / width, json::accessor::ComponentType::F32, type_, target, b)
    }

    /// One animation of reduced channels: each channel's key times its own accessor, shared
    /// by the channels whose times are the same; all of them in one buffer view.
    fn animation(&mut self, name: &str, channels: &[Channel], extras: &serde_json::Value) {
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
                        v.iter().flat_map(|x| ((x * 32767.0).round() as i16).to_le_bytes()).collect()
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

    fn mesh(&mut self, m: &MeshNode, skinned: bool, joint_count: usize) -> Index<json::Mesh> {
        use json::accessor::{ComponentType, Type};
        use json::buffer::Target;
        let mut primitives = Vec::new();
        for p in &m.primitives {
            // Only the vertices the triangles use, in the order they are first used.
            let mut new_index = vec![u32::MAX; p.positions.len()];
            let mut used = Vec::new();
            let indices: Vec<u32> = p
                .indices
                .iter()
                .map(|&i| {
                    let slot = &mut new_index[i as usize];
                    if *slot == u32::MAX {
                        *slot = used.len() as u32;
                        used.push(i as usize);
                    }
                    *slot
                })
                .collect();
            let pos: Vec<f32> = used.iter().flat_map(|&v| p.positions[v].to_array()).collect();
            let mut attributes = BTreeMap::new();
            attributes.insert(
                Valid(json::mesh::Semantic::Positions),
                self.floats(&pos, 3, Some(Target::ArrayBuffer), true),
            );
            if skinned {
                // Joint indices in bytes while the skin has at most 256 joints.
                let (bytes, component) = if joint_count <= 256 {
                    let b: Vec<u8> = used.iter().flat_map(|&v| p.joints[v].map(|j| j as u8)).collect();
                    (b, ComponentType::U8)
                } else {
                    let b = used.iter().flat_map(|&v| p.joints[v]).flat_map(u16::to_le_bytes).collect();
                    (b, ComponentType::U16)
                };
                let ja =
                    self.accessor(&bytes, used.len(), component, Type::Vec4, Some(Target::ArrayBuffer), None);
                attributes.insert(Valid(json::mesh::Semantic::Joints(0)), ja);
                // Weights as normalized 8-bit integers where they are on that grid (and sum to
                // 255), else 16-bit ones that sum to exactly 65535.
                let bytes: Option<Vec<u8>> = used
                    .iter()
                    .map(|&v| byte_weights(p.weights[v]))
                    .collect::<Option<Vec<_>>>()
                    .map(|w| w.concat());
                let (w, component) = match bytes {
                    Some(b) => (b, ComponentType::U8),
                    None => (
                        used.iter()
                            .flat_map(|&v| unit_weights(p.weights[v]))
                            .flat_map(u16::to_le_bytes)
                            .collect(),
                        ComponentType::U16,
                    ),
                };
                let wa =
                    self.accessor(&w, used.len(), component, Type::Vec4, Some(Target::ArrayBuffer), None);
                self.root.accessors[wa.value()].normalized = true;
                attributes.insert(Valid(json::mesh::Semantic::Weights(0)), wa);
            }
            // 16-bit indices where they fit: 65535 is the primitive restart value, never an
            // index.
            let (idx, component) = if used.len() <= 65535 {
                (
                    indices.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect::<Vec<u8>>(),
                    ComponentType::U16,
                )
            } else {
                (indices.iter().flat_map(|i| i.to_le_bytes()).collect(), ComponentType::U32)
            };
            let indices = self.accessor(
                &idx,
                indices.len(),
                component,
                Type::Scalar,
                Some(Target::ElementArrayBuffer),
                None,
            );
            primitives.push(json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: None,
                indices: Some(indices),
                material: Some(Index::new(p.material as u32)),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            });
        }
        self.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(m.name.clone()),
            primitives,
            weights: None,
        })
    }
}

/// A cut's channels: each channel's keys from the cut's start to its end, times shifted so
/// that the cut starts at 0. Every channel keys the frames the clips are cut at (the scene
/// marks them to stay), so a clip plays the doodle's own keys, as measured; at an end that a
/// channel does not key, its value is the doodle's there, interpolated between its keys (and
/// put on the 16-bit grid where the channel is).
fn cut_channels(anim: &crate::Animation, channels: &[Channel], cut: &crate::Cut) -> Vec<Channel> {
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
    out
}

/// `inside`, after `start` and before `end` where they are given.
fn with_ends<T>(start: Option<T>, inside: impl Iterator<Item = T>, end: Option<T>) -> Vec<T> {
    start.into_iter().chain(inside).chain(end).collect()
}

/// Weights as normalized 8-bit integers, when each is one exactly (within a millionth) and
/// they sum to 255.
fn byte_weights(w: [f32; 4]) -> Option<[u8; 4]> {
    let b = w.map(|x| (x * 255.0).round());
    let exact = w.iter().zip(&b).all(|(x, b)| (x * 255.0 - b).abs() < 255e-6 && (0.0..=255.0).contains(b));
    (exact && b.iter().sum::<f32>() == 255.0).then(|| b.map(|x| x as u8))
}

/// Weights summing to one as normalized 16-bit integers summing to exactly 65535: the
/// largest weight takes what rounding the others leaves.
fn unit_weights(w: [f32; 4]) -> [u16; 4] {
    let total: f32 = w.iter().map(|x| x.max(0.0)).sum();
    let scaled = w.map(|x| if total > 0.0 { (x.max(0.0) / total * 65535.0).round() as i64 } else { 0 });
    let mut out = scaled;
    let largest = (0..4).max_by_key(|&k| out[k]).unwrap_or(0);
    out[largest] = 65535 - (0..4).filter(|&k| k != largest).map(|k| out[k]).sum::<i64>();
    if total <= 0.0 {
        out = [65535, 0, 0, 0];
    }
    out.map(|x| x.clamp(0, 65535) as u16)
}

fn node(name: &str) -> json::Node {
    json::Node {
        camera: None,
        children: None,
        extensions: None,
        extras: None,
        matrix: None,
        mesh: None,
        name: Some(name.to_string()),
        rotation: None,
        scale: None,
        translation: None,
        skin: None,
        weights: None,
    }
}

/// The glTF JSON document and its binary buffer. `uri` names the buffer file for `.gltf`;
/// none for `.glb`.
#[must_use]
pub fn to_document(scene: &Scene, uri: Option<&str>) -> (json::Root, Vec<u8>) {
    let mut doc = Doc { root: json::Root::default(), bin: Bin { data: Vec::new(), views: Vec::new() } };
    doc.root.asset = json::Asset {
        generator: Some(GENERATOR.to_string()),
        version: "2.0".to_string(),
        ..Default::default()
    };
    doc.root.extensions_used = vec!["KHR_materials_unlit".to_string()];
    for m in &scene.materials {
        doc.root.push(json::Material {
            name: Some(m.name.clone()),
            double_sided: true,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(m.color),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(1.0),
                ..Default::default()
            },
            extensions: Some(json::extensions::material::Material {
                unlit: Some(json::extensions::material::Unlit {}),
            }),
            ..Default::default()
        });
    }
    // Joint nodes first, in scene order, so joint i is node i.
    let n = scene.joints.len();
    for j in &scene.joints {
        let mut nd = node(&j.name);
        nd.translation = Some(j.translation.to_array());
        if j.rotation != Quat::IDENTITY {
            nd.rotation = Some(json::scene::UnitQuaternion(j.rotation.normalize().to_array()));
        }
        doc.root.push(nd);
    }
    for (i, j) in scene.joints.iter().enumerate() {
        if let Some(p) = j.parent {
            doc.root.nodes[p].children.get_or_insert_with(Vec::new).push(Index::new(i as u32));
        }
    }
    // The skeleton is under one scene root of its own, the armature, so that moving the
    // character moves nothing else: the camera and the world layers are roots apart. The
    // skinned mesh is a root beside it, not inside: glTF skins it by its joints alone, and the
    // Khronos validator warns of a skinned mesh with a parent (Blender's importer parents it
    // to the armature object all the same).
    let mut character: Vec<Index<json::Node>> = Vec::new();
    if n > 0 {
        character.push(Index::new(0));
    }
    let mut body_node = None;
    if let Some(body) = &scene.skinned {
        // Inverse bind matrices: the inverse of each joint's world rest transform, with the
        // fourth row written exactly 0 0 0 1.
        let ibm: Vec<f32> = scene
            .rest_world_matrices()
            .iter()
            .flat_map(|m| {
                let mut c = m.inverse().to_cols_array();
                for k in [3, 7, 11] {
                    c[k] = 0.0;
                }
                c[15] = 1.0;
                c
            })
            .collect();
        let ibm = doc.floats(&ibm, 16, None, false);
        let skin = doc.root.push(json::Skin {
            extensions: None,
            extras: None,
            inverse_bind_matrices: Some(ibm),
            joints: (0..n as u32).map(Index::new).collect(),
            name: Some("armature".to_string()),
            skeleton: Some(Index::new(0)),
        });
        let mesh = doc.mesh(body, true, n);
        let mut nd = node(&body.name);
        nd.mesh = Some(mesh);
        nd.skin = Some(skin);
        body_node = Some(doc.root.push(nd));
    }
    let mut scene_nodes: Vec<Index<json::Node>> = Vec::new();
    if !character.is_empty() {
        let mut nd = node(ARMATURE);
        nd.children = Some(character);
        scene_nodes.push(doc.root.push(nd));
    }
    scene_nodes.extend(body_node);
    for m in &scene.statics {
        let mesh = doc.mesh(m, false, n);
        let mut nd = node(&m.name);
        nd.mesh = Some(mesh);
        scene_nodes.push(doc.root.push(nd));
    }
    if let Some(c) = &scene.camera {
        let cam = doc.root.push(json::Camera {
            name: Some("side".to_string()),
            orthographic: Some(json::camera::Orthographic {
                xmag: c.xmag,
                ymag: c.ymag,
                zfar: c.zfar,
                znear: c.znear,
                extensions: None,
                extras: None,
            }),
            perspective: None,
            type_: Valid(json::camera::Type::Orthographic),
            extensions: None,
            extras: None,
        });
        let mut nd = node("camera");
        nd.camera = Some(cam);
        nd.translation = Some(c.translation.to_array());
        nd.rotation = Some(json::scene::UnitQuaternion(c.rotation.normalize().to_array()));
        scene_nodes.push(doc.root.push(nd));
    }
    if let Some(a) = &scene.animation {
        let (channels, _) = reduce_animation(scene, a, a.tolerance);
        doc.animation(&a.name, &channels, &a.extras);
        for cut in &a.clips {
            doc.animation(&cut.name, &cut_channels(a, &channels, cut), &cut.extras);
        }
    }
    let scene_index = doc.root.push(json::Scene {
        extensions: None,
        extras: None,
        name: Some("scene".to_string()),
        nodes: scene_nodes,
    });
    doc.root.scene = Some(scene_index);
    let Doc { mut root, bin } = doc;
    let mut data = bin.data;
    while data.len() % 4 != 0 {
        data.push(0);
    }
    root.buffer_views = bin.views;
    root.buffers = vec![json::Buffer {
        byte_length: USize64(data.len() as u64),
        name: None,
        uri: uri.map(str::to_string),
        extensions: None,
        extras: None,
    }];
    (root, data)
}

/// A number that is an `f32` as the shortest decimal that reads back as it: the document's
/// values are `f32`s, which a conversion to JSON's doubles would print with nine digits more.
fn shortest(x: f64) -> f64 {
    let single = x as f32;
    if f64::from(single) == x {
        single.to_string().parse::<f64>().unwrap_or(x)
    } else {
        x
    }
}

/// [`shortest`], for every number in `v`.
fn shortest_floats(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) if n.is_f64() => {
            if let Some(short) = serde_json::Number::from_f64(shortest(n.as_f64().unwrap_or(0.0))) {
                *n = short;
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(shortest_floats),
        serde_json::Value::Object(o) => o.values_mut().for_each(shortest_floats),
        _ => {}
    }
}

/// A compact JSON formatter that writes every number as [`shortest`] has it, as `serde_json`
/// writes the document's value after [`shortest_floats`].
struct Shortest;

impl serde_json::ser::Formatter for Shortest {
    fn write_f32<W: ?Sized + std::io::Write>(&mut self, w: &mut W, v: f32) -> std::io::Result<()> {
        self.write_f64(w, f64::from(v))
    }

    fn write_f64<W: ?Sized + std::io::Write>(&mut self, w: &mut W, v: f64) -> std::io::Result<()> {
        serde_json::ser::CompactFormatter.write_f64(w, shortest(v))
    }
}

/// The document's first members, its accessors and animations: most of a long clip's document.
#[derive(serde::Serialize)]
struct Head<'a> {
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    accessors: &'a [json::Accessor],
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    animations: &'a [json::Animation],
}

/// The document's JSON, without the material properties that only repeat glTF's defaults
/// (which `gltf-json` writes all the same): opaque, no emission, fully rough.
///
/// Compact, its accessors and animations (tens of thousands of members with a clip per
/// segment) are written as they are, with [`Shortest`]'s numbers, and joined to the rest,
/// which goes by way of a `serde_json` value for [`shortest_floats`] and the defaults'
/// removal. Pretty, all of it goes that way (with the animations' extras laid out too).
fn document_bytes(mut root: json::Root, pretty: bool) -> Vec<u8> {
    if pretty {
        return rest_bytes(&root, true);
    }
    let accessors = std::mem::take(&mut root.accessors);
    let animations = std::mem::take(&mut root.animations);
    let mut out = Vec::new();
    Head { accessors: &accessors, animations: &animations }
        .serialize(&mut serde_json::Serializer::with_formatter(&mut out, Shortest))
        .expect("documents serialize");
    let rest = rest_bytes(&root, false);
    if out.len() <= 2 || rest.len() <= 2 {
        return if out.len() <= 2 { rest } else { out };
    }
    // `{…head…}` and `{…rest…}` as one object: the head without its closing brace, a comma,
    // the rest without its opening brace.
    out.pop();
    out.push(b',');
    out.extend_from_slice(&rest[1..]);
    out
}

/// [`document_bytes`] by way of a `serde_json` value.
fn rest_bytes(root: &json::Root, pretty: bool) -> Vec<u8> {
    let mut value = serde_json::to_value(root).expect("documents serialize");
    shortest_floats(&mut value);
    if let Some(materials) = value.get_mut("materials").and_then(serde_json::Value::as_array_mut) {
        for m in materials.iter_mut().filter_map(serde_json::Value::as_object_mut) {
            let default =
                |m: &serde_json::Map<String, serde_json::Value>, key: &str, v: serde_json::Value| {
                    m.get(key).is_some_and(|x| *x == v)
                };
            for (key, v) in [
                ("alphaMode", serde_json::json!("OPAQUE")),
                ("emissiveFactor", serde_json::json!([0.0, 0.0, 0.0])),
            ] {
                if default(m, key, v) {
                    m.remove(key);
                }
            }
            if let Some(pbr) = m.get_mut("pbrMetallicRoughness").and_then(serde_json::Value::as_object_mut) {
                if default(pbr, "roughnessFactor", serde_json::json!(1.0)) {
                    pbr.remove("roughnessFactor");
                }
            }
        }
    }
    if pretty { serde_json::to_vec_pretty(&value) } else { serde_json::to_vec(&value) }
        .expect("documents serialize")
}

/// A `.glb` file: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
#[must_use]
pub fn to_glb(scene: &Scene) -> Vec<u8> {
    let (root, bin) = to_document(scene, None);
    let mut json = document_bytes(root, false);
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// The bytes of a `.bin`, and the `.gltf` document (pretty JSON) that names it, for the name
/// it is given (see [`crate::write_gltf`]).
pub fn to_gltf(scene: &Scene) -> (impl FnOnce(&str) -> Vec<u8>, Vec<u8>) {
    let (mut root, bin) = to_document(scene, None);
    let document = move |bin_name: &str| {
        if let Some(b) = root.buffers.first_mut() {
            b.uri = Some(bin_name.to_string());
        }
        document_bytes(root, true)
    };
    (document, bin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Tolerance;
    use crate::scene::{Animation, Cut, Joint, Material};
    use glam::Vec3;

    /// Two joints, a material, and a swinging animation cut in two, with numbers in the
    /// extras that are `f32`s and ones that are not.
    fn swinging() -> Scene {
        let n = 90;
        let times: Vec<f32> = (0..n).map(|k| k as f32 / 60.0).collect();
        let turn = |k: usize| Quat::from_rotation_x((k as f32 * 0.09).sin() * 0.8);
        let cut = |name: &str, start: f32, end: f32| Cut {
            name: name.to_string(),
            start,
            end,
            extras: serde_json::json!({ "start": start, "end": end, "fps": 60.0, "third": 1.0 / 3.0 }),
        };
        Scene {
            joints: vec![
                Joint {
                    name: "hips".into(),
                    parent: None,
                    translation: Vec3::new(0.0, 1.0, 0.0),
                    rotation: Quat::IDENTITY,
                },
                Joint {
                    name: "spine".into(),
                    parent: Some(0),
                    translation: Vec3::new(0.0, 0.3, 0.0),
                    rotation: Quat::IDENTITY,
                },
            ],
            skinned: None,
            statics: Vec::new(),
            materials: vec![Material { name: "ink".into(), color: [0.1, 0.2, 0.3, 1.0] }],
            animation: Some(Animation {
                name: "doodle".into(),
                times: times.clone(),
                keep: vec![false; n],
                tolerance: Tolerance::default(),
                rotations: vec![(1, (0..n).map(turn).collect())],
                translations: vec![(0, times.iter().map(|t| Vec3::new(0.0, 1.0, 0.7 * t)).collect())],
                extras: serde_json::json!({ "segments": [{ "start": 0.0, "end": 0.7 }], "fps": 60.0 }),
                clips: vec![cut("01-step", 0.0, times[41]), cut("02-step", times[41], times[n - 1])],
            }),
            camera: None,
        }
    }

    /// The compact document, its accessors and animations written straight and joined to the
    /// rest, is byte for byte the document all of it by way of a `serde_json` value.
    #[test]
    fn the_joined_document_is_the_document_by_way_of_a_value() {
        let (root, _) = to_document(&swinging(), None);
        assert!(!root.accessors.is_empty() && root.animations.len() == 3);
        let joined = document_bytes(root.clone(), false);
        let whole = rest_bytes(&root, false);
        assert_eq!(String::from_utf8_lossy(&joined), String::from_utf8_lossy(&whole));
        // The cuts' times as the shortest decimals that read back as their `f32`s; a number
        // that is no `f32` as it is.
        let text = String::from_utf8(joined).unwrap();
        assert!(text.contains(&format!("\"start\":{},", 41f32 / 60.0)), "{text}");
        assert!(text.contains(&format!("\"third\":{}", 1.0f64 / 3.0)), "{text}");
    }
}
