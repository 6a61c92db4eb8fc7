// Accessibility and small screens (issue #11): axe-core finds no violations (colour contrast
// included) on the built page, in the dark and the light theme, with the About panel open, a
// Taylor method (ghosts and the error plot), a field error and the tour showing; on a phone (390×844) the views and the start of the
// scene form are on the first screen, and a vertical swipe on the views scrolls the page.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launch, startServer, ROOT, shotPath, editAndWait } from './harness.mjs';

const AXE = fs.readFileSync(path.join(ROOT, 'node_modules/axe-core/axe.min.js'), 'utf8');

async function ready(page) {
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await page.waitForFunction(() => document.body.dataset.busy === 'false');
}

test('axe-core: no violations, colour contrast included, in both themes', async () => {
  const server = await startServer();
  const browser = await launch();
  try {
    for (const [size, colorScheme] of [
      [{ width: 1280, height: 720 }, 'dark'],
      [{ width: 390, height: 844 }, 'dark'],
      [{ width: 1280, height: 720 }, 'light'],
      [{ width: 390, height: 844 }, 'light'],
    ]) {
      // axe is injected by the test (the page's CSP allows no inline script, rightly).
      const page = await browser.newPage({ viewport: size, bypassCSP: true, colorScheme });
      await page.goto(server.url);
      await ready(page);
      await page.evaluate(() => (document.getElementById('about').open = true));
      await editAndWait(page, () => page.getByLabel('Method').selectOption('taylor'));
      const fps = page.getByLabel('fps', { exact: true });
      await editAndWait(page, async () => {
        await fps.fill('2000');
        await fps.press('Enter');
      });
      assert.equal(await page.evaluate(() => document.documentElement.dataset.theme), colorScheme);
      // The tour's dialog is part of the page checked.
      await page.getByRole('button', { name: 'Tour', exact: true }).click();
      await page.locator('.tour').waitFor();
      // Once its fade-in is over (axe would measure the contrast of a half-transparent panel).
      await page.waitForFunction(
        () =>
          document.body.dataset.busy === 'false' &&
          document.querySelector('.tour').getAnimations().length === 0,
      );
      await page.addScriptTag({ content: AXE });
      const v = await page.evaluate(async () => {
        const r = await window.axe.run(document, { resultTypes: ['violations'] });
        return r.violations.map(
          (x) => `${x.id} (${x.impact}): ${x.nodes.map((n) => n.target.join(' ')).join(', ')}`,
        );
      });
      assert.deepEqual(v, [], `${size.width}×${size.height} ${colorScheme}: ${v.join(' | ')}`);
      await page.close();
    }
  } finally {
    await browser.close();
    await server.close();
  }
});

test('phone: the views and the scene form fit the first screen, and swiping a view scrolls', async () => {
  const server = await startServer();
  const browser = await launch();
  try {
    const ctx = await browser.newContext({
      viewport: { width: 390, height: 844 },
      hasTouch: true,
      isMobile: true,
    });
    const page = await ctx.newPage();
    await page.goto(server.url);
    await ready(page);
    const gl = await page.locator('#gl').boundingBox();
    const preset = await page.locator('#in-preset').boundingBox();
    const g = await page.locator('#in-g').boundingBox();
    assert.ok(gl.height > 300, `the views are ${gl.height} px high`);
    assert.ok(preset.y + preset.height <= 844, `the Preset select is on the first screen (${preset.y})`);
    assert.ok(g.y < 844 + 844 * 0.6, `g is one swipe away (${g.y})`);
    // The header's buttons inside the window, its tagline not squeezed into a column (seen: the
    // theme button cut off at the edge, the tagline 5 lines of a word or two).
    for (const b of await page.locator('header button:visible').all()) {
      const box = await b.boundingBox();
      const name = await b.textContent();
      assert.ok(box.x >= 0 && box.x + box.width <= 390, `${name.trim()}: x ${box.x}…${box.x + box.width}`);
    }
    const tagline = await page.locator('.tagline').boundingBox();
    assert.ok(tagline.width > 250, `the tagline is ${tagline.width} px wide`);
    await page.screenshot({ path: shotPath('phone.png') });
    const cdp = await ctx.newCDPSession(page);
    const x = gl.x + gl.width / 2;
    const y0 = gl.y + gl.height * 0.8;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y: y0 }] });
    for (let i = 1; i <= 12; i++) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x, y: y0 - 25 * i }] });
      await page.waitForTimeout(16);
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await page.waitForTimeout(400);
    const scrolled = await page.evaluate(() => window.scrollY);
    assert.ok(scrolled > 100, `a swipe up on the views scrolled the page by ${scrolled} px`);
    await ctx.close();
  } finally {
    await browser.close();
    await server.close();
  }
});
