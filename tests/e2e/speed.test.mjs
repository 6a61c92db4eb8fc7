// The speed-profile editor, driven with a real mouse on its canvas.
import { test, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageState, revision, waitForRecompute, choosePreset, useBrowser } from './harness.mjs';

let page;
useBrowser((s) => ({ page } = s), { open: true });
beforeEach(async () => {
  await choosePreset(page, 'sphere-plane');
});

/** Distances between consecutive samples (xyz triples). */
function chords(xyz) {
  const out = [];
  for (let i = 3; i < xyz.length; i += 3) {
    out.push(Math.hypot(xyz[i] - xyz[i - 3], xyz[i + 1] - xyz[i - 2], xyz[i + 2] - xyz[i - 1]));
  }
  return out;
}
const spread = (a) => (Math.max(...a) - Math.min(...a)) / Math.max(...a);

test('dragging a knot changes the velocity markers, and the linear ones stay equally spaced', async () => {
  const before = await pageState(page);
  assert.deepEqual(before.scene.speed.knots, [
    [0, 0.5],
    [2, 1.5],
  ]);
  // The velocity samples follow v(t) = 0.5 + 0.5t: their steps grow threefold.
  const cv0 = chords(before.velocity);
  assert.ok(cv0.at(-1) / cv0[0] > 2.5, 'accelerating before the drag');

  // Drag the last knot (t = 2, v = 1.5) down with the mouse, to about v = 0.5.
  const [x, y] = before.knots[1];
  const [, y0] = before.knots[0];
  const r = await revision(page);
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x, (y + y0) / 2, { steps: 4 });
  await page.mouse.move(x, y0, { steps: 4 });
  await page.mouse.up();
  await waitForRecompute(page, r);
  const after = await pageState(page);
  const [k0, k1] = after.scene.speed.knots;
  assert.deepEqual(k0, [0, 0.5], 'the other knot did not move');
  assert.ok(Math.abs(k1[0] - 2) < 1e-9, 'an end knot keeps its time');
  assert.ok(Math.abs(k1[1] - 0.5) < 0.1, `the dragged knot is now at v = ${k1[1]}`);

  // Meaningful and always true: velocity samples moved and now come at (nearly) constant speed.
  const moved = Math.max(...after.velocity.map((v, i) => Math.abs(v - before.velocity[i])));
  assert.ok(moved > 0.1, `velocity markers moved by ${moved}`);
  assert.ok(spread(chords(after.velocity)) < 0.25, 'the velocity steps follow the flattened profile');
  // The linear sequence ignores v(t) except through the total length s(duration): whatever the
  // drag, its samples are equally spaced along the curve, so on this circle their chords are all
  // equal (they are only fewer/shorter now that less distance is covered).
  for (const [label, st] of [
    ['before', before],
    ['after', after],
  ]) {
    const c = chords(st.linear);
    assert.ok(spread(c) < 1e-9, `linear chords equal ${label} the drag (spread ${spread(c)})`);
  }
  assert.ok(chords(after.linear)[0] < chords(before.linear)[0], 'shorter path, shorter equal steps');
});

test('click adds a knot, double-click removes it, Delete removes the selected one', async () => {
  const box = await page.locator('#speed canvas').boundingBox();
  const st0 = await pageState(page);
  const [xa, ya] = st0.knots[0];
  const [xb, yb] = st0.knots[1];
  // A point on empty plot area, midway in t and below the profile line.
  const x = (xa + xb) / 2;
  const y = Math.min((ya + yb) / 2 + 20, box.y + box.height * 0.5);
  let r = await revision(page);
  await page.mouse.click(x, y);
  await waitForRecompute(page, r);
  let st = await pageState(page);
  assert.equal(st.scene.speed.knots.length, 3, 'a click added a knot');
  assert.ok(Math.abs(st.scene.speed.knots[1][0] - 1) < 0.1, 'at the clicked time');

  r = await revision(page);
  const [nx, ny] = st.knots[1];
  await page.mouse.dblclick(nx, ny);
  await waitForRecompute(page, r);
  st = await pageState(page);
  assert.equal(st.scene.speed.knots.length, 2, 'double-click removed it');

  r = await revision(page);
  await page.mouse.click(x, y);
  await waitForRecompute(page, r);
  assert.equal((await pageState(page)).scene.speed.knots.length, 3);
  r = await revision(page);
  await page.keyboard.press('Delete');
  await waitForRecompute(page, r);
  assert.equal((await pageState(page)).scene.speed.knots.length, 2, 'Delete removed the selected knot');
});

test('the interpolation selector and Kochanek–Bartels parameters reach the scene', async () => {
  let r = await revision(page);
  await page.getByLabel('Interpolation', { exact: true }).selectOption('kochanek-bartels');
  await waitForRecompute(page, r);
  let st = await pageState(page);
  assert.equal(st.scene.speed.interp, 'kochanek-bartels');
  const [x, y] = st.knots[1];
  await page.mouse.click(x, y); // select the knot
  r = await revision(page);
  await page.getByLabel('tension', { exact: true }).fill('0.5');
  await waitForRecompute(page, r);
  st = await pageState(page);
  assert.deepEqual(st.scene.speed.knots[1].slice(2), [0.5, 0, 0]);
  r = await revision(page);
  await page.getByLabel('Speed preset', { exact: true }).selectOption('stop-and-go');
  await waitForRecompute(page, r);
  st = await pageState(page);
  assert.equal(st.scene.speed.knots.length, 7);
  assert.ok(
    st.scene.speed.knots.some(([, v]) => v === 0),
    'the profile stops',
  );
});
