// The render pipelines (render/pipeline.js): the page chooses one from the renderer string
// before it makes its WebGL renderer — composited for a software renderer (SwiftShader here),
// direct for a GPU — or the one `?render=direct|composited` asks for, which leaves the address
// (and so the share links). The direct pipeline draws everything (surfaces, curves, markers,
// arms, arrows) from the first frame, during playback, after a resize and a theme change. Its
// canvas is cleared once shown, so pixels are read from screenshots of the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { useBrowser, openPage, PRESET_DIR, pageState, shareUrl } from './harness.mjs';
import { rendererKind } from '../../web/src/render/classify.js';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const PRESETS = fs.readdirSync(PRESET_DIR).map((f) => f.replace(/\.json$/, ''));
const hashOf = (preset) => {
  const scene = fs.readFileSync(path.join(PRESET_DIR, `${preset}.json`), 'utf8');
  return `#scene=${Buffer.from(JSON.stringify(JSON.parse(scene))).toString('base64url')}`;
};

/** The mode the page chose, as it shows it. */
const modeOf = (page) =>
  page.evaluate(() => ({
    body: document.body.dataset.render,
    stats: window.__velocurveRender.stats.mode,
    views: window.__velocurveRender.views.mode,
    renderer: window.__velocurveRender.stats.renderer,
  }));

/** Wait until the page is idle with its scene drawn, for `ms` more. */
async function settled(page, ms = 300) {
  await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
  await page.waitForFunction(() => window.__velocurveRender?.stats.shownCurrent, null, { timeout: 10000 });
  await page.waitForTimeout(ms);
}

/** Per view (left, right): the share of the canvas's pixels, as the page shows them (a
 * screenshot), that differ from the clear colour `bg`. */
async function drawn(page, bg = [0x15, 0x17, 0x1c]) {
  const png = await page.locator('#gl').screenshot();
  return page.evaluate(
    async ([b64, bg]) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      [c.width, c.height] = [img.width, img.height];
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const { data } = ctx.getImageData(0, 0, c.width, c.height);
      const half = Math.floor(c.width / 2);
      const counts = [0, 0];
      for (let i = 0; i < data.length; i += 4) {
        const d = Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]);
        if (d > 24) counts[(i / 4) % c.width < half ? 0 : 1]++;
      }
      const n = (c.width * c.height) / 2;
      return {
        shares: counts.map((k) => k / n),
        corner: Array.from(data.subarray(4 * (2 * c.width + 2), 4 * (2 * c.width + 2) + 3)),
      };
    },
    [png.toString('base64'), bg],
  );
}

test('by default the renderer string chooses: composited for a software renderer', async () => {
  const { page, errors } = await openPage(browser, server.url);
  await settled(page);
  const mode = await modeOf(page);
  const expected = rendererKind(mode.renderer) === 'software' ? 'composited' : 'direct';
  assert.deepEqual([mode.body, mode.stats, mode.views], [expected, expected, expected], mode.renderer);
  assert.deepEqual(errors, []);
  await page.close();
});

test('?render=direct draws every preset completely, and leaves the address', async () => {
  for (const preset of PRESETS) {
    const { page, errors } = await openPage(browser, `${server.url}?render=direct${hashOf(preset)}`);
    await settled(page);
    const mode = await modeOf(page);
    assert.deepEqual([mode.body, mode.stats, mode.views], ['direct', 'direct', 'direct'], preset);
    const { shares } = await drawn(page);
    for (const s of shares) assert.ok(s > 0.02, `${preset}: the views drew (${shares})`);
    assert.ok(!page.url().includes('render='), `${preset}: the address keeps no render= (${page.url()})`);
    assert.deepEqual(errors, [], preset);
    await page.close();
  }
});

test('?render=direct: the share link carries no render, and ?render=composited is obeyed', async () => {
  const { page, errors } = await openPage(browser, `${server.url}?render=direct&embed=0`);
  await settled(page);
  assert.ok(!(await shareUrl(page)).includes('render='));
  assert.ok(page.url().includes('embed=0'), 'the rest of the query stays');
  await page.close();
  const other = await openPage(browser, `${server.url}?render=composited`);
  await settled(other.page);
  assert.equal((await modeOf(other.page)).body, 'composited');
  assert.deepEqual([...errors, ...other.errors], []);
  await other.page.close();
});

test('direct: playback, a resize and a theme change are drawn', async () => {
  const { page, errors } = await openPage(browser, `${server.url}?render=direct${hashOf('arm-24fps')}`);
  await settled(page);
  const before = await page.locator('#gl').screenshot();
  const full0 = await page.evaluate(() => window.__velocurveRender.stats.full);
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await page.waitForFunction(() => window.__velocurve.state.frame >= 6, null, { timeout: 15000 });
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await settled(page);
  const played = await page.evaluate(() => window.__velocurveRender.stats.full);
  assert.ok(played - full0 >= 3, `frames drawn while playing (${played - full0})`);
  assert.ok((await pageState(page)).frame >= 6);
  assert.ok(!before.equals(await page.locator('#gl').screenshot()), 'the arm moved on the canvas');
  // Resize: the views are drawn at the new size.
  await page.setViewportSize({ width: 900, height: 640 });
  await page.waitForFunction((n) => window.__velocurveRender.stats.full > n, played);
  await settled(page);
  const small = await drawn(page);
  for (const s of small.shares) assert.ok(s > 0.02, `drawn after the resize (${small.shares})`);
  // The light theme: the clear colour changes, the scene is drawn on it.
  await page.getByRole('button', { name: 'Light theme' }).click();
  await settled(page);
  const light = await drawn(page, [0xf6, 0xf7, 0xf9]);
  assert.ok(
    light.corner.every((c) => c > 230),
    `a light background (${light.corner})`,
  );
  for (const s of light.shares) assert.ok(s > 0.02, `drawn on the light theme (${light.shares})`);
  assert.deepEqual(errors, []);
  await page.close();
});
