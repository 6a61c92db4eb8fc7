// The module Web Worker that owns the wasm core: the ONLY module importing the wasm package.
// Messages in:  {id, type: 'compute', sceneJson, have: {meshKey, traceKey}}
//               {id, type: 'bvh' | 'csv', sceneJson, sequence?, up?}   {id, type: 'layout'}
//               {id, type: 'gltf', sceneJson, surfaces?}
//               {id, type: 'fit', sceneJson, length?}  (loads the fit module on first use)
// Messages out: {id, bundle} (typed arrays transferred) | {id, text} | {id, layout}
//               | {id, bytes} (a Uint8Array, its buffer transferred: the .glb)
//               | {id, fitted: {scene, duration, length, jerk, phase}} | {id, error, field}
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
} from '../pkg/velocurve_wasm.js';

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

/** The second module (the same core with `fit` and `gltf`), loaded on the first "Fastest
 * within limits" or glTF export. */
let extraCore = null;
async function extra() {
  if (!extraCore) {
    const m = await import('../pkg-extra/velocurve_wasm.js');
    await m.default();
    extraCore = new m.Velocurve();
  }
  return extraCore;
}
const METHOD_NAMES = {
  [Method.Exact]: 'exact',
  [Method.Taylor]: 'taylor',
  [Method.TaylorProjected]: 'taylor-projected',
};

/** Calls into the core during the current compute, counted (sent with the bundle): one
 * `solve`, `meshes` only when the mesh key changed, and getters of the results. */
let calls = { solve: 0, meshes: 0, getters: 0 };

/** `obj` with every method call and property read counted in `calls` (methods of the handle
 * by name, everything read from a result as a getter). */
function counted(obj, isHandle) {
  return new Proxy(obj, {
    get(target, key) {
      const value = Reflect.get(target, key);
      if (typeof value !== 'function') {
        calls.getters++;
        return value;
      }
      return (...args) => {
        if (isHandle && key in calls) calls[key]++;
        else calls.getters++;
        const out = value.apply(target, args);
        return out && typeof out === 'object' && typeof out.free === 'function' ? counted(out, false) : out;
      };
    },
  });
}

const ready = init().then(() => counted(new Velocurve(), true));

/** The last solved scene's text and bundle, for exports of the scene on screen. */
let last = { sceneJson: null, bundle: null };

/** Solve `sceneJson` (one core call). Throws the core's Error (with .field) on bad input. */
function solve(core, sceneJson) {
  const bundle = core.solve(sceneJson);
  last.bundle?.free();
  last = { sceneJson, bundle };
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

function compute(core, { sceneJson, have }) {
  calls = { solve: 0, meshes: 0, getters: 0 };
  const b = solve(core, sceneJson);
  const meshKey = b.meshKey;
  let meshes = null;
  if (have?.meshKey !== meshKey) {
    const m = core.meshes();
    meshes = [SurfaceId.G, SurfaceId.Q].map((w) => ({
      positions: m.positions(w),
      normals: m.normals(w),
      indices: m.indices(w),
    }));
    m.free();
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
    calls,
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
  return last.sceneJson === sceneJson && last.bundle ? last.bundle : solve(core, sceneJson);
}

self.onmessage = async ({ data: msg }) => {
  try {
    const core = await ready;
    if (msg.type === 'compute') {
      const bundle = compute(core, msg);
      self.postMessage({ id: msg.id, bundle }, [...transferables(bundle)]);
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
    self.postMessage({ id: msg.id, error: e?.message ?? String(e), field: e?.field ?? null });
  }
};
