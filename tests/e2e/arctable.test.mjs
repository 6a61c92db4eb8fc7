// The page-only Method "three.js arc table" (issue #13): the scene keeps method exact, the page
// method lives in the view (localStorage, share links); the samples are three's
// CatmullRomCurve3.getPointAt on its 200-division arc-length table, drawn against the exact
// ghosts with their error in the readout and the error plot. The errors on every preset are
// written to tests/screenshots/arc-table.json (the README's Accuracy table).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {
  openPage,
  openPreset,
  pageState,
  choosePreset,
  useBrowser,
  editAndWait,
  presetNames,
  shotPath,
  shareUrl,
} from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const ARC = 'three-arc';
const chooseArc = (page) => editAndWait(page, () => page.getByLabel('Method').selectOption(ARC));

test('three.js arc table on the circle: on the curve, off in time, exact ghosts, kept in the view', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane');
  const st = await chooseArc(page);
  assert.equal(st.scene.method, 'exact', 'the scene file keeps method exact');
  assert.equal(st.view.method, ARC, 'the page method is in the view');
  assert.equal(st.arc.length, st.velocity.length);
  assert.deepEqual(st.exact, st.velocity, 'the ghosts are the exact samples');
  // On the circle x² + y² = 0.8², z = 0.6 (Catmull–Rom through the traced points), but not at
  // the exact arc length: the 200-chord table's error.
  let off = 0;
  let along = 0;
  for (let n = 0; n < st.arc.length / 3; n++) {
    const [x, y, z] = st.arc.slice(3 * n, 3 * n + 3);
    assert.ok(
      Math.abs(Math.hypot(x, y) - 0.8) < 1e-4 && Math.abs(z - 0.6) < 1e-9,
      `frame ${n} on the circle`,
    );
    const d = Math.hypot(x - st.velocity[3 * n], y - st.velocity[3 * n + 1], z - st.velocity[3 * n + 2]);
    off = Math.max(off, d);
    along = Math.max(along, d);
  }
  assert.ok(
    Math.hypot(...st.arc.slice(0, 3).map((x, i) => x - st.velocity[i])) < 1e-9,
    'frame 0 at the start',
  );
  assert.ok(off > 1e-6, `the table is not exact (max ${off})`);
  const [, pos, timing] = st.errors;
  assert.ok(Math.abs(pos - off) < 1e-12, 'the readout error is the largest distance to exact');
  assert.ok(timing <= pos + 1e-15 && timing > 0.5 * pos, 'on a circle the error is along the curve');
  const readout = await page.locator('#errors-readout').innerText();
  assert.match(readout, /^three\.js arc table vs exact: timing error \S+ · position error \S+$/);
  assert.equal(await page.locator('#err-graph').isVisible(), true, 'the error plot shows');
  assert.match(await page.locator('#status').innerText(), /method three\.js arc table/);
  assert.equal(await page.getByLabel('Method').inputValue(), ARC);

  // Kept across a reload (localStorage) and in a share link (the view).
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const again = await pageState(page);
  assert.equal(again.view.method, ARC);
  assert.deepEqual(again.arc, st.arc);
  assert.equal(await page.getByLabel('Method').inputValue(), ARC);
  const visitor = await openPage(browser, await shareUrl(page));
  await visitor.page.waitForFunction(() => document.body.dataset.busy === 'false');
  assert.deepEqual((await pageState(visitor.page)).arc, st.arc, 'a share link keeps the page method');
  await visitor.page.close();

  // Another method: the page method is gone.
  const t = await editAndWait(page, () => page.getByLabel('Method').selectOption('taylor'));
  assert.equal(t.scene.method, 'taylor');
  assert.equal(t.view.method, '');
  assert.equal(t.arc, null);
  assert.match(await page.locator('#errors-readout').innerText(), /^taylor vs exact: max residual/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('three.js arc table against exact on every preset (the README numbers)', async () => {
  const { page, errors } = await openPage(browser, server.url);
  const rows = [];
  for (const name of presetNames()) {
    await choosePreset(page, name);
    const st = await chooseArc(page);
    assert.equal(st.scene.method, 'exact');
    assert.ok(st.arc && st.arc.length === st.velocity.length, `${name}: arc-table samples`);
    const [, pos, timing] = st.errors;
    assert.ok(pos > 0 && Number.isFinite(pos), `${name}: a position error (${pos})`);
    assert.ok(timing <= pos + 1e-15, `${name}: timing error ≤ position error`);
    rows.push({
      preset: name,
      fps: st.scene.fps,
      frames: st.count,
      length: +Number(
        (await page.locator('#status').innerText()).match(/arc length ([-\d.]+)/)[1],
      ).toPrecision(6),
      position: +pos.toPrecision(2),
      timing: +timing.toPrecision(2),
    });
  }
  fs.writeFileSync(shotPath('arc-table.json'), JSON.stringify(rows, null, 1) + '\n');
  assert.deepEqual(errors, []);
  await page.close();
});
