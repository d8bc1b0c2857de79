//! Every name a file carries, chosen once for every reader (`docs/formats.md` §6): node,
//! joint, mesh, camera, scene and animation names are letters, digits, `_` and `-` only.
//!
//! Readers rewrite other characters: three.js deletes `[ ] . : /` from node names (so
//! `upper_arm.R` was `upper_armR` there and `getObjectByName('upper_arm.R')` found nothing),
//! Godot replaces `. : @ / " %` in node names, and Babylon and Blender keep names as they
//! are. Sides are `_R` (the drawn, near side) and `_L` (the far side): Blender's mirroring
//! pairs `_R`/`_L` as it pairs `.R`/`.L`, and no reader touches `_`.

/// The node that holds the character: the skeleton's parent.
pub const ARMATURE: &str = "armature";

/// The skeleton's root joint, over `hips`, carrying the travel: at the hip joint, or with root
/// motion on the ground under it (see [`crate::Scene::with_root`]).
pub const ROOT: &str = "root";

/// The skinned mesh's node and mesh.
pub const BODY: &str = "body";

/// The camera's node.
pub const CAMERA: &str = "camera";

/// The camera itself (a side view).
pub const CAMERA_VIEW: &str = "side";

/// The scene.
pub const SCENE: &str = "scene";

/// The whole clip's animation.
pub const ANIMATION: &str = "doodle";

/// The suffix of the drawn (near) side's limbs.
pub const NEAR: &str = "_R";

/// The suffix of the far side's limbs.
pub const FAR: &str = "_L";

/// A limb joint's name: `base` and the side's suffix.
#[must_use]
pub fn sided(base: &str, near: bool) -> String {
    format!("{base}{}", if near { NEAR } else { FAR })
}

/// Whether every reader keeps `name` as it is: letters, digits, `_` and `-`, not empty.
#[must_use]
pub fn survives_every_reader(name: &str) -> bool {
    !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

/// The skeleton's joints as the contract names them, with their parents: the root [`ROOT`] is
/// a child of [`ARMATURE`], and `hips` a child of it.
#[must_use]
pub fn joints() -> Vec<(String, Option<String>)> {
    let mut out: Vec<(String, Option<String>)> = vec![
        (ROOT.into(), Some(ARMATURE.into())),
        ("hips".into(), Some(ROOT.into())),
        ("spine".into(), Some("hips".into())),
        ("chest".into(), Some("spine".into())),
        ("neck".into(), Some("chest".into())),
        ("head".into(), Some("neck".into())),
        ("head_end".into(), Some("head".into())),
    ];
    for near in [true, false] {
        let n = |b: &str| sided(b, near);
        out.push((n("upper_arm"), Some("chest".into())));
        out.push((n("lower_arm"), Some(n("upper_arm"))));
        out.push((n("hand"), Some(n("lower_arm"))));
        out.push((n("upper_leg"), Some("hips".into())));
        out.push((n("lower_leg"), Some(n("upper_leg"))));
        out.push((n("foot"), Some(n("lower_leg"))));
        out.push((n("toes"), Some(n("foot"))));
        out.push((n("toes_end"), Some(n("toes"))));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fixed_name_survives_every_reader() {
        for name in [ARMATURE, ROOT, BODY, CAMERA, CAMERA_VIEW, SCENE, ANIMATION] {
            assert!(survives_every_reader(name), "{name}");
        }
        for (j, p) in joints() {
            assert!(survives_every_reader(&j), "{j}");
            assert!(p.is_some_and(|p| survives_every_reader(&p)));
        }
        assert!(!survives_every_reader("upper_arm.R") && !survives_every_reader("a:b"));
    }
}
