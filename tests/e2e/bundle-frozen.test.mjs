// The page never writes to a bundle (issue 29): each bundle arrives deep-frozen (client.js,
// bundle.js freezeBundle) and what the page derives lives in a view model (viewModel.js). Here
// every typed array of every bundle that arrives is checksummed on arrival and again after the
// bundle was drawn — presets, limits, the page-only arc table, the coarse meshes of a drag —
// and played for a while: nothing changed, and every plain object and array in it is frozen.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, choosePreset, editAndWait } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** Installed in the page: keeps each arriving bundle with the checksums of its typed arrays. */
function watchBundles() {
  /** [path, FNV-1a of the bytes] of every typed array under `v`. */
  const sums = (v, path = '', out = []) => {
    if (ArrayBuffer.isView(v)) {
      const bytes = new Uint8Array(v.buffer, v.byteOffset, v.byteLength);
      let h = 0x811c9dc5;
      for (let i = 0; i < bytes.length; i++) h = Math.imul(h ^ bytes[i], 0x01000193);
      out.push([path, v.length, h >>> 0]);
    } else if (v && typeof v === 'object') {
      for (const [k, x] of Object.entries(v)) sums(x, `${path}.${k}`, out);
    }
    return out;
  };
  /** Paths of the plain objects and arrays under `v` that are not frozen. */
  const unfrozen = (v, path = '', out = []) => {
    if (v && typeof v === 'object' && !ArrayBuffer.isView(v)) {
      if (!Object.isFrozen(v)) out.push(path || '(the bundle)');
      for (const [k, x] of Object.entries(v)) unfrozen(x, `${path}.${k}`, out);
    }
    return out;
  };
  const arrived = [];
  window.__bundles = { arrived, sums, unfrozen };
  window.__velocurve.faults.onBundle = (b) => arrived.push({ b, sums: sums(b) });
}

test('drawing and playing write into no bundle; every bundle is deep-frozen', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.addInitScript(() => (window.__velocurveTestHooks = true));
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]');
  await page.evaluate(watchBundles);

  await choosePreset(page, 'arm-24fps');
  await choosePreset(page, 'torus-plane');
  const limit = page.locator('[data-limit="normal_acceleration"]');
  await editAndWait(page, async () => {
    await limit.fill('1');
    await limit.press('Enter');
  });
  await choosePreset(page, 'sphere-plane');
  await editAndWait(page, () => page.getByLabel('Method').selectOption('three-arc'));
  // A drag of the slider r: bundles drawn while newer scenes wait behind them (superseded).
  const r = page.getByLabel('r', { exact: true });
  await editAndWait(page, () =>
    r.evaluate(async (el) => {
      for (let i = 1; i <= 8; i++) {
        el.value = String(1 + 0.02 * i);
        el.dispatchEvent(new Event('input', { bubbles: true }));
        await new Promise((done) => setTimeout(done, 16));
      }
    }),
  );
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  // Play for a while, then pause.
  const play = page.getByRole('button', { name: 'Play', exact: true });
  await play.click();
  await page.waitForTimeout(1500);
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await page.waitForFunction(() => document.body.dataset.busy === 'false');

  const result = await page.evaluate(() => {
    const { arrived, sums, unfrozen } = window.__bundles;
    return {
      count: arrived.length,
      changed: arrived.flatMap(({ b, sums: before }, i) => {
        const after = sums(b);
        return before
          .filter((s, j) => JSON.stringify(s) !== JSON.stringify(after[j]))
          .map((s) => `${i}${s[0]}`);
      }),
      unfrozen: arrived.flatMap(({ b }, i) => unfrozen(b).map((p) => `${i}${p}`)),
      withArc: arrived.filter(({ b }) => b.method === 'exact').length,
    };
  });
  assert.ok(result.count >= 5, `bundles seen: ${result.count}`);
  assert.ok(result.withArc >= 1);
  assert.deepEqual(result.changed, [], 'typed arrays written after arrival');
  assert.deepEqual(result.unfrozen, [], 'plain objects and arrays not frozen');
  assert.deepEqual(errors, []);
  await context.close();
});
