// The heaviest scene the file format accepts (fps 1000 × 100 s: 100,001 frames per sequence):
// a compute over 200 ms shows its elapsed time and a Cancel button that keeps the scene drawn;
// the markers are thinned for display while every frame stays reachable; playback keeps real
// time by skipping frames, and the frame counter says so (issue 15).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {
  pageState,
  useBrowser,
  scrubTo,
  waitForRecompute,
  revision,
  recordShownFrames,
  PRESET_DIR,
} from './harness.mjs';
import { markerSamples, markerGeometry, MAX_MARKERS } from '../../web/src/view3d/objects.js';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true, preset: 'sphere-plane' });

/** A scene file of the sphere-plane preset at `fps` × `duration` with `method`. */
function heavyFile(method, fps = 1000, duration = 100) {
  const scene = JSON.parse(fs.readFileSync(path.join(PRESET_DIR, 'sphere-plane.json'), 'utf8'));
  Object.assign(scene, { fps, duration, method });
  const file = path.join(os.tmpdir(), `velocurve-heavy-${method}-${fps}.json`);
  fs.writeFileSync(file, JSON.stringify(scene));
  return file;
}

test('markers: every sample within the gap of a marker, each flag change kept, the ends kept', () => {
  // A helix of 100,001 samples with a flagged stretch, and the short-sequence case.
  const n = 100001;
  const xyz = new Float64Array(3 * n);
  const flag = new Uint8Array(n);
  for (let i = 0; i < n; i++) {
    const t = (i / (n - 1)) * 6 * Math.PI;
    xyz.set([Math.cos(t), Math.sin(t), 0.1 * t], 3 * i);
    flag[i] = i > 40000 && i < 40003 ? 1 : 0;
  }
  const gap = 0.01;
  const kept = markerSamples(xyz, gap, flag);
  assert.ok(kept.length <= MAX_MARKERS, `${kept.length} markers`);
  assert.ok(kept.length > 1000, 'thinned, not emptied');
  assert.equal(kept[0], 0);
  assert.equal(kept[kept.length - 1], n - 1);
  for (const i of [40001, 40003]) assert.ok(kept.includes(i), `flag change at ${i} kept`);
  // Every sample is within `gap` of the marker kept before it.
  let j = 0;
  for (let i = 0; i < n; i++) {
    while (j + 1 < kept.length && kept[j + 1] <= i) j++;
    const k = 3 * kept[j];
    const d = Math.hypot(xyz[3 * i] - xyz[k], xyz[3 * i + 1] - xyz[k + 1], xyz[3 * i + 2] - xyz[k + 2]);
    assert.ok(d < gap + 1e-12, `sample ${i} is ${d} from the marker before it`);
  }
  assert.equal(markerSamples(xyz.subarray(0, 3000), gap), null, 'a short sequence keeps every marker');
});

test('markers: round spheres for a few, at most 100,000 triangles a view for any number', () => {
  // Software WebGL pays per triangle: 4000 spheres of 288 triangles kept a frame near a second.
  const triangles = (g) => (g.index ? g.index.count : g.attributes.position.count) / 3;
  assert.ok(triangles(markerGeometry(1)) >= 200, 'a few markers are round spheres');
  assert.equal(markerGeometry(300), markerGeometry(1), 'up to 300 markers, the round spheres');
  for (const n of [301, 1000, 1001, 2000, MAX_MARKERS]) {
    const t = triangles(markerGeometry(n));
    assert.ok(t * n <= 100000, `${n} markers of ${t} triangles`);
    assert.ok(t >= 20, `${n} markers of ${t} triangles: still a solid`);
  }
});

test('a long compute shows its time and Cancel; Cancel keeps the scene drawn and its fields', async () => {
  const before = await pageState(page);
  await page.setInputFiles('#file-import', heavyFile('taylor'));
  const cancel = page.getByRole('button', { name: 'Cancel', exact: true });
  await cancel.waitFor({ state: 'visible', timeout: 10000 });
  assert.match(await page.locator('#busy').innerText(), /Computing…\s*[\d.]+ s/);
  await cancel.click();
  await page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 5000 });
  const after = await pageState(page);
  assert.equal(after.count, before.count, 'the scene drawn stays');
  assert.deepEqual(after.scene, before.scene, 'the valid scene stays');
  assert.deepEqual(after.draft, before.draft, 'the draft is the scene drawn again');
  assert.equal(await page.locator('[data-tl=fps]').inputValue(), String(before.scene.fps));
  assert.match(await page.locator('#notice').innerText(), /^Cancelled/);
  assert.ok(await cancel.isHidden(), 'the Cancel button goes away');
  // The new worker computes the next edit.
  const r = await revision(page);
  await page.getByLabel('Method', { exact: true }).selectOption('taylor');
  await waitForRecompute(page, r);
  assert.equal((await pageState(page)).scene.method, 'taylor');
  assert.deepEqual(errors, []);
});

test('100,001 frames: every frame reachable, playback keeps real time and says it skips', async () => {
  const r = await revision(page);
  await page.setInputFiles('#file-import', heavyFile('exact'));
  await waitForRecompute(page, r, 120000);
  const s = await page.evaluate(() => window.__velocurve.summary);
  assert.equal(s.count, 100001);
  assert.equal(await page.getByRole('slider', { name: 'Frame' }).getAttribute('max'), '100000');
  await scrubTo(page, 54321);
  assert.equal((await page.evaluate(() => window.__velocurve.summary)).frame, 54321);
  await scrubTo(page, 0);
  await recordShownFrames(page);
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  // Software WebGL on a loaded machine may take seconds for a frame: wait for a few.
  await page.waitForFunction(() => window.__shown.length >= 4, null, { timeout: 60000, polling: 100 });
  await page.waitForTimeout(2000);
  const shown = await page.evaluate(() => window.__shown.filter(([f]) => f > 0));
  const text = await page.locator('[data-tl=readout]').textContent();
  assert.ok(shown.length >= 2, `${shown.length} frames shown; the readout says ${text}`);
  const [[f0, t0], [f1, t1]] = [shown[0], shown[shown.length - 1]];
  const ratio = (f1 - f0) / 1000 / ((t1 - t0) / 1000);
  // Scene time runs with the clock between any two frames shown (to a frame of 1 ms). Before
  // frames were skipped, this was 0.04 (bench/heavy.mjs).
  assert.ok(Math.abs(ratio - 1) < 0.05, `scene seconds per second ${ratio} over ${shown.length} frames`);
  assert.match(
    await page.locator('[data-tl=readout]').textContent(),
    /showing \d+ of 1000 frames\/s \(real time kept\)/,
  );
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  assert.doesNotMatch(await page.locator('[data-tl=readout]').textContent(), /showing/);
  assert.deepEqual(errors, []);
});
