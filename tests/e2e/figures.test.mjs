// Figures (issue #13): "Export image (PNG)" saves both views side by side at 1×, 2× or 4× the
// on-screen size of a view (plus the legend band), not blank, with the page's or a light
// background; "Export plots (SVG)" saves the plots as SVG that parses, with text and path
// elements and no raster; printing shows the views as an image and the scene as text.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { openPage, pageState, useBrowser, editAndWait, shotPath } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

async function download(page, name) {
  const [dl] = await Promise.all([
    page.waitForEvent('download', { timeout: 60000 }),
    page.getByRole('button', { name, exact: true }).click(),
  ]);
  return { name: dl.suggestedFilename(), bytes: fs.readFileSync(await dl.path()) };
}

/** Width and height from a PNG's IHDR chunk. */
function pngSize(bytes) {
  assert.equal(bytes.subarray(1, 4).toString('latin1'), 'PNG', 'a PNG file');
  return [bytes.readUInt32BE(16), bytes.readUInt32BE(20)];
}

/** Decode the PNG in the page: the corner colour and, per half, the pixels off that colour. */
function inspect(page, bytes) {
  return page.evaluate(async (b64) => {
    const blob = new Blob([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], { type: 'image/png' });
    const img = await createImageBitmap(blob);
    const c = new OffscreenCanvas(img.width, img.height);
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const { data } = ctx.getImageData(0, 0, img.width, img.height);
    const bg = [data[0], data[1], data[2]];
    const counts = [0, 0];
    const colours = new Set();
    for (let y = 0; y < img.height; y += 2) {
      for (let x = 0; x < img.width; x += 2) {
        const i = 4 * (y * img.width + x);
        const d = Math.abs(data[i] - bg[0]) + Math.abs(data[i + 1] - bg[1]) + Math.abs(data[i + 2] - bg[2]);
        if (d > 24) counts[x < img.width / 2 ? 0 : 1]++;
        colours.add((data[i] >> 4) * 256 + (data[i + 1] >> 4) * 16 + (data[i + 2] >> 4));
      }
    }
    return { bg, counts, colours: colours.size, pixels: (img.width * img.height) / 4 };
  }, bytes.toString('base64'));
}

test('Export image (PNG): both views at 1×, 2× and 4× the view size, labelled, not blank', async () => {
  const { page, errors } = await openPage(browser, server.url);
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const [cw, ch] = await page.evaluate(() => [
    document.getElementById('gl').clientWidth,
    document.getElementById('gl').clientHeight,
  ]);
  assert.ok(cw >= 720, 'side-by-side views on screen');
  const viewW = Math.floor(cw / 2);
  for (const scale of [2, 1, 4]) {
    await page.locator('#fig-scale').selectOption(String(scale));
    const { name, bytes } = await download(page, 'Export image (PNG)');
    assert.equal(name, `velocurve-views@${scale}x.png`);
    const [w, h] = pngSize(bytes);
    assert.deepEqual(
      [w, h],
      [2 * Math.round(viewW * scale), Math.round(ch * scale) + Math.round(34 * scale)],
      `${scale}×: two ${viewW}×${ch} views side by side, times ${scale}, plus the legend band`,
    );
    if (scale === 2) {
      const px = await inspect(page, bytes);
      assert.ok(px.bg[0] < 40 && px.bg[1] < 40 && px.bg[2] < 40, `the page's dark background ${px.bg}`);
      for (const n of px.counts)
        assert.ok(n > 0.02 * px.pixels, `both views drawn: ${px.counts} of ${px.pixels}`);
      assert.ok(px.colours > 50, `a picture, not a fill (${px.colours} colours)`);
      fs.writeFileSync(shotPath('figure-dark@2x.png'), bytes);
    }
  }
  // The light background, on the dark page.
  await page.locator('#fig-scale').selectOption('1');
  await page.getByLabel('light background').check();
  const { bytes } = await download(page, 'Export image (PNG)');
  const px = await inspect(page, bytes);
  assert.ok(
    px.bg.every((c) => c > 230),
    `a light background: ${px.bg}`,
  );
  for (const n of px.counts) assert.ok(n > 0.02 * px.pixels, `both views drawn on light: ${px.counts}`);
  fs.writeFileSync(shotPath('figure-light@1x.png'), bytes);
  // The page itself is still dark and drawn.
  assert.equal(await page.evaluate(() => document.documentElement.dataset.theme), 'dark');
  assert.match(await page.locator('#notice').innerText(), /Saved the views as a \d+×\d+ PNG/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('Export plots (SVG): parses, with text and paths, and the error plot for a Taylor method', async () => {
  const { page, errors } = await openPage(browser, server.url);
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  for (const method of ['exact', 'taylor']) {
    if (method !== 'exact') await editAndWait(page, () => page.getByLabel('Method').selectOption(method));
    const { name, bytes } = await download(page, 'Export plots (SVG)');
    assert.equal(name, 'velocurve-plots.svg');
    const svg = bytes.toString('utf8');
    const info = await page.evaluate((text) => {
      const doc = new DOMParser().parseFromString(text, 'image/svg+xml');
      const count = (sel) => doc.querySelectorAll(sel).length;
      return {
        error: count('parsererror'),
        root: doc.documentElement.localName,
        text: count('text'),
        path: count('path'),
        raster: count('image') + count('foreignObject'),
        texts: [...doc.querySelectorAll('text')].map((t) => t.textContent),
        width: doc.documentElement.getAttribute('width'),
      };
    }, svg);
    assert.equal(info.error, 0, 'the SVG parses');
    assert.equal(info.root, 'svg');
    assert.equal(info.raster, 0, 'no embedded raster');
    assert.ok(info.text >= 20, `text elements: ${info.text}`);
    assert.ok(info.path >= 6, `path elements: ${info.path}`);
    assert.ok(info.texts.includes('v(t)') && info.texts.includes('Δs per frame'), info.texts.join('|'));
    const hasErr = info.texts.some((t) => t.startsWith('log₁₀ error vs exact'));
    assert.equal(hasErr, method !== 'exact', `${method}: the error plot only for a Taylor method`);
    assert.equal(info.width, String(method === 'exact' ? 840 : 1260));
    fs.writeFileSync(shotPath(`plots-${method}.svg`), svg);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('print: light, the views as an image, the plots, the math panel and the scene as text', async () => {
  const { page, errors } = await openPage(browser, server.url);
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const st = await pageState(page);
  // As a browser does: beforeprint while the page is laid out for the screen, then print media.
  await page.evaluate(() => window.dispatchEvent(new Event('beforeprint')));
  await page.emulateMedia({ media: 'print' });
  const shown = await page.evaluate(() => {
    const vis = (sel) => {
      const el = document.querySelector(sel);
      return Boolean(el && getComputedStyle(el).display !== 'none' && el.getBoundingClientRect().height > 0);
    };
    return {
      theme: document.documentElement.dataset.theme,
      img: vis('#print-views'),
      src: document.getElementById('print-views').src.slice(0, 22),
      scene: document.getElementById('print-scene').textContent,
      sceneShown: vis('#print-scene'),
      math: vis('#math'),
      plots: vis('#plot-v') && vis('#plot-ds'),
      form: vis('#scene-form'),
      canvas: vis('#gl'),
      timeline: vis('#timeline'),
    };
  });
  assert.equal(shown.theme, 'light');
  assert.ok(
    shown.img && shown.src === 'data:image/png;base64,',
    `the views as an image: ${JSON.stringify(shown)}`,
  );
  assert.deepEqual(JSON.parse(shown.scene), st.scene, 'the scene as text');
  assert.ok(shown.sceneShown && shown.math && shown.plots, 'scene text, math panel and plots printed');
  assert.ok(!shown.form && !shown.canvas && !shown.timeline, 'no controls, no live canvas');
  await page.screenshot({ path: shotPath('print.png'), fullPage: true });
  await page.evaluate(() => window.dispatchEvent(new Event('afterprint')));
  await page.emulateMedia({ media: 'screen' });
  assert.equal(await page.evaluate(() => document.documentElement.dataset.theme), 'dark', 'back to dark');
  assert.deepEqual(errors, []);
  await page.close();
});
