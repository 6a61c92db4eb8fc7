// The module Web Worker that owns the wasm core: the ONLY module importing the wasm package.
// Messages in:  {id, type: 'compute', sceneJson, have: {meshKey, traceKey}}
//               {id, type: 'bvh' | 'csv', sceneJson}
// Messages out: {id, bundle} (typed arrays transferred) | {id, text} | {id, error}
// A compute returns one bundle with everything the page draws, so playback needs no wasm call.
import init, { Velocurve } from '../pkg/velocurve_wasm.js';

/** Points of the speed curve sent for the editor and plots. */
const SPEED_POINTS = 401;
/** Floats per frame in frameData (8 xyz triples, then σ, v, v̇, T, t, s, residual). */
const FRAME_FLOATS = 31;
/** Floats per frame in armPoses (shoulder, elbow, wrist, tip xyz; reached; distance). */
const ARM_FLOATS = 14;

const ready = init().then(() => new Velocurve());

// The last meshes and trace, with the keys of the scene parts they depend on: a speed edit
// re-samples without re-meshing, and the page is sent only what it does not already have.
const cache = { meshKey: null, meshes: null, traceKey: null, trace: null };

const meshKeyOf = (s) => JSON.stringify([s.surfaces, s.params, s.bounds, s.resolution]);
const traceKeyOf = (s) => JSON.stringify([s.surfaces, s.params, s.bounds, s.start]);

function copyMeshes(meshes) {
  return meshes.map((m) => ({
    positions: m.positions.slice(),
    normals: m.normals.slice(),
    indices: m.indices.slice(),
  }));
}

function sequence(core, name) {
  const col = name === 'velocity' ? (c) => core.velocityColumn(c) : (c) => core.linearColumn(c);
  const positions = name === 'velocity' ? core.velocityPositions() : core.linearPositions();
  const count = positions.length / 3;
  // Every frame's data in one call (frameData for each frame, concatenated).
  const frames = core.frameDataAll(name);
  let arm = null;
  if (typeof core.armPoses === 'function') {
    arm = core.armPoses(name);
    if (arm.length !== count * ARM_FLOATS) arm = null;
  }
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
  return {
    positions,
    t: col('t'),
    s: col('s'),
    v: col('v'),
    vdot: name === 'velocity' ? col('vdot') : null,
    residual: col('residual'),
    frames,
    arm,
    chord,
  };
}

function compute(core, { sceneJson, have }) {
  core.setScene(sceneJson);
  const sceneText = core.sceneJson();
  const scene = JSON.parse(sceneText);

  const meshKey = meshKeyOf(scene);
  let meshes = null;
  if (have?.meshKey !== meshKey) {
    if (cache.meshKey !== meshKey) {
      cache.meshes = [0, 1].map((i) => {
        core.meshSurface(i, scene.resolution);
        return { positions: core.meshPositions(), normals: core.meshNormals(), indices: core.meshIndices() };
      });
      cache.meshKey = meshKey;
    }
    meshes = copyMeshes(cache.meshes);
  }

  const traceKey = traceKeyOf(scene);
  let trace = null;
  if (have?.traceKey !== traceKey) {
    if (cache.traceKey !== traceKey) {
      const n = core.traceCurve();
      const components = [];
      const closed = [];
      for (let i = 0; i < n; i++) {
        components.push(core.componentPoints(i));
        closed.push(core.componentClosed(i));
      }
      cache.trace = { components, closed, active: core.activeComponent() };
      cache.traceKey = traceKey;
    }
    const t = cache.trace;
    trace = { components: t.components.map((c) => c.slice()), closed: t.closed.slice(), active: t.active };
  }

  let arm = null;
  if (typeof core.armJson === 'function') {
    try {
      arm = JSON.parse(core.armJson());
    } catch {
      arm = null;
    }
  }

  return {
    scene,
    sceneText,
    count: core.sampleCount(),
    length: core.length(),
    method: core.method(),
    meshKey,
    meshes,
    traceKey,
    trace,
    velocity: sequence(core, 'velocity'),
    linear: sequence(core, 'linear'),
    speed: core.speedCurve(SPEED_POINTS),
    errors: core.errors(),
    singular: core.singularPoints(),
    arm,
    hasBvh: typeof core.bvh === 'function',
  };
}

/** Every ArrayBuffer under `value`, for the transfer list (each once). */
function transferables(value, out = new Set()) {
  if (ArrayBuffer.isView(value)) out.add(value.buffer);
  else if (Array.isArray(value)) for (const v of value) transferables(v, out);
  else if (value && typeof value === 'object') for (const v of Object.values(value)) transferables(v, out);
  return out;
}

/** The samples of both sequences as CSV: sequence,n,t,s,v,x,y,z,residual. */
function csv(core) {
  const rows = ['sequence,n,t,s,v,x,y,z,residual'];
  for (const name of ['linear', 'velocity']) {
    const col = name === 'velocity' ? (c) => core.velocityColumn(c) : (c) => core.linearColumn(c);
    const p = name === 'velocity' ? core.velocityPositions() : core.linearPositions();
    const [t, s, v, r] = ['t', 's', 'v', 'residual'].map(col);
    for (let n = 0; n < t.length; n++) {
      rows.push([name, n, t[n], s[n], v[n], p[3 * n], p[3 * n + 1], p[3 * n + 2], r[n]].join(','));
    }
  }
  return rows.join('\n') + '\n';
}

function load(core, sceneJson) {
  if (core.sceneJson() !== sceneJson) core.setScene(sceneJson);
}

self.onmessage = async ({ data: msg }) => {
  try {
    const core = await ready;
    if (msg.type === 'compute') {
      const bundle = compute(core, msg);
      self.postMessage({ id: msg.id, bundle }, [...transferables(bundle)]);
    } else if (msg.type === 'bvh') {
      if (typeof core.bvh !== 'function') throw new Error('this build of the core has no bvh()');
      load(core, msg.sceneJson);
      self.postMessage({ id: msg.id, text: core.bvh(msg.sequence ?? 'velocity') });
    } else if (msg.type === 'csv') {
      load(core, msg.sceneJson);
      self.postMessage({ id: msg.id, text: csv(core) });
    } else {
      throw new Error(`unknown message type '${msg.type}'`);
    }
  } catch (e) {
    self.postMessage({ id: msg.id, error: e?.message ?? String(e) });
  }
};
