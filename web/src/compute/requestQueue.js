// The rules of the requests the page sends the worker, apart from the worker itself: which
// compute is posted, which waits, which is superseded, what an answer resolves, what is sent
// again to a new worker. No Worker, no timers, no DOM: the queue posts through the `send` port
// it is given and says when the client should start its timers, so that Node tests every rule
// (tests/unit/requestQueue.test.mjs). client.js supervises the worker around it.
//
// At most one compute is in flight and at most one waits behind it (the newest: a drag that
// outruns the core skips intermediate scenes). An answer that finds a newer scene waiting is
// still newer than what the page shows: it resolves {bundle, superseded: true} and is drawn,
// and the waiting scene is held until the page says it showed it (drawn()): posted at once,
// its `have` would not name the meshes and curves the page is about to draw, and a worker
// computing while the page draws takes the CPU that software WebGL needs. An error then
// resolves {stale: true}, as any answer older than the newest request.

/** A request pending when its worker died this many times is answered with an error. */
export const MAX_ATTEMPTS = 2;

/**
 * @typedef {object} ComputeRequest
 * @property {string} sceneJson the scene's text
 * @property {() => {meshKey?: string, traceKey?: string}} have what the page draws, read when
 *   the request is posted
 * @property {(answer: object) => void} resolve {bundle, superseded?} | {error, field} |
 *   {stale: true} | {cancelled: true}
 */

/**
 * @typedef {object} QueueState
 * @property {number} nextId the id of the next message (computes and calls share them)
 * @property {number} newest the id of the newest compute posted: an answer to an older one is
 *   stale
 * @property {{id: number, req: ComputeRequest, attempts: number} | null} inFlight the compute
 *   posted and not answered
 * @property {ComputeRequest | null} queued the newest scene, not yet posted
 * @property {boolean} holding a superseded answer is being drawn: `queued` waits (drawn())
 * @property {Map<number, {msg: object, resolve: Function, reject: Function, attempts: number}>}
 *   calls the other requests (exports, layout, memory), by id
 * @property {{sceneJson: string, answer: Promise<object>} | null} early see prefetched()
 */

export class RequestQueue {
  /** @param {(msg: object) => void} send posts a message to the worker */
  constructor(send) {
    this.send = send;
    /** @type {QueueState} */
    this.state = {
      nextId: 1,
      newest: 0,
      inFlight: null,
      queued: null,
      holding: false,
      calls: new Map(),
      early: null,
    };
  }

  /** Whether a compute is in flight or waiting. */
  get busy() {
    return Boolean(this.state.inFlight || this.state.queued);
  }

  /** Whether a request awaits an answer from the worker (what the watchdog times). */
  get pending() {
    return Boolean(this.state.inFlight || this.state.calls.size);
  }

  /** Post compute `req` (its `have` read now); `attempts`: the workers that died on it. */
  post(req, attempts = 0) {
    const s = this.state;
    const id = s.nextId++;
    s.newest = id;
    s.inFlight = { id, req, attempts };
    this.send({ id, type: 'compute', sceneJson: req.sceneJson, have: req.have() });
  }

  /** A new scene to compute: posted when nothing is in flight or held, else it waits and the
   * scene that waited resolves {stale: true}. */
  enqueue(req) {
    const s = this.state;
    if (s.inFlight || s.holding) {
      s.queued?.resolve({ stale: true });
      s.queued = req;
    } else {
      this.post(req);
    }
  }

  /** Post the scene that waits, if any. True when one was posted. */
  postQueued() {
    const q = this.state.queued;
    if (!q) return false;
    this.state.queued = null;
    this.post(q);
    return true;
  }

  /** A compute whose answer is taken by the first compute() of the same scene (prefetch). */
  prefetched(sceneJson, answer) {
    this.state.early = { sceneJson, answer };
  }

  /** The prefetched answer when `sceneJson` is its scene and the page draws nothing yet, else
   * null; either way the prefetched answer is used up. */
  takeEarly(sceneJson, have) {
    const early = this.state.early;
    if (!early) return null;
    this.state.early = null;
    const h = have();
    return early.sceneJson === sceneJson && !h.meshKey && !h.traceKey ? early.answer : null;
  }

  /** Send `msg` (an export, the layout, memory) under a new id; resolves with the answer. */
  call(msg) {
    const id = this.state.nextId++;
    return new Promise((resolve, reject) => {
      const m = { id, ...msg };
      this.state.calls.set(id, { msg: m, resolve, reject, attempts: 0 });
      this.send(m);
    });
  }

  /**
   * A message from the worker (not `alive`, not `fatal`). Returns what it answered: 'call',
   * 'compute' or null (an answer to no pending request), and `hold`: a superseded answer was
   * resolved, the scene waiting is held until drawn() (the client's timer bounds the wait).
   * @returns {{answered: 'call' | 'compute' | null, hold: boolean}}
   */
  answer(data) {
    const s = this.state;
    const call = s.calls.get(data.id);
    if (call) {
      s.calls.delete(data.id);
      if (data.error !== undefined)
        call.reject(Object.assign(new Error(data.error), { field: data.field ?? null }));
      else call.resolve(data.text ?? data.bytes ?? data.layout ?? data.fitted ?? data.memory);
      return { answered: 'call', hold: false };
    }
    if (!s.inFlight || s.inFlight.id !== data.id) return { answered: null, hold: false };
    const done = s.inFlight;
    s.inFlight = null;
    let hold = false;
    if (s.queued && data.error === undefined) {
      s.holding = hold = true;
      done.req.resolve({ bundle: data.bundle, superseded: true });
    } else if (s.queued) {
      this.postQueued();
      done.req.resolve({ stale: true });
    } else if (data.id !== s.newest) {
      done.req.resolve({ stale: true });
    } else if (data.error !== undefined) {
      done.req.resolve({ error: data.error, field: data.field ?? null });
    } else {
      done.req.resolve({ bundle: data.bundle });
    }
    return { answered: 'compute', hold };
  }

  /** The page showed the superseded answer (or the hold timed out): the scene waiting is
   * posted. False when nothing was held. */
  drawn() {
    const s = this.state;
    if (!s.holding) return false;
    s.holding = false;
    if (!s.inFlight) this.postQueued();
    return true;
  }

  /** Stop the compute in flight and the one waiting: both resolve {cancelled: true}, and an
   * answer still on its way is stale. False when nothing was computing. */
  cancel() {
    const s = this.state;
    if (!s.inFlight && !s.queued) return false;
    s.inFlight?.req.resolve({ cancelled: true });
    s.queued?.resolve({ cancelled: true });
    s.inFlight = s.queued = null;
    s.newest = s.nextId;
    return true;
  }

  /** The oldest pending request got no answer in time (`message` says so): it is answered with
   * an error and dropped, so a new worker is not sent it again (it would hang again). */
  hung(message) {
    const s = this.state;
    if (s.inFlight) {
      s.inFlight.req.resolve({ error: message, field: null });
      s.inFlight = null;
    } else {
      for (const c of s.calls.values()) c.reject(new Error(message));
      s.calls.clear();
    }
  }

  /** The worker is gone and the client stops restarting it: everything pending is answered
   * with `lost` (computes with `detail` appended). */
  giveUp(lost, detail) {
    const s = this.state;
    s.holding = false;
    s.inFlight?.req.resolve({ error: `${lost} ${detail}`, field: null });
    s.queued?.resolve({ error: `${lost} ${detail}`, field: null });
    for (const c of s.calls.values()) c.reject(new Error(lost));
    s.inFlight = s.queued = null;
    s.calls.clear();
  }

  /** A new worker replaced a dead one (`lost` says why): what was pending is sent to it again —
   * the calls, and the newest compute (the one waiting goes first: the one in flight is out of
   * date) — except a request pending at its MAX_ATTEMPTS-th death, answered with an error
   * instead (the request itself may kill the worker). Returns whether a compute was sent. */
  resend(lost) {
    const s = this.state;
    s.holding = false;
    for (const [id, c] of s.calls) {
      if (++c.attempts >= MAX_ATTEMPTS) {
        s.calls.delete(id);
        c.reject(new Error(`${lost} twice while working on it`));
      } else {
        this.send(c.msg);
      }
    }
    if (!s.inFlight) return this.postQueued();
    const { req, attempts } = s.inFlight;
    s.inFlight = null;
    if (s.queued) {
      req.resolve({ stale: true });
      this.postQueued();
    } else if (attempts + 1 >= MAX_ATTEMPTS) {
      req.resolve({ error: `${lost} twice while computing this scene`, field: null });
    } else {
      this.post(req, attempts + 1);
    }
    return true;
  }
}
