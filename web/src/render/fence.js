// WebGL fences polled in short timeouts: when the GPU is done with the work queued so far
// (composited.js back-pressure: software WebGL's frames are slow).

/** How often a fence's status is read (a read answers at once). */
const POLL_MS = 2;
/** A fence still unsignalled after this long is given up (done, not measured): a lost context. */
export const GPU_WAIT_MAX_MS = 3000;

/** A fence after the work queued on `gl` so far: `done` once the GPU finished it, then
 * `onDone(ms)` with the time since it was made; done unmeasured after GPU_WAIT_MAX_MS or on a
 * lost context (which makes no fence). */
export function fenceAfter(gl, onDone = () => {}) {
  const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  gl.flush();
  const f = { at: performance.now(), done: false };
  const poll = () => {
    const lost = gl.isContextLost() || !sync;
    const ms = performance.now() - f.at;
    const signalled = !lost && gl.getSyncParameter(sync, gl.SYNC_STATUS) === gl.SIGNALED;
    if (!lost && !signalled && ms < GPU_WAIT_MAX_MS) {
      setTimeout(poll, POLL_MS);
      return;
    }
    f.done = true;
    if (!lost) gl.deleteSync(sync);
    if (signalled) onDone(ms);
  };
  setTimeout(poll, POLL_MS);
  return f;
}
