// The worker's answer to a compute (worker.js `compute`): one solved scene, everything the page
// draws, so that playback needs no wasm call. The core makes it in one call, `Bundle.pack`,
// whose object literal in rust/wasm/src/pack.rs is the one list of the fields (the worker adds
// the meshes when they changed, `calls` and `memory`); the typedefs below document it for the
// page's modules. The page never writes to a bundle: it arrives
// frozen (freezeBundle, in client.js) and what the page derives from it is a view model
// (viewModel.js). Record layouts (`frames`, `arm`, `singular`, …) are layout.js's.

/**
 * One sequence of per-frame targets (velocity or linear interpolation).
 * @typedef {object} Sequence
 * @property {Float64Array} positions xyz per frame
 * @property {Float64Array} t time of each frame (s)
 * @property {Float64Array} s arc length at each frame
 * @property {Float64Array} v speed at each frame
 * @property {Float64Array | null} vdot the speed's time derivative (velocity sequence only)
 * @property {Float64Array} residual |g| + |q| at each frame's point
 * @property {Float64Array} frames layout.frame records (t, s, v, point, k, c, ∇g, ∇q, …)
 * @property {Float64Array | null} arm layout.arm records (the arm's pose per frame), null
 *   without an arm
 * @property {Float64Array} chord the chord length from each frame's point to the next
 */

/**
 * A surface's triangle mesh, with the coarse one drawn while the user drags.
 * @typedef {object} Mesh
 * @property {Float32Array} positions
 * @property {Float32Array} normals
 * @property {Uint32Array} indices
 * @property {{positions: Float32Array, normals: Float32Array, indices: Uint32Array}} coarse
 */

/**
 * The traced curve g = q = 0: its components (flat xyz each), which are loops, and the one
 * the motion runs on.
 * @typedef {object} Trace
 * @property {Float64Array[]} components
 * @property {boolean[]} closed
 * @property {number} active
 */

/**
 * @typedef {object} Bundle
 * @property {object} scene the scene as the core read it (defaults filled in): the valid scene
 * @property {number} count frames per sequence
 * @property {number} length the curve's arc length over the motion
 * @property {'exact' | 'taylor' | 'taylor-projected'} method the scene's method
 * @property {string} meshKey the core's key of the meshes (same key, same meshes)
 * @property {Mesh[] | null} meshes [g, q], null when the page already draws `meshKey`
 * @property {string} traceKey the core's key of the trace
 * @property {Trace | null} trace null when the page already draws `traceKey`
 * @property {Sequence} velocity targets by velocity interpolation (eq. 10)
 * @property {Sequence} linear targets by linear interpolation
 * @property {Float64Array | null} exact the exact samples (the ghosts), null for method exact
 * @property {Float64Array} speed layout.speed records of the speed curve v(t)
 * @property {Float64Array} errors [max residual, max position error, max timing error]
 * @property {Float64Array} frameErrors layout.errors records per frame
 * @property {Float64Array} bounds the box [x0, y0, z0, x1, y1, z1]
 * @property {boolean} boundsAuto whether the box was fitted to the curve
 * @property {boolean} boundsClipped whether the box cuts the curve
 * @property {Float64Array} singular layout.singular records (singular points passed)
 * @property {object | null} arm the arm as solved (lengths, base, …), null without an arm
 * @property {{velocity: Float64Array, linear: Float64Array, violations: Float64Array} | null}
 *   limits layout.kinematics records per sequence and layout.violation records, for a scene with
 *   limits only
 * @property {number[]} stats the core's counters of the solve
 * @property {boolean} hasBvh whether the BVH export applies
 * @property {{solve: number, meshes: number, coarseMeshes: number, getters: number}} calls the
 *   core calls this compute made (`getters`: the reads of the results, one `pack` per handle)
 * @property {number} memory bytes of wasm memory after the compute
 */

/**
 * Freeze `b` and every plain object and array under it, in place; typed arrays (which cannot be
 * frozen) are left as they are. Returns `b`.
 * @template T
 * @param {T} b
 * @returns {T}
 */
export function freezeBundle(b) {
  if (b && typeof b === 'object' && !ArrayBuffer.isView(b) && !Object.isFrozen(b)) {
    Object.freeze(b);
    for (const v of Object.values(b)) freezeBundle(v);
  }
  return b;
}
