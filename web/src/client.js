// The main thread's side of the worker (web/src/worker.js). compute() posts {id, sceneJson};
// at most one compute is in flight and at most one waits behind it (the newest: a drag that
// outruns the core skips intermediate scenes). A response older than the newest request is
// stale: it resolves {stale: true} and is not drawn.

export function createClient({ onBusy = () => {} } = {}) {
  const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  let nextId = 1;
  let newest = 0; // id of the newest compute request
  let inFlight = null; // {id, resolve}
  let queued = null; // {sceneJson, have, resolve}, not yet posted
  const calls = new Map(); // id → {resolve, reject} for bvh/csv/gltf

  const busy = () => onBusy(Boolean(inFlight || queued));

  function post(req) {
    const id = nextId++;
    newest = id;
    inFlight = { id, resolve: req.resolve };
    worker.postMessage({ id, type: 'compute', sceneJson: req.sceneJson, have: req.have() });
  }

  worker.onmessage = ({ data }) => {
    const call = calls.get(data.id);
    if (call) {
      calls.delete(data.id);
      if (data.error !== undefined)
        call.reject(Object.assign(new Error(data.error), { field: data.field ?? null }));
      else call.resolve(data.text ?? data.bytes ?? data.layout ?? data.fitted);
      return;
    }
    if (!inFlight || inFlight.id !== data.id) return;
    const done = inFlight;
    inFlight = null;
    if (queued) {
      // A newer scene is waiting: this answer is already out of date.
      done.resolve({ stale: true });
      const q = queued;
      queued = null;
      post(q);
    } else if (data.id !== newest) {
      done.resolve({ stale: true });
    } else if (data.error !== undefined) {
      done.resolve({ error: data.error, field: data.field ?? null });
    } else {
      done.resolve({ bundle: data.bundle });
    }
    busy();
  };
  worker.onerror = (e) => {
    const msg = `the core worker failed: ${e.message ?? 'unknown error'}`;
    inFlight?.resolve({ error: msg, field: null });
    queued?.resolve({ error: msg, field: null });
    inFlight = queued = null;
    busy();
  };

  /** Compute a scene (JSON text). `have()` returns the {meshKey, traceKey} the page already
   * draws, evaluated when the request is posted. Resolves {bundle} | {error, field} | {stale}. */
  function compute(sceneJson, have = () => ({})) {
    return new Promise((resolve) => {
      const req = { sceneJson, have, resolve };
      if (inFlight) {
        queued?.resolve({ stale: true });
        queued = req;
      } else {
        post(req);
      }
      busy();
    });
  }

  /** Ask the worker for an export of a scene: text ('bvh', 'csv') or a Uint8Array ('gltf'). */
  function exportText(type, sceneJson, extra = {}) {
    const id = nextId++;
    return new Promise((resolve, reject) => {
      calls.set(id, { resolve, reject });
      worker.postMessage({ id, type, sceneJson, ...extra });
    });
  }

  /** The core's buffer layouts ({frame, arm, speed, singular}: field → offset, and Stride). */
  function layout() {
    const id = nextId++;
    return new Promise((resolve, reject) => {
      calls.set(id, { resolve, reject });
      worker.postMessage({ id, type: 'layout' });
    });
  }

  return {
    compute,
    exportText,
    layout,
    get busy() {
      return Boolean(inFlight || queued);
    },
  };
}
