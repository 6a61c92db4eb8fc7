//! wasm-bindgen layer over `velocurve-core`: one call per scene.
//!
//! ```js
//! const core = new Velocurve();
//! const b = core.solve(sceneJson);      // Bundle; throws an Error with .field on bad input
//! const bundle = b.pack(drawnTraceKey); // everything the page draws, ONE plain object
//! if (bundle.meshKey !== drawnMeshKey) core.meshes().pack();   // [g, q] meshes, only when g,
//!                                       // q, params, box or resolution changed
//! ```
//! [`Velocurve::solve`] runs `Scene::solve` (reusing the previous trace when it can) and returns
//! a [`Bundle`]; [`Bundle::pack`] copies out every buffer the page draws in one call, as one
//! object whose fields are listed once, in src/pack.rs (the page's JSDoc of the same object is
//! web/src/compute/bundle.js). The layout of each flat buffer in it is defined once, in
//! src/layouts.rs, as a `#[wasm_bindgen]` enum of offsets ([`FrameField`], [`ArmField`],
//! [`SpeedField`], [`SingularField`], …) that JavaScript imports by name, after rapier's
//! `DebugRenderBuffers`. No JSON text crosses the boundary but the scene going in: the
//! normalised scene and the arm configuration come out as plain JS objects ([`to_js`]), errors
//! as `Error` objects whose `field` property names the scene field (when there is one). The
//! exports of the scene are methods of their own (`bvhWith`, `csv`, `gltf`). Call `free()` on
//! handles that are no longer needed (`Meshes.pack` frees its handle).
//!
//! # Kinematics, limits and the fastest timing (issue 12)
//! ```js
//! bundle.limits.velocity;            // Float64Array, KinematicsField.Stride numbers per frame
//! bundle.limits.violations;          // Float64Array, ViolationField.Stride numbers per run of
//!                                    // frames over a limit (both sequences); limits: null
//!                                    // without the scene's limits
//! const f = core.fit(sceneJson);     // Fitted; throws an Error with .field (limits, limits.jerk,
//! const f = core.fit(sceneJson, 12); //   length, …); the length defaults to one loop
//! f.scene();                         // the fitted scene, a plain object in the scene file's form
//! f.duration; f.length; f.jerk;      // seconds, arc length, whether jerk (third order) was fitted
//! f.phasePlane();                    // Float64Array, PhaseField.Stride numbers per grid point
//! ```
//! The kinematics are computed by the pack of a scene with limits (two frame evaluations per
//! sample for dc/ds) and kept; `Velocurve.fit` is the slow call (tens of milliseconds for
//! second-order limits, up to about a second with `jerk`): run it in the worker. A fitted
//! scene is an ordinary scene: pass `JSON.stringify(f.scene())` to `solve`.
//!
//! `fit` and `Fitted` exist only with the cargo feature `fit`, and `Bundle.gltf` only with the
//! feature `gltf`, which the page's main module leaves out: together they add about a fifth to
//! the module the first view waits for. `scripts/setup.sh` builds the second module beside the
//! first (`--out-dir ../../web/pkg-extra -- --features fit,gltf`); the worker loads it on the
//! first fit or glTF export. It has every export of the main module too.

#[cfg(feature = "bench")]
mod bench;
mod convert;
#[cfg(feature = "fit")]
mod fitted;
mod layouts;
mod pack;

#[cfg(feature = "fit")]
pub use fitted::Fitted;
pub use layouts::*;
pub use pack::SPEED_POINTS;

use convert::js_error;
#[cfg(doc)]
use convert::to_js;
#[cfg(feature = "gltf")]
use js_sys::Uint8Array;
use std::rc::Rc;
#[cfg(feature = "gltf")]
use velocurve_core::export::GltfOptions;
use velocurve_core::export::{self, BvhOptions, Up};
use velocurve_core::solve::Which;
use velocurve_core::{Mesh, Mesher, Scene, Solution};
use wasm_bindgen::prelude::*;

/// The handle: the last solution (so that a speed edit reuses its trace) and the last meshes
/// with their key.
#[wasm_bindgen]
pub struct Velocurve {
    last: Option<Rc<Solution>>,
    mesher: Mesher,
    meshes: Option<(u64, Rc<[Mesh; 2]>)>,
    coarse: Option<(u64, Rc<[Mesh; 2]>)>,
}

impl Default for Velocurve {
    fn default() -> Self {
        Self::new()
    }
}

fn hex(key: u64) -> String {
    format!("{key:016x}")
}

#[wasm_bindgen]
impl Velocurve {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Velocurve {
        // A panic is a bug: in debug builds, report it on the console with its message.
        #[cfg(debug_assertions)]
        console_error_panic_hook::set_once();
        Velocurve { last: None, mesher: Mesher::default(), meshes: None, coarse: None }
    }

    /// Validate and solve a scene (JSON text): samples, errors, arm, trace. On error the
    /// previous solution stays and the thrown `Error` has the message and, when the problem is
    /// one field, `field` (e.g. `"fps"`, `"speed.knots[2]"`).
    pub fn solve(&mut self, json: &str) -> Result<Bundle, JsValue> {
        let scene = Scene::from_json_str(json).map_err(|e| js_error(&e))?;
        let sol = Rc::new(scene.solve_reusing(self.last.as_deref()).map_err(|e| js_error(&e))?);
        self.last = Some(sol.clone());
        Ok(Bundle { sol })
    }

    /// The fastest rest-to-rest timing within the scene's `limits` over arc length `length`
    /// (default: one loop of the start's closed component): `velocurve fit`. Throws an `Error`
    /// with `field` (`limits`, `limits.jerk`, `length`, …) on bad input. Only with the `fit`
    /// feature (see the module docs).
    #[cfg(feature = "fit")]
    pub fn fit(&mut self, json: &str, length: Option<f64>) -> Result<Fitted, JsValue> {
        let scene = Scene::from_json_str(json).map_err(|e| js_error(&e))?;
        let fit = scene.fit(length).map_err(|e| js_error(&e))?;
        Ok(Fitted { fit })
    }

    /// Both surfaces of the last solution, meshed over its box at its resolution; cached by
    /// `Scene::mesh_key`, so calling it again for an unchanged key costs nothing.
    pub fn meshes(&mut self) -> Result<Meshes, JsError> {
        let sol = self.last.as_ref().ok_or_else(|| JsError::new("no scene solved"))?;
        cached(&mut self.meshes, &mut self.mesher, sol, sol.scene.resolution)
    }

    /// Both surfaces of the last solution at [`coarse_resolution`] of its resolution: what the
    /// page draws while the scene changes in quick succession (a slider drag), where a frame's
    /// cost in software WebGL is the surfaces' triangles (a quarter of them here). Cached by
    /// `Scene::mesh_key` as [`Velocurve::meshes`] is.
    #[wasm_bindgen(js_name = coarseMeshes)]
    pub fn coarse_meshes(&mut self) -> Result<Meshes, JsError> {
        let sol = self.last.as_ref().ok_or_else(|| JsError::new("no scene solved"))?;
        cached(&mut self.coarse, &mut self.mesher, sol, coarse_resolution(sol.scene.resolution))
    }
}

/// g and q of `sol` meshed at `resolution`, from `slot` when it holds them for the scene's mesh
/// key (then at no cost), else meshed and kept there.
fn cached(
    slot: &mut Option<(u64, Rc<[Mesh; 2]>)>,
    mesher: &mut Mesher,
    sol: &Solution,
    resolution: u32,
) -> Result<Meshes, JsError> {
    let key = sol.scene.mesh_key();
    if let Some((k, m)) = slot {
        if *k == key {
            return Ok(Meshes { key, meshes: m.clone() });
        }
    }
    let mut one = |which| sol.mesh_at(mesher, which, resolution).map_err(|e| JsError::new(&e.to_string()));
    let meshes = Rc::new([one(Which::G)?, one(Which::Q)?]);
    *slot = Some((key, meshes.clone()));
    Ok(Meshes { key, meshes })
}

/// The resolution of the coarse meshes ([`Velocurve::coarse_meshes`]) for a scene's
/// `resolution`: half of it, rounded up, and at least 2 (the same mesh below 4).
pub fn coarse_resolution(resolution: u32) -> u32 {
    resolution.div_ceil(2).max(2)
}

#[cfg(test)]
mod tests {
    #[test]
    fn coarse_resolution_halves_rounding_up() {
        let got: Vec<u32> = [2, 3, 4, 5, 47, 48, 256].map(super::coarse_resolution).to_vec();
        assert_eq!(got, [2, 2, 2, 3, 24, 24, 128]);
    }
}

/// Everything computed for one scene ([`Solution`]): the page reads it all at once with
/// [`Bundle::pack`] (src/pack.rs); the exports (BVH, CSV, glTF) are methods of their own.
#[wasm_bindgen]
pub struct Bundle {
    sol: Rc<Solution>,
}

#[wasm_bindgen]
impl Bundle {
    /// The arm's motion along `seq` as a BVH file (the text of `velocurve bvh`).
    pub fn bvh(&self, seq: Sequence) -> String {
        export::bvh::to_string(&self.sol, &BvhOptions { sequence: seq.into(), up: Up::Z })
    }

    /// The arm's motion along `seq` as BVH with options `{up: 'z' | 'y'}` (default `'z'`, the
    /// scene's axes; `'y'`: (x, y, z) ↦ (x, z, −y), the text of `velocurve bvh --up y`).
    #[wasm_bindgen(js_name = bvhWith)]
    pub fn bvh_with(&self, seq: Sequence, options: JsValue) -> Result<String, JsError> {
        let up = match js_sys::Reflect::get(&options, &"up".into()).ok().and_then(|v| v.as_string()) {
            None => Up::Z,
            Some(s) => {
                Up::parse(&s).ok_or_else(|| JsError::new(&format!("up: expected 'z' or 'y', got '{s}'")))?
            }
        };
        Ok(export::bvh::to_string(&self.sol, &BvhOptions { sequence: seq.into(), up }))
    }

    /// The scene as binary glTF 2.0 (the bytes of `velocurve gltf`), options `{surfaces: bool}`
    /// (default true: both surfaces meshed at the scene's resolution, which is most of the time
    /// and size). Only with the feature `gltf` (the page's second module).
    #[cfg(feature = "gltf")]
    pub fn gltf(&self, options: JsValue) -> Result<Uint8Array, JsError> {
        let surfaces = js_sys::Reflect::get(&options, &"surfaces".into()).ok().and_then(|v| v.as_bool());
        let options = GltfOptions { surfaces: surfaces.unwrap_or(true) };
        let bytes = export::gltf::to_bytes(&self.sol, &options, &mut Mesher::default())
            .map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Uint8Array::from(&bytes[..]))
    }

    /// Both sequences as CSV (the text of `velocurve sample --format csv`).
    pub fn csv(&self) -> String {
        export::csv::to_string(&self.sol)
    }
}

/// Both surface meshes of a solution (g then q).
#[wasm_bindgen]
pub struct Meshes {
    key: u64,
    meshes: Rc<[Mesh; 2]>,
}

#[wasm_bindgen]
impl Meshes {
    /// The `Bundle.meshKey` these meshes belong to.
    #[wasm_bindgen(getter)]
    pub fn key(&self) -> String {
        hex(self.key)
    }
}
