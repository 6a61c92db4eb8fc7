// Every field validates where it is (issue #11): a bad value shows its own message next to its
// input (aria-invalid, aria-describedby), also in the page's alert; the rest of the scene goes
// on being computed with that field's last valid value; a reload brings back the text as typed
// with the same message. Also: Space on a focused control presses it, knots move from the
// keyboard, and a share link keeps the camera, the frame and the display settings.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import {
  openPage,
  openPreset,
  pageState,
  choosePreset,
  useBrowser,
  scrubTo,
  editAndWait,
  importFile,
  shareUrl,
} from './harness.mjs';

const BAD = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/bad');

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** The message shown for `key`, and whether `input` points at it and is marked invalid. */
async function fieldState(page, input, key) {
  const err = page.locator(`.field-error[data-for="${key}"]`);
  const id = await err.getAttribute('id');
  return {
    message: (await err.isVisible()) ? (await err.textContent()).trim() : '',
    invalid: await input.getAttribute('aria-invalid'),
    describedBy: (await input.getAttribute('aria-describedby'))?.split(' ').includes(id),
  };
}

test('fps 2000: the error sits at fps, other edits still apply, a reload keeps it, 24 clears it', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const fps = page.getByLabel('fps', { exact: true });
  let st = await editAndWait(page, async () => {
    await fps.fill('2000');
    await fps.press('Enter');
  });
  let f = await fieldState(page, fps, 'fps');
  assert.match(f.message, /^fps: must be in \(0, 1000\], got 2000/);
  assert.equal(f.invalid, 'true');
  assert.ok(f.describedBy, 'fps points at its message');
  assert.match(st.error, /fps: must be in/, 'the alert says it too');
  assert.equal(await page.getByLabel('q(x, y, z)', { exact: true }).getAttribute('aria-invalid'), 'false');
  assert.equal(st.scene.fps, 24, 'computed with the last valid fps');
  assert.equal(st.draft.fps, 2000, 'the draft keeps what was typed');

  // Another edit is not blocked: Method applies, the fps error stays.
  st = await editAndWait(page, () => page.getByLabel('Method').selectOption('taylor'));
  assert.equal(st.scene.method, 'taylor');
  assert.match(await page.textContent('#status'), /method taylor/);
  assert.equal((await fieldState(page, fps, 'fps')).invalid, 'true');

  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  assert.equal(await fps.inputValue(), '2000', 'the typed text is back');
  f = await fieldState(page, fps, 'fps');
  assert.match(f.message, /^fps: must be in/, 'with its message');
  assert.equal((await pageState(page)).scene.method, 'taylor', 'and the other edit');

  st = await editAndWait(page, async () => {
    await fps.fill('24');
    await fps.press('Enter');
  });
  f = await fieldState(page, fps, 'fps');
  assert.equal(f.message, '');
  assert.equal(f.invalid, 'false');
  assert.equal(st.error, '');
  await page.close();
});

test('fps 0, duration −1 and a parameter typed as text are each reported at their field', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const fps = page.getByLabel('fps', { exact: true });
  await editAndWait(page, async () => {
    await fps.fill('0');
    await fps.press('Enter');
  });
  assert.match((await fieldState(page, fps, 'fps')).message, /^fps: must be in \(0, 1000\], got 0/);
  const dur = page.getByLabel(/^Duration/);
  await editAndWait(page, async () => {
    await dur.fill('-1');
    await dur.press('Enter');
  });
  assert.match((await fieldState(page, dur, 'duration')).message, /^duration: must be positive, got -1/);
  assert.match((await fieldState(page, fps, 'fps')).message, /^fps:/, 'both errors stay, each at its field');
  const r = page.getByLabel('r value', { exact: true });
  const st = await editAndWait(page, () => r.fill('abc'));
  assert.match((await fieldState(page, r, 'params.r')).message, /^params\.r: expected a number, got "abc"/);
  assert.equal(st.scene.params.r, 1, 'the curve uses the last valid r');
  const alert = await page.getByRole('alert').textContent();
  for (const key of ['fps:', 'duration:', 'params.r:'])
    assert.ok(alert.includes(key), `the alert lists ${key}`);
  await page.close();
});

test('a refused import keeps the messages of the fields typed before it, parameters too', async () => {
  // Found by the soak (seed 6): the form went back to the draft after the refusal, rebuilding the
  // parameter rows after their messages were shown, so a parameter's message vanished.
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const r = page.getByLabel('r value', { exact: true });
  await editAndWait(page, () => r.fill('abc'));
  const before = await fieldState(page, r, 'params.r');
  assert.match(before.message, /^params\.r: expected a number/);
  const alertBefore = await page.locator('#error').textContent();
  await editAndWait(page, () => importFile(page, path.join(BAD, 'surfaces-not-object.json')));
  // The refusal is said next to the Import button (issue 31: it used to join the form's alert).
  const refusal = await page.locator('#import-result').textContent();
  assert.match(refusal, /surfaces/, 'the file is refused with its message');
  const alert = await page.locator('#error').textContent();
  assert.ok(alert.includes(alertBefore.trim()), `the alert still lists the field's message: ${alert}`);
  assert.deepEqual(await fieldState(page, r, 'params.r'), before, 'the parameter keeps its message');
  assert.equal(await r.inputValue(), 'abc', 'and its text');
  await page.close();
});

test('a preset replaces every field, also the one that still has the focus', async () => {
  // Found by the soak (seed 7): a preset chosen while the duration field kept the focus left the
  // typed duration in it, so the field disagreed with the scene until a reload.
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const dur = page.getByLabel(/^Duration/);
  await editAndWait(page, async () => {
    await dur.fill('0.5');
    await dur.press('Enter');
  });
  assert.equal(await dur.evaluate((el) => el === document.activeElement), true, 'the field keeps the focus');
  await choosePreset(page, 'crossing-cylinders');
  const st = await pageState(page);
  assert.notEqual(st.scene.duration, 0.5);
  assert.equal(await dur.inputValue(), String(st.scene.duration), 'the field shows the preset’s duration');
  await page.close();
});

test('Space and Enter press the focused control; Space plays only from the views or the page', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane');
  const math = page.locator('#math');
  const open = () => math.evaluate((el) => el.open);
  const was = await open();
  await page.locator('#math summary').focus();
  await page.keyboard.press('Space');
  assert.equal(await open(), !was, 'Space on the Math summary toggles it');
  assert.equal((await pageState(page)).playing, false, 'and does not play');
  await page.keyboard.press('Enter');
  assert.equal(await open(), was, 'Enter too');
  const st = await editAndWait(page, async () => {
    await page.getByRole('button', { name: 'Remove parameter r' }).focus();
    await page.keyboard.press('Space');
  });
  assert.equal(st.draft.params.r, undefined, 'Space on Remove parameter removed it');
  assert.equal(st.playing, false);
  await page.locator('#gl').focus();
  await page.keyboard.press('Space');
  assert.equal((await pageState(page)).playing, true, 'Space on the views plays');
  await page.keyboard.press('Space');
  await page.close();
});

test('knots are selected, moved and typed from the keyboard', async () => {
  const { page } = await openPreset(browser, server.url, 'sphere-plane'); // knots [0, 0.5], [2, 1.5]
  const editor = page.getByRole('figure').filter({ hasText: 'Speed profile' }).locator('canvas');
  await editor.focus();
  await page.keyboard.press(']'); // knot 0
  let st = await editAndWait(page, () => page.keyboard.press('ArrowUp'));
  const [t0, v0] = st.draft.speed.knots[0];
  assert.equal(t0, 0);
  assert.ok(v0 > 0.5, `ArrowUp raised knot 0: ${v0}`);
  await page.keyboard.press(']'); // knot 1
  st = await editAndWait(page, () => page.keyboard.press('ArrowLeft'));
  assert.ok(st.draft.speed.knots[1][0] < 2, `ArrowLeft moved knot 1 earlier: ${st.draft.speed.knots[1]}`);
  assert.equal(st.playing, false, 'the arrows did not drive the timeline');
  const tIn = page.locator('[name=knot-t]');
  const vIn = page.locator('[name=knot-v]');
  st = await editAndWait(page, async () => {
    await vIn.fill('1.25');
    await vIn.press('Enter');
  });
  assert.equal(st.scene.speed.knots[1][1], 1.25, 'typed v');
  st = await editAndWait(page, async () => {
    await tIn.fill('1.5');
    await tIn.press('Enter');
  });
  assert.deepEqual(st.scene.speed.knots[1], [1.5, 1.25], 'typed t');
  // A knot time that breaks the order is an error at the speed profile, and nothing else stops.
  // Back to knot 0 from the editor (the focus was in the t box), then type a time after knot 1.
  await editor.focus();
  await page.keyboard.press('[');
  st = await editAndWait(page, async () => {
    await tIn.fill('3');
    await tIn.press('Enter');
  });
  assert.match(
    (await fieldState(page, editor, 'speed')).message,
    /^speed\.knots\[1\]: knot times must be strictly increasing/,
  );
  assert.deepEqual(
    st.scene.speed.knots[0],
    [0, st.scene.speed.knots[0][1]],
    'the last valid profile is used',
  );
  await page.close();
});

test('a share link and a reload keep the camera, the frame and the display settings', async () => {
  const { page } = await openPreset(browser, server.url, 'torus-plane');
  await scrubTo(page, 17);
  await page.locator('#gl').focus();
  for (let i = 0; i < 4; i++) await page.keyboard.press('ArrowRight');
  await page.getByLabel('surface g').uncheck();
  await page.waitForTimeout(400); // the view is saved a moment after the last change
  const want = (await pageState(page)).view;
  assert.equal(want.frame, 17);
  assert.equal(want.display.surfaceG, false);
  await page.getByRole('button', { name: 'Copy share link' }).click();
  const url = await shareUrl(page);
  for (const other of [await openPage(browser, url), { page: null }]) {
    const p = other.page ?? page;
    if (!other.page) {
      await page.reload();
      await page.waitForSelector('body[data-ready="true"]');
    }
    const got = (await pageState(p)).view;
    assert.equal(got.frame, 17, 'the frame');
    assert.equal(got.display.surfaceG, false, 'the display settings');
    assert.equal(await p.getByLabel('surface g').isChecked(), false, 'shown in the Display panel');
    const d = Math.hypot(...got.camera.p.map((x, i) => x - want.camera.p[i]));
    assert.ok(d < 1e-9, `the camera, ${d} away`);
    if (other.page) await other.page.close();
  }
  await page.close();
});
