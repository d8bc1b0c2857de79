//! The neutral scene `doodle-export` writes: joints, skinned and static meshes, materials, one
//! animation and a camera, already in glTF conventions (metres, +Y up, right-handed).

use glam::{Mat4, Quat, Vec3};

/// The name of the root-motion joint (see [`Scene::with_root_motion`]).
pub const ROOT: &str = "root";

/// A joint node.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Node name (the contract's, e.g. `upper_arm.R`).
    pub name: String,
    /// Index of the parent joint; none for the root.
    pub parent: Option<usize>,
    /// Rest translation relative to the parent, in the parent's frame.
    pub translation: Vec3,
    /// Rest rotation relative to the parent: turns the joint's +Y towards its child (the
    /// convention of Blender's exporter, which its importer's bone heuristic reads back).
    pub rotation: Quat,
}

/// Triangles of one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Primitive {
    /// Material index.
    pub material: usize,
    /// Vertex positions in the bind pose.
    pub positions: Vec<Vec3>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// Up to four joints per vertex (skinned meshes only).
    pub joints: Vec<[u16; 4]>,
    /// Their weights, summing to one (skinned meshes only).
    pub weights: Vec<[f32; 4]>,
}

/// A mesh node.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshNode {
    /// Node and mesh name (`body`, `background`, …).
    pub name: String,
    /// Its primitives.
    pub primitives: Vec<Primitive>,
}

/// An unlit, double-sided material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name.
    pub name: String,
    /// Linear RGBA base colour.
    pub color: [f32; 4],
}

/// How far the reduced motion may stray (see [`crate::reduce`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Largest distance, metres, any joint (or its furthest skinned vertex) may move from the
    /// unreduced motion. Default: 0.5 mm.
    pub distance: f32,
    /// Write rotations as normalized 16-bit integers where that keeps the bound. Default: yes.
    pub quantize: bool,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self { distance: 0.0005, quantize: true }
    }
}

/// The animation, unreduced: one shared time base, rotations for joints (local, against the
/// parent, as glTF's node rotations are: the rest rotation included), translations for the
/// root. The writer reduces each channel's keys on its own (see [`crate::reduce`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Animation {
    /// Name (`doodle`).
    pub name: String,
    /// Sample times, seconds, strictly increasing.
    pub times: Vec<f32>,
    /// Samples that must stay keys in every channel (stage boundaries); none for all `false`.
    pub keep: Vec<bool>,
    /// How far the reduced keys may stray from these samples.
    pub tolerance: Tolerance,
    /// Per animated joint, one rotation per time.
    pub rotations: Vec<(usize, Vec<Quat>)>,
    /// Per translated joint, one translation per time.
    pub translations: Vec<(usize, Vec<Vec3>)>,
    /// `extras` of the animation (the recognized segments).
    pub extras: serde_json::Value,
    /// Clips cut from it, each written as an animation of its own after this one.
    pub clips: Vec<Cut>,
}

/// A clip cut from the animation: its keys from `start` to `end`, shifted to start at 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// Animation name (`03-jump-forward`).
    pub name: String,
    /// Start, seconds of the whole animation; a sample time of it.
    pub start: f32,
    /// End, seconds of the whole animation, after `start`; a sample time of it.
    pub end: f32,
    /// `extras` of the clip's animation.
    pub extras: serde_json::Value,
}

/// An orthographic camera node.
#[derive(Clone, Debug, PartialEq)]
pub struct OrthoCamera {
    /// Node translation.
    pub translation: Vec3,
    /// Node rotation (the camera looks down its local −Z).
    pub rotation: Quat,
    /// Half width of the view, metres.
    pub xmag: f32,
    /// Half height of the view, metres.
    pub ymag: f32,
    /// Near plane.
    pub znear: f32,
    /// Far plane.
    pub zfar: f32,
}

/// Everything one file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Joints, parents before children; joint 0 is the root.
    pub joints: Vec<Joint>,
    /// The skinned mesh (`body`).
    pub skinned: Option<MeshNode>,
    /// Static world meshes.
    pub statics: Vec<MeshNode>,
    /// Materials.
    pub materials: Vec<Material>,
    /// The animation.
    pub animation: Option<Animation>,
    /// The camera.
    pub camera: Option<OrthoCamera>,
}

impl Scene {
    /// The first value that is NaN or infinite, named by where it is (`animation: rotation of
    /// joint 3 at key 17`), or none: a file must never carry one.
    #[must_use]
    pub fn first_non_finite(&self) -> Option<String> {
        let v3 = |v: &Vec3| v.is_finite();
        for (k, j) in self.joints.iter().enumerate() {
            if !(v3(&j.translation) && j.rotation.is_finite()) {
                return Some(format!("joint {} ({}): rest transform", k, j.name));
            }
        }
        for m in self.skinned.iter().chain(&self.statics) {
            for (k, p) in m.primitives.iter().enumerate() {
                if let Some(i) = p.positions.iter().position(|v| !v3(v)) {
                    return Some(format!("mesh {}: primitive {k}: vertex {i}", m.name));
                }
                if let Some(i) = p.weights.iter().position(|w| !w.iter().all(|x| x.is_finite())) {
                    return Some(format!("mesh {}: primitive {k}: weights of vertex {i}", m.name));
                }
            }
        }
        if let Some(a) = &self.animation {
            if let Some(i) = a.times.iter().position(|t| !t.is_finite()) {
                return Some(format!("animation: key time {i}"));
            }
            for (joint, keys) in &a.rotations {
                if let Some(i) = keys.iter().position(|q| !q.is_finite()) {
                    return Some(format!("animation: rotation of joint {joint} at key {i}"));
                }
            }
            for (joint, keys) in &a.translations {
                if let Some(i) = keys.iter().position(|v| !v3(v)) {
                    return Some(format!("animation: translation of joint {joint} at key {i}"));
                }
            }
        }
        if let Some(c) = &self.camera {
            let sizes = [c.xmag, c.ymag, c.znear, c.zfar];
            if !(v3(&c.translation) && c.rotation.is_finite() && sizes.iter().all(|x| x.is_finite())) {
                return Some("camera".into());
            }
        }
        None
    }

    /// Root motion for engines: a joint `root` on the ground under the skeleton's root, which
    /// takes over its horizontal travel, the skeleton's root keeping its height (and its
    /// depth, across) relative to it. The world motion is unchanged. Joint indices shift by
    /// one: the new root is joint 0.
    pub fn with_root_motion(&mut self) {
        if self.joints.is_empty() {
            return;
        }
        let hips = self.joints[0].translation;
        for j in &mut self.joints {
            j.parent = Some(j.parent.map_or(0, |p| p + 1));
        }
        self.joints[0].translation = Vec3::new(hips.x, hips.y, 0.0);
        self.joints.insert(
            0,
            Joint {
                name: ROOT.to_string(),
                parent: None,
                translation: Vec3::new(0.0, 0.0, hips.z),
                rotation: Quat::IDENTITY,
            },
        );
        if let Some(body) = &mut self.skinned {
            for p in &mut body.primitives {
                for (j, w) in p.joints.iter_mut().zip(&p.weights) {
                    for c in 0..4 {
                        if w[c] > 0.0 {
                            j[c] += 1;
                        }
                    }
                }
            }
        }
        if let Some(a) = &mut self.animation {
            for (j, _) in &mut a.rotations {
                *j += 1;
            }
            let mut translations = Vec::new();
            for (j, vs) in std::mem::take(&mut a.translations) {
                if j == 0 {
                    translations.push((0, vs.iter().map(|v| Vec3::new(0.0, 0.0, v.z)).collect()));
                    translations.push((1, vs.iter().map(|v| Vec3::new(v.x, v.y, 0.0)).collect()));
                } else {
                    translations.push((j + 1, vs));
                }
            }
            a.translations = translations;
        }
    }

    /// World rest transform of every joint.
    #[must_use]
    pub fn rest_world_matrices(&self) -> Vec<Mat4> {
        let mut out: Vec<Mat4> = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
            let local = Mat4::from_rotation_translation(j.rotation, j.translation);
            let world = j.parent.map_or(local, |p| out[p] * local);
            out.push(world);
        }
        out
    }

    /// World rest position of every joint.
    #[must_use]
    pub fn rest_world(&self) -> Vec<Vec3> {
        self.rest_world_matrices().iter().map(|m| m.w_axis.truncate()).collect()
    }
}
