//! The glTF document under construction: a [`gltf_json::Root`] and its one binary buffer, with
//! typed helpers for the accessors the export writes, and the GLB container ([`glb`]).
//!
//! Every accessor has a buffer view of its own, starting at a multiple of 4 bytes (glTF's
//! alignment rule for every component type used here). Vertex attributes and indices get
//! their buffer-view targets; animation data has none, as the specification asks.

use crate::Error;
use gltf_json as json;
use json::accessor::{Accessor, ComponentType, GenericComponentType, Type};
use json::buffer::Target;
use json::validation::{Checked::Valid, USize64};
use json::Index;
use serde_json::Value;

/// The document and its binary chunk.
#[derive(Default)]
pub(super) struct Doc {
    pub root: json::Root,
    pub bin: Vec<u8>,
}

/// Components per element of an accessor type.
fn width(ty: Type) -> usize {
    match ty {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 | Type::Mat2 => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

impl Doc {
    /// Append `bytes` as a new buffer view (4-byte aligned).
    fn view(
        &mut self,
        bytes: &[u8],
        target: Option<Target>,
        stride: Option<usize>,
    ) -> Index<json::buffer::View> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: stride.map(json::buffer::Stride),
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: None,
        })
    }

    fn accessor(
        &mut self,
        view: Index<json::buffer::View>,
        count: usize,
        component: ComponentType,
        ty: Type,
        bounds: Option<(Value, Value)>,
    ) -> Index<Accessor> {
        self.accessor_normalized(view, count, component, ty, bounds, false)
    }

    fn accessor_normalized(
        &mut self,
        view: Index<json::buffer::View>,
        count: usize,
        component: ComponentType,
        ty: Type,
        bounds: Option<(Value, Value)>,
        normalized: bool,
    ) -> Index<Accessor> {
        let (min, max) = bounds.unzip();
        self.root.push(Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(count as u64),
            component_type: Valid(GenericComponentType(component)),
            extensions: None,
            extras: None,
            type_: Valid(ty),
            min,
            max,
            name: None,
            normalized,
            sparse: None,
        })
    }

    /// A float accessor of `ty` elements (`data.len()` a multiple of the type's width, and not
    /// 0), with per-component min and max when `bounds` (required for positions and animation
    /// times).
    pub fn floats(
        &mut self,
        data: &[f32],
        ty: Type,
        target: Option<Target>,
        bounds: bool,
    ) -> Index<Accessor> {
        let n = width(ty);
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, target, None);
        let bounds = bounds.then(|| {
            let mut lo = vec![f32::INFINITY; n];
            let mut hi = vec![f32::NEG_INFINITY; n];
            for e in data.chunks_exact(n) {
                for i in 0..n {
                    lo[i] = lo[i].min(e[i]);
                    hi[i] = hi[i].max(e[i]);
                }
            }
            (Value::from(lo), Value::from(hi))
        });
        self.accessor(view, data.len() / n, ComponentType::F32, ty, bounds)
    }

    /// Positions (x y z triples) quantised to normalised `i16` (KHR_mesh_quantization): stored
    /// q = round(32767·(p − c)/h) with c the centre of their bounding box and h its largest half
    /// extent, so that p = c + h·(q/32767) to within h/65534 per component — the node that
    /// carries the mesh must have translation c and uniform scale h (returned), which keeps
    /// normals unchanged. Elements are padded to 8 bytes (vertex attributes align to 4).
    pub fn positions_i16(&mut self, data: &[f32]) -> (Index<Accessor>, [f32; 3], f32) {
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for p in data.chunks_exact(3) {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let c: [f32; 3] = std::array::from_fn(|i| 0.5 * (lo[i] + hi[i]));
        let h = (0..3).map(|i| 0.5 * (hi[i] - lo[i])).fold(f32::MIN_POSITIVE, f32::max);
        let (mut qlo, mut qhi) = ([i16::MAX; 3], [i16::MIN; 3]);
        let mut bytes = Vec::with_capacity(data.len() / 3 * 8);
        for p in data.chunks_exact(3) {
            for i in 0..3 {
                let q = (32767.0 * (p[i] - c[i]) / h).round().clamp(-32767.0, 32767.0) as i16;
                qlo[i] = qlo[i].min(q);
                qhi[i] = qhi[i].max(q);
                bytes.extend_from_slice(&q.to_le_bytes());
            }
            bytes.extend_from_slice(&[0, 0]);
        }
        let view = self.view(&bytes, Some(Target::ArrayBuffer), Some(8));
        let bounds = Some((Value::from(qlo.to_vec()), Value::from(qhi.to_vec())));
        (self.accessor_normalized(view, data.len() / 3, ComponentType::I16, Type::Vec3, bounds, true), c, h)
    }

    /// Unit normals quantised to normalised `i8` (KHR_mesh_quantization), each component
    /// rounded to the nearest of 127ths (so within 0.4° of n), padded to 4 bytes.
    pub fn normals_i8(&mut self, data: &[f32]) -> Index<Accessor> {
        let mut bytes = Vec::with_capacity(data.len() / 3 * 4);
        for n in data.chunks_exact(3) {
            bytes.extend(n.iter().map(|x| (x * 127.0).round().clamp(-127.0, 127.0) as i8 as u8));
            bytes.push(0);
        }
        let view = self.view(&bytes, Some(Target::ArrayBuffer), Some(4));
        self.accessor_normalized(view, data.len() / 3, ComponentType::I8, Type::Vec3, None, true)
    }

    /// Triangle indices into `vertices` vertices: u16 when every index fits below 65535 (the
    /// primitive-restart value, which glTF forbids as an index), u32 otherwise.
    pub fn indices(&mut self, idx: &[u32], vertices: usize) -> Index<Accessor> {
        let (bytes, component): (Vec<u8>, _) = if vertices < 0xFFFF {
            (idx.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(), ComponentType::U16)
        } else {
            (idx.iter().flat_map(|i| i.to_le_bytes()).collect(), ComponentType::U32)
        };
        let view = self.view(&bytes, Some(Target::ElementArrayBuffer), None);
        self.accessor(view, idx.len(), component, Type::Scalar, None)
    }

    /// The binary glTF (GLB) file: header, JSON chunk (padded with spaces), BIN chunk (padded
    /// with zeros), per the glTF 2.0 specification, section 4.4.
    pub fn glb(mut self) -> Result<Vec<u8>, Error> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        if !self.bin.is_empty() {
            self.root.buffers = vec![json::Buffer {
                byte_length: USize64(self.bin.len() as u64),
                name: None,
                uri: None,
                extensions: None,
                extras: None,
            }];
        }
        let mut text =
            self.root.to_vec().map_err(|e| Error::new(format!("glTF: cannot write the document: {e}")))?;
        text.resize(text.len().next_multiple_of(4), b' ');
        let bin_chunk = if self.bin.is_empty() { 0 } else { 8 + self.bin.len() };
        let total = 12 + 8 + text.len() + bin_chunk;
        let total = u32::try_from(total).map_err(|_| {
            Error::new(format!("glTF: the file would be {total} bytes, more than GLB's 4 GiB"))
        })?;
        let mut out = Vec::with_capacity(total as usize);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&total.to_le_bytes());
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&text);
        if !self.bin.is_empty() {
            out.extend_from_slice(&(self.bin.len() as u32).to_le_bytes());
            out.extend_from_slice(b"BIN\0");
            out.extend_from_slice(&self.bin);
        }
        Ok(out)
    }
}
