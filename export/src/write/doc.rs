//! The document being built: its glTF root, and the binary buffer with every view 4-byte
//! aligned.

use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use json::Index;

pub(super) struct Bin {
    pub(super) data: Vec<u8>,
    pub(super) views: Vec<json::buffer::View>,
}

impl Bin {
    pub(super) fn push(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
    ) -> Index<json::buffer::View> {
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

pub(super) fn f32_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

pub(super) fn min_max(values: &[f32], width: usize) -> (serde_json::Value, serde_json::Value) {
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

pub(super) struct Doc {
    pub(super) root: json::Root,
    pub(super) bin: Bin,
}

impl Doc {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn accessor(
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

    pub(super) fn floats(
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
}
