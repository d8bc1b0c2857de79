//! Meshes: positions, normals, 16-bit indices where they fit, and joints and weights for
//! skinning.

use super::doc::Doc;
use crate::scene::Primitive;
use gltf_json as json;
use json::validation::Checked::Valid;
use json::Index;
use std::collections::BTreeMap;

impl Doc {
    /// The mesh `name` of triangles `prims` (a mesh node's, as
    /// [`MeshNode::primitives`](crate::MeshNode::primitives) makes them), with joints and
    /// weights if `skinned`. `reach` adds to each primitive, after the vertices its triangles
    /// use, two that none uses, bound to joint 0 (see `reach`).
    pub(super) fn mesh(
        &mut self,
        name: &str,
        prims: &[Primitive],
        skinned: bool,
        joint_count: usize,
        reach: Option<[glam::Vec3; 2]>,
    ) -> Index<json::Mesh> {
        use json::accessor::{ComponentType, Type};
        use json::buffer::Target;
        let mut primitives = Vec::new();
        for p in prims {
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
            let corners = if skinned { reach.unwrap_or_default() } else { Default::default() };
            let extra = if skinned && reach.is_some() { 2 } else { 0 };
            let pos: Vec<f32> = used
                .iter()
                .map(|&v| p.positions[v])
                .chain(corners.into_iter().take(extra))
                .flat_map(|v| v.to_array())
                .collect();
            let count = used.len() + extra;
            let joints_of = |k: usize| used.get(k).map_or([0; 4], |&v| p.joints[v]);
            let weights_of = |k: usize| used.get(k).map_or([1.0, 0.0, 0.0, 0.0], |&v| p.weights[v]);
            let mut attributes = BTreeMap::new();
            attributes.insert(
                Valid(json::mesh::Semantic::Positions),
                self.floats(&pos, 3, Some(Target::ArrayBuffer), true),
            );
            if skinned {
                // Joint indices in bytes while the skin has at most 256 joints.
                let (bytes, component) = if joint_count <= 256 {
                    let b: Vec<u8> = (0..count).flat_map(|k| joints_of(k).map(|j| j as u8)).collect();
                    (b, ComponentType::U8)
                } else {
                    let b = (0..count).flat_map(joints_of).flat_map(u16::to_le_bytes).collect();
                    (b, ComponentType::U16)
                };
                let ja = self.accessor(&bytes, count, component, Type::Vec4, Some(Target::ArrayBuffer), None);
                attributes.insert(Valid(json::mesh::Semantic::Joints(0)), ja);
                // Weights as normalized 8-bit integers where they are on that grid (and sum to
                // 255), else 16-bit ones that sum to exactly 65535.
                let bytes: Option<Vec<u8>> = (0..count)
                    .map(|k| byte_weights(weights_of(k)))
                    .collect::<Option<Vec<_>>>()
                    .map(|w| w.concat());
                let (w, component) = match bytes {
                    Some(b) => (b, ComponentType::U8),
                    None => (
                        (0..count)
                            .flat_map(|k| unit_weights(weights_of(k)))
                            .flat_map(u16::to_le_bytes)
                            .collect(),
                        ComponentType::U16,
                    ),
                };
                let wa = self.accessor(&w, count, component, Type::Vec4, Some(Target::ArrayBuffer), None);
                self.root.accessors[wa.value()].normalized = true;
                attributes.insert(Valid(json::mesh::Semantic::Weights(0)), wa);
            }
            // 16-bit indices where they fit: 65535 is the primitive restart value, never an
            // index.
            let (idx, component) = if count <= 65535 {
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
            name: Some(name.to_string()),
            primitives,
            weights: None,
        })
    }
}

/// Weights as normalized 8-bit integers, when each is one exactly (within a millionth) and
/// they sum to 255.
pub(super) fn byte_weights(w: [f32; 4]) -> Option<[u8; 4]> {
    let b = w.map(|x| (x * 255.0).round());
    let exact = w.iter().zip(&b).all(|(x, b)| (x * 255.0 - b).abs() < 255e-6 && (0.0..=255.0).contains(b));
    (exact && b.iter().sum::<f32>() == 255.0).then(|| b.map(|x| x as u8))
}

/// Weights summing to one as normalized 16-bit integers summing to exactly 65535: the
/// largest weight takes what rounding the others leaves.
pub(super) fn unit_weights(w: [f32; 4]) -> [u16; 4] {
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
