// The only module that imports the wasm package: loads it once and wraps the core handle.
import init, { Velocurve } from '../pkg/velocurve_wasm.js';

let ready = null;

/** Load the wasm module (once) and return a new core handle. */
export async function createCore() {
  ready ??= init();
  await ready;
  return new Velocurve();
}
