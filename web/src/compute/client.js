// The main thread's side of the worker (worker.js): the requests' rules are requestQueue.js's;
// this module starts the worker, supervises it and freezes each bundle as it arrives
// (bundle.js). compute() resolves {bundle, superseded?} | {error, field} | {stale} |
// {cancelled}; drawn() says the page showed a superseded answer (the newer scene then goes, at
// most HOLD_MS later); cancel() stops a compute (a new worker).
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
import { RequestQueue } from './requestQueue.js';
import { freezeBundle } from './bundle.js';

/** How long a request may go unanswered before the worker counts as hung: far above any scene
 * within the core's limits on a loaded machine (the heaviest take seconds), so it never fires
 * on a legitimate compute; a dead worker is noticed at once through its lock. */
export const WATCHDOG_MS = 60_000;
/** Restarts in a row without one answer before the page stops restarting (until the next
 * request): a worker that cannot even start must not loop. */
const MAX_RESTARTS_IN_A_ROW = 4;
/** The longest a newer scene waits for the page to draw a superseded answer (see drawn()). */
const HOLD_MS = 1000;

/** Clients created in this page, for unique worker (and lock) names. */
const created = { count: 0 };

/** The fault injection of the e2e tests and the soak (see the top of this file). */
function faultsOf(state) {
  return {
    /** Kill the worker as a browser would: no event, no answer. */
    terminate: () => state.worker?.terminate(),
    /** Ask the worker to fail: 'trap' (the next `n` solves trap), 'close' (the next compute
     * closes the worker instead of answering), 'throw' (an uncaught error), 'hang' (the next
     * compute blocks `ms` before answering). */
    crash: (mode, opts = {}) => state.worker?.postMessage({ type: 'crash', mode, ...opts }),
    /** Make every solve trap, also in the workers started from now on (a scene that kills
     * the core each time); false stops arming new workers. */
    trapAlways(on) {
      state.trapAlways = Boolean(on);
      if (on) state.worker?.postMessage({ type: 'crash', mode: 'trap', count: Infinity });
    },
    /** Change the watchdog bound (ms) for the requests posted from now on. */
    setWatchdog: (ms) => (state.watchdogMs = ms),
    /** `fn(bundle)` is called with each bundle as it arrives (frozen), before the page sees it
     * (tests/e2e/bundle-frozen.test.mjs); null for none. */
    set onBundle(fn) {
      state.onBundle = fn;
    },
    get restarts() {
      return state.restarts;
    },
    get generation() {
      return state.generation;
    },
  };
}

/** A new worker named `name` (its lock's name too), wired to `onMessage(data)` and to
 * `onFailure(reason)` for an error in it or a message that cannot be read. */
function startWorker(name, { onMessage, onFailure, hooks, trapAlways }) {
  const w = new Worker(new URL('./worker.js', import.meta.url), { type: 'module', name });
  w.onmessage = ({ data }) => onMessage(data);
  w.onerror = (e) => {
    e.preventDefault?.(); // handled here: the page restarts the worker
    onFailure(`an error in the worker: ${e.message || 'unknown error'}`);
  };
  w.onmessageerror = () => onFailure('a message from the worker could not be read');
  if (hooks) w.postMessage({ type: 'test-hooks' });
  if (hooks && trapAlways) w.postMessage({ type: 'crash', mode: 'trap', count: Infinity });
  return w;
}

/** A name no other worker of this browser has (worker and lock names are per origin). */
function uniqueTag() {
  const rand = Math.random().toString(36).slice(2);
  return `velocurve-core-${Date.now().toString(36)}-${rand}-${created.count++}`;
}

/** The supervisor's state: the worker, its generation (messages, errors and the lock of an
 * older one are ignored), the restart counters, the timers. */
function supervisorState(watchdogMs) {
  return {
    worker: null,
    generation: 0,
    restarts: 0,
    failuresInARow: 0,
    watchdog: 0, // the watchdog's timer
    hold: 0, // the timer bounding a hold (see drawn)
    watchdogMs,
    trapAlways: false, // test hook: every new worker traps on every solve
    onBundle: null, // test hook: see faults.onBundle
  };
}

/** Start the worker and return the page's client of it. */
export function createClient({ onBusy = () => {}, onRestart = () => {}, watchdogMs = WATCHDOG_MS } = {}) {
  const hooks = Boolean(globalThis.__velocurveTestHooks);
  const tag = uniqueTag();
  const state = supervisorState(watchdogMs);
  const queue = new RequestQueue((msg) => {
    state.worker.postMessage(msg);
    armWatchdog();
  });

  const busy = () => onBusy(queue.busy);

  function spawn() {
    const gen = ++state.generation;
    const live = () => gen === state.generation;
    state.worker = startWorker(`${tag}-${gen}`, {
      onMessage: (data) => live() && onMessage(data),
      onFailure: (reason) => live() && restart(reason),
      hooks,
      trapAlways: state.trapAlways,
    });
  }

  function armWatchdog() {
    clearTimeout(state.watchdog);
    if (queue.pending) state.watchdog = setTimeout(onWatchdog, state.watchdogMs);
  }

  function onWatchdog() {
    const secs = Math.round(state.watchdogMs / 1000);
    queue.hung(`the computing worker gave no answer within ${secs} s`);
    restart(`no answer within ${secs} s`, { hung: true });
  }

  function onMessage(data) {
    if (data.type === 'alive') {
      // The worker holds the lock named after it from its start: the page gets it when the
      // worker is gone.
      const gen = state.generation;
      navigator.locks?.request(
        data.name,
        () => gen === state.generation && restart('the worker was stopped'),
      );
      return;
    }
    if (data.fatal !== undefined) return restart(`the core crashed: ${data.fatal}`);
    state.failuresInARow = 0;
    if (data.bundle) state.onBundle?.(freezeBundle(data.bundle));
    const { answered, hold } = queue.answer(data);
    if (hold) state.hold = setTimeout(drawn, HOLD_MS);
    if (answered) armWatchdog();
    if (answered === 'compute') busy();
  }

  /** Replace the worker and send again what it had not answered. A cancel (see `cancel`) is
   * not a failure: it is neither counted nor reported. */
  function restart(reason, { hung = false, cancelled = false } = {}) {
    clearTimeout(state.watchdog);
    clearTimeout(state.hold);
    const old = state.worker;
    state.worker = null;
    state.generation++; // the old worker's messages, errors and lock are ignored from now on
    old?.terminate();
    if (!cancelled) {
      state.restarts++;
      state.failuresInARow++;
    }
    const lost = `the computing worker stopped (${reason})`;
    if (state.failuresInARow > MAX_RESTARTS_IN_A_ROW) {
      // Do not loop: answer everything with the error; the next request starts a worker again.
      queue.giveUp(lost, `${state.failuresInARow} times in a row`);
      busy();
      onRestart({ reason, resent: false, gaveUp: true });
      return;
    }
    spawn();
    const resent = queue.resend(lost);
    armWatchdog();
    busy();
    if (!cancelled) onRestart({ reason, resent, hung, gaveUp: false });
  }

  function ensureWorker() {
    if (!state.worker) {
      state.failuresInARow = 0;
      spawn();
    }
  }

  /** Compute a scene (JSON text). `have()` returns the {meshKey, traceKey} the page already
   * draws, evaluated when the request is posted. */
  function compute(sceneJson, have = () => ({})) {
    const early = queue.takeEarly(sceneJson, have);
    if (early) return early;
    ensureWorker();
    return new Promise((resolve) => {
      queue.enqueue({ sceneJson, have, resolve });
      busy();
    });
  }

  /** The page showed the superseded answer: the scene waiting is posted. */
  function drawn() {
    clearTimeout(state.hold);
    if (queue.drawn()) busy();
  }

  function call(msg) {
    ensureWorker();
    return queue.call(msg);
  }

  spawn();
  return {
    compute,
    drawn,
    /** Start computing the scene the page will show first, before the page is built (its WebGL
     * context and shaders take most of a second in software WebGL): the first compute() of the
     * same text, with nothing drawn yet, takes this answer instead of asking again. */
    prefetch: (sceneJson) => queue.prefetched(sceneJson, compute(sceneJson)),
    /** Stop the compute in flight and the one queued (a scene that takes too long): the worker
     * is replaced by a new one, both resolve {cancelled: true}, and pending exports are sent
     * again. False when nothing was computing. */
    cancel: () => queue.cancel() && (restart('cancelled', { cancelled: true }), true),
    /** Ask the worker for an export of a scene: text ('bvh', 'csv'), a Uint8Array ('gltf'), or
     * the fitted profile ('fit'). */
    exportText: (type, sceneJson, extra = {}) => call({ type, sceneJson, ...extra }),
    /** The core's buffer layouts ({frame, arm, speed, singular}: field → offset, and Stride). */
    layout: () => call({ type: 'layout' }),
    /** The worker's wasm memory, in bytes (it only grows; a new worker starts small). */
    memory: () => call({ type: 'memory' }),
    faults: hooks ? faultsOf(state) : null,
    get restarts() {
      return state.restarts;
    },
    get busy() {
      return queue.busy;
    },
  };
}
