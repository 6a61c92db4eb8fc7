// What the soak injects into the page before its scripts run (page.addInitScript): the test
// hooks switch (client.js: fault injection), and a monitor of main-thread blocking.
//
// What is measured, and why. On this machine WebGL is SwiftShader, a CPU renderer in Chromium's
// GPU process; the page's main thread waits for it inside synchronous WebGL calls (context
// creation, shader compilation and linking on a material's first use — over a second for the
// first frame —, reading back errors). That wait is rendering, which a GPU removes, and on a
// loaded 2-core machine it grows with everybody else's load. The 200 ms budget is about the
// page's own work, so the monitor measures, for every script entry point of a long animation
// frame (PerformanceObserver 'long-animation-frame': an event handler, a worker message, a
// timer, the render loop's callback), its duration minus the time spent inside WebGL calls
// during it (every method of the WebGL contexts and canvas.getContext('webgl…') is wrapped and
// timed). The raw figures (the longest frame and script including WebGL) are reported too.
// Script work of the driver itself (page.evaluate) is not a script entry point and is not
// counted; 2D-canvas drawing (the plots) is the page's own work and is counted. Script entry
// points that start before the page is ready (body[data-ready], after each load) are the
// start-up: building the page and the first scene, once per load while the page says it is
// loading; they are reported apart (the longest start-up task) and not held to the budget.

export function monitor() {
  window.__velocurveTestHooks = true;
  let gl = 0; // ms spent inside WebGL calls so far
  let depth = 0;
  const marks = [[performance.now(), 0]]; // [time, gl at that time], at most one per ms
  const mark = (t) => {
    if (t - marks[marks.length - 1][0] >= 1) marks.push([t, gl]);
    if (marks.length > 200_000) marks.splice(0, 100_000);
  };
  const timed = (f) =>
    function (...args) {
      if (depth) return f.apply(this, args);
      depth++;
      const t0 = performance.now();
      try {
        return f.apply(this, args);
      } finally {
        depth--;
        const t1 = performance.now();
        gl += t1 - t0;
        if (t1 - t0 >= 0.5) marks.push([t0, gl - (t1 - t0)], [t1, gl]);
        else mark(t1);
      }
    };
  for (const C of [globalThis.WebGLRenderingContext, globalThis.WebGL2RenderingContext]) {
    if (!C) continue;
    for (const k of Object.getOwnPropertyNames(C.prototype)) {
      const d = Object.getOwnPropertyDescriptor(C.prototype, k);
      if (k !== 'constructor' && typeof d.value === 'function') C.prototype[k] = timed(d.value);
    }
  }
  const getContext = HTMLCanvasElement.prototype.getContext;
  const timedGetContext = timed(getContext);
  HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
    return String(type).startsWith('webgl')
      ? timedGetContext.call(this, type, ...rest)
      : getContext.call(this, type, ...rest);
  };
  /** gl time at `t`: the last mark at or before t (binary search). */
  const glAt = (t) => {
    let lo = 0;
    let hi = marks.length - 1;
    if (t < marks[0][0]) return marks[0][1];
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (marks[mid][0] <= t) lo = mid;
      else hi = mid - 1;
    }
    return marks[lo][1];
  };
  const frames = [];
  const longTasks = [];
  // The page's start-up (until body[data-ready]) is reported apart: see the README.
  let readyAt = Infinity;
  new MutationObserver(() => {
    if (readyAt === Infinity && document.body?.dataset.ready === 'true') readyAt = performance.now();
  }).observe(document, { attributes: true, subtree: true, attributeFilter: ['data-ready'] });
  try {
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) {
        frames.push({
          start: e.startTime,
          duration: e.duration,
          scripts: e.scripts.map((s) => ({
            invoker: s.invoker,
            type: s.invokerType,
            start: s.startTime,
            duration: s.duration,
          })),
        });
      }
    }).observe({ type: 'long-animation-frame', buffered: true });
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) longTasks.push({ start: e.startTime, duration: e.duration });
    }).observe({ type: 'longtask', buffered: true });
  } catch {
    // no Long Animation Frames API: the driver reports that it cannot measure
  }
  window.__soak = {
    supported: PerformanceObserver.supportedEntryTypes.includes('long-animation-frame'),
    /** The blocks observed since the last call: per script entry point, own = duration − WebGL. */
    take() {
      const out = { scripts: [], rawFrame: 0, rawTask: 0, gl };
      const all = frames.splice(0);
      if (window.__soakDebug)
        out.frames = all
          .filter((f) => f.duration > 300)
          .map((f) => [
            Math.round(f.start),
            Math.round(f.duration),
            f.scripts.map((x) => [x.invoker, Math.round(x.duration)]),
          ]);
      for (const f of all) {
        out.rawFrame = Math.max(out.rawFrame, f.duration);
        for (const s of f.scripts) {
          const inGl = Math.max(0, glAt(s.start + s.duration) - glAt(s.start));
          out.scripts.push({
            invoker: s.invoker,
            type: s.type,
            at: Math.round(s.start),
            duration: Math.round(s.duration),
            gl: Math.round(inGl),
            own: Math.round(Math.max(0, s.duration - inGl)),
            startup: s.start < readyAt,
          });
        }
      }
      if (window.__soakDebug)
        out.longTasks = longTasks
          .filter((t) => t.duration > 300)
          .map((t) => [Math.round(t.start), Math.round(t.duration)]);
      for (const t of longTasks.splice(0)) out.rawTask = Math.max(out.rawTask, t.duration);
      // The marks are only needed for frames not yet taken (those of the last seconds): the
      // monitor's own arrays live in the page's JS heap, which the memory check measures (seed
      // 11 failed it by 1.2 MiB after four minutes; marks kept for the whole run are of that
      // order, suspected, not confirmed).
      const cut = performance.now() - 10_000;
      let k = 0;
      while (k < marks.length - 1 && marks[k][0] < cut) k++;
      if (k) marks.splice(0, k);
      out.marks = marks.length;
      return out;
    },
  };
}
