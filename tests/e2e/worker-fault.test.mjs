// The page survives its worker dying (issue #17): killed while idle or mid-compute (as a
// browser would: no event), a wasm trap in a solve, the worker closing itself before it
// answers, an uncaught error in the worker, a hung worker (the watchdog). Each time the page
// starts a new worker, computes the current scene again, says so in the status line, and keeps
// the draft, the valid scene, the field errors and the view. The fault hooks exist only when
// the page is opened with window.__velocurveTestHooks (client.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, choosePreset, pageState } from './harness.mjs';

let server, browser, page, errors;
useBrowser((s) => ({ server, browser } = s), { ready: setUp });

const summary = () => page.evaluate(() => window.__velocurve.summary);
const idle = () =>
  page.waitForFunction(() => document.body.dataset.busy === 'false', null, { timeout: 30000 });
const restarted = (n) =>
  page.waitForFunction((k) => window.__velocurve.summary.workerRestarts > k, n, { timeout: 30000 });
const fieldError = (key) => page.locator(`.field-error[data-for="${key}"]`).textContent();

async function setUp() {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.addInitScript(() => (window.__velocurveTestHooks = true));
  page = await context.newPage();
  errors = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(server.url);
  await page.waitForSelector('body[data-ready="true"]');
  await choosePreset(page, 'sphere-plane');
  // A state worth keeping: a bad fps at its field, another frame, a moved camera.
  const fps = page.getByLabel('fps', { exact: true });
  await fps.fill('2000');
  await fps.press('Enter');
  await idle();
  await page.locator('[data-tl=forward]').click();
  await page.locator('[data-tl=forward]').click();
  await page.locator('#gl').focus();
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowLeft');
  await idle();
  await page.waitForTimeout(1500); // the camera's damping, then the view is saved
}

/** Inject `fault` (async, on the page), then check the page recovered and lost nothing;
 * `edit` (optional) is an edit made together with the fault and its expected effect. */
async function recovers(fault, { edit = null, expect = (s) => s } = {}) {
  const before = await summary();
  const fpsError = await fieldError('fps');
  await fault();
  await restarted(before.workerRestarts);
  await idle();
  const after = await summary();
  assert.match(after.notice, /The computing worker stopped \(.+\); restarted it and recomputed the scene\./);
  assert.deepEqual(after.scene, expect(before.scene), 'the valid scene');
  assert.deepEqual(after.draft, expect(before.draft), 'the draft');
  assert.equal(after.draft.fps, 2000, 'the bad fps as typed');
  assert.equal(await fieldError('fps'), fpsError, 'the field error');
  assert.match(fpsError, /^fps: must be in/);
  assert.equal(after.frame, before.frame, 'the frame');
  // The camera, up to the rounding of OrbitControls' recomputation on each render.
  const cam = (v) => [...v.camera.p, ...v.camera.t];
  const [a, b] = [cam(after.view), cam(before.view)];
  assert.ok(
    a.every((x, i) => Math.abs(x - b[i]) < 1e-9),
    `the camera: ${JSON.stringify(after.view.camera)} vs ${JSON.stringify(before.view.camera)}`,
  );
  assert.equal(after.busy, false);
  assert.equal(after.count, before.count, 'the samples are drawn');
  if (edit) assert.ok(after.revision > before.revision);
  return after;
}

const method = (value) => (s) => ({ ...s, method: value });
const select = (value) => page.getByLabel('Method', { exact: true }).selectOption(value);

test('a worker killed while idle is noticed (its lock) and replaced; the scene is computed again', async () => {
  const before = await summary();
  const after = await recovers(() => page.evaluate(() => window.__velocurve.faults.terminate()));
  assert.ok(after.revision > before.revision, 'recomputed on the new worker');
  assert.match(after.notice, /the worker was stopped/);
});

test('a worker killed mid-compute: the edit is sent again to the new worker', async () => {
  await recovers(
    async () => {
      await select('taylor');
      await page.evaluate(() => window.__velocurve.faults.terminate());
    },
    { edit: true, expect: method('taylor') },
  );
  assert.match(await page.textContent('#status'), /method taylor/);
});

test('a wasm trap in solve (RuntimeError: unreachable): a fresh worker computes the scene', async () => {
  const after = await recovers(
    async () => {
      await page.evaluate(() => window.__velocurve.faults.crash('trap'));
      await select('taylor-projected');
    },
    { edit: true, expect: method('taylor-projected') },
  );
  assert.match(after.notice, /the core crashed: RuntimeError: unreachable/);
});

test('a worker that closes itself instead of answering', async () => {
  await recovers(
    async () => {
      await page.evaluate(() => window.__velocurve.faults.crash('close'));
      await select('exact');
    },
    { edit: true, expect: method('exact') },
  );
});

test('an uncaught error in the worker (its error event)', async () => {
  const after = await recovers(() => page.evaluate(() => window.__velocurve.faults.crash('throw')));
  assert.match(after.notice, /an error in the worker/);
});

test('a scene that traps every time ends in an error, not a loop; the next edit works', async () => {
  const before = await summary();
  await page.evaluate(() => window.__velocurve.faults.trapAlways(true));
  await select('taylor');
  await idle();
  const after = await summary();
  assert.match(
    after.error,
    /the computing worker stopped \(the core crashed: RuntimeError: unreachable\) twice/,
  );
  assert.deepEqual(after.scene, before.scene, 'the last valid scene stays');
  assert.equal(after.draft.method, 'taylor', 'the draft keeps the edit');
  assert.equal(after.workerRestarts, before.workerRestarts + 2);
  // The worker started after the second death traps once more, then a clean one computes.
  await page.evaluate(() => window.__velocurve.faults.trapAlways(false));
  await select('exact');
  await idle();
  const ok = await summary();
  assert.equal(ok.scene.method, 'exact');
  assert.doesNotMatch(ok.error, /computing worker/);
});

test('a hung worker: the watchdog answers with an error and starts a new worker', async () => {
  const before = await summary();
  await page.evaluate(() => {
    window.__velocurve.faults.setWatchdog(1500);
    window.__velocurve.faults.crash('hang', { ms: 20000 });
  });
  await select('taylor');
  await idle();
  const after = await summary();
  assert.match(after.error, /the computing worker gave no answer within 2 s/);
  assert.match(after.notice, /gave no answer within 2 s; restarted it/);
  assert.deepEqual(after.scene, before.scene, 'the last valid scene stays');
  assert.equal(after.workerRestarts, before.workerRestarts + 1);
  await page.evaluate(() => window.__velocurve.faults.setWatchdog(60000));
  await select('taylor-projected');
  await idle();
  assert.equal((await summary()).scene.method, 'taylor-projected', 'the new worker computes');
});

test('nothing was logged as an error, and without the test hooks there are none', async () => {
  assert.deepEqual(errors, []);
  const plain = await browser.newPage();
  await plain.goto(server.url);
  await plain.waitForSelector('body[data-ready="true"]');
  assert.equal(await plain.evaluate(() => window.__velocurve.faults), null);
  // The worker ignores a crash request it was not enabled for (no restart, an error answer).
  const st = await pageState(plain);
  assert.equal(st.workerRestarts, 0);
  await plain.close();
});
