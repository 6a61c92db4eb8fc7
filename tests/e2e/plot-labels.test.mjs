// The plots' captions and legends at every plot count and width: the speed editor's v(t)
// caption is drawn whole within its canvas (on more lines where one does not fit), and no plot's legend covers a point of a series it draws (issue 31 item 13: with the
// error plot shown, the caption was cut and the v(t) legend lay over its curve). Read through
// window.__velocurve.plots, there with test hooks only (debug/debugView.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, choosePreset, editAndWait } from './harness.mjs';

let server, browser;
useBrowser((s) => ({ server, browser } = s));

/** The caption the page drew before it had the debug hook, measured with the page's own font. */
const OLD_CAPTION = 'v(t): drag a knot · click to add · double-click or Delete removes';

/** What the page drew: {caption: {text, right, width}, plots: [{name, width, legend, points}]}
 * once `count` plots are painted: the speed editor and count − 1 data plots beside it. */
async function layoutOf(page, count) {
  await page.waitForFunction(
    (n) => {
      const p = window.__velocurve.plots;
      if (!p) return true;
      return p.plots.length === n - 1 && p.plots.every((q) => q.points.length > 0);
    },
    count,
    { timeout: 15000 },
  );
  // A plot resized by the new one beside it repaints in the next animation frame.
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return page.evaluate((old) => {
    const p = window.__velocurve.plots;
    if (p) return p;
    // A build without the hook: the caption it draws, measured as drawAxes measures it.
    const canvas = document.querySelector('#speed canvas');
    const ctx = document.createElement('canvas').getContext('2d');
    ctx.font = '600 10.5px system-ui, sans-serif';
    return {
      caption: { text: old, right: 38 + ctx.measureText(old).width, width: canvas.clientWidth },
      plots: null,
    };
  }, OLD_CAPTION);
}

/** The points of `plot` that lie in its legend's box (with 2 px for a dot's radius). */
function pointsUnderLegend({ legend: b, points }) {
  return points.filter(([x, y]) => x >= b.x - 2 && x <= b.x + b.w + 2 && y >= b.y - 2 && y <= b.y + b.h + 2);
}

function check(what, { caption, plots }, count) {
  const words = caption.text.replace(/\n/g, ' ');
  assert.equal(words, OLD_CAPTION, `${what}: the caption says it all (on one line or more)`);
  assert.ok(
    caption.right <= caption.width,
    `${what}: the caption '${caption.text}' ends at ${caption.right.toFixed(1)} px, the canvas is ${caption.width} px wide`,
  );
  assert.ok(plots, `${what}: the page has no plot layout hook`);
  assert.equal(plots.length, count - 1, `${what}: data plots shown beside the editor`);
  for (const plot of plots) {
    const b = plot.legend;
    assert.ok(b, `${what}: ${plot.name} has a legend box`);
    assert.ok(
      b.x >= 0 && b.y >= 0 && b.x + b.w <= plot.width + 0.5,
      `${what}: ${plot.name} legend ${JSON.stringify(b)} in its canvas (${plot.width} px)`,
    );
    const under = pointsUnderLegend(plot);
    assert.equal(
      under.length,
      0,
      `${what}: ${plot.name} legend ${JSON.stringify(b)} covers ${under.length} points, e.g. ${under[0]}`,
    );
  }
}

for (const [width, height] of [
  [1400, 850],
  [1100, 800],
  [390, 844],
]) {
  test(`caption whole and legends off the curves with 3 and 4 plots at ${width}×${height}`, async () => {
    const context = await browser.newContext({ viewport: { width, height } });
    await context.addInitScript(() => (window.__velocurveTestHooks = true));
    const page = await context.newPage();
    try {
      await page.goto(server.url);
      await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
      await choosePreset(page, 'helix');
      check(`${width}×${height}, 3 plots`, await layoutOf(page, 3), 3);
      await editAndWait(page, () => page.locator('#in-method').selectOption('taylor'));
      check(`${width}×${height}, 4 plots`, await layoutOf(page, 4), 4);
    } finally {
      await context.close();
    }
  });
}
