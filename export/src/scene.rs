//! The neutral scene `doodle-export` writes: joints, skinned and static meshes of pen strokes
//! (ribbons, which the writer tessellates), materials, one animation and a camera, already in
//! glTF conventions (metres, +Y up, right-handed).

use crate::ribbon::{tessellate, PlaneStroke};
use glam::{Mat4, Quat, Vec3};

pub use crate::names::ROOT;

/// A joint node.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Node name (the contract's, e.g. `upper_arm_R`).
    pub name: String,
    /// Index of the parent joint; none for the root.
    pub parent: Option<usize>,
    /// Rest translation relative to the parent, in the parent's frame.
    pub translation: Vec3,
    /// Rest rotation relative to the parent: turns the joint's +Y towards its child (the
    /// convention of Blender's exporter, which its importer's bone heuristic reads back).
    pub rotation: Quat,
}

/// Triangles of one material, as a [`MeshNode`]'s ribbons tessellate to.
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

/// A pen stroke, drawn as a ribbon of its width in a plane across glTF's +X (the side view's
/// depth): the writer tessellates it.
#[derive(Clone, Debug, PartialEq)]
pub struct Ribbon {
    /// Material index.
    pub material: usize,
    /// The plane's X, metres.
    pub depth: f32,
    /// The stroke in the plane: its points' `x` along glTF's +Z and `y` up, metres; in a
    /// skinned mesh each point's joints (skin joint indices) and weights.
    pub stroke: PlaneStroke,
}

/// A mesh node.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshNode {
    /// Node and mesh name (`body`, `background`, …).
    pub name: String,
    /// Its strokes.
    pub ribbons: Vec<Ribbon>,
    /// How far the triangles may stray from the strokes' outlines, metres.
    pub tolerance: f32,
}

impl MeshNode {
    /// The triangles of its ribbons: one primitive per material, in the order the materials
    /// first come, none without triangles. In a skinned mesh each vertex has the two
    /// strongest of its stroke's influences, the heavier first: its weight on the grid of
    /// normalized 8-bit integers (as it is written: a 255th of a blend is finer than the ink
    /// shows) and the second what it leaves, joint 0 where that is nothing.
    #[must_use]
    pub fn primitives(&self) -> Vec<Primitive> {
        let mut out: Vec<Primitive> = Vec::new();
        for r in &self.ribbons {
            let mesh = tessellate(&r.stroke, self.tolerance);
            let prim = match out.iter().position(|p| p.material == r.material) {
                Some(i) => &mut out[i],
                None => {
                    out.push(Primitive { material: r.material, ..Primitive::default() });
                    out.last_mut().expect("just pushed")
                }
            };
            let base = prim.positions.len() as u32;
            prim.positions.extend(mesh.positions.iter().map(|p| Vec3::new(r.depth, p.y, p.x)));
            if !r.stroke.weights.is_empty() {
                for w in &mesh.weights {
                    let w0 = (w[0].1.clamp(0.0, 1.0) * 255.0).round() / 255.0;
                    let (j1, w1) = if w[1].0 == w[0].0 || w[1].1 <= 0.0 || w0 >= 1.0 {
                        (0, 0.0)
                    } else {
                        (w[1].0, 1.0 - w0)
                    };
                    let w0 = if w1 == 0.0 { 1.0 } else { w0 };
                    prim.joints.push([w[0].0, j1, 0, 0]);
                    prim.weights.push([w0, w1, 0.0, 0.0]);
                }
            }
            prim.indices.extend(mesh.indices.iter().map(|i| base + i));
        }
        out.retain(|p| !p.indices.is_empty());
        out
    }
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
    /// A clip made to cycle: its last pose made its first (see [`Cycle`]).
    pub cycle: Option<Cycle>,
}

/// How a cycling clip is closed: every channel bent, a little more at each key, so that the
/// clip ends exactly as it starts and loops without a jump.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cycle {
    /// The root keeps its travel along the track (root motion: an engine moves the character
    /// on by it each time round); else the clip also loops in place.
    pub travel: bool,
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
    /// Static world meshes (one whose strokes leave no triangles is not written).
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
            for (k, p) in m.primitives().iter().enumerate() {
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

    /// A joint `root` over the skeleton's root, as engines expect of a skeleton (Unreal's root
    /// bone, the bone a `root_motion_track` names), carrying its travel. With `motion` it
    /// stands on the ground under it and takes over its horizontal travel, the skeleton's root
    /// keeping its height (and its depth, across) relative to it, for engines that extract
    /// root motion. Without, it stands at the skeleton's root and takes over its whole
    /// translation, the skeleton's root keeping only its turn: so nothing moves relative to
    /// the hips but what the body does. The world motion is the same either way. Joint
    /// indices shift by one: the new root is joint 0.
    pub fn with_root(&mut self, motion: bool) {
        if self.joints.is_empty() {
            return;
        }
        let hips = self.joints[0].translation;
        for j in &mut self.joints {
            j.parent = Some(j.parent.map_or(0, |p| p + 1));
        }
        // What the root takes of the hips' translation, and what it leaves them.
        let split = move |v: Vec3| {
            if motion {
                (Vec3::new(0.0, 0.0, v.z), Vec3::new(v.x, v.y, 0.0))
            } else {
                (v, Vec3::ZERO)
            }
        };
        let (root, left) = split(hips);
        self.joints[0].translation = left;
        self.joints.insert(
            0,
            Joint { name: ROOT.to_string(), parent: None, translation: root, rotation: Quat::IDENTITY },
        );
        if let Some(body) = &mut self.skinned {
            for w in body.ribbons.iter_mut().flat_map(|r| &mut r.stroke.weights) {
                for (j, _) in w {
                    *j += 1;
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
                    translations.push((0, vs.iter().map(|&v| split(v).0).collect()));
                    if motion {
                        translations.push((1, vs.iter().map(|&v| split(v).1).collect()));
                    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn ribbon(material: usize, points: &[(f32, f32)], weights: Vec<crate::ribbon::Influences>) -> Ribbon {
        Ribbon {
            material,
            depth: 0.25,
            stroke: PlaneStroke {
                points: points.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
                weights,
                width: 0.01,
                closed: false,
                filled: false,
            },
        }
    }

    #[test]
    fn ribbons_make_one_primitive_per_material_in_their_plane_with_weights_as_written() {
        let line = [(0.0, 0.0), (0.1, 0.0), (0.2, 0.05)];
        let node = MeshNode {
            name: "body".into(),
            ribbons: vec![
                ribbon(1, &line, vec![[(2, 1.0), (0, 0.0)], [(2, 0.7), (3, 0.3)], [(3, 0.999), (2, 0.001)]]),
                ribbon(0, &[], Vec::new()),
                ribbon(1, &line, vec![[(4, 0.001), (5, 0.999)]; 3]),
            ],
            tolerance: 1e-4,
        };
        let prims = node.primitives();
        // The empty stroke leaves no primitive; the two of material 1 share one.
        assert_eq!(prims.len(), 1);
        let p = &prims[0];
        assert_eq!(p.material, 1);
        assert!(!p.indices.is_empty() && p.indices.iter().all(|&i| (i as usize) < p.positions.len()));
        assert_eq!((p.joints.len(), p.weights.len()), (p.positions.len(), p.positions.len()));
        for (v, (j, w)) in p.positions.iter().zip(p.joints.iter().zip(&p.weights)) {
            // In the ribbon's plane, across glTF's X; the plane's x along Z.
            assert_eq!(v.x, 0.25);
            assert!((-0.01..=0.21).contains(&v.z) && (-0.01..=0.06).contains(&v.y), "{v}");
            // The first weight on the 8-bit grid, the second what it leaves.
            assert_eq!((w[0] * 255.0).round() / 255.0, w[0], "{w:?}");
            assert_eq!(w[0] + w[1], 1.0, "{w:?}");
            assert_eq!(&w[2..], &[0.0, 0.0]);
            // A slot without weight names joint 0.
            for c in 0..4 {
                if w[c] == 0.0 {
                    assert_eq!(j[c], 0, "{j:?} {w:?}");
                }
            }
        }
        // The heavier influence first; the second stroke's lighter one, under half a 255th,
        // is none on the grid.
        assert!(p.weights.iter().all(|w| w[0] >= 0.5));
        assert!(p
            .joints
            .iter()
            .zip(&p.weights)
            .any(|(j, w)| *j == [5, 0, 0, 0] && *w == [1.0, 0.0, 0.0, 0.0]));
    }

    #[test]
    fn root_motion_moves_the_ribbons_joints_one_down() {
        let joint = |name: &str, parent| Joint {
            name: name.into(),
            parent,
            translation: Vec3::new(0.0, 1.0, 0.0),
            rotation: Quat::IDENTITY,
        };
        let node = MeshNode {
            name: "body".into(),
            ribbons: vec![ribbon(
                0,
                &[(0.0, 0.0), (0.1, 0.0)],
                vec![[(0, 0.6), (1, 0.4)], [(1, 1.0), (0, 0.0)]],
            )],
            tolerance: 1e-4,
        };
        let mut scene = Scene {
            joints: vec![joint("hips", None), joint("spine", Some(0))],
            skinned: Some(node),
            statics: Vec::new(),
            materials: Vec::new(),
            animation: None,
            camera: None,
        };
        let before = scene.skinned.as_ref().unwrap().primitives();
        scene.with_root(true);
        let after = scene.skinned.as_ref().unwrap().primitives();
        assert_eq!(before[0].positions, after[0].positions);
        assert_eq!(before[0].weights, after[0].weights);
        for ((a, b), w) in before[0].joints.iter().zip(&after[0].joints).zip(&after[0].weights) {
            for c in 0..4 {
                assert_eq!(b[c], if w[c] > 0.0 { a[c] + 1 } else { 0 }, "{a:?} {b:?} {w:?}");
            }
        }
    }
}
