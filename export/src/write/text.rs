//! The document as JSON text: numbers as the shortest decimals that read back as their
//! `f32`s, glTF's defaults left out.

use gltf_json as json;
use serde::Serialize;

/// A number that is an `f32` as the shortest decimal that reads back as it: the document's
/// values are `f32`s, which a conversion to JSON's doubles would print with nine digits more.
pub(super) fn shortest(x: f64) -> f64 {
    let single = x as f32;
    if f64::from(single) == x {
        single.to_string().parse::<f64>().unwrap_or(x)
    } else {
        x
    }
}

/// [`shortest`], for every number in `v`.
pub(super) fn shortest_floats(v: &mut serde_json::Value) {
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
pub(super) struct Shortest;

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
pub(super) struct Head<'a> {
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub(super) accessors: &'a [json::Accessor],
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub(super) animations: &'a [json::Animation],
}

/// The document's JSON, without the material properties that only repeat glTF's defaults
/// (which `gltf-json` writes all the same): opaque, no emission, fully rough.
///
/// Compact, its accessors and animations (tens of thousands of members with a clip per
/// segment) are written as they are, with [`Shortest`]'s numbers, and joined to the rest,
/// which goes by way of a `serde_json` value for [`shortest_floats`] and the defaults'
/// removal. Pretty, all of it goes that way (with the animations' extras laid out too).
pub(super) fn document_bytes(mut root: json::Root, pretty: bool) -> Vec<u8> {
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
pub(super) fn rest_bytes(root: &json::Root, pretty: bool) -> Vec<u8> {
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
