// Your own scene works (issue #11): scenes typed into the default page get a box that holds the
// whole curve, an arm that reaches every target and a camera that frames it all; the start
// marker sits where the motion starts; the preset select tells the truth; the Taylor methods
// show the exact samples as ghosts and their error per frame.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  openPage,
  openPreset,
  pageState,
  choosePreset,
  useBrowser,
  editAndWait,
  shotPath,
  ROOT,
  shareUrl,
} from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** The scenes of the issue, typed as a student would. */
const TYPED = [
  { name: 'viviani', g: 'x^2 + y^2 + z^2 - 4', q: '(x-1)^2 + y^2 - 1' },
  { name: 'torus', g: '(sqrt(x^2+y^2)-1)^2 + z^2 - 0.25', q: 'z - 0.3' },
  { name: 'helix', g: 'x^2 + y^2 - 1', q: 'x*sin(z) - y*cos(z)' },
  { name: 'ellipse', g: 'x^2/9 + y^2/4 + z^2 - 1', q: 'x + y + z - 1' },
];

const inside = (p, b, eps) =>
  p[0] >= b[0] - eps &&
  p[1] >= b[1] - eps &&
  p[2] >= b[2] - eps &&
  p[0] <= b[3] + eps &&
  p[1] <= b[4] + eps &&
  p[2] <= b[5] + eps;

for (const t of TYPED) {
  test(`typed ${t.name}: the box holds the curve, every target is reached, the camera frames it`, async () => {
    const { page, errors } = await openPage(browser, server.url);
    await editAndWait(page, () => page.getByLabel('g(x, y, z)', { exact: true }).fill(t.g));
    const st = await editAndWait(page, () => page.getByLabel('q(x, y, z)', { exact: true }).fill(t.q));
    assert.equal(st.error, '', `no error: ${st.error}`);
    assert.equal(st.boundsAuto, true, 'the box follows the typed curve');
    assert.equal(st.scene.bounds, 'auto');
    const b = st.bounds;
    const eps = 1e-9 * Math.hypot(b[3] - b[0], b[4] - b[1], b[5] - b[2]);
    for (const seq of [st.velocity, st.linear]) {
      for (let i = 0; i < seq.length; i += 3) {
        assert.ok(inside(seq.slice(i, i + 3), b, eps), `sample ${i / 3} inside the box ${b}`);
      }
    }
    // The traced components close inside the box (the helix: open, the motion's stretch).
    const closedOk = await page.evaluate(() => document.getElementById('box-warning').hidden);
    assert.ok(closedOk, 'no warning that the curve leaves the box');
    assert.match(await page.textContent('#status'), /every target reached/);
    // Framed: every sample projects inside both views.
    const rects = await page.evaluate(() => {
      const gl = document.getElementById('gl').getBoundingClientRect();
      return { x: gl.x, y: gl.y, w: gl.width, h: gl.height };
    });
    for (const view of [0, 1]) {
      for (let i = 0; i < st.velocity.length; i += 3) {
        const [x, y] = await page.evaluate(
          ([p, v]) => window.__velocurve.project(p, v),
          [st.velocity.slice(i, i + 3), view],
        );
        assert.ok(
          x >= rects.x && x <= rects.x + rects.w && y >= rects.y && y <= rects.y + rects.h,
          `view ${view}: sample ${i / 3} on screen`,
        );
      }
    }
    await page.screenshot({ path: shotPath(`typed-${t.name}.png`) });
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('the start marker and readout are where the motion starts, also after a parameter change', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const st = await editAndWait(page, () =>
    page.getByLabel('r', { exact: true }).evaluate((el) => {
      el.value = '1.3';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }),
  );
  const p0 = st.velocity.slice(0, 3);
  // On the new sphere (radius 1.3) and plane z = 0.6, not at the typed point (0.8, 0, 0.6).
  assert.ok(Math.abs(Math.hypot(...p0) - 1.3) < 1e-9 && Math.abs(p0[2] - 0.6) < 1e-9, `${p0}`);
  const text = await page.textContent('#start-readout');
  assert.equal(text, `(${p0.map((x) => (Math.abs(x) < 5e-5 ? 0 : x).toFixed(4)).join(', ')})`);
  assert.deepEqual(st.scene.start, [0.8, 0, 0.6], 'the typed start is kept in the scene');
  await page.close();
});

test('the preset select shows the preset shown, Custom scene once edited, and after a reload', async () => {
  const { page } = await openPage(browser, server.url);
  const sel = page.getByLabel('Preset', { exact: true });
  assert.equal(await sel.inputValue(), 'sphere-plane', 'first visit: the default preset is named');
  await choosePreset(page, 'viviani');
  assert.equal(await sel.inputValue(), 'viviani');
  assert.match(await page.textContent('#preset-note'), /crosses itself/);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal(await sel.inputValue(), 'viviani', 'after a reload');
  const url = await shareUrl(page);
  const visitor = await openPage(browser, url);
  assert.equal(
    await visitor.page.getByLabel('Preset', { exact: true }).inputValue(),
    'viviani',
    'from a share link',
  );
  await visitor.page.close();
  await editAndWait(page, () => page.getByLabel('Method').selectOption('taylor'));
  assert.equal(await sel.inputValue(), '', 'an edit makes it a custom scene');
  assert.equal(await sel.locator('option:checked').textContent(), 'Custom scene');
  await page.close();
});

test('a Taylor method shows the exact samples as ghosts and its error per frame', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  let st = await pageState(page);
  assert.equal(st.exact, null, 'exact: no ghosts');
  assert.equal(await page.locator('#err-graph').isVisible(), false);
  st = await editAndWait(page, () => page.getByLabel('Method').selectOption('taylor'));
  assert.equal(st.exact.length, st.velocity.length, 'one ghost per frame');
  // The ghosts are the exact samples: the first is the start, the others differ from eq. (10)'s.
  assert.deepEqual(st.exact.slice(0, 3), st.velocity.slice(0, 3));
  const last = st.velocity.length - 3;
  assert.ok(Math.hypot(...[0, 1, 2].map((k) => st.exact[last + k] - st.velocity[last + k])) > 1e-6);
  assert.equal(await page.locator('#err-graph').isVisible(), true, 'the error plot is shown');
  await page.screenshot({ path: shotPath('taylor-ghosts.png') });
  await page.close();
});

test('Fit view frames the curve again after the camera was moved away', async () => {
  const { page } = await openPreset(browser, server.url, 'torus-plane');
  const framed = (await pageState(page)).view.camera;
  await page.locator('#gl').focus();
  for (let i = 0; i < 8; i++) await page.keyboard.press('-');
  for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowLeft');
  const moved = (await pageState(page)).view.camera;
  assert.ok(Math.hypot(...moved.p.map((x, i) => x - framed.p[i])) > 0.5, 'the keyboard orbits and zooms');
  await page.getByRole('button', { name: 'Fit view' }).click();
  const again = (await pageState(page)).view.camera;
  assert.ok(
    Math.hypot(...again.p.map((x, i) => x - framed.p[i])) < 1e-6,
    `back to the framed view: ${again.p}`,
  );
  await page.close();
});

test('README screenshots are the ones the suite takes', () => {
  // The typed-scene screenshots of this suite (tests/screenshots/) are copied to docs/screenshots
  // for the README's test notes; the notes must point at files that exist.
  const readme = fs.readFileSync(path.join(ROOT, 'README.md'), 'utf8');
  for (const m of readme.matchAll(/\]\((docs\/screenshots\/[^)]+\.png)\)/g)) {
    assert.ok(fs.existsSync(path.join(ROOT, m[1])), `${m[1]} exists`);
  }
});

test("Viviani's double point is listed once, crossed twice", async () => {
  const { page } = await openPreset(browser, server.url, 'viviani');
  for (const method of ['exact', 'taylor']) {
    if (method !== 'exact') await editAndWait(page, () => page.getByLabel('Method').selectOption(method));
    const status = await page.textContent('#status');
    const points = status.match(/singular point \([^)]*\) crossed \d+×/g) ?? [];
    assert.deepEqual(points, ['singular point (2, 0, 0) crossed 2×'], `${method}: ${status}`);
  }
  await page.close();
});
