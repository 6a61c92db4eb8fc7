// The timeline's red stretches (frames over a limit) lie under the frame slider's track, each
// from its first to its last violating frame, at the desktop width, after a resize to a phone's
// width and on a phone (issue 31 item 4: the strip spanned the whole timeline row). A frame's
// position is measured the way a user finds it, by clicking: a click on the track moves the
// thumb's centre to the pointer, so the x where the value turns from k to k + 1 is halfway
// between the centres of frames k and k + 1; two such boundaries give every frame's centre.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPreset, pageState, useBrowser, editAndWait, scrubTo } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

const slider = (page) => page.getByRole('slider', { name: 'Frame' });

/** The smallest x (to 0.1 px) in the slider's box where a click gives a value above `k`; the
 * thumb is first put at the far end, so that the click lands on the track, not on the thumb. */
async function boundary(page, box, k, max) {
  const y = box.y + box.height / 2;
  let lo = box.x;
  let hi = box.x + box.width;
  while (hi - lo > 0.1) {
    const x = (lo + hi) / 2;
    await scrubTo(page, x < box.x + box.width / 2 ? max : 0);
    await page.mouse.click(x, y);
    const v = Number(await slider(page).inputValue());
    if (v > k) hi = x;
    else lo = x;
  }
  return hi;
}

/** The client x of each frame's thumb centre: n ↦ x0 + n·step. */
async function frameCentres(page) {
  const box = await slider(page).boundingBox();
  const max = Number(await slider(page).getAttribute('max'));
  const b0 = await boundary(page, box, 0, max); // between frames 0 and 1
  const b1 = await boundary(page, box, max - 1, max); // between frames max − 1 and max
  const step = (b1 - b0) / (max - 1);
  return { box, centre: (n) => b0 - step / 2 + n * step };
}

/** The runs [first, last] of velocity-sequence frames over a limit, from the page's bundle. */
async function violatingRuns(page) {
  const st = await pageState(page);
  const bad = new Uint8Array(st.count);
  for (const v of st.violations) if (v.sequence === 0) for (let n = v.first; n <= v.last; n++) bad[n] = 1;
  const out = [];
  for (let i = 0; i < bad.length; i++) {
    if (!bad[i]) continue;
    let j = i;
    while (j + 1 < bad.length && bad[j + 1]) j++;
    out.push([i, j]);
    i = j;
  }
  return out;
}

async function checkStrip(page, size) {
  const runs = await violatingRuns(page);
  assert.ok(runs.length > 0, `${size}: frames over the speed limit`);
  await slider(page).scrollIntoViewIfNeeded();
  const spans = await page
    .locator('#tl-violations span')
    .evaluateAll((els) => els.map((e) => e.getBoundingClientRect().toJSON()));
  assert.equal(spans.length, runs.length, `${size}: one red span per run of violating frames`);
  const { box, centre } = await frameCentres(page);
  runs.forEach(([a, b], i) => {
    const s = spans[i];
    const where = `${size}, frames ${a}–${b}: span ${s.left.toFixed(1)}–${s.right.toFixed(1)}`;
    assert.ok(
      s.left >= box.x - 0.5 && s.right <= box.x + box.width + 0.5,
      `${where}, slider ${box.x}–${box.x + box.width}`,
    );
    assert.ok(
      Math.abs(s.left - centre(a)) <= 2,
      `${where}: left edge at frame ${a} (${centre(a).toFixed(1)})`,
    );
    assert.ok(
      Math.abs(s.right - centre(b)) <= 2,
      `${where}: right edge at frame ${b} (${centre(b).toFixed(1)})`,
    );
    assert.ok(
      s.top >= box.y && s.top <= box.y + box.height + 8,
      `${where}: just under the slider (top ${s.top})`,
    );
  });
}

async function speedLimit(page) {
  const input = page.locator('[data-limit="speed"]');
  await editAndWait(page, async () => {
    await input.fill('1');
    await input.press('Enter');
  });
}

test('the red stretches lie under the violating frames of the slider, also after a resize', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane', {
    width: 1400,
    height: 850,
  });
  await speedLimit(page);
  await checkStrip(page, '1400×850');
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(300);
  await checkStrip(page, '1400×850 resized to 390×844');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the red stretches lie under the violating frames of the slider on a phone', async () => {
  const { page, errors } = await openPreset(browser, server.url, 'sphere-plane', { width: 390, height: 844 });
  await speedLimit(page);
  await checkStrip(page, '390×844');
  assert.deepEqual(errors, []);
  await page.close();
});
