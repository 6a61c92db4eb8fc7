// Feasible timing on the page (issue #12): limits typed in the form are checked per frame
// (summary, the value/limit plot, red stretches under the timeline); "Fastest within limits"
// replaces the profile by the fastest one within them (no velocity-sequence violation left,
// the duration shown, the phase plane drawn), and a share link keeps the fitted profile.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openPage,
  openPreset,
  pageState,
  useBrowser,
  editAndWait,
  waitForRecompute,
  revision,
  shareUrl,
} from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

async function setLimit(page, key, text) {
  const input = page.locator(`[data-limit="${key}"]`);
  return editAndWait(page, async () => {
    await input.fill(text);
    await input.press('Enter');
  });
}

test('limits → violations drawn; Fastest within limits → none, closed-form duration, phase plane', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane'); // circle of radius 0.8, L = 2 over 2 s
  await setLimit(page, 'normal_acceleration', '1');
  let st = await setLimit(page, 'tangential_acceleration', '0.8');
  assert.deepEqual(st.scene.limits, { normal_acceleration: 1, tangential_acceleration: 0.8 });
  const summary = () => page.textContent('#limits-summary');
  assert.match(await summary(), /^Velocity: normal acceleration ×\d/, 'the violation is named');
  assert.equal(await page.locator('#kin-graph').isVisible(), true, 'the kinematics plot is shown');
  assert.ok((await page.locator('#tl-violations span').count()) > 0, 'red stretches under the timeline');

  // A bad limit is an error at the limits, and the rest goes on.
  await setLimit(page, 'jerk', '-1');
  assert.match(await page.locator('#err-limits').textContent(), /^limits\.jerk: /);
  await setLimit(page, 'jerk', '');

  const r = await revision(page);
  await page.getByRole('button', { name: 'Fastest within limits' }).click();
  await waitForRecompute(page, r, 60000);
  st = await pageState(page);
  assert.match(await summary(), /^Velocity: within every limit\./);
  // One loop (L = 2π·0.8) at v ≤ √(a_n r), accelerating at a_t: T = L/√(a_n r) + √(a_n r)/a_t.
  const L = 2 * Math.PI * 0.8;
  const vmax = Math.sqrt(1 * 0.8);
  const want = L / vmax + vmax / 0.8;
  assert.ok(
    Math.abs(st.scene.duration - want) / want < 1e-3,
    `duration ${st.scene.duration}, closed form ${want}`,
  );
  const shown = Number(
    (await page.textContent('#fit-readout')).match(/^Fastest within the limits: ([\d.]+) s/)[1],
  );
  assert.ok(Math.abs(shown - st.scene.duration) < 1e-3, `the duration is shown: ${shown}`);
  assert.equal(await page.locator('#phase-graph').isVisible(), true, 'the phase plane is drawn');

  // The fitted profile survives a share link.
  await page.getByRole('button', { name: 'Copy share link' }).click();
  const visitor = await openPage(browser, await shareUrl(page));
  const v = await pageState(visitor.page);
  assert.deepEqual(v.scene.speed, st.scene.speed, 'the fitted knots');
  assert.equal(v.scene.duration, st.scene.duration);
  assert.match(await visitor.page.textContent('#limits-summary'), /^Velocity: within every limit\./);
  await visitor.page.close();
  assert.deepEqual(errors, []);
  await page.close();
});
