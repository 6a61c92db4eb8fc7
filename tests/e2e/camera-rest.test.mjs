// A camera at rest stays exactly where it is: the orbit controls' update runs every animation
// frame and used to move it in the last digits (position → spherical → position), so that the
// view saved at rest, the share link and the camera shown a moment later differed in the 16th
// digit (a share-link test failed now and then on it).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPreset, useBrowser } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const camera = (page) => page.evaluate(() => window.__velocurveRender.views.getView());
const savedCamera = (page) =>
  page.evaluate(() => JSON.parse(localStorage.getItem('velocurve:v1')).view.camera);

test('the camera at rest is bit for bit the same a second later, and the one saved', async () => {
  for (const preset of ['helix', 'viviani']) {
    const { page, errors } = await openPreset(browser, server.url, preset);
    await page.waitForTimeout(500); // the view is saved a moment after the camera comes to rest
    const first = await camera(page);
    // A second of animation frames, each running the controls' update.
    await page.evaluate(
      () =>
        new Promise((resolve) => {
          const t0 = performance.now();
          const step = () => (performance.now() - t0 > 1000 ? resolve() : requestAnimationFrame(step));
          requestAnimationFrame(step);
        }),
    );
    assert.deepEqual(await camera(page), first, `${preset}: the camera moved at rest`);
    assert.deepEqual(await savedCamera(page), first, `${preset}: the saved view is the camera shown`);
    assert.deepEqual(errors, []);
    await page.close();
  }
});
