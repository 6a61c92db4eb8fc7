// The light theme and motion (issue #13): the page follows prefers-color-scheme (page colours,
// the views' background, the plots), the theme button overrides it and is remembered across
// reloads; prefers-reduced-motion stops the spinner's and the tour's animations and nothing
// autoplays.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  openPage,
  pageState,
  nonBackgroundPixels,
  useBrowser,
  shotPath,
  untilShown,
  evaluateCanvas,
} from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** The theme as the page shows it: <html data-theme>, the body colour, the views' corner pixel
 * and the colour of the v(t) plot's axis labels. */
async function looks(page) {
  // After the next drawn frame (the views draw in the animation loop), once it is on the canvas.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await untilShown(page);
  return evaluateCanvas(page, () => {
    const corner = Array.from(window.__canvasImage('gl', 2, 2, 1, 1).data.subarray(0, 3));
    // The brightest drawn pixel of the plot: light ink on the dark theme, dark ink on light.
    const d = window.__canvasImage('plot-v').data;
    let ink = 0;
    let minInk = 765;
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] < 200) continue;
      ink = Math.max(ink, d[i] + d[i + 1] + d[i + 2]);
      minInk = Math.min(minInk, d[i] + d[i + 1] + d[i + 2]);
    }
    return {
      theme: document.documentElement.dataset.theme,
      body: getComputedStyle(document.body).backgroundColor,
      corner,
      ink,
      minInk,
      pressed: document.getElementById('btn-theme').getAttribute('aria-pressed'),
    };
  });
}

test('prefers-color-scheme light: a light page, light views, dark plot ink', async () => {
  const { page, errors } = await openPage(browser, server.url, { colorScheme: 'light' });
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const l = await looks(page);
  assert.equal(l.theme, 'light');
  assert.equal(l.body, 'rgb(246, 247, 249)');
  assert.ok(
    l.corner.every((x) => x > 230),
    `light views: ${l.corner}`,
  );
  assert.ok(l.minInk < 150, `dark ink in the plots (${l.minInk})`);
  assert.equal(l.pressed, 'true');
  const [left, right] = await nonBackgroundPixels(page);
  assert.ok(left > 1000 && right > 1000, `both views drawn on light: ${left}, ${right}`);
  await page.screenshot({ path: shotPath('light.png') });

  // The button chooses dark, and the choice outlives a reload and the system's preference.
  await page.getByRole('button', { name: 'Light theme' }).click();
  const d = await looks(page);
  assert.equal(d.theme, 'dark');
  assert.equal(d.pressed, 'false');
  assert.equal(d.body, 'rgb(21, 23, 28)');
  await page.waitForTimeout(100);
  assert.ok(
    (await looks(page)).corner.every((x) => x < 40),
    'dark views',
  );
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]');
  assert.equal((await looks(page)).theme, 'dark', 'the choice is remembered');
  assert.deepEqual(errors, []);
  await page.close();
});

test('the page follows a change of the system theme while no theme was chosen', async () => {
  const { page } = await openPage(browser, server.url, { colorScheme: 'dark' });
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
  const d = await looks(page);
  assert.equal(d.theme, 'dark');
  assert.ok(d.ink > 500, `light ink in the dark plots (${d.ink})`);
  await page.emulateMedia({ colorScheme: 'light' });
  await page.waitForFunction(() => document.documentElement.dataset.theme === 'light');
  const st = await pageState(page);
  assert.ok(st.count > 0);
  await page.close();
});

test('prefers-reduced-motion: no spinner animation, no tour transition, no autoplay', async () => {
  for (const reducedMotion of ['reduce', 'no-preference']) {
    const page = await browser.newPage({
      viewport: { width: 1280, height: 720 },
      reducedMotion,
      colorScheme: 'dark',
    });
    await page.goto(server.url);
    await page.waitForSelector('body[data-ready="true"]');
    await page.waitForFunction(() => document.body.dataset.busy === 'false');
    // The spinner as shown while computing, and hidden (no animation: a running one makes the
    // browser draw the page every frame).
    const spin = await page.evaluate(() => {
      const el = document.querySelector('.spinner');
      const idle = getComputedStyle(el).animationName;
      document.body.dataset.busy = 'true';
      const busy = getComputedStyle(el).animationName;
      document.body.dataset.busy = 'false';
      return { idle, busy };
    });
    assert.equal(spin.idle, 'none', 'a hidden spinner does not turn');
    await page.getByRole('button', { name: 'Tour', exact: true }).click();
    await page.locator('.tour').waitFor();
    const tour = await page.evaluate(() => getComputedStyle(document.querySelector('.tour')).animationName);
    if (reducedMotion === 'reduce') {
      assert.equal(spin.busy, 'none');
      assert.equal(tour, 'none');
    } else {
      assert.equal(spin.busy, 'spin');
      assert.equal(tour, 'tour-in');
    }
    const st = await pageState(page);
    assert.equal(st.playing, false, 'nothing plays by itself');
    await page.close();
  }
});
