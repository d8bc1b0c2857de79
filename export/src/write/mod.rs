//! A [`Scene`] to glTF 2.0: the JSON document through `gltf-json`, the binary buffer laid out
//! with every view 4-byte aligned, and the `.glb` container.
//!
//! Here the nodes, the skin and the containers; `doc` the document being built and its
//! buffer, `mesh` and `animation` what each writes into it, `text` the JSON.

use crate::reduce::reduce_animation;
use crate::scene::{MeshNode, Scene};
use glam::Quat;
use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::Index;

mod animation;
mod doc;
mod mesh;
mod reach;
mod text;

use animation::cut_channels;
use doc::{Bin, Doc};
use text::document_bytes;

pub use crate::names::ARMATURE;

/// The generator string written into every file.
pub const GENERATOR: &str = concat!("motion-doodles ", env!("CARGO_PKG_VERSION"));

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
    // The skinned mesh's triangles, made once for the mesh and the key reduction's measure.
    let body_triangles = scene.skinned.as_ref().map(MeshNode::primitives).unwrap_or_default();
    // The animations' keys first: the body's bounds cover where every clip takes it.
    let animations = scene.animation.as_ref().map(|a| {
        let (channels, _) = reduce_animation(scene, &body_triangles, a, a.tolerance);
        let clips: Vec<(Vec<crate::reduce::Channel>, f32)> =
            a.clips.iter().map(|cut| cut_channels(a, &channels, cut)).collect();
        (a, channels, clips)
    });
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
            name: Some(ARMATURE.to_string()),
            skeleton: Some(Index::new(0)),
        });
        let origins: Vec<f32> =
            animations.as_ref().map(|(_, _, clips)| clips.iter().map(|c| c.1).collect()).unwrap_or_default();
        let corners = reach::reach(scene, &body_triangles, &origins);
        let mesh = doc.mesh(&body.name, &body_triangles, true, n, corners);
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
        // A glTF mesh has at least one primitive: strokes that leave no triangles are no node.
        let triangles = m.primitives();
        if triangles.is_empty() {
            continue;
        }
        let mesh = doc.mesh(&m.name, &triangles, false, n, None);
        let mut nd = node(&m.name);
        nd.mesh = Some(mesh);
        scene_nodes.push(doc.root.push(nd));
    }
    if let Some(c) = &scene.camera {
        let cam = doc.root.push(json::Camera {
            name: Some(crate::names::CAMERA_VIEW.to_string()),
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
        let mut nd = node(crate::names::CAMERA);
        nd.camera = Some(cam);
        nd.translation = Some(c.translation.to_array());
        nd.rotation = Some(json::scene::UnitQuaternion(c.rotation.normalize().to_array()));
        scene_nodes.push(doc.root.push(nd));
    }
    if let Some((a, channels, clips)) = &animations {
        doc.animation(&a.name, channels, &a.extras);
        for (cut, (cut_channels, origin)) in a.clips.iter().zip(clips) {
            // Where the clip's origin is in the whole animation: its travel at the start.
            let mut extras = cut.extras.clone();
            if let Some(map) = extras.as_object_mut() {
                map.insert("origin".into(), serde_json::json!([0.0, 0.0, origin]));
            }
            doc.animation(&cut.name, cut_channels, &extras);
        }
    }
    let scene_index = doc.root.push(json::Scene {
        extensions: None,
        extras: None,
        name: Some(crate::names::SCENE.to_string()),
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
    use super::text::rest_bytes;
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
            cycle: None,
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
                name: crate::names::ANIMATION.into(),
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
