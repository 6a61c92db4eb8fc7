// Editing the scene in the page: expressions, parameters, start point, Reverse, Method. Every
// check compares data the page computed (window.__velocurve.state) before and after the edit.
import { test, beforeEach } from 'node:test';
import assert from 'node:assert/strict';
import { pageState, revision, waitForRecompute, choosePreset, useBrowser, editAndWait } from './harness.mjs';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true });
beforeEach(async () => {
  await choosePreset(page, 'sphere-plane');
});

/** Do `action`, then wait for the recompute it triggers. */
const edit = (action) => editAndWait(page, action);

const zs = (xyz) => xyz.filter((_, i) => i % 3 === 2);

test('typing q = "z - 0.3" moves the curve and both sequences onto the plane z = 0.3', async () => {
  const before = await pageState(page);
  assert.ok(
    zs(before.velocity).every((z) => Math.abs(z - 0.6) < 1e-9),
    'starts on z = 0.6',
  );
  const q = page.getByLabel('q(x, y, z)', { exact: true });
  assert.equal(await q.inputValue(), 'z - 0.6');
  const st = await edit(() => q.fill('z - 0.3'));
  assert.equal(st.error, '');
  assert.equal(st.scene.surfaces.q, 'z - 0.3');
  for (const name of ['velocity', 'linear']) {
    const z = zs(st[name]);
    assert.ok(
      z.every((v) => Math.abs(v - 0.3) < 1e-9),
      `${name} samples on z = 0.3: ${z.slice(0, 4)}`,
    );
  }
  // On the sphere r = 1 the circle now has radius √(1 − 0.09).
  const [x, y] = st.velocity;
  assert.ok(Math.abs(Math.hypot(x, y) - Math.sqrt(0.91)) < 1e-9);
  assert.deepEqual(errors, []);
});

test('fast typing ends on the last text typed (stale answers are dropped)', async () => {
  const q = page.getByLabel('q(x, y, z)', { exact: true });
  await q.fill('');
  const r = await revision(page);
  await q.pressSequentially('z - 0.45', { delay: 0 }); // one recompute request per key
  await waitForRecompute(page, r);
  await page.waitForFunction(() => window.__velocurve.state.scene.surfaces.q === 'z - 0.45', null, {
    timeout: 30000,
  });
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const st = await pageState(page);
  assert.equal(st.error, '');
  assert.ok(
    zs(st.velocity).every((z) => Math.abs(z - 0.45) < 1e-9),
    'drawn samples are those of the last text',
  );
});

test('an invalid expression shows the core message in role="alert" and keeps the last curve', async () => {
  const before = await pageState(page);
  const g = page.getByLabel('g(x, y, z)', { exact: true });
  const st = await edit(() => g.fill('x^2 + sinn(y) - 1'));
  const alert = page.getByRole('alert');
  assert.match(await alert.textContent(), /^surfaces\.g: unknown function 'sinn' at column \d+/);
  assert.equal(await alert.isVisible(), true);
  assert.equal(await g.getAttribute('aria-invalid'), 'true');
  assert.deepEqual(st.velocity, before.velocity, 'velocity samples unchanged');
  assert.deepEqual(st.linear, before.linear, 'linear samples unchanged');
  assert.equal(st.scene.surfaces.g, before.scene.surfaces.g, 'the drawn scene is the last valid one');
  assert.equal(await g.inputValue(), 'x^2 + sinn(y) - 1', 'the typed text stays in its field');
  // Fixing it clears the alert.
  const fixed = await edit(() => g.fill('x^2 + y^2 + z^2 - r^2'));
  assert.equal(fixed.error, '');
  assert.equal(await alert.isVisible(), false);
  assert.equal(await g.getAttribute('aria-invalid'), 'false');
});

test('the parameter slider r recomputes the circle live', async () => {
  const slider = page.getByLabel('r', { exact: true });
  assert.equal(await slider.getAttribute('type'), 'range');
  const st = await edit(() =>
    slider.evaluate((el) => {
      el.value = '1.25';
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }),
  );
  assert.equal(st.scene.params.r, 1.25);
  const [x, y] = st.velocity;
  assert.ok(Math.abs(Math.hypot(x, y) - Math.sqrt(1.25 ** 2 - 0.36)) < 1e-9, 'circle radius √(r² − 0.36)');
});

test('parameters can be added and removed', async () => {
  let st = await edit(async () => {
    await page.getByLabel('New parameter name').fill('k');
    await page.getByRole('button', { name: 'Add parameter' }).click();
  });
  assert.equal(st.scene.params.k, 1);
  assert.equal(await page.getByLabel('k', { exact: true }).count(), 1);
  st = await edit(() => page.getByLabel('q(x, y, z)', { exact: true }).fill('z - 0.6*k'));
  assert.equal(st.error, '');
  st = await edit(() => page.getByRole('button', { name: 'Remove parameter k' }).click());
  // q still uses k: the core names the unknown variable, the last valid scene stays drawn.
  assert.match(st.error, /^surfaces\.q: unknown variable 'k'/);
  assert.equal(await page.getByLabel('k', { exact: true }).count(), 0);
});

test('clicking on the curve sets the start point there', async () => {
  const before = await pageState(page);
  const target = before.linear.slice(3 * 20, 3 * 20 + 3); // a point of the curve
  const [x, y] = await page.evaluate((p) => window.__velocurve.project(p, 1), target);
  const st = await edit(() => page.mouse.click(x, y));
  const d = Math.hypot(...st.scene.start.map((v, i) => v - target[i]));
  assert.ok(d < 0.05, `start ${st.scene.start} is ${d} from the clicked point ${target}`);
  assert.ok(
    Math.hypot(...st.velocity.slice(0, 3).map((v, i) => v - target[i])) < 0.05,
    'sampling starts there',
  );
});

test('Reverse runs the sequences the other way', async () => {
  const before = await pageState(page);
  const st = await edit(() => page.getByLabel('Reverse').check());
  assert.equal(st.scene.reverse, true);
  // From (0.8, 0, 0.6) the first step goes to −y, reversed to +y (mirror image in y).
  assert.ok(before.velocity[4] * st.velocity[4] < 0, 'first step in the opposite direction');
  assert.ok(Math.abs(before.velocity[4] + st.velocity[4]) < 1e-9);
});

test('Method selects the sampler and the readout shows its errors against exact', async () => {
  const st = await edit(() => page.getByLabel('Method').selectOption('taylor'));
  assert.equal(st.scene.method, 'taylor');
  const text = await page.locator('#errors-readout').textContent();
  assert.match(text, /^taylor vs exact: max residual [\d.e-]+ · timing error [\d.e-]+/);
  const residual = Number(text.match(/max residual ([\d.e-]+)/)[1]);
  assert.ok(residual > 1e-5, `eq. (10) drifts off the curve (residual ${residual})`);
  const exact = await edit(() => page.getByLabel('Method').selectOption('exact'));
  assert.equal(exact.scene.method, 'exact');
  assert.match(await page.locator('#errors-readout').textContent(), /^exact: max residual/);
});

test('after an edit while paused, the frame shown is the new scene’s (math panel, arms)', async () => {
  // Found on 2026-12-17: with the bundle drawn in stages, the last stage's onFrame ran while the
  // page still counted as drawing and did nothing, so the math panel and the arms kept the old
  // scene's values at that frame until the frame changed.
  const slider = page.locator('[data-tl=slider]');
  await slider.fill('20');
  const math = () => page.locator('#math table').textContent();
  const before = await math();
  await editAndWait(page, () => page.getByLabel('r value', { exact: true }).fill('1.3'));
  const afterEdit = await math();
  assert.notEqual(afterEdit, before, 'the math panel changed with r');
  await page.locator('[data-tl=forward]').click();
  await page.locator('[data-tl=back]').click();
  assert.equal((await pageState(page)).frame, 20);
  assert.equal(await math(), afterEdit, 'the same frame reached again shows the same values');
});
