// The module Web Worker that owns the wasm core: the ONLY module importing the wasm package.
// Messages in:  {id, type: 'compute', sceneJson, have: {meshKey, traceKey}}
//               {id, type: 'bvh' | 'csv', sceneJson, sequence?, up?}   {id, type: 'layout'}
//               {id, type: 'gltf', sceneJson, surfaces?}
//               {id, type: 'fit', sceneJson, length?}  (loads the fit module on first use)
//               {id, type: 'memory'}
// Messages out: {id, bundle} (typed arrays transferred) | {id, text} | {id, layout}
//               | {id, bytes} (a Uint8Array, its buffer transferred: the .glb)
//               | {id, fitted: {scene, duration, length, jerk, phase}} | {id, error, field}
//               | {id, memory} (bytes of wasm memory)
//               | {id, fatal}: the core trapped (a WebAssembly.RuntimeError, e.g. a Rust panic);
//                 the worker then closes itself, and the page starts a new one (client.js)
//               | {type: 'alive', name}: sent once the worker holds the Web Lock named after
//                 itself (self.name), which the browser releases when the worker is gone
// A compute is ONE core call, `solve`, then ONE `pack` of its result: the bundle carries
// everything the page draws, so playback needs no wasm call. Its fields are listed once, in
// rust/wasm/src/pack.rs. Meshes and components are sent only when their key (computed by the
// core) differs from what the page already draws.
import init, {
  Velocurve,
  Sequence,
  FrameField,
  ArmField,
  SpeedField,
  SingularField,
  ErrorField,
  KinematicsField,
  ViolationField,
  PhaseField,
  Limit,
} from '../../pkg/velocurve_wasm.js';

/** The buffer layouts, as the core defines them (plain numbers, for the page's modules). */
const LAYOUT = {
  frame: { ...FrameField },
  arm: { ...ArmField },
  speed: { ...SpeedField },
  singular: { ...SingularField },
  errors: { ...ErrorField },
  kinematics: { ...KinematicsField },
  violation: { ...ViolationField },
  phase: { ...PhaseField },
  limit: { ...Limit },
};

/** The worker's state. */
const state = {
  /** The wasm instance's exports (for its memory), once initialised. */
  wasm: null,
  /** The second module's core (the same core with `fit` and `gltf`), loaded on the first
   * "Fastest within limits" or glTF export. */
  extraCore: null,
  /** Calls into the core during the current compute, counted (sent with the bundle): one
   * `solve`, `meshes` and `coarseMeshes` only when the mesh key changed, and reads of the
   * results (`pack`: one per handle). */
  calls: { solve: 0, meshes: 0, coarseMeshes: 0, getters: 0 },
  /** The last solved scene's text and its core bundle, for exports of the scene on screen. */
  last: { sceneJson: null, bundle: null },
  /** Whether the page enabled the fault injection (the {type: 'crash'} message). */
  hooks: false,
};

async function extra() {
  if (!state.extraCore) {
    const m = await import('../../pkg-extra/velocurve_wasm.js');
    await m.default();
    state.extraCore = new m.Velocurve();
  }
  return state.extraCore;
}

/** `obj` with every method call and property read counted in `state.calls` (methods of the handle
 * by name, everything read from a result as a getter). */
function counted(obj, isHandle) {
  return new Proxy(obj, {
    get(target, key) {
      const value = Reflect.get(target, key);
      if (typeof value !== 'function') {
        state.calls.getters++;
        return value;
      }
      return (...args) => {
        if (isHandle && key in state.calls) state.calls[key]++;
        else state.calls.getters++;
        const out = value.apply(target, args);
        return out && typeof out === 'object' && typeof out.free === 'function' ? counted(out, false) : out;
      };
    },
  });
}

/** The counted core handle, once the wasm instance is initialised. */
const ready = init().then((exports) => {
  state.wasm = exports;
  return counted(new Velocurve(), true);
});

// Hold a lock for as long as this worker lives: the page waits for it to notice a worker that
// the browser (or the page) stopped without any event.
if (self.name && self.navigator?.locks) {
  navigator.locks.request(self.name, () => {
    self.postMessage({ type: 'alive', name: self.name });
    return new Promise(() => {});
  });
}

// ---- fault injection (test only) ------------------------------------------------------------
// {type: 'crash', mode} is honoured only after {type: 'test-hooks'}, which client.js sends only
// when the page was opened with window.__velocurveTestHooks set (the e2e tests and the soak).
const armed = { trap: 0, close: 0, hang: 0 };
/** A genuine wasm trap ('unreachable', what a Rust panic becomes in wasm), from a tiny module. */
function trap() {
  // (module (func (export "f") unreachable))
  // prettier-ignore
  const bytes = Uint8Array.of(0, 97, 115, 109, 1, 0, 0, 0, 1, 4, 1, 96, 0, 0, 3, 2, 1, 0, 7, 5, 1, 1, 102, 0, 0, 10, 5, 1, 3, 0, 0, 11);
  new WebAssembly.Instance(new WebAssembly.Module(bytes)).exports.f();
}
function crash({ mode, count = 1, ms = 0 }) {
  if (mode === 'trap') armed.trap = count;
  else if (mode === 'close') armed.close = 1;
  else if (mode === 'hang') armed.hang = ms;
  else if (mode === 'throw')
    setTimeout(() => {
      throw new Error('velocurve test fault: an uncaught error in the worker');
    });
  else throw new Error(`unknown crash mode '${mode}'`);
}

/** Solve `sceneJson` (one core call). Throws the core's Error (with .field) on bad input. */
function solve(core, sceneJson) {
  if (armed.trap > 0) {
    armed.trap--;
    trap();
  }
  const bundle = core.solve(sceneJson);
  state.last.bundle?.free();
  state.last = { sceneJson, bundle };
  return bundle;
}

/** Solve `sceneJson` and pack everything the page draws (the bundle: see bundle.js); the
 * meshes and the trace only when they differ from what the page draws (`have`).
 * @returns {import('./bundle.js').Bundle} */
function compute(core, { sceneJson, have }) {
  state.calls = { solve: 0, meshes: 0, coarseMeshes: 0, getters: 0 };
  const bundle = solve(core, sceneJson).pack(have?.traceKey);
  if (have?.meshKey !== bundle.meshKey) {
    // The scene's meshes and the coarse ones drawn while the user drags (lib.rs coarseMeshes).
    const fine = core.meshes().pack();
    const coarse = core.coarseMeshes().pack();
    bundle.meshes = fine.map((mesh, w) => ({ ...mesh, coarse: coarse[w] }));
  }
  return Object.assign(bundle, { calls: state.calls, memory: state.wasm.memory.buffer.byteLength });
}

/** Every ArrayBuffer under `value`, for the transfer list (each once). */
function transferables(value, out = new Set()) {
  if (ArrayBuffer.isView(value)) out.add(value.buffer);
  else if (Array.isArray(value)) for (const v of value) transferables(v, out);
  else if (value && typeof value === 'object') for (const v of Object.values(value)) transferables(v, out);
  return out;
}

/** The bundle of `sceneJson`: the last one when it is the scene on screen. */
function bundleOf(core, sceneJson) {
  const { last } = state;
  return last.sceneJson === sceneJson && last.bundle ? last.bundle : solve(core, sceneJson);
}

self.onmessage = async ({ data: msg }) => {
  try {
    const core = await ready;
    if (msg.type === 'compute') {
      if (armed.close > 0) {
        // Gone before answering, whatever the answer would have been (also for a scene the core
        // refuses: an edit whose every compute is an error must recover too).
        armed.close = 0;
        self.close();
        return;
      }
      const bundle = compute(core, msg);
      if (armed.hang > 0) {
        const until = performance.now() + armed.hang;
        armed.hang = 0;
        while (performance.now() < until);
      }
      self.postMessage({ id: msg.id, bundle }, [...transferables(bundle)]);
    } else if (msg.type === 'memory') {
      self.postMessage({ id: msg.id, memory: state.wasm.memory.buffer.byteLength });
    } else if (msg.type === 'test-hooks') {
      state.hooks = true;
    } else if (msg.type === 'crash' && state.hooks) {
      crash(msg);
    } else if (msg.type === 'layout') {
      self.postMessage({ id: msg.id, layout: LAYOUT });
    } else if (msg.type === 'bvh') {
      const seq = msg.sequence === 'linear' ? Sequence.Linear : Sequence.Velocity;
      const up = msg.up === 'y' ? 'y' : 'z';
      self.postMessage({ id: msg.id, text: bundleOf(core, msg.sceneJson).bvhWith(seq, { up }) });
    } else if (msg.type === 'gltf') {
      const b = (await extra()).solve(msg.sceneJson);
      const bytes = b.gltf({ surfaces: msg.surfaces !== false });
      b.free();
      self.postMessage({ id: msg.id, bytes }, [bytes.buffer]);
    } else if (msg.type === 'fit') {
      const f = (await extra()).fit(msg.sceneJson, msg.length ?? undefined);
      const fitted = {
        scene: f.scene(),
        duration: f.duration,
        length: f.length,
        jerk: f.jerk,
        phase: f.phasePlane(),
      };
      f.free();
      self.postMessage({ id: msg.id, fitted }, [fitted.phase.buffer]);
    } else if (msg.type === 'csv') {
      self.postMessage({ id: msg.id, text: bundleOf(core, msg.sceneJson).csv() });
    } else {
      throw new Error(`unknown message type '${msg.type}'`);
    }
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      // A trap leaves the instance in an unknown state (a borrow held, the allocator mid-way):
      // say so, and let the page start a fresh worker.
      self.postMessage({ id: msg.id, fatal: `${e.name}: ${e.message}` });
      self.close();
      return;
    }
    self.postMessage({ id: msg.id, error: e?.message ?? String(e), field: e?.field ?? null });
  }
};
