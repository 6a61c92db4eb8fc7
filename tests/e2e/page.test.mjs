// The built page (web/dist) in headless Chromium: loads cleanly, draws both views.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, openPage, nonBackgroundPixels, shotPath, useBrowser } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

test('page loads with no console errors and renders both views', async () => {
  const { page, errors } = await openPage(browser, server.url);
  await page.waitForTimeout(300);
  const [left, right] = await nonBackgroundPixels(page);
  await page.screenshot({ path: shotPath('page.png') });
  assert.deepEqual(errors, [], `console errors: ${errors.join(' | ')}`);
  assert.ok(left > 5000, `left view has only ${left} non-background pixels`);
  assert.ok(right > 5000, `right view has only ${right} non-background pixels`);
  const labels = await page.locator('.view-label').allTextContents();
  assert.deepEqual(labels, ['Linear interpolation', 'Velocity interpolation']);
  await page.close();
});

test('the site works from a sub-folder (relative asset paths)', async () => {
  const sub = await startServer({ prefix: '/some/sub/folder/' });
  try {
    const { page, errors } = await openPage(browser, sub.url);
    assert.deepEqual(errors, []);
    const status = await page.locator('#status').textContent();
    assert.match(status, /49 samples per sequence/);
    await page.close();
  } finally {
    await sub.close();
  }
});
