// When the composited pipeline draws, and by which path: a named state (FrameState) and pure
// rules over it. No three.js, no DOM: the pipeline (composited.js) reads the clock and the GPU's
// fences, asks `decide` what to do in an animation frame, does it, and reports what it did
// through the transitions below. The paths (compositor.js):
// - 'first': the page's first frame (fast, without the surfaces and arrows);
// - 'fast': the whole scene at an adaptive resolution, while changes come in a burst (a camera
//   move, a slider drag) and while playback runs before the static cache is built;
// - 'full': the frame at rest, multisampled, drawn into targets and shown once the GPU is done;
// - 'composite': playback, the moving objects over the cached static layer, drawn after the
//   animation frame's commit and shown by a later one (the pipeline's drawLater).

/** ms without a change after which the views are drawn again at full quality. */
export const REST_MS = 250;
/** A change this soon after the previous one is part of a burst (a drag): drawn fast. Longer than
 * REST_MS: on a slow machine a drag's results come seconds apart, each must not pay full quality. */
export const BURST_MS = 1000;
/** ms without a change before idle frames build the static cache (it competes with a drag). A
 * Play pressed sooner runs on fast frames while the cache is built; a shorter wait made a Play
 * right after a pause wait behind a build step (playback.test.mjs). */
export const CACHE_IDLE_MS = 1000;
/** Playback frames draw the moving objects without multisampling (half their cost in software
 * WebGL) once LAGS_TO_ADAPT of the last LAG_WINDOW frame changes passed over frames, until the
 * next full-quality frame (at rest). */
export const LAG_WINDOW = 8;
export const LAGS_TO_ADAPT = 3;
/** Playback draws no fast frame expected to take the GPU longer while the cache is built: in
 * software compositing, a longer frame onto the canvas is a long task. */
export const SLOW_FRAME_MS = 50;
/** A playback frame drawn later is shown once the GPU is expected to finish it within this. */
export const NEARLY_MS = 20;
/** Fast frames: the resolution scale follows the time between them, within these bounds. */
export const SCALE_MIN = 0.35;
export const FAST_TARGET_MS = 50;

/**
 * The composited pipeline's frame-scheduling state.
 * @typedef {object} FrameState
 * @property {number} version the static state: every change but a frame change bumps it
 * @property {number} lastChange time of the last static change (ms, performance.now's clock)
 * @property {number} prevChange time of the change before it (two close together: a burst)
 * @property {number} lastFrameChange time of the last frame change (playback, scrubbing)
 * @property {boolean} frameDirty a frame change not drawn yet
 * @property {{version: number, mode: string}} shown what the canvas shows: the static state
 *   and the path that drew it ('none' before the first frame, 'first', 'fast', 'full',
 *   'composite')
 * @property {number} scale fast frames' resolution scale (adaptive, SCALE_MIN … 1)
 * @property {number} lastFast time of the last fast frame
 * @property {boolean} multisample whether playback multisamples its moving objects
 * @property {boolean[]} lags whether each of the last LAG_WINDOW frame changes came while
 *   playback or the drawing was behind
 * @property {?{mode: string, version: number, tag: number}} pending a frame drawn into the
 *   targets, not shown yet ('full' or 'composite')
 * @property {boolean} laterQueued a playback frame's task (drawLater) is queued
 * @property {?{at: number, done: boolean}} fence the last deferred frame's or build step's: no
 *   frame is drawn until it is done (fence.js)
 * @property {?{at: number, done: boolean}} probe a fast frame's fence, measuring only
 * @property {{full: number, fast: number, composite: number}} cost measured GPU ms per path
 *   (0: not yet)
 * @property {number} tag what the scene holds (the app's bundle revision), reported when shown
 */

/** A FrameState before the first frame. @returns {FrameState} */
export function createFrameState() {
  return {
    version: 0,
    lastChange: -Infinity,
    prevChange: -Infinity,
    lastFrameChange: -Infinity,
    frameDirty: false,
    shown: { version: -1, mode: 'none' },
    scale: 0.6,
    lastFast: -Infinity,
    multisample: true,
    lags: [],
    pending: null,
    laterQueued: false,
    fence: null,
    probe: null,
    cost: { full: 0, fast: 0, composite: 0 },
    tag: 0,
  };
}

/** Something static changed at `now` (a scene, a display setting, the camera, a resize). */
export function changed(s, now) {
  s.version++;
  s.prevChange = s.lastChange;
  s.lastChange = now;
}

/** The last change ends its burst (a scene loaded, not an edit while dragging): the next frame
 * draws at full quality instead of fast then full REST_MS later. */
export function settle(s) {
  s.prevChange = -Infinity;
}

/** Only the frame changed at `now` (playback, scrubbing). `lagging`: playback is more than a
 * frame late. The drawing lags too when the last frame change is not drawn yet. LAGS_TO_ADAPT
 * lags among the last LAG_WINDOW changes turn multisampling off (shownFrame turns it on). */
export function frameChanged(s, now, lagging = false) {
  const behind = s.frameDirty || s.laterQueued || s.pending?.mode === 'composite';
  s.frameDirty = true;
  s.lastFrameChange = now;
  s.lags.push(lagging || behind);
  if (s.lags.length > LAG_WINDOW) s.lags.shift();
  if (s.lags.filter(Boolean).length >= LAGS_TO_ADAPT) s.multisample = false;
}

/** A fast frame drawn at `now`: its resolution scale follows the time since the last one
 * (slower than FAST_TARGET_MS × 1.2: smaller; faster than × 0.6: larger). Returns the scale. */
export function adaptScale(s, now) {
  const dt = now - s.lastFast;
  s.lastFast = now;
  if (dt < 1000) {
    if (dt > FAST_TARGET_MS * 1.2) s.scale = Math.max(SCALE_MIN, s.scale * 0.85);
    else if (dt < FAST_TARGET_MS * 0.6) s.scale = Math.min(1, s.scale * 1.1);
  }
  return s.scale;
}

/** A fence of `mode`'s frame signalled after `ms`: the running cost (a build step is not one). */
export function measured(cost, mode, ms) {
  if (mode in cost) cost[mode] = cost[mode] ? 0.5 * (cost[mode] + ms) : ms;
}

/** A fast frame's expected GPU ms: measured, else half a full frame's. */
export const fastCost = (cost) => cost.fast || 0.5 * cost.full;

/** Whether the fenced work is unfinished; a done fence (or a lost context) is dropped. */
export function fenceBusy(s, contextLost) {
  if (!s.fence) return false;
  if (!s.fence.done && !contextLost) return true;
  s.fence = null;
  return false;
}

/** A playback frame drawn later is shown once the GPU is expected to finish it within
 * NEARLY_MS (by its measured cost; the fence itself signals later than the work ends while
 * playing): this frame's commit then waits for that rest only. The fence is dropped (fence.js
 * still measures it). */
export function nearlyDone(s, now) {
  if (s.pending?.mode !== 'composite' || !s.cost.composite) return false;
  if (now - s.fence.at < s.cost.composite - NEARLY_MS) return false;
  s.fence = null;
  return true;
}

/** Whether this animation frame must wait for the GPU (busy, and not nearly done). */
export const gpuWait = (s, now, contextLost) => fenceBusy(s, contextLost) && !nearlyDone(s, now);

/** The frame drawn into the targets to show now, or null. A playback frame of a static state
 * changed since is dropped (its task may have run half-way through a scene's drawing): the
 * change is drawn instead. A full frame is shown even if something changed since. */
export function takePending(s) {
  const p = s.pending;
  s.pending = null;
  if (p?.mode === 'composite' && p.version !== s.version) return null;
  return p;
}

/** After the pending frame `p` was shown: whether the next playback frame is drawn later now
 * (a frame change waits and the cache is ready); its frame change is then taken. */
export function continuePlayback(s, p, cacheReady) {
  if (p.mode !== 'composite' || !s.frameDirty || !cacheReady) return false;
  s.frameDirty = false;
  return true;
}

/**
 * What to do in an animation frame at `now` once the GPU is free and no frame is pending.
 * `inputs`: `moving` (the camera moves), `cacheReady` (the static cache holds this version),
 * `fastCost` (a fast frame's expected GPU ms).
 * Returns `{ action, draw, now, step, later, drew }`: `draw` a path to draw ('first', 'fast',
 * 'full' or null), `now` whether onto the canvas at once, `step` whether a cache build step
 * follows, `later` whether a playback frame is drawn later, `drew` what the frame reports.
 * - nothing shown yet: the first frame, at once;
 * - the static state changed: fast in a burst (the camera moves, or the change came within
 *   BURST_MS of the one before) or after the first frame, else full;
 * - a frame change: composited later once the cache is ready; before, fast frames (and a
 *   build step when settled), or only build steps while fast frames are slow;
 * - at rest REST_MS after the last change of either kind: full quality;
 * - at full quality CACHE_IDLE_MS after the last change: a build step of the cache.
 */
export function decide(s, now, { moving, cacheReady, fastCost: fast }) {
  const settled = now - s.lastChange >= REST_MS;
  const act = (action, draw, extra = {}) => ({
    action,
    draw,
    now: false,
    step: false,
    later: false,
    drew: true,
    ...extra,
  });
  if (s.shown.mode === 'none') return act('first', 'first', { now: true });
  if (s.shown.version !== s.version || s.shown.mode === 'first') {
    const burst = moving || s.lastChange - s.prevChange < BURST_MS;
    const first = s.shown.mode === 'first';
    return act(burst || first ? 'burst' : 'change', burst || first ? 'fast' : 'full', { now: first });
  }
  if (s.frameDirty) {
    if (cacheReady) return act('playback', null, { later: true, drew: false });
    if (fast > SLOW_FRAME_MS) return act('playback-build', null, { step: settled });
    return act('playback-fast', 'fast', { step: settled });
  }
  if (s.shown.mode !== 'full' && settled && now - s.lastFrameChange >= REST_MS) return act('rest', 'full');
  if (s.shown.mode === 'full' && now - s.lastChange >= CACHE_IDLE_MS && !cacheReady)
    return act('build', null, { step: true, drew: false });
  return act('idle', null, { drew: false });
}

/** The frame of `mode` was drawn; `later`: into the targets, pending until shown. */
export function drawn(s, mode, later) {
  s.pending = later ? { mode, version: s.version, tag: s.tag } : null;
}

/** The canvas shows `mode`'s frame of static state `version`. A full frame (at rest) turns
 * playback's multisampling on again. */
export function shownFrame(s, mode, version = s.version) {
  s.shown = { version, mode };
  if (mode === 'full') {
    s.multisample = true;
    s.lags = [];
  }
}

/** Whether the canvas shows the current static state, complete and not with a frame in flight. */
export const shownCurrent = (s) => s.shown.version === s.version && s.shown.mode !== 'first' && !s.pending;

/** The animation frame's decision is carried out: its frame change is taken. */
export function endFrame(s) {
  s.frameDirty = false;
}

/** A playback frame's task is to be queued; false when one is queued already. */
export function queueLater(s) {
  if (s.laterQueued) return false;
  s.laterQueued = true;
  return true;
}

/** The queued task runs; it draws (`canDraw`: no frame pending, the GPU free, the cache ready)
 * or leaves the frame change to a later animation frame. */
export function laterRan(s, canDraw) {
  s.laterQueued = false;
  if (!canDraw) s.frameDirty = true;
}

/** No frame is drawn until `fence` (a deferred frame's or a build step's) is done. */
export function holdFor(s, fence) {
  s.fence = fence;
}

/** A fast frame's GPU time is measured by one fence at a time: `makeFence()` unless one is out. */
export function probeWith(s, makeFence) {
  if (!s.probe || s.probe.done) s.probe = makeFence();
}
