//! A fitted scene, the answer of [`Velocurve::fit`](crate::Velocurve::fit) (cargo feature
//! `fit`: the page's second wasm module).

use crate::convert::to_js;
use js_sys::Float64Array;
use velocurve_core::topp::Fit;
use wasm_bindgen::prelude::*;

/// A fitted scene ([`Velocurve::fit`]).
#[wasm_bindgen]
pub struct Fitted {
    pub(crate) fit: Fit,
}

#[wasm_bindgen]
impl Fitted {
    /// The fitted scene (the input with its `speed` and `duration` replaced), a plain object
    /// in the scene file's form.
    pub fn scene(&self) -> JsValue {
        to_js(&self.fit.scene.to_json())
    }

    /// The fitted motion's duration, s.
    #[wasm_bindgen(getter)]
    pub fn duration(&self) -> f64 {
        self.fit.duration
    }

    /// The arc length fitted.
    #[wasm_bindgen(getter)]
    pub fn length(&self) -> f64 {
        self.fit.length
    }

    /// Whether the scene limits jerk (the third-order method was used).
    #[wasm_bindgen(getter)]
    pub fn jerk(&self) -> bool {
        self.fit.jerk
    }

    /// The phase plane at the grid points, [`PhaseField`](crate::PhaseField) layout.
    #[wasm_bindgen(js_name = phasePlane)]
    pub fn phase_plane(&self) -> Float64Array {
        let p = &self.fit.phase;
        let v: Vec<f64> = (0..p.s.len())
            .flat_map(|i| {
                [p.s[i], p.sdot_max[i], p.sdot_controllable[i], p.sdot.get(i).copied().unwrap_or(f64::NAN)]
            })
            .collect();
        Float64Array::from(&v[..])
    }
}
