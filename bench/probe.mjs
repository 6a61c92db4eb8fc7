// The benchmarks' way into the page's animation frames, installed before the page's scripts
// (`page.addInitScript(rafProbe)`, then the benchmark's own init script): every
// requestAnimationFrame callback is timed and each function in `window.__vcRafHooks` is called
// after it with (frame time, start, end) — bench/run.mjs and bench/fluid.mjs add theirs.

/** An init script (serialised by playwright: it must not use anything outside itself). */
export function rafProbe() {
  const hooks = (window.__vcRafHooks = []);
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) =>
    raf((t) => {
      const s = performance.now();
      try {
        cb(t);
      } finally {
        const e = performance.now();
        for (const hook of hooks) hook(t, s, e);
      }
    });
}
