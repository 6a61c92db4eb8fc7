//! The glTF document under construction: the top-level arrays of the JSON, each object already
//! written as text ([`Obj`]), and the one binary buffer, with helpers for the accessors the export
//! writes, and the GLB container ([`Doc::glb`]).
//!
//! Every accessor has a buffer view of its own, starting at a multiple of 4 bytes (glTF's
//! alignment rule for vertex attributes, and enough for every component type used here). Vertex
//! attributes and indices get their buffer-view targets; animation data has none, as the
//! specification asks. Indices into the arrays are plain `usize`, as glTF's JSON has them.
//!
//! Why text and not `serde_json::Value`s or `gltf-json`: the page's wasm size, measured (see the
//! module docs of [`super`]).

use crate::export::ExportError;
use crate::Error;
#[cfg(test)]
use serde_json::Value;
use std::fmt::{Display, Write as _};
use std::io::Write;

/// glTF's component types (the OpenGL enums).
const BYTE: u32 = 5120;
const SHORT: u32 = 5122;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;
const FLOAT: u32 = 5126;
/// Buffer-view targets.
pub const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// One JSON object written as text, key by key: `Obj::new().str("name", "hand").num("mesh", 2)`.
pub(super) struct Obj(String);

impl Obj {
    pub fn new() -> Obj {
        Obj(String::from("{"))
    }

    /// Start member `k`: the text after it is its value.
    fn key(&mut self, k: &str) -> &mut String {
        if self.0.len() > 1 {
            self.0.push(',');
        }
        string(k, &mut self.0);
        self.0.push(':');
        &mut self.0
    }

    /// An integer member.
    pub fn num(mut self, k: &str, x: impl Display) -> Obj {
        let _ = write!(self.key(k), "{x}");
        self
    }

    /// A string member.
    pub fn str(mut self, k: &str, s: &str) -> Obj {
        string(s, self.key(k));
        self
    }

    /// A member whose value is JSON text already.
    pub fn raw(mut self, k: &str, json: &str) -> Obj {
        self.key(k).push_str(json);
        self
    }

    /// An array of numbers, each `f32` written exactly (as its `f64` value).
    pub fn floats(mut self, k: &str, xs: &[f32]) -> Obj {
        floats(xs, self.key(k));
        self
    }

    pub fn done(mut self) -> String {
        self.0.push('}');
        self.0
    }
}

/// `[a,b,…]` from JSON texts.
pub(super) fn array<S: AsRef<str>>(items: &[S]) -> String {
    let mut out = String::from("[");
    for (i, x) in items.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(x.as_ref());
    }
    out.push(']');
    out
}

/// A finite number in Rust's shortest round-trip form (`0.1`, `1e-7`, `24.0`: all JSON), 0 if not
/// finite.
fn number(x: f64, out: &mut String) {
    let _ = if x.is_finite() { write!(out, "{x:?}") } else { write!(out, "0") };
}

fn floats(xs: &[f32], out: &mut String) {
    out.push('[');
    for (i, &x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        number(f64::from(x), out);
    }
    out.push(']');
}

/// A JSON string literal.
fn string(s: &str, out: &mut String) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// The document and its binary chunk.
#[derive(Default)]
pub(super) struct Doc {
    pub accessors: Vec<String>,
    pub buffer_views: Vec<String>,
    pub nodes: Vec<String>,
    pub meshes: Vec<String>,
    pub materials: Vec<String>,
    pub animations: Vec<String>,
    pub bin: Vec<u8>,
}

/// Push `v` onto `list`; its index.
pub(super) fn push(list: &mut Vec<String>, v: String) -> usize {
    list.push(v);
    list.len() - 1
}

/// The accessor type of `n` components.
fn type_name(n: usize) -> &'static str {
    match n {
        1 => "SCALAR",
        2 => "VEC2",
        3 => "VEC3",
        _ => "VEC4",
    }
}

impl Doc {
    /// Append `bytes` as a new buffer view (4-byte aligned); its index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>, stride: Option<usize>) -> usize {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut v =
            Obj::new().num("buffer", 0).num("byteOffset", self.bin.len()).num("byteLength", bytes.len());
        if let Some(s) = stride {
            v = v.num("byteStride", s);
        }
        if let Some(t) = target {
            v = v.num("target", t);
        }
        self.bin.extend_from_slice(bytes);
        push(&mut self.buffer_views, v.done())
    }

    /// An accessor on view `view`; `bounds` = (min, max) per component, as JSON arrays.
    fn accessor(
        &mut self,
        view: usize,
        count: usize,
        component: u32,
        n: usize,
        bounds: Option<(String, String)>,
        normalized: bool,
    ) -> usize {
        let mut a = Obj::new()
            .num("bufferView", view)
            .num("componentType", component)
            .num("count", count)
            .str("type", type_name(n));
        if normalized {
            a = a.raw("normalized", "true");
        }
        if let Some((lo, hi)) = bounds {
            a = a.raw("min", &lo).raw("max", &hi);
        }
        push(&mut self.accessors, a.done())
    }

    /// A float accessor of `n`-component elements (`data.len()` a non-zero multiple of `n`),
    /// with per-component min and max when `bounds` (required for positions and animation times).
    pub fn floats(&mut self, data: &[f32], n: usize, target: Option<u32>, bounds: bool) -> usize {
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
            let (mut l, mut h) = (String::new(), String::new());
            floats(&lo, &mut l);
            floats(&hi, &mut h);
            (l, h)
        });
        self.accessor(view, data.len() / n, FLOAT, n, bounds, false)
    }

    /// Positions (x y z triples) quantised to normalised `i16` (KHR_mesh_quantization): stored
    /// q = round(32767·(p − c)/h) with c the centre of their bounding box and h its largest half
    /// extent, so that p = c + h·(q/32767) to within h/65534 per component — the node that
    /// carries the mesh must have translation c and uniform scale h (returned), which keeps
    /// normals unchanged. Elements are padded to 8 bytes (vertex attributes align to 4).
    pub fn positions_i16(&mut self, data: &[f32]) -> (usize, [f32; 3], f32) {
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
        let view = self.view(&bytes, Some(ARRAY_BUFFER), Some(8));
        // min and max of a normalised accessor are the stored integers.
        let ints = |q: [i16; 3]| format!("[{},{},{}]", q[0], q[1], q[2]);
        let bounds = Some((ints(qlo), ints(qhi)));
        (self.accessor(view, data.len() / 3, SHORT, 3, bounds, true), c, h)
    }

    /// Unit normals quantised to normalised `i8` (KHR_mesh_quantization), each component
    /// rounded to the nearest 127th (so within asin(√3/254) = 0.39° of n), padded to 4 bytes.
    pub fn normals_i8(&mut self, data: &[f32]) -> usize {
        let mut bytes = Vec::with_capacity(data.len() / 3 * 4);
        for n in data.chunks_exact(3) {
            bytes.extend(n.iter().map(|x| (x * 127.0).round().clamp(-127.0, 127.0) as i8 as u8));
            bytes.push(0);
        }
        let view = self.view(&bytes, Some(ARRAY_BUFFER), Some(4));
        self.accessor(view, data.len() / 3, BYTE, 3, None, true)
    }

    /// Triangle indices into `vertices` vertices: u16 when every index fits below 65535 (the
    /// primitive-restart value, which glTF forbids as an index), u32 otherwise.
    pub fn indices(&mut self, idx: &[u32], vertices: usize) -> usize {
        let (bytes, component): (Vec<u8>, _) = if vertices < 0xFFFF {
            (idx.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(), UNSIGNED_SHORT)
        } else {
            (idx.iter().flat_map(|i| i.to_le_bytes()).collect(), UNSIGNED_INT)
        };
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER), None);
        self.accessor(view, idx.len(), component, 1, None, false)
    }

    /// The binary glTF (GLB) file of the document whose other top-level members (asset,
    /// scenes, …) are `top` — header, JSON chunk padded with spaces, BIN chunk padded with zeros,
    /// as glTF 2.0 section 4.4 specifies, written to `out`.
    pub fn glb(mut self, top: Obj, out: &mut impl Write) -> Result<(), ExportError> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let mut top = top;
        for (key, list) in [
            ("accessors", &self.accessors),
            ("bufferViews", &self.buffer_views),
            ("nodes", &self.nodes),
            ("meshes", &self.meshes),
            ("materials", &self.materials),
            ("animations", &self.animations),
        ] {
            if !list.is_empty() {
                top = top.raw(key, &array(list));
            }
        }
        if !self.bin.is_empty() {
            top = top.raw("buffers", &array(&[Obj::new().num("byteLength", self.bin.len()).done()]));
        }
        let mut text = top.done().into_bytes();
        text.resize(text.len().next_multiple_of(4), b' ');
        let bin_chunk = if self.bin.is_empty() { 0 } else { 8 + self.bin.len() };
        let total = 12 + 8 + text.len() + bin_chunk;
        let total = u32::try_from(total).map_err(|_| {
            Error::new(format!("glTF: the file would be {total} bytes, more than GLB's 4 GiB"))
        })?;
        out.write_all(b"glTF")?;
        out.write_all(&2u32.to_le_bytes())?;
        out.write_all(&total.to_le_bytes())?;
        out.write_all(&(text.len() as u32).to_le_bytes())?;
        out.write_all(b"JSON")?;
        out.write_all(&text)?;
        if !self.bin.is_empty() {
            out.write_all(&(self.bin.len() as u32).to_le_bytes())?;
            out.write_all(b"BIN\0")?;
            out.write_all(&self.bin)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn objects_read_back_as_json() {
        let inner = Obj::new().floats("f", &[0.1, -2.0, 1e-7]).done();
        let text = Obj::new()
            .str("s", "q\"uo\\te\n\u{1}é")
            .num("n", 7)
            .raw("o", &inner)
            .raw("a", &array(&["1", "[]"]))
            .done();
        let back: Value = serde_json::from_str(&text).unwrap();
        let want = json!({"s": "q\"uo\\te\n\u{1}é", "n": 7,
            "o": {"f": [0.1f32 as f64, -2.0, 1e-7f32 as f64]}, "a": [1, []]});
        assert_eq!(back, want, "{text}");
        // Each f32 is written so that it reads back exactly.
        assert!(text.contains("0.10000000149011612"), "{text}");
    }
}
