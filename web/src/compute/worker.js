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
// A compute is ONE core call, `solve`, then getters: the bundle carries everything the page
// draws, so playback needs no wasm call. Meshes and components are sent only when their key
// (computed by the core) differs from what the page already draws.
import init, {
  Velocurve,
  Sequence,
  SurfaceId,
  Method,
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

/** Points of the speed curve sent for the editor and plots. */
const SPEED_POINTS = 401;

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
   * `solve`, `meshes` and `coarseMeshes` only when the mesh key changed, and getters of the
   * results. */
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
const METHOD_NAMES = {
  [Method.Exact]: 'exact',
  [Method.Taylor]: 'taylor',
  [Method.TaylorProjected]: 'taylor-projected',
};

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

function sequence(b, seq) {
  const positions = b.positions(seq);
  const count = positions.length / 3;
  // Chord length to the next sample: what the eye sees as the spacing of the markers.
  const chord = new Float64Array(Math.max(count - 1, 0));
  for (let n = 0; n + 1 < count; n++) {
    const i = 3 * n;
    chord[n] = Math.hypot(
      positions[i + 3] - positions[i],
      positions[i + 4] - positions[i + 1],
      positions[i + 5] - positions[i + 2],
    );
  }
  const frames = b.frames(seq);
  // Per-frame columns the plots read, taken from the frame records.
  const column = (offset) => {
    const out = new Float64Array(count);
    for (let n = 0; n < count; n++) out[n] = frames[n * FrameField.Stride + offset];
    return out;
  };
  return {
    positions,
    t: column(FrameField.Time),
    s: column(FrameField.S),
    v: column(FrameField.V),
    vdot: seq === Sequence.Velocity ? column(FrameField.Vdot) : null,
    residual: column(FrameField.Residual),
    frames,
    arm: b.arm(seq),
    chord,
  };
}

/** Solve `sceneJson` and read everything the page draws (the bundle: see bundle.js); the
 * meshes and the trace only when they differ from what the page draws (`have`).
 * @returns {import('./bundle.js').Bundle} */
function compute(core, { sceneJson, have }) {
  state.calls = { solve: 0, meshes: 0, coarseMeshes: 0, getters: 0 };
  const b = solve(core, sceneJson);
  const meshKey = b.meshKey;
  let meshes = null;
  if (have?.meshKey !== meshKey) {
    // The scene's meshes and the coarse ones drawn while the user drags (lib.rs coarseMeshes).
    const m = core.meshes();
    const c = core.coarseMeshes();
    const flat = (h, w) => ({ positions: h.positions(w), normals: h.normals(w), indices: h.indices(w) });
    meshes = [SurfaceId.G, SurfaceId.Q].map((w) => ({ ...flat(m, w), coarse: flat(c, w) }));
    m.free();
    c.free();
  }
  const traceKey = b.traceKey;
  let trace = null;
  if (have?.traceKey !== traceKey) {
    const points = b.componentPoints();
    const starts = b.componentStarts();
    const closed = b.componentClosed();
    const components = [];
    for (let i = 0; i + 1 < starts.length; i++)
      components.push(points.slice(3 * starts[i], 3 * starts[i + 1]));
    trace = { components, closed: Array.from(closed, (c) => c === 1), active: 0 };
  }
  return {
    scene: b.scene(),
    count: b.count,
    length: b.length,
    method: METHOD_NAMES[b.method],
    meshKey,
    meshes,
    traceKey,
    trace,
    velocity: sequence(b, Sequence.Velocity),
    linear: sequence(b, Sequence.Linear),
    exact: b.method === Method.Exact ? null : b.exactPositions(),
    speed: b.speedCurve(SPEED_POINTS),
    errors: new Float64Array([b.maxResidual, b.maxPositionError, b.maxTimingError]),
    frameErrors: b.frameErrors(),
    bounds: b.bounds(),
    boundsAuto: b.boundsAuto,
    boundsClipped: b.boundsClipped,
    singular: b.singularPoints(),
    arm: b.armConfig(),
    // Kinematics and violations only for a scene with limits (they cost a pass per sequence).
    limits: b.hasLimits
      ? {
          velocity: b.kinematics(Sequence.Velocity),
          linear: b.kinematics(Sequence.Linear),
          violations: b.violations(),
        }
      : null,
    stats: Array.from(b.stats()),
    hasBvh: true,
    calls: state.calls,
    memory: state.wasm.memory.buffer.byteLength,
  };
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
