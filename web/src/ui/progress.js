// The header's "Computing…" line (#busy): shown while the worker computes; after SLOW_MS it adds
// the elapsed time and a Cancel button (a 100,000-frame scene takes seconds). Cancel stops the
// worker (client.cancel: a new one is started) and the page keeps the scene it shows.
const SLOW_MS = 200;

/** `onCancel()` is called by the Cancel button. Returns `busy(b)`, to call on every change. */
export function createProgress(root, { onCancel }) {
  const elapsed = root.querySelector('[data-progress=elapsed]');
  const cancel = root.querySelector('[data-progress=cancel]');
  let since = 0;
  let timer = 0;
  cancel.hidden = true;
  cancel.addEventListener('click', () => onCancel());

  function tick() {
    const ms = performance.now() - since;
    elapsed.textContent = ms >= SLOW_MS ? ` ${(ms / 1000).toFixed(1)} s` : '';
    cancel.hidden = ms < SLOW_MS;
    timer = setTimeout(tick, 100);
  }

  return function busy(b) {
    if (b && !timer) {
      since = performance.now();
      timer = setTimeout(tick, SLOW_MS);
    } else if (!b && timer) {
      clearTimeout(timer);
      timer = 0;
      elapsed.textContent = '';
      // Keep focus on the page when the button the user was on goes away.
      if (document.activeElement === cancel)
        cancel.closest('header')?.querySelector('button:not([hidden])')?.focus();
      cancel.hidden = true;
    }
  };
}
