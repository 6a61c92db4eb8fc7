// The main thread's side of the worker (web/src/worker.js). compute() posts {id, sceneJson};
// at most one compute is in flight and at most one waits behind it (the newest: a drag that
// outruns the core skips intermediate scenes). An answer that finds a newer scene waiting is
// still newer than what the page shows: a bundle resolves {bundle, superseded: true} and is
// drawn, and the waiting scene is posted once the page says it showed it (drawn(), at most
// HOLD_MS later): a drag whose inputs came faster than the core answered showed nothing until
// it stopped (bench/fluid.mjs: 5 results in 3 s at 50 inputs/s), and a worker computing while
// the page draws took the CPU software WebGL needs (results come as fast as they are drawn).
// An error then resolves {stale: true}, as any answer older than the newest request.
// cancel() stops a compute (a new worker).
//
// The worker may die: a wasm trap (the worker answers {fatal} and closes itself: a trapped
// instance is not trusted again), an uncaught error ('error'), a message that cannot be read
// ('messageerror'), or a browser that kills it (no event at all: the worker holds a Web Lock
// named after itself, which the browser releases when the worker is gone, and the page waits for
// that lock). A request that gets no answer within `watchdogMs` counts as a hung worker. Then a
// new worker is started, what was pending is sent again (the newest compute, exports, layout),
// and `onRestart({reason, resent, hung})` tells the page. A request that was pending when the worker
// died twice is answered with an error instead (the scene itself may kill it); a request the
// watchdog gave up on is not sent again (it would hang again).
//
// Test hooks (fault injection) exist only when the page was opened with
// `window.__velocurveTestHooks = true` set before its scripts run (the e2e tests and the soak do
// this with an init script): `faults` below, and the worker's {type: 'crash'} message.

/** How long a request may go unanswered before the worker counts as hung: far above any scene
 * within the core's limits on a loaded machine (the heaviest take seconds), so it never fires
 * on a legitimate compute; a dead worker is noticed at once through its lock. */
export const WATCHDOG_MS = 60_000;
/** A request pending at this many worker deaths is answered with an error. */
const MAX_ATTEMPTS = 2;
/** Restarts in a row without one answer before the page stops restarting (until the next
 * request): a worker that cannot even start must not loop. */
const MAX_RESTARTS_IN_A_ROW = 4;
/** The longest a newer scene waits for the page to draw a superseded answer (see drawn()). */
const HOLD_MS = 1000;

let instances = 0;

export function createClient({ onBusy = () => {}, onRestart = () => {}, watchdogMs = WATCHDOG_MS } = {}) {
  const hooks = Boolean(globalThis.__velocurveTestHooks);
  const tag = `velocurve-core-${Date.now().toString(36)}-${Math.random().toString(36).slice(2)}-${instances++}`;
  let worker = null;
  let generation = 0;
  let restarts = 0;
  let failuresInARow = 0;
  let nextId = 1;
  let newest = 0; // id of the newest compute request
  let inFlight = null; // {id, req, attempts}
  let queued = null; // {sceneJson, have, resolve}, not yet posted
  let holding = 0; // a timer while a superseded answer is being drawn (queued waits, see drawn)
  const calls = new Map(); // id → {msg, resolve, reject, attempts} for bvh/csv/gltf/fit/layout/memory
  let watchdog = 0;
  let trapAlways = false; // test hook: every new worker traps on every solve

  const busy = () => onBusy(Boolean(inFlight || queued));

  function spawn() {
    generation++;
    const gen = generation;
    const name = `${tag}-${gen}`;
    const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module', name });
    w.onmessage = ({ data }) => gen === generation && onMessage(data);
    w.onerror = (e) => {
      e.preventDefault?.(); // handled here: the page restarts the worker
      if (gen === generation) restart(`an error in the worker: ${e.message || 'unknown error'}`);
    };
    w.onmessageerror = () => gen === generation && restart('a message from the worker could not be read');
    if (hooks) w.postMessage({ type: 'test-hooks' });
    if (hooks && trapAlways) w.postMessage({ type: 'crash', mode: 'trap', count: Infinity });
    worker = w;
    return name;
  }

  /** The worker holds the lock `name` from its start: the page gets it when the worker is gone. */
  function watchLock(name, gen) {
    navigator.locks?.request(name, () => {
      if (gen === generation) restart('the worker was stopped');
    });
  }

  function armWatchdog() {
    clearTimeout(watchdog);
    if (inFlight || calls.size) watchdog = setTimeout(onWatchdog, watchdogMs);
  }

  function onWatchdog() {
    // The oldest pending request waited too long: answer it with an error and do not send it
    // again; the rest are sent to the new worker.
    const secs = Math.round(watchdogMs / 1000);
    const msg = `the computing worker gave no answer within ${secs} s`;
    if (inFlight) {
      inFlight.req.resolve({ error: msg, field: null });
      inFlight = null;
    } else {
      for (const c of calls.values()) c.reject(new Error(msg));
      calls.clear();
    }
    restart(`no answer within ${secs} s`, { hung: true });
  }

  function post(req, attempts = 0) {
    const id = nextId++;
    newest = id;
    inFlight = { id, req, attempts };
    worker.postMessage({ id, type: 'compute', sceneJson: req.sceneJson, have: req.have() });
    armWatchdog();
  }

  function onMessage(data) {
    if (data.type === 'alive') {
      watchLock(data.name, generation);
      return;
    }
    if (data.fatal !== undefined) {
      restart(`the core crashed: ${data.fatal}`);
      return;
    }
    failuresInARow = 0;
    const call = calls.get(data.id);
    if (call) {
      calls.delete(data.id);
      armWatchdog();
      if (data.error !== undefined)
        call.reject(Object.assign(new Error(data.error), { field: data.field ?? null }));
      else call.resolve(data.text ?? data.bytes ?? data.layout ?? data.fitted ?? data.memory);
      return;
    }
    if (!inFlight || inFlight.id !== data.id) return;
    const done = inFlight;
    inFlight = null;
    if (queued && data.error === undefined) {
      // The newer scene waits until this one is drawn (drawn()): posted now, its `have` would
      // not name the meshes and curves the page is about to draw.
      holding = setTimeout(drawn, HOLD_MS);
      done.req.resolve({ bundle: data.bundle, superseded: true });
    } else if (queued) {
      const q = queued;
      queued = null;
      post(q);
      done.req.resolve({ stale: true });
    } else if (data.id !== newest) {
      done.req.resolve({ stale: true });
    } else if (data.error !== undefined) {
      done.req.resolve({ error: data.error, field: data.field ?? null });
    } else {
      done.req.resolve({ bundle: data.bundle });
    }
    armWatchdog();
    busy();
  }

  /** Replace the worker and send again what it had not answered. A cancel (see `cancel`) is
   * not a failure: it is neither counted nor reported. */
  function restart(reason, { hung = false, cancelled = false } = {}) {
    clearTimeout(watchdog);
    clearTimeout(holding);
    holding = 0;
    const old = worker;
    worker = null;
    generation++; // the old worker's messages, errors and lock are ignored from now on
    old?.terminate();
    if (!cancelled) {
      restarts++;
      failuresInARow++;
    }
    const lost = `the computing worker stopped (${reason})`;
    if (failuresInARow > MAX_RESTARTS_IN_A_ROW) {
      // Do not loop: answer everything with the error; the next request starts a worker again.
      inFlight?.req.resolve({ error: `${lost} ${failuresInARow} times in a row`, field: null });
      queued?.resolve({ error: `${lost} ${failuresInARow} times in a row`, field: null });
      for (const c of calls.values()) c.reject(new Error(lost));
      inFlight = queued = null;
      calls.clear();
      busy();
      onRestart({ reason, resent: false, gaveUp: true });
      return;
    }
    spawn();
    let resent = false;
    for (const [id, c] of calls) {
      if (++c.attempts >= MAX_ATTEMPTS) {
        calls.delete(id);
        c.reject(new Error(`${lost} twice while working on it`));
      } else {
        worker.postMessage(c.msg);
      }
    }
    if (inFlight) {
      const { req, attempts } = inFlight;
      inFlight = null;
      if (queued) {
        // The newest scene goes first; the one that was computing is out of date anyway.
        req.resolve({ stale: true });
        const q = queued;
        queued = null;
        post(q);
      } else if (attempts + 1 >= MAX_ATTEMPTS) {
        req.resolve({ error: `${lost} twice while computing this scene`, field: null });
      } else {
        post(req, attempts + 1);
      }
      resent = true;
    } else if (queued) {
      const q = queued;
      queued = null;
      post(q);
      resent = true;
    }
    armWatchdog();
    busy();
    if (!cancelled) onRestart({ reason, resent, hung, gaveUp: false });
  }

  /** Stop the compute in flight and the one queued (a scene that takes too long): the worker is
   * replaced by a new one, both resolve {cancelled: true}, and pending exports are sent again.
   * False when nothing was computing. */
  function cancel() {
    if (!inFlight && !queued) return false;
    inFlight?.req.resolve({ cancelled: true });
    queued?.resolve({ cancelled: true });
    inFlight = queued = null;
    newest = nextId; // an answer still on its way is stale
    restart('cancelled', { cancelled: true });
    return true;
  }

  function ensureWorker() {
    if (!worker) {
      failuresInARow = 0;
      spawn();
    }
  }

  let early = null; // {sceneJson, answer}: see prefetch

  /** Start computing the scene the page will show first, before the page is built (its WebGL
   * context and shaders take most of a second in software WebGL): the first compute() of the
   * same text, with nothing drawn yet, takes this answer instead of asking again. */
  function prefetch(sceneJson) {
    early = { sceneJson, answer: compute(sceneJson) };
  }

  /** Compute a scene (JSON text). `have()` returns the {meshKey, traceKey} the page already
   * draws, evaluated when the request is posted. Resolves {bundle} | {error, field} | {stale}. */
  function compute(sceneJson, have = () => ({})) {
    if (early) {
      const { sceneJson: text, answer } = early;
      early = null;
      const h = have();
      if (text === sceneJson && !h.meshKey && !h.traceKey) return answer;
    }
    ensureWorker();
    return new Promise((resolve) => {
      const req = { sceneJson, have, resolve };
      if (inFlight || holding) {
        queued?.resolve({ stale: true });
        queued = req;
      } else {
        post(req);
      }
      busy();
    });
  }

  /** The page showed the superseded answer: the scene waiting is posted. */
  function drawn() {
    if (!holding) return;
    clearTimeout(holding);
    holding = 0;
    if (queued && !inFlight && worker) {
      const q = queued;
      queued = null;
      post(q);
    }
    busy();
  }

  function call(msg) {
    ensureWorker();
    const id = nextId++;
    return new Promise((resolve, reject) => {
      const m = { id, ...msg };
      calls.set(id, { msg: m, resolve, reject, attempts: 0 });
      worker.postMessage(m);
      armWatchdog();
    });
  }

  /** Ask the worker for an export of a scene: text ('bvh', 'csv'), a Uint8Array ('gltf'), or
   * the fitted profile ('fit'). */
  const exportText = (type, sceneJson, extra = {}) => call({ type, sceneJson, ...extra });
  /** The core's buffer layouts ({frame, arm, speed, singular}: field → offset, and Stride). */
  const layout = () => call({ type: 'layout' });
  /** The worker's wasm memory, in bytes (it only grows; a new worker starts small). */
  const memory = () => call({ type: 'memory' });

  spawn();

  /** Fault injection, for the e2e tests and the soak only (see the top of this file). */
  const faults = hooks
    ? {
        /** Kill the worker as a browser would: no event, no answer. */
        terminate: () => worker?.terminate(),
        /** Ask the worker to fail: 'trap' (the next `n` solves trap), 'close' (the next compute
         * closes the worker instead of answering), 'throw' (an uncaught error), 'hang' (the next
         * compute blocks `ms` before answering). */
        crash: (mode, opts = {}) => worker?.postMessage({ type: 'crash', mode, ...opts }),
        /** Make every solve trap, also in the workers started from now on (a scene that kills
         * the core each time); false stops arming new workers. */
        trapAlways(on) {
          trapAlways = Boolean(on);
          if (on) worker?.postMessage({ type: 'crash', mode: 'trap', count: Infinity });
        },
        /** Change the watchdog bound (ms) for the requests posted from now on. */
        setWatchdog: (ms) => (watchdogMs = ms),
        get restarts() {
          return restarts;
        },
        get generation() {
          return generation;
        },
      }
    : null;

  return {
    compute,
    drawn,
    prefetch,
    cancel,
    exportText,
    layout,
    memory,
    faults,
    get restarts() {
      return restarts;
    },
    get busy() {
      return Boolean(inFlight || queued);
    },
  };
}
