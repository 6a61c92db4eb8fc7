//! Benchmark exports: the kernels of `velocurve_bench` (`rust/bench`), run N times per call, so that
//! `bench/page.mjs` can time them with `performance.now()` against the same kernels run
//! natively. Not used by the app (the page never constructs a [`BenchKernels`]).

use js_sys::{Float64Array, Uint32Array};
use velocurve_bench::{Bench, Sizes};
use wasm_bindgen::prelude::*;

/// The prepared kernels (scene, curve, targets, buffers). Call `free()` when done.
#[wasm_bindgen]
pub struct BenchKernels {
    bench: Bench,
}

fn js(e: velocurve_core::Error) -> JsError {
    JsError::new(&e.to_string())
}

#[wasm_bindgen]
impl BenchKernels {
    /// Prepare the kernels at the benchmark sizes, or the tiny smoke-test sizes.
    #[wasm_bindgen(constructor)]
    pub fn new(smoke: bool) -> Result<BenchKernels, JsError> {
        let sizes = if smoke { Sizes::SMOKE } else { Sizes::FULL };
        Ok(BenchKernels { bench: Bench::new(sizes).map_err(js)? })
    }

    /// The scene, sizes, arc-length targets and kernel list as JSON (for the JS baseline).
    #[wasm_bindgen(js_name = specJson)]
    pub fn spec_json(&self) -> String {
        self.bench.spec_json()
    }

    /// Run kernel `name` `times` times; returns the sum of the checksums.
    pub fn run(&mut self, name: &str, times: u32) -> Result<f64, JsError> {
        let mut sum = 0.0;
        for _ in 0..times {
            sum += self.bench.run(name).map_err(js)?;
        }
        Ok(sum)
    }

    /// Positions of the exact velocity samples, x, y, z per frame.
    #[wasm_bindgen(js_name = exactPositions)]
    pub fn exact_positions(&self) -> Result<Float64Array, JsError> {
        Ok(Float64Array::from(&self.bench.exact_positions().map_err(js)?[..]))
    }

    /// Vertex and triangle counts of the g mesh at the first mesh resolution.
    #[wasm_bindgen(js_name = meshCounts)]
    pub fn mesh_counts(&mut self) -> Result<Uint32Array, JsError> {
        let (v, t) = self.bench.mesh_counts().map_err(js)?;
        Ok(Uint32Array::from(&[v as u32, t as u32][..]))
    }
}
