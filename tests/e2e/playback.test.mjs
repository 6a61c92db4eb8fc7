// The timeline: Play/Pause (its accessible name toggles), Space, ← and →, the scrub slider, and
// keys being ignored while the user types in a field.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  pageState,
  choosePreset,
  useBrowser,
  scrubTo,
  revision,
  waitForRecompute,
  recordShownFrames,
} from './harness.mjs';

let page, errors;
useBrowser((s) => ({ page, errors } = s), { open: true, preset: 'sphere-plane' });

const frame = async () => (await pageState(page)).frame;
/** Type `fps` into the timeline's frames per second and wait for the recompute. */
async function setFps(fps) {
  const r = await revision(page);
  await page.locator('[data-tl=fps]').fill(String(fps));
  await page.locator('[data-tl=fps]').press('Enter');
  await waitForRecompute(page, r);
}
const readout = () => page.locator('[data-tl=readout]').textContent();

test('Play advances frames; the button is then named Pause and stops playback', async () => {
  assert.equal(await frame(), 0);
  const play = page.getByRole('button', { name: 'Play', exact: true });
  await play.click();
  const pause = page.getByRole('button', { name: 'Pause', exact: true });
  assert.equal(await pause.count(), 1, 'the accessible name toggles to Pause');
  await page.waitForFunction(() => window.__velocurve.state.frame >= 3, null, { timeout: 15000 });
  assert.ok((await pageState(page)).playing);
  await pause.click();
  const stopped = await frame();
  assert.ok(stopped >= 3, `frame ${stopped}`);
  assert.equal(await page.getByRole('button', { name: 'Play', exact: true }).count(), 1);
  await page.waitForTimeout(400);
  assert.equal(await frame(), stopped, 'paused: the frame stays');
  assert.match(await readout(), new RegExp(`^frame\\s+${stopped} / 48`));
});

test('arrow keys step one frame, Space plays and pauses', async () => {
  await scrubTo(page, 10);
  assert.equal(await frame(), 10, 'the scrub slider sets the frame');
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  assert.equal(await frame(), 12);
  await page.keyboard.press('ArrowLeft');
  assert.equal(await frame(), 11);
  await page.keyboard.press('Space');
  assert.equal((await pageState(page)).playing, true);
  await page.keyboard.press('Space');
  assert.equal((await pageState(page)).playing, false);
  // With a button focused (here Step forward, just clicked), Space presses that button, as on
  // any control (issue #11): one more frame, and playback is not toggled.
  const forward = page.getByRole('button', { name: 'Step forward' });
  await forward.click();
  const before = await frame();
  await page.keyboard.press('Space');
  assert.equal(await frame(), before + 1, 'Space pressed the focused button');
  assert.equal((await pageState(page)).playing, false, 'and did not start playback');
});

test('keys typed into a field do not drive the timeline', async () => {
  const before = await pageState(page);
  const q = page.getByLabel('q(x, y, z)', { exact: true });
  await q.click();
  await page.keyboard.press('End');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('Space');
  const st = await pageState(page);
  assert.equal(st.frame, before.frame);
  assert.equal(st.playing, false);
  await q.fill('z - 0.6'); // undo the typed space
  assert.deepEqual(errors, []);
});

test('the views keep their size while playing, also when frames are skipped', async () => {
  // 120 frames/s over 3 s: more than any screen shows, so frames are skipped and the timeline
  // says so (timeline.js). That note, and the frame counter's digits, once widened the readout
  // until the timeline wrapped: the views shrank while playing and were redrawn at full cost.
  await setFps(120);
  await scrubTo(page, 0);
  const box = () =>
    page.evaluate(() => {
      const size = (id) => {
        const b = document.getElementById(id).getBoundingClientRect();
        return [b.width, b.height];
      };
      return { gl: size('gl'), timeline: size('timeline') };
    });
  const before = await box();
  await page.evaluate(() => {
    // Every size the views have from now on (the first: the size when observed).
    window.__sizes = [];
    new ResizeObserver((es) => {
      for (const e of es) window.__sizes.push([e.contentRect.width, e.contentRect.height]);
    }).observe(document.getElementById('gl'));
  });
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await page.waitForFunction(
    () => /showing/.test(document.querySelector('[data-tl=readout]').textContent),
    null,
    { timeout: 20000 },
  );
  assert.match(await readout(), /showing \d+ of 120 frames\/s \(real time kept\)/);
  const note = page.locator('[data-tl=readout] .skip-note');
  await page.waitForTimeout(1500);
  const during = await box();
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  assert.deepEqual(during, before, 'the views and the timeline keep their size');
  assert.equal(await note.count(), 1, 'the note is an element of its own');
  const sizes = await page.evaluate(() => window.__sizes);
  assert.equal(new Set(sizes.map(String)).size, 1, `the views' sizes while playing: ${sizes.join(' ')}`);
  assert.equal(await note.isVisible(), false, 'paused: the note is gone');
  assert.deepEqual(errors, []);
});

test('while playing the math panel lags at most a quarter second; paused, it shows the frame', async () => {
  // The panel's numbers are filled at most every 250 ms while playing (overlay.js), and at once
  // for the frame playback stops at. Three pauses: a panel not filled at the pause would show
  // the frame paused at by chance in about one in four.
  await page.locator('#math').evaluate((el) => {
    el.open = true;
    el.scrollIntoView();
  });
  const fps = (await pageState(page)).scene.fps;
  const shownT = () => page.locator('#math [data-cell=t]').textContent().then(Number);
  const READS = 12; // a play: 12 reads 120 ms apart
  const lags = [];
  const runs = []; // [first, end) indices into the frames shown, per play
  await recordShownFrames(page);
  const shownCount = () => page.evaluate(() => window.__shown.length);
  for (let k = 0; k < 3; k++) {
    await page.getByRole('button', { name: 'Play', exact: true }).click();
    const first = await shownCount();
    for (let i = 0; i < READS; i++) {
      await page.waitForTimeout(120);
      const [t, f] = await page.evaluate(() => [
        Number(document.querySelector('#math [data-cell=t]').textContent),
        window.__velocurve.state.frame,
      ]);
      lags.push(f / fps - t);
    }
    runs.push([first, await shownCount()]);
    // Paused in one task with the reading: no timer of the panel's runs in between.
    const [t, frame] = await page.evaluate(() => {
      document.querySelector('[data-tl=play]').click();
      return [
        Number(document.querySelector('#math [data-cell=t]').textContent),
        window.__velocurve.state.frame,
      ];
    });
    assert.equal((await pageState(page)).playing, false);
    assert.ok(Math.abs(t - frame / fps) < 1e-4, `pause ${k}: t shown ${t}, frame ${frame} at ${fps} fps`);
    assert.equal(await shownT(), t);
  }
  // Playing, the time shown trails the frame by the fill interval and the time between two
  // frames shown at most (or leads it, after the loop wrapped). A panel not filled while playing
  // would trail by up to the 1.44 s of a play: the bound must stay below that for the test to
  // tell (a frame of this software WebGL now and then takes 0.4 s: with 6 reads a play and a
  // bound of 0.6 s this failed on a full run of this file in 3 runs of 4, also before the change
  // that added the lag-dependent drawing).
  const shown = await page.evaluate(() => window.__shown);
  let gap = 0;
  for (const [a, b] of runs)
    for (let j = a + 1; j < b; j++) gap = Math.max(gap, shown[j][1] - shown[j - 1][1]);
  const most = 0.25 + gap / 1000 + 0.02;
  assert.ok(most < 1.2, `frames shown at most ${gap.toFixed(0)} ms apart`);
  assert.ok(
    lags.every((d) => d < most || d < -0.5),
    `lags ${lags.map((d) => d.toFixed(3))}, at most ${most.toFixed(3)}`,
  );
  assert.deepEqual(errors, []);
});

/** From rest (the cache built, multisampled), play with every animation frame made to take `ms`
 * until the views draw playback frames without multisampling; then pause. */
async function playLagging(ms) {
  await page.waitForFunction(
    () => window.__velocurveRender.stats.cacheReady && window.__velocurveRender.stats.multisample,
    null,
    { timeout: 30000 },
  );
  await page.evaluate((ms) => {
    window.__slow = true;
    const f = () => {
      if (!window.__slow) return;
      const t = performance.now();
      while (performance.now() - t < ms);
      requestAnimationFrame(f);
    };
    requestAnimationFrame(f);
  }, ms);
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await page.waitForFunction(() => window.__velocurveRender.stats.multisample === false, null, {
    timeout: 15000,
  });
  await page.evaluate(() => (window.__slow = false));
  if (await page.getByRole('button', { name: 'Pause', exact: true }).count())
    await page.getByRole('button', { name: 'Pause', exact: true }).click();
}

test('playback that passes over frames draws the moving objects without multisampling until at rest', async () => {
  // A 24 fps scene (a test before may have left another rate), at rest (the full frame drawn
  // after a playback the tests before may have left lagging).
  await choosePreset(page, 'sphere-plane');
  assert.equal((await pageState(page)).scene.fps, 24);
  // Every animation frame made to take 120 ms: the 24 fps scene then passes over frames.
  await playLagging(120);
  // At rest the full frame is drawn, and the next playback starts multisampled.
  await page.waitForFunction(() => window.__velocurveRender.stats.multisample === true, null, {
    timeout: 15000,
  });
  assert.deepEqual(errors, []);
});

test('a scene of more frames per second than a display shows lags when its animation frames come slowly', async () => {
  // 240 fps: playback passes over frames however fast the drawing; with every animation frame
  // made to take 60 ms (over timeline.js SLOW_TICK_MS), the drawing lags as well.
  await choosePreset(page, 'sphere-plane');
  await setFps(240);
  await playLagging(60);
  assert.deepEqual(errors, []);
});

test('a frame one slow draw made late is shown late, not skipped; playback keeps real time', async () => {
  // 10 frames/s (100 ms apart) while every fourth animation frame is made to take 130 ms: such
  // a gap spans two frame boundaries 4 times in 10, though the frames come fast enough on
  // average (seen skipping frames 6 times in 3 s without the catch-up of timeline.js).
  await setFps(10);
  await scrubTo(page, 0);
  await page.waitForFunction(() => window.__velocurveRender.stats.cacheReady, null, { timeout: 30000 });
  await page.evaluate(() => {
    window.__slow = true;
    let n = 0;
    const f = () => {
      if (!window.__slow) return;
      const t = performance.now();
      if (++n % 4 === 0) while (performance.now() - t < 130);
      requestAnimationFrame(f);
    };
    requestAnimationFrame(f);
  });
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  // Past the first frames of playback (the first draws the whole views).
  await page.waitForTimeout(800);
  await recordShownFrames(page);
  await page.waitForTimeout(3000);
  const [all, count] = await page.evaluate(() => [window.__shown, window.__velocurve.state.count]);
  // One record per frame shown (a test before may have left an observer of its own).
  const shown = all.filter(([f], i) => i === 0 || f !== all[i - 1][0]);
  await page.evaluate(() => (window.__slow = false));
  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  const list = shown.map(([f]) => f).join(' ');
  assert.ok(shown.length > 20, `${shown.length} frames shown in 3 s: ${list}`);
  const steps = shown.slice(1).map(([f], i) => (f - shown[i][0] + count) % count);
  assert.deepEqual(
    steps.filter((s) => s !== 1),
    [],
    `every frame shown in turn: ${list}`,
  );
  // Real time: no frame shown more than two frame periods after it was due, counted from the
  // first frame recorded (itself due at most a period before).
  const t0 = shown[0][1];
  let late = 0;
  for (let i = 1; i < shown.length; i++) late = Math.max(late, (shown[i][1] - t0) / 1000 - i / 10);
  assert.ok(late < 0.3, `a frame shown ${(late * 1000).toFixed(0)} ms after due: ${list}`);
  assert.deepEqual(errors, []);
});
