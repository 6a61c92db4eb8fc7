// Playback frames (compositor.js composite: the moving objects over the cached static layer,
// under the depth-peeled transparent surfaces) against the full render of the same frame, as
// drawn normally (multisampled) and while playback lags (straight onto the canvas). The presets
// have arms inside or behind their transparent surfaces: a surface in front of an arm that the
// composite left out tints an arm's pixels differently (seen: 2.0–3.8 % of the pixels off by
// more than 8 of 255 with the layers left out, against 0.3–0.8 % from the edges' antialiasing).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { useBrowser, choosePreset, untilShown } from './harness.mjs';

let page, errors, browser, server;
useBrowser((s) => ({ page, errors, browser, server } = s), { open: true });

/** Draw frames p and f by `mode` after a full render of q (p − 1, as playback does; or a frame
 * far from both, as after a jump) and compare the result with the full render of `f`: `over`,
 * the share of pixels whose largest channel difference exceeds 8 of 255; `moved`, the share
 * that differ clearly between frames p and f; `left`, the share of those that are off (p's
 * objects left over, f's not drawn); `overP`, `over` of frame p against its full render. Frame
 * p is drawn by `mode` once before q too: a frame drawn later (views.js drawLater) then changes
 * only p's box of the target it draws into, and the canvas, showing q, must get all of it. */
function compare(p, f, mode, q = p - 1) {
  return page.evaluate(
    ([p, f, mode, q]) => {
      const R = window.__velocurveRender;
      const gl = document.getElementById('gl');
      const read = () => {
        const c = document.createElement('canvas');
        c.width = gl.width;
        c.height = gl.height;
        const ctx = c.getContext('2d');
        ctx.drawImage(gl, 0, 0);
        return ctx.getImageData(0, 0, c.width, c.height).data;
      };
      // Drawn and read in one task (an animation frame in between could draw again).
      R.setFrame(f);
      R.drawAs('full');
      const full = read();
      // Two playback frames after a full one: the second redraws only where the moving objects
      // are and were at the first (what it leaves of the first shows).
      R.setFrame(p);
      if (!R.drawAs(mode)) return { error: `could not draw by ${mode}` };
      R.setFrame(q);
      R.drawAs('full');
      R.setFrame(p);
      R.drawAs(mode);
      const shownP = read();
      R.setFrame(f);
      R.drawAs(mode);
      const shown = read();
      // Frame p in full, to be sure the moving objects moved (else the test proves nothing).
      R.setFrame(p);
      R.drawAs('full');
      const atP = read();
      const off = (x, y, i) => Math.max(...[0, 1, 2].map((k) => Math.abs(x[i + k] - y[i + k])));
      let over = 0;
      let overP = 0;
      let moved = 0;
      let left = 0;
      for (let i = 0; i < full.length; i += 4) {
        if (off(atP, shownP, i) > 8) overP++;
        const wrong = off(full, shown, i) > 8;
        if (wrong) over++;
        // Where frame p differs from f, clearly: the moving objects were or are there.
        if (off(full, atP, i) > 24) {
          moved++;
          if (wrong) left++;
        }
      }
      const n = full.length / 4;
      const share = (k) => (100 * k) / n;
      return {
        over: share(over),
        overP: share(overP),
        moved: share(moved),
        left: (100 * left) / Math.max(moved, 1),
      };
    },
    [p, f, mode, q],
  );
}

for (const preset of ['sphere-plane', 'torus-plane', 'viviani']) {
  test(`${preset}: playback frames look like the full render of the frame`, async () => {
    await choosePreset(page, preset);
    await page.waitForFunction(() => window.__velocurveRender.stats.cacheReady, null, { timeout: 60000 });
    const count = await page.evaluate(() => window.__velocurve.state.count);
    // A frame after the next one (as playback shows them), and one a third of the motion on:
    // there, what the first frame drew must be gone (seen left over without the previous
    // frame's box redrawn: 20–53 % of the moved pixels off, against 7–9 % at the edges), and
    // what the full frame before showed, a third further on.
    const f = Math.floor(count / 3);
    for (const [p, far] of [
      [f - 2, false],
      [f - Math.floor(count / 3) + 1, true],
    ]) {
      const direct = {};
      for (const mode of ['composite', 'composite-single', 'composite-later', 'composite-later-single']) {
        const r = await compare(p, f, mode, far ? f + Math.floor(count / 3) : p - 1);
        assert.equal(r.error, undefined, r.error);
        const what = `${mode}, frames ${p} → ${f}`;
        assert.ok(r.moved > 0.5, `${what}: the arms moved (${r.moved.toFixed(2)} % of the pixels)`);
        assert.ok(r.over < 1.5, `${what}: ${r.over.toFixed(2)} % of the pixels off by more than 8`);
        assert.ok(
          r.overP < 1.5,
          `${what}: frame ${p}: ${r.overP.toFixed(2)} % of the pixels off by more than 8`,
        );
        if (far) assert.ok(r.left < 14, `${what}: ${r.left.toFixed(1)} % of the moved pixels off`);
        // Drawn later (into a target, copied to the canvas): the same pixels as drawn directly
        // (seen 0.29 → 1.80 % off with the first copy after the full frame only p's box).
        const same = direct[mode.replace('-later', '')];
        if (same) {
          assert.ok(
            Math.abs(r.over - same.over) < 0.05,
            `${what}: ${r.over} % off, drawn directly ${same.over}`,
          );
          assert.ok(
            Math.abs(r.overP - same.overP) < 0.05,
            `${what}: frame ${p}: ${r.overP} % off, directly ${same.overP}`,
          );
        } else direct[mode] = r;
      }
    }
    assert.deepEqual(errors, []);
  });
}

test("the cache's last step draws playback frames offscreen: the canvas keeps its full frame", async () => {
  // compositor.js prime: the page's first playback frames, multisampled and not, drawn into
  // targets once, while the canvas goes on showing the full frame at rest.
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const p = await context.newPage();
  const errs = [];
  p.on('pageerror', (e) => errs.push(String(e)));
  await p.goto(server.url);
  await p.waitForSelector('body[data-ready="true"]');
  await untilShown(p);
  const read = () =>
    p.evaluate(() => {
      const gl = document.getElementById('gl');
      const c = document.createElement('canvas');
      [c.width, c.height] = [gl.width, gl.height];
      const ctx = c.getContext('2d');
      ctx.drawImage(gl, 0, 0);
      const s = window.__velocurveRender.stats;
      return {
        pixels: Array.from(ctx.getImageData(0, 0, c.width, c.height).data),
        ...{ full: s.full, composite: s.composite, cacheReady: s.cacheReady, primed: s.primed },
      };
    });
  // At rest on the full frame, before the cache is built (a second after the last change). Not
  // as soon as a full frame is drawn: into its targets, it is shown an animation frame later
  // (views.js; read before that, this test saw the fast frame before it); the cache's first
  // build step comes after it is shown.
  await p.waitForFunction(() => window.__velocurveRender.stats.cacheSteps > 0);
  const before = await read();
  assert.equal(before.cacheReady, false, 'read before the cache was built');
  assert.equal(before.primed, false);
  await p.waitForFunction(() => window.__velocurveRender.stats.cacheReady, null, { timeout: 60000 });
  await p.waitForTimeout(300);
  const after = await read();
  assert.equal(after.primed, true, 'the playback frames were drawn');
  assert.equal(after.composite, 0, 'none onto the canvas');
  assert.equal(after.full, before.full, 'no full frame drawn again');
  const off = after.pixels.filter((v, i) => v !== before.pixels[i]).length;
  assert.equal(off, 0, `${off} channel values of the canvas changed`);
  assert.deepEqual(errs, []);
  await context.close();
});
