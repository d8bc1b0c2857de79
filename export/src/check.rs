//! Reloading an output with the `gltf` crate and checking what the crate itself accepts but a
//! pipeline would choke on: names and hierarchy per the contract, inverse bind matrices against
//! the rest pose, weights, key times, quaternion norms and the animation's duration. Also a
//! small evaluator of the file's own animation, to compare poses with other importers.

use crate::Error;
use glam::{Mat4, Quat, Vec3};
use std::collections::BTreeMap;
use std::path::Path;

/// The joint names of the contract and each one's parent (`docs/formats.md` §6): the skeleton's
/// root `root` is a child of the character's node, [`crate::write::ARMATURE`], and `hips` a
/// child of it.
#[must_use]
pub fn contract_hierarchy() -> Vec<(String, Option<String>)> {
    crate::names::joints()
}

/// What a file holds and what is wrong with it.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// Joints of the skin.
    pub joints: usize,
    /// Triangles of `body`.
    pub triangles: usize,
    /// The animation's name.
    pub animation: Option<String>,
    /// Its duration, seconds.
    pub duration: f64,
    /// Its channels.
    pub channels: usize,
    /// Its key times.
    pub keys: usize,
    /// Segments listed in `extras.segments`.
    pub segments: usize,
    /// Every problem found, each with where it is.
    pub problems: Vec<String>,
}

impl Report {
    /// The report as JSON.
    #[must_use]
    pub fn to_json(&self, file: &str) -> serde_json::Value {
        serde_json::json!({
            "file": file,
            "ok": self.problems.is_empty(),
            "joints": self.joints,
            "triangles": self.triangles,
            "animation": self.animation,
            "duration": self.duration,
            "channels": self.channels,
            "keys": self.keys,
            "segments": self.segments,
            "problems": self.problems,
        })
    }
}

/// A loaded file: the document and its binary buffer.
pub struct Loaded {
    /// The document.
    pub doc: gltf::Document,
    /// Buffer 0's bytes.
    pub bin: Vec<u8>,
}

/// Loads a `.glb`, or a `.gltf` with its buffer file beside it (never anything else).
pub fn load(path: &Path) -> Result<Loaded, Error> {
    let bytes = std::fs::read(path).map_err(Error::Read)?;
    load_bytes(&bytes, path.parent())
}

/// Loads glTF bytes; a `.gltf`'s buffer is read from `dir`.
pub fn load_bytes(bytes: &[u8], dir: Option<&Path>) -> Result<Loaded, Error> {
    let g = gltf::Gltf::from_slice(bytes).map_err(Error::NotGltf)?;
    let bin = match g.blob.clone() {
        Some(b) => b,
        None => {
            let buffer = g.document.buffers().next().ok_or(Error::NoBuffer)?;
            match buffer.source() {
                gltf::buffer::Source::Uri(uri)
                    if !uri.contains(':') && !uri.contains('/') && !uri.contains('\\') =>
                {
                    let path = dir.unwrap_or(Path::new(".")).join(uri);
                    std::fs::read(&path).map_err(|source| Error::ReadBuffer { path, source })?
                }
                _ => return Err(Error::BufferNotBeside),
            }
        }
    };
    Ok(Loaded { doc: g.document, bin })
}

/// Local rest transforms of every node.
fn local(node: &gltf::Node) -> Mat4 {
    let (t, r, s) = node.transform().decomposed();
    Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
}

/// World matrices of every node for per-node local overrides (`None` = the rest transform).
#[must_use]
pub fn world_matrices(doc: &gltf::Document, overrides: &BTreeMap<usize, Mat4>) -> Vec<Mat4> {
    let n = doc.nodes().len();
    let mut parent = vec![None; n];
    for node in doc.nodes() {
        for c in node.children() {
            parent[c.index()] = Some(node.index());
        }
    }
    let nodes: Vec<gltf::Node> = doc.nodes().collect();
    let mut out = vec![None::<Mat4>; n];
    fn resolve(
        i: usize,
        nodes: &[gltf::Node],
        parent: &[Option<usize>],
        o: &BTreeMap<usize, Mat4>,
        out: &mut Vec<Option<Mat4>>,
        depth: usize,
    ) -> Mat4 {
        if let Some(m) = out[i] {
            return m;
        }
        let l = o.get(&i).copied().unwrap_or_else(|| local(&nodes[i]));
        let m = match parent[i] {
            Some(p) if depth < 256 => resolve(p, nodes, parent, o, out, depth + 1) * l,
            _ => l,
        };
        out[i] = Some(m);
        m
    }
    (0..n).map(|i| resolve(i, &nodes, &parent, overrides, &mut out, 0)).collect()
}

/// The first animation sampled at `t` seconds: local transforms of the animated nodes.
#[must_use]
pub fn sample(loaded: &Loaded, t: f32) -> BTreeMap<usize, Mat4> {
    let doc = &loaded.doc;
    let get = |b: gltf::Buffer| if b.index() == 0 { Some(&loaded.bin[..]) } else { None };
    let mut trs: BTreeMap<usize, (Vec3, Quat, Vec3)> = BTreeMap::new();
    let Some(anim) = doc.animations().next() else { return BTreeMap::new() };
    for ch in anim.channels() {
        let node = ch.target().node();
        let entry = trs.entry(node.index()).or_insert_with(|| {
            let (t, r, s) = node.transform().decomposed();
            (Vec3::from(t), Quat::from_array(r), Vec3::from(s))
        });
        let reader = ch.reader(get);
        let Some(times) = reader.read_inputs() else { continue };
        let times: Vec<f32> = times.collect();
        let k = times.partition_point(|&x| x <= t).clamp(1, times.len().max(2) - 1);
        let (a, b) = (k - 1, k.min(times.len() - 1));
        let u =
            if times[b] > times[a] { ((t - times[a]) / (times[b] - times[a])).clamp(0.0, 1.0) } else { 0.0 };
        match reader.read_outputs() {
            Some(gltf::animation::util::ReadOutputs::Translations(it)) => {
                let v: Vec<Vec3> = it.map(Vec3::from).collect();
                entry.0 = v[a].lerp(v[b], u);
            }
            Some(gltf::animation::util::ReadOutputs::Rotations(r)) => {
                let v: Vec<Quat> = r.into_f32().map(Quat::from_array).collect();
                entry.1 = v[a].slerp(v[b], u).normalize();
            }
            _ => {}
        }
    }
    trs.into_iter().map(|(i, (t, r, s))| (i, Mat4::from_scale_rotation_translation(s, r, t))).collect()
}

/// Checks a loaded file against the contract.
#[must_use]
pub fn check(loaded: &Loaded) -> Report {
    let doc = &loaded.doc;
    let mut r = Report::default();
    let get = |b: gltf::Buffer| if b.index() == 0 { Some(&loaded.bin[..]) } else { None };
    let by_name: BTreeMap<String, gltf::Node> =
        doc.nodes().filter_map(|n| n.name().map(|s| (s.to_string(), n))).collect();
    let mut parent_of: BTreeMap<usize, usize> = BTreeMap::new();
    for n in doc.nodes() {
        for c in n.children() {
            parent_of.insert(c.index(), n.index());
        }
    }
    for (name, parent) in contract_hierarchy() {
        match by_name.get(&name) {
            None => r.problems.push(format!("nodes: no joint named {name}")),
            Some(n) => {
                let got = parent_of
                    .get(&n.index())
                    .and_then(|p| doc.nodes().nth(*p))
                    .and_then(|p| p.name().map(str::to_string));
                if got != parent {
                    r.problems
                        .push(format!("nodes[{}] {name}: parent is {got:?}, expected {parent:?}", n.index()));
                }
            }
        }
    }
    // The skeleton is under one scene root, the armature; the skinned mesh, the camera and the
    // world layers are roots apart.
    let scene = doc.default_scene().or_else(|| doc.scenes().next());
    let roots: Vec<gltf::Node> = scene.map(|s| s.nodes().collect()).unwrap_or_default();
    let armature = crate::write::ARMATURE;
    let parent_name = |n: &gltf::Node| {
        parent_of.get(&n.index()).and_then(|p| doc.nodes().nth(*p)).and_then(|p| p.name().map(str::to_string))
    };
    match roots.iter().find(|n| n.name() == Some(armature)) {
        None => r.problems.push(format!("scene: no root node named {armature} holds the character")),
        Some(a) if a.transform().matrix() != Mat4::IDENTITY.to_cols_array_2d() => {
            r.problems.push(format!("nodes: {armature} has a transform"));
        }
        Some(_) => {}
    }
    for n in doc.nodes().filter(|n| n.camera().is_some() || n.mesh().is_some()) {
        if parent_of.contains_key(&n.index()) {
            let what = n.name().unwrap_or("unnamed");
            r.problems.push(format!(
                "nodes[{}] {what}: not a root node (a child of {:?})",
                n.index(),
                parent_name(&n)
            ));
        }
    }
    let Some(body) = by_name.get(crate::names::BODY) else {
        r.problems.push("nodes: no mesh node named body".into());
        return r;
    };
    if !roots.iter().any(|n| n.index() == body.index()) {
        r.problems.push(format!("nodes: body is not a scene root (its parent is {:?})", parent_name(body)));
    }
    if body.transform().matrix() != Mat4::IDENTITY.to_cols_array_2d() {
        r.problems.push("nodes: body has a transform".into());
    }
    let Some(skin) = body.skin() else {
        r.problems.push("nodes: body has no skin".into());
        return r;
    };
    let joints: Vec<gltf::Node> = skin.joints().collect();
    r.joints = joints.len();
    let world = world_matrices(doc, &BTreeMap::new());
    let ibms: Vec<Mat4> = skin
        .reader(get)
        .read_inverse_bind_matrices()
        .map(|it| it.map(|m| Mat4::from_cols_array_2d(&m)).collect())
        .unwrap_or_default();
    if ibms.len() != joints.len() {
        r.problems.push(format!(
            "skins[0]: {} inverse bind matrices for {} joints",
            ibms.len(),
            joints.len()
        ));
    }
    for (k, (j, ibm)) in joints.iter().zip(&ibms).enumerate() {
        let m = world[j.index()] * *ibm;
        if !m.abs_diff_eq(Mat4::IDENTITY, 1e-5) {
            r.problems.push(format!(
                "skins[0].inverseBindMatrices[{k}]: not the inverse of {}'s rest transform",
                j.name().unwrap_or("?")
            ));
        }
        let row = ibm.row(3);
        if row != glam::Vec4::new(0.0, 0.0, 0.0, 1.0) {
            r.problems.push(format!("skins[0].inverseBindMatrices[{k}]: fourth row is {row}, not 0 0 0 1"));
        }
    }
    if let Some(mesh) = body.mesh() {
        for (pi, p) in mesh.primitives().enumerate() {
            let reader = p.reader(get);
            let count = reader.read_positions().map_or(0, |it| it.count());
            r.triangles += reader.read_indices().map_or(0, |it| it.into_u32().count()) / 3;
            let weights: Vec<[f32; 4]> =
                reader.read_weights(0).map(|w| w.into_f32().collect()).unwrap_or_default();
            let joints_v: Vec<[u16; 4]> =
                reader.read_joints(0).map(|j| j.into_u16().collect()).unwrap_or_default();
            if weights.len() != count || joints_v.len() != count {
                r.problems.push(format!("meshes[body].primitives[{pi}]: weights or joints missing"));
            }
            for (v, (w, j)) in weights.iter().zip(&joints_v).enumerate() {
                let sum: f32 = w.iter().sum();
                if (sum - 1.0).abs() > 1e-6 || w.iter().any(|x| *x < 0.0) {
                    r.problems.push(format!(
                        "meshes[body].primitives[{pi}] vertex {v}: weights {w:?} do not sum to one"
                    ));
                    break;
                }
                if j.iter().zip(w).any(|(jj, ww)| *ww == 0.0 && *jj != 0)
                    || j.iter().any(|x| usize::from(*x) >= joints.len())
                {
                    r.problems
                        .push(format!("meshes[body].primitives[{pi}] vertex {v}: bad joint slot {j:?}"));
                    break;
                }
            }
        }
    }
    if let Some(anim) = doc.animations().next() {
        r.animation = anim.name().map(str::to_string);
        if r.animation.as_deref() != Some(crate::names::ANIMATION) {
            r.problems.push(format!("animations[0]: named {:?}, expected \"doodle\"", r.animation));
        }
        for (ci, ch) in anim.channels().enumerate() {
            r.channels += 1;
            let reader = ch.reader(get);
            let times: Vec<f32> = reader.read_inputs().map(|t| t.collect()).unwrap_or_default();
            r.keys = r.keys.max(times.len());
            if times.windows(2).any(|w| w[1] <= w[0]) {
                r.problems
                    .push(format!("animations[0].channels[{ci}]: key times are not strictly increasing"));
            }
            if times.first().is_some_and(|t| *t != 0.0) {
                r.problems.push(format!("animations[0].channels[{ci}]: does not start at time 0"));
            }
            r.duration = r.duration.max(f64::from(times.last().copied().unwrap_or(0.0)));
            if let Some(gltf::animation::util::ReadOutputs::Rotations(rot)) = reader.read_outputs() {
                // Unit within what the components can say: floats to 1e-5, normalized
                // integers to two steps of their grid.
                let unit = match ch.sampler().output().data_type() {
                    gltf::accessor::DataType::I8 | gltf::accessor::DataType::U8 => 2.0 / 127.0,
                    gltf::accessor::DataType::I16 | gltf::accessor::DataType::U16 => 2.0 / 32767.0,
                    _ => 1e-5,
                };
                let qs: Vec<Quat> = rot.into_f32().map(Quat::from_array).collect();
                if let Some(k) = qs.iter().position(|q| (q.length() - 1.0).abs() > unit) {
                    r.problems.push(format!(
                        "animations[0].channels[{ci}] key {k}: quaternion of norm {}",
                        qs[k].length()
                    ));
                }
                if let Some(k) = qs.windows(2).position(|w| w[0].dot(w[1]) < 0.0) {
                    r.problems.push(format!(
                        "animations[0].channels[{ci}] key {}: sign flip between neighbours",
                        k + 1
                    ));
                }
            }
        }
        let extras: Option<serde_json::Value> =
            anim.extras().as_ref().and_then(|x| serde_json::from_str(x.get()).ok());
        match extras.as_ref().and_then(|e| e.get("segments")).and_then(|s| s.as_array()) {
            Some(segs) => {
                r.segments = segs.len();
                for (k, s) in segs.iter().enumerate() {
                    let end = s.get("end").and_then(serde_json::Value::as_f64).unwrap_or(f64::NAN);
                    if end.is_nan() || end > r.duration + 1e-4 {
                        r.problems
                            .push(format!("animations[0].extras.segments[{k}]: ends after the animation"));
                    }
                }
            }
            None => r.problems.push("animations[0].extras.segments: missing".into()),
        }
        if r.duration <= 0.0 {
            r.problems.push("animations[0]: zero duration".into());
        }
    }
    non_finite(loaded, &mut r.problems);
    r
}

/// Every float of every accessor is finite (the validator's first complaint, and the one
/// importers crash on); an accessor that reaches past its buffer is a problem too.
fn non_finite(loaded: &Loaded, problems: &mut Vec<String>) {
    for a in loaded.doc.accessors() {
        if a.data_type() != gltf::accessor::DataType::F32 {
            continue;
        }
        let Some(view) = a.view() else { continue };
        if view.buffer().index() != 0 {
            continue;
        }
        let width = a.dimensions().multiplicity();
        let stride = view.stride().unwrap_or(4 * width);
        let start = view.offset() + a.offset();
        let need = if a.count() == 0 { 0 } else { (a.count() - 1) * stride + 4 * width };
        let end =
            start.checked_add(need).filter(|&e| e <= view.offset() + view.length() && e <= loaded.bin.len());
        let Some(end) = end else {
            problems.push(format!("accessors[{}]: reaches past its buffer view", a.index()));
            continue;
        };
        let bytes = &loaded.bin[start..end];
        let bad = (0..a.count()).find_map(|k| {
            (0..width).find_map(|c| {
                let at = k * stride + 4 * c;
                let v = f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
                (!v.is_finite()).then_some((k, c, v))
            })
        });
        if let Some((k, c, v)) = bad {
            problems.push(format!("accessors[{}]: element {k}, component {c} is {v}", a.index()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `.gltf` document of one buffer at `uri` (none without one).
    fn document(uri: Option<&str>) -> Vec<u8> {
        let buffers = uri.map_or_else(Vec::new, |u| vec![serde_json::json!({ "byteLength": 4, "uri": u })]);
        serde_json::to_vec(&serde_json::json!({ "asset": { "version": "2.0" }, "buffers": buffers })).unwrap()
    }

    #[test]
    fn a_document_whose_buffer_cannot_be_read_beside_it_is_refused_saying_why() {
        let dir = std::env::temp_dir().join(format!("doodle-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("here.bin"), [1, 2, 3, 4]).unwrap();
        let loaded = load_bytes(&document(Some("here.bin")), Some(&dir)).unwrap();
        assert_eq!(loaded.bin, [1, 2, 3, 4]);
        assert!(matches!(load_bytes(&document(None), Some(&dir)), Err(Error::NoBuffer)));
        for uri in
            ["data:application/octet-stream;base64,AAAAAA==", "../here.bin", "sub/here.bin", "a\\b.bin"]
        {
            let err = load_bytes(&document(Some(uri)), Some(&dir)).err().unwrap();
            assert!(matches!(err, Error::BufferNotBeside), "{uri}: {err}");
        }
        let err = load_bytes(&document(Some("gone.bin")), Some(&dir)).err().unwrap();
        assert!(matches!(&err, Error::ReadBuffer { path, .. } if path == &dir.join("gone.bin")), "{err}");
        assert!(err
            .to_string()
            .starts_with(&format!("cannot read the buffer {}: ", dir.join("gone.bin").display())));
        let err = load_bytes(b"{ not json", None).err().unwrap();
        assert!(err.to_string().starts_with("not valid glTF: "), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
