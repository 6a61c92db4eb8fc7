// GPU back-pressure (views.js): a frame is drawn only once the GPU finished the one before (a
// WebGL fence), and a full or fast frame reaches the canvas only once it is done. The test holds
// the GPU "busy" by making the fences read unsignalled, changes what the views show, and checks
// that the canvas keeps its old pixels meanwhile and shows the change once the fences signal.
// (Without it, Chromium's software compositing waits at every commit for SwiftShader: the
// 100,001-frame scene had long tasks of 270–650 ms while playing, bench/heavy.mjs --gl fallback.)
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, evaluateCanvas } from './harness.mjs';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true });

/** The canvas pixel near the top-left corner of the first view (the clear colour there). */
const corner = () =>
  evaluateCanvas(page, () => Array.from(window.__canvasImage('gl', 2, 2, 1, 1).data.subarray(0, 3)));

test('a frame reaches the canvas only once the GPU finished it', async () => {
  await page.waitForFunction(() => window.__velocurveRender.stats.cacheReady, null, { timeout: 60000 });
  const before = await corner();
  const waits0 = await page.evaluate(() => {
    const { views, stats } = window.__velocurveRender;
    const gl = views.renderer.getContext();
    const status = gl.getSyncParameter.bind(gl);
    window.__hold = true;
    gl.getSyncParameter = (sync, p) =>
      window.__hold && p === gl.SYNC_STATUS ? gl.UNSIGNALED : status(sync, p);
    views.setClearColor(0xff0000); // a static change: the next step draws a frame into the targets
    return stats.gpuWaits;
  });
  await page.waitForTimeout(600);
  const held = await corner();
  const waits1 = await page.evaluate(() => window.__velocurveRender.stats.gpuWaits);
  assert.deepEqual(held, before, 'the canvas kept the frame before while the GPU was busy');
  assert.ok(waits1 - waits0 >= 5, `animation frames waited for the GPU (${waits1 - waits0})`);
  await page.evaluate(() => (window.__hold = false));
  // Released: the red clear colour reaches the canvas (read every 50 ms, for at most 5 s).
  const red = ([r, g, b]) => r > 200 && g < 40 && b < 40;
  let shown = held;
  for (let t = 0; t < 5000 && !red(shown); t += 50) {
    await page.waitForTimeout(50);
    shown = await corner();
  }
  assert.ok(red(shown), `the change is shown once released: ${shown}`);
  assert.deepEqual(errors, []);
});
