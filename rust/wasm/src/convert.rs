//! The two conversions of the boundary: a core [`Error`] to a JS `Error` with a `field`
//! property, and a `serde_json::Value` (the normalised scene, the arm) to a plain JS object.
//!
//! Why not `serde-wasm-bindgen`: these two objects are the only structured values that cross,
//! and a direct walk with `js_sys` is 30 lines with no new dependency.

use js_sys::{Array, Object, Reflect};
use serde_json::Value;
use velocurve_core::Error;
use wasm_bindgen::JsValue;

/// A JS `Error` whose message is the one-line text (`field: message`) and whose `field`
/// property is the field's path, when the error is about one.
pub fn js_error(e: &Error) -> JsValue {
    let err = js_sys::Error::new(&e.to_string());
    if let Some(field) = e.field() {
        // Setting a property on a fresh Error object cannot fail.
        let _ = Reflect::set(&err, &"field".into(), &field.into());
    }
    err.into()
}

/// `v` as a plain JS value: objects keep their key order, numbers are f64.
pub fn to_js(v: &Value) -> JsValue {
    match v {
        Value::Null => JsValue::NULL,
        Value::Bool(b) => JsValue::from_bool(*b),
        Value::Number(n) => JsValue::from_f64(n.as_f64().unwrap_or(f64::NAN)),
        Value::String(s) => JsValue::from_str(s),
        Value::Array(a) => a.iter().map(to_js).collect::<Array>().into(),
        Value::Object(m) => {
            let o = Object::new();
            for (k, x) in m {
                let _ = Reflect::set(&o, &JsValue::from_str(k), &to_js(x));
            }
            o.into()
        }
    }
}
