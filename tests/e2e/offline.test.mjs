// Offline (issue #13): after a first visit the service worker (vite-plugin-pwa / Workbox) has
// precached the build; with the server stopped the page loads, computes a new scene in the
// worker (wasm from the cache), plays, and opens the tour (a chunk loaded on demand). The web app
// manifest is linked and names the icons.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, pageState, shareUrl } from './harness.mjs';

test('after a first visit the page loads and plays with the server stopped', async () => {
  const server = await startServer();
  const browser = await launch();
  try {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 720 }, colorScheme: 'dark' });
    const page = await ctx.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(server.url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    // The service worker took control and precached the build (the wasm among it).
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 30000 });
    const cached = await page.evaluate(async () => {
      const names = await caches.keys();
      const urls = [];
      for (const n of names) for (const r of await (await caches.open(n)).keys()) urls.push(r.url);
      return urls;
    });
    for (const re of [
      /index\.html/,
      /\.wasm/,
      /worker-.*\.js/,
      /tour-.*\.js/,
      /figures-.*\.js/,
      /manifest\.webmanifest/,
    ])
      assert.ok(
        cached.some((u) => re.test(u)),
        `${re} precached (${cached.length} files)`,
      );
    const manifest = await page.evaluate(async () => {
      const href = document.querySelector('link[rel="manifest"]').href;
      return (await fetch(href)).json();
    });
    assert.equal(manifest.short_name, 'velocurve');
    assert.ok(manifest.icons.some((i) => i.sizes === '512x512'));
    const url = await shareUrl(page);

    await server.close();
    await assert.rejects(fetch(server.url), 'the server is stopped');

    await page.goto(url);
    await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
    await page.waitForFunction(() => document.body.dataset.busy === 'false');
    assert.ok((await pageState(page)).count > 1, 'the scene is computed offline');
    const r = Number(await page.evaluate(() => document.body.dataset.revision));
    await page.getByLabel('Preset', { exact: true }).selectOption('viviani');
    await page.waitForFunction(
      (rev) => Number(document.body.dataset.revision) > rev && document.body.dataset.busy === 'false',
      r,
    );
    const st = await pageState(page);
    assert.equal(st.scene.surfaces.q, '(x - 1)^2 + y^2 - 1', 'a new scene computed offline');
    await page.getByRole('button', { name: 'Play', exact: true }).click();
    await page.waitForFunction(() => window.__velocurve.state.frame >= 5, null, { timeout: 30000 });
    await page.getByRole('button', { name: 'Tour', exact: true }).click();
    await page.getByRole('dialog', { name: 'Tour' }).waitFor();
    assert.deepEqual(errors, []);
    await ctx.close();
  } finally {
    await browser.close();
    await server.close().catch(() => {});
  }
});
