// The guided tour (issue #13): on three presets and on a typed scene it runs all ten steps,
// with Next, Back and the arrow keys while the tour has focus; every number a step quotes
// (data-ref) is the one the math panel (or the status line / error readout) shows at that
// moment; step 8 switches the method to taylor and shows the ghosts; Esc leaves the page as it
// was (scene, view: camera, frame, display, preset), also from the middle of the tour.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPreset, pageState, useBrowser, editAndWait, shotPath } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const idle = (page) => page.waitForFunction(() => document.body.dataset.busy === 'false');

/** The tour's quoted numbers, each with what the page shows where it comes from. */
function quoted(page) {
  return page.evaluate(() =>
    [...document.querySelectorAll('.tour-text [data-ref]')].map((el) => {
      const ref = el.dataset.ref;
      const src = ref.startsWith('#')
        ? document.querySelector(ref)
        : document.querySelector(`#math [data-cell="${ref}"]`);
      return { ref, text: el.textContent, source: src ? src.textContent : null };
    }),
  );
}

const sameView = (a, b) => {
  assert.equal(a.frame, b.frame, 'frame restored');
  assert.deepEqual(a.display, b.display, 'display settings restored');
  assert.equal(a.preset, b.preset, 'preset restored');
  assert.equal(a.method, b.method, 'page method restored');
  for (const k of ['p', 't'])
    a.camera[k].forEach((x, i) => assert.ok(Math.abs(x - b.camera[k][i]) < 1e-6, `camera ${k} restored`));
};

/** Run every step; returns the texts. */
async function runTour(page, label) {
  await page.getByRole('button', { name: 'Tour', exact: true }).click();
  const dialog = page.getByRole('dialog', { name: 'Tour' });
  await dialog.waitFor();
  assert.equal(await dialog.getAttribute('aria-modal'), 'false', 'the tour is not modal');
  assert.equal(await page.locator('#tour-text').getAttribute('aria-live'), 'polite');
  const texts = [];
  for (let step = 1; step <= 10; step++) {
    await page.waitForFunction(
      (s) => document.querySelector('.tour-count')?.textContent === `step ${s} of 10`,
      step,
    );
    await idle(page);
    const nums = await quoted(page);
    if (step < 10) assert.ok(nums.length >= 1, `${label} step ${step}: quotes numbers`);
    for (const q of nums) {
      assert.ok(q.source !== null, `${label} step ${step}: ${q.ref} is on the page`);
      assert.ok(
        q.text.length > 0 && q.source.includes(q.text),
        `${label} step ${step}: "${q.text}" (${q.ref}) is what the page shows: "${q.source}"`,
      );
    }
    const st = await pageState(page);
    if (step === 8) {
      assert.equal(st.scene.method, 'taylor', `${label}: step 8 shows the method taylor`);
      assert.ok(st.exact && st.exact.length === st.velocity.length, `${label}: ghosts at the exact samples`);
      assert.equal(st.frame, st.count - 1, `${label}: step 8 shows the last frame`);
    } else {
      assert.notEqual(st.scene.method, 'taylor', `${label} step ${step}: the scene's own method`);
    }
    if (step === 3) assert.equal(st.view.display.arrows, true, 'step 3 shows the arrows');
    if (step === 1) assert.equal(st.view.display.markers, false, 'step 1 shows the surfaces, no markers');
    texts.push(await page.locator('.tour-text').innerText());
    if (step === 2) {
      // Back and forth: the button, then the arrow keys (the dialog has focus).
      await page.getByRole('button', { name: 'Back', exact: true }).click();
      await page.waitForFunction(() => document.querySelector('.tour-count')?.textContent === 'step 1 of 10');
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => document.querySelector('.tour-count')?.textContent === 'step 2 of 10');
    }
    if (step < 10) {
      if (step % 2) await page.getByRole('button', { name: 'Next', exact: true }).click();
      else {
        assert.ok(await dialog.evaluate((d) => d.contains(document.activeElement)), 'the tour has focus');
        await page.keyboard.press('ArrowRight');
      }
    }
  }
  return texts;
}

for (const preset of ['sphere-plane', 'viviani', 'helix']) {
  test(`tour on ${preset}: ten steps with the math panel's numbers, Esc restores the page`, async () => {
    const { page, errors } = await openPreset(browser, server.url, preset);
    await page.getByRole('slider', { name: 'Frame' }).fill('7');
    await idle(page);
    const before = await pageState(page);
    const texts = await runTour(page, preset);
    assert.equal(new Set(texts).size, 10, 'ten different steps');
    if (preset === 'viviani') {
      await page.getByRole('button', { name: 'Back', exact: true }).click();
      for (let i = 0; i < 5; i++) await page.keyboard.press('ArrowLeft');
      await page.waitForFunction(() => document.querySelector('.tour-count')?.textContent === 'step 4 of 10');
      await idle(page);
      await page.waitForTimeout(200);
      await page.screenshot({ path: shotPath('tour-step.png') });
    }
    await page.keyboard.press('Escape');
    await page.getByRole('dialog', { name: 'Tour' }).waitFor({ state: 'detached' });
    await idle(page);
    const after = await pageState(page);
    assert.deepEqual(after.scene, before.scene, 'the scene is as it was');
    assert.deepEqual(after.velocity, before.velocity);
    sameView(after.view, before.view);
    assert.equal(after.frame, 7);
    assert.equal(await page.locator('#in-preset').inputValue(), preset, 'the preset is shown again');
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('tour on a typed scene; Esc in the middle (method taylor shown) restores method exact', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane');
  await editAndWait(page, () => page.getByLabel('q(x, y, z)', { exact: true }).fill('z - 0.3*x'));
  await idle(page);
  const before = await pageState(page);
  assert.equal(before.preset, '');
  const texts = await runTour(page, 'typed');
  assert.match(texts[0], /z - 0\.3\*x/, 'step 1 names the typed q');
  // Back to step 8 (the method taylor), then Esc.
  for (let i = 0; i < 2; i++) await page.keyboard.press('ArrowLeft');
  await page.waitForFunction(() => document.querySelector('.tour-count')?.textContent === 'step 8 of 10');
  await idle(page);
  assert.equal((await pageState(page)).scene.method, 'taylor');
  await page.keyboard.press('Escape');
  await page.getByRole('dialog', { name: 'Tour' }).waitFor({ state: 'detached' });
  await idle(page);
  const after = await pageState(page);
  assert.deepEqual(after.scene, before.scene);
  assert.equal(after.exact, null, 'no ghosts: method exact again');
  sameView(after.view, before.view);
  assert.equal(await page.getByLabel('Method').inputValue(), 'exact');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'btn-tour', 'focus back on Tour');
  // The share link holds the scene as it was, not the tour's.
  const hashScene = await page.evaluate(() => {
    const raw = new URLSearchParams(location.hash.slice(1)).get('scene');
    return JSON.parse(atob(raw.replace(/-/g, '+').replace(/_/g, '/')));
  });
  assert.equal(hashScene.method, 'exact');
  assert.deepEqual(errors, []);
  await page.close();
});
